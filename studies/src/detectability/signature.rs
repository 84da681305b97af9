//! Why the minimum detectable damage depends on the speed: the crack's own signature per
//! speed (one track, no noise, so only the crack differs between the two crossings) against
//! the noise floor of the map (healthy vs healthy on drawn tracks), and the bridge's dynamic
//! response (the largest midspan deflection of the healthy crossing).

use super::*;
use crate::common::parallel::on_runners;
use crate::common::scenario::FINE_RESOLUTION;
use crate::common::studied::KURTOSIS;
use harness_core::engine::RecordedOutputs;
use harness_core::processing::{self, Stage, Trace};

/// The crack's signature at one speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Signature {
    pub speed: f64,
    /// Per [`STUDIED`] indicator, per damage level of the settings: RMS over the bridge of
    /// (damaged - healthy), filtered as the study compares (m).
    pub filtered: Vec<Vec<f64>>,
    /// The same, raw (before the 20 Hz low-pass), m.
    pub raw: Vec<Vec<f64>>,
    /// Samples compared on the bridge (the kurtosis').
    pub samples: usize,
    /// Largest downward midspan deflection of the healthy crossing, m.
    pub w_mid_max: f64,
}

/// The noiseless single-track crossing at `speed` and `damage`: the map's bridge, crack and
/// road, the carpet's centre track, the 5-sensor TSD (its A, C, E are the 3-sensor TSD), the
/// sensors read to [`FINE_RESOLUTION`] (0.1 um) as the paper study's quasi-static control (the
/// 1 um rounding would add its own noise to the difference of two crossings).
pub fn signature_params(settings: &Settings, speed: f64, damage: f64) -> Params {
    let base = settings.grid().base;
    Params {
        speed,
        damage,
        sensor_resolution: FINE_RESOLUTION,
        crack_position: settings.crack_positions[0],
        track: Some(base.carpet_tracks / 2),
        noise: Noise::None,
        sensors: SensorLayout::Five,
        ..base
    }
}

/// RMS of (damaged - healthy) raw indicator over the samples on the bridge.
fn raw_rms(damaged: &Trace, healthy: &Trace, indicator: Indicator) -> f64 {
    let d = damaged.series(indicator, Stage::Raw, 0);
    let h = healthy.series(indicator, Stage::Raw, 0);
    let span = damaged.params.span;
    let mut j = 0;
    let mut diffs = Vec::with_capacity(d.x.len());
    for i in 0..d.x.len() {
        while j < h.index.len() && h.index[j] < d.index[i] {
            j += 1;
        }
        if j < h.index.len() && h.index[j] == d.index[i] && (0.0..=span).contains(&d.x[i]) {
            diffs.push(d.value[i] - h.value[j]);
        }
    }
    stats::rms(diffs)
}

/// The signature at every speed of the map: per speed a healthy and one crossing per damage
/// level (`(1 + levels) x speeds` crossings, each read by both layouts).
pub fn signatures(
    engine: &Engine,
    settings: &Settings,
    threads: usize,
) -> Result<Vec<Signature>, HarnessError> {
    let delay = processing::filter_group_delay_samples().round() as usize;
    let mut levels = vec![0.0];
    levels.extend(&settings.damage);
    let jobs: Vec<(f64, f64)> = settings
        .speeds
        .iter()
        .flat_map(|&v| levels.iter().map(move |&d| (v, d)))
        .collect();
    // (3-sensor, 5-sensor) traces and the healthy crossing's largest deflection.
    let traces: Vec<(Trace, Trace, f64)> = on_runners(
        engine,
        "tsd-detectability-signature",
        threads,
        &jobs,
        |runner, &(v, d)| {
            let p = signature_params(settings, v, d);
            let (mut five, mut three) =
                processing::process_crossing_both_layouts(runner, &p, RecordedOutputs::All)?;
            let w = five.outputs.iter().map(|o| -o.w_mid).fold(0.0, f64::max);
            // Keep the firmware outputs only.
            five.outputs = Vec::new();
            three.outputs = Vec::new();
            Ok((three, five, w))
        },
    )?;
    let n = levels.len();
    settings
        .speeds
        .iter()
        .enumerate()
        .map(|(i, &speed)| {
            let group = &traces[i * n..(i + 1) * n];
            let mut filtered = Vec::new();
            let mut raw = Vec::new();
            let mut samples = 0;
            for (k, st) in STUDIED.iter().enumerate() {
                let pick = |t: &(Trace, Trace, f64)| -> Trace {
                    if k == 0 {
                        t.0.clone()
                    } else {
                        t.1.clone()
                    }
                };
                let healthy = pick(&group[0]);
                let mut f = Vec::new();
                let mut r = Vec::new();
                for t in &group[1..] {
                    let d = pick(t);
                    let c = processing::compare(&d, &healthy, st.indicator, delay)?;
                    if st.indicator == Indicator::Kurtosis {
                        samples = c.samples;
                    }
                    f.push(c.rms);
                    r.push(raw_rms(&d, &healthy, st.indicator));
                }
                filtered.push(f);
                raw.push(r);
            }
            Ok(Signature {
                speed,
                filtered,
                raw,
                samples,
                w_mid_max: group[0].2,
            })
        })
        .collect()
}

