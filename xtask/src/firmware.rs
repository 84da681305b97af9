//! firmware-core target tasks: the thumbv7em build checks and the QEMU runs.
//!
//! - [`target_checks`]: builds the C staticlib the documented way ([`STATICLIB_COMMAND`], the
//!   workspace's `[profile.firmware]`), the Rust QEMU test firmware (firmware-core/qemu-test)
//!   and the C examples (`firmware-core/examples/c/commands.sh`, [`C_COMMANDS`]) for thumbv7em-none-eabihf,
//!   fails if the staticlib or any linked image contains a panic path (`core::panicking` /
//!   `panic_bounds_check` symbols, arm-none-eabi-nm), compiles tests/c/firmware/header_check.c
//!   (every name of the header) for the host and the Cortex-M4F as C99, C11 and C++11, prints
//!   arm-none-eabi-size.
//! - [`qemu`]: runs the Rust firmware, the C example, the interrupt-driven Rust firmware and
//!   its C counterpart (SysTick -> SPSC queue -> main loop, `-icount shift=0`) on QEMU
//!   mps2-an386 (Cortex-M4F) and mps2-an500 (Cortex-M7), and the C example on this PC against
//!   the host build of the C library; compares every output-stream hash with the host's
//!   (`firmware_core::golden::hash_text` of tests/golden/*.bin) and the C type sizes of the
//!   Cortex-M with the PC's; checks the stack a `tsd_processor_push` needs (measured by the C
//!   example in QEMU) against [`PUSH_STACK_BUDGET`]; fails on any difference.
//! - [`qemu_recording`] (`cargo xtask qemu-recording FILE.bin`): a recording's frame log
//!   (`tsd process REC.csv --frames FILE.bin`) replayed by the `recording` image on both
//!   machines, every stream hash compared with the host's; [`qemu`] does it for one simulated
//!   recording, the way a user's goes.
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
/// The one command that builds the C library for the Cortex-M (firmware-core/README.md); the
/// `firmware` profile (workspace Cargo.toml) is one codegen unit with LTO, which drops core's
/// panicking code, and .cargo/config.toml sets `-C target-cpu=cortex-m4` for the target.
pub(crate) const STATICLIB_COMMAND: [&str; 10] = [
    "rustc",
    "-p",
    "firmware-core",
    "--profile",
    "firmware",
    "--target",
    TARGET,
    "--crate-type",
    "staticlib",
    "--quiet",
];
/// The host build of the C library (std's panic handler), for the C example on the PC.
const HOST_STATICLIB_COMMAND: [&str; 10] = [
    "rustc",
    "-p",
    "firmware-core",
    "--profile",
    "firmware",
    "--features",
    "std",
    "--crate-type",
    "staticlib",
    "--quiet",
];
/// Stack bytes one `tsd_processor_push` may use on the Cortex-M4F (the C example measures it by
/// stack painting in QEMU; firmware-core/README.md gives the measured figure).
const PUSH_STACK_BUDGET: u32 = 320;
const PANIC_SYMBOLS: [&str; 2] = ["core::panicking", "panic_bounds_check"];
const GOLDEN: [&str; 3] = ["engine5", "crossing5", "crossing3"];
/// The bench images (firmware-core/qemu-test/src/bin/bench*.rs) and what each measures.
const BENCHES: [(&str, &str); 8] = [
    (
        "bench",
        "every channel (3 indicators x fixed + f32), accelerating crossing5",
    ),
    (
        "bench_study",
        "study channels (curvature w/o pitch + kurtosis x fixed + f32), accelerating crossing5",
    ),
    (
        "bench_study_fixed",
        "study channels, Q31 fixed-point filters only, accelerating crossing5",
    ),
    (
        "bench_study_float",
        "study channels, f32 filters only, accelerating crossing5",
    ),
    ("bench_const", "every channel, constant-speed engine5"),
    (
        "bench_study_const",
        "study channels, constant-speed engine5",
    ),
    (
        "bench_gap",
        "every channel, every frame after a 10-frame gap (interpolated), crossing5",
    ),
    (
        "bench_restart",
        "every channel, every frame a restart (gap > max_gap_frames), crossing5",
    ),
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
    /// The C counterpart of `rust_isr` (firmware-core/examples/c/isr.c).
    c_isr: PathBuf,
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

/// A cargo command for firmware-core's target builds: RUSTFLAGS from the environment would
/// replace the repository's `target-cpu` setting, so it is cleared.
fn cargo_cmd() -> Command {
    let mut c = Command::new(cargo_bin());
    c.env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS");
    c
}

/// The C examples' build and QEMU commands: `firmware-core/examples/c/commands.sh`, the script
/// firmware-core/README.md documents ([`documented_build`]).
const C_COMMANDS: &str = "firmware-core/examples/c/commands.sh";

/// `sh C_COMMANDS ARGS`, run from the workspace root.
fn c_commands(args: &[&str]) -> Command {
    let mut c = Command::new("sh");
    c.arg(root().join(C_COMMANDS))
        .args(args)
        .current_dir(root());
    c
}

/// Builds one C example with [`C_COMMANDS`]; returns the image it wrote.
fn build_c_example(args: &[&str]) -> Result<PathBuf> {
    let out = util::output(&mut c_commands(args))?;
    Ok(PathBuf::from(out.trim()))
}

fn build() -> Result<Images> {
    require_tools()?;
    let root = root();
    let target = target_dir();
    // 1. The C staticlib, the documented way (STATICLIB_COMMAND).
    run_in(&root, cargo_cmd().args(STATICLIB_COMMAND))?;
    let staticlib = target.join(TARGET).join("firmware/libfirmware_core.a");
    // 2. The Rust test firmware (its own workspace, own target dir).
    let qemu_dir = root.join("firmware-core/qemu-test");
    let qemu_target = target.join("qemu-test");
    run_in(
        &qemu_dir,
        cargo_cmd()
            .args(["build", "--release", "--bins"])
            .env("CARGO_TARGET_DIR", &qemu_target),
    )?;
    let bins = qemu_target.join(TARGET).join("release");
    // 3. The C examples against the staticlib.
    let c_example = build_c_example(&["cortex-m", "main"])?;
    let c_isr = build_c_example(&["cortex-m", "isr"])?;
    Ok(Images {
        staticlib,
        rust_firmware: bins.join("firmware-core-qemu-test"),
        rust_benches: BENCHES.iter().map(|(bin, _)| bins.join(bin)).collect(),
        rust_isr: bins.join("isr"),
        c_example,
        c_isr,
    })
}

/// The C library for this PC (`--features std`: std's panic handler) and the C example
/// (main.c) linked against it; returns the executable.
fn build_host_c_example() -> Result<PathBuf> {
    let root = root();
    run_in(&root, cargo_cmd().args(HOST_STATICLIB_COMMAND))?;
    build_c_example(&["host"])
}

/// firmware-core/README.md gives the two library builds as xtask runs them (without `--quiet`)
/// and the [`C_COMMANDS`] lines xtask runs.
fn documented_build() -> Result {
    let path = root().join("firmware-core/README.md");
    let readme = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines: Vec<String> = [&STATICLIB_COMMAND, &HOST_STATICLIB_COMMAND]
        .iter()
        .map(|cmd| format!("cargo {}", cmd[..cmd.len() - 1].join(" ")))
        .collect();
    lines.extend(
        ["cortex-m main", "cortex-m isr", "host"]
            .iter()
            .map(|args| format!("{C_COMMANDS} {args}")),
    );
    for (machine, cpu, _) in MACHINES {
        lines.push(format!(
            "{C_COMMANDS} qemu target/{TARGET}/firmware/c_example.elf {machine} {cpu}"
        ));
    }
    for line in lines {
        if !readme.lines().any(|l| l.trim() == line) {
            return Err(format!(
                "{} does not document the command xtask runs: `{line}`",
                path.display()
            ));
        }
    }
    Ok(())
}

/// Every name the header declares: macros, enum constants, typedef'd types, functions.
fn header_names(header: &str) -> Vec<String> {
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    let mut names = Vec::new();
    for line in header.lines() {
        let t = line.trim_start();
        if t.starts_with("//") {
            continue;
        }
        let name = if let Some(rest) = t.strip_prefix("#define ") {
            ident(rest)
        } else if let Some(rest) = t.strip_prefix("} ") {
            ident(rest)
        } else if t.starts_with("TSD_") && t.contains(" = ") {
            ident(t)
        } else if let Some(i) = t.find("tsd_") {
            if t.contains('(') {
                ident(&t[i..])
            } else {
                String::new()
            }
        } else {
            String::new()
        };
        if !name.is_empty() && name != "FIRMWARE_CORE_H" && !names.contains(&name) {
            names.push(name);
        }
    }
    names
}

/// The header compiles, for the host (gcc) and the Cortex-M4F (arm-none-eabi-gcc), as C99
/// (`-pedantic`), C11 and C++11 with warnings as errors, in a file that uses every name it
/// declares and pins the layouts (tests/c/firmware/header_check.c).
fn check_header() -> Result {
    let root = root();
    let header = std::fs::read_to_string(root.join("firmware-core/include/firmware_core.h"))
        .map_err(|e| format!("firmware_core.h: {e}"))?;
    let check = root.join("tests/c/firmware/header_check.c");
    let text = std::fs::read_to_string(&check).map_err(|e| format!("{}: {e}", check.display()))?;
    let words: std::collections::HashSet<&str> = text
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .collect();
    let names = header_names(&header);
    let unused: Vec<&String> = names
        .iter()
        .filter(|n| !words.contains(n.as_str()))
        .collect();
    if names.len() < 40 || !unused.is_empty() {
        return Err(format!(
            "{} does not use every name of the header ({} found), missing: {unused:?}",
            check.display(),
            names.len()
        ));
    }
    let obj = target_dir().join("header_check.o");
    let langs: [&[&str]; 3] = [
        &["-x", "c", "-std=c99", "-pedantic"],
        &["-x", "c", "-std=c11", "-pedantic"],
        &["-x", "c++", "-std=c++11"],
    ];
    for (cc, flags) in [("gcc", &[][..]), ("arm-none-eabi-gcc", &M4F_GCC_FLAGS[..])] {
        for lang in langs {
            run_in(
                &root,
                Command::new(cc)
                    .args(flags)
                    .args(["-Wall", "-Wextra", "-Werror", "-c", "-o"])
                    .arg(&obj)
                    .args(lang)
                    .arg(format!(
                        "-I{}",
                        root.join("firmware-core/include").display()
                    ))
                    .arg(&check),
            )?;
        }
    }
    eprintln!(
        "header: {} names, all used by header_check.c, compile for x86-64 and Cortex-M4F as C99, C11, C++11",
        names.len()
    );
    Ok(())
}

/// Thumb builds (the C library by [`STATICLIB_COMMAND`]); fails if the library or a linked image
/// has a panic path or the header check fails; prints sizes.
pub fn target_checks() -> Result {
    documented_build()?;
    let img = build()?;
    let mut bad = Vec::new();
    for elf in [
        &img.rust_firmware,
        &img.rust_isr,
        &img.c_example,
        &img.c_isr,
    ]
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
    check_header()?;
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
            &img.c_example,
            &img.c_isr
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
    let qemu = c_commands(&["qemu", &elf.to_string_lossy(), machine, cpu]);
    let out = Command::new("timeout")
        .arg("120")
        .arg(qemu.get_program())
        .args(qemu.get_args())
        .current_dir(root())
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

/// The `sizeof NAME N` lines the C example prints first.
fn c_sizes(text: &str) -> Vec<(String, u32)> {
    text.lines()
        .filter_map(|l| {
            let (name, n) = l.strip_prefix("sizeof ")?.split_once(' ')?;
            Some((name.to_string(), n.trim().parse().ok()?))
        })
        .collect()
}

/// The bytes of the C example's `stack tsd_processor_push N B` line.
fn push_stack(text: &str) -> Option<u32> {
    text.lines().find_map(|l| {
        l.strip_prefix("stack tsd_processor_push ")?
            .split_whitespace()
            .next()?
            .parse()
            .ok()
    })
}

/// Golden vectors on emulated M4F and M7 (Rust firmware, C example, both interrupt-driven
/// variants) and on this PC (the C example against the host C library) vs the host hashes.
pub fn qemu() -> Result {
    let img = build()?;
    let host_c = build_host_c_example()?;
    let mut expected = Vec::new();
    for name in GOLDEN {
        let path = root().join(format!("tests/golden/{name}.bin"));
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        expected.push((name.to_string(), firmware_core::golden::hash_text(&bytes)?));
    }
    let mut failures = Vec::new();
    let mut arm_sizes = Vec::new();
    for (machine, cpu, label) in MACHINES {
        for (what, elf) in [
            ("Rust firmware", &img.rust_firmware),
            ("C example", &img.c_example),
        ] {
            let text = run_qemu(elf, machine, cpu)?;
            let got = split_by_golden(&text);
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
            if what == "C example" {
                arm_sizes = c_sizes(&text);
                match push_stack(&text) {
                    Some(b) if b <= PUSH_STACK_BUDGET => eprintln!(
                        "qemu {machine} ({label}): tsd_processor_push used at most {b} B of stack (budget {PUSH_STACK_BUDGET} B)"
                    ),
                    other => failures.push(format!(
                        "C example on {machine}: tsd_processor_push stack {other:?} B, budget {PUSH_STACK_BUDGET} B"
                    )),
                }
            }
        }
        // The interrupt-driven acquisition path on the engine crossing, in Rust and in C.
        for (what, elf) in [("Rust", &img.rust_isr), ("C", &img.c_isr)] {
            let got = split_by_golden(&run_qemu(elf, machine, cpu)?);
            if got.len() == 1 && got[0] == expected[0] {
                eprintln!(
                    "qemu {machine} ({label}), {what} SysTick -> SPSC queue -> main loop: engine5 matches the host"
                );
            } else {
                failures.push(format!(
                    "interrupt-driven {what} firmware on {machine}: got {got:?}\nexpected {:?}",
                    expected[0]
                ));
            }
        }
    }
    // The C API on this PC: the same example, the host build of the library.
    let out = Command::new(&host_c)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", host_c.display()))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let got = split_by_golden(&text);
    if out.status.success() && got == expected {
        eprintln!(
            "host C example ({}): all {} streams x {} vectors match",
            std::env::consts::ARCH,
            firmware_core::hash::STREAMS,
            GOLDEN.len()
        );
    } else {
        failures.push(format!(
            "host C example ({}): got {got:?}\nexpected {expected:?}",
            out.status
        ));
    }
    // Equal on both, except the enum types: 1 byte on arm-none-eabi (short enums), 4 on the PC.
    let host_sizes = c_sizes(&text);
    let agree = arm_sizes.len() == host_sizes.len()
        && arm_sizes.iter().zip(&host_sizes).all(|((a, m), (h, n))| {
            a == h
                && if ["TsdConfigField", "TsdIndicator", "TsdShiftMode"].contains(&a.as_str()) {
                    (*m, *n) == (1, 4)
                } else {
                    m == n
                }
        });
    if host_sizes.len() >= 8 && agree {
        let list: Vec<String> = arm_sizes
            .iter()
            .zip(&host_sizes)
            .map(|((name, m), (_, n))| format!("{name} {m}/{n}"))
            .collect();
        eprintln!("C sizeof (Cortex-M/PC): {}", list.join(", "));
    } else {
        failures.push(format!(
            "C type sizes differ: Cortex-M {arm_sizes:?}, host {host_sizes:?}"
        ));
    }
    if !failures.is_empty() {
        return Err(format!(
            "output hashes differ from the host:\n{}",
            failures.join("\n")
        ));
    }
    // A recording the way a user's goes: simulated, written as CSV, read back, its frame log
    // (what `tsd process --frames` writes), replayed on both machines.
    let log = simulated_recording_log()?;
    let path = target_dir().join("qemu-test/simulated_recording.bin");
    std::fs::write(&path, &log).map_err(|e| format!("{}: {e}", path.display()))?;
    qemu_recording(&path)
}

/// The frame log of a recording unlike the golden vectors: the 3-sensor TSD (2 m) at
/// 15 m/s over a 20 % crack, SNR 75 dB, seed 3, simulated in-process, through its CSV text.
fn simulated_recording_log() -> Result<Vec<u8>> {
    use fmu::model::{Noise, Params, SensorLayout};
    use harness_core::recording::{self, process::FirmwareOptions, Recording};
    let params = Params {
        sensors: SensorLayout::Three,
        speed: 15.0,
        damage: 0.2,
        noise: Noise::SnrDb(75.0),
        seed: 3,
        approach_length: 10.0,
        extra_time: 0.2,
        ..Params::default()
    };
    let engine = harness_core::engine::Engine::InProcess;
    let rec = recording::simulate(&engine, &params, "simulated.csv").map_err(|e| e.to_string())?;
    let rec = Recording::parse("simulated.csv", &rec.to_csv()).map_err(|e| e.to_string())?;
    let fixed = firmware_core::Config::three_sensor();
    let options = FirmwareOptions {
        speed_max_m_s: fixed.speed_max_m_s,
        ..FirmwareOptions::with_spacing(params.sensors.spacing())
    };
    recording::process::frame_log(&rec, &options).map_err(|e| e.to_string())
}

/// Largest frame log the `recording` image holds.
const RECORDING_LOG_MAX_BYTES: u64 = firmware_core::golden::RECORDING_IMAGE_LOG_BYTES as u64;

/// `cargo xtask qemu-recording FILE.bin`: builds the `recording` image with the frame log
/// `path` compiled in, runs it on QEMU mps2-an386 (Cortex-M4F) and mps2-an500 (Cortex-M7) and
/// compares every output-stream hash with the host's (`firmware_core::golden::hash_text`).
pub fn qemu_recording(path: &Path) -> Result {
    require_tools()?;
    let path = std::fs::canonicalize(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    if bytes.len() as u64 > RECORDING_LOG_MAX_BYTES {
        return Err(format!(
            "{}: {} bytes, the recording image holds at most {RECORDING_LOG_MAX_BYTES} \
             ({} frames)",
            path.display(),
            bytes.len(),
            (RECORDING_LOG_MAX_BYTES as usize - firmware_core::golden::HEADER_BYTES)
                / firmware_core::golden::RECORD_BYTES
        ));
    }
    let expected = firmware_core::golden::hash_text(&bytes).map_err(|e| {
        format!(
            "{}: {e} (write it with tsd process --frames)",
            path.display()
        )
    })?;
    let qemu_target = target_dir().join("qemu-test");
    run_in(
        &root().join("firmware-core/qemu-test"),
        cargo_cmd()
            .args(["build", "--release", "--bin", "recording"])
            .env("CARGO_TARGET_DIR", &qemu_target)
            .env("TSD_QEMU_RECORDING", &path),
    )?;
    let elf = qemu_target.join(TARGET).join("release/recording");
    let expected = vec![("recording".to_string(), expected)];
    for (machine, cpu, label) in MACHINES {
        let got = split_by_golden(&run_qemu(&elf, machine, cpu)?);
        if got != expected {
            return Err(format!(
                "{} on {machine}: got {got:?}\nexpected {expected:?}",
                path.display()
            ));
        }
        eprintln!(
            "qemu {machine} ({label}): {}: all {} streams of its {} frames match the host",
            path.display(),
            firmware_core::hash::STREAMS,
            expected[0].1.split_whitespace().nth(1).unwrap_or("?")
        );
    }
    Ok(())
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
    fn the_readme_documents_the_commands_xtask_runs() {
        super::documented_build().unwrap();
    }

    #[test]
    fn bench_line_gives_the_frame_count() {
        let out = "semihosting says hi\nbench frames 2997 check 3679783587\n";
        assert_eq!(super::bench_frames(out), Some(2997));
        assert_eq!(super::bench_frames("bench frames x check 1\n"), None);
        assert_eq!(super::bench_frames(""), None);
    }

    #[test]
    fn header_names_are_macros_constants_types_and_functions() {
        let h = "#ifndef FIRMWARE_CORE_H\n#define FIRMWARE_CORE_H\n// tsd_not_this(\n#define TSD_OK 0\ntypedef enum TsdShiftMode {\n  TSD_SHIFT_MODE_DISTANCE = 0,\n} TsdShiftMode;\nint32_t tsd_processor_push(struct TsdProcessor *processor,\n";
        assert_eq!(
            super::header_names(h),
            [
                "TSD_OK",
                "TSD_SHIFT_MODE_DISTANCE",
                "TsdShiftMode",
                "tsd_processor_push"
            ]
        );
    }

    #[test]
    fn c_example_lines() {
        let out = "sizeof TsdFrame 32\nsizeof TsdOutput 64\ngolden x frames 1\nstack tsd_processor_push 256 B\n";
        assert_eq!(
            super::c_sizes(out),
            [("TsdFrame".to_string(), 32), ("TsdOutput".to_string(), 64)]
        );
        assert_eq!(super::push_stack(out), Some(256));
    }
}
