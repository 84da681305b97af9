//! Where crossings come from: the TsdBridge FMU driven through the FMI 2.0 C ABI (the product
//! path), or the model called in-process (the named test oracle, `--in-process`).
//!
//! Both produce the model's [`Outputs`] once per time step, from t = 0 (after initialization)
//! to the crossing's end time, so everything downstream (CSV, firmware, study) is the same
//! code whichever engine ran.

use crate::default_fmu::find_default_fmu;
pub use crate::error::HarnessError;
use crate::error::Message;
use crate::speed_profile::ProfileEnd;
pub use crate::speed_profile::SpeedProfile;
use crate::user_commands::{BUILD_FMUS, RUN_STUDY};
use fmi2::ffi::Status;
use fmi2::import::{BaseType, Fmu, ImportError, ImportedInstance};
use fmi2::variables::Value as ParamValue;
use fmu::model::{ModelError, Outputs, Params, Simulation};
use std::path::PathBuf;

/// Which engine to use.
#[derive(Clone, Debug)]
pub enum EngineChoice {
    Fmu(PathBuf),
    InProcess,
}

/// Where the user asked crossings to run: `--fmu PATH`, `--in-process`, or neither (the
/// default FMU, located only when [`EngineRequest::resolve`] is called).
#[derive(Clone, Debug, Default)]
pub struct EngineRequest {
    pub fmu: Option<PathBuf>,
    pub in_process: bool,
}

impl EngineRequest {
    /// The engine to load (see [`EngineChoice::from_cli`]).
    pub fn resolve(&self) -> Result<EngineChoice, HarnessError> {
        EngineChoice::from_cli(self.fmu.clone(), self.in_process)
    }
}

impl EngineChoice {
    /// `--in-process`, `--fmu PATH`, or the default FMU ([`find_default_fmu`]; an error
    /// naming where it looked if there is none).
    pub fn from_cli(fmu: Option<PathBuf>, in_process: bool) -> Result<EngineChoice, HarnessError> {
        if in_process {
            Ok(EngineChoice::InProcess)
        } else {
            Ok(EngineChoice::Fmu(match fmu {
                Some(path) => path,
                None => find_default_fmu()?,
            }))
        }
    }
}

/// A loaded engine, shared by the workers (each creates its own [`Runner`]).
pub enum Engine {
    Fmu(Box<Fmu>),
    InProcess,
}

impl Engine {
    pub fn load(choice: &EngineChoice) -> Result<Engine, HarnessError> {
        match choice {
            EngineChoice::InProcess => Ok(Engine::InProcess),
            EngineChoice::Fmu(path) => {
                if !path.is_file() {
                    return Err(HarnessError::Input(
                        Message::field("fmu")
                            .text(format!(
                                " {}: no such file (build it with `{BUILD_FMUS}`, run the study \
                                 with `{RUN_STUDY}`, or use ",
                                path.display()
                            ))
                            .then_field("in_process")
                            .text(")"),
                    ));
                }
                let path = &std::fs::canonicalize(path).unwrap_or_else(|_| path.clone());
                let fmu = Fmu::load(path)?;
                let expected = fmu::fmi::model_description::guid();
                if fmu.model_description().guid != expected {
                    eprintln!(
                        "warning: {} has GUID {}, this tsd was built with the model description \
                         {expected}: variables are matched by name, but rebuild the FMU \
                         (`{BUILD_FMUS}`) if results look wrong",
                        path.display(),
                        fmu.model_description().guid
                    );
                }
                Ok(Engine::Fmu(Box::new(fmu)))
            }
        }
    }

    /// A runner for one worker thread (one FMU instance).
    pub fn runner(&self, name: &str) -> Result<Runner<'_>, HarnessError> {
        match self {
            Engine::InProcess => Ok(Runner::InProcess),
            Engine::Fmu(fmu) => Ok(Runner::Fmu(Box::new(FmuRunner::new(fmu, name)?))),
        }
    }

    pub fn describe(&self) -> String {
        match self {
            Engine::InProcess => "the in-process model (oracle)".into(),
            Engine::Fmu(f) => format!(
                "{} (FMI {}, GUID {}) through its C ABI, one step per sample",
                f.path().display(),
                f.fmi_version(),
                f.model_description().guid
            ),
        }
    }
}

