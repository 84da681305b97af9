//! What the tasks need beyond a stable Rust toolchain, installed when missing: Debian packages
//! (apt-get, as root; otherwise the command that installs them is printed and the task fails),
//! rustup targets and components, the nightly toolchain, cargo-fuzz and the toolchain of the
//! workspace's `rust-version` (rustup and cargo, no root needed). Whatever is present is left alone, so on a machine that has everything this
//! only looks.
use crate::util::{self, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

/// A Debian package and how to tell it is there without asking dpkg (a tool on PATH, a file),
/// so machines that have the tool from elsewhere count as set up.
pub struct Package {
    pub name: &'static str,
    /// What it is for, in the install message.
    pub why: &'static str,
    pub present: fn() -> bool,
    /// Installed with `--no-install-recommends` (Wine's and MinGW's recommends are large).
    pub bare: bool,
}

const fn pkg(name: &'static str, why: &'static str, present: fn() -> bool) -> Package {
    Package {
        name,
        why,
        present,
        bare: false,
    }
}

/// Slurm for `cargo xtask slurm`: slurmctld, slurmd, the client tools, munge.
pub const SLURM: [Package; 2] = [
    pkg("slurm-wlm", "the Slurm array job test", || {
        [
            "slurmctld",
            "slurmd",
            "sbatch",
            "squeue",
            "scancel",
            "sinfo",
        ]
        .into_iter()
        .all(on_path)
    }),
    pkg("munge", "Slurm's authentication", || {
        on_path("munged") && on_path("mungekey")
    }),
];

/// Every package `cargo xtask test` uses.
pub fn packages() -> Vec<Package> {
    let mut all = vec![
        pkg("gcc", "C importer tests, sanitizers", || on_path("gcc")),
        pkg("binutils", "objdump, for the FMU's export table", || {
            on_path("objdump")
        }),
        pkg("python3-venv", "the fmpy and zig venvs", || {
            Command::new("python3")
                .args(["-c", "import venv, ensurepip"])
                .output()
                .is_ok_and(|o| o.status.success())
        }),
        pkg("fonts-dejavu-core", "text of the PNG figures", font_present),
        pkg("qemu-system-arm", "Cortex-M golden-vector runs", || {
            on_path("qemu-system-arm")
        }),
        pkg(
            "gcc-arm-none-eabi",
            "the C firmware example, size/nm checks",
            || {
                [
                    "arm-none-eabi-gcc",
                    "arm-none-eabi-nm",
                    "arm-none-eabi-size",
                ]
                .into_iter()
                .all(on_path)
            },
        ),
        pkg(
            "libnewlib-arm-none-eabi",
            "the C firmware example's libc",
            || {
                // gcc prints the bare name when it has no such file.
                util::output(Command::new("arm-none-eabi-gcc").arg("-print-file-name=libc.a"))
                    .is_ok_and(|p| Path::new(p.trim()).is_absolute())
            },
        ),
        Package {
            bare: true,
            ..pkg(
                "gcc-mingw-w64-x86-64-posix",
                "the FMU's win64 binary",
                || on_path(&format!("{}-posix", crate::fmu::MINGW_GCC)),
            )
        },
        Package {
            bare: true,
            ..pkg("wine64", "the win64 C importer test", || {
                Path::new("/usr/lib/wine/wine64").is_file() || on_path("wine64")
            })
        },
        pkg("libtbb12", "the ecospy SSP importer", || {
            find_tool("ldconfig").is_some_and(|ldconfig| {
                util::output(Command::new(ldconfig).arg("-p"))
                    .is_ok_and(|l| l.contains("libtbb.so.12 "))
            })
        }),
        pkg(
            "unzip",
            "ecospy unpacks the SSP and its FMUs with it",
            || on_path("unzip"),
        ),
    ];
    all.extend(SLURM);
    all
}

/// `TSD_FONT` or any `.ttf` under /usr/share/fonts (where `tsd`'s figures look last).
fn font_present() -> bool {
    fn any_ttf(dir: &Path, depth: usize) -> bool {
        depth <= 4
            && std::fs::read_dir(dir).is_ok_and(|rd| {
                rd.flatten().any(|e| {
                    let p = e.path();
                    if p.is_dir() {
                        any_ttf(&p, depth + 1)
                    } else {
                        p.extension().is_some_and(|x| x.eq_ignore_ascii_case("ttf"))
                    }
                })
            })
    }
    std::env::var_os("TSD_FONT").is_some() || any_ttf(Path::new("/usr/share/fonts"), 0)
}

/// Where `tool` is: on PATH or in /usr/sbin, /sbin (daemons, ldconfig; not on a user's PATH).
fn find_tool(tool: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(["/usr/sbin".into(), "/sbin".into()])
        .map(|d| d.join(tool))
        .find(|p| p.is_file())
}

fn on_path(tool: &str) -> bool {
    find_tool(tool).is_some()
}

fn is_root() -> bool {
    util::output(Command::new("id").arg("-u")).is_ok_and(|u| u.trim() == "0")
}

/// Installs the missing ones of `packages` with apt-get (one `update`, then one install for
/// the ordinary packages and one without recommends), as root; otherwise fails with the
/// command line that does it.
pub fn apt(packages: &[Package]) -> Result {
    let missing: Vec<&Package> = packages.iter().filter(|p| !(p.present)()).collect();
    if missing.is_empty() {
        return Ok(());
    }
    let names = |bare: bool| -> Vec<&str> {
        missing
            .iter()
            .filter(|p| p.bare == bare)
            .map(|p| p.name)
            .collect()
    };
    let (normal, bare) = (names(false), names(true));
    let install = "apt-get install -y -o DPkg::Lock::Timeout=600";
    let mut steps = vec!["apt-get update".to_owned()];
    if !normal.is_empty() {
        steps.push(format!("{install} {}", normal.join(" ")));
    }
    if !bare.is_empty() {
        steps.push(format!(
            "{install} --no-install-recommends {}",
            bare.join(" ")
        ));
    }
    for p in &missing {
        eprintln!("xtask setup: missing {} ({})", p.name, p.why);
    }
    if !is_root() {
        let line = steps
            .iter()
            .map(|s| format!("sudo {s}"))
            .collect::<Vec<_>>()
            .join(" && ");
        return Err(format!(
            "Debian packages missing; install them (as root) with:\n    {line}"
        ));
    }
    for step in &steps {
        eprintln!("xtask setup: {step}");
        let mut words = step.split_whitespace();
        let program = words.next().unwrap_or("apt-get");
        util::run(
            Command::new(program)
                .args(words)
                .arg("-qq")
                .env("DEBIAN_FRONTEND", "noninteractive"),
        )?;
    }
    let still: Vec<&str> = missing
        .iter()
        .filter(|p| !(p.present)())
        .map(|p| p.name)
        .collect();
    if still.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "installed but still not found: {}",
            still.join(", ")
        ))
    }
}