/// The median noise floor (healthy vs healthy on drawn tracks) of indicator `k` at `speed`
/// and the map's smallest noise, m.
pub fn floor_at(o: &Outcome, k: usize, speed: f64) -> Option<f64> {
    let low = *o.settings.noise_std.first()?;
    map_cell(o, k, speed, low).map(|r| median(&r.floor))
}

/// The figure: per indicator the signature of each level against the speed with the map's
/// noise floor at the smallest noise, and the bridge's largest midspan deflection.
pub fn signature_figure(o: &Outcome) -> Option<Figure> {
    if o.signature.is_empty() {
        return None;
    }
    let s = &o.settings;
    let low = *s.noise_std.first()?;
    let mut panels: Vec<Panel> = STUDIED
        .iter()
        .enumerate()
        .map(|(k, st)| {
            let mut p = Panel::new(
                &format!(
                    "{}: same track, no noise (only the crack differs) vs the noise floor",
                    st.short_title
                ),
                "speed (m/s)",
                "RMS over the bridge (um)",
                1e6,
            );
            p.x_ticks = Some(s.speeds.clone());
            for (l, &d) in s.damage.iter().enumerate() {
                p.series.push(Series {
                    name: format!("{} % - healthy, filtered", percent_trimmed(d, 1)),
                    points: o
                        .signature
                        .iter()
                        .map(|g| (g.speed, g.filtered[k][l]))
                        .collect(),
                    mark: Mark::Line,
                });
            }
            p.series.push(Series {
                name: format!(
                    "noise floor: healthy vs healthy, drawn tracks, {} um (median of {} runs)",
                    um_shortest(low),
                    s.runs
                ),
                points: s
                    .speeds
                    .iter()
                    .filter_map(|&v| floor_at(o, k, v).map(|f| (v, f)))
                    .collect(),
                mark: Mark::Dashed,
            });
            p.colours = (0..s.damage.len()).map(|i| i + 1).chain([0]).collect();
            p
        })
        .collect();
    let mut w = Panel::new(
        "the bridge's response: largest midspan deflection of the healthy crossing, no noise",
        "speed (m/s)",
        "largest deflection (mm)",
        1e3,
    );
    w.x_ticks = Some(s.speeds.clone());
    w.series.push(Series {
        name: "healthy, centre track".into(),
        points: o.signature.iter().map(|g| (g.speed, g.w_mid_max)).collect(),
        mark: Mark::Line,
    });
    panels.push(w);
    Some(Figure {
        stem: "detectability_signature".into(),
        title: format!(
            "The crack's signature against speed (crack at {} m) and the noise floor",
            s.crack_positions[0]
        ),
        panels,
    })
}

