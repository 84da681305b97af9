//! One crossing through firmware-core, in-process: the model (`fmu::model`) simulates a healthy
//! and a 30 % cracked bridge crossed by the 5-sensor TSD, every 1 ms sample becomes a
//! firmware-core `Frame` and goes through `firmware_core::Processor` (the code that runs on
//! the vehicle, via `harness_core::processing`), and the filtered indicators of the two
//! crossings are compared.
//!
//!     cargo run --release -p harness-core --example one_crossing
//!
//! Same road, same vehicle, same seed: the only difference between the crossings is the crack
//! (Sinha, crack depth 0.3 d at 13.5 m from the left support). The example exits with an error
//! if the kurtosis difference does not peak within 1.5 m of the crack.

use firmware_core::Indicator;
use fmu::model::{Params, SensorLayout};
use harness_core::engine::{RecordedOutputs, Runner};
use harness_core::processing::{self, Stage, Trace};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let healthy = Params {
        sensors: SensorLayout::Five,
        ..Params::default() // the paper scenario: 20 m/s, ISO road, 1 kHz, no noise
    };
    let damaged = Params {
        damage: 0.3,
        ..healthy.clone()
    };
    let mut runner = Runner::InProcess;
    let reference = processing::process_crossing(&mut runner, &healthy, RecordedOutputs::Firmware)?;
    let cracked = processing::process_crossing(&mut runner, &damaged, RecordedOutputs::Firmware)?;
    let delay = processing::filter_group_delay_samples();
    println!(
        "{} frames per crossing ({:.3} s at 1 kHz); Butterworth group delay {delay:.2} samples",
        cracked.firmware.len(),
        (cracked.firmware.len() - 1) as f64 * damaged.dt
    );
    let delay = delay.round() as usize;
    for indicator in [Indicator::CurvatureNoPitch, Indicator::Kurtosis] {
        let (x, v) = peak_on_bridge(&cracked, indicator, delay);
        let c = processing::compare(&cracked, &reference, indicator, delay)?;
        println!(
            "{:<18} damaged: peak |filtered| {:.3} um at {x:.2} m; damaged - healthy: RMS {:.3} um, peak at {:.2} m",
            indicator.name(),
            v * 1e6,
            c.rms * 1e6,
            c.peak_x
        );
        if indicator == Indicator::Kurtosis && (c.peak_x - damaged.crack_position).abs() > 1.5 {
            return Err(format!(
                "kurtosis difference peaks at {:.2} m, crack at {} m",
                c.peak_x, damaged.crack_position
            )
            .into());
        }
    }
    println!("crack at {} m", damaged.crack_position);
    Ok(())
}

/// Largest |filtered indicator| on the bridge and where (m from the left support).
fn peak_on_bridge(trace: &Trace, indicator: Indicator, delay: usize) -> (f64, f64) {
    let s = trace.series(indicator, Stage::Filtered, delay);
    s.x.iter()
        .zip(&s.value)
        .filter(|(x, _)| (0.0..=trace.params.span).contains(*x))
        .map(|(&x, &v)| (x, v.abs()))
        .fold(
            (f64::NAN, -1.0),
            |best, p| if p.1 > best.1 { p } else { best },
        )
}
