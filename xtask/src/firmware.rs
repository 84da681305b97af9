//! firmware-core target tasks: the thumbv7em build checks and the QEMU runs.
//!
//! - [`target_checks`]: builds the C staticlib (`cargo rustc --crate-type staticlib`), the Rust
//!   QEMU test firmware (firmware-core/qemu-test) and the C example (arm-none-eabi-gcc
//!   `-ffp-contract=off`) for thumbv7em-none-eabihf, fails if any linked image contains a panic
//!   path (`core::panicking` / `panic_bounds_check` symbols, arm-none-eabi-nm), prints
//!   arm-none-eabi-size.
//! - [`qemu`]: runs the Rust firmware, the C example and the interrupt-driven firmware
//!   (SysTick -> SPSC queue -> main loop, `-icount shift=0`) on QEMU mps2-an386 (Cortex-M4F)
//!   and mps2-an500 (Cortex-M7) and compares every output-stream hash with the host's
//!   (`firmware_core::golden::hash_text` of tests/golden/*.bin); fails on any difference.
//! - [`bench()`] (`cargo xtask fw-bench`): instructions per frame on mps2-an386 (Cortex-M4F),
//!   exact counts per function from the repository's QEMU TCG plugin ([`insn_count`],
//!   `xtask/qemu-plugin/`; needs qemu-system-arm, arm-none-eabi-nm and gcc).
use crate::insn_count;
use crate::util::{self, root, run_in, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

pub(crate) const TARGET: &str = "thumbv7em-none-eabihf";
const MACHINES: [(&str, &str, &str); 2] = [
    ("mps2-an386", "cortex-m4", "Cortex-M4F"),
    ("mps2-an500", "cortex-m7", "Cortex-M7"),
];
/// arm-none-eabi-gcc's target flags for the Cortex-M4F (hard-float ABI of thumbv7em-none-eabihf).
const M4F_GCC_FLAGS: [&str; 4] = [
    "-mcpu=cortex-m4",
    "-mthumb",
    "-mfloat-abi=hard",
    "-mfpu=fpv4-sp-d16",
];
const PANIC_SYMBOLS: [&str; 2] = ["core::panicking", "panic_bounds_check"];
const GOLDEN: [&str; 3] = ["engine5", "crossing5", "crossing3"];
/// The bench images (firmware-core/qemu-test/src/bin/bench*.rs) and what each measures.
const BENCHES: [(&str, &str); 6] = [
    (
        "bench",
        "every channel (3 indicators x fixed + f32), accelerating crossing5",
    ),
    (
        "bench_issue",
        "issue frame (curvature w/o pitch + kurtosis x fixed + f32), accelerating crossing5",
    ),
    (
        "bench_issue_fixed",
        "issue frame, Q31 fixed-point filters only, accelerating crossing5",
    ),
    (
        "bench_issue_float",
        "issue frame, f32 filters only, accelerating crossing5",
    ),
    ("bench_const", "every channel, constant-speed engine5"),
    ("bench_issue_const", "issue frame, constant-speed engine5"),
];
/// The functions a bench frame executes, by demangled-name substring: the image's
/// `bench_push` wrapper and the firmware_core, compiler-builtins and libm code it calls.
const BENCH_SYMBOLS: [&str; 5] = [
    "bench_push",
    "firmware_core",
    "compiler_builtins",
    "__aeabi",
    "libm",
];

/// The artefacts of a target build.
struct Images {
    staticlib: PathBuf,
    rust_firmware: PathBuf,
    /// The [`BENCHES`] images, in that order.
    rust_benches: Vec<PathBuf>,
    /// SysTick interrupt -> SPSC queue -> main loop, on the engine crossing.
    rust_isr: PathBuf,
    c_example: PathBuf,
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
}

fn cargo_bin() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

/// Fails with an install hint if a tool or the rustup target is missing.
fn require_tools() -> Result {
    for (tool, pkg) in [
        ("qemu-system-arm", "qemu-system-arm"),
        (
            "arm-none-eabi-gcc",
            "gcc-arm-none-eabi libnewlib-arm-none-eabi",
        ),
        ("arm-none-eabi-nm", "binutils-arm-none-eabi"),
        ("arm-none-eabi-size", "binutils-arm-none-eabi"),
    ] {
        if !util::installed(tool) {
            return Err(format!(
                "`{tool}` not found: install it with `sudo apt-get install {pkg}`"
            ));
        }
    }
    let targets = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output();
    if let Ok(out) = targets {
        if !String::from_utf8_lossy(&out.stdout)
            .lines()
            .any(|l| l.trim() == TARGET)
        {
            return Err(format!(
                "rust target {TARGET} not installed: run `rustup target add {TARGET}`"
            ));
        }
    }
    Ok(())
}

fn build() -> Result<Images> {
    require_tools()?;
    let root = root();
    let target = target_dir();
    // 1. The C staticlib (firmware-core is rlib-only in its Cargo.toml), link-time optimised
    //    as one codegen unit: LTO is what drops core's unused panicking code from the archive
    //    (the workspace's release profile has no LTO, for build speed on the host).
    run_in(
        &root,
        Command::new(cargo_bin())
            .args([
                "rustc",
                "-p",
                "firmware-core",
                "--release",
                "--target",
                TARGET,
                "--crate-type",
                "staticlib",
                // Tuned for the benchmark CPU like the C example's -mcpu=cortex-m4 (runs on the
                // M7 too; bit-exactness does not depend on it: checked by `cargo xtask qemu`).
                "--",
                "-C",
                "target-cpu=cortex-m4",
            ])
            .env("CARGO_PROFILE_RELEASE_LTO", "thin")
            .env("CARGO_PROFILE_RELEASE_CODEGEN_UNITS", "1"),
    )?;
    let staticlib = target.join(TARGET).join("release/libfirmware_core.a");
    // 2. The Rust test firmware (its own workspace, own target dir).
    let qemu_dir = root.join("firmware-core/qemu-test");
    let qemu_target = target.join("qemu-test");
    run_in(
        &qemu_dir,
        Command::new(cargo_bin())
            .args(["build", "--release", "--bins"])
            .env("CARGO_TARGET_DIR", &qemu_target),
    )?;
    let bins = qemu_target.join(TARGET).join("release");
    // 3. The C example against the staticlib.
    let c_dir = root.join("firmware-core/examples/c");
    let c_example = target.join(TARGET).join("release/c_example.elf");
    run_in(
        &root,
        Command::new("arm-none-eabi-gcc")
            .args(M4F_GCC_FLAGS)
            .arg("-O2")
            .args([
                "-ffp-contract=off",
                "-ffreestanding",
                "-nostdlib",
                "-Wall",
                "-Wextra",
                "-Werror",
            ])
            .arg(format!(
                "-I{}",
                root.join("firmware-core/include").display()
            ))
            .arg(format!(
                "-DGOLDEN_DIR={}",
                root.join("tests/golden").display()
            ))
            .args(["-Wl,--gc-sections", "-Wl,-z,noexecstack", "-T"])
            .arg(c_dir.join("link.ld"))
            .arg("-o")
            .arg(&c_example)
            .args(["startup.c", "main.c", "golden.S"].map(|f| c_dir.join(f)))
            .arg(&staticlib)
            .arg("-lgcc"),
    )?;
    Ok(Images {
        staticlib,
        rust_firmware: bins.join("firmware-core-qemu-test"),
        rust_benches: BENCHES.iter().map(|(bin, _)| bins.join(bin)).collect(),
        rust_isr: bins.join("isr"),
        c_example,
    })
}

/// Thumb release builds; fails if a linked image has a panic path; prints sizes.
pub fn target_checks() -> Result {
    let img = build()?;
    let mut bad = Vec::new();
    for elf in [&img.rust_firmware, &img.rust_isr, &img.c_example]
        .into_iter()
        .chain(&img.rust_benches)
    {
        let syms = util::output(Command::new("arm-none-eabi-nm").arg("-C").arg(elf))?;
        for line in syms
            .lines()
            .filter(|l| PANIC_SYMBOLS.iter().any(|p| l.contains(p)))
        {
            bad.push(format!("{}: {line}", elf.display()));
        }
    }
    // The header compiles as C99 and C++ and its layouts match Rust's (static asserts).
    let header_check = root().join("tests/c/firmware/header_check.c");
    for lang in [["-x", "c", "-std=c99"], ["-x", "c++", "-std=c++11"]] {
        run_in(
            &root(),
            Command::new("arm-none-eabi-gcc")
                .args(M4F_GCC_FLAGS)
                .args(["-Wall", "-Wextra", "-Werror", "-fsyntax-only"])
                .args(lang)
                .arg(format!(
                    "-I{}",
                    root().join("firmware-core/include").display()
                ))
                .arg(&header_check),
        )?;
    }
    // The staticlib's own object must define the C API and reference no panic function.
    // (Members that are LLVM bitcode are unreadable to nm; the linked C example above covers
    // them.)
    let lib_syms = util::output(
        Command::new("arm-none-eabi-nm")
            .arg("-C")
            .arg(&img.staticlib),
    )?;
    for line in lib_syms
        .lines()
        .filter(|l| l.trim_start().starts_with("U "))
    {
        if PANIC_SYMBOLS.iter().any(|p| line.contains(p)) {
            bad.push(format!(
                "{}: references {}",
                img.staticlib.display(),
                line.trim()
            ));
        }
    }
    for f in [
        "tsd_processor_init",
        "tsd_processor_push",
        "tsd_config_default",
    ] {
        if !lib_syms.lines().any(|l| l.ends_with(&format!(" T {f}"))) {
            bad.push(format!("{}: {f} not exported", img.staticlib.display()));
        }
    }
    print!(
        "{}",
        util::output(Command::new("arm-none-eabi-size").args([
            &img.rust_firmware,
            &img.rust_benches[0],
            &img.rust_isr,
            &img.c_example
        ]))?
    );
    // Flash of the processing alone: firmware_core's functions and the builtins they call, as
    // linked into the C example.
    let sized = util::output(
        Command::new("arm-none-eabi-nm")
            .args(["-S", "-C", "--size-sort"])
            .arg(&img.c_example),
    )?;
    let mut flash = 0u64;
    for l in sized.lines() {
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() >= 4 && matches!(f[2], "t" | "T" | "r" | "R") {
            let name = f[3..].join(" ");
            let ours = name.starts_with("firmware_core::")
                || name.starts_with("tsd_")
                || name.starts_with("compiler_builtins::")
                || name.starts_with("__aeabi")
                || name.starts_with("libm::")
                || name.starts_with("fixed::");
            if ours && !name.contains("golden") {
                flash += u64::from_str_radix(f[1], 16).unwrap_or(0);
            }
        }
    }
    eprintln!("firmware-core flash in the C example (firmware_core + builtins + libm): {flash} B");
    if bad.is_empty() {
        eprintln!("target checks: no panic path in the thumbv7em release images");
        Ok(())
    } else {
        Err(format!(
            "panic path in the target build:\n{}",
            bad.join("\n")
        ))
    }
}

fn run_qemu(elf: &Path, machine: &str, cpu: &str) -> Result<String> {
    let out = Command::new("timeout")
        .args([
            "120",
            "qemu-system-arm",
            "-machine",
            machine,
            "-cpu",
            cpu,
            "-nographic",
        ])
        // Deterministic virtual time (1 instruction = 1 ns): the interrupt-driven firmware
        // sees its SysTick at the same instruction every run.
        .args(["-icount", "shift=0"])
        .args(["-semihosting-config", "enable=on,target=native", "-kernel"])
        .arg(elf)
        .output()
        .map_err(|e| format!("cannot start qemu-system-arm: {e}"))?;
    // Semihosting text may arrive on stdout or stderr depending on the call.
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    if !out.status.success() {
        return Err(format!(
            "{} on {machine} exited with {}:\n{text}",
            elf.display(),
            out.status
        ));
    }
    Ok(text)
}

/// Splits firmware output into `(name, "frames N\n" + hash lines)` per golden vector.
fn split_by_golden(text: &str) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = Vec::new();
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("golden ") {
            let (name, frames) = rest.split_once(' ').unwrap_or((rest, ""));
            v.push((name.to_string(), format!("{frames}\n")));
        } else if let Some((_, body)) = v.last_mut() {
            if line.contains('=') {
                body.push_str(line);
                body.push('\n');
            }
        }
    }
    v
}

