//! End to end through the packaged FMU (built here if needed, see `fmu()`):
//! - the FMU path's firmware indicators are bit-identical to firmware-core fed directly from
//!   the in-process engine, and its model outputs to the engine's;
//! - `tsd simulate` writes the same bytes through the FMU and in-process;
//! - `tsd campaign`: shards merged equal the unsharded run, whatever the thread count;
//! - `tsd paper --quick` writes every figure and the table, the same seed gives the same
//!   results, and the physics comes out right (RMS grows with damage, kurtosis locates the
//!   crack).
//!
//! All FMU tests live in this one test binary so the FMU is built once (`OnceLock`).
use firmware_core::{Frame, Output, Processor};
use fmu::model::{Noise, Params, RoadKind, SensorLayout, Simulation};
use harness_core::engine::{Engine, EngineChoice, RecordedOutputs};
use harness_core::processing::{firmware_config, process_crossing};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("host-harness is in the workspace")
        .to_path_buf()
}

/// The FMU under test: `$TSD_TEST_FMU` if set, else `cargo xtask fmu` is run (in its own
/// target directory, so it cannot wait on the lock of the cargo running these tests) and
/// `target/fmu/TsdBridge.fmu` is used. Rebuilding every time keeps the FMU in step with the
/// sources; cargo makes it a no-op when nothing changed.
fn fmu() -> &'static Path {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        if let Some(p) = std::env::var_os("TSD_TEST_FMU") {
            return PathBuf::from(p);
        }
        let root = workspace();
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .current_dir(&root)
            .args(["run", "--quiet", "--release", "-p", "xtask", "--", "fmu"])
            .env(
                "CARGO_TARGET_DIR",
                root.join("target").join("host-harness-tests"),
            )
            .status()
            .expect("cargo runs");
        assert!(status.success(), "cargo xtask fmu failed");
        root.join("target").join("fmu").join("TsdBridge.fmu")
    })
}

