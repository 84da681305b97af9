//! `cargo xtask golden`: (re)generates the golden vectors under tests/golden/ and their
//! expected output-stream hashes.
//!
//! - `engine5`: a real crossing recorded with the engine (`fmu::model::Simulation::run`): the
//!   paper scenario with 5 sensors, damage 0.3, SNR 75 dB (its FMU Integer outputs).
//! - `crossing5`, `crossing3`: synthetic crossings from `firmware_core::synthetic` (reading
//!   model with road, bounce, pitch, static bridge with a 30 % Sinha crack, 5 um noise),
//!   perturbed so every firmware path is exercised: a gentle acceleration (non-integer shifts:
//!   cubic interpolation), a 3-frame dropout, one invalid reading.
use crate::util::{root, Result};
use firmware_core::frame::SENSOR_INVALID;
use firmware_core::golden;
use firmware_core::synthetic::Scenario;
use firmware_core::Frame;

/// Golden vector names (files `tests/golden/NAME.bin` and `NAME.hashes`).
pub const NAMES: [&str; 3] = ["engine5", "crossing5", "crossing3"];

/// The engine's crossing as frames (seq = sample index).
fn engine_frames() -> Result<Vec<Frame>> {
    use fmu::model::{Noise, Params, SensorLayout, Simulation};
    let params = Params {
        damage: 0.3,
        noise: Noise::SnrDb(75.0),
        sensors: SensorLayout::Five,
        ..Params::default()
    };
    let record = Simulation::run(params).map_err(|e| format!("engine: {e}"))?;
    Ok(record
        .iter()
        .enumerate()
        .map(|(k, o)| Frame {
            seq: k as u32,
            h_counts: o.h_counts,
            pitch_counts: o.pitch_counts,
            odometer_counts: o.odometer_counts,
        })
        .collect())
}

fn frames(name: &str) -> Result<Vec<Frame>> {
    if name == "engine5" {
        return engine_frames();
    }
    let n = if name == "crossing5" { 5 } else { 3 };
    let sc = Scenario {
        sensor_count: n,
        spacing_m: if n == 5 { 1.0 } else { 2.0 },
        speed_m_s: 18.0,
        acceleration_m_s2: 0.8,
        frames: 3000,
        start_x_m: -25.0,
        ..Scenario::paper_crossing()
    };
    let mut f = sc.frames();
    f.drain(1500..1503);
    f[2000].h_counts[n - 1] = SENSOR_INVALID;
    Ok(f)
}

/// Writes every golden vector and its hashes.
pub fn run(args: &[String]) -> Result {
    if !args.is_empty() {
        return Err("usage: cargo xtask golden".into());
    }
    let dir = root().join("tests/golden");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for name in NAMES {
        let f = frames(name)?;
        let n = if name == "crossing3" { 3 } else { 5 };
        let bytes = golden::encode(n, &f);
        let text = golden::hash_text(&bytes)?;
        for (ext, data) in [("bin", bytes.as_slice()), ("hashes", text.as_bytes())] {
            let path = dir.join(format!("{name}.{ext}"));
            std::fs::write(&path, data)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}
