//! `tsd campaign` loses nothing: a real process killed with SIGKILL part-way and rerun gives
//! the uninterrupted run's file byte for byte, computing only the groups its journal lacks; a
//! torn last journal record is dropped; a journal of another command is refused; an
//! unwritable or full output directory gives one line and a non-zero exit, never a truncated
//! file. `tsd merge` refuses shards of other grids or seeds, duplicates and gaps. In-process
//! engine (no FMU needed).
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// A grid large enough (200 units of 3 crossings, one thread) to be killed part-way.
const GRID: &[&str] = &[
    "campaign",
    "--in-process",
    "--runs",
    "200",
    "--damage",
    "0,0.3,0.5",
    "--snr",
    "75",
    "--sensors",
    "3,5",
    "--seed",
    "3",
    "--threads",
    "1",
    "--quiet",
];

fn tsd(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tsd"))
        .args(args)
        .output()
        .expect("tsd runs")
}

fn ok(args: &[&str]) -> Output {
    let out = tsd(args);
    assert!(
        out.status.success(),
        "tsd {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn with_out<'a>(extra: &[&'a str], out: &'a Path) -> Vec<&'a str> {
    let mut args = GRID.to_vec();
    args.extend(extra);
    args.extend(["--out", out.to_str().unwrap()]);
    args
}

fn journal(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap().to_os_string();
    name.push(".journal");
    out.with_file_name(name)
}

/// Complete (newline-terminated) records in a journal: lines after the `# end` header.
fn records(journal: &Path) -> usize {
    let text = std::fs::read_to_string(journal).unwrap();
    let body = &text[text.find("# end\n").expect("journal header") + 6..];
    body.matches('\n').count()
}

/// The uninterrupted run of `GRID` (computed once per test binary).
fn reference() -> &'static str {
    static REF: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    REF.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("whole.csv");
        ok(&with_out(&[], &out));
        assert!(!journal(&out).exists(), "the journal is removed at the end");
        std::fs::read_to_string(&out).unwrap()
    })
}

/// Starts `GRID --out out`, waits until its journal holds `records_wanted` records, SIGKILLs
/// it and returns the number of complete records left.
fn kill_part_way(out: &Path, records_wanted: usize) -> usize {
    let mut child = Command::new(env!("CARGO_BIN_EXE_tsd"))
        .args(with_out(&[], out))
        .stderr(Stdio::null())
        .spawn()
        .expect("tsd starts");
    let j = journal(out);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("tsd ended ({status}) before it could be killed: make the grid larger");
        }
        if j.exists() && records(&j) >= records_wanted {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(!out.exists(), "no final file after a kill");
    let n = records(&j);
    assert!(n < 200, "the run had finished: {n} records");
    n
}

/// "resuming from …: D of T groups done" → D.
fn groups_done(stderr: &[u8]) -> usize {
    let s = String::from_utf8_lossy(stderr);
    let tail = s.split(": ").last().expect("resume line");
    tail.split(' ').next().unwrap().parse().expect("a count")
}

#[test]
fn killed_and_rerun_equals_the_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c.csv");
    let n = kill_part_way(&out, 5);
    let rerun = ok(&with_out(&[], &out));
    // Each record is one unit: a 5-sensor group and its 3-sensor partner.
    assert_eq!(groups_done(&rerun.stderr), 2 * n);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), reference());
    assert!(!journal(&out).exists());
    assert!(!dir.path().join("c.csv.tmp").exists());
}

#[test]
fn a_torn_last_record_is_dropped() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c.csv");
    let n = kill_part_way(&out, 4);
    // Tear the last complete record, as a crash in the middle of its write would.
    let j = journal(&out);
    let len = std::fs::metadata(&j).unwrap().len();
    let text = std::fs::read_to_string(&j).unwrap();
    let keep = text.trim_end_matches(|c| c != '\n').len(); // complete lines only
    let f = std::fs::OpenOptions::new().write(true).open(&j).unwrap();
    f.set_len(keep as u64 - 40).unwrap();
    drop(f);
    assert!(keep as u64 <= len);
    let rerun = ok(&with_out(&[], &out));
    assert_eq!(groups_done(&rerun.stderr), 2 * (n - 1));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), reference());
}

#[test]
fn a_journal_of_another_command_is_refused_until_restart() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c.csv");
    kill_part_way(&out, 2);
    for (extra, needle) in [
        (&["--seed", "4"][..], "seed is 3 in the journal, 4 here"),
        (
            &["--shard", "1/2"][..],
            "shard is all in the journal, 1/2 here",
        ),
        (
            &["--runs", "201"][..],
            "runs is 200 in the journal, 201 here",
        ),
    ] {
        let mut args = with_out(&[], &out);
        if let Some(i) = args.iter().position(|a| *a == extra[0]) {
            args[i + 1] = extra[1];
        } else {
            args.extend(extra);
        }
        let r = tsd(&args);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{extra:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(needle), "{extra:?}: {stderr}");
        assert!(stderr.contains("--restart"), "{stderr}");
    }
    ok(&with_out(&["--restart"], &out));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), reference());
}

#[test]
fn an_unwritable_output_is_one_line_and_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("no-such-dir").join("c.csv");
    let r = tsd(&with_out(&[], &out));
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("--out") && stderr.contains("No such file"),
        "{stderr}"
    );
    assert!(!out.exists());
}

/// A tmpfs at `dir/name` (needs root and mount; without them the test says so and passes).
struct TinyFs(PathBuf);

