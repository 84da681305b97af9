//! `tsd simulate`: one crossing as CSV.
//!
//! Columns `t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1..hN,road1..roadN,
//! bridge1..bridgeN` (SI units, meaning and signs in fmu/src/model/mod.rs), one row per time
//! step from t = 0, written by the model's own [`Outputs::csv_header`] /
//! [`Outputs::write_csv_row`]. With `--processed` the firmware outputs of each sample follow
//! ([`crate::processed`]: sample k pushed as frame k through firmware-core's `Processor`, the
//! names of TsdProcessor.fmu's outputs). Floats are printed with Rust's shortest round-trip
//! formatting, so parsing a value gives back the exact f64.

use crate::engine::{Engine, HarnessError, RecordedOutputs};
use crate::processed::{self, ProcessedOutputs};
use firmware_core::FilterVariant;
use fmu::model::{Outputs, Params};
use std::io::Write;

/// Writes one crossing of `params` as CSV to `out`; with `processed` the firmware outputs
/// (filter variant `Filter`) are appended to every row.
pub fn write_csv(
    engine: &Engine,
    params: &Params,
    processed: Option<FilterVariant>,
    mut out: &mut dyn Write,
) -> Result<(), HarnessError> {
    let n = params.sensors.count();
    let io = |e: std::io::Error| HarnessError::Runtime(format!("cannot write the CSV: {e}"));
    let mut processor = processed
        .map(|f| ProcessedOutputs::new(params, f))
        .transpose()?;
    match &processor {
        Some(_) => writeln!(out, "{},{}", Outputs::csv_header(n), processed::header()),
        None => writeln!(out, "{}", Outputs::csv_header(n)),
    }
    .map_err(io)?;
    let mut runner = engine.runner("tsd-simulate")?;
    let mut failure: Option<std::io::Error> = None;
    let mut line = Vec::new();
    runner.run(params, RecordedOutputs::All, &mut |o| {
        if failure.is_some() {
            return;
        }
        let written = match processor.as_mut() {
            None => o.write_csv_row(&mut out),
            Some(p) => {
                line.clear();
                o.write_csv_row(&mut line).expect("writing to a Vec");
                line.pop(); // the newline
                for v in p.push(o) {
                    line.push(b',');
                    line.extend_from_slice(v.text().as_bytes());
                }
                line.push(b'\n');
                out.write_all(&line)
            }
        };
        if let Err(e) = written {
            failure = Some(e);
        }
    })?;
    // A closed pipe (`tsd simulate | head`) is the reader's choice, not an error.
    let quiet_pipe = |r: std::io::Result<()>| match r {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other.map_err(io),
    };
    if let Some(e) = failure {
        return quiet_pipe(Err(e));
    }
    quiet_pipe(out.flush())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_lists_sensor_columns() {
        assert_eq!(
            Outputs::csv_header(3),
            "t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1,h2,h3,road1,road2,road3,\
             bridge1,bridge2,bridge3"
        );
        assert_eq!(Outputs::csv_header(5).split(',').count(), 24);
    }

    #[test]
    fn rows_round_trip() {
        let o = Outputs {
            t: 0.1,
            x_front: -98.0,
            pitch: 1.0 / 3.0,
            h: [0.5000013, 1e-20, 0.0, 0.0, 0.0],
            n_sensors: 3,
            ..Outputs::default()
        };
        let mut line = Vec::new();
        o.write_csv_row(&mut line).unwrap();
        let line = String::from_utf8(line).unwrap();
        let back: Vec<f64> = line
            .trim_end()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(back.len(), 18);
        assert_eq!(back[0], 0.1);
        assert_eq!(back[3], 1.0 / 3.0);
        assert_eq!(back[9], 0.5000013);
        assert_eq!(back[10], 1e-20);
    }

    #[test]
    fn processed_columns_are_the_paper_path_outputs() {
        use crate::processing::process_crossing;
        use firmware_core::Indicator;
        let params = Params {
            damage: 0.3,
            sensors: fmu::model::SensorLayout::Five,
            noise: fmu::model::Noise::SnrDb(75.0),
            approach_length: 10.0,
            ..Params::default()
        };
        let engine = Engine::InProcess;
        let trace = process_crossing(
            &mut engine.runner("t").unwrap(),
            &params,
            RecordedOutputs::All,
        )
        .unwrap();
        for filter in [FilterVariant::Q31, FilterVariant::F32] {
            let mut csv = Vec::new();
            write_csv(&engine, &params, Some(filter), &mut csv).unwrap();
            let text = String::from_utf8(csv).unwrap();
            let mut lines = text.lines();
            let header: Vec<&str> = lines.next().unwrap().split(',').collect();
            let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
            let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
            assert_eq!(rows.len(), trace.firmware.len());
            let mut valid = 0;
            for (k, (row, out)) in rows.iter().zip(&trace.firmware).enumerate() {
                for i in Indicator::ALL {
                    let raw: f64 = row[col(&format!("{}_raw", i.name()))].parse().unwrap();
                    let filtered: f64 =
                        row[col(&format!("{}_filtered", i.name()))].parse().unwrap();
                    assert_eq!(raw.to_bits(), out.raw_m(i).to_bits(), "row {k}");
                    assert_eq!(filtered.to_bits(), out.filtered_m(i, filter).to_bits());
                }
                assert_eq!(row[col("status")], out.status.to_string());
                assert_eq!(row[col("frame_count")], (k + 1).to_string());
                let travelled: f64 = row[col("travelled")].parse().unwrap();
                assert_eq!(travelled, out.travelled_m());
                valid += out.is_valid(Indicator::Kurtosis) as usize;
            }
            // Most of the crossing is processed (warm-up: the first 2 m of travel).
            assert!(valid > rows.len() * 3 / 4, "{valid} of {}", rows.len());
        }
    }
}
