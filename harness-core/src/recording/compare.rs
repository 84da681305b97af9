//! Crossings judged against healthy baseline crossings, bridge by bridge along a route.
//!
//! Each recording has been through one streaming pass ([`super::capture`]). Per bridge:
//! 1. **Alignment** ([`super::align`]): every recording's odometer is mapped onto the
//!    reference's (the first baseline, or a reference file) by the road before the bridge and
//!    from its deck on. One that does not correlate with the reference is aligned through a
//!    baseline it correlates with ([`MAX_LINKS`]); one that correlates with neither is not
//!    judged.
//! 2. **Placement**: the filtered indicator of frame k is placed where its input was measured:
//!    sensor 1's position at frame k − round(group delay), on the reference's odometer, minus
//!    the bridge start, plus the indicator's offset from sensor 1; then it is interpolated
//!    onto one grid of [`GRID_STEP_M`] from the first support to the second.
//! 3. **Speed**: each recording's mean speed over the bridge and its profile (the speed over
//!    each fifth of the bridge minus the mean, [`Speed`]).
//! 4. **Decision** ([`super::baselines`]): a crossing is judged against the baselines whose
//!    profile matches its own within [`PROFILE_TOLERANCE_M_S`]; the healthy expectation at its
//!    speed is their mean or their line against speed, and the leave-one-out scores of the
//!    n + 1 curves give per indicator and for the crossing's one verdict a false-alarm rate of
//!    1 / (n + 1) (at one speed) or 1 / (n − 1) (over a range of speeds, whose ends do not
//!    compete). A crossing outside the baselines' speeds is not judged (no extrapolation;
//!    at one speed [`SPEED_MARGIN_M_S`] is allowed), nor one with too few baselines.

use super::align::{self, AlignError, Alignment, Window, WINDOW_GAP_M, WINDOW_M};
use super::baselines::{self, combined, IndicatorVerdict, Model, LINEAR_MIN_BASELINES};
use super::capture::{Capture, Kept};
use super::route::Bridge;
use crate::error::HarnessError;
use crate::processing::filter_group_delay_samples;
use firmware_core::Indicator;
use fmu::model::readable;
use rayon::prelude::*;

/// Step of the common position grid, m.
pub const GRID_STEP_M: f64 = 0.01;

/// Frames of valid filtered output a recording needs before the bridge (0.2 s at 1 kHz, more
/// than four group delays of the 9th-order 20 Hz Butterworth): the filter starts from rest
/// when the time shift is first filled and its start-up transient must be over.
pub const FILTER_SETTLE_FRAMES: usize = 200;

/// How far short of a support the valid filtered samples may end, m: the grid's points beyond
/// the last sample take its value (a recording ends as the indicator passes the second
/// support, and an alignment moves it by millimetres).
pub const COVER_SLACK_M: f64 = 0.05;

/// How far a crossing's mean speed may lie outside its baselines' range, m/s.
pub const SPEED_MARGIN_M_S: f64 = 0.05;

/// Largest difference between a crossing's speed profile and a baseline's at any fifth of the
/// bridge for the baseline to be used, m/s (a braking crossing does not match constant-speed
/// baselines).
pub const PROFILE_TOLERANCE_M_S: f64 = 0.5;

/// Parts of the bridge the speed profile is measured over.
pub const PROFILE_PARTS: usize = 5;

/// The grid positions, m from the first support.
pub fn grid(length_m: f64) -> Vec<f64> {
    let per_m = (1.0 / GRID_STEP_M).round();
    let n = (length_m * per_m).round() as usize;
    (0..=n).map(|j| (j as f64 / per_m).min(length_m)).collect()
}

/// A recording's speed while sensor 1 is over the bridge (on the reference's odometer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Speed {
    /// The bridge's length over the time sensor 1 takes to cross it, m/s.
    pub mean_m_s: f64,
    /// The lowest and highest speed over a fifth of the bridge, m/s.
    pub min_m_s: f64,
    pub max_m_s: f64,
    /// The speed over each fifth of the bridge minus `mean_m_s`, m/s.
    pub profile_m_s: [f64; PROFILE_PARTS],
}

impl Speed {
    /// The largest difference of the two profiles over the fifths, m/s.
    pub fn profile_difference(&self, other: &Speed) -> f64 {
        self.profile_m_s
            .iter()
            .zip(&other.profile_m_s)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }
}

