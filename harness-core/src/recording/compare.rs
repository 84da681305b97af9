//! A new crossing judged against healthy baseline crossings of the same bridge.
//!
//! Each recording is processed by firmware-core ([`super::process`]); a 5-sensor recording
//! gives the kurtosis (all five sensors) and the curvatures of the 3-sensor TSD its sensors 1,
//! 3 and 5 form (spacing doubled), a 3-sensor recording the curvatures. The Q31-filtered
//! indicator is placed on the bridge where its input was measured ([`series_of`]: sensor 1's
//! `distance_m` minus the bridge start, plus the indicator's offset from sensor 1, filtered
//! values moved back by firmware-core's group delay) and resampled by linear interpolation
//! onto one grid of [`GRID_STEP_M`] from the first support to the second, so crossings at
//! different speeds, or braking, compare by position.
//!
//! For a crossing `c` and baselines `b_1..b_n`: `rms_m` = RMS over the grid of `c − mean(b)`;
//! each of the n + 1 curves also gets the score "RMS of it minus the mean of the other n"
//! (for `c` that is `rms_m`), and `threshold_m` is the largest baseline score. `damage_detected`
//! = `rms_m > threshold_m`. The n + 1 scores are one symmetric function of each curve and the
//! others, so for a healthy crossing exchangeable with the baselines each is the largest with
//! the same probability: the false-alarm rate is exactly 1 / (n + 1) (ties have probability 0).
//! `baseline_rms_m` are the baselines' own spread: each against the mean of the other n − 1.
//!
//! The bridge's response depends on the vehicle's speed (a 0.05 m/s difference at 20 m/s
//! changes the kurtosis by about half the threshold of four SNR 75 dB baselines,
//! `docs/recordings.md`), so a crossing is judged only against the baselines driven like it:
//! those whose lowest and highest speed over the bridge ([`SpeedRange`]) are each within the
//! speed tolerance of the crossing's. With fewer than 2 such baselines the crossing is not
//! judged ([`CrossingVerdict::not_judged`]) rather than flagged for its speed.

use super::format::Recording;
use super::process::{frames, run, FirmwareOptions};
use crate::error::HarnessError;
use crate::processing::{
    filter_group_delay_samples, half_span, offset_from_first_sensor, series_of, PositionSeries,
    Stage,
};
use firmware_core::{FilterVariant, Indicator, Output};
use fmu::model::readable;
use report::stats;

/// Step of the common position grid, m.
pub const GRID_STEP_M: f64 = 0.01;

/// Frames of valid filtered output a recording needs before the bridge (0.2 s at 1 kHz, more
/// than four group delays of the 9th-order 20 Hz Butterworth): the filter starts from rest
/// when the time shift is first filled and its start-up transient must be over.
pub const FILTER_SETTLE_FRAMES: usize = 200;

/// Where the bridge is and how the sensors are spaced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    /// `distance_m` at which sensor 1 is over the first support, m.
    pub bridge_start_m: f64,
    /// Span between the supports, m.
    pub bridge_length_m: f64,
}

impl Geometry {
    /// Checks the values (finite, a positive length); the error names the option.
    pub fn validate(&self) -> Result<(), HarnessError> {
        if !self.bridge_start_m.is_finite() {
            return Err(HarnessError::Usage(format!(
                "--bridge-start {}: must be a finite distance_m, m",
                readable(self.bridge_start_m)
            )));
        }
        if !(self.bridge_length_m.is_finite() && self.bridge_length_m > 0.0) {
            return Err(HarnessError::Usage(format!(
                "--bridge-length {}: must be a finite length > 0, m",
                readable(self.bridge_length_m)
            )));
        }
        Ok(())
    }
}

/// Window over which the speed of a recording is measured, s (0.1 s: at 1 kHz and a 1 mm
/// odometer the speed at 14 m/s is resolved to 0.01 m/s).
pub const SPEED_WINDOW_S: f64 = 0.1;

/// Default of the speed tolerance of [`compare`], m/s: the largest difference between a
/// crossing's speed over the bridge and a baseline's for the baseline to be used.
pub const DEFAULT_SPEED_TOLERANCE_M_S: f64 = 0.05;

