//! The bridge model's bytes in a serialized FMU state (`fmi2SerializeFMUstate`). The `fmi2`
//! layer frames them ([`fmi2::state`]), so the whole state is, little-endian:
//!
//! ```text
//! magic "TSDFMUS1" | GUID (38 bytes) | phase u32 | start_time f64 | stop flag u8, stop f64
//! | time f64 | vehicle_speed flag u8, f64 | n u32, then per parameter (table order):
//!   type tag u8 (0 Real f64, 1 Integer i32, 2 String u32 length + UTF-8)
//! | simulation flag u8, length u64, Simulation::save_state bytes
//! | checksum: the first 8 bytes of SHA-256 of everything before it
//! ```
//!
//! Parameters are written through the variable table, so the format follows the table and a
//! state can only be read by the FMU with the same GUID. Every malformed input is an error
//! naming the offset and what is wrong; nothing is trusted (lengths are checked before use),
//! and every value read is checked as fmi2Set* checks it.

use super::instance::Snapshot;
use super::variables::{check_real, Access, ParameterValues, VARIABLES};
use crate::model::Simulation;
use fmi2::description::Causality;
use fmi2::{Context, StateReader, StateWriter};

/// The first bytes of a TsdBridge FMU state.
pub const MAGIC: [u8; 8] = *b"TSDFMUS1";

/// Writes the model's part of a snapshot.
pub fn encode(s: &Snapshot, out: &mut StateWriter) {
    out.opt_f64(s.values.vehicle_speed);
    let params: Vec<_> = VARIABLES
        .iter()
        .filter(|v| v.causality() == Causality::Parameter)
        .collect();
    out.u32(params.len() as u32);
    for var in params {
        match var.access {
            Access::RealParam { get, .. } => {
                out.u8(0);
                out.f64(get(&s.values));
            }
            Access::IntParam { get, .. } => {
                out.u8(1);
                out.i32(get(&s.values));
            }
            Access::StringParam { get, .. } => {
                out.u8(2);
                out.str(&get(&s.values));
            }
            _ => unreachable!("filtered to parameters"),
        }
    }
    match &s.simulation {
        None => out.u8(0),
        Some(sim) => {
            out.u8(1);
            out.blob(&sim.save_state());
        }
    }
}

/// Reads the model's part of a serialized state. `ctx` holds the experiment and time read
/// from the state and the instance's resources; `current` is the instance's own simulation:
/// reused (cloned, then restored) when its parameters match, which avoids rebuilding the beam
/// and the road.
pub fn decode(
    r: &mut StateReader,
    ctx: &Context,
    current: Option<&Simulation>,
) -> Result<Snapshot, String> {
    let vehicle_speed = r.opt_f64("vehicle_speed")?;
    if vehicle_speed.is_some_and(|v| !v.is_finite()) {
        return Err("vehicle_speed is not finite".into());
    }
    let mut values = ParameterValues {
        vehicle_speed,
        ..ParameterValues::default()
    };
    let params: Vec<_> = VARIABLES
        .iter()
        .filter(|v| v.causality() == Causality::Parameter)
        .collect();
    let n = r.u32("parameter count")? as usize;
    if n != params.len() {
        return Err(format!("{n} parameters, this FMU has {}", params.len()));
    }
    for var in params {
        let tag = r.u8(var.name)?;
        let bad = |e: crate::model::ParamError| format!("parameter {e}");
        match (var.access, tag) {
            (Access::RealParam { set, .. }, 0) => {
                let v = check_real(var, r.f64(var.name)?).map_err(bad)?;
                set(&mut values, v);
            }
            (Access::IntParam { set, .. }, 1) => {
                let v = r.i32(var.name)?;
                set(&mut values, v).map_err(bad)?;
            }
            (Access::StringParam { set, .. }, 2) => {
                let len = r.u32(var.name)? as usize;
                let text = std::str::from_utf8(r.take(len, var.name)?)
                    .map_err(|_| format!("parameter {} is not UTF-8", var.name))?;
                set(&mut values, text).map_err(bad)?;
            }
            _ => return Err(format!("parameter {}: wrong type tag {tag}", var.name)),
        }
    }
    let simulation = if r.flag("simulation")? {
        let len = r.u64("simulation length")?;
        let len = usize::try_from(len).map_err(|_| "simulation length too large".to_string())?;
        let sim_bytes = r.take(len, "simulation state")?;
        let params = values.to_params(ctx.resources).map_err(|e| e.to_string())?;
        let mut sim = match current {
            Some(s) if *s.params() == params => s.clone(),
            _ => Simulation::new(params).map_err(|e| e.to_string())?,
        };
        sim.restore_state(sim_bytes).map_err(|e| e.to_string())?;
        Some(sim)
    } else {
        None
    };
    check_time(ctx, simulation.as_ref())?;
    Ok(Snapshot { values, simulation })
}

