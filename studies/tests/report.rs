//! report.md of a reduced (`--quick`) paper study on the in-process engine, with a small
//! detection-limit directory beside it: the verdict comes first and cites the limits, counts
//! are per level pair, one comparison has one ratio, the reduced run says so, and the figure
//! CSVs hold what is drawn.
use harness_core::engine::Engine;
use std::sync::OnceLock;
use studies::paper::{self, markdown, readings, Study};

const MIN: &str = "indicator,block,speed,noise_std,crack_position,youngs_sigma,min_detectable,min_detectable_confident,min_detectable_interpolated
curvature_no_pitch,map,10.0,5e-7,13.5,0.0,0.05,,0.04
kurtosis,map,10.0,5e-7,13.5,0.0,0.1,,0.09
curvature_no_pitch,map,20.0,5e-7,13.5,0.0,0.05,,0.04
kurtosis,map,20.0,5e-7,13.5,0.0,0.05,,0.04
curvature_no_pitch,map,20.0,1e-5,13.5,0.0,0.1,,0.08
kurtosis,map,20.0,1e-5,13.5,0.0,,,
curvature_no_pitch,map,30.0,5e-7,13.5,0.0,0.05,,0.04
kurtosis,map,30.0,5e-7,13.5,0.0,0.2,,0.17
curvature_no_pitch,youngs_sigma,20.0,5e-7,13.5,0.03,0.3,,0.25
kurtosis,youngs_sigma,20.0,5e-7,13.5,0.03,0.5,,0.45
";
const LEVELS: &str = "indicator,block,speed,noise_std,crack_position,youngs_sigma,damage,median_rms,median_floor_rms,pairs,failures_vs_healthy,p_fail_vs_healthy,ci_low_vs_healthy,ci_high_vs_healthy,failures_vs_next,p_fail_vs_next,ci_high_vs_next
kurtosis,map,10.0,5e-7,13.5,0.0,0.05,1e-6,1e-6,240,3,0.0125,0.004,0.03,1,0.004,0.02
kurtosis,map,10.0,5e-7,13.5,0.0,0.5,1e-6,1e-6,240,0,0.0,0.0,0.016,,,
";

struct Run {
    study: Study,
    outcome: paper::Outcome,
    report: String,
    dir: tempfile::TempDir,
}

fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let limits = dir.path().join("detectability");
        std::fs::create_dir_all(&limits).unwrap();
        std::fs::write(limits.join("min_detectable.csv"), MIN).unwrap();
        std::fs::write(limits.join("detectability.csv"), LEVELS).unwrap();
        let study = Study {
            runs: 3,
            mc_runs: 8,
            quick: true,
            detectability: Some(limits),
            ..Study::paper(2017, 2)
        };
        let outcome = paper::compute(&Engine::InProcess, &study).unwrap();
        paper::write_outputs(dir.path(), &study, "test", &outcome, 2).unwrap();
        let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
        Run {
            study,
            outcome,
            report,
            dir,
        }
    })
}

#[test]
fn the_first_screen_is_the_verdict_with_the_detection_limits() {
    let r = run();
    let head: Vec<&str> = r.report.lines().take(16).collect();
    let head = head.join("\n");
    assert!(head.starts_with("# Drive-by damage detection"), "{head}");
    assert!(head.contains("## Verdict"), "{head}");
    // The detection limits, in numbers from the directory: speed, noise, temperature.
    assert!(
        head.contains("kurtosis: 10 % at 10 m/s, 5 % at 20 m/s, 20 % at 30 m/s"),
        "{head}"
    );
    assert!(
        head.contains("kurtosis: 5 % at 0.5 um, > 50 % at 10 um"),
        "{head}"
    );
    assert!(head.contains("50 % at 3 % sigma_E"), "{head}");
    assert!(head.contains("240 runs per cell"), "{head}");
    // The engine paragraph is below the verdict.
    let verdict = r.report.find("## Verdict").unwrap();
    let engine = r
        .report
        .find("Every crossing's physics was simulated by")
        .unwrap();
    assert!(engine > verdict);
    // Without a directory the verdict says where the limits come from.
    let mut o = paper::compute(
        &Engine::InProcess,
        &Study {
            runs: 2,
            mc_runs: 2,
            quick: true,
            ..Study::paper(2017, 2)
        },
    )
    .unwrap();
    o.limits = None;
    let md = markdown::report(&r.study, "test", &o);
    assert!(md.contains("tsd paper --detectability DIR"), "{md}");
}