/// The lowest and highest speed of a recording while sensor 1 is over the bridge, m/s, each
/// measured over [`SPEED_WINDOW_S`] (distance_m over time_s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedRange {
    pub min_m_s: f64,
    pub max_m_s: f64,
}

impl SpeedRange {
    /// The speed range of `rec` while `distance_m` is in `[start_m, end_m]`.
    pub fn over(rec: &Recording, start_m: f64, end_m: f64) -> SpeedRange {
        let w = ((SPEED_WINDOW_S / rec.period_s).round() as usize).clamp(1, rec.len() - 1);
        let (mut min_m_s, mut max_m_s) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..rec.len() - w {
            let mid = 0.5 * (rec.distance_m[k] + rec.distance_m[k + w]);
            if (start_m..=end_m).contains(&mid) {
                let v = (rec.distance_m[k + w] - rec.distance_m[k])
                    / (rec.time_s[k + w] - rec.time_s[k]);
                min_m_s = min_m_s.min(v);
                max_m_s = max_m_s.max(v);
            }
        }
        SpeedRange { min_m_s, max_m_s }
    }

    /// True if both ends are within `tolerance_m_s` of `other`'s.
    pub fn matches(&self, other: &SpeedRange, tolerance_m_s: f64) -> bool {
        (self.min_m_s - other.min_m_s).abs() <= tolerance_m_s
            && (self.max_m_s - other.max_m_s).abs() <= tolerance_m_s
    }
}

impl std::fmt::Display for SpeedRange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.2}-{:.2} m/s", self.min_m_s, self.max_m_s)
    }
}

/// The filtered indicators of one recording on the grid.
#[derive(Clone, Debug)]
pub struct Curves {
    pub source: String,
    /// Its speed while sensor 1 is over the bridge.
    pub speed: SpeedRange,
    /// The indicators, in [`Indicator::ALL`] order, each with its value per grid point, m.
    pub curves: Vec<(Indicator, Vec<f64>)>,
}

/// The grid positions, m from the first support.
pub fn grid(length_m: f64) -> Vec<f64> {
    let per_m = (1.0 / GRID_STEP_M).round();
    let n = (length_m * per_m).round() as usize;
    (0..=n).map(|j| (j as f64 / per_m).min(length_m)).collect()
}

/// The indicators a comparison of recordings with `sensors` sensors covers (in
/// [`Indicator::ALL`] order); `pitch`: whether they have the pitch column.
pub fn compared_indicators(sensors: usize, pitch: bool) -> Vec<Indicator> {
    Indicator::ALL
        .into_iter()
        .filter(|&i| match i {
            Indicator::Curvature => true,
            Indicator::CurvatureNoPitch => pitch,
            Indicator::Kurtosis => sensors == 5,
        })
        .collect()
}

/// Processes `rec` and puts its indicators, filtered in `filter`'s arithmetic, on the grid of
/// `geometry`.
pub fn curves(
    rec: &Recording,
    options: &FirmwareOptions,
    geometry: &Geometry,
    filter: FilterVariant,
) -> Result<Curves, HarnessError> {
    let indicators = compared_indicators(rec.sensors, rec.pitch_rad.is_some());
    let (first, last) = (rec.distance_m[0], rec.distance_m[rec.len() - 1]);
    let (start, end) = (
        geometry.bridge_start_m,
        geometry.bridge_start_m + geometry.bridge_length_m,
    );
    if start < first || end > last {
        return Err(HarnessError::Usage(format!(
            "{}: the bridge (--bridge-start {} m + --bridge-length {} m) is outside the \
             recording: its distance_m runs from {} to {} m",
            rec.source,
            readable(start),
            readable(geometry.bridge_length_m),
            readable(first),
            readable(last)
        )));
    }
    // (processor spacing factor, sensor slots) of the two processors.
    let five: (f64, Vec<usize>) = (1.0, (0..5).collect());
    let three: (f64, Vec<usize>) = if rec.sensors == 5 {
        (2.0, vec![0, 2, 4])
    } else {
        (1.0, vec![0, 1, 2])
    };
    let mut outputs: Vec<(f64, Vec<Output>)> = Vec::new();
    for (factor, slots) in [&three, &five] {
        if slots.len() > rec.sensors {
            continue;
        }
        let config = options.config(&rec.info(), slots.len(), *factor)?;
        outputs.push((
            config.sensor_spacing_m,
            run(&config, &frames(rec, &config, slots))?,
        ));
    }
    let delay = filter_group_delay_samples().round() as usize;
    let g = grid(geometry.bridge_length_m);
    let mut out = Curves {
        source: rec.source.clone(),
        speed: SpeedRange::over(rec, start, end),
        curves: Vec::new(),
    };
    for i in indicators {
        let (spacing, firmware) = if i == Indicator::Kurtosis {
            &outputs[1]
        } else {
            &outputs[0]
        };
        let offset = offset_from_first_sensor(*spacing, i);
        let mut s = series_of(
            firmware,
            |k| rec.distance_m[k] - start + offset,
            i,
            Stage::Filtered,
            delay,
        );
        // The same frames and positions; the values of the chosen arithmetic.
        for (v, &k) in s.value.iter_mut().zip(&s.index) {
            *v = firmware[k].filtered_m(i, filter);
        }
        out.curves
            .push((i, resample(rec, &s, i, &g, geometry.bridge_length_m)?));
    }
    Ok(out)
}

