//! The bridge model's FMU: [`TsdBridge`], the [`fmi2::Model`] on
//! [`crate::model::Simulation`]: the variable accesses and the step, in safe Rust. Everything
//! generic (phases, logger, experiment and time, FMU-state handles, the C ABI) is the `fmi2`
//! layer's.
//!
//! A vector fmi2Set* is atomic: every value is checked (type, phase, range) on a copy of the
//! parameter values, and only if all pass does the copy replace them.

use super::model_description::{guid, MODEL_IDENTIFIER};
use super::state_bytes;
use super::variables::{variable, Access, ParameterValues, Variable, VARIABLES};
use crate::model::road::ProfileCache;
use crate::model::{ModelError, Simulation};
use fmi2::{
    CallError, CallResult, Category, Context, Logger, Model, Phase, StateReader, StateWriter,
    Status,
};
use std::path::Path;

/// The bridge model's part of an FMU state (the layer adds phase, experiment and time).
#[derive(Clone)]
pub struct Snapshot {
    pub values: ParameterValues,
    pub simulation: Option<Simulation>,
}

impl From<crate::model::ParamError> for CallError {
    fn from(e: crate::model::ParamError) -> Self {
        CallError::error(e.to_string())
    }
}

impl From<ModelError> for CallError {
    fn from(e: ModelError) -> Self {
        CallError::error(e.to_string())
    }
}

/// One instance of the bridge model.
pub struct TsdBridge {
    /// The parameters and the input as the importer set them.
    pub values: ParameterValues,
    /// Built lazily in initialization mode (outputs are initial unknowns) and at
    /// fmi2ExitInitializationMode; rebuilt when a parameter changes before that.
    pub simulation: Option<Simulation>,
    /// Road profiles built by this instance's crossings, kept across fmi2Reset (an importer
    /// running many crossings on one carpet generates each track once; same results).
    pub profiles: ProfileCache,
}

impl TsdBridge {
    /// The simulation, built from the current parameters if it is not yet (`resources`: the
    /// FMU's unpacked `resources/`, for relative road files).
    fn simulation(&mut self, resources: Option<&Path>) -> CallResult<&mut Simulation> {
        if self.simulation.is_none() {
            let params = self.values.to_params(resources)?;
            let mut sim = Simulation::new_cached(params, &mut self.profiles)?;
            if let Some(v) = self.values.vehicle_speed {
                sim.set_speed(v)?;
            }
            self.simulation = Some(sim);
        }
        Ok(self.simulation.as_mut().expect("built above"))
    }

    /// Whether the crossing has reached its end time (the rear axle left the bridge plus
    /// `extra_time`): the value of fmi2GetBooleanStatus(fmi2Terminated).
    pub fn crossing_done(&self) -> bool {
        self.simulation
            .as_ref()
            .is_some_and(|s| s.time() >= s.params().end_time())
    }