fn tsd(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_tsd"))
        .args(args)
        .output()
        .expect("tsd runs");
    assert!(
        out.status.success(),
        "tsd {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn paper_crossing(damage: f64, sensors: SensorLayout, noise: Noise, seed: u64) -> Params {
    Params {
        damage,
        sensors,
        noise,
        seed,
        track: None,
        ..Params::default()
    }
}

/// The oracle: the model in-process, every sample fed straight to a firmware Processor.
fn oracle(params: &Params) -> (Vec<fmu::model::Outputs>, Vec<Output>) {
    let record = Simulation::run(params.clone()).expect("valid params");
    let mut processor = Processor::new(&firmware_config(params)).expect("valid config");
    let out = record
        .iter()
        .enumerate()
        .map(|(k, o)| {
            processor.push(&Frame {
                seq: k as u32,
                h_counts: o.h_counts,
                pitch_counts: o.pitch_counts,
                odometer_counts: o.odometer_counts,
            })
        })
        .collect();
    (record, out)
}

#[test]
fn fmu_path_is_bit_identical_to_firmware_fed_from_the_engine() {
    let engine = Engine::load(&EngineChoice::Fmu(fmu().to_path_buf())).unwrap();
    let mut runner = engine.runner("bit-identity").unwrap();
    let cases = [
        paper_crossing(0.3, SensorLayout::Five, Noise::SnrDb(75.0), 11),
        Params {
            road: RoadKind::Smooth,
            integrator: fmu::model::Integrator::Newmark,
            ..paper_crossing(0.1, SensorLayout::Three, Noise::Std(2e-6), 12)
        },
        // the first case again: the runner's fmi2Reset really starts afresh
        paper_crossing(0.3, SensorLayout::Five, Noise::SnrDb(75.0), 11),
    ];
    let mut first: Option<Vec<Output>> = None;
    for params in &cases {
        let trace = process_crossing(&mut runner, params, RecordedOutputs::All).unwrap();
        let (record, expected) = oracle(params);
        assert_eq!(trace.outputs.len(), record.len());
        assert_eq!(trace.outputs, record, "model outputs through the FMU");
        assert_eq!(trace.firmware, expected, "firmware outputs");
        let valid = expected
            .iter()
            .filter(|o| o.is_valid(firmware_core::Indicator::CurvatureNoPitch))
            .count();
        assert!(valid > record.len() * 9 / 10, "indicators valid: {valid}");
        assert!(expected.iter().any(|o| o.filtered_fixed_q14[1] != 0));
        if params.sensors == SensorLayout::Five {
            match &first {
                None => first = Some(trace.firmware.clone()),
                Some(f) => assert_eq!(f, &trace.firmware, "same crossing after fmi2Reset"),
            }
        }
    }
}

#[test]
fn simulate_through_the_fmu_equals_in_process() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("fmu.csv"), dir.path().join("oracle.csv"));
    let common = [
        "--damage",
        "0.2",
        "--snr",
        "75",
        "--sensors",
        "3",
        "--seed",
        "5",
    ];
    let fmu_arg = fmu().to_str().unwrap();
    let mut args = vec!["simulate", "--fmu", fmu_arg, "--out", a.to_str().unwrap()];
    args.extend(common);
    tsd(&args);
    let mut args = vec!["simulate", "--in-process", "--out", b.to_str().unwrap()];
    args.extend(common);
    tsd(&args);
    let (fa, fb) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert_eq!(fa, fb);
    let text = String::from_utf8(fa).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1,h2,h3,road1,road2,road3,\
         bridge1,bridge2,bridge3"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // (100 + 20 + 4) m at 20 m/s = 6.2 s at 1 ms, t = 0 included
    assert_eq!(rows.len(), 6201);
    assert_eq!(rows[0][1], -100.0);
    assert!((rows[6200][0] - 6.2).abs() < 1e-12);
    // the midspan deflection reaches about -2.8 mm (docs/facts.md: -2.78 mm healthy, smooth road)
    let w_min = rows.iter().map(|r| r[8]).fold(f64::INFINITY, f64::min);
    assert!((-3.3e-3..-2.5e-3).contains(&w_min), "w_mid min {w_min}");
}