/// Which model outputs a crossing records per step (not to be confused with firmware-core's
/// `Channels`, the filter channels a `Processor` runs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RecordedOutputs {
    /// Every output (for `tsd simulate` and the component figures).
    All,
    /// What the firmware consumes plus the position: sensor counts, pitch counts, odometer,
    /// x_front. Other fields of [`Outputs`] are left at 0.
    Firmware,
    /// [`RecordedOutputs::Firmware`] plus the float readings `h1..h5` and the `pitch`: what a
    /// noiseless crossing needs for its noise to be added afterwards ([`crate::clean`]).
    Noiseless,
}

/// An error of the FMU while a crossing's parameters are set or it is initialized. The FMU
/// refusing them (fmi2Error from `fmi2Set*` or `fmi2ExitInitializationMode`: a value out of
/// range, a road file it cannot read or that does not cover the crossing) is bad input: a
/// usage error (exit code 2) whose one line is the FMU's own explanation, as the in-process
/// model gives it (`road file PATH, line 3: …`; a parameter named as its option, `--damage
/// 1.5: must be in [0, 1)`), not the layers of FMI status text around it. Anything else stays
/// a run-time error. `messages` are the instance's log messages.
pub fn refusal(e: ImportError, messages: &[fmi2::import::Message]) -> HarnessError {
    let ImportError::Call {
        function, status, ..
    } = &e
    else {
        return e.into();
    };
    let refusing = matches!(
        *function,
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetString" | "fmi2ExitInitializationMode"
    );
    if !refusing || Status::from_c(*status) != Some(Status::Error) {
        return e.into();
    }
    let Some(message) = messages.iter().rev().find(|m| m.status == *status) else {
        return e.into();
    };
    let text = message.text.trim();
    let text = text
        .strip_prefix(*function)
        .and_then(|t| t.strip_prefix(": "))
        .unwrap_or(text);
    let line = text.lines().next().unwrap_or_default();
    // "damage = 1.5: must be in [0, 1)" names an FMU parameter: as its field.
    match line.split_once(" = ") {
        Some((name, rest)) if fmu::fmi::variables::value_reference(name).is_some() => {
            HarnessError::field(name.to_owned(), format!(" {rest}"))
        }
        _ => HarnessError::Usage(line.to_owned()),
    }
}

/// Runs crossings one after the other on one thread.
pub enum Runner<'a> {
    Fmu(Box<FmuRunner<'a>>),
    InProcess,
}

impl Runner<'_> {
    /// Simulates one crossing, calling `on_sample` at t = 0 and after every step.
    pub fn run(
        &mut self,
        params: &Params,
        channels: RecordedOutputs,
        on_sample: &mut dyn FnMut(&Outputs),
    ) -> Result<(), HarnessError> {
        match self {
            Runner::Fmu(r) => r.run(params, channels, on_sample),
            Runner::InProcess => run_in_process(params, on_sample),
        }
    }

    /// [`Runner::run`] with the speed following `profile` (through the FMU's
    /// `vehicle_speed` input; in-process [`Simulation::set_speed`], bit-identical). The
    /// crossing runs with [`SpeedProfile::params`] and ends as `ProfileEnd` says.
    pub fn run_profile(
        &mut self,
        params: &Params,
        profile: &SpeedProfile,
        channels: RecordedOutputs,
        on_sample: &mut dyn FnMut(&Outputs),
    ) -> Result<(), HarnessError> {
        profile.validate()?;
        let params = &profile.params(params);
        validate(params)?;
        match self {
            Runner::Fmu(r) => r.run_profile(params, profile, channels, on_sample),
            Runner::InProcess => run_profile_in_process(params, profile, on_sample),
        }
    }
}

/// Checks the parameters with the model's own validation (the one place ranges are written)
/// and turns the first violation into a usage error naming the field.
pub fn validate(params: &Params) -> Result<(), HarnessError> {
    params.validate().map_err(param_error)
}

/// A parameter out of range as bad input in its field: `` `damage` 1.5: must be in [0, 1) ``.
fn param_error(e: fmu::model::ParamError) -> HarnessError {
    HarnessError::field(e.name, format!(" {}: {}", e.value, e.allowed))
}

