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
