//! Byte format of a serialized FMU state (`fmi2SerializeFMUstate`), little-endian:
//!
//! ```text
//! magic "TSDFMUS1" | GUID (38 bytes) | phase u32 | start_time f64 | stop flag u8, stop f64
//! | time f64 | vehicle_speed flag u8, f64 | n u32, then per parameter (table order):
//!   type tag u8 (0 Real f64, 1 Integer i32, 2 String u32 length + UTF-8)
//! | simulation flag u8, length u64, Simulation::save_state bytes
//! | checksum: the first 8 bytes of SHA-256 of everything before it
//! ```
//!
//! The checksum rejects corrupted bytes before any value reaches the model.
//!
//! Parameters are written through the variable table, so the format follows the table and a
//! state can only be read by the FMU with the same GUID. Every malformed input is an error
//! naming the offset and what is wrong; nothing is trusted (lengths are checked before use).

use super::instance::{Experiment, Snapshot};
use super::model_description::guid;
use super::state_machine::Phase;
use super::variables::{check_real, Access, Causality, Config, VARIABLES};
use crate::model::Simulation;
use sha2::{Digest, Sha256};
use std::path::Path;

const MAGIC: &[u8; 8] = b"TSDFMUS1";

/// Serializes a snapshot.
pub fn encode(s: &Snapshot) -> Vec<u8> {
    let mut out = Vec::with_capacity(4096);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(guid().as_bytes());
    out.extend_from_slice(&(s.phase as u32).to_le_bytes());
    out.extend_from_slice(&s.experiment.start_time.to_le_bytes());
    put_opt(&mut out, s.experiment.stop_time);
    out.extend_from_slice(&s.time.to_le_bytes());
    put_opt(&mut out, s.config.vehicle_speed);
    let params: Vec<_> = VARIABLES
        .iter()
        .filter(|v| v.causality() == Causality::Parameter)
        .collect();
    out.extend_from_slice(&(params.len() as u32).to_le_bytes());
    for var in params {
        match var.access {
            Access::RealParam { get, .. } => {
                out.push(0);
                out.extend_from_slice(&get(&s.config).to_le_bytes());
            }
            Access::IntParam { get, .. } => {
                out.push(1);
                out.extend_from_slice(&get(&s.config).to_le_bytes());
            }
            Access::StringParam { get, .. } => {
                let text = get(&s.config);
                out.push(2);
                out.extend_from_slice(&(text.len() as u32).to_le_bytes());
                out.extend_from_slice(text.as_bytes());
            }
            _ => unreachable!("filtered to parameters"),
        }
    }
    match &s.simulation {
        None => out.push(0),
        Some(sim) => {
            let bytes = sim.save_state();
            out.push(1);
            out.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
            out.extend_from_slice(&bytes);
        }
    }
    let sum = checksum(&out);
    out.extend_from_slice(&sum);
    out
}

fn checksum(bytes: &[u8]) -> [u8; 8] {
    Sha256::digest(bytes)[..8].try_into().expect("8 bytes")
}

fn put_opt(out: &mut Vec<u8>, v: Option<f64>) {
    out.push(v.is_some() as u8);
    out.extend_from_slice(&v.unwrap_or(0.0).to_le_bytes());
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|e| *e <= self.bytes.len());
        match end {
            Some(end) => {
                let s = &self.bytes[self.at..end];
                self.at = end;
                Ok(s)
            }
            None => Err(format!(
                "truncated at byte {} reading {what} ({n} bytes, {} left)",
                self.at,
                self.bytes.len() - self.at
            )),
        }
    }
    fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take(1, what)?[0])
    }
    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4, what)?.try_into().unwrap()))
    }
    fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8, what)?.try_into().unwrap()))
    }
    fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take(8, what)?.try_into().unwrap()))
    }
    fn flag(&mut self, what: &str) -> Result<bool, String> {
        match self.u8(what)? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!(
                "byte {}: {what} flag is {b}, not 0 or 1",
                self.at - 1
            )),
        }
    }
    fn opt(&mut self, what: &str) -> Result<Option<f64>, String> {
        let present = self.flag(what)?;
        let v = self.f64(what)?;
        Ok(present.then_some(v))
    }
}

