//! Campaign output that loses nothing: the grid's identity, the journal of finished units,
//! the shard line; the final file is written by [`crate::atomic`].
//!
//! - **Identity.** A grid is described by its `Debug` representation flattened into
//!   `path = value` entries (`runs = 15`, `conditions[1].speed = 20.0`, `base.road_seed = 2017`
//!   …) plus the `tsd` version; the fingerprint is a 64-bit FNV-1a hash of those entries. Every
//!   field of the grid takes part, including ones added later, so two commands with the same
//!   fingerprint compute the same rows.
//! - **Journal.** `tsd campaign --out OUT` keeps `OUT.journal` while it runs: a header (the
//!   identity and the shard) written atomically, then one record per finished unit of work,
//!   appended, flushed and fsync'ed. A record is one line, `<fnv64 hex> <length> <payload>`,
//!   so a line torn by a kill or a crash is recognised and dropped. A rerun of the same command
//!   continues from the journal (read line by line, its rows handed on one group at a time)
//!   and computes only the units it lacks; a journal of another grid or shard is refused,
//!   naming the first difference.
//! - **Final file.** Written atomically ([`crate::atomic`]), then the journal is removed.
//! - **Shard line.** A `--shard K/N` output starts with one comment line,
//!   `# tsd campaign grid=<fingerprint> seed=<seed> shard=K/N rows=<rows> of=<rows of the grid>`,
//!   that `tsd merge` checks (same grid, every shard once, every row there).

use crate::atomic::{io_error, replace_file, sync_dir, with_suffix, write_atomically_with};
use crate::engine::HarnessError;
use crate::error::Message;
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// The first line of a journal; the format version is part of it.
const JOURNAL_MAGIC: &str = "# tsd campaign journal v1";
/// Starts the comment line of a shard CSV.
pub const SHARD_LINE_PREFIX: &str = "# tsd campaign ";

/// 64-bit FNV-1a (firmware-core's, the one in the tree).
fn fnv1a64(bytes: &[u8]) -> u64 {
    firmware_core::hash::fnv1a(firmware_core::hash::FNV_OFFSET, bytes)
}

/// Flattens a pretty `Debug` representation (`{:#?}`) into `path = value` entries: struct
/// fields by name, list and tuple items by position, an enum variant with data as the entry
/// of its own path (`base.noise = SnrDb`, `base.noise[0] = 75.0`).
pub fn flatten_debug(pretty: &str) -> Vec<(String, String)> {
    // The path of each open container and the position of its next item.
    let mut stack: Vec<(String, usize)> = Vec::new();
    let mut out = Vec::new();
    for line in pretty.lines() {
        let t = line.trim().trim_end_matches(',');
        if t.is_empty() {
            continue;
        }
        if matches!(t, "}" | "]" | ")") {
            stack.pop();
            continue;
        }
        // This entry's path: a named field, or the position in the enclosing list/tuple.
        let (path, value) = match (t.split_once(": "), stack.last_mut()) {
            (Some((name, v)), Some((parent, _)))
                if !name.starts_with('"') && !name.contains(' ') =>
            {
                let path = if parent.is_empty() {
                    name.to_owned()
                } else {
                    format!("{parent}.{name}")
                };
                (path, v)
            }
            (_, Some((parent, next))) => {
                *next += 1;
                (format!("{parent}[{}]", *next - 1), t)
            }
            (_, None) => (String::new(), t),
        };
        let head = value
            .strip_suffix(" {")
            .or_else(|| value.strip_suffix('['))
            .or_else(|| value.strip_suffix('('));
        match head {
            Some(head) => {
                // A container opens; an enum variant with data is recorded by name.
                if value.ends_with('(') && !head.is_empty() && !stack.is_empty() {
                    out.push((path.clone(), head.to_owned()));
                }
                stack.push((path, 0));
            }
            None if !stack.is_empty() => out.push((path, value.to_owned())),
            None => {}
        }
    }
    out
}

/// What a campaign computes: the grid as `path = value` entries and its fingerprint.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Identity {
    pub entries: Vec<(String, String)>,
    pub fingerprint: u64,
}