impl std::fmt::Display for Speed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.2} m/s ({:.2}-{:.2})",
            self.mean_m_s, self.min_m_s, self.max_m_s
        )
    }
}

/// One recording on one bridge: aligned, placed and timed.
#[derive(Clone, Debug)]
pub struct Placed {
    pub alignment: Alignment,
    pub speed: Speed,
    /// The indicators, in [`Indicator::ALL`] order, each with its value per grid point, m.
    pub curves: Vec<(Indicator, Vec<f64>)>,
}

impl Placed {
    /// Whether `other` is the same recording placed the same way (a file given both as a
    /// baseline and as a crossing).
    fn same_recording_as(&self, other: &Placed) -> bool {
        self.alignment == other.alignment && self.curves == other.curves
    }
}

/// A recording's alignment on one bridge as the outputs give it.
#[derive(Clone, Debug, PartialEq)]
pub struct AlignmentReport {
    /// The recording's own `distance_m` at which sensor 1 is over the first support, m.
    pub bridge_start_m: f64,
    /// Its odometer's metres per reference metre.
    pub odometer_scale: f64,
    /// The correlation of its road with the reference's (through `via`: the smaller of the
    /// two links').
    pub correlation: f64,
    /// The baseline it was aligned through, when it does not correlate with the reference
    /// itself ([`MAX_LINKS`]).
    pub via: Option<String>,
}

impl AlignmentReport {
    fn of(a: &Alignment, bridge: &Bridge) -> AlignmentReport {
        AlignmentReport {
            bridge_start_m: a.recording_m(bridge.start_m),
            odometer_scale: a.odometer_scale,
            correlation: a.correlation,
            via: None,
        }
    }
}

/// A recording on one bridge: its alignment and speed, or why it has none.
#[derive(Clone, Debug, PartialEq)]
pub struct OnBridge {
    pub source: String,
    pub alignment: Option<AlignmentReport>,
    pub speed: Option<Speed>,
    /// Why it could not be aligned, if so.
    pub not_aligned: Option<String>,
}

/// The crossing's one verdict ([`baselines::combined`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verdict {
    pub damage_detected: bool,
    /// 1 / (n + 1) for the n baselines used.
    pub false_alarm_rate: f64,
    /// The crossing's combined score and the largest baseline's.
    pub score: f64,
    pub threshold: f64,
}

/// One crossing on one bridge.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossingVerdict {
    pub on_bridge: OnBridge,
    /// The expectation's model (`None` when not judged).
    pub model: Option<Model>,
    /// Indices of the baselines it was judged against.
    pub baselines_used: Vec<usize>,
    /// Why it is not judged, if so: then `verdict` is `None`, and so is every threshold and
    /// decision; the indicators' numbers are against all aligned baselines where there are
    /// two or more.
    pub not_judged: Option<String>,
    /// Remarks (a crossing that is also a baseline).
    pub notes: Vec<String>,
    pub verdict: Option<Verdict>,
    pub indicators: Vec<IndicatorVerdict>,
}

impl CrossingVerdict {
    /// The false-alarm rate of its decisions: one over the curves that compete, 1 / (n + 1)
    /// for the n baselines used under [`Model::Mean`], 1 / (n − 1) under [`Model::Linear`];
    /// `None` when it is not judged.
    pub fn false_alarm_rate(&self) -> Option<f64> {
        let competing = &self.indicators.first()?.competing;
        self.not_judged
            .is_none()
            .then(|| 1.0 / competing.iter().filter(|&&c| c).count() as f64)
    }
}

/// One bridge of the route.
#[derive(Clone, Debug, PartialEq)]
pub struct BridgeVerdict {
    pub bridge: Bridge,
    /// The reference recording.
    pub reference: String,
    pub baselines: Vec<OnBridge>,
    pub crossings: Vec<CrossingVerdict>,
}

/// Checks the number of files of `tsd compare`: at least 2 baselines and 1 crossing.
pub fn check_counts(baselines: usize, crossings: usize) -> Result<(), HarnessError> {
    if baselines < 2 {
        return Err(HarnessError::field(
            "baseline",
            format!(
                ": {baselines} file(s) given, at least 2 needed (with n baselines the \
                 false-alarm rate is 1/(n+1))"
            ),
        ));
    }
    if crossings == 0 {
        return Err(HarnessError::field(
            "crossing",
            ": no file given, at least 1 needed",
        ));
    }
    Ok(())
}

