//! `tsd detectability`: physics monotonicity of the failure probabilities, E spread 0 gives
//! today's campaign crossings bit for bit, shards merge to the unsharded output. In-process
//! engine (the model's oracle; bit-identical to the FMU path, tested in fmu_end_to_end).

use fmu::model::{Noise, Params, SensorLayout};
use harness_core::campaign::{self, Condition, Grid, Keep};
use harness_core::engine::{Engine, EngineChoice};
use std::path::Path;
use std::process::Command;
use studies::detectability::{self, Settings};

fn in_process() -> Engine {
    Engine::load(&EngineChoice::InProcess).unwrap()
}

/// `tsd campaign --in-process --sensors 3,5 --runs 3 --damage 0,0.1,0.3 --snr 75` as written
/// before conditions had a crack position and an E spread (commit 3d59291): index, then
/// rms_curvature, rms_curvature_no_pitch, rms_kurtosis.
const BEFORE: [(usize, &str, &str, &str); 12] = [
    (1, "0.0006379162645900571", "1.5850825452271598e-5", ""),
    (2, "9.593605886687944e-5", "5.768485711768134e-5", ""),
    (4, "2.832795317490685e-5", "1.5949390192388067e-5", ""),
    (5, "0.00022981642347817563", "5.785938664492025e-5", ""),
    (7, "0.0008215590256355482", "1.560018518048015e-5", ""),
    (8, "0.0001939218137324161", "5.7822596170821555e-5", ""),
    (
        10,
        "0.00017464163651770954",
        "4.923807013935861e-6",
        "2.2484155215658127e-6",
    ),
    (
        11,
        "2.587133450620919e-5",
        "1.7631418701048392e-5",
        "6.0027560454695655e-6",
    ),
    (
        13,
        "7.500858914620665e-6",
        "5.01768275498669e-6",
        "2.325464507981741e-6",
    ),
    (
        14,
        "6.311907967781785e-5",
        "1.7922578151555255e-5",
        "6.1196752520947276e-6",
    ),
    (
        16,
        "0.00021889481647823782",
        "5.212651277306662e-6",
        "2.1576505624441804e-6",
    ),
    (
        17,
        "5.520441289010507e-5",
        "1.7824534550496783e-5",
        "6.200770885199151e-6",
    ),
];

fn rms_fields(row: &campaign::Row) -> [String; 3] {
    row.comparison
        .map(|c| c.map_or(String::new(), |c| format!("{:?}", c.rms)))
}

#[test]
fn no_youngs_spread_reproduces_the_campaign_rows_bit_for_bit() {
    let grid = |youngs_sigma: f64| Grid {
        base: Params {
            road_seed: 2017,
            track: None,
            ..Params::default()
        },
        conditions: [SensorLayout::Three, SensorLayout::Five]
            .map(|sensors| Condition {
                sensors,
                noise: Noise::SnrDb(75.0),
                youngs_sigma,
                ..Condition::default()
            })
            .to_vec(),
        damage: vec![0.0, 0.1, 0.3],
        runs: 3,
        seed: 2017,
    };
    let run = |g: &Grid| {
        let groups: Vec<usize> = (0..g.groups()).collect();
        campaign::run_groups(
            &in_process(),
            g,
            &groups,
            2,
            &|_| Keep::Nothing,
            &indicatif::ProgressBar::hidden(),
        )
        .unwrap()
    };
    let rows: Vec<campaign::Row> = run(&grid(0.0)).into_iter().flat_map(|g| g.rows).collect();
    assert_eq!(rows.len(), 18);
    for (index, curvature, no_pitch, kurtosis) in BEFORE {
        let row = &rows[index];
        assert_eq!(row.index, index);
        assert_eq!(
            rms_fields(row),
            [curvature, no_pitch, kurtosis].map(str::to_owned),
            "row {index}"
        );
        assert_eq!(
            campaign::csv_row(row)
                .rsplit(',')
                .take(2)
                .collect::<Vec<_>>(),
            ["1.0", "1.0"],
            "E / E0 of crossing and reference"
        );
    }
    // A 1 % spread changes every comparison (each crossing gets its own E).
    let spread: Vec<campaign::Row> = run(&grid(0.01)).into_iter().flat_map(|g| g.rows).collect();
    for (index, ..) in BEFORE {
        assert_ne!(
            rms_fields(&spread[index]),
            rms_fields(&rows[index]),
            "row {index}"
        );
    }
}