/// The FMU's time is the experiment's start plus the simulation's own time, and a state
/// without a simulation is at the start (the simulation is built at 0 s by the next call that
/// needs it). A state where they disagree would make the next fmi2DoStep advance the model to
/// a time that has nothing to do with the step: found by fuzzing, a start time of -5.7e250 s
/// with a simulation; a time of 2.9e46 s without one, whose first 1 ms step stepped a new
/// simulation from 0 s towards that time, without end.
fn check_time(ctx: &Context, simulation: Option<&Simulation>) -> Result<(), String> {
    let (time, start_time) = (ctx.time, ctx.experiment.start_time);
    let expected = time - start_time;
    let sim_time = simulation.map_or(0.0, Simulation::time);
    // Written so that a NaN difference is a mismatch too.
    let matches = (sim_time - expected).abs() <= 1e-6 + 1e-12 * expected.abs();
    if matches {
        return Ok(());
    }
    let what = match simulation {
        Some(_) => format!("the simulation state is at {sim_time} s"),
        None => "a state without a simulation is at the start time".to_string(),
    };
    Err(format!(
        "time {time} s minus start time {start_time} s is {expected} s, but {what}"
    ))
}

#[cfg(test)]
mod tests {
    use super::super::instance::TsdBridge;
    use super::*;
    use crate::model::RoadKind;
    use fmi2::logger::Logger;
    use fmi2::state::{self, Stored};
    use fmi2::{Experiment, Model, Phase};

    fn stored(
        values: ParameterValues,
        simulation: Option<Simulation>,
        time: f64,
    ) -> Stored<Snapshot> {
        Stored {
            phase: Phase::StepComplete,
            experiment: Experiment {
                start_time: 1.5,
                stop_time: Some(9.0),
            },
            time,
            model: Snapshot { values, simulation },
        }
    }

    fn decode_bytes(bytes: &[u8]) -> Result<Stored<Snapshot>, String> {
        let logger = Logger::silent();
        let mut ctx = Context::detached(Phase::Instantiated, &logger);
        let current = TsdBridge::instantiate(&mut ctx).map_err(|e| e.message)?;
        state::decode::<TsdBridge>(bytes, &current, &mut ctx)
    }

    /// Parameters only (no simulation): cheap enough for Miri (`cargo xtask miri`).
    #[test]
    fn parameters_round_trip_and_every_flipped_or_cut_byte_is_an_error() {
        let mut values = ParameterValues {
            vehicle_speed: Some(17.5),
            snr: 75.0,
            ..ParameterValues::default()
        };
        values.params.damage = 0.3;
        values.params.elements = 8;
        let s = stored(values, None, 1.5);
        let bytes = state::encode::<TsdBridge>(&s);
        let back = decode_bytes(&bytes).unwrap();
        assert_eq!(back.model.values, s.model.values);
        assert_eq!(
            (back.phase, back.experiment, back.time),
            (s.phase, s.experiment, s.time)
        );
        assert!(back.model.simulation.is_none());
        for i in (0..bytes.len()).step_by(7) {
            let mut b = bytes.clone();
            b[i] ^= 0x20;
            assert!(decode_bytes(&b).is_err(), "byte {i} flipped was accepted");
        }
        for n in [0, 8, 46, bytes.len() / 2, bytes.len() - 1] {
            assert!(
                decode_bytes(&bytes[..n]).is_err(),
                "cut at {n} was accepted"
            );
        }
    }

    /// With a simulation part: a short crossing on a smooth road restores to the same time
    /// and outputs, and continues identically.
    #[test]
    #[cfg_attr(miri, ignore)]
    fn a_simulation_round_trips_and_continues_identically() {
        let mut values = ParameterValues::default();
        values.params.road = RoadKind::Smooth;
        values.road = "smooth".into();
        values.params.elements = 4;
        let mut sim = Simulation::new(values.params.clone()).unwrap();
        for _ in 0..25 {
            sim.step();
        }
        let time = 1.5 + sim.time();
        let s = stored(values, Some(sim.clone()), time);
        let back = decode_bytes(&state::encode::<TsdBridge>(&s)).unwrap();
        let mut restored = back.model.simulation.expect("a simulation");
        assert_eq!(restored.time(), sim.time());
        for _ in 0..10 {
            sim.step();
            restored.step();
            assert_eq!(
                format!("{:?}", restored.outputs()),
                format!("{:?}", sim.outputs())
            );
        }
    }
}
