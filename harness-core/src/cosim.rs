//! `tsd cosim`: the harness as the master of TsdBridge.fmu and TsdProcessor.fmu, both loaded
//! in-process by its own importer ([`fmi2::import`]). The bridge runs its crossing exactly as
//! in `tsd simulate` ([`FmuRunner`]); at every sample k (t = k dt, k = 0 ..= steps) the
//! processor's inputs are set to the bridge outputs of the same names
//! ([`coupling::connections`]), the processor steps from k dt to (k + 1) dt (pushing frame k)
//! and its outputs are written as CSV row k (a `constant` output is read once, after
//! initialization): `t` = k dt, the time of the frame, then the
//! processor outputs in [`processed::outputs`] order, as `tsd simulate --processed` writes
//! them for the same crossing and filter.

use crate::coupling::{self, ParamValue};
use crate::engine::{step_count, FmuRunner, HarnessError, RecordedOutputs};
use crate::processed::{self, Kind};
use crate::user_commands::BUILD_FMUS;
use firmware_core::FilterVariant;
use fmi2::import::model_description::Variability;
use fmi2::import::{BaseType, Fmu, ImportedInstance};
use fmu::model::Params;
use std::io::Write;
use std::path::Path;

/// The processor instance and the value references of its inputs and outputs.
struct Processor<'a> {
    instance: ImportedInstance<'a>,
    /// (processor input value reference, bridge output name).
    inputs: Vec<(u32, String)>,
    reals: Vec<u32>,
    integers: Vec<u32>,
    /// Per output column: its text if the output is a constant (read once, after
    /// initialization), else Real (index into `reals`) or Integer (into `integers`).
    columns: Vec<(Option<String>, Kind, usize)>,
}

fn set_parameters(
    instance: &mut ImportedInstance<'_>,
    fmu: &Fmu,
    values: &[(String, ParamValue)],
) -> Result<(), HarnessError> {
    let md = fmu.model_description();
    for (name, value) in values {
        let vr = md
            .require(name, coupling::value_type(value))
            .map_err(|e| HarnessError::Runtime(e.to_string()))?
            .value_reference;
        match value {
            ParamValue::Real(v) => instance.set_real(&[vr], &[*v])?,
            ParamValue::Integer(v) => instance.set_integer(&[vr], &[*v])?,
            ParamValue::String(v) => instance.set_string(&[vr], &[v])?,
        }
    }
    Ok(())
}

impl<'a> Processor<'a> {
    fn new(
        fmu: &'a Fmu,
        bridge: &Fmu,
        params: &Params,
        filter: FilterVariant,
    ) -> Result<Self, HarnessError> {
        let md = fmu.model_description();
        let connections = coupling::connections(bridge.model_description(), md)?;
        let mut inputs = Vec::new();
        for c in &connections {
            if c.base_type != BaseType::Integer {
                return Err(HarnessError::Runtime(format!(
                    "processor input {} is a {}: tsd cosim connects the bridge's Integer \
                     outputs",
                    c.name, c.base_type
                )));
            }
            let vr = md.variable(&c.name).expect("connected").value_reference;
            inputs.push((vr, c.name.clone()));
        }
        let mut instance = fmu.instantiate("processor", false, false)?;
        let values = coupling::processor_parameters(md, params, filter)?;
        set_parameters(&mut instance, fmu, &values)?;
        // One step per bridge sample: steps + 1 frames; the stop time is where the master's
        // clock (the sum of its steps) ends.
        let dt = params.dt;
        let stop = (0..=step_count(params)).fold(0.0, |t: f64, _| t + dt);
        instance.setup_experiment(0.0, Some(stop))?;
        instance.enter_initialization_mode()?;
        instance.exit_initialization_mode()?;
        let (mut reals, mut integers, mut columns) = (vec![], vec![], vec![]);
        for (name, kind) in processed::outputs() {
            let ty = match kind {
                Kind::Real => BaseType::Real,
                Kind::Integer => BaseType::Integer,
            };
            let v = md
                .require(&name, ty)
                .map_err(|e| HarnessError::Runtime(format!("processor: {e}")))?;
            let vr = v.value_reference;
            if v.variability == Variability::Constant {
                let text = match kind {
                    Kind::Real => {
                        let mut x = [0.0];
                        instance.get_real(&[vr], &mut x)?;
                        format!("{:?}", x[0])
                    }
                    Kind::Integer => {
                        let mut x = [0];
                        instance.get_integer(&[vr], &mut x)?;
                        x[0].to_string()
                    }
                };
                columns.push((Some(text), kind, 0));
                continue;
            }
            let list = match kind {
                Kind::Real => &mut reals,
                Kind::Integer => &mut integers,
            };
            columns.push((None, kind, list.len()));
            list.push(vr);
        }
        Ok(Processor {
            instance,
            inputs,
            reals,
            integers,
            columns,
        })
    }

