//! `tsd simulate`: one crossing as CSV.
//!
//! Columns `t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1..hN,road1..roadN,
//! bridge1..bridgeN` (SI units, meaning and signs in fmu/src/model/mod.rs), one row per time
//! step from t = 0, written by the model's own [`Outputs::csv_header`] /
//! [`Outputs::write_csv_row`]. Floats are printed with Rust's shortest round-trip formatting,
//! so parsing a value gives back the exact f64.

use crate::cli::SimulateArgs;
use crate::engine::{self, Engine, EngineChoice, HarnessError, RecordedOutputs};
use fmu::model::{Outputs, Params};
use std::io::Write;

/// Writes one crossing of `params` as CSV to `out`.
pub fn write_csv(
    engine: &Engine,
    params: &Params,
    mut out: &mut dyn Write,
) -> Result<(), HarnessError> {
    let n = params.sensors.count();
    let io = |e: std::io::Error| HarnessError::Runtime(format!("cannot write the CSV: {e}"));
    writeln!(out, "{}", Outputs::csv_header(n)).map_err(io)?;
    let mut runner = engine.runner("tsd-simulate")?;
    let mut failure: Option<std::io::Error> = None;
    runner.run(params, RecordedOutputs::All, &mut |o| {
        if failure.is_none() {
            if let Err(e) = o.write_csv_row(&mut out) {
                failure = Some(e);
            }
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

/// `tsd simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), HarnessError> {
    let params = args.model.apply(&Params::default());
    engine::validate(&params)?;
    let engine = Engine::load(&EngineChoice::from_cli(
        args.engine.fmu.clone(),
        args.engine.in_process,
    ))?;
    match &args.out {
        Some(path) => {
            let file = std::fs::File::create(path).map_err(|e| {
                HarnessError::Usage(format!("--out {}: cannot create: {e}", path.display()))
            })?;
            write_csv(&engine, &params, &mut std::io::BufWriter::new(file))
        }
        None => {
            let stdout = std::io::stdout();
            write_csv(
                &engine,
                &params,
                &mut std::io::BufWriter::new(stdout.lock()),
            )
        }
    }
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
}
