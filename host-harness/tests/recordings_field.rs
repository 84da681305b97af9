//! `tsd process` on recordings as field loggers write them, its output directory and the
//! instrument errors of `tsd simulate --recording`.
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

fn tsd(args: &[&str], dir: &Path) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tsd"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("tsd runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A 5-sensor (or 3-sensor) recording of `rows` rows at the times `t(k)`: 20 m/s over a
/// gently rolling road.
fn synthetic(rows: usize, sensors: usize, t: impl Fn(usize) -> String) -> String {
    let mut s = String::from("time_s,distance_m");
    for k in 1..=sensors {
        let _ = write!(s, ",h{k}_m");
    }
    s.push('\n');
    for k in 0..rows {
        let x = 0.02 * k as f64;
        let _ = write!(s, "{},{x:?}", t(k));
        for j in 0..sensors {
            let _ = write!(s, ",{:?}", 0.5 + 1e-3 * (0.7 * (x - j as f64)).sin());
        }
        s.push('\n');
    }
    s
}

fn ms(k: usize) -> String {
    format!("{:?}", k as f64 * 1e-3)
}

fn process<'a>(file: &'a str, out: &'a str) -> Vec<&'a str> {
    vec!["process", file, "--sensor-spacing", "1", "--out", out]
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_rerun_replaces_its_own_files_only_and_figures_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("five.csv"), synthetic(30_000, 5, ms)).unwrap();
    std::fs::write(d.join("three.csv"), synthetic(3_000, 3, ms)).unwrap();
    let (code, _, e) = tsd(&process("five.csv", "o"), d);
    assert_eq!(code, 0, "{e}");
    assert_eq!(
        files(&d.join("o")),
        [
            "curvature.csv",
            "curvature.png",
            "indicators.csv",
            "kurtosis.csv",
            "kurtosis.png",
            "summary.md"
        ]
    );
    // The figure's CSV holds the decimated series, not indicators.csv again.
    let figure = std::fs::read_to_string(d.join("o/kurtosis.csv")).unwrap();
    let rows = std::fs::read_to_string(d.join("o/indicators.csv")).unwrap();
    assert_eq!(rows.lines().count(), 30_001);
    assert!(
        figure.lines().count() <= 2 * 4000 + 2,
        "{}",
        figure.lines().count()
    );
    assert!(
        figure.len() * 5 < rows.len(),
        "{} vs {}",
        figure.len(),
        rows.len()
    );
    // The summary says what the RESTARTED count and the largest values mean.
    let summary = std::fs::read_to_string(d.join("o/summary.md")).unwrap();
    for needle in [
        "| RESTARTED | 1 |",
        "the first frame always does",
        "max abs filtered after settling",
        "from the 200th consecutive valid frame",
        "Sample rate: 1000 Hz measured over the whole file",
    ] {
        assert!(summary.contains(needle), "{needle:?} not in {summary}");
    }
    // A 3-sensor run into the same directory: the kurtosis figure of the previous run goes,
    // a file of the user's stays.
    std::fs::write(d.join("o/notes.md"), "mine").unwrap();
    let (code, _, e) = tsd(&process("three.csv", "o"), d);
    assert_eq!(code, 0, "{e}");
    assert_eq!(
        files(&d.join("o")),
        [
            "curvature.csv",
            "curvature.png",
            "indicators.csv",
            "notes.md",
            "summary.md"
        ]
    );
    let rows = std::fs::read_to_string(d.join("o/indicators.csv")).unwrap();
    assert_eq!(rows.lines().count(), 3_001);
}

#[test]
fn a_late_bad_row_leaves_the_previous_outputs_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let good = synthetic(5_000, 5, ms);
    std::fs::write(d.join("good.csv"), &good).unwrap();
    let mut lines: Vec<&str> = good.lines().collect();
    lines[4_990] = "4.989,99.78,0.5,0.5,x,0.5,0.5";
    std::fs::write(d.join("bad.csv"), lines.join("\n") + "\n").unwrap();
    let (code, _, e) = tsd(&process("bad.csv", "fresh"), d);
    assert_eq!(code, 2, "{e}");
    assert_eq!(
        e.trim_end(),
        "error: bad.csv: row 4991, column 5 (h3_m): \"x\" is not a number"
    );
    assert!(!d.join("fresh").exists());
    let (code, _, e) = tsd(&process("good.csv", "o"), d);
    assert_eq!(code, 0, "{e}");
    let before: Vec<(String, Vec<u8>)> = files(&d.join("o"))
        .into_iter()
        .map(|f| (f.clone(), std::fs::read(d.join("o").join(&f)).unwrap()))
        .collect();
    let (code, _, _) = tsd(&process("bad.csv", "o"), d);
    assert_eq!(code, 2);
    let after: Vec<(String, Vec<u8>)> = files(&d.join("o"))
        .into_iter()
        .map(|f| (f.clone(), std::fs::read(d.join("o").join(&f)).unwrap()))
        .collect();
    assert!(before == after, "the failed run changed o/");
}