/// `s` linearly interpolated onto `grid`; an error unless valid samples cover the whole bridge
/// without a break.
fn resample(
    rec: &Recording,
    s: &PositionSeries,
    indicator: Indicator,
    grid: &[f64],
    length: f64,
) -> Result<Vec<f64>, HarnessError> {
    let span = |s: &PositionSeries| {
        format!(
            "valid from {} to {} m on the bridge",
            s.x.first().copied().unwrap_or(f64::NAN),
            s.x.last().copied().unwrap_or(f64::NAN)
        )
    };
    let before = s.x.iter().rposition(|&x| x <= 0.0);
    let after = s.x.iter().position(|&x| x >= length);
    let (Some(before), Some(after)) = (before, after) else {
        return Err(HarnessError::Usage(format!(
            "{}: the filtered {} does not cover the bridge ({}, needed 0 to {length} m): the \
             recording starts too late for the time shift or ends before the indicator has \
             passed the second support",
            rec.source,
            indicator.name(),
            span(s)
        )));
    };
    if s.index[before] - s.index[0] < FILTER_SETTLE_FRAMES {
        return Err(HarnessError::Usage(format!(
            "{}: the recording is too short before the bridge for the time shift and filter: \
             the filtered {} has {} valid frames before the first support, at least \
             {FILTER_SETTLE_FRAMES} needed (start the recording earlier)",
            rec.source,
            indicator.name(),
            s.index[before] - s.index[0]
        )));
    }
    let mut out = Vec::with_capacity(grid.len());
    let mut j = before;
    for &x in grid {
        while j + 1 < after && s.x[j + 1] <= x {
            j += 1;
        }
        let (x0, x1) = (s.x[j], s.x[j + 1]);
        let (v0, v1) = (s.value[j], s.value[j + 1]);
        out.push(if x1 > x0 {
            v0 + (v1 - v0) * (x - x0) / (x1 - x0)
        } else {
            v1
        });
    }
    Ok(out)
}

/// One indicator of one crossing against the baselines.
#[derive(Clone, Debug, PartialEq)]
pub struct IndicatorVerdict {
    pub indicator: Indicator,
    /// RMS over the bridge of (crossing − baseline mean), m.
    pub rms_m: f64,
    /// The largest baseline score (module docs), m; `None` when the crossing is not judged.
    pub threshold_m: Option<f64>,
    /// `rms_m > threshold_m`; `None` when the crossing is not judged.
    pub damage_detected: Option<bool>,
    /// Where |crossing − baseline mean| peaks, m from the first support, searched where the
    /// indicator's span is on the bridge.
    pub peak_position_m: f64,
    /// Each baseline against the mean of the other baselines: RMS, m.
    pub baseline_rms_m: Vec<f64>,
    /// crossing − baseline mean per grid point, m.
    pub difference_m: Vec<f64>,
    /// Per grid point the largest |baseline − mean of the other baselines|, m (the band of
    /// the figures).
    pub band_m: Vec<f64>,
}