/// The road windows of a bridge whose first support is at `start_m` on `road`'s odometer:
/// before it, and from its deck on past it. The second window starts on the deck (its road is
/// the road; the deck's deflection is a span-long shape far outside the band) and runs past
/// the bridge as far as the file goes.
fn window_set(road: &align::Road, start_m: f64) -> Vec<Window> {
    let before = Window::of(
        road,
        start_m - WINDOW_GAP_M - WINDOW_M,
        start_m - WINDOW_GAP_M,
    );
    let after = Window::of(
        road,
        start_m + WINDOW_GAP_M,
        start_m + WINDOW_GAP_M + WINDOW_M,
    );
    before.into_iter().chain(after).collect()
}

/// The road windows of `bridge` in the reference.
fn windows(reference: &Capture, k: usize, bridge: &Bridge) -> Result<Vec<Window>, HarnessError> {
    let w = window_set(&reference.bridges[k].road, bridge.start_m);
    if w.is_empty() {
        return Err(HarnessError::Usage(format!(
            "{}: bridge {:?}: the reference holds less than {} m of road before and after it \
             (distance_m {} to {} m, the bridge {} to {} m): nothing to align the other \
             recordings by",
            reference.info.source,
            bridge.name,
            align::MIN_WINDOW_M,
            readable(reference.distance_range_m.0),
            readable(reference.distance_range_m.1),
            readable(bridge.start_m),
            readable(bridge.end_m())
        )));
    }
    Ok(w)
}

/// Baselines a recording that does not correlate with the reference is tried against, at
/// most (each through its own road windows, the alignments composed).
pub const MAX_LINKS: usize = 8;

/// `capture` aligned through one of `links` (aligned baselines, best correlated first): its
/// road against the link's, composed with the link's alignment; the correlation is the
/// smaller of the two. A run on a wheel path far from the reference's is often close to
/// another baseline's.
fn chained(
    capture: &Capture,
    k: usize,
    bridge: &Bridge,
    links: &[(&Capture, Alignment)],
) -> Option<(Alignment, String)> {
    for (b, ab) in links.iter().take(MAX_LINKS) {
        if std::ptr::eq(*b, capture) {
            continue;
        }
        let w = window_set(&b.bridges[k].road, ab.recording_m(bridge.start_m));
        if w.is_empty() {
            continue;
        }
        if let Ok(a) = align::align(&w, &capture.bridges[k].road) {
            let composed = Alignment {
                offset_m: a.offset_m + a.odometer_scale * ab.offset_m,
                odometer_scale: a.odometer_scale * ab.odometer_scale,
                correlation: a.correlation.min(ab.correlation),
            };
            return Some((composed, b.info.source.clone()));
        }
    }
    None
}

/// `capture`'s alignment on bridge `k`, or the reason it is not aligned. A recording that does
/// not hold the road around the bridge is an error.
fn alignment_of(
    capture: &Capture,
    k: usize,
    bridge: &Bridge,
    windows: &[Window],
) -> Result<Result<Alignment, String>, HarnessError> {
    match align::align(windows, &capture.bridges[k].road) {
        Ok(a) => Ok(Ok(a)),
        Err(AlignError::Uncorrelated(c)) => Ok(Err(format!(
            "not aligned: its road correlates with the reference's at {c:.2}, below the floor \
             {}: another lane or road, a reversed run, or another bridge",
            align::CORRELATION_FLOOR
        ))),
        Err(AlignError::OffPath(c)) => Ok(Err(format!(
            "not aligned: the same road, but its wheel path is too far from the reference's \
             and every aligned baseline's to place it to a centimetre (short wavelengths \
             correlate at {c:.2}, below {})",
            align::FINE_FLOOR
        ))),
        Err(AlignError::NotCovered) => Err(HarnessError::Usage(format!(
            "{}: bridge {:?} (at {} to {} m on the reference's odometer, searched within ±{:.1} \
             m with {} m of road each side) is outside the recording: its distance_m runs \
             from {} to {} m",
            capture.info.source,
            bridge.name,
            readable(bridge.start_m),
            readable(bridge.end_m()),
            align::search_m(bridge.end_m()),
            WINDOW_M,
            readable(capture.distance_range_m.0),
            readable(capture.distance_range_m.1)
        ))),
    }
}