#[test]
fn more_noise_never_makes_detection_easier() {
    // 80 runs of 2 % and 10 % damage at 1 um and 10 um (common random numbers: the same
    // tracks and standard-normal noise draws, scaled).
    let s = Settings {
        damage: vec![0.02, 0.1],
        noise_std: vec![1e-6, 10e-6],
        speeds: vec![20.0],
        crack_positions: vec![13.5],
        youngs_sigma: vec![0.0],
        side_speed: 20.0,
        runs: 80,
        seed: 5,
    };
    let o = detectability::compute(&in_process(), &s, 2, true).unwrap();
    assert_eq!(o.results.len(), 4);
    let p = |key: &str, noise: f64, level: usize| {
        let r = o
            .results
            .iter()
            .find(|r| detectability::STUDIED[r.studied].key == key && r.cell.noise_std() == noise)
            .unwrap();
        r.vs_healthy[level]
    };
    for key in ["curvature_no_pitch", "kurtosis"] {
        for level in 0..2 {
            let (quiet, noisy) = (p(key, 1e-6, level), p(key, 10e-6, level));
            assert_eq!(quiet.pairs, 80);
            assert!(
                noisy.failures >= quiet.failures,
                "{key} at {} %: {} failures at 10 um < {} at 1 um",
                s.damage[level] * 100.0,
                noisy.failures,
                quiet.failures
            );
        }
    }
    // The effect is real, not 0 >= 0: the kurtosis at 10 % is buried in 10 um of noise and
    // clearly seen at 1 um (at 2 % even 1 um fails often: P about 0.4 at either noise).
    let (quiet, noisy) = (p("kurtosis", 1e-6, 1), p("kurtosis", 10e-6, 1));
    assert!(noisy.p > 0.2, "kurtosis 10 %, 10 um: P = {}", noisy.p);
    assert!(noisy.ci.0 > quiet.ci.1, "{noisy:?} vs {quiet:?}");
}

fn tsd(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_tsd"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "tsd {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn shards_merge_to_the_unsharded_output_whatever_the_threads() {
    let dir = tempfile::tempdir().unwrap();
    let d = |name: &str| dir.path().join(name);
    let grid = [
        "detectability",
        "--in-process",
        "--quiet",
        "--damage",
        "0.1,0.3",
        "--noise-std",
        "2e-6",
        "--speeds",
        "15,20",
        "--crack-positions",
        "13.5,5",
        "--youngs-sigma",
        "0,0.01",
        "--runs",
        "3",
    ];
    let run = |extra: &[&str], out: &str| {
        let out = d(out);
        let mut args = grid.to_vec();
        args.extend(extra);
        args.extend(["--out", out.to_str().unwrap()]);
        tsd(&args);
        out
    };
    let whole = run(&["--threads", "2"], "whole");
    let single = run(&["--threads", "1"], "single");
    for f in ["campaign.csv", "detectability.csv", "min_detectable.csv"] {
        assert_eq!(read(&whole.join(f)), read(&single.join(f)), "{f}");
    }
    let shards: Vec<_> = (1..=3)
        .map(|k| run(&["--shard", &format!("{k}/3")], &format!("shard{k}")))
        .collect();
    let merged = d("merged.csv");
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    let paths: Vec<String> = shards
        .iter()
        .map(|s| s.join("campaign.csv").to_str().unwrap().to_owned())
        .collect();
    args.extend(paths.iter().map(String::as_str));
    tsd(&args);
    let campaign = read(&whole.join("campaign.csv"));
    assert_eq!(read(&merged), campaign);
    // 4 cells (2 speeds, 5 m at 20 m/s, 1 % at 20 m/s) x 2 layouts x 3 runs x 4 levels
    assert_eq!(campaign.lines().count(), 1 + 4 * 2 * 3 * 4);
    // --from the merged file: the same tables as the run that simulated them
    let from = run(&["--from", merged.to_str().unwrap()], "from");
    for f in [
        "detectability.csv",
        "min_detectable.csv",
        "detectability_map.csv",
    ] {
        assert_eq!(read(&from.join(f)), read(&whole.join(f)), "{f}");
    }
    assert!(read(&whole.join("detectability.md")).contains("Minimum detectable damage"));
    // The speed paragraph and its figure need crossings: the simulating run has them.
    assert!(read(&whole.join("detectability.md")).contains("depends on the speed"));
    let signature = read(&whole.join("detectability_signature.csv"));
    assert!(signature.contains("largest midspan deflection"));
    assert!(!read(&from.join("detectability.md")).contains("depends on the speed"));
    // a shard alone is refused by --from
    let mut args = grid.to_vec();
    let out = d("x");
    let shard1 = shards[0].join("campaign.csv");
    args.extend([
        "--from",
        shard1.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let o = Command::new(env!("CARGO_BIN_EXE_tsd"))
        .args(&args)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("tsd merge"));
}