#[test]
fn logger_clocks_within_the_tolerance_are_processed_as_the_table_s_rate() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // UNIX-epoch time stamps printed with %.6f; a 10 ppm fast clock.
    std::fs::write(
        d.join("epoch.csv"),
        synthetic(3_000, 5, |k| {
            format!("{:.6}", 1_766_570_000.0 + k as f64 * 1e-3)
        }),
    )
    .unwrap();
    std::fs::write(
        d.join("fast.csv"),
        synthetic(3_000, 5, |k| {
            format!("{:?}", k as f64 * 1e-3 / (1.0 + 1e-5))
        }),
    )
    .unwrap();
    for (file, rate) in [("epoch.csv", "1000 Hz"), ("fast.csv", "1000.01 Hz")] {
        let (code, _, e) = tsd(&process(file, "o"), d);
        assert_eq!(code, 0, "{file}: {e}");
        let summary = std::fs::read_to_string(d.join("o/summary.md")).unwrap();
        let want = format!(
            "Sample rate: {rate} measured over the whole file ({rate} over the first rows), \
             within ±0.1 % of the filter table's 1000 Hz, so processed as 1000 Hz"
        );
        assert!(summary.contains(&want), "{file}: {summary}");
    }
    // 0.2 % off: refused, naming the rate and the tolerance.
    std::fs::write(
        d.join("off.csv"),
        synthetic(3_000, 5, |k| format!("{:?}", k as f64 / 1002.0)),
    )
    .unwrap();
    let (code, _, e) = tsd(&process("off.csv", "x"), d);
    assert_eq!(code, 2);
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(
        e.contains("off.csv: column time_s: the sample rate is 1002 Hz")
            && e.contains("within ±0.1 % of it (999 to 1001 Hz)"),
        "{e}"
    );
    assert!(!d.join("x").exists());
}

#[test]
fn a_frame_log_larger_than_the_qemu_image_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("long.csv"), synthetic(98_304, 5, ms)).unwrap();
    let mut args = process("long.csv", "o");
    args.extend(["--speed-max", "40", "--frames", "f.bin"]);
    let (code, _, e) = tsd(&args, d);
    assert_eq!(code, 2, "{e}");
    assert!(
        e.contains("long.csv: --frames: more than 98303 frames (98.303 s at 1000 Hz)")
            && e.contains("holds at most 3 MiB"),
        "{e}"
    );
    assert!(!d.join("o").exists() && !d.join("f.bin").exists());
    // One frame fewer fits.
    let text = std::fs::read_to_string(d.join("long.csv")).unwrap();
    let fits: Vec<&str> = text.lines().take(98_304).collect();
    std::fs::write(d.join("long.csv"), fits.join("\n") + "\n").unwrap();
    let (code, _, e) = tsd(&args, d);
    assert_eq!(code, 0, "{e}");
    assert_eq!(
        std::fs::metadata(d.join("f.bin")).unwrap().len(),
        16 + 32 * 98_303
    );
}

#[test]
fn process_and_compare_help_show_the_defaults() {
    let dir = tempfile::tempdir().unwrap();
    for sub in ["process", "compare"] {
        let (code, help, _) = tsd(&[sub, "--help"], dir.path());
        assert_eq!(code, 0);
        for needle in [
            "[default: 0.000001]",
            "[default: 0.00000001]",
            "[default: 100]",
            "[default: 10]",
            "[default: q31]",
        ] {
            assert!(help.contains(needle), "{sub}: {needle} not in {help}");
        }
    }
}

#[test]
fn simulated_odometer_errors_are_written_and_checked() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sim = |extra: &[&str]| {
        let mut a = vec![
            "simulate",
            "--in-process",
            "--approach-length",
            "10",
            "--extra-time",
            "0",
            "--recording",
            "r.csv",
        ];
        a.extend_from_slice(extra);
        tsd(&a, d)
    };
    let (code, _, e) = sim(&[]);
    assert_eq!(code, 0, "{e}");
    let exact = std::fs::read_to_string(d.join("r.csv")).unwrap();
    let (code, _, e) = sim(&["--odometer-offset", "-3.5", "--odometer-scale", "1.001"]);
    assert_eq!(code, 0, "{e}");
    assert!(
        e.contains("--bridge-start 6.51 --bridge-length 20.02"),
        "{e}"
    );
    let off = std::fs::read_to_string(d.join("r.csv")).unwrap();
    let distance = |text: &str, row: usize| -> f64 {
        text.lines()
            .nth(row)
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap()
    };
    for row in [1, 2, 1000, 1500] {
        let want = -3.5 + 1.001 * distance(&exact, row);
        assert!((distance(&off, row) - want).abs() < 1e-12, "row {row}");
    }
    for (args, needle) in [
        (
            vec!["--odometer-scale", "1.5"],
            "1.5: must be in [0.9, 1.1]",
        ),
        (
            vec!["--odometer-scale", "nan"],
            "NaN: must be in [0.9, 1.1]",
        ),
        (
            vec!["--odometer-offset", "inf"],
            "inf: must be a finite offset in [-1e6, 1e6] m",
        ),
        (
            vec!["--odometer-offset", "2e6"],
            "2e6: must be a finite offset",
        ),
    ] {
        let (code, out, e) = sim(&args);
        assert_eq!(code, 2, "{args:?}: {e}");
        assert!(out.is_empty());
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
        assert!(e.contains(args[0]) && e.contains(needle), "{args:?}: {e}");
    }
    let (code, _, e) = tsd(
        &["simulate", "--in-process", "--odometer-scale", "1.001"],
        d,
    );
    assert_eq!(code, 2);
    assert!(e.contains("--recording"), "{e}");
}
