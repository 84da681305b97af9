//! `cargo xtask fuzz [SECONDS]`: builds the cargo-fuzz targets of `fuzz/` (libFuzzer +
//! AddressSanitizer, nightly) and runs each for SECONDS (default 20) from its committed seeds
//! (`fuzz/seeds/<target>`) plus the working corpus (`fuzz/corpus/<target>`, not committed);
//! fails on any crash, panic, oracle failure, timeout or out-of-memory. Installs the nightly
//! toolchain (rustup) and cargo-fuzz (`cargo install --locked`) when missing. Prints the
//! executions and executions per second of each target.
use crate::util::{self, Result};
use std::process::Command;

/// The targets, in the order they run (`fuzz/fuzz_targets/<name>.rs`).
pub const TARGETS: [&str; 6] = [
    "state_bytes",
    "fmi_calls",
    "road_csv",
    "model_description",
    "tsd_cli",
    "processor_push",
];

/// Seconds per target when none are given.
const DEFAULT_SECONDS: u32 = 20;

/// `rustup run nightly <program>`.
pub fn nightly(program: &str) -> Command {
    let mut cmd = Command::new("rustup");
    cmd.args(["run", "nightly", program]);
    cmd
}

/// Installs the nightly toolchain (minimal profile) and `components` if missing.
pub fn ensure_nightly(components: &[&str]) -> Result {
    let have = nightly("rustc")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        util::run(Command::new("rustup").args([
            "toolchain",
            "install",
            "nightly",
            "--profile",
            "minimal",
        ]))?;
    }
    if !components.is_empty() {
        util::run(
            Command::new("rustup")
                .args(["component", "add", "--toolchain", "nightly"])
                .args(components),
        )?;
    }
    Ok(())
}

fn ensure_cargo_fuzz() -> Result {
    let have = nightly("cargo")
        .args(["fuzz", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        util::run(Command::new("cargo").args(["install", "cargo-fuzz", "--locked"]))?;
    }
    Ok(())
}

/// The value of libFuzzer's final `stat::NAME:` line.
fn stat(log: &str, name: &str) -> Option<u64> {
    log.lines()
        .find_map(|l| l.strip_prefix(&format!("stat::{name}:")))
        .and_then(|v| v.trim().parse().ok())
}

pub fn run(rest: &[String]) -> Result {
    let seconds = match rest.first() {
        None => DEFAULT_SECONDS,
        Some(s) => s
            .parse()
            .ok()
            .filter(|&n| n > 0)
            .ok_or_else(|| format!("SECONDS = {s}: expected a whole number >= 1"))?,
    };
    ensure_nightly(&[])?;
    ensure_cargo_fuzz()?;
    let dir = util::root().join("fuzz");
    let started = std::time::Instant::now();
    util::run_in(&dir, nightly("cargo").args(["fuzz", "build"]))?;
    eprintln!(
        "xtask fuzz: built in {:.0} s",
        started.elapsed().as_secs_f64()
    );
    let mut summary = Vec::new();
    for target in TARGETS {
        let corpus = dir.join("corpus").join(target);
        std::fs::create_dir_all(&corpus).map_err(|e| format!("{}: {e}", corpus.display()))?;
        eprintln!("xtask fuzz: {target} for {seconds} s");
        let out = nightly("cargo")
            .current_dir(&dir)
            .args(["fuzz", "run", target])
            .arg(&corpus)
            .arg(dir.join("seeds").join(target))
            .args([
                "--",
                &format!("-max_total_time={seconds}"),
                "-timeout=10",
                "-rss_limit_mb=2048",
                "-print_final_stats=1",
            ])
            .output()
            .map_err(|e| format!("cannot start cargo fuzz: {e}"))?;
        let log = String::from_utf8_lossy(&out.stderr);
        if !out.status.success() {
            let tail: Vec<&str> = log.lines().rev().take(80).collect();
            for line in tail.into_iter().rev() {
                eprintln!("{line}");
            }
            return Err(format!(
                "fuzz target {target} failed ({}); the input is in fuzz/artifacts/{target}/, \
                 reproduce with `cargo +nightly fuzz run {target} <file>` in fuzz/",
                out.status
            ));
        }
        let execs = stat(&log, "number_of_executed_units").unwrap_or(0);
        let per_second = stat(&log, "average_exec_per_sec").unwrap_or(0);
        summary.push(format!(
            "{target:>18}: {execs:>10} executions, {per_second:>7} exec/s"
        ));
    }
    for line in summary {
        eprintln!("xtask fuzz: {line}");
    }
    eprintln!(
        "xtask fuzz: no crash ({} targets, {:.0} s with the build)",
        TARGETS.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