#[test]
fn campaign_shards_merge_to_the_unsharded_run_whatever_the_threads() {
    let dir = tempfile::tempdir().unwrap();
    let fmu_arg = fmu().to_str().unwrap();
    let grid = [
        "campaign",
        "--fmu",
        fmu_arg,
        "--runs",
        "2",
        "--damage",
        "0,0.3",
        "--snr",
        "75,none",
        "--sensors",
        "3,5",
        "--quiet",
        "--seed",
        "3",
    ];
    let run = |extra: &[&str], name: &str| -> PathBuf {
        let path = dir.path().join(name);
        let mut args = grid.to_vec();
        args.extend(extra);
        args.extend(["--out", path.to_str().unwrap()]);
        tsd(&args);
        path
    };
    let whole = std::fs::read_to_string(run(&["--threads", "2"], "whole.csv")).unwrap();
    let single = std::fs::read_to_string(run(&["--threads", "1"], "single.csv")).unwrap();
    assert_eq!(whole, single, "thread count changed the result");
    let shards: Vec<PathBuf> = (1..=3)
        .map(|k| run(&["--shard", &format!("{k}/3")], &format!("shard{k}.csv")))
        .collect();
    let merged = dir.path().join("merged.csv");
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    args.extend(shards.iter().map(|p| p.to_str().unwrap()));
    tsd(&args);
    assert_eq!(std::fs::read_to_string(merged).unwrap(), whole);
    // With both layouts each 3-sensor row comes from the 5-sensor crossings (sensors A, C, E);
    // simulating the 3-sensor layout alone gives the same rows (all but the index column).
    let mut args: Vec<&str> = grid
        .iter()
        .map(|&a| if a == "3,5" { "3" } else { a })
        .collect();
    let alone = dir.path().join("three.csv");
    args.extend(["--out", alone.to_str().unwrap()]);
    tsd(&args);
    let without_index = |text: &str, three_only: bool| -> Vec<String> {
        text.lines()
            .skip(1)
            .filter(|r| !three_only || r.split(',').nth(1) == Some("3"))
            .map(|r| r.split_once(',').unwrap().1.to_string())
            .collect()
    };
    let alone = std::fs::read_to_string(alone).unwrap();
    assert_eq!(without_index(&alone, false).len(), 8);
    assert_eq!(without_index(&alone, false), without_index(&whole, true));
    // 2 layouts x 2 SNR x 2 runs = 8 groups, 2 rows each (healthy reference + 30 %)
    let rows: Vec<&str> = whole.lines().skip(1).collect();
    assert_eq!(rows.len(), 16);
    for r in rows {
        let f: Vec<&str> = r.split(',').collect();
        let damage: f64 = f[6].parse().unwrap();
        let rms_no_pitch = f[10];
        if damage == 0.0 {
            assert_eq!(rms_no_pitch, "", "the reference has no comparison");
        } else {
            let v: f64 = rms_no_pitch.parse().unwrap();
            assert!(v > 1e-6 && v < 1e-3, "RMS at 30 % damage: {v} m");
        }
        // kurtosis only with 5 sensors
        assert_eq!(f[11].is_empty(), f[1] == "3" || damage == 0.0);
    }
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Mean y of every series of a figure CSV (`panel,series,x,y`), in order of appearance.
fn series_means(csv: &str) -> Vec<(String, f64)> {
    let mut out: Vec<(String, f64, usize)> = Vec::new();
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let (name, y) = (f[1].to_owned(), f[3].parse::<f64>().unwrap());
        match out.iter_mut().find(|s| s.0 == name) {
            Some(s) => {
                s.1 += y;
                s.2 += 1;
            }
            None => out.push((name, y, 1)),
        }
    }
    out.into_iter().map(|(n, s, c)| (n, s / c as f64)).collect()
}

