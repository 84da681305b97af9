//! The bridge model's part of a serialized FMU state (`fmi2SerializeFMUstate`), written with
//! the layer's [`StateWriter`] inside the layer's frame ([`fmi2::state`]: magic, GUID, phase,
//! experiment, time, ..., SHA-256 checksum), little-endian:
//!
//! ```text
//! vehicle_speed flag u8, f64
//! | parameters (the layer's table codec, fmi2::variables::Table::encode_parameters):
//!   n u32, then per parameter (table order) type tag u8 (0 Real f64, 1 Integer i32,
//!   2 String u32 length + UTF-8) and value
//! | simulation flag u8, then the Simulation's DynamicState: beam DOFs n u32, t_origin f64,
//!   steps u64, x_front f64, speed f64, beam_active u8, vehicle u, v, a (4 f64 each),
//!   beam u, v, a (n f64 each), per noise stream: stream u64, word position u128,
//!   the current sample (t, x_front, bounce, pitch, w_mid, pitch_measured, axle x 2,
//!   force x 2, h x 5, road x 5, bridge x 5 as f64; h_counts x 5, pitch_counts,
//!   odometer_counts as i32)
//! ```
//!
//! The GUID in the frame ties a state to this FMU and version (the table, hence the
//! parameters' order and types, is part of it); the simulation is rebuilt from the state's own
//! parameters, so its part needs no tag of its own. Every malformed input is an error naming
//! the offset and what is wrong; nothing is trusted (lengths are checked before use), every
//! parameter goes through its fmi2Set* check, every Real of the simulation must be finite and
//! the beam size must be the one the parameters build.

use super::instance::{Caches, Snapshot};
use super::variables::{ParameterValues, VARIABLES};
use crate::model::{DynamicState, Outputs, Simulation};
use fmi2::{Context, StateReader, StateWriter};
use std::cell::RefCell;

/// The first bytes of a TsdBridge FMU state.
pub const MAGIC: [u8; 8] = *b"TSDFMUS1";

/// Writes the model's part of a snapshot.
pub fn encode(s: &Snapshot, out: &mut StateWriter) {
    out.opt_f64(s.values.vehicle_speed);
    VARIABLES.encode_parameters(&s.values, out);
    match &s.simulation {
        None => out.flag(false),
        Some(sim) => {
            out.flag(true);
            encode_dynamic(&sim.dynamic_state(), out);
        }
    }
}

fn encode_dynamic(d: &DynamicState, out: &mut StateWriter) {
    out.u32(d.beam[0].len() as u32);
    out.f64(d.t_origin);
    out.u64(d.steps_since_origin);
    out.f64(d.x_front);
    out.f64(d.speed);
    out.flag(d.beam_active);
    d.vehicle.iter().for_each(|v| out.f64s(v));
    d.beam.iter().for_each(|v| out.f64s(v));
    for &(stream, word_pos) in &d.noise {
        out.u64(stream);
        out.u128(word_pos);
    }
    let o = &d.outputs;
    out.f64s(&[o.t, o.x_front, o.bounce, o.pitch, o.w_mid, o.pitch_measured]);
    for a in [&o.axle[..], &o.force, &o.h, &o.road, &o.bridge] {
        out.f64s(a);
    }
    for &c in o
        .h_counts
        .iter()
        .chain([&o.pitch_counts, &o.odometer_counts])
    {
        out.i32(c);
    }
}

/// Reads a [`DynamicState`] for `sim` (its beam size and noise streams).
fn decode_dynamic(r: &mut StateReader, sim: &Simulation) -> Result<DynamicState, String> {
    let at = r.offset();
    let n = r.u32("beam DOFs")? as usize;
    if n != sim.beam_dofs() {
        return Err(format!(
            "byte {at}: the state has {n} beam DOFs, its parameters build {}",
            sim.beam_dofs()
        ));
    }
    let t_origin = r.finite_f64("t_origin")?;
    let steps_since_origin = r.u64("steps")?;
    let x_front = r.finite_f64("x_front")?;
    let speed = r.finite_f64("speed")?;
    let beam_active = r.flag("beam_active")?;
    let mut vehicle = [[0.0; 4]; 3];
    for v in &mut vehicle {
        r.finite_f64s(v, "vehicle state")?;
    }
    let mut beam = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    for v in &mut beam {
        r.finite_f64s(v, "beam state")?;
    }
    let noise = (0..sim.noise_channels())
        .map(|_| Ok((r.u64("noise stream")?, r.u128("noise position")?)))
        .collect::<Result<Vec<_>, String>>()?;
    let mut o = Outputs::default();
    for v in [
        &mut o.t,
        &mut o.x_front,
        &mut o.bounce,
        &mut o.pitch,
        &mut o.w_mid,
        &mut o.pitch_measured,
    ] {
        *v = r.finite_f64("output")?;
    }
    for a in [
        &mut o.axle[..],
        &mut o.force,
        &mut o.h,
        &mut o.road,
        &mut o.bridge,
    ] {
        r.finite_f64s(a, "output")?;
    }
    for c in o.h_counts.iter_mut() {
        *c = r.i32("h_counts")?;
    }
    o.pitch_counts = r.i32("pitch_counts")?;
    o.odometer_counts = r.i32("odometer_counts")?;
    Ok(DynamicState {
        t_origin,
        steps_since_origin,
        x_front,
        speed,
        beam_active,
        vehicle,
        beam,
        noise,
        outputs: o,
    })
}