    /// Sets the inputs from the bridge sample, steps, and appends the outputs to `line`.
    fn step(
        &mut self,
        o: &fmu::model::Outputs,
        t: f64,
        dt: f64,
        line: &mut String,
    ) -> Result<(), HarnessError> {
        let mut vrs = Vec::with_capacity(self.inputs.len());
        let mut values = Vec::with_capacity(self.inputs.len());
        for (vr, name) in &self.inputs {
            let v = coupling::bridge_integer_output(name, o).ok_or_else(|| {
                HarnessError::Runtime(format!("the bridge has no Integer output {name}"))
            })?;
            vrs.push(*vr);
            values.push(v);
        }
        self.instance.set_integer(&vrs, &values)?;
        self.instance.do_step(t, dt)?;
        let mut reals = vec![0.0; self.reals.len()];
        let mut integers = vec![0; self.integers.len()];
        self.instance.get_real(&self.reals, &mut reals)?;
        self.instance.get_integer(&self.integers, &mut integers)?;
        for (constant, kind, i) in &self.columns {
            line.push(',');
            match (constant, kind) {
                (Some(text), _) => line.push_str(text),
                (None, Kind::Real) => line.push_str(&format!("{:?}", reals[*i])),
                (None, Kind::Integer) => line.push_str(&integers[*i].to_string()),
            }
        }
        Ok(())
    }
}

/// One crossing of `params` through both FMUs; the processor outputs as CSV to `out`.
pub fn write_csv(
    bridge: &Fmu,
    processor: &Fmu,
    params: &Params,
    filter: FilterVariant,
    out: &mut dyn Write,
) -> Result<(), HarnessError> {
    let io = |e: std::io::Error| HarnessError::Runtime(format!("cannot write the CSV: {e}"));
    let mut proc = Processor::new(processor, bridge, params, filter)?;
    let mut runner = FmuRunner::new(bridge, "bridge")?;
    writeln!(out, "t,{}", processed::header()).map_err(io)?;
    let dt = params.dt;
    let (mut k, mut time, mut failure) = (0usize, 0.0f64, None);
    let mut line = String::new();
    runner.run(params, RecordedOutputs::Firmware, &mut |o| {
        if failure.is_some() {
            return;
        }
        // The communication point is the processor's own clock (sum of its steps); the row
        // time is k dt, as the model reports it.
        line.clear();
        line.push_str(&format!("{:?}", k as f64 * dt));
        let r = proc.step(o, time, dt, &mut line).and_then(|()| {
            line.push('\n');
            out.write_all(line.as_bytes()).map_err(io)
        });
        if let Err(e) = r {
            failure = Some(e);
        }
        k += 1;
        time += dt;
    })?;
    if let Some(e) = failure {
        return Err(e);
    }
    proc.instance.terminate()?;
    out.flush().map_err(io)
}

/// Loads `--bridge` and `--processor`, checking that each is the FMU its option names
/// ([`coupling::check_roles`]: two given the wrong way round are named as swapped).
pub fn load_chain(bridge: &Path, processor: &Path) -> Result<(Fmu, Fmu), HarnessError> {
    let b = load_fmu("bridge", bridge)?;
    let p = load_fmu("processor", processor)?;
    coupling::check_roles(
        bridge,
        b.model_description(),
        processor,
        p.model_description(),
    )?;
    Ok((b, p))
}

/// Loads the FMU given by the field `field` (`bridge`, `processor`), naming it if the file is
/// missing.
pub fn load_fmu(field: &'static str, path: &Path) -> Result<Fmu, HarnessError> {
    if !path.is_file() {
        return Err(HarnessError::field(
            field,
            format!(
                " {}: no such file (build both FMUs with `{BUILD_FMUS}`)",
                path.display()
            ),
        ));
    }
    Ok(Fmu::load(path)?)
}