/// The time at which the kept samples' aligned position passes `x_m`, s (linear).
fn time_at(kept: &[Kept], a: &Alignment, x_m: f64) -> Option<f64> {
    let d = a.recording_m(x_m);
    let j = kept.partition_point(|s| s.distance_m < d);
    if j == 0 || j >= kept.len() {
        return None;
    }
    let (s0, s1) = (&kept[j - 1], &kept[j]);
    let f = (d - s0.distance_m) / (s1.distance_m - s0.distance_m);
    Some(s0.time_s + f * (s1.time_s - s0.time_s))
}

/// `capture` on bridge `k` under `alignment`: its curves on the grid and its speed; the
/// firmware counts its distance times `counts_scale` (the correction to true metres).
fn place(
    capture: &Capture,
    k: usize,
    bridge: &Bridge,
    alignment: Alignment,
    counts_scale: f64,
) -> Result<Placed, HarnessError> {
    let kept: &[Kept] = &capture.processed(k, counts_scale)?;
    let source = &capture.info.source;
    let part = bridge.length_m / PROFILE_PARTS as f64;
    let times: Option<Vec<f64>> = (0..=PROFILE_PARTS)
        .map(|p| time_at(kept, &alignment, bridge.start_m + p as f64 * part))
        .collect();
    let Some(times) = times else {
        return Err(HarnessError::Usage(format!(
            "{source}: bridge {:?} is outside the recording: sensor 1 does not cross it (its \
             distance_m runs from {} to {} m)",
            bridge.name,
            readable(capture.distance_range_m.0),
            readable(capture.distance_range_m.1)
        )));
    };
    let mean_m_s = bridge.length_m / (times[PROFILE_PARTS] - times[0]);
    let mut profile_m_s = [0.0; PROFILE_PARTS];
    let (mut min_m_s, mut max_m_s) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in 0..PROFILE_PARTS {
        let v = part / (times[p + 1] - times[p]);
        min_m_s = min_m_s.min(v);
        max_m_s = max_m_s.max(v);
        profile_m_s[p] = v - mean_m_s;
    }
    let delay = filter_group_delay_samples().round() as u32;
    let g = grid(bridge.length_m);
    let mut curves = Vec::new();
    for &i in &capture.indicators {
        let offset = i.offset_spacings() * capture.spacing_m[i as usize];
        let (mut x, mut v, mut run) = (Vec::new(), Vec::new(), Vec::new());
        for (j, s) in kept.iter().enumerate() {
            let r = s.valid_run[i as usize];
            if r == 0 || s.seq < delay {
                continue;
            }
            // Sensor 1's position at frame seq − delay (interpolated over a gap).
            let target = s.seq - delay;
            let at = kept[..=j].partition_point(|q| q.seq < target);
            if at >= kept.len() || (at == 0 && kept[0].seq != target) {
                continue;
            }
            let q1 = &kept[at];
            let d = if q1.seq == target {
                q1.distance_m
            } else {
                let q0 = &kept[at - 1];
                let f = (target - q0.seq) as f64 / (q1.seq - q0.seq) as f64;
                q0.distance_m + f * (q1.distance_m - q0.distance_m)
            };
            x.push(alignment.reference_m(d) - bridge.start_m + offset);
            v.push(s.filtered_m[i as usize]);
            run.push(r);
        }
        curves.push((i, resample(source, bridge, &x, &v, &run, i, &g)?));
    }
    Ok(Placed {
        alignment,
        speed: Speed {
            mean_m_s,
            min_m_s,
            max_m_s,
            profile_m_s,
        },
        curves,
    })
}