/// Checks a road file as the model will when the crossing is built: readable, well formed,
/// covering the crossing, holding the track asked for (nothing to check for the other roads).
/// For whoever hands the file on without running it (`tsd ssp`).
pub fn check_road(params: &Params) -> Result<(), HarnessError> {
    if let fmu::model::RoadKind::File(_) = params.road {
        use fmu::model::noise::{crossing_rng, TRACK_STREAM};
        fmu::model::road::build(params, &mut crossing_rng(params.seed, TRACK_STREAM))
            .map_err(model_error)?;
    }
    Ok(())
}

/// Number of communication steps of a crossing (the model's own count: the first grid point
/// at or after its end time).
pub fn step_count(params: &Params) -> usize {
    params.steps()
}

fn model_error(e: ModelError) -> HarnessError {
    match e {
        ModelError::Param(p) => param_error(p),
        other => HarnessError::Usage(other.to_string()),
    }
}

fn run_in_process(
    params: &Params,
    on_sample: &mut dyn FnMut(&Outputs),
) -> Result<(), HarnessError> {
    let record = Simulation::run(params.clone()).map_err(model_error)?;
    for o in &record {
        on_sample(o);
    }
    Ok(())
}

/// The oracle of [`FmuRunner::run_profile`]: what the FMU does, in-process (a simulation
/// built as at initialization, the speed set before every step).
fn run_profile_in_process(
    params: &Params,
    profile: &SpeedProfile,
    on_sample: &mut dyn FnMut(&Outputs),
) -> Result<(), HarnessError> {
    let mut sim = Simulation::new(params.clone()).map_err(model_error)?;
    let end = ProfileEnd::new(params, profile);
    let mut over = None;
    on_sample(sim.outputs());
    let mut k = 0;
    while end.more(k, sim.outputs().x_front, &mut over)? {
        let v = profile.speed_at(sim.outputs().x_front);
        sim.set_speed(v)
            .map_err(|e| model_error(ModelError::Param(e)))?;
        sim.step();
        k += 1;
        on_sample(sim.outputs());
    }
    Ok(())
}

/// Where a Real output's value goes in [`Outputs`].
type Place = fn(&mut Outputs, f64);

/// The Real outputs a full record reads each step, by name, and where each goes.
const REAL_OUTPUTS: [(&str, Place); 24] = [
    ("x_front", |o, v| o.x_front = v),
    ("bounce", |o, v| o.bounce = v),
    ("pitch", |o, v| o.pitch = v),
    ("axle1", |o, v| o.axle[0] = v),
    ("axle2", |o, v| o.axle[1] = v),
    ("force1", |o, v| o.force[0] = v),
    ("force2", |o, v| o.force[1] = v),
    ("w_mid", |o, v| o.w_mid = v),
    ("pitch_measured", |o, v| o.pitch_measured = v),
    ("h1", |o, v| o.h[0] = v),
    ("h2", |o, v| o.h[1] = v),
    ("h3", |o, v| o.h[2] = v),
    ("h4", |o, v| o.h[3] = v),
    ("h5", |o, v| o.h[4] = v),
    ("road1", |o, v| o.road[0] = v),
    ("road2", |o, v| o.road[1] = v),
    ("road3", |o, v| o.road[2] = v),
    ("road4", |o, v| o.road[3] = v),
    ("road5", |o, v| o.road[4] = v),
    ("bridge1", |o, v| o.bridge[0] = v),
    ("bridge2", |o, v| o.bridge[1] = v),
    ("bridge3", |o, v| o.bridge[2] = v),
    ("bridge4", |o, v| o.bridge[3] = v),
    ("bridge5", |o, v| o.bridge[4] = v),
];

/// Value references of the outputs, looked up by name in the FMU's modelDescription.xml.
struct OutputRefs {
    /// [`REAL_OUTPUTS`]' references, in that order.
    all_real: Vec<u32>,
    /// The frame's channels ([`fmu::fmi::FRAME_CHANNELS`]), in frame order.
    ints: Vec<u32>,
    x_front: u32,
    /// x_front, h1..h5, pitch ([`RecordedOutputs::Noiseless`]).
    noiseless: Vec<u32>,
    /// The `vehicle_speed` input (None if the FMU has none: no speed profiles).
    vehicle_speed: Option<u32>,
}

