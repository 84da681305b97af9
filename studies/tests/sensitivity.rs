//! The seed spread and sensitivity study against the paper study itself, in-process.
use firmware_core::butterworth::{coefficients, FixedCascadeState};
use firmware_core::Indicator;
use fmu::model::SensorLayout;
use harness_core::engine::{Engine, RecordedOutputs};
use harness_core::processing;
use indicatif::ProgressBar;
use studies::common::noise::{NoiseBlock, PAPER_NOISE_STD_M};
use studies::common::studied::{KURTOSIS, STUDIED};
use studies::paper::{self, Study};
use studies::sensitivity::{
    self, compute_with, FilterPhase, Reference, Scope, Window, FILTER_PHASES, WINDOWS,
};

const SEED: u64 = 2017;

/// The (per-run reference, bridge window, causal) cell and the spread's first seed are the
/// paper study's Table 2 (normal, 15 runs) and RMS summary at 5 um, bit for bit.
#[test]
fn todays_cell_is_the_paper_studys_table2() {
    let block = NoiseBlock::std(PAPER_NOISE_STD_M);
    let mut study = Study::paper(SEED, 2);
    study.mc_runs = 15;
    study.blocks = vec![block.clone()];
    let outcome = paper::compute(&Engine::InProcess, &study).unwrap();
    let settings = Scope {
        runs: 15,
        seeds: 1,
        spread_blocks: vec![block.clone()],
        block,
    };
    let s = compute_with(
        &Engine::InProcess,
        &settings,
        SEED,
        2,
        &ProgressBar::hidden(),
    )
    .unwrap();
    let table = &outcome.blocks[0].table;
    let mut compared = 0;
    for (si, st) in STUDIED.iter().enumerate() {
        let cell = s
            .cell(
                st.key,
                Reference::PerRun,
                Window::Bridge,
                FilterPhase::Causal,
            )
            .unwrap();
        for row in table.iter().filter(|r| r.indicator == st.key) {
            assert_eq!(row.runs, 15);
            assert_eq!(
                cell.p[row.lower - 1],
                row.p_normal_runs,
                "{} {}",
                st.key,
                row.label
            );
            let spread = s
                .spread
                .iter()
                .find(|r| r.indicator == st.key && r.lower == row.lower)
                .unwrap();
            assert_eq!(spread.p[0], row.p_normal_runs);
            compared += 1;
        }
        // Mean and sd per level, the noise floor (level 0) included.
        let (_, summary) = &outcome.blocks[0].rms_summary[si];
        assert_eq!(&cell.rms, summary, "{}", st.key);
    }
    assert_eq!(compared, 8);
}

/// The zero-phase variant steps the very cascade the firmware runs: one forward pass of
/// `FixedCascadeState` over a crossing's raw indicator is the firmware's filtered output.
#[test]
fn the_standalone_cascade_is_the_firmwares() {
    let grid = sensitivity::study_grid(SEED, &NoiseBlock::std(PAPER_NOISE_STD_M), 2);
    let params = grid.crossing_params(KURTOSIS * grid.runs, Some(3));
    assert_eq!(params.sensors, SensorLayout::Five);
    let mut runner = Engine::InProcess.runner("test").unwrap();
    let trace =
        processing::process_crossing(&mut runner, &params, RecordedOutputs::Firmware).unwrap();
    for ind in [Indicator::Kurtosis, Indicator::CurvatureNoPitch] {
        let mut cascade = FixedCascadeState::new();
        let mut checked = 0;
        for out in trace.firmware.iter().filter(|o| o.is_valid(ind)) {
            let y = cascade.step(&coefficients::SECTIONS_FIXED, out.raw_q14[ind as usize]);
            assert_eq!(y, out.filtered_fixed_q14[ind as usize]);
            checked += 1;
        }
        assert!(checked > 5000, "{checked}");
    }
}