/// The series `x`, `v` (valid frames in a row `run`) linearly interpolated onto `grid`; an
/// error unless valid samples cover the whole bridge after the filter has settled.
fn resample(
    source: &str,
    bridge: &Bridge,
    x: &[f64],
    v: &[f64],
    run: &[u32],
    indicator: Indicator,
    grid: &[f64],
) -> Result<Vec<f64>, HarnessError> {
    let length = bridge.length_m;
    let before = x.iter().rposition(|&x| x <= COVER_SLACK_M);
    let after = x.iter().position(|&x| x >= length - COVER_SLACK_M);
    let (Some(before), Some(after)) = (before, after) else {
        return Err(HarnessError::Usage(format!(
            "{source}: bridge {:?}: the filtered {} does not cover the bridge (valid from {} to \
             {} m on it, needed 0 to {} m): the recording starts too late for the time shift \
             or ends before the indicator has passed the second support",
            bridge.name,
            indicator.name(),
            x.first().map_or("–".into(), |v| format!("{v:.2}")),
            x.last().map_or("–".into(), |v| format!("{v:.2}")),
            readable(length)
        )));
    };
    if after <= before {
        return Err(HarnessError::Usage(format!(
            "{source}: bridge {:?}: the filtered {} has no valid sample on the bridge",
            bridge.name,
            indicator.name()
        )));
    }
    let delay = filter_group_delay_samples().round() as u32;
    let settled = run[before].saturating_sub(delay) as usize;
    if settled < FILTER_SETTLE_FRAMES {
        return Err(HarnessError::Usage(format!(
            "{source}: bridge {:?}: the recording is too short before the bridge for the time \
             shift and filter: the filtered {} has {settled} valid frames before the first \
             support, at least {FILTER_SETTLE_FRAMES} needed (start the recording earlier)",
            bridge.name,
            indicator.name(),
        )));
    }
    if run[after] as usize <= after - before {
        return Err(HarnessError::Usage(format!(
            "{source}: bridge {:?}: the filtered {} is invalid for frames on the bridge (a \
             dropout longer than the firmware bridges)",
            bridge.name,
            indicator.name()
        )));
    }
    // Linear between the samples; beyond the first or last (at most COVER_SLACK_M) their value.
    let mut out = Vec::with_capacity(grid.len());
    let mut j = before;
    for &g in grid {
        while j + 1 < after && x[j + 1] <= g {
            j += 1;
        }
        let (x0, x1) = (x[j], x[j + 1]);
        let (v0, v1) = (v[j], v[j + 1]);
        out.push(if g <= x0 {
            v0
        } else if g >= x1 {
            v1
        } else {
            v0 + (v1 - v0) * (g - x0) / (x1 - x0)
        });
    }
    Ok(out)
}

