//! Campaign rows put back in index order in bounded memory: an external merge sort.
//!
//! Rows (CSV lines whose first field is the crossing index) arrive in any order. They are held
//! in a buffer of at most a budget of bytes ([`ROW_BUDGET_BYTES`]); a full buffer is sorted and
//! spilled as a sorted run to a file of a private spill directory. At the end the runs and the
//! buffer are merged (k-way, at most [`MERGE_FAN_IN`] files at once) straight into the output.
//! The spill directory is created at the first spill and removed with everything in it when
//! the sorter is dropped, whether the run succeeded or failed.

use crate::error::HarnessError;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Bytes of rows a campaign holds in memory before it spills them to disk (64 MiB: about
/// 300 000 rows). Peak memory of `tsd campaign` is this plus the workers' own, whatever the
/// size of the grid.
pub const ROW_BUDGET_BYTES: usize = 64 << 20;

/// Most sorted runs merged at once (and so files open at once).
pub const MERGE_FAN_IN: usize = 64;

/// A held row: its crossing index and where its text is in the buffer.
type Entry = (usize, usize, usize);

/// Bytes of one entry.
const ENTRY_BYTES: usize = std::mem::size_of::<Entry>();

/// The crossing index of a row: its first field.
fn index_of(line: &str) -> Option<usize> {
    line.split(',').next()?.parse().ok()
}

/// Rows sorted by crossing index within a memory budget, spilling sorted runs to disk.
pub struct SortedRows {
    /// The spill directory.
    spill_dir: PathBuf,
    /// Created at the first spill; removed on drop.
    created: bool,
    budget: usize,
    /// The held rows' text, one after another: one allocation, reused after a spill (at most
    /// 7/8 of the budget unless one row is larger).
    text: String,
    /// The held rows (at most 1/8 of the budget, at least one).
    entries: Vec<Entry>,
    /// The sorted runs, oldest first, each with its level (0: a spill; L + 1: a merge of
    /// [`MERGE_FAN_IN`] runs of level L).
    runs: Vec<(PathBuf, usize)>,
    next_run: usize,
    peak_held: usize,
    spills: usize,
}

impl SortedRows {
    /// A sorter with the default budget that spills into the directory `spill_dir`: created
    /// at the first spill (replacing one of that name), removed with its contents on drop.
    pub fn new(spill_dir: PathBuf) -> SortedRows {
        SortedRows::with_budget(spill_dir, ROW_BUDGET_BYTES)
    }

    /// [`SortedRows::new`] with a budget of `budget` bytes (tests force spills with a tiny one).
    pub fn with_budget(spill_dir: PathBuf, budget: usize) -> SortedRows {
        SortedRows {
            spill_dir,
            created: false,
            budget,
            text: String::new(),
            entries: Vec::new(),
            runs: Vec::new(),
            next_run: 0,
            peak_held: 0,
            spills: 0,
        }
    }

    /// Adds one row (a CSV line, no newline, starting with its crossing index).
    pub fn push(&mut self, line: &str) -> Result<(), HarnessError> {
        let index = index_of(line).ok_or_else(|| {
            HarnessError::Runtime(format!("a campaign row without its index: {line}"))
        })?;
        let text_limit = self.budget / 8 * 7;
        let entries_limit = (self.budget / 8 / ENTRY_BYTES).max(1);
        let fits = |s: &SortedRows| {
            let need = s.text.len() + line.len();
            (need <= s.text.capacity() || need <= text_limit)
                && (s.entries.len() < s.entries.capacity() || s.entries.len() < entries_limit)
        };
        if !fits(self) && !self.entries.is_empty() {
            self.spill()?;
        }
        // Both grow by doubling up to their limits (or to one row larger than the budget).
        let need = self.text.len() + line.len();
        if need > self.text.capacity() {
            let cap = (2 * self.text.capacity())
                .max(need)
                .min(text_limit.max(need));
            self.text.reserve_exact(cap - self.text.len());
        }
        if self.entries.len() == self.entries.capacity() {
            let len = self.entries.len();
            let cap = (2 * len).max(1).min(entries_limit.max(len + 1));
            self.entries.reserve_exact(cap - len);
        }
        let start = self.text.len();
        self.text.push_str(line);
        self.entries.push((index, start, self.text.len()));
        self.peak_held = self.peak_held.max(self.held_bytes());
        Ok(())
    }

    /// Bytes of rows held now: the allocated text and entries.
    pub fn held_bytes(&self) -> usize {
        self.text.capacity() + self.entries.capacity() * ENTRY_BYTES
    }

    /// The most bytes of rows held at once ([`SortedRows::held_bytes`]): at most the budget,
    /// unless one row alone is larger.
    pub fn peak_held_bytes(&self) -> usize {
        self.peak_held
    }

    /// Sorted runs spilled so far.
    pub fn spills(&self) -> usize {
        self.spills
    }

    /// Rows held in memory now.
    pub fn held_rows(&self) -> usize {
        self.entries.len()
    }

    fn io(&self, path: &Path, what: &str, e: std::io::Error) -> HarnessError {
        HarnessError::Runtime(format!("{}: cannot {what}: {e}", path.display()))
    }

    /// A new run file's path (creating the spill directory first if needed).
    fn new_run_path(&mut self) -> Result<PathBuf, HarnessError> {
        if !self.created {
            let dir = &self.spill_dir;
            std::fs::create_dir(dir)
                .or_else(|e| match e.kind() {
                    // Left by a killed run of the same name.
                    std::io::ErrorKind::AlreadyExists => {
                        std::fs::remove_dir_all(dir).and_then(|()| std::fs::create_dir(dir))
                    }
                    _ => Err(e),
                })
                .map_err(|e| self.io(dir, "create the spill directory", e))?;
            self.created = true;
        }
        let path = self.spill_dir.join(format!("run-{}", self.next_run));
        self.next_run += 1;
        Ok(path)
    }

    /// Sorts the held rows and writes them as a sorted run.
    fn spill(&mut self) -> Result<(), HarnessError> {
        self.entries.sort_unstable_by_key(|e| e.0);
        let path = self.new_run_path()?;
        let write = |path: &Path, s: &SortedRows| -> std::io::Result<()> {
            let mut w = BufWriter::with_capacity(1 << 16, File::create(path)?);
            for &(_, start, end) in &s.entries {
                w.write_all(&s.text.as_bytes()[start..end])?;
                w.write_all(b"\n")?;
            }
            w.flush()
        };
        write(&path, self).map_err(|e| self.io(&path, "write a sorted run", e))?;
        self.runs.push((path, 0));
        self.entries.clear();
        self.text.clear();
        self.spills += 1;
        // Runs of one level merge into one of the next when there are MERGE_FAN_IN of them
        // (each row is rewritten once per level: log_64 of the number of spills).
        while let Some(&(_, level)) = self.runs.last() {
            let same = self.runs.iter().rev().take_while(|r| r.1 == level).count();
            if same < MERGE_FAN_IN {
                break;
            }
            self.merge_newest(MERGE_FAN_IN, level + 1)?;
        }
        Ok(())
    }

    /// Merges the newest `count` runs into one run of `level`.
    fn merge_newest(&mut self, count: usize, level: usize) -> Result<(), HarnessError> {
        let newest: Vec<PathBuf> = self
            .runs
            .drain(self.runs.len() - count..)
            .map(|(p, _)| p)
            .collect();
        let path = self.new_run_path()?;
        let file = File::create(&path).map_err(|e| self.io(&path, "write a sorted run", e))?;
        let mut w = BufWriter::with_capacity(1 << 16, file);
        let fail = |e: std::io::Error| self.io(&path, "write a sorted run", e);
        merge_into(&newest, HeldRows::default(), &mut w, &fail)
            .and_then(|()| w.flush().map_err(fail))?;
        for p in &newest {
            std::fs::remove_file(p).map_err(|e| self.io(p, "remove a sorted run", e))?;
        }
        self.runs.push((path, level));
        Ok(())
    }

    /// Writes every row, in index order, each followed by a newline, to `out` (`fail` names
    /// it in a write error).
    pub fn write_sorted(
        mut self,
        out: &mut dyn Write,
        fail: &dyn Fn(std::io::Error) -> HarnessError,
    ) -> Result<(), HarnessError> {
        while self.runs.len() > MERGE_FAN_IN {
            let level = self.runs[self.runs.len() - MERGE_FAN_IN].1 + 1;
            self.merge_newest(MERGE_FAN_IN, level)?;
        }
        let mut held = HeldRows {
            text: std::mem::take(&mut self.text),
            entries: std::mem::take(&mut self.entries),
            next: 0,
        };
        held.entries.sort_unstable_by_key(|e| e.0);
        let runs: Vec<PathBuf> = self.runs.iter().map(|(p, _)| p.clone()).collect();
        merge_into(&runs, held, out, fail)
    }

    /// Removes a spill directory of this name left by a killed run (call only while the name
    /// is this run's own, e.g. under the journal's lock, and before the first spill).
    pub fn remove_leftover(&self) {
        if !self.created && self.spill_dir.is_dir() {
            let _ = std::fs::remove_dir_all(&self.spill_dir);
        }
    }
}

impl Drop for SortedRows {
    fn drop(&mut self) {
        if self.created {
            let _ = std::fs::remove_dir_all(&self.spill_dir);
        }
    }
}

/// The held rows, sorted, as a source of a merge.
#[derive(Default)]
struct HeldRows {
    text: String,
    entries: Vec<Entry>,
    next: usize,
}

/// One sorted source of a merge: a run file or the held rows.
enum Source {
    File {
        path: PathBuf,
        reader: BufReader<File>,
        line: String,
    },
    HeldRows(HeldRows),
}

impl Source {
    /// The next row (without newline) and its index.
    fn next(&mut self) -> Result<Option<(usize, String)>, HarnessError> {
        match self {
            Source::HeldRows(h) => Ok(h.entries.get(h.next).map(|&(index, start, end)| {
                h.next += 1;
                (index, h.text[start..end].to_owned())
            })),
            Source::File { path, reader, line } => {
                line.clear();
                let n = reader.read_line(line).map_err(|e| {
                    HarnessError::Runtime(format!(
                        "{}: cannot read a sorted run: {e}",
                        path.display()
                    ))
                })?;
                if n == 0 {
                    return Ok(None);
                }
                let row = line.strip_suffix('\n').unwrap_or(line).to_owned();
                let index = index_of(&row).ok_or_else(|| {
                    HarnessError::Runtime(format!("{}: a damaged sorted run", path.display()))
                })?;
                Ok(Some((index, row)))
            }
        }
    }
}

/// Merges the sorted run files `runs` and the sorted `held` rows into `out` in index order.
fn merge_into(
    runs: &[PathBuf],
    held: HeldRows,
    out: &mut dyn Write,
    fail: &dyn Fn(std::io::Error) -> HarnessError,
) -> Result<(), HarnessError> {
    let mut sources = Vec::with_capacity(runs.len() + 1);
    for path in runs {
        let file = File::open(path).map_err(|e| {
            HarnessError::Runtime(format!("{}: cannot read a sorted run: {e}", path.display()))
        })?;
        sources.push(Source::File {
            path: path.clone(),
            reader: BufReader::with_capacity(1 << 16, file),
            line: String::new(),
        });
    }
    sources.push(Source::HeldRows(held));
    // (index, source) of each source's next row; equal indices keep the sources' order.
    let mut heap = BinaryHeap::new();
    let mut heads: Vec<Option<String>> = Vec::with_capacity(sources.len());
    for (s, source) in sources.iter_mut().enumerate() {
        match source.next()? {
            Some((index, row)) => {
                heap.push(Reverse((index, s)));
                heads.push(Some(row));
            }
            None => heads.push(None),
        }
    }
    while let Some(Reverse((_, s))) = heap.pop() {
        if let Some(row) = heads[s].take() {
            out.write_all(row.as_bytes()).map_err(fail)?;
            out.write_all(b"\n").map_err(fail)?;
        }
        if let Some((index, row)) = sources[s].next()? {
            heap.push(Reverse((index, s)));
            heads[s] = Some(row);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows pushed in a scrambled order with a budget of a few rows come out in index order,
    /// through many spills and merge passes, within the budget; the spill directory is gone
    /// afterwards, and also when the sorter is dropped unfinished.
    #[test]
    fn scrambled_rows_come_out_in_index_order_and_spills_are_removed() {
        let dir = std::env::temp_dir().join(format!("tsd-sorted-rows-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let spill = dir.join("spill");
        let n = 20_000usize;
        let row = |i: usize| format!("{i},row {i},{}", "x".repeat(i % 7));
        // Four entries (an eighth of the budget); the text fits in the rest.
        let budget = 8 * 4 * ENTRY_BYTES;
        let mut sorted = SortedRows::with_budget(spill.clone(), budget);
        // A permutation of 0..n: i * 7919 mod n (7919 is prime, n = 2^5 * 5^4).
        for k in 0..n {
            sorted.push(&row(k * 7919 % n)).unwrap();
            assert!(sorted.held_bytes() <= budget && sorted.held_rows() <= 4);
        }
        // Two levels of merges: more than 64^2 spills.
        assert!(
            sorted.spills() > MERGE_FAN_IN * MERGE_FAN_IN,
            "{}",
            sorted.spills()
        );
        assert!(sorted.runs.len() < MERGE_FAN_IN, "{}", sorted.runs.len());
        assert!(sorted.peak_held_bytes() <= budget);
        assert!(spill.is_dir());
        let fail = |e: std::io::Error| HarnessError::Runtime(e.to_string());
        let mut out = Vec::new();
        sorted.write_sorted(&mut out, &fail).unwrap();
        let want: String = (0..n).map(|i| row(i) + "\n").collect();
        assert!(String::from_utf8(out).unwrap() == want, "rows out of order");
        assert!(!spill.exists(), "the spill directory is removed");
        // Dropped before the end (an error elsewhere): removed too.
        let mut unfinished = SortedRows::with_budget(spill.clone(), budget);
        for i in 0..100 {
            unfinished.push(&row(i)).unwrap();
        }
        assert!(spill.is_dir());
        drop(unfinished);
        assert!(!spill.exists());
        // No spill, no directory; a row larger than the budget is held alone.
        let mut small = SortedRows::with_budget(spill.clone(), 1);
        small.push(&row(1)).unwrap();
        assert!(!spill.exists());
        small.push(&row(0)).unwrap();
        assert_eq!(small.held_rows(), 1);
        let mut out = Vec::new();
        small.write_sorted(&mut out, &fail).unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            row(0) + "\n" + &row(1) + "\n"
        );
        assert!(!spill.exists());
        assert!(SortedRows::new(spill).push("no index").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