/// A list "0.66 um at 10 m/s, 1.9 um at 15 m/s" of `f(signature)` (m).
fn per_speed(o: &Outcome, f: impl Fn(&Signature) -> Option<f64>) -> String {
    o.signature
        .iter()
        .filter_map(|g| f(g).map(|v| format!("{} um at {} m/s", um_fixed(v, 2), g.speed)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The paragraph of detectability.md: why the kurtosis' minimum detectable damage depends on
/// the speed, every number from [`Outcome::signature`] and the map.
pub fn signature_paragraph(o: &Outcome) -> Option<String> {
    let s = &o.settings;
    let low = *s.noise_std.first()?;
    let k = KURTOSIS;
    // The level the paragraph follows: 10 % if studied, else the smallest.
    let l = s
        .damage
        .iter()
        .position(|&d| (d - 0.1).abs() < 1e-12)
        .unwrap_or(0);
    let first = o.signature.first()?;
    let last = o.signature.last()?;
    let strongest = o
        .signature
        .iter()
        .max_by(|a, b| a.filtered[k][l].total_cmp(&b.filtered[k][l]))?;
    let top = s.damage.last().copied().unwrap_or(f64::NAN);
    let limits = o
        .signature
        .iter()
        .filter_map(|g| {
            map_cell(o, k, g.speed, low)
                .map(|r| format!("{} at {} m/s", fmt_min(r.min.level, top), g.speed))
        })
        .collect::<Vec<_>>()
        .join(", ");
    let ratio = per_speed_ratio(o, k, l);
    let deflections = o
        .signature
        .iter()
        .map(|g| format!("{:.2} mm at {} m/s", g.w_mid_max * 1e3, g.speed))
        .collect::<Vec<_>>()
        .join(", ");
    let filter_loss = 1.0 - last.filtered[k][l] / last.raw[k][l];
    Some(format!(
        "**Why the kurtosis' limit depends on the speed.** At {} um the kurtosis' minimum \
         detectable damage is {limits}. The cause is the crack's signature, not the noise: on \
         one track without noise, where only the crack differs, the RMS of ({} % - healthy) \
         filtered kurtosis is {} ([`detectability_signature.png`](detectability_signature.png)); \
         the noise floor it must stand out of (healthy vs healthy on drawn tracks at {} um, \
         median of {} runs) is {}; signature / floor: {ratio}. A damage level is detected where \
         that ratio is large, so the limit follows the signature. The signature follows the \
         bridge's dynamic response: the largest midspan deflection of the healthy crossing is \
         {deflections} (bottom panel); where the moving vehicle makes the bridge deflect \
         dynamically beyond the static line, the cracked and the healthy beam respond \
         differently, and the difference adds to the static signature. It is largest at {} m/s \
         ({} um, {:.1}x the {} um at {} m/s, where the response is nearly static). Faster, the \
         dynamic part cancels in part and the floor grows ({} at {} m/s), and the 20 Hz low-pass \
         removes {:.0} % of the signature at {} m/s (about 2 m of road, {:.0} ms there; raw \
         {} um, filtered {} um). The number of samples on the bridge ({} at {} m/s, {} at {} \
         m/s) sets how much an RMS scatters, alike for signature and floor; it does not change \
         their ratio. \
         The crossings of the signature are read to 0.1 um (the 1 um rounding of two crossings \
         would add its own difference).\n",
        um_shortest(low),
        percent_trimmed(s.damage[l], 1),
        per_speed(o, |g| Some(g.filtered[k][l])),
        um_shortest(low),
        s.runs,
        per_speed(o, |g| floor_at(o, k, g.speed)),
        strongest.speed,
        um_fixed(strongest.filtered[k][l], 2),
        strongest.filtered[k][l] / first.filtered[k][l],
        um_fixed(first.filtered[k][l], 2),
        first.speed,
        floor_at(o, k, last.speed).map_or("-".into(), |v| format!("{} um", um_fixed(v, 2))),
        last.speed,
        filter_loss * 100.0,
        last.speed,
        2.0 / last.speed * 1e3,
        um_fixed(last.raw[k][l], 2),
        um_fixed(last.filtered[k][l], 2),
        first.samples,
        first.speed,
        last.samples,
        last.speed,
    ))
}

fn per_speed_ratio(o: &Outcome, k: usize, l: usize) -> String {
    o.signature
        .iter()
        .filter_map(|g| {
            floor_at(o, k, g.speed)
                .map(|f| format!("{:.1} at {} m/s", g.filtered[k][l] / f, g.speed))
        })
        .collect::<Vec<_>>()
        .join(", ")
}
