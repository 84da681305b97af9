//! The bridge model's FMU: [`TsdBridge`], the [`fmi2::Model`] on
//! [`crate::model::Simulation`]: the variable accesses and the step, in safe Rust. Everything
//! generic (phases, logger, experiment and time, FMU-state handles, the C ABI) is the `fmi2`
//! layer's.
//!
//! Get and set go through the layer's table machinery ([`fmi2::variables`]) on the bridge's
//! table: a vector fmi2Set* is atomic (every value checked on a copy of the parameter values,
//! which replaces them only if all pass).

use super::model_description::{fmi3_description, guid, MODEL_IDENTIFIER};
use super::state_bytes;
use super::variables::{ParameterValues, Table, VARIABLES};
use crate::model::road::ProfileCache;
use crate::model::{ModelError, Outputs, PreRunCache, Simulation};
use fmi2::variables::{Changed, Variables};
use fmi2::{CallError, CallResult, Context, Model, StateReader, StateWriter};
use std::cell::RefCell;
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
    /// What this instance's crossings built, kept across fmi2Reset and used by every
    /// simulation it builds, also from a deserialized state ([`Caches`]).
    pub caches: RefCell<Caches>,
}

/// What an instance keeps from one crossing for the next (results never depend on them).
#[derive(Default)]
pub struct Caches {
    /// Road profiles: an importer running many crossings on one carpet generates each track
    /// once.
    pub profiles: ProfileCache,
    /// var(D) of the SNR's noiseless pre-runs by their noiseless physics: an importer running
    /// many crossings of one physics with different noise seeds (fmi2Reset + `seed`, or
    /// fmi2DeSerializeFMUstate of a state of that physics) pre-runs it once.
    pub pre_runs: PreRunCache,
}

impl Caches {
    /// The simulation of `params` with these caches ([`Simulation::new_with`]).
    pub fn simulation(&mut self, params: crate::model::Params) -> Result<Simulation, ModelError> {
        Simulation::new_with(params, &mut self.profiles, &mut self.pre_runs)
    }
}

impl TsdBridge {
    /// The simulation, built from the current parameters if it is not yet (`resources`: the
    /// FMU's unpacked `resources/`, for relative road files).
    #[inline]
    fn simulation(&mut self, resources: Option<&Path>) -> CallResult<&mut Simulation> {
        if self.simulation.is_none() {
            self.build_simulation(resources)?;
        }
        Ok(self.simulation.as_mut().expect("built above"))
    }

    /// Builds the simulation from the current parameters (the first access of a crossing).
    #[cold]
    #[inline(never)]
    fn build_simulation(&mut self, resources: Option<&Path>) -> CallResult {
        let params = self.values.to_params(resources)?;
        let mut sim = self.caches.borrow_mut().simulation(params)?;
        if let Some(v) = self.values.vehicle_speed {
            sim.set_speed(v)?;
        }
        self.simulation = Some(sim);
        Ok(())
    }

    /// Whether the crossing has reached its end time (the rear axle left the bridge plus
    /// `extra_time`): the value of fmi2GetBooleanStatus(fmi2Terminated).
    pub fn crossing_done(&self) -> bool {
        self.simulation
            .as_ref()
            .is_some_and(|s| s.time() >= s.params().end_time())
    }
}

impl Variables for TsdBridge {
    type Values = ParameterValues;
    type Outputs = Outputs;

    fn table() -> &'static Table {
        &VARIABLES
    }

    fn values(&self) -> &ParameterValues {
        &self.values
    }

    #[inline]
    fn outputs(&mut self, ctx: &Context) -> CallResult<&Outputs> {
        Ok(self.simulation(ctx.resources)?.outputs())
    }

    /// A changed parameter invalidates a simulation built for initial unknowns; a changed
    /// `vehicle_speed` goes to the running simulation.
    fn commit(&mut self, _: &mut Context, values: ParameterValues, changed: Changed) -> CallResult {
        if changed.parameters {
            self.simulation = None;
        }
        self.values = values;
        if let (true, Some(sim)) = (changed.inputs, self.simulation.as_mut()) {
            sim.set_speed(self.values.vehicle_speed())?;
        }
        Ok(())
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
            caches: RefCell::new(Caches::default()),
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

    /// Back to the start values (the profile and pre-run caches are kept).
    fn reset(&mut self, _: &mut Context) -> CallResult {
        self.values = ParameterValues::default();
        self.simulation = None;
        Ok(())
    }

    fmi2::table_accessors!();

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
        state_bytes::decode(input, ctx, self.simulation.as_ref(), &self.caches)
    }
}

/// TsdBridge through FMI 3.0: the same model, rows and state body.
impl fmi3::Model for TsdBridge {
    fn instantiation_token() -> &'static str {
        &fmi3_description().instantiation_token
    }
}