/// Golden vectors on emulated M4F and M7 (Rust firmware and C example) vs the host hashes.
pub fn qemu() -> Result {
    let img = build()?;
    let mut expected = Vec::new();
    for name in GOLDEN {
        let path = root().join(format!("tests/golden/{name}.bin"));
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        expected.push((name.to_string(), firmware_core::golden::hash_text(&bytes)?));
    }
    let mut failures = Vec::new();
    for (machine, cpu, label) in MACHINES {
        for (what, elf) in [
            ("Rust firmware", &img.rust_firmware),
            ("C example", &img.c_example),
        ] {
            let got = split_by_golden(&run_qemu(elf, machine, cpu)?);
            if got == expected {
                eprintln!(
                    "qemu {machine} ({label}), {what}: all {} streams x {} vectors match the host",
                    firmware_core::hash::STREAMS,
                    GOLDEN.len()
                );
            } else {
                failures.push(format!(
                    "{what} on {machine}: got {got:?}\nexpected {expected:?}"
                ));
            }
        }
        // The interrupt-driven acquisition path on the engine crossing.
        let got = split_by_golden(&run_qemu(&img.rust_isr, machine, cpu)?);
        if got.len() == 1 && got[0] == expected[0] {
            eprintln!(
                "qemu {machine} ({label}), SysTick -> SPSC queue -> main loop: engine5 matches the host"
            );
        } else {
            failures.push(format!(
                "interrupt-driven firmware on {machine}: got {got:?}\nexpected {:?}",
                expected[0]
            ));
        }
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "output hashes differ from the host:\n{}",
            failures.join("\n")
        ))
    }
}

