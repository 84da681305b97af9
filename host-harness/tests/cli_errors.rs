//! Bad command-line input: exactly one line on stderr naming the option (and the allowed
//! range or form), nothing on stdout, exit code 2. No FMU needed.
use std::process::Command;

fn tsd(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tsd"))
        .args(args)
        .output()
        .expect("tsd runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_input_is_one_line_and_exit_code_2() {
    let cases: &[(&[&str], &[&str])] = &[
        // range errors come from the model's own validation (Params::validate)
        (
            &["simulate", "--in-process", "--damage", "1.5"],
            &["--damage", "1.5", "[0, 1)"],
        ),
        (
            &["simulate", "--in-process", "--speed", "-3"],
            &["--speed", "-3"],
        ),
        (
            &["simulate", "--in-process", "--elements", "0"],
            &["--elements", "0"],
        ),
        (
            &["simulate", "--in-process", "--crack-position", "25"],
            &["--crack-position", "25"],
        ),
        // form errors from the parser
        (
            &["simulate", "--sensors", "4"],
            &["--sensors", "expected 3 or 5"],
        ),
        (
            &["simulate", "--damage", "lots"],
            &["--damage", "expected a number"],
        ),
        (
            &["simulate", "--road", "gravel"],
            &["--road", "smooth, iso or file:PATH"],
        ),
        (
            &["simulate", "--integrator", "euler"],
            &["--integrator", "wilson or newmark"],
        ),
        (&["simulate", "--bogus"], &["--bogus"]),
        (
            &["simulate", "--fmu", "/nonexistent/TsdBridge.fmu"],
            &["--fmu", "no such file"],
        ),
        (&["campaign", "--shard", "5/4"], &["--shard", "K/N"]),
        (
            &["campaign", "--in-process", "--damage", "0.3,2"],
            &["--damage", "2"],
        ),
        (&["paper"], &["--out"]),
        (
            &["paper", "--out", "/tmp/x", "--runs", "0"],
            &["--runs", ">= 1"],
        ),
    ];
    for (args, needles) in cases {
        let (code, stdout, stderr) = tsd(args);
        assert_eq!(code, 2, "{args:?}: exit code {code}, stderr {stderr:?}");
        assert!(stdout.is_empty(), "{args:?}: stdout {stdout:?}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: stderr {stderr:?}");
        for n in *needles {
            assert!(stderr.contains(n), "{args:?}: {stderr:?} lacks {n:?}");
        }
    }
}

#[test]
fn help_is_not_an_error() {
    let (code, stdout, _) = tsd(&["simulate", "--help"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("--crack-position"));
}

/// `tsd` run in `dir` with extra environment variables.
fn tsd_in(dir: &std::path::Path, env: &[(&str, &str)], args: &[&str]) -> (i32, String, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_tsd"));
    cmd.current_dir(dir).args(args).env_remove("TSD_FMU");
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().expect("tsd runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Asserts exit code 2, nothing on stdout, one line on stderr holding every needle; returns it.
fn one_usage_line(args: &[&str], (code, stdout, stderr): (i32, String, String)) -> String {
    assert_eq!(code, 2, "{args:?}: exit code {code}, stderr {stderr:?}");
    assert!(stdout.is_empty(), "{args:?}: stdout {stdout:?}");
    assert_eq!(stderr.lines().count(), 1, "{args:?}: stderr {stderr:?}");
    stderr
}

#[test]
fn a_negative_value_gets_the_range_message_however_written() {
    for (spaced, joined, needle) in [
        (
            &["simulate", "--in-process", "--speed", "-5"][..],
            &["simulate", "--in-process", "--speed=-5"][..],
            "--speed -5: must be in (0, 100]",
        ),
        (
            &["simulate", "--in-process", "--sensor-resolution", "-1e-5"][..],
            &["simulate", "--in-process", "--sensor-resolution=-1e-5"][..],
            "--sensor-resolution -1e-5: must be in (0, 1]",
        ),
        (
            &["simulate", "--in-process", "--elements", "-3"],
            &["simulate", "--in-process", "--elements=-3"],
            "must be in [1, 1000]",
        ),
        (
            &["campaign", "--in-process", "--speeds", "-5,3"],
            &["campaign", "--in-process", "--speeds=-5,3"],
            "--speed -5: must be in (0, 100]",
        ),
        (
            &[
                "paper",
                "--in-process",
                "--out",
                "/nonexistent/p",
                "--noise-std",
                "-1",
            ],
            &[
                "paper",
                "--in-process",
                "--out",
                "/nonexistent/p",
                "--noise-std=-1",
            ],
            "--noise-std -1: must be in [0, 1]",
        ),
    ] {
        let a = one_usage_line(spaced, tsd(spaced));
        let b = one_usage_line(joined, tsd(joined));
        assert_eq!(a, b, "{spaced:?} vs {joined:?}");
        assert!(a.contains(needle), "{spaced:?}: {a}");
        assert!(!a.contains("unexpected argument '-"), "{spaced:?}: {a}");
    }
}

#[test]
fn huge_and_tiny_values_print_readably() {
    for (args, needles) in [
        (
            &["simulate", "--in-process", "--damage", "1e300"][..],
            &["--damage 1e300: must be in [0, 1)"][..],
        ),
        (
            &[
                "simulate",
                "--in-process",
                "--dt",
                "2.2250738585072014e-308",
            ],
            &["--dt 2.2250738585072014e-308: must be in [1e-6, 0.1]"],
        ),
        (
            &["simulate", "--in-process", "--speed", "5e-324"],
            &["--speed 5e-324", "at most 1e6 s"],
        ),
        (
            &[
                "detectability",
                "--in-process",
                "--out",
                "/nonexistent/d",
                "--noise-std",
                "0,1e-6",
            ],
            &["--noise-std 0,1e-6: expected numbers > 0, not 0"],
        ),
    ] {
        let line = one_usage_line(args, tsd(args));
        assert!(line.len() < 200, "{args:?}: {line}");
        for n in needles {
            assert!(line.contains(n), "{args:?}: {line:?} lacks {n:?}");
        }
    }
}

#[test]
fn model_help_gives_defaults_ranges_and_road_file_units() {
    let (code, stdout, _) = tsd(&["simulate", "--help"]);
    assert_eq!(code, 0);
    let flat = stdout.split_whitespace().collect::<Vec<_>>().join(" ");
    for needle in [
        "Default: 0. Allowed: [0, 1).",
        "Default: 20. Allowed: (0, 100].",
        "Default: 0.001. Allowed: [1e-6, 0.1].",
        "Default: 20. Allowed: [1, 1000].",
        "x in m from the bridge's left support",
        "elevations in m",
    ] {
        assert!(flat.contains(needle), "help lacks {needle:?}");
    }
}

/// A profile of `rows` (x, elevation) lines, with an optional header.
fn road_file(dir: &std::path::Path, name: &str, header: bool, from: f64, to: f64) {
    let mut text = String::from(if header { "x,elevation\n" } else { "" });
    let n = ((to - from) / 0.5).round() as usize;
    for i in 0..=n {
        text.push_str(&format!("{},0\n", from + (to - from) * i as f64 / n as f64));
    }
    std::fs::write(dir.join(name), text).unwrap();
}

#[test]
fn a_road_file_must_cover_the_crossing_and_keeps_a_headerless_first_row() {
    let dir = tempfile::tempdir().unwrap();
    road_file(dir.path(), "short.csv", true, -50.0, 80.0);
    let args = [
        "simulate",
        "--in-process",
        "--road",
        "file:short.csv",
        "--out",
        "out.csv",
    ];
    let line = one_usage_line(&args, tsd_in(dir.path(), &[], &args));
    assert!(
        line.contains("short.csv")
            && line.contains("covers x = -50 .. 80 m")
            && line.contains("needs x = -104.12 .. 24.12 m"),
        "{line}"
    );
    assert!(!dir.path().join("out.csv").exists());
    // Without a header the first row is a sample: a file whose first row alone reaches back
    // to the start of the crossing is enough.
    let mut text = String::from("-104.5,0\n");
    for i in 0..=260 {
        text.push_str(&format!("{},0\n", -104.0 + 0.5 * i as f64));
    }
    std::fs::write(dir.path().join("bare.csv"), text).unwrap();
    let (code, _, stderr) = tsd_in(
        dir.path(),
        &[],
        &[
            "simulate",
            "--in-process",
            "--road",
            "file:bare.csv",
            "--out",
            "bare_out.csv",
        ],
    );
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn the_default_fmu_is_found_at_run_time_or_the_error_says_where_it_looked() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["simulate", "--damage", "0.1"];
    // $TSD_FMU names it: only there.
    let missing = dir.path().join("nowhere").join("TsdBridge.fmu");
    let line = one_usage_line(
        &args,
        tsd_in(dir.path(), &[("TSD_FMU", missing.to_str().unwrap())], &args),
    );
    assert!(line.contains(missing.to_str().unwrap()), "{line}");
    assert!(line.contains("TSD_FMU"), "{line}");
    // A copy of tsd in DIR/bin looks in DIR/fmu/ and DIR/bin/, and names both.
    std::fs::create_dir_all(dir.path().join("bin")).unwrap();
    let exe = dir.path().join("bin").join("tsd");
    std::fs::copy(env!("CARGO_BIN_EXE_tsd"), &exe).unwrap();
    let run = |args: &[&str]| {
        // A test thread forking while the copy's write handle is open can leave the copy
        // "text file busy" for a moment (ETXTBSY): retry that one error.
        let mut tries = 0;
        let o = loop {
            match Command::new(&exe).args(args).env_remove("TSD_FMU").output() {
                Err(e) if e.kind() == std::io::ErrorKind::ExecutableFileBusy && tries < 100 => {
                    tries += 1;
                    std::thread::sleep(std::time::Duration::from_millis(20));
                }
                r => break r.unwrap(),
            }
        };
        (
            o.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let line = one_usage_line(&args, run(&args));
    let fmu_dir = dir.path().join("fmu").join("TsdBridge.fmu");
    let bin_dir = dir.path().join("bin").join("TsdBridge.fmu");
    assert!(
        line.contains(fmu_dir.to_str().unwrap()) && line.contains(bin_dir.to_str().unwrap()),
        "{line}"
    );
    assert!(line.contains("cargo xtask fmu"), "{line}");
    // One placed in DIR/fmu/ is the one it loads (here not an FMU: the error names it).
    std::fs::create_dir_all(dir.path().join("fmu")).unwrap();
    std::fs::write(&fmu_dir, b"not a zip").unwrap();
    let (code, _, stderr) = run(&args);
    assert_ne!(code, 0);
    assert!(stderr.contains(fmu_dir.to_str().unwrap()), "{stderr}");
}