#[test]
fn paper_quick_writes_every_figure_and_the_table_deterministically() {
    let dir = tempfile::tempdir().unwrap();
    let fmu_arg = fmu().to_str().unwrap();
    let run = |name: &str, seed: &str, threads: &str| -> PathBuf {
        let out = dir.path().join(name);
        tsd(&[
            "paper",
            "--threads",
            threads,
            "--fmu",
            fmu_arg,
            "--out",
            out.to_str().unwrap(),
            "--quick",
            "--quiet",
            "--mc-runs",
            "6",
            "--seed",
            seed,
        ]);
        out
    };
    let a = run("a", "41", "2");
    let report = read(&a, "report.md");
    let mut figures = vec![
        "fig02_road_profile".to_owned(),
        "fig03_sensor_readings".to_owned(),
        "fig04_bounce_pitch".to_owned(),
        "fig05_bridge_under_sensors".to_owned(),
        "fig07_curvature".to_owned(),
        "fig07_curvature_contrast".to_owned(),
        "fig08_curvature_no_pitch".to_owned(),
        "fig09_carpet".to_owned(),
        "fig_location_quasi_static".to_owned(),
        "fig_speed_braking_leakage".to_owned(),
    ];
    // Fig. 10-15 and the location figures once per noise statement (75 dB, 5 um).
    for block in ["snr", "std"] {
        for f in [
            "fig10_curvature_noise_raw",
            "fig11_curvature_noise_filtered",
            "fig12_rms_curvature_no_pitch",
            "fig14_kurtosis_filtered",
            "fig15_rms_kurtosis",
            "fig_location_curvature_no_pitch",
            "fig_location_kurtosis",
        ] {
            figures.push(format!("{f}_{block}"));
        }
    }
    for f in &figures {
        let png = std::fs::read(a.join(format!("{f}.png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{f}");
        assert!(png.len() > 10_000, "{f}.png is suspiciously small");
        assert!(
            read(&a, &format!("{f}.csv")).lines().count() > 10,
            "{f}.csv"
        );
        assert!(report.contains(&format!("]({f}.png)")), "report lacks {f}");
    }
    // Table 2: both noise blocks x both indicators x the paper's four level pairs; the
    // paper's values next to the kurtosis (its Table 2 is Fig. 15's kurtosis) only.
    let table = read(&a, "table2.csv");
    assert!(table.starts_with("block,noise,indicator,levels,paper,runs,p_normal_runs,"));
    let rows: Vec<Vec<&str>> = table
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 16);
    for (row, paper) in rows
        .iter()
        .zip(["0.0668", "0.00289", "0.00695", "0.01255"].iter().cycle())
    {
        if row[2] == "kurtosis" {
            assert_eq!(&row[4], paper);
        } else {
            assert_eq!(row[2], "curvature_no_pitch");
            assert_eq!(row[4], "", "the curvature has no paper value");
        }
        let p: f64 = row[11].parse().unwrap();
        let (lo, hi): (f64, f64) = (row[12].parse().unwrap(), row[13].parse().unwrap());
        assert!(0.0 <= lo && lo <= p && p <= hi && hi <= 1.0, "{row:?}");
        assert_eq!(row[10], "6", "Monte Carlo pairs");
    }
    assert_eq!(rows.iter().filter(|r| r[0] == "std").count(), 8);
    assert!(report.contains("| 10% - 20% | 0.06680 |"));
    // Physics through the whole chain: the RMS difference grows with the damage (Fig. 12),
    // and the kurtosis difference of heavy damage peaks at the crack (13.5 m).
    let means = series_means(&read(&a, "fig12_rms_curvature_no_pitch_snr.csv"));
    assert_eq!(means.len(), 6);
    for w in means.windows(2) {
        assert!(w[1].1 > w[0].1, "RMS not increasing with damage: {means:?}");
    }
    let location = read(&a, "location.csv");
    let kurt50: Vec<f64> = location
        .lines()
        .find(|l| l.starts_with("75 dB,kurtosis,0.5,"))
        .unwrap()
        .split(',')
        .skip(3)
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(kurt50[0], 13.5);
    assert!(
        (kurt50[1] - 13.5).abs() < 1.0,
        "kurtosis locates the crack at {}",
        kurt50[1]
    );

    // The campaign grid of both layouts is the paper's Monte Carlo (curvature on the 3-sensor
    // TSD, kurtosis on the 5-sensor one): the same crossings, the same RMS, the same bytes as
    // the paper's montecarlo.csv.
    let campaign = dir.path().join("campaign.csv");
    tsd(&[
        "campaign",
        "--fmu",
        fmu_arg,
        "--sensors",
        "3,5",
        "--snr",
        "75",
        "--noise-std",
        "5e-6",
        "--runs",
        "6",
        "--seed",
        "41",
        "--quiet",
        "--out",
        campaign.to_str().unwrap(),
    ]);
    assert_eq!(read(dir.path(), "campaign.csv"), read(&a, "montecarlo.csv"));
    // Fig. 12 is the 3-sensor curvature without pitch (column 10), Fig. 15 the 5-sensor
    // kurtosis (column 11), each once per noise block (the snr column says which).
    let mut matched = [0, 0];
    for row in read(dir.path(), "campaign.csv").lines().skip(1) {
        let f: Vec<&str> = row.split(',').collect();
        let (run, damage): (usize, f64) = (f[5].parse().unwrap(), f[6].parse().unwrap());
        if damage == 0.0 || run >= 3 {
            continue;
        }
        let block = if f[3] == "none" { "std" } else { "snr" };
        let (slot, stem, column) = match f[1] {
            "3" => (0, "fig12_rms_curvature_no_pitch", 10),
            "5" => (1, "fig15_rms_kurtosis", 11),
            other => panic!("unexpected layout {other}"),
        };
        let figure = read(&a, &format!("{stem}_{block}.csv"));
        let rms: f64 = f[column].parse().unwrap();
        let series = format!("{:.0}% damage", damage * 100.0);
        let in_paper = figure
            .lines()
            .map(|l| l.split(',').collect::<Vec<_>>())
            .find(|p| p[1] == series && p[2].parse::<f64>().unwrap() == (run + 1) as f64)
            .map(|p| p[3].parse::<f64>().unwrap());
        assert_eq!(
            in_paper,
            Some(rms),
            "{}-sensor run {run}, damage {damage}, {block}",
            f[1]
        );
        matched[slot] += 1;
    }
    assert_eq!(matched, [30, 30]);

    // Same seed (and another thread count): the same report, tables, figure data and Monte
    // Carlo rows, bit for bit.
    let b = run("b", "41", "1");
    for name in [
        "report.md",
        "table2.csv",
        "location.csv",
        "montecarlo.csv",
        "fig03_sensor_readings.csv",
        "fig12_rms_curvature_no_pitch_std.csv",
        "fig14_kurtosis_filtered_snr.csv",
        "fig_location_kurtosis_std.csv",
        "sensitivity.csv",
    ] {
        assert_eq!(
            read(&a, name),
            read(&b, name),
            "{name} differs between runs"
        );
    }
    // Another seed: other draws.
    let c = run("c", "42", "2");
    assert_ne!(read(&a, "table2.csv"), read(&c, "table2.csv"));
}

#[test]
fn fmu_errors_reach_the_user_through_the_logger() {
    // Skip the harness's own validation: the FMU itself must reject the value, and its log
    // message (formatted by the C logger shim) must name the variable.
    let engine = Engine::load(&EngineChoice::Fmu(fmu().to_path_buf())).unwrap();
    let mut runner = engine.runner("errors").unwrap();
    let bad = Params {
        damage: 1.5,
        ..Params::default()
    };
    let e = runner
        .run(&bad, RecordedOutputs::Firmware, &mut |_| {})
        .unwrap_err();
    // A refusal is bad input, one line in the option's words, as in-process.
    assert_eq!(e.exit_code(), 2, "{e}");
    assert_eq!(
        host_harness::cli::error_line(&e),
        "--damage 1.5: must be in [0, 1)"
    );
    // The instance is still usable after the error (fmi2Reset on the next crossing).
    let good = paper_crossing(0.0, SensorLayout::Three, Noise::None, 1);
    let mut n = 0;
    runner
        .run(&good, RecordedOutputs::Firmware, &mut |_| n += 1)
        .unwrap();
    assert_eq!(n, good.steps() + 1);
}

#[test]
fn a_relative_road_file_means_the_same_file_through_the_fmu() {
    // `--road file:REL` is relative to the current directory for the user; the harness makes
    // it absolute so the FMU (which resolves relative paths in its resources/) reads the
    // same file as the in-process model.
    let dir = tempfile::tempdir().unwrap();
    let mut profile = String::from("x,elevation\n");
    for i in 0..=1500 {
        let x = -120.0 + 0.1 * i as f64;
        profile.push_str(&format!("{x},{}\n", 2e-3 * (0.7 * x).sin()));
    }
    std::fs::write(dir.path().join("profile.csv"), profile).unwrap();
    let run = |engine: &[&str], out: &str| -> String {
        let mut args = vec!["simulate", "--road", "file:profile.csv", "--damage", "0.2"];
        args.extend(engine);
        args.extend(["--out", out]);
        let o = Command::new(env!("CARGO_BIN_EXE_tsd"))
            .current_dir(dir.path())
            .args(&args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(dir.path().join(out)).unwrap()
    };
    let through_fmu = run(&["--fmu", fmu().to_str().unwrap()], "fmu.csv");
    let oracle = run(&["--in-process"], "oracle.csv");
    assert_eq!(through_fmu, oracle);
    // Sensor 1 at t = 0 is at x = -100 m (front axle at -100, CG 2 m behind it, sensor A
    // 2 m ahead of the CG); its road height follows the file's sine, smoothed by the 0.24 m
    // tyre patch (attenuation ~0.1 %).
    let first: Vec<f64> = oracle
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let road1 = first[9 + 5];
    let expected = 2e-3 * (0.7f64 * -100.0).sin();
    assert!(
        (road1 - expected).abs() < 2e-5,
        "road1 {road1} vs {expected}"
    );
}

/// Crossings of several lengths through the FMU, up to 2 480 s (2.48 million steps of 1 ms),
/// end on the stop time the master gave: every step is accepted, the last sample is at the
/// crossing's end, and the record equals the in-process one.
#[test]
fn long_crossings_end_on_their_stop_time_through_the_fmu() {
    let engine = Engine::load(&EngineChoice::Fmu(fmu().to_path_buf())).unwrap();
    let mut runner = engine.runner("long").unwrap();
    for (speed, extra_time) in [(20.0, 0.5), (0.5, 0.0), (0.05, 0.0)] {
        let params = Params {
            speed,
            extra_time,
            road: RoadKind::Smooth,
            elements: 10,
            noise: Noise::None,
            ..Params::default()
        };
        let steps = harness_core::engine::step_count(&params);
        let (mut n, mut last, mut x_last) = (0usize, 0.0, 0.0);
        runner
            .run(&params, RecordedOutputs::Firmware, &mut |o| {
                n += 1;
                last = o.t;
                x_last = o.x_front;
            })
            .unwrap_or_else(|e| panic!("speed {speed} m/s: {e}"));
        assert_eq!(n, steps + 1, "speed {speed} m/s");
        assert_eq!(last, steps as f64 * params.dt, "speed {speed} m/s");
        let mut x_oracle = f64::NAN;
        Engine::InProcess
            .runner("oracle")
            .unwrap()
            .run(&params, RecordedOutputs::Firmware, &mut |o| {
                x_oracle = o.x_front
            })
            .unwrap();
        assert_eq!(x_last.to_bits(), x_oracle.to_bits(), "speed {speed} m/s");
    }
    // The slowest crossing is long enough that n * dt and the sum of n steps differ by more
    // than the layer's absolute tolerance: the case the stop time must be the master's sum for.
    let steps = 2_480_000usize;
    let summed = (0..steps).fold(0.0f64, |t, _| t + 1e-3);
    assert!((summed - steps as f64 * 1e-3).abs() > fmi2::TIME_TOLERANCE);
}

/// `tsd` with `args`, in `dir`: (exit code, stdout, stderr).
fn tsd_status(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_tsd"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("tsd runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A road file the FMU refuses at fmi2ExitInitializationMode (malformed, missing, too short)
/// is bad input through the FMU as in-process: exit code 2, nothing written, and the same one
/// line naming the file and the line and column or the ranges.
#[test]
fn a_road_file_the_fmu_refuses_is_one_line_and_exit_2_as_in_process() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("broken.csv"),
        "x,elevation\n-200,0\n0,abc\n",
    )
    .unwrap();
    std::fs::write(dir.path().join("short.csv"), "x,elevation\n-200,0\n0,0\n").unwrap();
    let fmu = fmu().to_str().unwrap();
    for (road, needles) in [
        (
            "file:broken.csv",
            &["broken.csv, line 3: column 2 (elevation)", "'abc'"][..],
        ),
        (
            "file:short.csv",
            &["short.csv: covers x = -200 .. 0 m", "needs x = -104.12"],
        ),
        ("file:missing.csv", &["missing.csv: cannot read"]),
    ] {
        let mut lines = Vec::new();
        for engine in [&["--fmu", fmu][..], &["--in-process"]] {
            let mut args = vec!["simulate", "--road", road, "--out", "out.csv"];
            args.extend(engine);
            let (code, stdout, stderr) = tsd_status(dir.path(), &args);
            assert_eq!(code, 2, "{args:?}: {stderr}");
            assert!(stdout.is_empty(), "{args:?}: {stdout}");
            assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
            assert!(!stderr.contains("fmi2"), "{args:?}: {stderr}");
            for n in needles {
                assert!(stderr.contains(n), "{args:?}: {stderr} lacks {n}");
            }
            assert!(!dir.path().join("out.csv").exists());
            lines.push(stderr);
        }
        assert_eq!(lines[0], lines[1], "{road}: FMU and in-process differ");
    }
}

/// `tsd ssp --road file:` packs the road into the bridge FMU: the bridge FMU taken out of the
/// package reads it from its own resources/ (the relative name bound in the SSD) and gives the
/// crossing of the original file, bit for bit. The two FMUs swapped are named as such.
#[test]
fn ssp_carries_its_road_file_and_names_swapped_fmus() {
    use std::io::Read;
    let dir = tempfile::tempdir().unwrap();
    let mut profile = String::from("x,elevation\n");
    for i in 0..=1500 {
        let x = -120.0 + 0.1 * i as f64;
        profile.push_str(&format!("{x},{}\n", 2e-3 * (0.7 * x).sin()));
    }
    std::fs::write(dir.path().join("measured.csv"), profile).unwrap();
    let processor = fmu().with_file_name("TsdProcessor.fmu");
    let (bridge, processor) = (fmu().to_str().unwrap(), processor.to_str().unwrap());
    let (code, _, stderr) = tsd_status(
        dir.path(),
        &[
            "ssp",
            "--bridge",
            bridge,
            "--processor",
            processor,
            "--road",
            "file:measured.csv",
            "--out",
            "system.ssp",
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    let bytes = std::fs::read(dir.path().join("system.ssp")).unwrap();
    let mut ssp = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut ssd = String::new();
    ssp.by_name("SystemStructure.ssd")
        .unwrap()
        .read_to_string(&mut ssd)
        .unwrap();
    assert!(
        ssd.contains(r#"<ssv:String value="file:measured.csv"/>"#),
        "{ssd}"
    );
    assert!(!ssd.contains(dir.path().to_str().unwrap()));
    let mut inner = Vec::new();
    ssp.by_name("resources/TsdBridge.fmu")
        .unwrap()
        .read_to_end(&mut inner)
        .unwrap();
    let packaged = dir.path().join("packaged").join("TsdBridge.fmu");
    std::fs::create_dir_all(packaged.parent().unwrap()).unwrap();
    std::fs::write(&packaged, inner).unwrap();
    // The packaged FMU with the relative road, against the in-process model on the file.
    let params = |road: PathBuf| Params {
        road: RoadKind::File(road),
        ..Params::default()
    };
    let engine = Engine::load(&EngineChoice::Fmu(packaged)).unwrap();
    let mut through_fmu = Vec::new();
    engine
        .runner("packaged")
        .unwrap()
        .run(
            &params("measured.csv".into()),
            RecordedOutputs::All,
            &mut |o| through_fmu.push(*o),
        )
        .unwrap();
    let oracle = Simulation::run(params(dir.path().join("measured.csv"))).unwrap();
    assert_eq!(through_fmu.len(), oracle.len());
    assert!(through_fmu == oracle, "the packaged road is not the file's");
    assert!(oracle[0].road[0] != 0.0);
    // Swapped: one line naming both, exit code 2, in ssp and in cosim.
    for sub in ["ssp", "cosim"] {
        let (code, _, stderr) = tsd_status(
            dir.path(),
            &[
                sub,
                "--bridge",
                processor,
                "--processor",
                bridge,
                "--out",
                "x",
            ],
        );
        assert_eq!(code, 2, "{sub}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{sub}: {stderr}");
        assert!(stderr.contains("are swapped"), "{sub}: {stderr}");
        assert!(!dir.path().join("x").exists());
    }
}