impl Identity {
    /// The identity of anything with a `Debug` representation (the campaign's `Grid`) and
    /// the `tsd` version that computes it.
    pub fn of(grid: &impl std::fmt::Debug) -> Identity {
        let mut entries = vec![("tsd".to_owned(), env!("CARGO_PKG_VERSION").to_owned())];
        entries.extend(flatten_debug(&format!("{grid:#?}")));
        let text: String = entries
            .iter()
            .map(|(k, v)| format!("{k} = {v}\n"))
            .collect();
        Identity {
            fingerprint: fnv1a64(text.as_bytes()),
            entries,
        }
    }

    pub fn hex(&self) -> String {
        format!("{:016x}", self.fingerprint)
    }

    /// The first entry that differs, `"<path> is <there> in <what>, <here> here"`, and how
    /// many more differ; `None` when equal.
    pub fn first_difference(&self, there: &Identity, what: &str) -> Option<String> {
        let here: BTreeMap<&str, &str> = self
            .entries
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        let other: BTreeMap<&str, &str> = there
            .entries
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        let mut diffs = Vec::new();
        // In this command's order, then what only the other has.
        for (k, v) in &self.entries {
            match other.get(k.as_str()) {
                Some(o) if *o == v => {}
                Some(o) => diffs.push(format!("{k} is {o} in {what}, {v} here")),
                None => diffs.push(format!("{k} is absent in {what}, {v} here")),
            }
        }
        for (k, o) in &there.entries {
            if !here.contains_key(k.as_str()) {
                diffs.push(format!("{k} is {o} in {what}, absent here"));
            }
        }
        match diffs.len() {
            0 => None,
            1 => Some(diffs.remove(0)),
            n => Some(format!("{} (and {} more differences)", diffs[0], n - 1)),
        }
    }
}

/// The journal of `--out OUT`: `OUT.journal`.
pub fn journal_path(out: &Path) -> PathBuf {
    with_suffix(out, ".journal")
}

/// An open journal, appended to as units finish.
pub struct Journal {
    path: PathBuf,
    file: File,
}

/// The header of a journal: magic, fingerprint and shard, then the identity's entries.
fn journal_header(identity: &Identity, shard: &str) -> String {
    let mut h = format!("{JOURNAL_MAGIC} grid={} shard={shard}\n", identity.hex());
    for (k, v) in &identity.entries {
        h.push_str(&format!("# {k} = {v}\n"));
    }
    h.push_str("# end\n");
    h
}

/// Parses a journal header; `None` if it is not one.
fn parse_header(text: &str) -> Option<(Identity, String, usize)> {
    let mut lines = text.split_inclusive('\n');
    let first = lines.next()?.strip_suffix('\n')?;
    let rest = first.strip_prefix(JOURNAL_MAGIC)?.trim();
    let shard = rest.split(' ').find_map(|f| f.strip_prefix("shard="))?;
    let mut used = first.len() + 1;
    let mut entries = Vec::new();
    for line in lines {
        used += line.len();
        let line = line.strip_suffix('\n')?;
        if line == "# end" {
            let text: String = entries
                .iter()
                .map(|(k, v): &(String, String)| format!("{k} = {v}\n"))
                .collect();
            let identity = Identity {
                fingerprint: fnv1a64(text.as_bytes()),
                entries,
            };
            return Some((identity, shard.to_owned(), used));
        }
        let (k, v) = line.strip_prefix("# ")?.split_once(" = ")?;
        entries.push((k.to_owned(), v.to_owned()));
    }
    None
}

/// One record line (with its newline) of the groups of a finished unit and their rows.
fn record(groups: &[(usize, &[String])]) -> String {
    let ids: Vec<String> = groups.iter().map(|(g, _)| g.to_string()).collect();
    let mut payload = format!("groups={}", ids.join(","));
    for (_, rows) in groups {
        for r in rows.iter() {
            payload.push('\t');
            payload.push_str(r);
        }
    }
    format!(
        "{:016x} {} {payload}\n",
        fnv1a64(payload.as_bytes()),
        payload.len()
    )
}