/// Quick run: a noiseless reference never has a higher noise floor than the per-run noisy
/// one (one noisy crossing in the difference instead of two), in every window and phase;
/// every combination is there and the files have one line per value.
#[test]
fn quick_run_invariants_and_files() {
    let settings = Scope::quick();
    let s = compute_with(
        &Engine::InProcess,
        &settings,
        SEED,
        2,
        &ProgressBar::hidden(),
    )
    .unwrap();
    assert_eq!(
        s.cells.len(),
        STUDIED.len() * 3 * WINDOWS.len() * FILTER_PHASES.len()
    );
    for st in &STUDIED {
        for w in WINDOWS {
            for ph in FILTER_PHASES {
                let floor = |r| s.cell(st.key, r, w, ph).unwrap().floor();
                let (noisy, clean) = (floor(Reference::PerRun), floor(Reference::Noiseless));
                assert!(clean <= noisy, "{} {w:?} {ph:?}: {clean} > {noisy}", st.key);
                for c in [Reference::PerRun, Reference::Noiseless, Reference::Shared] {
                    let cell = s.cell(st.key, c, w, ph).unwrap();
                    assert!(cell.p.iter().all(|p| (0.0..=1.0).contains(p)));
                    assert!(cell
                        .values
                        .iter()
                        .flatten()
                        .all(|v| v.is_finite() && *v > 0.0));
                }
            }
        }
        // The spread's first seed at the table's noise is the table's (a, i, 1) cell.
        let cell = s
            .cell(
                st.key,
                Reference::PerRun,
                Window::Bridge,
                FilterPhase::Causal,
            )
            .unwrap();
        for r in s
            .spread
            .iter()
            .filter(|r| r.indicator == st.key && r.block == settings.block)
        {
            assert_eq!(r.p[0], cell.p[r.lower - 1]);
        }
    }
    assert_eq!(s.seeds, vec![SEED, SEED + 1, SEED + 2]);
    let [(spread_name, spread), (table_name, table)] = sensitivity::csv_files(&s);
    assert_eq!(
        (spread_name, table_name),
        ("seed_spread.csv", "sensitivity.csv")
    );
    assert_eq!(
        spread.lines().count(),
        1 + settings.spread_blocks.len() * STUDIED.len() * 4 * settings.seeds
    );
    assert_eq!(table.lines().count(), 1 + s.cells.len());
    let md = sensitivity::markdown(&s, settings.runs, &settings.spread_blocks);
    assert!(md.contains("| (a) noisy, per run | (i) bridge 0-L | (1) causal + delay shift |"));
    assert!(md.contains("(paper 0.06680)"));
    assert!(md.contains("its column equals this study's Table 2"));
    // A study with other runs (a --quick paper study has 3) is not claimed to match.
    let md = sensitivity::markdown(&s, 3, &settings.spread_blocks);
    assert!(!md.contains("equals this study's Table 2"), "{md}");
    assert!(md.contains("with 5 runs per level where this study's Table 2 has 3"));
    // Nor one at another noise.
    let other = [settings.spread_blocks[0].clone(), NoiseBlock::std(2e-6)];
    let md = sensitivity::markdown(&s, settings.runs, &other);
    assert!(!md.contains("equals this study's Table 2"), "{md}");
}

/// The full default run (`Scope::full`) printed with its wall time; engine: the FMU at
/// `$TSD_TEST_FMU` if set, else in-process. `cargo test --release -p host-harness --test
/// sensitivity -- --ignored --nocapture`.
#[test]
#[ignore]
fn full_run_report() {
    let engine = match std::env::var_os("TSD_TEST_FMU") {
        Some(p) => Engine::load(&harness_core::engine::EngineChoice::Fmu(p.into())).unwrap(),
        None => Engine::InProcess,
    };
    let started = std::time::Instant::now();
    let s = sensitivity::compute(&engine, SEED, 2, false).unwrap();
    let wall = started.elapsed().as_secs_f64();
    let full = Scope::full();
    println!(
        "{}",
        sensitivity::markdown(&s, full.runs, &full.spread_blocks)
    );
    for (name, text) in sensitivity::csv_files(&s) {
        std::fs::write(std::env::temp_dir().join(name), text).unwrap();
    }
    println!(
        "wall {wall:.2} s for {} crossings ({})",
        Scope::full().crossings(),
        engine.describe()
    );
}