/// One crossing's verdicts.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossingVerdict {
    pub source: String,
    /// Its speed over the bridge.
    pub speed: SpeedRange,
    /// Indices of the baselines it was judged against (those driven like it); all baselines
    /// when it is not judged.
    pub baselines_used: Vec<usize>,
    /// Why the crossing is not judged (fewer than 2 baselines match its speed), if so: then
    /// every `threshold_m` and `damage_detected` is `None` and `rms_m` is against all
    /// baselines.
    pub not_judged: Option<String>,
    pub indicators: Vec<IndicatorVerdict>,
}

impl CrossingVerdict {
    /// The false-alarm rate of its decisions, 1 / (n + 1) for the n baselines used; `None`
    /// when it is not judged.
    pub fn false_alarm_rate(&self) -> Option<f64> {
        self.not_judged
            .is_none()
            .then(|| 1.0 / (self.baselines_used.len() + 1) as f64)
    }
}

/// (sum − skip) / n_others per point: the mean of the curves in `sum` other than `skip`.
fn mean_excluding(sum: &[f64], skip: &[f64], n_others: f64) -> Vec<f64> {
    sum.iter()
        .zip(skip)
        .map(|(s, v)| (s - v) / n_others)
        .collect()
}

fn rms_diff(a: &[f64], b: &[f64]) -> f64 {
    stats::rms(a.iter().zip(b).map(|(x, y)| x - y))
}

/// The verdict on one indicator: `crossing` against `baselines`, each a curve on the grid
/// positions `x` (m from the first support; the last is the second support); `margin_m`:
/// the indicator's half span, kept off the supports for the peak.
pub fn judge(
    indicator: Indicator,
    crossing: &[f64],
    baselines: &[&[f64]],
    x: &[f64],
    margin_m: f64,
) -> IndicatorVerdict {
    let length_m = x.last().copied().unwrap_or(0.0);
    let n = baselines.len();
    let g = crossing.len();
    let mut sum = vec![0.0; g];
    for b in baselines {
        for (s, v) in sum.iter_mut().zip(b.iter()) {
            *s += v;
        }
    }
    let mean: Vec<f64> = sum.iter().map(|s| s / n as f64).collect();
    let difference_m: Vec<f64> = crossing.iter().zip(&mean).map(|(c, m)| c - m).collect();
    let rms_m = stats::rms(difference_m.iter().copied());
    // All n + 1 curves: each baseline against the mean of the others and the crossing.
    let all: Vec<f64> = sum.iter().zip(crossing).map(|(s, c)| s + c).collect();
    let threshold_m = baselines
        .iter()
        .map(|b| rms_diff(b, &mean_excluding(&all, b, n as f64)))
        .fold(0.0, f64::max);
    let mut band_m = vec![0.0f64; g];
    let baseline_rms_m = baselines
        .iter()
        .map(|b| {
            let others = mean_excluding(&sum, b, (n - 1) as f64);
            for ((w, v), o) in band_m.iter_mut().zip(b.iter()).zip(&others) {
                *w = w.max((v - o).abs());
            }
            rms_diff(b, &others)
        })
        .collect();
    let (mut peak, mut peak_position_m) = (-1.0f64, f64::NAN);
    for (x, d) in x.iter().zip(&difference_m) {
        if d.abs() > peak && (margin_m..=length_m - margin_m).contains(x) {
            peak = d.abs();
            peak_position_m = *x;
        }
    }
    IndicatorVerdict {
        indicator,
        rms_m,
        threshold_m: Some(threshold_m),
        damage_detected: Some(rms_m > threshold_m),
        peak_position_m,
        baseline_rms_m,
        difference_m,
        band_m,
    }
}

/// Checks the number of files of `tsd compare`: at least 2 baselines and 1 crossing.
pub fn check_counts(baselines: usize, crossings: usize) -> Result<(), HarnessError> {
    if baselines < 2 {
        return Err(HarnessError::Usage(format!(
            "--baseline: {baselines} file(s) given, at least 2 needed (with n baselines the \
             false-alarm rate is 1/(n+1))"
        )));
    }
    if crossings == 0 {
        return Err(HarnessError::Usage(
            "--crossing: no file given, at least 1 needed".into(),
        ));
    }
    Ok(())
}