    fn row(vr: u32) -> CallResult<&'static Variable> {
        variable(vr).ok_or_else(|| {
            CallError::error(format!(
                "unknown value reference {vr} (valid: 0..={})",
                VARIABLES.len() - 1
            ))
        })
    }

    fn wrong_type(vr: u32, name: &str, ty: &str, function: &str) -> CallError {
        CallError::error(format!(
            "value reference {vr} ({name}) is a {ty} variable, {function} cannot access it"
        ))
    }

    /// The loop every fmi2Get* / fmi2Set* shares: looks up each value reference (unknown ones
    /// are an error) and hands it, its row and its value to `access`, which returns `None` if
    /// the variable is not of `function`'s type; that becomes the error naming the variable,
    /// its type and `function`.
    fn each_variable<T>(
        vrs: &[u32],
        values: impl IntoIterator<Item = T>,
        function: &str,
        mut access: impl FnMut(u32, &'static Variable, T) -> Option<CallResult>,
    ) -> CallResult {
        for (&vr, value) in vrs.iter().zip(values) {
            let var = Self::row(vr)?;
            match access(vr, var, value) {
                Some(result) => result?,
                None => {
                    return Err(Self::wrong_type(
                        vr,
                        var.name,
                        var.var_type().name(),
                        function,
                    ))
                }
            }
        }
        Ok(())
    }

    fn read_real(&mut self, ctx: &Context, vrs: &[u32], values: &mut [f64]) -> CallResult {
        Self::each_variable(vrs, values, "fmi2GetReal", |_, var, value| {
            *value = match var.access {
                Access::RealParam { get, .. } => get(&self.values),
                Access::SpeedInput => self.values.vehicle_speed(),
                Access::RealOutput(get) => match self.simulation(ctx.resources) {
                    Ok(sim) => get(sim.outputs()),
                    Err(e) => return Some(Err(e)),
                },
                _ => return None,
            };
            Some(Ok(()))
        })
    }

    fn read_integer(&mut self, ctx: &Context, vrs: &[u32], values: &mut [i32]) -> CallResult {
        Self::each_variable(vrs, values, "fmi2GetInteger", |_, var, value| {
            *value = match var.access {
                Access::IntParam { get, .. } => get(&self.values),
                Access::IntOutput(get) => match self.simulation(ctx.resources) {
                    Ok(sim) => get(sim.outputs()),
                    Err(e) => return Some(Err(e)),
                },
                _ => return None,
            };
            Some(Ok(()))
        })
    }

    fn read_strings(&mut self, vrs: &[u32]) -> CallResult<Vec<String>> {
        let mut out = Vec::with_capacity(vrs.len());
        Self::each_variable(vrs, vrs, "fmi2GetString", |_, var, _| match var.access {
            Access::StringParam { get, .. } => {
                out.push(get(&self.values));
                Some(Ok(()))
            }
            _ => None,
        })?;
        Ok(out)
    }

    /// There are no Boolean variables: any value reference is an error.
    fn no_booleans(vrs: &[u32], function: &str) -> CallResult {
        match vrs.first() {
            None => Ok(()),
            Some(vr) => {
                let var = Self::row(*vr)?;
                Err(Self::wrong_type(
                    *vr,
                    var.name,
                    var.var_type().name(),
                    function,
                ))
            }
        }
    }

    /// A fixed parameter can only be written before initialization ends.
    fn parameter_settable(phase: Phase, name: &str) -> CallResult {
        match phase {
            Phase::Instantiated | Phase::InitializationMode => Ok(()),
            _ => Err(CallError::error(format!(
                "{name} is a fixed parameter: it can only be set before \
                 fmi2ExitInitializationMode"
            ))),
        }
    }

    /// Under logAll, one message per value an importer sets.
    fn trace_set(logger: &Logger, name: &str, value: &dyn std::fmt::Display) {
        if logger.is_on(Category::All) {
            logger.log(Status::Ok, Category::All, &format!("set {name} = {value}"));
        }
    }

    /// The error for setting output `var`.
    fn output_not_settable(vr: u32, var: &Variable) -> Option<CallResult> {
        Some(Err(CallError::error(format!(
            "value reference {vr} ({}) is an output: it cannot be set",
            var.name
        ))))
    }

    /// The vector fmi2Set* all three share: `stage` checks one value and writes it into the
    /// staged copy (`None`: not of `function`'s type); if every value passes, the copy becomes
    /// the parameter values, else nothing changes.
    fn set_all<T: Copy>(
        &mut self,
        ctx: &Context,
        vrs: &[u32],
        values: &[T],
        function: &str,
        mut stage: impl FnMut(&mut Staged, Phase, u32, &'static Variable, T) -> Option<CallResult>,
    ) -> CallResult {
        let mut staged = Staged {
            values: self.values.clone(),
            parameters_changed: false,
            speed: None,
        };
        let phase = ctx.phase;
        let logger = ctx.logger;
        Self::each_variable(vrs, values.iter().copied(), function, |vr, var, value| {
            let result = stage(&mut staged, phase, vr, var, value);
            if result.as_ref().is_some_and(|r| r.is_ok()) {
                Self::trace_set(logger, var.name, &Traced(var, &staged.values));
            }
            result
        })?;
        if staged.parameters_changed {
            // A changed parameter invalidates a simulation built for initial unknowns.
            self.simulation = None;
        }
        self.values = staged.values;
        if let (Some(speed), Some(sim)) = (staged.speed, self.simulation.as_mut()) {
            sim.set_speed(speed)?;
        }
        Ok(())
    }

    fn write_real(&mut self, ctx: &Context, vrs: &[u32], values: &[f64]) -> CallResult {
        self.set_all(
            ctx,
            vrs,
            values,
            "fmi2SetReal",
            |staged, phase, vr, var, value| match var.access {
                Access::RealParam { set, .. } => Some((|| {
                    let v = var.check(value)?;
                    Self::parameter_settable(phase, var.name)?;
                    set(&mut staged.values, v);
                    staged.parameters_changed = true;
                    Ok(())
                })()),
                Access::SpeedInput => Some((|| {
                    let v = var.check(value)?;
                    staged.values.vehicle_speed = Some(v);
                    staged.speed = Some(v);
                    Ok(())
                })()),
                Access::RealOutput(_) => Self::output_not_settable(vr, var),
                _ => None,
            },
        )
    }

    fn write_integer(&mut self, ctx: &Context, vrs: &[u32], values: &[i32]) -> CallResult {
        self.set_all(
            ctx,
            vrs,
            values,
            "fmi2SetInteger",
            |staged, phase, vr, var, value| match var.access {
                Access::IntParam { set, .. } => Some((|| {
                    var.check(value as f64)?;
                    Self::parameter_settable(phase, var.name)?;
                    set(&mut staged.values, value)?;
                    staged.parameters_changed = true;
                    Ok(())
                })()),
                Access::IntOutput(_) => Self::output_not_settable(vr, var),
                _ => None,
            },
        )
    }

    fn write_strings(&mut self, ctx: &Context, vrs: &[u32], values: &[&str]) -> CallResult {
        self.set_all(
            ctx,
            vrs,
            values,
            "fmi2SetString",
            |staged, phase, _, var, value| match var.access {
                Access::StringParam { set, .. } => Some((|| {
                    Self::parameter_settable(phase, var.name)?;
                    set(&mut staged.values, value)?;
                    staged.parameters_changed = true;
                    Ok(())
                })()),
                _ => None,
            },
        )
    }
}

impl Model for TsdBridge {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const STATE_MAGIC: [u8; 8] = state_bytes::MAGIC;
    type Snapshot = Snapshot;

    fn guid() -> &'static str {
        guid()
    }

    fn instantiate(_: &mut Context) -> CallResult<Self> {
        Ok(TsdBridge {
            values: ParameterValues::default(),
            simulation: None,
            profiles: ProfileCache::default(),
        })
    }

    fn setup_experiment(&mut self, ctx: &mut Context, tolerance: Option<f64>) -> CallResult {
        // FMI 2.0 puts no condition on the tolerance; the integrator has a fixed step, so any
        // value (even <= 0 or NaN) is accepted and ignored.
        if let Some(t) = tolerance {
            ctx.trace(|| {
                format!("tolerance = {t} ignored (fixed-step integrator; accuracy is set by dt)")
            });
        }
        Ok(())
    }

    fn exit_initialization_mode(&mut self, ctx: &mut Context) -> CallResult {
        self.simulation(ctx.resources).map(drop)
    }

    /// Back to the start values (the profile cache is kept).
    fn reset(&mut self, _: &mut Context) -> CallResult {
        self.values = ParameterValues::default();
        self.simulation = None;
        Ok(())
    }

    fn get_real(&mut self, ctx: &mut Context, vrs: &[u32], values: &mut [f64]) -> CallResult {
        TsdBridge::read_real(self, ctx, vrs, values)
    }

    fn get_integer(&mut self, ctx: &mut Context, vrs: &[u32], values: &mut [i32]) -> CallResult {
        TsdBridge::read_integer(self, ctx, vrs, values)
    }

    /// There are no Boolean variables: any value reference is an error naming its type.
    fn get_boolean(&mut self, _: &mut Context, vrs: &[u32], _: &mut [bool]) -> CallResult {
        Self::no_booleans(vrs, "fmi2GetBoolean")
    }

    fn get_string(&mut self, _: &mut Context, vrs: &[u32]) -> CallResult<Vec<String>> {
        TsdBridge::read_strings(self, vrs)
    }

    fn set_real(&mut self, ctx: &mut Context, vrs: &[u32], values: &[f64]) -> CallResult {
        TsdBridge::write_real(self, ctx, vrs, values)
    }

    fn set_integer(&mut self, ctx: &mut Context, vrs: &[u32], values: &[i32]) -> CallResult {
        TsdBridge::write_integer(self, ctx, vrs, values)
    }

    fn set_boolean(&mut self, _: &mut Context, vrs: &[u32], _: &[bool]) -> CallResult {
        Self::no_booleans(vrs, "fmi2SetBoolean")
    }

    fn set_string(&mut self, ctx: &mut Context, vrs: &[u32], values: &[&str]) -> CallResult {
        TsdBridge::write_strings(self, ctx, vrs, values)
    }

    fn do_step(&mut self, ctx: &mut Context, current: f64, h: f64) -> CallResult {
        let start = ctx.experiment.start_time;
        let sim = self.simulation(ctx.resources)?;
        sim.advance_to(current + h - start)?;
        Ok(())
    }

    fn terminated(&self) -> bool {
        self.crossing_done()
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            values: self.values.clone(),
            simulation: self.simulation.clone(),
        }
    }

    fn restore(&mut self, s: Snapshot) {
        self.values = s.values;
        self.simulation = s.simulation;
    }

    fn encode_state(s: &Snapshot, out: &mut StateWriter) {
        state_bytes::encode(s, out)
    }

    fn decode_state(&self, ctx: &mut Context, input: &mut StateReader) -> Result<Snapshot, String> {
        state_bytes::decode(input, ctx, self.simulation.as_ref())
    }
}

/// A vector fmi2Set* in progress: the parameter values with the values accepted so far.
struct Staged {
    values: ParameterValues,
    parameters_changed: bool,
    /// The `vehicle_speed` to hand to a running simulation.
    speed: Option<f64>,
}

/// A variable's value in `values`, for the logAll trace.
struct Traced<'a>(&'a Variable, &'a ParameterValues);

impl std::fmt::Display for Traced<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0.access {
            Access::RealParam { get, .. } => write!(f, "{}", get(self.1)),
            Access::SpeedInput => write!(f, "{}", self.1.vehicle_speed()),
            Access::IntParam { get, .. } => write!(f, "{}", get(self.1)),
            Access::StringParam { get, .. } => write!(f, "\"{}\"", get(self.1)),
            _ => Ok(()),
        }
    }
}
