//! `cargo xtask <task>`: build, package and test tasks that cargo alone cannot express.
//!
//! - `cargo xtask fmu`      build `target/fmu/TsdBridge.fmu` (release cdylib + modelDescription)
//! - `cargo xtask qemu`     run firmware-core's golden vectors and a simulated recording on emulated Cortex-M4F and M7, and the C example on the PC
//! - `cargo xtask qemu-recording FILE.bin`  replay a recording's frame log (`tsd process --frames`) on emulated Cortex-M4F and M7
//! - `cargo xtask paper …`  package the FMU, run `tsd detectability` and `tsd paper …` on it (the main job)
//! - `cargo xtask coeffs`   regenerate firmware-core's Butterworth table
//! - `cargo xtask golden`   regenerate firmware-core's golden vectors under tests/golden
//! - `cargo xtask fw-checks` firmware-core thumb builds: no panic path, C header compile test, sizes
//! - `cargo xtask fw-bench`  firmware-core instructions per frame on Cortex-M4F
//! - `cargo xtask slurm`    the README's Slurm array job on a one-node cluster started here
//! - `cargo xtask fuzz [S]` every cargo-fuzz target of fuzz/ for S seconds (default 20); `--fixed`: the test's run
//! - `cargo xtask sanitize` the C importer test under gcc's ASan + UBSan
//! - `cargo xtask miri`     the FMI ABI and firmware-core tests under Miri
//! - `cargo xtask setup`    install what the tasks need (Debian packages as root, rustup parts, cargo-fuzz)
//! - `cargo xtask test`     set-up, then every test of the project (the README's test command)
#![forbid(unsafe_code)]

mod coeffs;
mod firmware;
mod fmu;
mod fuzz;
mod golden;
mod importers;
mod insn_count;
mod miri;
mod msrv;
mod placement;
mod sanitize;
mod setup;
mod slurm;
mod ssp;
mod util;

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (task, rest) = match args.split_first() {
        Some((t, r)) => (t.as_str(), r),
        None => ("help", &[][..]),
    };
    let result = match task {
        "fmu" => fmu::package().map(|_| ()),
        "qemu" => firmware::qemu(),
        "qemu-recording" => match rest {
            [file] => firmware::qemu_recording(std::path::Path::new(file)),
            _ => Err("usage: cargo xtask qemu-recording FILE.bin (tsd process REC.csv --frames FILE.bin writes one)".into()),
        },
        "coeffs" => coeffs::run(rest),
        "golden" => golden::run(rest),
        "fw-bench" => firmware::bench(),
        "fw-checks" => firmware::target_checks(),
        "paper" => paper(rest),
        "slurm" => slurm::run(),
        "fuzz" => fuzz::run(rest),
        "sanitize" => sanitize::run(),
        "miri" => miri::run(),
        "msrv" => msrv::check(),
        "setup" => setup::all(),
        "test" => test_all(),
        _ => {
            eprintln!("usage: cargo xtask <fmu|qemu|qemu-recording FILE.bin|coeffs [ORDER CUTOFF RATE]|golden|fw-checks|fw-bench|paper [tsd paper options]|slurm|fuzz [SECONDS|--fixed]|sanitize|miri|msrv|setup|test>");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask {task}: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The main job: package the FMU, run the detection-limit study (`tsd detectability`) into
/// `OUT/detectability` (its `--quick` with `--quick`), then the paper study, whose report.md
/// opens with a verdict citing both (`tsd paper --detectability OUT/detectability`). Each
/// study writes its own directory; report.md is written last.
fn paper(rest: &[String]) -> util::Result {
    let fmu = fmu::package_bridge_for_this_machine()?;
    // The binary that build made (`cargo run -p host-harness` would resolve features without
    // xtask's and compile host-harness again).
    let tsd_binary = fmu::tsd_binary();
    let tsd = |sub: &str, extra: &[String]| {
        util::run(
            std::process::Command::new(&tsd_binary)
                .arg(sub)
                .arg("--fmu")
                .arg(&fmu)
                .args(extra),
        )
    };
    // The options both studies share; the paper's own (--runs, --snr, ...) stay with it.
    let mut shared = Vec::new();
    let mut limits = None;
    let mut it = rest.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" | "--quiet" => shared.push(a.clone()),
            "--seed" | "--threads" => {
                shared.push(a.clone());
                shared.extend(it.next().cloned());
            }
            "--out" => {
                if let Some(dir) = it.next() {
                    let d = format!("{dir}/detectability");
                    shared.push("--out".into());
                    shared.push(d.clone());
                    limits = Some(d);
                }
            }
            _ => {}
        }
    }
    tsd("detectability", &shared)?;
    let mut args = rest.to_vec();
    if let Some(d) = limits {
        args.push("--detectability".into());
        args.push(d);
    }
    tsd("paper", &args)
}

/// Every test, after installing what is missing ([`setup::all`]): formatting, clippy, Rust
/// unit/integration tests and docs, FMU packaging + importer tests (fmpy, C), firmware target
/// checks and the QEMU golden-vector run, the sanitizers, every fuzz target briefly, the Slurm
/// array job. Prints the wall time of each step.
fn test_all() -> util::Result {
    let started = std::time::Instant::now();
    let mut times = Vec::new();
    let mut step = |name: &'static str, f: &mut dyn FnMut() -> util::Result| {
        let t0 = std::time::Instant::now();
        let r = f();
        times.push((name, t0.elapsed().as_secs_f64()));
        r.map_err(|e| format!("{name}: {e}"))
    };
    step("setup", &mut setup::all)?;
    step("fmt", &mut || {
        util::cargo(&["fmt", "--all", "--", "--check"])
    })?;
    step("clippy", &mut || {
        util::cargo(&[
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ])
    })?;
    step("msrv", &mut msrv::check)?;
    step("cargo test", &mut || {
        // Package first so the harness's end-to-end tests use this FMU instead of building
        // their own.
        let fmu = fmu::package()?;
        std::env::set_var("TSD_TEST_FMU", &fmu);
        util::cargo(&["test", "--workspace", "--release"])?;
        // That ran the doc-tests too. The API docs must build without a warning (broken
        // intra-doc links), and the in-process example must run.
        util::run(
            std::process::Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
                .args(["doc", "--no-deps", "--workspace"])
                .env("RUSTDOCFLAGS", "-D warnings"),
        )?;
        util::cargo(&[
            "run",
            "--release",
            "--quiet",
            "-p",
            "harness-core",
            "--example",
            "one_crossing",
        ])
    })?;
    step("importers", &mut importers::importer_tests)?;
    step("fw-checks", &mut firmware::target_checks)?;
    step("qemu", &mut firmware::qemu)?;
    step("sanitize", &mut sanitize::run)?;
    step("fuzz", &mut fuzz::smoke)?;
    step("slurm", &mut slurm::run)?;
    for (name, s) in &times {
        eprintln!("xtask test: {name:>10} {s:>6.0} s");
    }
    eprintln!(
        "xtask test: all passed ({:.0} s)",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
