//! The campaign CSV: one row per crossing.

use super::{youngs_factor, Row};
use fmu::model::Noise;
use std::fmt::Write as _;

/// The campaign CSV header. The last four columns: the condition's crack position (m) and
/// E spread (relative), and E / E0 of the crossing and of its reference ([`youngs_factor`]).
pub const CSV_HEADER: &str = "index,sensors,speed,snr,noise_std,run,damage,seed,reference_seed,\
rms_curvature,rms_curvature_no_pitch,rms_kurtosis,peak_x_curvature,peak_x_curvature_no_pitch,\
peak_x_kurtosis,crack_position,youngs_sigma,youngs_factor,reference_youngs_factor";

/// One CSV line (no newline). Floats round-trip; empty fields where an indicator is absent.
pub fn csv_row(r: &Row) -> String {
    let mut s = format!(
        "{},{},{:?},{},{},{},{:?},{},{}",
        r.index,
        r.condition.sensors.count(),
        r.condition.speed,
        match r.condition.noise {
            Noise::SnrDb(v) => format!("{v:?}"),
            _ => "none".to_owned(),
        },
        match r.condition.noise {
            Noise::Std(v) => format!("{v:?}"),
            _ => String::new(),
        },
        r.run,
        r.damage,
        r.seed,
        r.reference_seed
    );
    for c in &r.comparison {
        s.push(',');
        if let Some(c) = c {
            let _ = write!(s, "{:?}", c.rms);
        }
    }
    for c in &r.comparison {
        s.push(',');
        if let Some(c) = c {
            let _ = write!(s, "{:?}", c.peak_x);
        }
    }
    let sigma = r.condition.youngs_sigma;
    let _ = write!(
        s,
        ",{:?},{:?},{:?},{:?}",
        r.condition.crack_position,
        sigma,
        youngs_factor(r.seed, sigma),
        youngs_factor(r.reference_seed, sigma)
    );
    s
}
