//! Shards of one campaign merged back into the unsharded file.

use super::csv_header;
use crate::error::HarnessError;
use crate::journal;
use crate::output::write_output;
use crate::user_commands::CAMPAIGN_SHARD;
use std::path::{Path, PathBuf};

/// Crossing indices as ranges, the first few (`3-5, 9, 12-14, … (40 in all)`).
pub(super) fn index_ranges(indices: &[usize]) -> String {
    let mut ranges: Vec<(usize, usize)> = Vec::new();
    for &i in indices {
        match ranges.last_mut() {
            Some((_, hi)) if *hi + 1 == i => *hi = i,
            _ => ranges.push((i, i)),
        }
    }
    let mut parts: Vec<String> = ranges
        .iter()
        .take(8)
        .map(|&(lo, hi)| {
            if lo == hi {
                format!("{lo}")
            } else {
                format!("{lo}-{hi}")
            }
        })
        .collect();
    if ranges.len() > 8 {
        parts.push(format!("… ({} in all)", indices.len()));
    }
    parts.join(", ")
}

/// Merges the shards of one campaign (`(name, text)` each) into the unsharded file: every
/// input must carry the shard line of the same grid and seed, each shard 1..N exactly once
/// with all its rows; rows are sorted by crossing index.
pub fn merge_texts(inputs: &[(String, String)]) -> Result<String, HarnessError> {
    let usage = |m: String| HarnessError::Usage(m);
    let mut shards: Vec<(&str, journal::ShardLine)> = Vec::new();
    let mut rows: Vec<(usize, &str)> = Vec::new();
    for (name, text) in inputs {
        let mut lines = text.lines();
        let shard = lines
            .next()
            .and_then(journal::parse_shard_line)
            .ok_or_else(|| {
                usage(format!(
                    "{name}: not a campaign shard (its first line must be the '{}grid=…' line \
                     of `{CAMPAIGN_SHARD}`)",
                    journal::SHARD_LINE_PREFIX
                ))
            })?;
        if lines.next() != Some(csv_header()) {
            return Err(usage(format!(
                "{name}: the second line is not this tsd's campaign CSV header"
            )));
        }
        if let Some((first, f)) = shards.first() {
            let what = if f.seed != shard.seed {
                Some(format!("seed {} there, {} here", f.seed, shard.seed))
            } else if f.count != shard.count {
                Some(format!(
                    "shard {}/{} there, {}/{} here",
                    f.index, f.count, shard.index, shard.count
                ))
            } else if f.grid != shard.grid {
                Some(format!("grid {} there, {} here", f.grid, shard.grid))
            } else {
                None
            };
            if let Some(what) = what {
                return Err(usage(format!(
                    "{name} is from another campaign than {first} ({what})"
                )));
            }
        }
        if let Some((other, _)) = shards.iter().find(|(_, s)| s.index == shard.index) {
            return Err(usage(format!(
                "shard {}/{} is given twice: {other} and {name}",
                shard.index, shard.count
            )));
        }
        let before = rows.len();
        for (n, line) in lines.enumerate() {
            if line.is_empty() {
                continue;
            }
            let index = line
                .split(',')
                .next()
                .and_then(|f| f.parse::<usize>().ok())
                .ok_or_else(|| {
                    usage(format!(
                        "{name}, line {}: the first field must be the crossing index",
                        n + 3
                    ))
                })?;
            rows.push((index, line));
        }
        if rows.len() - before != shard.rows {
            return Err(usage(format!(
                "{name} (shard {}/{}): {} rows, it was written with {}",
                shard.index,
                shard.count,
                rows.len() - before,
                shard.rows
            )));
        }
        shards.push((name, shard));
    }
    let Some((_, first)) = shards.first() else {
        return Err(usage("no shards to merge".into()));
    };
    rows.sort_by_key(|r| r.0);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(usage(format!(
            "crossing index {} appears in more than one input",
            w[0].0
        )));
    }
    let missing_shards: Vec<String> = (1..=first.count)
        .filter(|k| !shards.iter().any(|(_, s)| s.index == *k))
        .map(|k| format!("{k}/{}", first.count))
        .collect();
    let present: std::collections::HashSet<usize> = rows.iter().map(|r| r.0).collect();
    let missing: Vec<usize> = (0..first.of).filter(|i| !present.contains(i)).collect();
    if !missing_shards.is_empty() || !missing.is_empty() || rows.len() != first.of {
        return Err(usage(format!(
            "incomplete campaign: shard{} {} missing; crossings not in any input: {}",
            if missing_shards.len() == 1 { "" } else { "s" },
            if missing_shards.is_empty() {
                "none".to_owned()
            } else {
                missing_shards.join(", ")
            },
            index_ranges(&missing)
        )));
    }
    let mut out = String::from(csv_header());
    out.push('\n');
    for (_, line) in rows {
        out.push_str(line);
        out.push('\n');
    }
    Ok(out)
}

/// `tsd merge`: the shard files `inputs` merged into `out` (atomically), or to stdout.
pub fn merge_files(files: &[PathBuf], out: Option<&Path>) -> Result<(), HarnessError> {
    let mut inputs = Vec::new();
    for p in files {
        let text = std::fs::read_to_string(p)
            .map_err(|e| HarnessError::Usage(format!("{}: cannot read: {e}", p.display())))?;
        inputs.push((p.display().to_string(), text));
    }
    write_output(out, &merge_texts(&inputs)?)
}