/// Reads a serialized state. `current` is the instance's own simulation: reused (cloned, then
/// restored) when its parameters match, which avoids rebuilding the beam and the road.
pub fn decode(
    bytes: &[u8],
    resources: Option<&Path>,
    current: Option<&Simulation>,
) -> Result<Snapshot, String> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not a TsdBridge FMU state (bad magic bytes)".into());
    }
    if bytes.len() < MAGIC.len() + 8 {
        return Err(format!("truncated: {} bytes", bytes.len()));
    }
    let (bytes, sum) = bytes.split_at(bytes.len() - 8);
    if checksum(bytes) != sum {
        return Err("checksum mismatch (corrupted or truncated bytes)".into());
    }
    let mut r = Reader {
        bytes,
        at: MAGIC.len(),
    };
    let g = r.take(guid().len(), "GUID")?;
    if g != guid().as_bytes() {
        return Err(format!(
            "the state was saved by another FMU or version (GUID {}, this FMU is {})",
            String::from_utf8_lossy(g),
            guid()
        ));
    }
    let phase_bits = r.u32("phase")?;
    let phase = Phase::from_bits(phase_bits)
        .filter(|p| *p != Phase::Fatal)
        .ok_or_else(|| format!("phase {phase_bits:#x} is not a restorable phase"))?;
    let start_time = r.f64("start time")?;
    let stop_time = r.opt("stop time")?;
    let time = r.f64("time")?;
    let vehicle_speed = r.opt("vehicle_speed")?;
    for (what, v) in [
        ("start time", Some(start_time)),
        ("time", Some(time)),
        ("stop time", stop_time),
        ("vehicle_speed", vehicle_speed),
    ] {
        if v.is_some_and(|v| !v.is_finite()) {
            return Err(format!("{what} is not finite"));
        }
    }
    let mut config = Config {
        vehicle_speed,
        ..Config::default()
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
                set(&mut config, v);
            }
            (Access::IntParam { set, .. }, 1) => {
                let v = i32::from_le_bytes(r.take(4, var.name)?.try_into().unwrap());
                set(&mut config, v).map_err(bad)?;
            }
            (Access::StringParam { set, .. }, 2) => {
                let len = r.u32(var.name)? as usize;
                let text = std::str::from_utf8(r.take(len, var.name)?)
                    .map_err(|_| format!("parameter {} is not UTF-8", var.name))?;
                set(&mut config, text).map_err(bad)?;
            }
            _ => return Err(format!("parameter {}: wrong type tag {tag}", var.name)),
        }
    }
    let simulation = if r.flag("simulation")? {
        let len = r.u64("simulation length")?;
        let len = usize::try_from(len).map_err(|_| "simulation length too large".to_string())?;
        let sim_bytes = r.take(len, "simulation state")?;
        let params = config.to_params(resources).map_err(|e| e.to_string())?;
        let mut sim = match current {
            Some(s) if *s.params() == params => s.clone(),
            _ => Simulation::new(params).map_err(|e| e.to_string())?,
        };
        sim.restore_state(sim_bytes).map_err(|e| e.to_string())?;
        // The FMU's time is the experiment's start plus the simulation's own time: a state
        // where they disagree would make the next fmi2DoStep advance the model to a time
        // that has nothing to do with the step (found by fuzzing: start time -5.7e250 s).
        let expected = time - start_time;
        if !((sim.time() - expected).abs() <= 1e-6 + 1e-12 * expected.abs()) {
            return Err(format!(
                "time {time} s minus start time {start_time} s is {expected} s, but the \
                 simulation state is at {} s",
                sim.time()
            ));
        }
        Some(sim)
    } else {
        None
    };
    if r.at != bytes.len() {
        return Err(format!(
            "{} trailing bytes after the state",
            bytes.len() - r.at
        ));
    }
    Ok(Snapshot {
        phase,
        config,
        experiment: Experiment {
            start_time,
            stop_time,
        },
        time,
        simulation,
    })
}
