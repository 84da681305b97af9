//! Exact counts of the guest instructions a Cortex-M ELF executes under QEMU, in total and
//! inside chosen functions, with the repository's TCG plugin `xtask/qemu-plugin/insn_ranges.c`.
//!
//! [`Counter::new`] builds the plugin with the host's gcc into the target directory (again
//! whenever its source is newer); [`Counter::count`] takes the functions' address ranges from
//! the ELF's symbol table (`arm-none-eabi-nm -S -C`, every sized symbol whose demangled name
//! contains one of the given patterns), runs the ELF once on `qemu-system-arm` with the plugin
//! and returns the program's output with the counts. Needs qemu-system-arm, arm-none-eabi-nm
//! (binutils-arm-none-eabi) and gcc: `cargo xtask setup` installs them.
use crate::util::{self, root, Result};
use std::io::ErrorKind;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The emulated machine and CPU: the Cortex-M4F of `cargo xtask qemu`.
const MACHINE: &str = "mps2-an386";
const CPU: &str = "cortex-m4";
/// Prefix of the plugin's output lines (insn_ranges.c).
const PREFIX: &str = "insn_ranges: ";
/// Longest range name passed to the plugin (it keeps up to 63 bytes).
const NAME_MAX: usize = 60;

/// A symbol of the ELF: its demangled name and its addresses `[lo, hi)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Range {
    pub name: String,
    pub lo: u64,
    pub hi: u64,
}

/// What one run counted.
#[derive(Debug)]
pub struct Counts {
    /// The program's own output (semihosting stdout and stderr, without the plugin's lines).
    pub output: String,
    /// Instructions executed in the whole run.
    pub total: u64,
    /// Each selected symbol with the instructions executed inside it, in symbol-table order.
    pub ranges: Vec<(Range, u64)>,
}

/// The built plugin.
pub struct Counter {
    plugin: PathBuf,
}

impl Counter {
    /// Builds the plugin into `build_dir/qemu-plugin/` unless it is newer than its sources.
    pub fn new(build_dir: &Path) -> Result<Self> {
        let src_dir = root().join("xtask/qemu-plugin");
        let source = src_dir.join("insn_ranges.c");
        let header = src_dir.join("qemu_plugin_api.h");
        let out_dir = build_dir.join("qemu-plugin");
        let plugin = out_dir.join("libinsn_ranges.so");
        let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
        let stale = match modified(&plugin) {
            Some(built) => [&source, &header]
                .into_iter()
                .any(|s| modified(s).is_none_or(|t| t > built)),
            None => true,
        };
        if stale {
            std::fs::create_dir_all(&out_dir)
                .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
            let status = Command::new("gcc")
                .args([
                    "-O2", "-shared", "-fPIC", "-Wall", "-Wextra", "-Werror", "-o",
                ])
                .arg(&plugin)
                .arg(&source)
                .status()
                .map_err(|e| missing("gcc", "gcc", e))?;
            if !status.success() {
                return Err(format!(
                    "gcc failed ({status}) to build the QEMU plugin {}",
                    source.display()
                ));
            }
        }
        Ok(Counter { plugin })
    }