/// Reads the model's part of a serialized state. `ctx` holds the experiment and time read
/// from the state and the instance's resources; `current` is the instance's own simulation:
/// reused (cloned, then given the state) when its parameters match, which avoids rebuilding
/// the beam and the road; otherwise the simulation is built with the instance's `caches`
/// (no new pre-run for an SNR physics the instance ran before).
pub fn decode(
    r: &mut StateReader,
    ctx: &Context,
    current: Option<&Simulation>,
    caches: &RefCell<Caches>,
) -> Result<Snapshot, String> {
    let vehicle_speed = r.opt_f64("vehicle_speed")?;
    if vehicle_speed.is_some_and(|v| !v.is_finite()) {
        return Err("vehicle_speed is not finite".into());
    }
    let mut values = ParameterValues::default();
    VARIABLES.decode_parameters(r, &mut values)?;
    values.vehicle_speed = vehicle_speed;
    let simulation = if r.flag("simulation")? {
        let params = values.to_params(ctx.resources).map_err(|e| e.to_string())?;
        let mut sim = match current {
            Some(s) if *s.params() == params => s.clone(),
            _ => caches
                .borrow_mut()
                .simulation(params)
                .map_err(|e| e.to_string())?,
        };
        let dynamic = decode_dynamic(r, &sim)?;
        sim.set_dynamic_state(dynamic).map_err(|e| e.to_string())?;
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

    /// The model's part alone (behind the layer's checksum): random byte changes, cuts and
    /// foreign bytes are errors or accepted states, never a panic; a changed beam size or a
    /// non-finite value is refused.
    #[test]
    #[cfg_attr(miri, ignore)]
    fn random_corruptions_of_the_model_part_never_panic() {
        use rand::{Rng, SeedableRng};
        let mut values = ParameterValues::default();
        values.params.road = RoadKind::Smooth;
        values.road = "smooth".into();
        values.params.elements = 4;
        values.params.noise = crate::model::Noise::Std(2e-6);
        values.noise_std = 2e-6;
        let mut sim = Simulation::new(values.to_params(None).unwrap()).unwrap();
        sim.advance_to(0.05).unwrap();
        let logger = Logger::silent();
        let mut ctx = Context::detached(Phase::StepComplete, &logger);
        ctx.time = sim.time();
        let mut w = StateWriter::default();
        encode(
            &Snapshot {
                values,
                simulation: Some(sim.clone()),
            },
            &mut w,
        );
        let good = w.into_bytes();
        let back = decode(
            &mut StateReader::new(&good),
            &ctx,
            Some(&sim),
            &Default::default(),
        )
        .unwrap();
        assert_eq!(
            back.simulation.unwrap().dynamic_state(),
            sim.dynamic_state()
        );
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..300 {
            let mut bytes = good.clone();
            match rng.random_range(0..3) {
                0 => {
                    let i = rng.random_range(0..bytes.len());
                    bytes[i] = rng.random();
                }
                1 => bytes.truncate(rng.random_range(0..bytes.len())),
                _ => {
                    bytes = (0..rng.random_range(0..2 * good.len()))
                        .map(|_| rng.random())
                        .collect()
                }
            }
            let _ = decode(
                &mut StateReader::new(&bytes),
                &ctx,
                Some(&sim),
                &Default::default(),
            );
        }
        // The beam size follows the parameters; the first beam DOF count is after the
        // simulation flag.
        let dofs_at = good.len() - simulation_part_len(&sim);
        let mut other = good.clone();
        other[dofs_at] ^= 1;
        let e = decode(
            &mut StateReader::new(&other),
            &ctx,
            Some(&sim),
            &Default::default(),
        )
        .err()
        .unwrap();
        assert!(e.contains("beam DOFs"), "{e}");
        let mut nan = good.clone();
        nan[dofs_at + 4..dofs_at + 12].copy_from_slice(&f64::NAN.to_le_bytes());
        let e = decode(
            &mut StateReader::new(&nan),
            &ctx,
            Some(&sim),
            &Default::default(),
        )
        .err()
        .unwrap();
        assert!(e.contains("not finite"), "{e}");
    }

    /// The committed fuzz seeds are states of this format (`fuzz/examples/state_seeds.rs`,
    /// first byte the fuzz mode): the real runs restore, the two found inputs of an
    /// instantiated instance moved to StepComplete at 2.9e46 s / 5.2e96 s are refused for
    /// their time.
    #[test]
    #[cfg_attr(miri, ignore)]
    fn the_fuzz_seeds_are_states_of_this_format() {
        let seeds = concat!(env!("CARGO_MANIFEST_DIR"), "/../fuzz/seeds/state_bytes/");
        let read = |name: &str| std::fs::read(format!("{seeds}{name}.bin")).unwrap();
        for name in ["instantiated", "smooth_20_steps"] {
            let back = decode_bytes(&read(name)[1..]).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(back.model.simulation.is_some(), name != "instantiated");
        }
        for name in [
            "no_simulation_at_2.9e46_s_endless_first_step",
            "no_simulation_at_5.2e96_s_endless_first_step",
        ] {
            let e = decode_bytes(&read(name)[1..]).err().unwrap();
            assert!(
                e.contains("without a simulation is at the start time"),
                "{name}: {e}"
            );
        }
    }

    fn simulation_part_len(sim: &Simulation) -> usize {
        let mut w = StateWriter::default();
        encode_dynamic(&sim.dynamic_state(), &mut w);
        w.into_bytes().len()
    }
}