/// The value references of the bridge's parameters, by type, in its table's order.
#[derive(Default)]
struct ParameterRefs {
    real: Vec<u32>,
    integer: Vec<u32>,
    string: Vec<u32>,
}

/// Drives one FMU instance through crossing after crossing (fmi2Reset between them).
pub struct FmuRunner<'a> {
    instance: ImportedInstance<'a>,
    outputs: OutputRefs,
    parameters: ParameterRefs,
    used: bool,
}

impl<'a> FmuRunner<'a> {
    pub fn new(fmu: &'a Fmu, name: &str) -> Result<Self, HarnessError> {
        let md = fmu.model_description();
        let vr = |name: &str, ty: BaseType| -> Result<u32, HarnessError> {
            md.require(name, ty)
                .map(|v| v.value_reference)
                .map_err(|e| HarnessError::Runtime(e.to_string()))
        };
        let all_real = REAL_OUTPUTS
            .iter()
            .map(|&(n, _)| vr(n, BaseType::Real))
            .collect::<Result<Vec<u32>, _>>()?;
        let ints = fmu::fmi::FRAME_CHANNELS
            .iter()
            .map(|&n| vr(n, BaseType::Integer))
            .collect::<Result<Vec<u32>, _>>()?;
        let mut parameters = ParameterRefs::default();
        for (name, value) in fmu::fmi::parameter_values(&Params::default()) {
            match value {
                ParamValue::Real(_) => parameters.real.push(vr(name, BaseType::Real)?),
                ParamValue::Integer(_) => parameters.integer.push(vr(name, BaseType::Integer)?),
                ParamValue::String(_) => parameters.string.push(vr(name, BaseType::String)?),
            }
        }
        let instance = fmu.instantiate(name, false, false)?;
        Ok(FmuRunner {
            instance,
            outputs: OutputRefs {
                x_front: all_real[0],
                noiseless: ["x_front", "h1", "h2", "h3", "h4", "h5", "pitch"]
                    .iter()
                    .map(|&n| vr(n, BaseType::Real))
                    .collect::<Result<Vec<u32>, _>>()?,
                all_real,
                ints,
                vehicle_speed: md
                    .require("vehicle_speed", BaseType::Real)
                    .ok()
                    .map(|v| v.value_reference),
            },
            parameters,
            used: false,
        })
    }

    /// Sets every parameter: the Reals, then the Integers, then the Strings, each in the
    /// table's order.
    fn set_parameters(&mut self, params: &Params) -> Result<(), ImportError> {
        let (mut reals, mut ints, mut strings) = (vec![], vec![], vec![]);
        for (_, value) in fmu::fmi::parameter_values(params) {
            match value {
                ParamValue::Real(v) => reals.push(v),
                ParamValue::Integer(v) => ints.push(v),
                ParamValue::String(v) => strings.push(v),
            }
        }
        self.instance.set_real(&self.parameters.real, &reals)?;
        self.instance.set_integer(&self.parameters.integer, &ints)?;
        let refs: Vec<&str> = strings.iter().map(String::as_str).collect();
        self.instance.set_string(&self.parameters.string, &refs)?;
        Ok(())
    }

    fn read(
        &mut self,
        channels: RecordedOutputs,
        t: f64,
        n_sensors: usize,
    ) -> Result<Outputs, HarnessError> {
        // The frame's channels in frame order: h1..h5, pitch, odometer.
        let mut ints = [0i32; fmu::fmi::FRAME_CHANNELS.len()];
        self.instance.get_integer(&self.outputs.ints, &mut ints)?;
        let [h1, h2, h3, h4, h5, pitch_counts, odometer_counts] = ints;
        let mut o = Outputs {
            t,
            h_counts: [h1, h2, h3, h4, h5],
            pitch_counts,
            odometer_counts,
            n_sensors,
            ..Outputs::default()
        };
        match channels {
            RecordedOutputs::Firmware => {
                let mut x = [0.0];
                self.instance.get_real(&[self.outputs.x_front], &mut x)?;
                o.x_front = x[0];
            }
            RecordedOutputs::Noiseless => {
                let mut r = [0.0; 7];
                self.instance.get_real(&self.outputs.noiseless, &mut r)?;
                o.x_front = r[0];
                o.h.copy_from_slice(&r[1..6]);
                o.pitch = r[6];
            }
            RecordedOutputs::All => {
                let mut r = [0.0f64; REAL_OUTPUTS.len()];
                self.instance.get_real(&self.outputs.all_real, &mut r)?;
                for (&(_, place), v) in REAL_OUTPUTS.iter().zip(r) {
                    place(&mut o, v);
                }
            }
        }
        Ok(o)
    }