#[test]
fn failures_are_given_per_level_pair_and_the_noise_ratio_once() {
    let r = run();
    for b in &r.outcome.blocks {
        let text = readings::failures_per_pair(b, "kurtosis");
        let listed: usize = b
            .table
            .iter()
            .filter(|t| t.indicator == "kurtosis")
            .map(|t| {
                assert!(
                    text.contains(&format!("{}: {}", t.label, t.failures)),
                    "{text}"
                );
                t.failures
            })
            .sum();
        let total: usize = b
            .table
            .iter()
            .filter(|t| t.indicator == "kurtosis")
            .map(|t| t.failures)
            .sum();
        assert_eq!(listed, total);
        assert!(text.ends_with("of 8 pairs each"), "{text}");
        assert!(r.report.contains(&text));
    }
    // The 75 dB sigma against the paper's 5 um: one value, printed the same everywhere.
    let (_, ratio) = readings::paper_noise_ratio(&r.outcome).unwrap();
    let want = format!("{ratio:.1}x");
    let printed: Vec<&str> = r
        .report
        .match_indices("x the 75 dB sigma")
        .chain(r.report.match_indices("x below the paper's 5 um"))
        .map(|(i, _)| {
            let start = r.report[..i].rfind(' ').unwrap() + 1;
            r.report[start..=i].trim_start_matches('(')
        })
        .collect();
    assert_eq!(printed.len(), 2, "{printed:?}");
    assert!(printed.iter().all(|p| *p == want), "{printed:?} vs {want}");
}

#[test]
fn a_reduced_run_says_so_and_claims_no_equality() {
    let r = run();
    assert!(r.report.contains("**A reduced run**"));
    assert!(!r.report.contains("equals this study's Table 2"));
    assert!(r
        .report
        .contains("with 5 runs per level where this study's Table 2 has 3"));
    assert!(r
        .report
        .contains("Reproduce with `cargo xtask paper --out DIR --seed 2017 --quick`"));
    assert_eq!(
        markdown::reproduce_command(&Study::paper(7, 1)),
        "cargo xtask paper --out DIR --seed 7"
    );
}

#[test]
fn figure_csvs_hold_what_is_drawn() {
    let r = run();
    let text = std::fs::read_to_string(r.dir.path().join("fig_location_quasi_static.csv")).unwrap();
    // Two panels of five curves over the 28 m window, thinned to 1 cm: not the 68 s x 1 kHz
    // record of the 0.5 m/s crossing.
    let rows = text.lines().count();
    assert!(rows < 2 * 5 * 2900, "{rows} rows");
    assert!(rows > 2 * 5 * 2000, "{rows} rows");
}

#[test]
fn figures_follow_the_papers_numbering() {
    let r = run();
    let order: Vec<&str> = markdown::figure_order(&r.outcome.figures)
        .iter()
        .map(|f| f.stem.as_str())
        .collect();
    let numbers: Vec<u32> = order
        .iter()
        .filter_map(|s| s.strip_prefix("fig")?.split('_').next()?.parse().ok())
        .collect();
    assert!(numbers.windows(2).all(|w| w[0] <= w[1]), "{order:?}");
    assert_eq!(numbers.first(), Some(&2));
    // The report links them in that order.
    let pos = |stem: &str| r.report.find(&format!("]({stem}.png)")).unwrap();
    assert!(pos("fig02_road_profile") < pos("fig03_sensor_readings"));
    assert!(pos("fig12_rms_curvature_no_pitch_std") < pos("fig14_kurtosis_filtered_snr"));
    assert!(pos("fig15_rms_kurtosis_std") < pos("fig_location_quasi_static"));
}