    /// Runs `elf` on the emulated Cortex-M4F (it must end QEMU itself, through semihosting)
    /// and counts the instructions inside every symbol whose name contains one of `patterns`.
    pub fn count(&self, elf: &Path, patterns: &[&str]) -> Result<Counts> {
        let nm = Command::new("arm-none-eabi-nm")
            .args(["-S", "-C"])
            .arg(elf)
            .output()
            .map_err(|e| missing("arm-none-eabi-nm", "binutils-arm-none-eabi", e))?;
        if !nm.status.success() {
            return Err(format!(
                "arm-none-eabi-nm -S -C {} failed with {}: {}",
                elf.display(),
                nm.status,
                String::from_utf8_lossy(&nm.stderr)
            ));
        }
        let ranges = symbol_ranges(&String::from_utf8_lossy(&nm.stdout), patterns);
        if ranges.is_empty() {
            return Err(format!(
                "no sized symbol of {} contains any of {patterns:?}",
                elf.display()
            ));
        }
        let mut plugin_arg = self.plugin.as_os_str().to_owned();
        for r in &ranges {
            plugin_arg.push(format!(
                ",range={}:{:#x}:{:#x}",
                plugin_name(&r.name),
                r.lo,
                r.hi
            ));
        }
        let run = Command::new("timeout")
            .args(["600", "qemu-system-arm", "-cpu", CPU, "-machine", MACHINE])
            .args([
                "-nographic",
                "-semihosting-config",
                "enable=on,target=native",
            ])
            .arg("-plugin")
            .arg(plugin_arg)
            .args(["-d", "plugin", "-kernel"])
            .arg(elf)
            .output()
            .map_err(|e| missing("timeout", "coreutils", e))?;
        // Semihosting output may come on either stream; the plugin's log comes on stderr.
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&run.stdout),
            String::from_utf8_lossy(&run.stderr)
        );
        if !run.status.success() {
            let hint = if util::installed("qemu-system-arm") {
                ""
            } else {
                "\nqemu-system-arm not found: install Debian's qemu-system-arm (cargo xtask setup)"
            };
            return Err(format!(
                "qemu-system-arm with the instruction-count plugin on {} exited with {}:\n{text}{hint}",
                elf.display(),
                run.status
            ));
        }
        let (total, counts) = parse_plugin_output(&text, &ranges)?;
        let output = text
            .lines()
            .filter(|l| !l.starts_with(PREFIX))
            .map(|l| format!("{l}\n"))
            .collect();
        Ok(Counts {
            output,
            total,
            ranges: ranges.into_iter().zip(counts).collect(),
        })
    }
}

/// The error of a tool that could not be started (`package` = the Debian package that has it).
fn missing(tool: &str, package: &str, e: std::io::Error) -> String {
    if e.kind() == ErrorKind::NotFound {
        format!("{tool} not found: install Debian's {package} (cargo xtask setup)")
    } else {
        format!("cannot start {tool}: {e}")
    }
}

/// The symbols of `arm-none-eabi-nm -S -C` output (`ADDR SIZE TYPE NAME`, hex; names may hold
/// spaces) whose name contains one of `patterns`, as `[ADDR, ADDR + SIZE)`. Symbols without
/// a size are skipped.
pub fn symbol_ranges(nm: &str, patterns: &[&str]) -> Vec<Range> {
    nm.lines()
        .filter_map(|line| {
            let mut rest = line.trim();
            let mut field = || {
                let (f, r) = rest.split_once(char::is_whitespace)?;
                rest = r.trim_start();
                Some(f)
            };
            let (addr, size, kind) = (field()?, field()?, field()?);
            let name = rest.trim_end();
            // nm pads the size to the address's width; a line without a size has the type
            // letter (which may be a hex digit: b, d) in its place.
            let sized = size.len() == addr.len() && kind.len() == 1;
            if !sized || name.is_empty() || !patterns.iter().any(|p| name.contains(p)) {
                return None;
            }
            let lo = u64::from_str_radix(addr, 16).ok()?;
            let hi = lo + u64::from_str_radix(size, 16).ok()?;
            Some(Range {
                name: name.to_string(),
                lo,
                hi,
            })
        })
        .collect()
}

/// A symbol name as a plugin argument (QEMU splits `-plugin` arguments at commas): runs of
/// characters other than ASCII letters and digits become one `_`, at most [`NAME_MAX`] bytes.
fn plugin_name(name: &str) -> String {
    let mut s = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            s.push(c);
        } else if !s.ends_with('_') {
            s.push('_');
        }
    }
    s.truncate(NAME_MAX);
    s
}