    /// The FMU's warnings of the crossing just run, on stderr (fmi2Warning is success, but the
    /// user should see what the FMU said).
    fn report_warnings(&mut self) {
        for w in self.instance.take_warnings() {
            eprintln!("warning: {w}");
        }
    }

    /// (Reset,) parameters, experiment set-up and initialization of one crossing. The FMU
    /// refusing the crossing is reported as [`refusal`] says.
    fn initialize(&mut self, params: &Params, stop: Option<f64>) -> Result<(), HarnessError> {
        if self.used {
            self.instance.reset()?;
        }
        self.used = true;
        let result = self.set_parameters(params).and_then(|()| {
            self.instance.setup_experiment(0.0, stop)?;
            self.instance.enter_initialization_mode()?;
            self.instance.exit_initialization_mode()
        });
        result.map_err(|e| refusal(e, &self.instance.messages()))
    }

    /// One crossing: (reset), parameters, initialization, then `step_count` steps of `dt`.
    pub fn run(
        &mut self,
        params: &Params,
        channels: RecordedOutputs,
        on_sample: &mut dyn FnMut(&Outputs),
    ) -> Result<(), HarnessError> {
        let steps = step_count(params);
        let dt = params.dt;
        // The communication points are the master's clock, the sum of its steps (the FMU's
        // clock is the same sum); the stop time is where that clock ends after `steps` steps,
        // so the last step ends exactly on it however long the crossing (`steps * dt` drifts
        // from the sum by about steps * ulp, 5e-8 s after 2.5 million steps of 1 ms).
        let stop = (0..steps).fold(0.0, |t: f64, _| t + dt);
        self.initialize(params, Some(stop))?;
        let n = params.sensors.count();
        on_sample(&self.read(channels, 0.0, n)?);
        // The communication point is the FMU's own clock (sum of the steps); the sample time
        // reported is k * dt, as the model reports it.
        let mut time = 0.0;
        for k in 1..=steps {
            self.instance.do_step(time, dt)?;
            time += dt;
            on_sample(&self.read(channels, k as f64 * dt, n)?);
        }
        self.instance.terminate()?;
        self.report_warnings();
        Ok(())
    }

    /// One crossing with the `vehicle_speed` input following `profile` (set before every
    /// step from the front-axle position just read); no stop time (the end is found from
    /// the position, see `ProfileEnd`).
    pub fn run_profile(
        &mut self,
        params: &Params,
        profile: &SpeedProfile,
        channels: RecordedOutputs,
        on_sample: &mut dyn FnMut(&Outputs),
    ) -> Result<(), HarnessError> {
        let Some(speed_vr) = self.outputs.vehicle_speed else {
            return Err(HarnessError::Runtime(
                "this FMU has no Real input vehicle_speed: no speed profiles".into(),
            ));
        };
        let dt = params.dt;
        self.initialize(params, None)?;
        let n = params.sensors.count();
        let end = ProfileEnd::new(params, profile);
        let mut over = None;
        let mut o = self.read(channels, 0.0, n)?;
        on_sample(&o);
        let (mut time, mut k) = (0.0, 0);
        while end.more(k, o.x_front, &mut over)? {
            self.instance
                .set_real(&[speed_vr], &[profile.speed_at(o.x_front)])?;
            self.instance.do_step(time, dt)?;
            time += dt;
            k += 1;
            o = self.read(channels, k as f64 * dt, n)?;
            on_sample(&o);
        }
        self.instance.terminate()?;
        self.report_warnings();
        Ok(())
    }
}
