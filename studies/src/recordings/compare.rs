//! `tsd compare`: crossings judged against healthy baselines, bridge by bridge; the verdicts
//! rendered as `compare.json` and `compare.md`, and one figure per bridge and crossing.

use super::{note_ignored_columns, write_figure};
use crate::common::parallel::parallel_map;
use firmware_core::FilterVariant;
use harness_core::recording::baselines::IndicatorVerdict;
use harness_core::recording::capture::{self, Capture};
use harness_core::recording::compare::{self, BridgeVerdict, CrossingVerdict, OnBridge, Speed};
use harness_core::recording::format::Reader;
use harness_core::recording::process::FirmwareOptions;
use harness_core::recording::route::Bridge;
use harness_core::recording::OutDir;
use harness_core::HarnessError;
use report::fmt::um_fixed;
use report::plot::{self, Figure, Mark, Panel, Series};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// `tsd compare`.
#[derive(Clone, Debug)]
pub struct CompareJob {
    pub baselines: Vec<PathBuf>,
    pub crossings: Vec<PathBuf>,
    /// The recording the bridges' positions are given in (`None`: the first baseline).
    pub reference: Option<PathBuf>,
    pub options: FirmwareOptions,
    /// The filter arithmetic of the compared indicators.
    pub filter: FilterVariant,
    /// The bridges of the route, on the reference's odometer.
    pub bridges: Vec<Bridge>,
    pub out: PathBuf,
}

/// Refuses a file given twice as a baseline (the false-alarm rate assumes n independent
/// baselines).
fn check_distinct(baselines: &[PathBuf]) -> Result<(), HarnessError> {
    let key = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    for (i, p) in baselines.iter().enumerate() {
        if let Some(q) = baselines[..i].iter().find(|q| key(q) == key(p)) {
            return Err(HarnessError::field(
                "baseline",
                format!(
                    " {}: the same file as {} given before: each baseline must be its own \
                     crossing (the false-alarm rate 1/(n+1) assumes n independent baselines)",
                    p.display(),
                    q.display()
                ),
            ));
        }
    }
    Ok(())
}

/// The files `tsd compare` writes into `--out` (a previous run's are replaced, the user's kept).
fn owns(name: &str) -> bool {
    name == "compare.json"
        || name == "compare.md"
        || (name.starts_with("compare-") && (name.ends_with(".png") || name.ends_with(".csv")))
}

/// The figure's file stem of a crossing on a bridge: `compare-<bridge>-<file stem>`.
fn stem(bridge: &Bridge, source: &str) -> String {
    let file = Path::new(source)
        .file_stem()
        .map_or_else(|| source.to_string(), |s| s.to_string_lossy().into_owned());
    format!("compare-{}-{file}", bridge.name)
}

/// Compares crossings with baselines: one figure per bridge and crossing, `compare.json`,
/// `compare.md` (last). Returns the verdicts; a crossing not judged gets one line on stderr.
pub fn compare(job: &CompareJob) -> Result<Vec<BridgeVerdict>, HarnessError> {
    compare::check_counts(job.baselines.len(), job.crossings.len())?;
    check_distinct(&job.baselines)?;
    // Each recording is read and processed on its own, in parallel; the first error in file
    // order is reported.
    let captures = |paths: &[PathBuf]| -> Result<Vec<Capture>, HarnessError> {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let results: Vec<Result<Capture, HarnessError>> = parallel_map(
            threads,
            paths,
            || (),
            |_, path| {
                // One streaming pass; only the stretches around the bridges are kept.
                let capture = || {
                    let mut reader = Reader::open(path)?.max_gap_frames(job.options.max_gap_frames);
                    let info = reader.info().clone();
                    note_ignored_columns(&info.source, &info.ignored_columns);
                    capture::capture(&info, &mut reader, &job.options, &job.bridges, job.filter)
                };
                Ok(capture())
            },
        )?;
        results.into_iter().collect()
    };
    let reference = match &job.reference {
        Some(p) => Some(captures(std::slice::from_ref(p))?.remove(0)),
        None => None,
    };
    let baselines = captures(&job.baselines)?;
    let crossings = captures(&job.crossings)?;
    let verdicts = compare::compare(reference.as_ref(), &baselines, &crossings, &job.bridges)?;
    let out = OutDir::create_owning(&job.out, "out", owns)?;
    for b in &verdicts {
        for c in &b.crossings {
            if !c.indicators.is_empty() {
                write_figure(&out, &figure(b, c, job.filter))?;
            }
        }
    }
    let text = serde_json::to_string_pretty(&json_of(&verdicts)).expect("JSON of plain values");
    out.write("compare.json", &(text + "\n"))?;
    out.write("compare.md", &markdown(&verdicts))?;
    out.finish()?;
    for b in &verdicts {
        for c in &b.crossings {
            if let Some(why) = &c.not_judged {
                eprintln!(
                    "warning: bridge {}: {}: {why}",
                    b.bridge.name, c.on_bridge.source
                );
            }
        }
    }
    Ok(verdicts)
}