/// `cargo xtask fw-bench`: instructions per frame on Cortex-M4F, counted exactly by
/// [`insn_count`] in the functions of [`BENCH_SYMBOLS`], for each of the [`BENCHES`] images.
pub fn bench() -> Result {
    let img = build()?;
    let counter = insn_count::Counter::new(&target_dir())?;
    let mut summary = Vec::new();
    for (elf, (_, what)) in img.rust_benches.iter().zip(BENCHES) {
        let counts = counter.count(elf, &BENCH_SYMBOLS)?;
        let frames = bench_frames(&counts.output).ok_or_else(|| {
            format!(
                "{}: no `bench frames N check C` line in:\n{}",
                elf.display(),
                counts.output
            )
        })?;
        print!("{}", counts.output);
        println!("total instructions: {}", counts.total);
        // Init-time code (config derivation, f64 helpers) runs once; it is included anyway.
        let mut counted = 0u64;
        for (symbol, n) in &counts.ranges {
            println!("{:<60} {n:>12}", symbol.name);
            counted += n;
        }
        let per_frame = counted as f64 / frames as f64;
        println!(
            "{what}: instructions per frame (M4F, {counted} in the symbols above / {frames} frames): {per_frame:.1}\n"
        );
        summary.push((what, per_frame));
    }
    println!("instructions per frame on Cortex-M4F (goal: <= 350):");
    for (what, per_frame) in summary {
        println!("  {per_frame:7.1}  {what}");
    }
    Ok(())
}

/// The frame count N of a bench image's `bench frames N check C` line.
fn bench_frames(output: &str) -> Option<u64> {
    output.lines().find_map(|l| {
        l.strip_prefix("bench frames ")
            .and_then(|r| r.split_whitespace().next()?.parse().ok())
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn bench_line_gives_the_frame_count() {
        let out = "semihosting says hi\nbench frames 2997 check 3679783587\n";
        assert_eq!(super::bench_frames(out), Some(2997));
        assert_eq!(super::bench_frames("bench frames x check 1\n"), None);
        assert_eq!(super::bench_frames(""), None);
    }
}
