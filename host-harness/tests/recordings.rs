//! `tsd simulate --recording`, `tsd process` and `tsd compare` end to end (in-process
//! crossings), and their bad input: one line naming the file, row, column and rule, exit code
//! 2, no output file.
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

fn simulate(dir: &Path, file: &str, seed: &str, damage: &str) {
    let (code, stdout, stderr) = tsd(
        &[
            "simulate",
            "--in-process",
            "--snr",
            "75",
            "--approach-length",
            "30",
            "--extra-time",
            "0.2",
            "--track",
            "5",
            "--seed",
            seed,
            "--damage",
            damage,
            "--recording",
            file,
        ],
        dir,
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.is_empty());
    assert!(
        stderr.contains("--sensor-spacing 1 --bridge-start 30 --bridge-length 20"),
        "{stderr}"
    );
}

#[test]
fn from_simulated_recordings_to_a_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for s in 1..=3 {
        simulate(d, &format!("h{s}.csv"), &s.to_string(), "0");
    }
    simulate(d, "d30.csv", "13", "0.3");
    let (code, _, stderr) = tsd(
        &[
            "process",
            "d30.csv",
            "--sensor-spacing",
            "1",
            "--speed-max",
            "40",
            "--frames",
            "d30.bin",
            "--out",
            "p",
        ],
        d,
    );
    assert_eq!(code, 0, "{stderr}");
    for f in [
        "indicators.csv",
        "summary.md",
        "kurtosis.png",
        "curvature.png",
    ] {
        assert!(d.join("p").join(f).is_file(), "{f}");
    }
    assert!(!d.join("p/.partial").exists());
    // The frame log: firmware-core's golden format, one record per row, its hashes those of
    // the Processor over the same frames (what the Cortex-M image prints).
    let log = std::fs::read(d.join("d30.bin")).unwrap();
    let golden = firmware_core::golden::Golden::parse(&log).unwrap();
    let rows = std::fs::read_to_string(d.join("d30.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!((golden.sensor_count, golden.len()), (5, rows));
    assert!(firmware_core::golden::hash_text(&log)
        .unwrap()
        .starts_with(&format!("frames {rows}\n")));
    let csv = std::fs::read_to_string(d.join("p/indicators.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "time_s,distance_m,curvature_raw,curvature_filtered,curvature_no_pitch_raw,\
         curvature_no_pitch_filtered,kurtosis_raw,kurtosis_filtered,status"
    );
    let args = [
        "compare",
        "--baseline",
        "h1.csv",
        "h2.csv",
        "h3.csv",
        "--crossing",
        "d30.csv",
        "--sensor-spacing",
        "1",
        "--bridge-start",
        "30",
        "--bridge-length",
        "20",
        "--out",
        "c",
    ];
    let (code, _, stderr) = tsd(&args, d);
    assert_eq!(code, 0, "{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("c/compare.json")).unwrap()).unwrap();
    let bridge = &json["bridges"][0];
    assert_eq!(bridge["name"], "bridge");
    let c = &bridge["crossings"][0];
    assert_eq!(c["file"], "d30.csv");
    // Three baselines of the crossing's speed: all used, false-alarm rate 1/4.
    assert_eq!(c["false_alarm_rate"], 0.25, "{c}");
    assert_eq!(c["not_judged"], serde_json::Value::Null, "{c}");
    // The verdict and the kurtosis on the 30 % crack: detected.
    assert_eq!(c["verdict"]["damage_detected"], true, "{c}");
    assert_eq!(c["verdict"]["false_alarm_rate"], 0.25, "{c}");
    let k = &c["indicators"][2];
    assert_eq!(
        (&k["name"], &k["damage_detected"]),
        (&"kurtosis".into(), &true.into()),
        "{k}"
    );
    // The curvature with the pitch left in decides nothing.
    assert_eq!(c["indicators"][0]["damage_indicator"], false);
    assert_eq!(
        c["indicators"][0]["damage_detected"],
        serde_json::Value::Null
    );
    // The same odometers: the alignment finds the bridge where it is.
    let a = &c["alignment"];
    assert!(
        (a["bridge_start_m"].as_f64().unwrap() - 30.0).abs() < 2e-3,
        "{a}"
    );
    assert!(a["correlation"].as_f64().unwrap() > 0.9, "{a}");
    let md = std::fs::read_to_string(d.join("c/compare.md")).unwrap();
    assert!(
        md.contains("| d30.csv | **damage detected** | 0.250 |"),
        "{md}"
    );
    assert!(d.join("c/compare-bridge-d30.png").is_file());
    // A rerun into the same directory replaces the previous run's figures and keeps the
    // user's files.
    std::fs::write(d.join("c/compare-bridge-old.png"), "stale").unwrap();
    std::fs::write(d.join("c/notes.txt"), "mine").unwrap();
    let (code, _, stderr) = tsd(&args, d);
    assert_eq!(code, 0, "{stderr}");
    assert!(!d.join("c/compare-bridge-old.png").exists());
    assert!(d.join("c/notes.txt").is_file() && d.join("c/compare-bridge-d30.png").is_file());
    assert!(!d.join("c/INCOMPLETE").exists());
}

#[test]
fn bad_recordings_are_one_line_and_exit_code_2_with_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    simulate(d, "h1.csv", "1", "0");
    simulate(d, "h2.csv", "2", "0");
    let good = std::fs::read_to_string(d.join("h1.csv")).unwrap();
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let write = |name: &str, text: &str| std::fs::write(d.join(name), text).unwrap();
    write("empty.csv", "");
    let mut nan = lines.clone();
    nan[5] = {
        let mut c: Vec<&str> = lines[5].split(',').collect();
        c[3] = "NaN";
        c.join(",")
    };
    write("nan.csv", &(nan.join("\n") + "\n"));
    let mut gap = lines.clone();
    gap.drain(100..112);
    write("gap.csv", &(gap.join("\n") + "\n"));
    let mut back = lines.clone();
    back[50] = {
        let mut c: Vec<&str> = lines[50].split(',').collect();
        c[1] = "0";
        c.join(",")
    };
    write("back.csv", &(back.join("\n") + "\n"));
    lines[0] = lines[0].replace("h5_m", "h4_m");
    write("dup.csv", &(lines.join("\n") + "\n"));
    write("overlap.csv", "name,start_m,length_m\na,30,20\nb,35,20\n");
    write("far.csv", "name,start_m,length_m\nnear,30,20\nfar,900,20\n");
    let (code, _, stderr) = tsd(
        &[
            "simulate",
            "--in-process",
            "--snr",
            "75",
            "--approach-length",
            "30",
            "--road-seed",
            "9",
            "--recording",
            "other.csv",
        ],
        d,
    );
    assert_eq!(code, 0, "{stderr}");
    let short: Vec<&str> = good.lines().take(400).collect();
    write("short.csv", &(short.join("\n") + "\n"));

    let process = |f: &'static str| vec!["process", f, "--sensor-spacing", "1", "--out", "o"];
    let compare =
        |b: &[&'static str], c: &'static str, start: &'static str, length: &'static str| {
            let mut v = vec!["compare", "--baseline"];
            v.extend_from_slice(b);
            v.extend_from_slice(&[
                "--crossing",
                c,
                "--sensor-spacing",
                "1",
                "--bridge-start",
                start,
                "--bridge-length",
                length,
                "--out",
                "o",
            ]);
            v
        };
    let with = |mut v: Vec<&'static str>, extra: &[&'static str]| {
        v.extend_from_slice(extra);
        v
    };
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (
            process("empty.csv"),
            &["empty.csv: empty file", "time_s,distance_m"],
        ),
        (process("missing.csv"), &["missing.csv: cannot read"]),
        (
            process("nan.csv"),
            &["nan.csv: row 6, column 4 (h2_m): NaN", "finite"],
        ),
        (
            process("gap.csv"),
            &["gap.csv: row 101, column 1 (time_s)", "a gap"],
        ),
        (
            process("back.csv"),
            &[
                "back.csv: row 51, column 2 (distance_m): 0 is less than",
                "must not decrease",
            ],
        ),
        (
            process("dup.csv"),
            &["dup.csv: row 1: column 7 (h4_m) duplicates column 6"],
        ),
        (
            vec!["process", "h1.csv", "--sensor-spacing", "0", "--out", "o"],
            &["h1.csv", "sensor_spacing_m = 0", "[0.1, 10]"],
        ),
        (
            vec![
                "process",
                "h1.csv",
                "--sensor-spacing",
                "1e300",
                "--out",
                "o",
            ],
            &["h1.csv", "sensor_spacing_m = 1e300: must be in [0.1, 10] m"],
        ),
        (
            compare(&["h1.csv", "h2.csv"], "h2.csv", "1e300", "20"),
            &["h1.csv: bridge \"bridge\"", "less than 8 m of road"],
        ),
        (
            compare(&["h1.csv"], "h2.csv", "30", "20"),
            &["--baseline: 1 file(s) given, at least 2"],
        ),
        (
            compare(&["h1.csv", "h1.csv"], "h2.csv", "30", "20"),
            &["--baseline h1.csv: the same file as h1.csv", "1/(n+1)"],
        ),
        (
            compare(&["h1.csv", "h2.csv"], "h2.csv", "500", "20"),
            &["h1.csv: bridge \"bridge\"", "less than 8 m of road"],
        ),
        (
            compare(&["h1.csv", "h2.csv"], "short.csv", "30", "20"),
            &[
                "short.csv: bridge \"bridge\"",
                "outside the recording",
                "runs from 0 to 7.9",
            ],
        ),
        (
            compare(&["h1.csv", "h2.csv"], "h2.csv", "1", "20"),
            &["the recording is too short before the bridge", "200 needed"],
        ),
        (
            compare(&["h1.csv", "h2.csv"], "h1.csv", "30", "27"),
            &[
                "the filtered curvature does not cover the bridge",
                "needed 0 to 27 m",
            ],
        ),
        (
            compare(&["h1.csv", "h2.csv"], "h1.csv", "30", "-3"),
            &["--bridge-length -3", "> 0"],
        ),
        (
            compare(&["h1.csv", "other.csv"], "h2.csv", "30", "20"),
            &[
                "the reference h1.csv cannot be aligned with any baseline",
                "other.csv",
            ],
        ),
        (
            with(process("h1.csv"), &["--frames", "f.bin"]),
            &["h1.csv: --frames", "--speed-max 100 (the log needs 40)"],
        ),
        (
            vec![
                "compare",
                "--baseline",
                "h1.csv",
                "h2.csv",
                "--crossing",
                "h2.csv",
                "--sensor-spacing",
                "1",
                "--bridges",
                "overlap.csv",
                "--out",
                "o",
            ],
            &["overlap.csv: row 3: b (35 to 55 m) overlaps a (30 to 50 m)"],
        ),
        (
            vec![
                "compare",
                "--baseline",
                "h1.csv",
                "h2.csv",
                "--crossing",
                "h2.csv",
                "--sensor-spacing",
                "1",
                "--bridges",
                "far.csv",
                "--out",
                "o",
            ],
            &["bridge \"far\"", "less than 8 m of road"],
        ),
    ];
    for (args, needles) in &cases {
        let (code, stdout, stderr) = tsd(args, d);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        for n in *needles {
            assert!(stderr.contains(n), "{args:?}: {stderr:?} lacks {n:?}");
        }
        assert!(!d.join("o").exists(), "{args:?} left output");
        assert!(!d.join("f.bin").exists(), "{args:?} left a frame log");
    }
}

/// The README's survey example (`examples/survey.sh`): seven runs over two bridges at
/// 19.2-20.8 m/s with odometer errors, the last with a 30 % crack on the second bridge. The
/// script is the documentation; this runs it and reads its verdicts.
#[test]
fn the_survey_example_finds_the_crack_on_the_second_bridge_only() {
    let dir = tempfile::tempdir().unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/survey.sh");
    let out = Command::new("bash")
        .arg(&script)
        .arg(dir.path())
        .env("TSD", env!("CARGO_BIN_EXE_tsd"))
        .output()
        .expect("bash runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("verdict/compare.json")).unwrap(),
    )
    .unwrap();
    let bridges = json["bridges"].as_array().unwrap();
    assert_eq!(bridges.len(), 2);
    for (b, (name, cracked)) in bridges.iter().zip([("river", false), ("rail", true)]) {
        assert_eq!(b["name"], name);
        let c = &b["crossings"][0];
        assert_eq!(c["file"], "cracked.csv");
        assert_eq!(c["verdict"]["damage_detected"], cracked, "{name}: {c}");
        assert_eq!(c["model"], "linear in speed", "{name}");
        // The crossing's odometer: offset 2.5 m, scale 0.9996.
        let a = &c["alignment"];
        assert!(
            (a["odometer_scale"].as_f64().unwrap() - 0.9996).abs() < 2e-4,
            "{a}"
        );
    }
    let river = &bridges[0]["crossings"][0]["alignment"];
    assert!((river["bridge_start_m"].as_f64().unwrap() - (2.5 + 0.9996 * 100.0)).abs() < 0.01);
    let k = &bridges[1]["crossings"][0]["indicators"][2];
    assert_eq!(k["name"], "kurtosis");
    assert!(
        (k["peak_position_m"].as_f64().unwrap() - 13.5).abs() < 1.5,
        "{k}"
    );
    let md = std::fs::read_to_string(dir.path().join("verdict/compare.md")).unwrap();
    assert!(
        md.contains("## Bridge rail") && md.contains("**damage detected**"),
        "{md}"
    );
}
