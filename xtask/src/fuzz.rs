//! The cargo-fuzz targets of `fuzz/` (libFuzzer + AddressSanitizer, nightly; cargo-fuzz and
//! nightly installed when missing). Both entry points build every target, run each, fail on
//! any crash, panic, oracle failure, timeout or out-of-memory and print the executions and
//! executions per second of each target.
//!
//! - [`run`] (`cargo xtask fuzz [SECONDS]`): each target for SECONDS (default 20) from its
//!   committed seeds (`fuzz/seeds/<target>`) plus the growing working corpus
//!   (`fuzz/corpus/<target>`, not committed).
//! - [`smoke`] (the fuzz step of `cargo xtask test`, or `cargo xtask fuzz --fixed`): a fixed number of executions per target
//!   with libFuzzer seed 1 from the committed seeds alone, so the same build repeats the same
//!   inputs.
use crate::setup::{ensure_cargo_fuzz, nightly};
use crate::util::{self, Result};
use std::path::Path;
use std::time::Instant;

/// The targets, in the order they run (`fuzz/fuzz_targets/<name>.rs`), with the executions
/// each gets in the test command (about 10-40 s each on an idle core).
pub const TARGETS: [(&str, u64); 9] = [
    ("state_bytes", 10_000),
    ("fmi_calls", 10_000),
    ("processor_state_bytes", 20_000),
    ("processor_calls", 10_000),
    ("road_csv", 200_000),
    ("model_description", 20_000),
    ("tsd_cli", 20_000),
    ("processor_push", 50_000),
    ("recording_csv", 100_000),
];

/// Seconds per target of `cargo xtask fuzz` when none are given.
const DEFAULT_SECONDS: u32 = 20;

/// The test command's cap per target, s: on a slow or loaded machine a target stops here
/// (fewer executions, no longer the same inputs) so the step stays within minutes.
const SMOKE_CAP_SECONDS: u32 = 60;

/// The value of libFuzzer's final `stat::NAME:` line.
fn stat(log: &str, name: &str) -> Option<u64> {
    log.lines()
        .find_map(|l| l.strip_prefix(&format!("stat::{name}:")))
        .and_then(|v| v.trim().parse().ok())
}

/// `cargo xtask fuzz [SECONDS | --fixed]` (`--fixed`: the test command's [`smoke`] run).
pub fn run(rest: &[String]) -> Result {
    let seconds = match rest.first() {
        None => DEFAULT_SECONDS,
        Some(s) if s == "--fixed" => return smoke(),
        Some(s) => s
            .parse()
            .ok()
            .filter(|&n| n > 0)
            .ok_or_else(|| format!("SECONDS = {s}: expected a whole number >= 1"))?,
    };
    let dir = util::root().join("fuzz");
    fuzz_all(|target| {
        let corpus = dir.join("corpus").join(target);
        std::fs::create_dir_all(&corpus).map_err(|e| format!("{}: {e}", corpus.display()))?;
        Ok((
            corpus,
            vec![format!("-max_total_time={seconds}")],
            format!("{seconds} s"),
        ))
    })
}

/// The fuzz step of `cargo xtask test`.
pub fn smoke() -> Result {
    let scratch = util::root().join("fuzz/target/smoke");
    fuzz_all(|target| {
        let runs = TARGETS
            .iter()
            .find(|(t, _)| *t == target)
            .map_or(0, |&(_, n)| n);
        let corpus = scratch.join(target);
        if corpus.exists() {
            std::fs::remove_dir_all(&corpus).map_err(|e| format!("{}: {e}", corpus.display()))?;
        }
        std::fs::create_dir_all(&corpus).map_err(|e| format!("{}: {e}", corpus.display()))?;
        Ok((
            corpus,
            vec![
                "-seed=1".into(),
                format!("-runs={runs}"),
                format!("-max_total_time={SMOKE_CAP_SECONDS}"),
            ],
            format!("{runs} executions, seed 1"),
        ))
    })
}

/// Builds the targets and runs each; `plan(target)` gives the corpus directory libFuzzer
/// writes to (the committed seeds are read after it), the budget flags and their description.
fn fuzz_all(plan: impl Fn(&str) -> Result<(std::path::PathBuf, Vec<String>, String)>) -> Result {
    ensure_cargo_fuzz()?;
    let dir = util::root().join("fuzz");
    let started = Instant::now();
    util::run_in(&dir, nightly("cargo").args(["fuzz", "build"]))?;
    eprintln!(
        "xtask fuzz: built in {:.0} s",
        started.elapsed().as_secs_f64()
    );
    // Every target runs even when one fails, so one run shows all that are broken.
    let mut summary = Vec::new();
    let mut failed = Vec::new();
    for (target, _) in TARGETS {
        let (corpus, budget, what) = plan(target)?;
        eprintln!("xtask fuzz: {target} ({what})");
        let t0 = Instant::now();
        let (log, ok) = run_target(&dir, target, &corpus, &budget)?;
        let execs = stat(&log, "number_of_executed_units").unwrap_or(0);
        let per_second = stat(&log, "average_exec_per_sec").unwrap_or(0);
        summary.push(format!(
            "{target:>18}: {execs:>10} executions, {per_second:>7} exec/s, {:>4.0} s{}",
            t0.elapsed().as_secs_f64(),
            if ok { "" } else { ", FAILED" }
        ));
        if !ok {
            failed.push(target);
        }
    }
    for line in summary {
        eprintln!("xtask fuzz: {line}");
    }
    let total = started.elapsed().as_secs_f64();
    if !failed.is_empty() {
        return Err(format!(
            "{} failed; each failing input is in fuzz/artifacts/<target>/, reproduce with \
             `cargo +nightly fuzz run <target> <file>` in fuzz/ ({total:.0} s with the build)",
            failed.join(", ")
        ));
    }
    eprintln!(
        "xtask fuzz: no crash ({} targets, {total:.0} s with the build)",
        TARGETS.len()
    );
    Ok(())
}

/// One libFuzzer run of `target`: its log (stderr) and whether it passed; on failure the tail
/// of the log is printed (the failing input and its stack).
fn run_target(
    dir: &Path,
    target: &str,
    corpus: &Path,
    budget: &[String],
) -> Result<(String, bool)> {
    let out = nightly("cargo")
        .current_dir(dir)
        .args(["fuzz", "run", target])
        .arg(corpus)
        .arg(dir.join("seeds").join(target))
        .arg("--")
        .args(budget)
        .args(["-timeout=10", "-rss_limit_mb=2048", "-print_final_stats=1"])
        .output()
        .map_err(|e| format!("cannot start cargo fuzz: {e}"))?;
    let log = String::from_utf8_lossy(&out.stderr).into_owned();
    if !out.status.success() {
        let tail: Vec<&str> = log.lines().rev().take(80).collect();
        for line in tail.into_iter().rev() {
            eprintln!("{line}");
        }
        eprintln!("xtask fuzz: {target} failed ({})", out.status);
    }
    Ok((log, out.status.success()))
}
