//! `tsd simulate`: one crossing as CSV.
//!
//! Columns `t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1..hN,road1..roadN,
//! bridge1..bridgeN` (SI units, meaning and signs in fmu/src/model/mod.rs), one row per time
//! step from t = 0. Floats are printed with Rust's shortest round-trip formatting, so parsing
//! a value gives back the exact f64.

use crate::cli::SimulateArgs;
use crate::engine::{self, Channels, Engine, EngineChoice, HarnessError};
use fmu::model::{Outputs, Params};
use std::io::Write;

/// The CSV header for `n` sensors.
pub fn header(n: usize) -> String {
    let mut cols: Vec<String> = [
        "t", "x_front", "bounce", "pitch", "axle1", "axle2", "force1", "force2", "w_mid",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for prefix in ["h", "road", "bridge"] {
        cols.extend((1..=n).map(|i| format!("{prefix}{i}")));
    }
    cols.join(",")
}

/// One CSV row (no newline).
pub fn row(o: &Outputs, n: usize) -> String {
    use std::fmt::Write as _;
    let mut s = String::with_capacity(32 * (9 + 3 * n));
    let scalars = [
        o.t, o.x_front, o.bounce, o.pitch, o.axle[0], o.axle[1], o.force[0], o.force[1], o.w_mid,
    ];
    for (i, v) in scalars
        .iter()
        .chain(&o.h[..n])
        .chain(&o.road[..n])
        .chain(&o.bridge[..n])
        .enumerate()
    {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "{v:?}");
    }
    s
}

/// Writes one crossing of `params` as CSV to `out`.
pub fn write_csv(
    engine: &Engine,
    params: &Params,
    out: &mut dyn Write,
) -> Result<(), HarnessError> {
    let n = params.sensors.count();
    let io = |e: std::io::Error| HarnessError::Runtime(format!("cannot write the CSV: {e}"));
    writeln!(out, "{}", header(n)).map_err(io)?;
    let mut runner = engine.runner("tsd-simulate")?;
    let mut failure: Option<std::io::Error> = None;
    runner.run(params, Channels::All, &mut |o| {
        if failure.is_none() {
            if let Err(e) = writeln!(out, "{}", row(o, n)) {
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
            header(3),
            "t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1,h2,h3,road1,road2,road3,\
             bridge1,bridge2,bridge3"
        );
        assert_eq!(header(5).split(',').count(), 24);
    }

    #[test]
    fn rows_round_trip() {
        let o = Outputs {
            t: 0.1,
            x_front: -98.0,
            pitch: 1.0 / 3.0,
            h: [0.5000013, 1e-20, 0.0, 0.0, 0.0],
            ..Outputs::default()
        };
        let r = row(&o, 3);
        let back: Vec<f64> = r.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(back.len(), 18);
        assert_eq!(back[0], 0.1);
        assert_eq!(back[3], 1.0 / 3.0);
        assert_eq!(back[9], 0.5000013);
        assert_eq!(back[10], 1e-20);
    }
}