/// Parses one record line (without its newline) into groups and rows, checking the checksum,
/// the length and that each group has `levels` rows with its own indices.
fn parse_record(line: &str, levels: usize) -> Option<Vec<(usize, Vec<String>)>> {
    let (sum, rest) = line.split_once(' ')?;
    let (len, payload) = rest.split_once(' ')?;
    if len.parse::<usize>().ok()? != payload.len()
        || u64::from_str_radix(sum, 16).ok()? != fnv1a64(payload.as_bytes())
    {
        return None;
    }
    let mut fields = payload.split('\t');
    let groups: Vec<usize> = fields
        .next()?
        .strip_prefix("groups=")?
        .split(',')
        .map(|g| g.parse().ok())
        .collect::<Option<_>>()?;
    let rows: Vec<&str> = fields.collect();
    if rows.len() != groups.len() * levels {
        return None;
    }
    let mut out = Vec::new();
    for (g, chunk) in groups.iter().zip(rows.chunks(levels.max(1))) {
        for (l, r) in chunk.iter().enumerate() {
            let index: usize = r.split(',').next()?.parse().ok()?;
            if index != g * levels + l {
                return None;
            }
        }
        out.push((*g, chunk.iter().map(|r| r.to_string()).collect()));
    }
    Some(out)
}

impl Journal {
    /// Opens the journal of `out` for a campaign of `identity`, shard `shard` (`K/N` or
    /// `all`) and `levels` rows per group: continues an existing one (its complete records,
    /// read line by line and handed to `done` one group and its CSV lines at a time; a torn
    /// last line is cut off) unless `restart`, else creates it. Refuses a journal of another
    /// grid or shard, naming the difference, and one another process is writing.
    pub fn open(
        out: &Path,
        identity: &Identity,
        shard: &str,
        levels: usize,
        restart: bool,
        done: &mut dyn FnMut(usize, Vec<String>) -> Result<(), HarnessError>,
    ) -> Result<Journal, HarnessError> {
        let path = journal_path(out);
        // Failing here, before any crossing is computed, is a bad --out: exit code 2.
        let cannot = |e: std::io::Error| {
            HarnessError::field(
                "out",
                format!(
                    " {}: cannot write its journal {}: {e}",
                    out.display(),
                    path.display()
                ),
            )
        };
        if restart || !path.exists() {
            // The header appears complete or not at all.
            replace_file(&path, journal_header(identity, shard).as_bytes()).map_err(cannot)?;
        }
        let mut file = OpenOptions::new()
            .read(true)
            .append(true)
            .open(&path)
            .map_err(cannot)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(HarnessError::Input(
                    Message::field("out")
                        .text(format!(
                            " {}: another tsd campaign is writing {} (wait for it, or choose \
                             another ",
                            out.display(),
                            path.display()
                        ))
                        .then_field("out")
                        .text(")"),
                ))
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io_error(&path, "lock", e)),
        }
        let refuse = |why: String| {
            HarnessError::Input(
                Message::field("out")
                    .text(format!(
                        " {}: {} is the journal of another campaign ({why}); rerun with ",
                        out.display(),
                        path.display()
                    ))
                    .then_field("restart")
                    .text(" to discard it, or choose another ")
                    .then_field("out"),
            )
        };
        let mut reader = std::io::BufReader::with_capacity(1 << 16, &file);
        let mut line: Vec<u8> = Vec::new();
        let mut read_line = |line: &mut Vec<u8>| {
            line.clear();
            reader
                .read_until(b'\n', line)
                .map_err(|e| io_error(&path, "read", e))
        };
        // The header: the magic line, the identity's entries, `# end`.
        let mut header = String::new();
        let mut total = 0u64;
        loop {
            let n = read_line(&mut line)?;
            total += n as u64;
            let text = String::from_utf8_lossy(&line);
            let ends = text == "# end\n";
            header.push_str(&text);
            if n == 0 || ends || !header.starts_with(JOURNAL_MAGIC) {
                break;
            }
        }
        let (theirs, their_shard, _) =
            parse_header(&header).ok_or_else(|| refuse("not a tsd campaign journal".into()))?;
        if let Some(d) = identity.first_difference(&theirs, "the journal") {
            return Err(refuse(d));
        }
        if their_shard != shard {
            return Err(refuse(format!(
                "shard is {their_shard} in the journal, {shard} here"
            )));
        }
        // Complete records; a last line without newline or with a bad checksum is a write
        // that was cut off and is dropped, anything else damaged is refused.
        let mut valid = total;
        let mut records = 0usize;
        let mut damaged: Option<usize> = None;
        loop {
            let n = read_line(&mut line)?;
            if n == 0 {
                break;
            }
            total += n as u64;
            records += 1;
            if damaged.is_some() {
                continue;
            }
            let text = String::from_utf8_lossy(&line);
            match text
                .strip_suffix('\n')
                .and_then(|l| parse_record(l, levels))
            {
                Some(groups) => {
                    for (g, rows) in groups {
                        done(g, rows)?;
                    }
                    valid += n as u64;
                }
                None => damaged = Some(records),
            }
        }
        if let Some(d) = damaged.filter(|&d| d < records) {
            return Err(refuse(format!(
                "record {d} of {records} is damaged and not the last one"
            )));
        }
        if valid < total {
            file.set_len(valid)
                .and_then(|()| file.sync_all())
                .map_err(|e| io_error(&path, "cut off its torn last record", e))?;
        }
        file.seek(SeekFrom::End(0))
            .map_err(|e| io_error(&path, "seek", e))?;
        Ok(Journal { path, file })
    }

    /// Appends the rows of one finished unit (each group with its CSV lines) durably.
    pub fn append(&mut self, groups: &[(usize, &[String])]) -> Result<(), HarnessError> {
        let line = record(groups);
        self.file
            .write_all(line.as_bytes())
            .and_then(|()| self.file.sync_data())
            .map_err(|e| io_error(&self.path, "append to the journal", e))
    }

    /// Writes the final file atomically (the text `write` writes), then removes the journal.
    pub fn finish(
        self,
        out: &Path,
        write: impl FnOnce(&mut dyn Write) -> Result<(), HarnessError>,
    ) -> Result<(), HarnessError> {
        write_atomically_with(out, write)?;
        drop(self.file);
        std::fs::remove_file(&self.path)
            .and_then(|()| sync_dir(&self.path))
            .map_err(|e| io_error(&self.path, "remove the journal", e))
    }
}