fn figure(b: &BridgeVerdict, c: &CrossingVerdict, filter: FilterVariant) -> Figure {
    let x = compare::grid(b.bridge.length_m);
    let panels = c
        .indicators
        .iter()
        .map(|v| {
            let verdict = match (v.threshold_m, v.damage_detected) {
                (Some(t), Some(d)) => format!(
                    "threshold {:.3} um, damage {}",
                    t * 1e6,
                    if d { "detected" } else { "not detected" }
                ),
                (Some(t), None) => format!("threshold {:.3} um, not a damage indicator", t * 1e6),
                _ => "not judged".into(),
            };
            let mut panel = Panel::new(
                &format!(
                    "{} ({} filter): RMS {:.3} um, {verdict}",
                    v.indicator.name(),
                    filter.name(),
                    v.rms_m * 1e6,
                ),
                "position on the bridge (m)",
                "crossing - healthy expectation (um)",
                1e6,
            );
            let pts =
                |f: &dyn Fn(usize) -> f64| x.iter().enumerate().map(|(j, &p)| (p, f(j))).collect();
            panel.series = vec![
                Series {
                    name: "crossing - healthy expectation".into(),
                    points: pts(&|j| v.difference_m[j]),
                    mark: Mark::Line,
                },
                Series {
                    name: "baseline band (largest |baseline - others|)".into(),
                    points: pts(&|j| v.band_m[j]),
                    mark: Mark::Dashed,
                },
                Series {
                    name: String::new(),
                    points: pts(&|j| -v.band_m[j]),
                    mark: Mark::Dashed,
                },
            ];
            panel.colours = vec![0, 1, 1];
            panel.vlines = vec![plot::VLine::labelled(v.peak_position_m, "peak")];
            panel
        })
        .collect();
    Figure {
        stem: stem(&b.bridge, &c.on_bridge.source),
        title: format!(
            "bridge {}: {} ({}) against {} baselines",
            b.bridge.name,
            c.on_bridge.source,
            c.on_bridge
                .speed
                .map_or("speed unknown".into(), |s| s.to_string()),
            c.baselines_used.len()
        ),
        panels,
    }
}