/// Every crossing on every bridge against the baselines. `reference`: the recording whose
/// odometer the bridges are given in (`None`: the first baseline).
pub fn compare(
    reference: Option<&Capture>,
    baselines: &[Capture],
    crossings: &[Capture],
    bridges: &[Bridge],
) -> Result<Vec<BridgeVerdict>, HarnessError> {
    check_counts(baselines.len(), crossings.len())?;
    let indicators = &baselines[0].indicators;
    for c in baselines.iter().chain(crossings).chain(reference) {
        if &c.indicators != indicators {
            let names = |v: &[Indicator]| v.iter().map(|i| i.name()).collect::<Vec<_>>();
            return Err(HarnessError::Usage(format!(
                "{}: has the indicators {:?}, {} has {:?}: every recording needs the same \
                 sensor count and the same (pitch) columns",
                c.info.source,
                names(&c.indicators),
                baselines[0].info.source,
                names(indicators)
            )));
        }
    }
    let reference_capture = reference.unwrap_or(&baselines[0]);
    bridges
        .iter()
        .enumerate()
        .map(|(k, bridge)| {
            let w = windows(reference_capture, k, bridge)?;
            let reference_scale = reference_capture.own_scale(k);
            let is_reference = |c: &Capture| std::ptr::eq(c, reference_capture);
            let direct = |c: &Capture| -> Result<Result<Alignment, String>, HarnessError> {
                if is_reference(c) {
                    Ok(Ok(Alignment::IDENTITY))
                } else {
                    alignment_of(c, k, bridge, &w)
                }
            };
            let first: Vec<Result<Alignment, String>> =
                baselines.par_iter().map(direct).collect::<Result<_, _>>()?;
            let mut links: Vec<(&Capture, Alignment)> = baselines
                .iter()
                .zip(&first)
                .filter(|(c, a)| a.is_ok() && !is_reference(c))
                .map(|(c, a)| (c, *a.as_ref().unwrap()))
                .collect();
            links.sort_by(|a, b| b.1.correlation.total_cmp(&a.1.correlation));
            let on = |c: &Capture,
                      a: Result<Alignment, String>|
             -> Result<(OnBridge, Option<Placed>), HarnessError> {
                let (a, via) = match a {
                    Ok(a) => (Ok(a), None),
                    Err(why) => match chained(c, k, bridge, &links) {
                        Some((a, via)) => (Ok(a), Some(via)),
                        None => (Err(why), None),
                    },
                };
                match a {
                    Ok(a) => {
                        // The scales from the sensors themselves, where both have them: far
                        // more precise than the road's between two wheel paths.
                        let own = c.own_scale(k);
                        let a = match (own, reference_scale) {
                            (Some(s), Some(s0)) => {
                                let start = a.recording_m(bridge.start_m);
                                Alignment {
                                    offset_m: start - s / s0 * bridge.start_m,
                                    odometer_scale: s / s0,
                                    ..a
                                }
                            }
                            _ => a,
                        };
                        let own = own.unwrap_or(a.odometer_scale);
                        let counts_scale = if (own - 1.0).abs() > align::SELF_SCALE_SIGNIFICANT {
                            1.0 / own
                        } else {
                            1.0
                        };
                        let p = place(c, k, bridge, a, counts_scale)?;
                        let mut report = AlignmentReport::of(&a, bridge);
                        report.via = via;
                        Ok((
                            OnBridge {
                                source: c.info.source.clone(),
                                alignment: Some(report),
                                speed: Some(p.speed),
                                not_aligned: None,
                            },
                            Some(p),
                        ))
                    }
                    Err(why) => Ok((
                        OnBridge {
                            source: c.info.source.clone(),
                            alignment: None,
                            speed: None,
                            not_aligned: Some(why),
                        },
                        None,
                    )),
                }
            };
            let base: Vec<(OnBridge, Option<Placed>)> = baselines
                .par_iter()
                .zip(first)
                .map(|(c, a)| on(c, a))
                .collect::<Result<_, _>>()?;
            if links.is_empty() && baselines.len() > usize::from(reference.is_none()) {
                let why = base
                    .iter()
                    .filter_map(|b| {
                        b.0.not_aligned
                            .as_ref()
                            .map(|w| format!("{}: {w}", b.0.source))
                    })
                    .next()
                    .unwrap_or_default();
                return Err(HarnessError::Usage(format!(
                    "bridge {:?}: the reference {} cannot be aligned with any baseline ({why})",
                    bridge.name, reference_capture.info.source
                )));
            }
            let crossing_verdicts = crossings
                .par_iter()
                .map(|c| {
                    let (ob, placed) = on(c, direct(c)?)?;
                    Ok(judge_crossing(
                        ob,
                        placed.as_ref(),
                        &base,
                        bridge,
                        reference_capture,
                    ))
                })
                .collect::<Result<Vec<_>, HarnessError>>()?;
            Ok(BridgeVerdict {
                bridge: bridge.clone(),
                reference: reference_capture.info.source.clone(),
                baselines: base.into_iter().map(|b| b.0).collect(),
                crossings: crossing_verdicts,
            })
        })
        .collect()
}