/// Checks a speed tolerance: finite and ≥ 0, m/s.
pub fn check_speed_tolerance(tolerance_m_s: f64) -> Result<(), HarnessError> {
    if tolerance_m_s.is_finite() && tolerance_m_s >= 0.0 {
        Ok(())
    } else {
        Err(HarnessError::Usage(format!(
            "--speed-tolerance {}: must be a finite speed >= 0, m/s",
            readable(tolerance_m_s)
        )))
    }
}

/// Every crossing against the baselines driven like it (speed ranges within
/// `speed_tolerance_m_s`, module docs), each indicator both have.
pub fn compare(
    baselines: &[Curves],
    crossings: &[Curves],
    spacing_m: f64,
    geometry: &Geometry,
    speed_tolerance_m_s: f64,
) -> Result<Vec<CrossingVerdict>, HarnessError> {
    check_counts(baselines.len(), crossings.len())?;
    check_speed_tolerance(speed_tolerance_m_s)?;
    let indicators: Vec<Indicator> = baselines[0].curves.iter().map(|c| c.0).collect();
    for c in baselines.iter().chain(crossings) {
        let these: Vec<Indicator> = c.curves.iter().map(|c| c.0).collect();
        if these != indicators {
            return Err(HarnessError::Usage(format!(
                "{}: has the indicators {:?}, {} has {:?}: every recording needs the same \
                 sensor count and the same (pitch) columns",
                c.source,
                these.iter().map(|i| i.name()).collect::<Vec<_>>(),
                baselines[0].source,
                indicators.iter().map(|i| i.name()).collect::<Vec<_>>()
            )));
        }
    }
    let sensors = if indicators.contains(&Indicator::Kurtosis) {
        5
    } else {
        3
    };
    let x = grid(geometry.bridge_length_m);
    Ok(crossings
        .iter()
        .map(|c| {
            let matched: Vec<usize> = (0..baselines.len())
                .filter(|&j| baselines[j].speed.matches(&c.speed, speed_tolerance_m_s))
                .collect();
            let not_judged = (matched.len() < 2).then(|| {
                let (lo, hi) = baselines
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), b| {
                        (lo.min(b.speed.min_m_s), hi.max(b.speed.max_m_s))
                    });
                format!(
                    "{}: not judged: its speed over the bridge is {}; {} of the baselines \
                     (speeds {lo:.2}-{hi:.2} m/s) match it within --speed-tolerance \
                     {} m/s, at least 2 needed (record baselines driven like it: the \
                     bridge's response depends on the speed)",
                    c.source,
                    c.speed,
                    matched.len(),
                    readable(speed_tolerance_m_s)
                )
            });
            let used: Vec<usize> = if not_judged.is_some() {
                (0..baselines.len()).collect()
            } else {
                matched
            };
            CrossingVerdict {
                source: c.source.clone(),
                speed: c.speed,
                indicators: indicators
                    .iter()
                    .enumerate()
                    .map(|(k, &i)| {
                        let b: Vec<&[f64]> = used
                            .iter()
                            .map(|&j| &baselines[j].curves[k].1[..])
                            .collect();
                        // The curvatures of a 5-sensor TSD come from sensors 1, 3, 5.
                        let spacing = if sensors == 5 && i != Indicator::Kurtosis {
                            2.0 * spacing_m
                        } else {
                            spacing_m
                        };
                        let mut v = judge(i, &c.curves[k].1, &b, &x, half_span(spacing, i));
                        if not_judged.is_some() {
                            v.threshold_m = None;
                            v.damage_detected = None;
                        }
                        v
                    })
                    .collect(),
                baselines_used: used,
                not_judged,
            }
        })
        .collect())
}