fn number(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

fn speed_json(s: &Option<Speed>) -> Value {
    match s {
        Some(s) => {
            json!({"mean": number(s.mean_m_s), "min": number(s.min_m_s), "max": number(s.max_m_s)})
        }
        None => Value::Null,
    }
}

fn on_bridge_json(o: &OnBridge) -> serde_json::Map<String, Value> {
    let mut m = serde_json::Map::new();
    m.insert("file".into(), json!(o.source));
    m.insert(
        "alignment".into(),
        match &o.alignment {
            Some(a) => json!({
                "bridge_start_m": number(a.bridge_start_m),
                "odometer_scale": number(a.odometer_scale),
                "correlation": number(a.correlation),
                "via": a.via,
            }),
            None => Value::Null,
        },
    );
    m.insert("speed_m_s".into(), speed_json(&o.speed));
    m.insert("not_aligned".into(), json!(o.not_aligned));
    m
}

fn indicator_json(v: &IndicatorVerdict) -> Value {
    json!({
        "name": v.indicator.name(),
        "damage_indicator": v.indicator.is_damage_indicator(),
        "rms_m": number(v.rms_m),
        "threshold_m": v.threshold_m.map(number),
        "damage_detected": v.damage_detected,
        "peak_position_m": number(v.peak_position_m),
        "baseline_rms_m": v.baseline_rms_m.iter().map(|&r| number(r)).collect::<Vec<_>>(),
    })
}

/// `compare.json`: `{"bridges": [{"name", "start_m", "length_m", "reference", "baselines":
/// [{"file", "alignment", "speed_m_s", "not_aligned"}], "crossings": [{"file", "alignment":
/// {"bridge_start_m", "odometer_scale", "correlation"}, "speed_m_s": {"mean", "min", "max"},
/// "verdict": {"damage_detected", "false_alarm_rate", "score", "threshold"}, "model",
/// "baselines_used", "false_alarm_rate", "not_judged", "notes", "indicators": [{"name",
/// "damage_indicator", "rms_m", "threshold_m", "damage_detected", "peak_position_m",
/// "baseline_rms_m"}]}]}]}`.
pub fn json_of(verdicts: &[BridgeVerdict]) -> Value {
    let bridges: Vec<Value> = verdicts
        .iter()
        .map(|b| {
            let crossings: Vec<Value> = b
                .crossings
                .iter()
                .map(|c| {
                    let mut m = on_bridge_json(&c.on_bridge);
                    m.insert(
                        "verdict".into(),
                        match &c.verdict {
                            Some(v) => json!({
                                "damage_detected": v.damage_detected,
                                "false_alarm_rate": number(v.false_alarm_rate),
                                "score": number(v.score),
                                "threshold": number(v.threshold),
                            }),
                            None => Value::Null,
                        },
                    );
                    m.insert("model".into(), json!(c.model.map(|m| m.name())));
                    m.insert(
                        "baselines_used".into(),
                        json!(c
                            .baselines_used
                            .iter()
                            .map(|&j| b.baselines[j].source.clone())
                            .collect::<Vec<_>>()),
                    );
                    m.insert("false_alarm_rate".into(), json!(c.false_alarm_rate()));
                    m.insert("not_judged".into(), json!(c.not_judged));
                    m.insert("notes".into(), json!(c.notes));
                    m.insert(
                        "indicators".into(),
                        Value::Array(c.indicators.iter().map(indicator_json).collect()),
                    );
                    Value::Object(m)
                })
                .collect();
            json!({
                "name": b.bridge.name,
                "start_m": b.bridge.start_m,
                "length_m": b.bridge.length_m,
                "reference": b.reference,
                "baselines": b.baselines.iter().map(|o| Value::Object(on_bridge_json(o))).collect::<Vec<_>>(),
                "crossings": crossings,
            })
        })
        .collect();
    json!({ "bridges": bridges })
}

fn um(v: Option<f64>) -> String {
    v.map_or_else(|| "–".into(), |v| um_fixed(v, 3))
}

/// `compare.md`: per bridge the crossings' verdicts first, then the evidence per indicator,
/// the alignments and the method.
pub fn markdown(verdicts: &[BridgeVerdict]) -> String {
    let mut s = String::from("# tsd compare\n");
    for b in verdicts {
        let n = b.baselines.len();
        s.push_str(&format!(
            "\n## Bridge {}: {} m from {} m on the reference's odometer\n\n\
             Reference: {}; {n} baselines.\n\n\
             | crossing | verdict | false-alarm rate | score / threshold | speed, m/s | baselines used | expectation |\n\
             |---|---|---|---|---|---|---|\n",
            b.bridge.name, b.bridge.length_m, b.bridge.start_m, b.reference
        ));
        for c in &b.crossings {
            let (verdict, rate, score) = match (&c.verdict, &c.not_judged) {
                (Some(v), _) => (
                    if v.damage_detected {
                        "**damage detected**"
                    } else {
                        "no damage detected"
                    }
                    .to_string(),
                    format!("{:.3}", v.false_alarm_rate),
                    format!("{:.2} / {:.2}", v.score, v.threshold),
                ),
                (None, Some(_)) => ("not judged".into(), "–".into(), "–".into()),
                (None, None) => ("no damage indicator".into(), "–".into(), "–".into()),
            };
            s.push_str(&format!(
                "| {} | {verdict} | {rate} | {score} | {} | {} | {} |\n",
                c.on_bridge.source,
                c.on_bridge.speed.map_or("–".into(), |v| v.to_string()),
                c.baselines_used.len(),
                c.model.map_or("–", |m| m.name())
            ));
        }
        for c in &b.crossings {
            for why in c.not_judged.iter().chain(&c.notes) {
                s.push_str(&format!("\n{}: {why}.\n", c.on_bridge.source));
            }
        }
        s.push_str(
            "\n| crossing | indicator | RMS, um | threshold, um | damage detected | peak at, m | baseline spread (max), um |\n\
             |---|---|---|---|---|---|---|\n",
        );
        for c in &b.crossings {
            for v in &c.indicators {
                s.push_str(&format!(
                    "| {} | {} | {:.3} | {} | {} | {:.2} | {:.3} |\n",
                    c.on_bridge.source,
                    v.indicator.name(),
                    v.rms_m * 1e6,
                    um(v.threshold_m),
                    match v.damage_detected {
                        Some(true) => "yes",
                        Some(false) => "no",
                        None if v.threshold_m.is_some() => "not a damage indicator",
                        None => "not judged",
                    },
                    v.peak_position_m,
                    v.baseline_rms_m.iter().copied().fold(0.0, f64::max) * 1e6
                ));
            }
        }
        s.push_str(
            "\n| recording | bridge start on its odometer, m | odometer scale | road correlation | speed, m/s |\n\
             |---|---|---|---|---|\n",
        );
        for o in b
            .baselines
            .iter()
            .chain(b.crossings.iter().map(|c| &c.on_bridge))
        {
            match &o.alignment {
                Some(a) => s.push_str(&format!(
                    "| {} | {:.3} | {:.5} | {:.3}{} | {} |\n",
                    o.source,
                    a.bridge_start_m,
                    a.odometer_scale,
                    a.correlation,
                    a.via
                        .as_ref()
                        .map_or(String::new(), |v| format!(" (through {v})")),
                    o.speed.map_or("–".into(), |v| v.to_string())
                )),
                None => s.push_str(&format!(
                    "| {} | – | – | – | {} |\n",
                    o.source,
                    o.not_aligned.as_deref().unwrap_or("")
                )),
            }
        }
    }
    s.push_str(&format!(
        "\nMethod: each recording goes through firmware-core's Processor in one pass (a 5-sensor \
         TSD gives the kurtosis, and the curvatures from its sensors 1, 3 and 5). Its odometer \
         is aligned to the reference's by cross-correlating sensor 1's road (wavelengths {} to \
         {} m) over {} m windows before and after each bridge; a correlation below {} is not \
         judged. The filtered indicator is placed on the bridge where its input was measured \
         (group delay removed) and interpolated onto a {} m grid from support to support. The \
         healthy expectation at the crossing's speed is, at each position, the mean of the \
         baselines driven like it (speed profile within {} m/s), or their line against speed \
         when the speeds spread by {} m/s or more. Every one of the n + 1 curves is scored as \
         the RMS of itself minus the expectation from the other n at its speed; an indicator \
         detects damage when the crossing's score exceeds every baseline's. The verdict \
         combines the damage indicators (the kurtosis and the curvature without pitch; the \
         curvature with the pitch left in detects nothing): each curve's score over the median \
         of the n + 1, the largest over the indicators, against the baselines' largest. Each \
         decision has the false-alarm rate 1/(n+1) for a healthy crossing drawn like the \
         baselines.\n",
        harness_core::recording::align::BAND_M.0,
        harness_core::recording::align::BAND_M.1,
        harness_core::recording::align::WINDOW_M,
        harness_core::recording::align::CORRELATION_FLOOR,
        compare::GRID_STEP_M,
        compare::PROFILE_TOLERANCE_M_S,
        harness_core::recording::baselines::LINEAR_SPREAD_M_S,
    ));
    s
}
