//! The header row: which column is time, distance, each sensor and the pitch.

use super::*;

/// The header the format expects, for messages.
pub(super) fn header_pattern() -> String {
    format!("{TIME},{DISTANCE},h1_m..hN_m (N = 3 or 5)[,{PITCH}]")
}

/// Where the format's columns are in a file.
#[derive(Clone, Debug, Default)]
pub(super) struct Columns {
    /// Column indices, 0-based.
    pub time: usize,
    pub distance: usize,
    /// Sensor 1 first.
    pub sensors: Vec<usize>,
    pub pitch: Option<usize>,
    /// Columns of other names.
    pub ignored: Vec<usize>,
}

impl Columns {
    /// The columns of the header `names`; the error names the column and what is wrong.
    pub(super) fn find(names: &[String]) -> Result<Columns, String> {
        for (i, n) in names.iter().enumerate() {
            if let Some(j) = names[..i].iter().position(|m| m == n) {
                return Err(format!(
                    "column {} ({n}) duplicates column {}: each column may appear once",
                    i + 1,
                    j + 1
                ));
            }
        }
        let at = |name: &str| names.iter().position(|n| n == name);
        let found = || {
            let shown: Vec<String> = names
                .iter()
                .take(12)
                .map(|n| format!("{:?}", n.chars().take(40).collect::<String>()))
                .collect();
            format!(
                "{}{}",
                shown.join(", "),
                if names.len() > 12 { ", …" } else { "" }
            )
        };
        let need = |name: &str| {
            at(name).ok_or_else(|| {
                format!(
                    "no column {name}: found {} column{} ({}); {}",
                    names.len(),
                    if names.len() == 1 { "" } else { "s" },
                    found(),
                    header_pattern()
                )
            })
        };
        let time = need(TIME)?;
        let distance = need(DISTANCE)?;
        let mut sensors = Vec::new();
        while let Some(c) = at(&sensor_column(sensors.len() + 1)) {
            sensors.push(c);
        }
        // A sensor column after a missing one (h1_m, h3_m) or beyond 5 is a numbering error.
        let sensor_like = |n: &str| {
            n.strip_prefix('h')
                .and_then(|r| r.strip_suffix("_m"))
                .is_some_and(|k| k.parse::<usize>().is_ok())
        };
        if let Some(stray) = names
            .iter()
            .enumerate()
            .find(|(i, n)| sensor_like(n) && !sensors.contains(i))
        {
            return Err(format!(
                "column {} ({}): sensors must be numbered h1_m..hN_m without a gap, N = 3 or 5 \
                 (found h1_m..h{}_m)",
                stray.0 + 1,
                stray.1,
                sensors.len()
            ));
        }
        if !SENSOR_COUNTS.contains(&sensors.len()) {
            return Err(format!(
                "{} sensor columns (h1_m..h{}_m): allowed 3 or 5",
                sensors.len(),
                sensors.len()
            ));
        }
        let pitch = at(PITCH);
        let used: Vec<usize> = [time, distance]
            .into_iter()
            .chain(sensors.iter().copied())
            .chain(pitch)
            .collect();
        let ignored = (0..names.len()).filter(|c| !used.contains(c)).collect();
        Ok(Columns {
            time,
            distance,
            sensors,
            pitch,
            ignored,
        })
    }
}