fn json_string(s: &str) -> String {
    let mut o = String::from("\"");
    for ch in s.chars() {
        match ch {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

fn json_number(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:?}"),
        _ => "null".into(),
    }
}

/// `compare.json`: `{"crossings": [{"file", "speed_m_s": {"min", "max"}, "baselines_used",
/// "false_alarm_rate", "not_judged", "indicators": [{"name", "rms_m", "threshold_m",
/// "damage_detected", "peak_position_m", "baseline_rms_m"}]}], "baselines",
/// "speed_tolerance_m_s"}`; a crossing not judged has `null` thresholds, decisions and
/// false-alarm rate and its reason in `not_judged` (else `null`).
pub fn json(
    verdicts: &[CrossingVerdict],
    baselines: &[Curves],
    speed_tolerance_m_s: f64,
) -> String {
    let mut s = String::from("{\n  \"crossings\": [");
    for (ci, c) in verdicts.iter().enumerate() {
        s.push_str(if ci == 0 { "\n" } else { ",\n" });
        let used: Vec<String> = c
            .baselines_used
            .iter()
            .map(|&j| json_string(&baselines[j].source))
            .collect();
        s.push_str(&format!(
            "    {{\"file\": {}, \"speed_m_s\": {{\"min\": {}, \"max\": {}}}, \
             \"baselines_used\": [{}], \"false_alarm_rate\": {}, \"not_judged\": {}, \
             \"indicators\": [",
            json_string(&c.source),
            json_number(Some(c.speed.min_m_s)),
            json_number(Some(c.speed.max_m_s)),
            used.join(", "),
            json_number(c.false_alarm_rate()),
            c.not_judged
                .as_deref()
                .map_or_else(|| "null".into(), json_string)
        ));
        for (ii, v) in c.indicators.iter().enumerate() {
            s.push_str(if ii == 0 { "\n" } else { ",\n" });
            let spread: Vec<String> = v.baseline_rms_m.iter().map(|r| format!("{r:?}")).collect();
            s.push_str(&format!(
                "      {{\"name\": \"{}\", \"rms_m\": {:?}, \"threshold_m\": {}, \
                 \"damage_detected\": {}, \"peak_position_m\": {:?}, \"baseline_rms_m\": [{}]}}",
                v.indicator.name(),
                v.rms_m,
                json_number(v.threshold_m),
                v.damage_detected
                    .map_or_else(|| "null".into(), |d| d.to_string()),
                v.peak_position_m,
                spread.join(", ")
            ));
        }
        s.push_str("\n    ]}");
    }
    let files: Vec<String> = baselines.iter().map(|b| json_string(&b.source)).collect();
    s.push_str(&format!(
        "\n  ],\n  \"baselines\": [{}],\n  \"speed_tolerance_m_s\": {:?}\n}}\n",
        files.join(", "),
        speed_tolerance_m_s
    ));
    s
}

/// `compare.md`: the verdicts as a table and the method.
pub fn markdown(
    verdicts: &[CrossingVerdict],
    baselines: &[Curves],
    geometry: &Geometry,
    speed_tolerance_m_s: f64,
) -> String {
    let n = baselines.len();
    let mut s = format!(
        "# Crossings against {n} baseline crossings\n\n\
         Bridge: sensor 1 over the first support at distance_m = {} m, length {} m. \
         Baselines (speed over the bridge): {}.\n\n\
         | crossing | speed, m/s | baselines used | indicator | RMS, um | threshold, um | \
         damage detected | peak at, m | baseline spread (max), um |\n\
         |---|---|---|---|---|---|---|---|---|\n",
        geometry.bridge_start_m,
        geometry.bridge_length_m,
        baselines
            .iter()
            .map(|b| format!("{} ({})", b.source, b.speed))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let um = |v: Option<f64>| v.map_or_else(|| "–".into(), |v| format!("{:.4}", v * 1e6));
    for c in verdicts {
        for v in &c.indicators {
            s.push_str(&format!(
                "| {} | {:.2}-{:.2} | {} | {} | {:.4} | {} | {} | {:.2} | {:.4} |\n",
                c.source,
                c.speed.min_m_s,
                c.speed.max_m_s,
                if c.not_judged.is_some() {
                    "none match".into()
                } else {
                    c.baselines_used.len().to_string()
                },
                v.indicator.name(),
                v.rms_m * 1e6,
                um(v.threshold_m),
                match v.damage_detected {
                    Some(true) => "yes",
                    Some(false) => "no",
                    None => "not judged (speed)",
                },
                v.peak_position_m,
                v.baseline_rms_m.iter().copied().fold(0.0, f64::max) * 1e6
            ));
        }
    }
    for c in verdicts {
        if let Some(why) = &c.not_judged {
            s.push_str(&format!("\n{why}.\n"));
        }
    }
    s.push_str(&format!(
        "\nMethod: each recording goes through firmware-core's Processor (a 5-sensor TSD gives \
         the kurtosis, and the curvatures from its sensors 1, 3 and 5); the filtered \
         indicator is placed on the bridge where its input was measured (group delay \
         removed) and linearly interpolated onto a {GRID_STEP_M} m grid from support to \
         support. A crossing is judged against the n baselines driven like it: those whose \
         lowest and highest speed while sensor 1 is over the bridge are each within \
         {speed_tolerance_m_s} m/s of the crossing's (the bridge's response depends on the \
         speed); with fewer than 2 it is not judged. RMS is the RMS of (crossing − mean of \
         the n baselines). Every one of the n + 1 curves (the baselines and the crossing) is \
         scored as the RMS of itself minus the mean of the other n; the threshold is the \
         largest baseline score, and damage is detected when the crossing's RMS exceeds it. \
         For a healthy crossing exchangeable with the baselines the false-alarm rate is \
         exactly 1/(n+1) ({:.4} with all {n} baselines). The peak is where |crossing − \
         baseline mean| is largest, m from the first support. The baseline spread is each \
         baseline used against the mean of the other n − 1.\n",
        1.0 / (n + 1) as f64,
    ));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (SplitMix64) and standard normals (Box-Muller).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn normal(&mut self) -> f64 {
            let (u, v) = (self.next().max(1e-300), self.next());
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        }
    }

    /// A healthy curve: a shared shape, a smooth random component and white noise.
    fn curve(rng: &mut Rng, g: usize) -> Vec<f64> {
        let (a, b) = (rng.normal(), rng.normal());
        (0..g)
            .map(|j| {
                let x = j as f64 / g as f64;
                (std::f64::consts::PI * x).sin()
                    + 0.3 * (a * (5.0 * x).sin() + b * x)
                    + rng.normal()
            })
            .collect()
    }

    #[test]
    fn false_alarm_rate_is_one_over_n_plus_one() {
        // 4000 trials per n: flagged ~ Binomial(4000, 1/(n+1)); accept within 4 sd.
        for n in [2usize, 4, 9] {
            let mut rng = Rng(n as u64);
            let trials = 4000;
            let mut flagged = 0;
            for _ in 0..trials {
                let base: Vec<Vec<f64>> = (0..n).map(|_| curve(&mut rng, 201)).collect();
                let refs: Vec<&[f64]> = base.iter().map(|b| &b[..]).collect();
                let new = curve(&mut rng, 201);
                let x = grid(2.0);
                flagged += (judge(Indicator::Kurtosis, &new, &refs, &x, 0.1).damage_detected
                    == Some(true)) as usize;
            }
            let p = 1.0 / (n + 1) as f64;
            let (mean, sd) = (trials as f64 * p, (trials as f64 * p * (1.0 - p)).sqrt());
            assert!(
                (flagged as f64 - mean).abs() < 4.0 * sd,
                "n = {n}: {flagged} of {trials}, expected {mean:.0} ± {:.0}",
                4.0 * sd
            );
        }
    }

    #[test]
    fn verdict_numbers_by_hand() {
        // Baselines 0 and 2 (constant curves), crossing 4 on a 3-point grid 0, 1, 2 m.
        let (b0, b1, c) = (vec![0.0; 3], vec![2.0; 3], vec![4.0, 4.0, 7.0]);
        let v = judge(Indicator::Kurtosis, &c, &[&b0, &b1], &[0.0, 1.0, 2.0], 0.5);
        // c − mean(b) = 3, 3, 6: RMS sqrt(18); the peak is searched in [0.5, 1.5] → 1 m.
        assert!((v.rms_m - 18f64.sqrt()).abs() < 1e-12);
        assert_eq!(v.peak_position_m, 1.0);
        // Baseline scores against the mean of the other two curves (the other baseline and
        // the crossing): b0 − (3, 3, 4.5) and b1 − (2, 2, 3.5).
        let s0 = ((9.0 + 9.0 + 20.25) / 3.0f64).sqrt();
        let s1 = ((0.0 + 0.0 + 2.25) / 3.0f64).sqrt();
        assert!((v.threshold_m.unwrap() - s0.max(s1)).abs() < 1e-12);
        assert_eq!(v.damage_detected, Some(true));
        // Each baseline against the other: RMS 2.
        assert_eq!(v.baseline_rms_m, [2.0, 2.0]);
        assert_eq!(v.band_m, [2.0; 3]);
    }
}