/// The comment line that starts a shard CSV (no newline).
pub fn shard_line(identity: &Identity, seed: u64, shard: &str, rows: usize, of: usize) -> String {
    format!(
        "{SHARD_LINE_PREFIX}grid={} seed={seed} shard={shard} rows={rows} of={of}",
        identity.hex()
    )
}

/// A parsed shard line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShardLine {
    pub grid: String,
    pub seed: String,
    pub index: usize,
    pub count: usize,
    pub rows: usize,
    pub of: usize,
}

/// Parses a shard line; `None` if it is not one.
pub fn parse_shard_line(line: &str) -> Option<ShardLine> {
    let rest = line.strip_prefix(SHARD_LINE_PREFIX)?;
    let field = |name: &str| {
        rest.split(' ')
            .find_map(|f| f.strip_prefix(name)?.strip_prefix('='))
    };
    let (k, n) = field("shard")?.split_once('/')?;
    Some(ShardLine {
        grid: field("grid")?.to_owned(),
        seed: field("seed")?.to_owned(),
        index: k.parse().ok()?,
        count: n.parse().ok()?,
        rows: field("rows")?.parse().ok()?,
        of: field("of")?.parse().ok()?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    #[allow(dead_code)]
    enum Noise {
        SnrDb(f64),
        None,
    }
    #[derive(Debug)]
    #[allow(dead_code)]
    struct Cond {
        speed: f64,
        noise: Noise,
    }
    #[derive(Debug)]
    #[allow(dead_code)]
    struct G {
        conditions: Vec<Cond>,
        damage: Vec<f64>,
        runs: usize,
        path: Option<PathBuf>,
    }

    fn grid(runs: usize, snr: f64) -> G {
        G {
            conditions: vec![
                Cond {
                    speed: 20.0,
                    noise: Noise::SnrDb(snr),
                },
                Cond {
                    speed: 15.0,
                    noise: Noise::None,
                },
            ],
            damage: vec![0.0, 0.5],
            runs,
            path: Some("/a b/{x}".into()),
        }
    }

    #[test]
    fn debug_flattens_into_named_paths() {
        let e = flatten_debug(&format!("{:#?}", grid(3, 75.0)));
        let s: Vec<String> = e.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        assert_eq!(
            s,
            [
                "conditions[0].speed = 20.0",
                "conditions[0].noise = SnrDb",
                "conditions[0].noise[0] = 75.0",
                "conditions[1].speed = 15.0",
                "conditions[1].noise = None",
                "damage[0] = 0.0",
                "damage[1] = 0.5",
                "runs = 3",
                "path = Some",
                "path[0] = \"/a b/{x}\"",
            ]
        );
    }

    #[test]
    fn identity_names_the_first_difference() {
        let a = Identity::of(&grid(3, 75.0));
        assert_eq!(a, Identity::of(&grid(3, 75.0)));
        assert_eq!(a.first_difference(&a.clone(), "x"), None);
        let b = Identity::of(&grid(4, 65.0));
        assert_ne!(a.fingerprint, b.fingerprint);
        assert_eq!(
            a.first_difference(&b, "the journal").unwrap(),
            "conditions[0].noise[0] is 65.0 in the journal, 75.0 here (and 1 more differences)"
        );
    }

    #[test]
    fn records_round_trip_and_torn_ones_are_rejected() {
        let rows = vec!["4,x".to_owned(), "5,y".to_owned()];
        let rows7 = vec!["14,z".to_owned(), "15,w".to_owned()];
        let line = record(&[(2, &rows), (7, &rows7)]);
        let parsed = parse_record(line.trim_end_matches('\n'), 2).unwrap();
        assert_eq!(parsed, vec![(2, rows.clone()), (7, rows7)]);
        // every strict prefix (a torn write) and a flipped byte are rejected
        for cut in 0..line.len() - 1 {
            assert!(parse_record(&line[..cut], 2).is_none(), "prefix {cut}");
        }
        let flipped = line.replacen("x", "q", 1);
        assert!(parse_record(flipped.trim_end(), 2).is_none());
        // rows that are not the group's own indices
        assert!(parse_record(record(&[(3, &rows)]).trim_end(), 2).is_none());
    }

    #[test]
    fn journal_resumes_cuts_a_torn_tail_and_refuses_other_grids() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("c.csv");
        let id = Identity::of(&grid(3, 75.0));
        let rows0 = vec!["0,a".to_owned(), "1,b".to_owned()];
        let rows1 = vec!["2,c".to_owned(), "3,d".to_owned()];
        let open = |id: &Identity, shard: &str, restart: bool| {
            let mut done = Vec::new();
            Journal::open(&out, id, shard, 2, restart, &mut |g, rows| {
                done.push((g, rows));
                Ok(())
            })
            .map(|j| (j, done))
        };
        {
            let (mut j, done) = open(&id, "all", false).unwrap();
            assert!(done.is_empty());
            j.append(&[(0, &rows0)]).unwrap();
            j.append(&[(1, &rows1)]).unwrap();
        }
        // a torn third record
        let path = journal_path(&out);
        let mut f = OpenOptions::new().append(true).open(&path).unwrap();
        f.write_all(&record(&[(2, &rows0)]).as_bytes()[..9])
            .unwrap();
        drop(f);
        let size = std::fs::metadata(&path).unwrap().len();
        {
            let (_j, done) = open(&id, "all", false).unwrap();
            assert_eq!(done, vec![(0, rows0), (1, rows1)]);
        }
        assert_eq!(std::fs::metadata(&path).unwrap().len(), size - 9);
        let other = Identity::of(&grid(4, 75.0));
        let e = open(&other, "all", false).err().unwrap();
        assert!(
            e.to_string().contains("runs is 3 in the journal, 4 here"),
            "{e}"
        );
        let e = open(&id, "2/4", false).err().unwrap();
        assert!(
            e.to_string()
                .contains("shard is all in the journal, 2/4 here"),
            "{e}"
        );
        let (j, done) = open(&other, "all", true).unwrap();
        assert!(done.is_empty());
        j.finish(&out, |w| {
            w.write_all(b"final\n")
                .map_err(|e| HarnessError::Runtime(e.to_string()))
        })
        .unwrap();
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "final\n");
        assert!(!path.exists());
        assert!(!with_suffix(&out, ".tmp").exists());
    }

    #[test]
    fn shard_lines_round_trip() {
        let id = Identity::of(&grid(3, 75.0));
        let l = shard_line(&id, 2017, "3/8", 12, 96);
        assert_eq!(
            parse_shard_line(&l).unwrap(),
            ShardLine {
                grid: id.hex(),
                seed: "2017".into(),
                index: 3,
                count: 8,
                rows: 12,
                of: 96
            }
        );
        assert_eq!(parse_shard_line("index,sensors"), None);
    }
}