impl TinyFs {
    fn mount(dir: &Path, name: &str, opts: &str) -> Option<TinyFs> {
        let mnt = dir.join(name);
        std::fs::create_dir(&mnt).unwrap();
        let mounted = Command::new("mount")
            .args(["-t", "tmpfs", "-o", opts, "tsd-test", mnt.to_str().unwrap()])
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if !mounted {
            eprintln!("skipped: cannot mount a tmpfs here (needs root)");
            return None;
        }
        Some(TinyFs(mnt))
    }
}

impl Drop for TinyFs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_or_read_only_disk_is_one_line_and_no_truncated_file() {
    let dir = tempfile::tempdir().unwrap();
    let Some(fs) = TinyFs::mount(dir.path(), "tiny", "size=64k") else {
        return;
    };
    // Leave 8 KiB: the journal header fits, the rows (about 100 KiB) do not.
    std::fs::write(fs.0.join("filler"), vec![0u8; 56 * 1024]).unwrap();
    let out = fs.0.join("c.csv");
    let r = tsd(&with_out(&[], &out));
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("c.csv.journal: cannot append") && stderr.contains("No space left"),
        "{stderr}"
    );
    assert!(!out.exists(), "no final file");
    assert!(!fs.0.join("c.csv.tmp").exists());
    // A full disk fails before any crossing is computed.
    std::fs::remove_file(journal(&out)).unwrap();
    let _ = std::fs::write(fs.0.join("filler2"), vec![0u8; 64 * 1024]);
    let r = tsd(&with_out(&[], &out));
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("--out") && stderr.contains("No space left"),
        "{stderr}"
    );
    assert!(!out.exists() && !journal(&out).exists());
    drop(fs);
    let Some(ro) = TinyFs::mount(dir.path(), "read-only", "ro,size=64k") else {
        return;
    };
    let out = ro.0.join("c.csv");
    let r = tsd(&with_out(&[], &out));
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("Read-only file system"), "{stderr}");
}

#[test]
fn merge_refuses_other_grids_duplicates_and_gaps() {
    let dir = tempfile::tempdir().unwrap();
    let small = |seed: &str, shard: &str, name: &str| -> String {
        let out = dir.path().join(name);
        let mut args: Vec<&str> = vec![
            "campaign",
            "--in-process",
            "--runs",
            "3",
            "--damage",
            "0,0.4",
            "--sensors",
            "3,5",
            "--quiet",
            "--seed",
            seed,
            "--out",
            out.to_str().unwrap(),
        ];
        if !shard.is_empty() {
            args.extend(["--shard", shard]);
        }
        ok(&args);
        out.to_str().unwrap().to_owned()
    };
    let whole = std::fs::read_to_string(small("5", "", "whole.csv")).unwrap();
    let (s1, s2, s3) = (
        small("5", "1/3", "s1.csv"),
        small("5", "2/3", "s2.csv"),
        small("5", "3/3", "s3.csv"),
    );
    let first = std::fs::read_to_string(&s1).unwrap();
    assert!(first.starts_with("# tsd campaign grid="), "{first}");
    let merged = dir.path().join("merged.csv");
    let m = merged.to_str().unwrap();
    ok(&["merge", "--out", m, &s3, &s1, &s2]);
    assert_eq!(std::fs::read_to_string(&merged).unwrap(), whole);
    let other_seed = small("6", "2/3", "t2.csv");
    let refused = |args: &[&str], needles: &[&str]| {
        let r = tsd(args);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        for n in needles {
            assert!(stderr.contains(n), "{args:?}: {stderr} lacks {n}");
        }
    };
    refused(
        &["merge", "--out", m, &s1, &other_seed, &s3],
        &[
            "t2.csv is from another campaign than",
            "seed 5 there, 6 here",
        ],
    );
    refused(
        &["merge", "--out", m, &s1, &s2, &s2, &s3],
        &["shard 2/3 is given twice"],
    );
    refused(
        &["merge", "--out", m, &s1, &s3],
        &["shard 2/3 missing", "crossings not in any input: "],
    );
    refused(
        &["merge", "--out", m, &whole_path(&dir)],
        &["not a campaign shard"],
    );
}

fn whole_path(dir: &tempfile::TempDir) -> String {
    dir.path().join("whole.csv").to_str().unwrap().to_owned()
}

/// The campaign CSV's columns listed in host-harness/README.md are those a campaign writes,
/// and its seed columns are the derivation `--seed`'s help describes (one seed per run and
/// level, the same at every speed).
#[test]
fn the_readme_lists_the_columns_a_campaign_writes() {
    let out = ok(&[
        "campaign",
        "--in-process",
        "--runs",
        "1",
        "--damage",
        "0,0.3",
        "--speeds",
        "20,25",
        "--snr",
        "none",
        "--quiet",
    ]);
    let csv = String::from_utf8(out.stdout).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let start = "CSV columns (`harness_core::campaign::csv_header()`): `";
    let listed = readme
        .split(start)
        .nth(1)
        .expect("the README lists the columns");
    let listed: String = listed[..listed.find('`').unwrap()]
        .split_whitespace()
        .collect();
    assert_eq!(listed, header);
    let column = |name: &str| header.split(',').position(|c| c == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4, "{csv}");
    let (seed, reference) = (column("seed"), column("reference_seed"));
    // The same run and level at both speeds: the same seeds; the damaged crossing's seed is
    // not its reference's.
    assert_eq!(rows[1][seed], rows[3][seed]);
    assert_eq!(rows[1][reference], rows[3][reference]);
    assert_ne!(rows[1][seed], rows[1][reference]);
}