/// One crossing (placed, unless not aligned) against the placed baselines.
fn judge_crossing(
    on_bridge: OnBridge,
    placed: Option<&Placed>,
    base: &[(OnBridge, Option<Placed>)],
    bridge: &Bridge,
    reference: &Capture,
) -> CrossingVerdict {
    let mut v = CrossingVerdict {
        on_bridge,
        model: None,
        baselines_used: Vec::new(),
        not_judged: None,
        notes: Vec::new(),
        verdict: None,
        indicators: Vec::new(),
    };
    let Some(c) = placed else {
        v.not_judged = v.on_bridge.not_aligned.clone();
        return v;
    };
    let source = v.on_bridge.source.clone();
    let mut candidates: Vec<usize> = Vec::new();
    for (j, (b, p)) in base.iter().enumerate() {
        if p.is_none() {
            continue;
        }
        if b.source == source && p.as_ref().is_some_and(|p| p.same_recording_as(c)) {
            v.notes.push(format!(
                "{source} is also a baseline: it is judged against the other baselines"
            ));
            continue;
        }
        candidates.push(j);
    }
    let placed_b = |j: usize| base[j].1.as_ref().expect("aligned baseline");
    let matched: Vec<usize> = candidates
        .iter()
        .copied()
        .filter(|&j| placed_b(j).speed.profile_difference(&c.speed) <= PROFILE_TOLERANCE_M_S)
        .collect();
    let speeds_of =
        |set: &[usize]| -> Vec<f64> { set.iter().map(|&j| placed_b(j).speed.mean_m_s).collect() };
    let (lo, hi) = speeds_of(&matched)
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &s| {
            (l.min(s), h.max(s))
        });
    let mut all_speeds = speeds_of(&matched);
    all_speeds.push(c.speed.mean_m_s);
    let model = Model::for_speeds(&all_speeds);
    v.not_judged = if matched.len() < 2 {
        Some(format!(
            "not judged: its speed profile over the bridge ({}) matches {} of the {} aligned \
             baselines within {PROFILE_TOLERANCE_M_S} m/s at every fifth of the bridge, at \
             least 2 needed (record baselines driven like it: braking, accelerating or at \
             constant speed)",
            c.speed,
            matched.len(),
            candidates.len()
        ))
    } else if model == Model::Mean
        && (c.speed.mean_m_s < lo - SPEED_MARGIN_M_S || c.speed.mean_m_s > hi + SPEED_MARGIN_M_S)
    {
        Some(format!(
            "not judged: its mean speed over the bridge, {:.2} m/s, is outside the baselines' \
             {lo:.2}-{hi:.2} m/s by more than {SPEED_MARGIN_M_S} m/s (the healthy curve is not \
             extrapolated in speed)",
            c.speed.mean_m_s
        ))
    } else if model == Model::Linear && !(lo < c.speed.mean_m_s && c.speed.mean_m_s < hi) {
        Some(format!(
            "not judged: its mean speed over the bridge, {:.2} m/s, is not inside the \
             baselines' {lo:.2}-{hi:.2} m/s (the healthy curve's line against speed is not \
             extrapolated)",
            c.speed.mean_m_s
        ))
    } else if model == Model::Linear && matched.len() < LINEAR_MIN_BASELINES {
        Some(format!(
            "not judged: the speeds spread by {:.2} m/s, so the healthy curve is a line \
             against speed, which needs at least {LINEAR_MIN_BASELINES} baselines; {} match it",
            hi.max(c.speed.mean_m_s) - lo.min(c.speed.mean_m_s),
            matched.len()
        ))
    } else {
        None
    };
    let used: Vec<usize> = if v.not_judged.is_none() {
        matched
    } else if candidates.len() >= 2 {
        candidates
    } else {
        return v;
    };
    let speeds = speeds_of(&used);
    let model = if v.not_judged.is_none() {
        model
    } else {
        Model::Mean
    };
    let x = grid(bridge.length_m);
    for (k, (i, curve)) in c.curves.iter().enumerate() {
        let b: Vec<&[f64]> = used.iter().map(|&j| &placed_b(j).curves[k].1[..]).collect();
        let spacing = reference.spacing_m[*i as usize];
        let mut iv = baselines::judge(
            *i,
            (curve, c.speed.mean_m_s),
            &b,
            &speeds,
            &x,
            i.half_span_spacings() * spacing,
            model,
        );
        if v.not_judged.is_some() {
            iv.threshold_m = None;
            iv.damage_detected = None;
        }
        v.indicators.push(iv);
    }
    if v.not_judged.is_none() {
        v.model = Some(model);
        let scores: Vec<&[f64]> = v
            .indicators
            .iter()
            .filter(|iv| iv.indicator.is_damage_indicator())
            .map(|iv| &iv.scores_m[..])
            .collect();
        let competing = &v.indicators[0].competing;
        let competitors = competing.iter().filter(|&&c| c).count();
        if let Some((score, threshold)) = combined(&scores, competing) {
            v.verdict = Some(Verdict {
                damage_detected: score > threshold,
                false_alarm_rate: 1.0 / competitors as f64,
                score,
                threshold,
            });
        } else {
            v.notes.push(
                "no damage indicator: the curvature with the pitch left in detects nothing; a \
                 pitch_rad column (curvature without pitch) or 5 sensors (kurtosis) are needed"
                    .into(),
            );
        }
    }
    v.baselines_used = used;
    v
}