/// The plugin's report in QEMU's output: the `insn_ranges: total N` line and one
/// `insn_ranges: NAME N` line per range, in the order of `ranges` (checked by name).
pub fn parse_plugin_output(text: &str, ranges: &[Range]) -> Result<(u64, Vec<u64>)> {
    let mut total = None;
    let mut counts = Vec::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix(PREFIX) else {
            continue;
        };
        let (name, n) = rest
            .rsplit_once(' ')
            .ok_or_else(|| format!("bad plugin line `{line}`"))?;
        let n: u64 = n
            .parse()
            .map_err(|_| format!("bad count in plugin line `{line}`"))?;
        if name == "total" && total.is_none() {
            total = Some(n);
            continue;
        }
        let expected = ranges.get(counts.len()).map(|r| plugin_name(&r.name));
        if expected.as_deref() != Some(name) {
            return Err(format!(
                "plugin line `{line}`: expected range {}",
                expected.as_deref().unwrap_or("(none left)")
            ));
        }
        counts.push(n);
    }
    let total = total.ok_or_else(|| format!("no `{PREFIX}total` line in:\n{text}"))?;
    if counts.len() != ranges.len() {
        return Err(format!(
            "the plugin reported {} of {} ranges:\n{text}",
            counts.len(),
            ranges.len()
        ));
    }
    Ok((total, counts))
}

#[cfg(test)]
mod tests {
    use super::*;

    const NM: &str = "\
00003738 000002da t compiler_builtins::mem::memcpy
00000c5c 000005de t firmware_core::shift::ShiftLines<_,_>::lookup_lines
000023a8 00000396 t <firmware_core::Processor as core::fmt::Debug>::fmt
20000000 00000004 b cortex_m_rt::HEAP
00003d58 00000136 t __aeabi_d2f
         U __aeabi_unused
00000400 T firmware_core_no_size
00000410 b firmware_core::<impl no size>::X
00000890 00000028 T bench_push
";

    fn range(name: &str, lo: u64, hi: u64) -> Range {
        Range {
            name: name.into(),
            lo,
            hi,
        }
    }

    #[test]
    fn nm_lines_become_ranges_of_matching_sized_symbols() {
        let got = symbol_ranges(NM, &["bench_push", "firmware_core", "__aeabi"]);
        assert_eq!(
            got,
            [
                range(
                    "firmware_core::shift::ShiftLines<_,_>::lookup_lines",
                    0xc5c,
                    0xc5c + 0x5de
                ),
                range(
                    "<firmware_core::Processor as core::fmt::Debug>::fmt",
                    0x23a8,
                    0x23a8 + 0x396
                ),
                range("__aeabi_d2f", 0x3d58, 0x3d58 + 0x136),
                range("bench_push", 0x890, 0x8b8),
            ]
        );
        assert!(symbol_ranges(NM, &["libm"]).is_empty());
    }

    #[test]
    fn plugin_names_have_no_commas_and_are_short() {
        assert_eq!(
            plugin_name("firmware_core::shift::ShiftLines<_,_>::lookup_lines"),
            "firmware_core_shift_ShiftLines_lookup_lines"
        );
        assert_eq!(plugin_name("__aeabi_d2f"), "_aeabi_d2f");
        assert_eq!(plugin_name(&"a".repeat(100)).len(), NAME_MAX);
    }

    #[test]
    fn plugin_output_gives_total_and_counts_in_order() {
        let ranges = [
            range("firmware_core::shift::ShiftLines<_,_>::lookup_lines", 0, 8),
            range("firmware_core::shift::ShiftLines<_,_>::lookup_lines", 8, 16),
            range("bench_push", 16, 24),
        ];
        let text = "\
bench frames 2997 check 3679783587
insn_ranges: total 4078153
insn_ranges: firmware_core_shift_ShiftLines_lookup_lines 956643
insn_ranges: firmware_core_shift_ShiftLines_lookup_lines 0
insn_ranges: bench_push 38961
";
        assert_eq!(
            parse_plugin_output(text, &ranges),
            Ok((4078153, vec![956643, 0, 38961]))
        );
        // A missing range, a wrong order and a missing total are errors.
        let short = text.replace("insn_ranges: bench_push 38961\n", "");
        assert!(parse_plugin_output(&short, &ranges).is_err());
        let swapped = text.replace("bench_push", "other");
        assert!(parse_plugin_output(&swapped, &ranges).is_err());
        let no_total = text.replace("insn_ranges: total 4078153\n", "");
        assert!(parse_plugin_output(&no_total, &ranges).is_err());
    }
}