/// Lines of `rustup ARGS` (empty if rustup fails).
fn rustup_lines(args: &[&str]) -> Vec<String> {
    util::output(Command::new("rustup").args(args))
        .map(|s| s.lines().map(|l| l.trim().to_owned()).collect())
        .unwrap_or_default()
}

/// `rustup target add` / `rustup component add` for the ones the active toolchain lacks.
pub fn rustup(targets: &[&str], components: &[&str]) -> Result {
    let have = rustup_lines(&["target", "list", "--installed"]);
    let targets: Vec<&str> = targets
        .iter()
        .copied()
        .filter(|t| !have.iter().any(|h| h == t))
        .collect();
    if !targets.is_empty() {
        util::run(
            Command::new("rustup")
                .args(["target", "add"])
                .args(&targets),
        )?;
    }
    let have = rustup_lines(&["component", "list", "--installed"]);
    let components: Vec<&str> = components
        .iter()
        .copied()
        .filter(|c| !has_component(&have, c))
        .collect();
    if !components.is_empty() {
        util::run(
            Command::new("rustup")
                .args(["component", "add"])
                .args(&components),
        )?;
    }
    Ok(())
}

/// `rustup component list --installed` names components with their host triple
/// (`clippy-x86_64-unknown-linux-gnu`), some without (`rust-src`).
fn has_component(installed: &[String], name: &str) -> bool {
    installed
        .iter()
        .any(|c| c == name || c.strip_prefix(name).is_some_and(|r| r.starts_with('-')))
}

/// `rustup run nightly <program>`.
pub fn nightly(program: &str) -> Command {
    let mut cmd = Command::new("rustup");
    cmd.args(["run", "nightly", program]);
    cmd
}

/// Installs the nightly toolchain (minimal profile) and `components` if missing.
pub fn ensure_nightly(components: &[&str]) -> Result {
    ensure_toolchain("nightly", components)
}

/// Installs `toolchain` (minimal profile) and `components` of it if missing.
pub fn ensure_toolchain(toolchain: &str, components: &[&str]) -> Result {
    let have = Command::new("rustup")
        .args(["run", toolchain, "rustc", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        util::run(Command::new("rustup").args([
            "toolchain",
            "install",
            toolchain,
            "--profile",
            "minimal",
        ]))?;
    }
    let installed = rustup_lines(&["component", "list", "--installed", "--toolchain", toolchain]);
    let missing: Vec<&str> = components
        .iter()
        .copied()
        .filter(|c| !has_component(&installed, c))
        .collect();
    if !missing.is_empty() {
        util::run(
            Command::new("rustup")
                .args(["component", "add", "--toolchain", toolchain])
                .args(&missing),
        )?;
    }
    Ok(())
}

/// The nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz --locked`) if missing.
pub fn ensure_cargo_fuzz() -> Result {
    ensure_nightly(&[])?;
    let have = nightly("cargo")
        .args(["fuzz", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        util::run(Command::new("cargo").args(["install", "cargo-fuzz", "--locked"]))?;
    }
    Ok(())
}

/// Everything `cargo xtask test` needs: the Debian packages, the thumbv7em and win64 targets,
/// rustfmt and clippy, nightly + cargo-fuzz, the workspace's `rust-version` toolchain.
pub fn all() -> Result {
    let started = std::time::Instant::now();
    apt(&packages())?;
    rustup(
        &[crate::firmware::TARGET, crate::fmu::WINDOWS_TARGET],
        &["rustfmt", "clippy"],
    )?;
    ensure_cargo_fuzz()?;
    ensure_toolchain(&crate::msrv::rust_version()?, &[])?;
    eprintln!(
        "xtask setup: everything present ({:.1} s)",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
