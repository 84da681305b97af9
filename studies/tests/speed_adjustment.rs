//! Speed profiles through the FMU's `vehicle_speed` input and the speed adjustment study:
//! - a speed-profile crossing through the FMU is bit-identical to the in-process oracle;
//! - the crossing really brakes (position and speed follow the profile) and ends with the
//!   rear axle off the bridge;
//! - the naive fixed-frame shift leaks the road into the indicators while braking, the
//!   distance-indexed one does not; at a constant 20 m/s both are the same bits.
use fmu::model::{Noise, Params, SensorLayout};
use harness_core::engine::{Engine, EngineChoice, RecordedOutputs, SpeedProfile};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use studies::speed_adjustment::{self, base_params, process, SpeedRow, CASES};

/// The FMU under test: `$TSD_TEST_FMU`, else `cargo xtask fmu` in its own target directory
/// (as tests/fmu_end_to_end.rs).
fn fmu() -> &'static Path {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        if let Some(p) = std::env::var_os("TSD_TEST_FMU") {
            return PathBuf::from(p);
        }
        let root = Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap()
            .to_path_buf();
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .current_dir(&root)
            .args(["run", "--quiet", "--release", "-p", "xtask", "--", "fmu"])
            .env(
                "CARGO_TARGET_DIR",
                root.join("target").join("host-harness-tests"),
            )
            .status()
            .expect("cargo runs");
        assert!(status.success(), "cargo xtask fmu failed");
        root.join("target").join("fmu").join("TsdBridge.fmu")
    })
}

fn braking(p: &Params) -> SpeedProfile {
    CASES[0].profile(p)
}

#[test]
fn speed_profile_through_the_fmu_equals_in_process() {
    let fmu_engine = Engine::load(&EngineChoice::Fmu(fmu().to_path_buf())).unwrap();
    let mut fmu_runner = fmu_engine.runner("speed-profile").unwrap();
    let mut oracle = Engine::InProcess.runner("oracle").unwrap();
    let base = Params {
        noise: Noise::SnrDb(75.0),
        damage: 0.1,
        seed: 5,
        track: None,
        ..base_params(2017)
    };
    for profile in [braking(&base), CASES[1].profile(&base)] {
        let record = |runner: &mut harness_core::engine::Runner<'_>| {
            let mut out = Vec::new();
            runner
                .run_profile(&base, &profile, RecordedOutputs::All, &mut |o| out.push(*o))
                .unwrap();
            out
        };
        let via_fmu = record(&mut fmu_runner);
        let in_process = record(&mut oracle);
        assert_eq!(via_fmu.len(), in_process.len());
        assert_eq!(via_fmu, in_process, "model outputs, {profile:?}");
        let a = process(&mut fmu_runner, &base, &profile).unwrap();
        let b = process(&mut oracle, &base, &profile).unwrap();
        for l in 0..2 {
            for m in 0..2 {
                assert_eq!(a[l][m].firmware, b[l][m].firmware, "firmware {l} {m}");
            }
        }
    }
    // A constant-speed crossing after the profile ones: fmi2Reset forgets the input.
    let p = Params {
        sensors: SensorLayout::Three,
        ..base.clone()
    };
    let t =
        harness_core::processing::process_crossing(&mut fmu_runner, &p, RecordedOutputs::Firmware)
            .unwrap();
    let o = harness_core::processing::process_crossing(&mut oracle, &p, RecordedOutputs::Firmware)
        .unwrap();
    assert_eq!(t.x_front, o.x_front);
    assert_eq!(t.firmware, o.firmware);
}

/// The vehicle follows the profile: x advances by speed_at(x) dt per step (the input set
/// from the position), the speed falls from 20 to 14 m/s over the bridge at -4.25 m/s^2, and
/// the crossing ends at the first sample with the rear axle off the bridge.
#[test]
fn braking_profile_moves_the_vehicle_as_specified() {
    let base = base_params(1);
    let profile = braking(&base);
    assert_eq!(profile.acceleration(), (14.0f64 * 14.0 - 400.0) / 48.0);
    assert_eq!(profile.speed_at(-5.0), 20.0);
    assert_eq!(profile.speed_at(30.0), 14.0);
    assert!((profile.speed_at(12.0) - (400.0f64 - 4.25 * 24.0).sqrt()).abs() < 1e-12);
    let mut runner = Engine::InProcess.runner("t").unwrap();
    let mut x = Vec::new();
    runner
        .run_profile(&base, &profile, RecordedOutputs::Firmware, &mut |o| {
            x.push(o.x_front)
        })
        .unwrap();
    for w in x.windows(2) {
        let step = w[1] - w[0];
        let want = profile.speed_at(w[0]) * base.dt;
        assert!((step - want).abs() < 1e-12, "{step} vs {want}");
    }
    let end = base.span + base.axle_spacing;
    assert!(x[x.len() - 1] >= end && x[x.len() - 2] < end);
    // Time on the bridge (0 .. 24 m) at constant deceleration: (v0 - v1) / |a| = 1.412 s.
    let on = x.iter().filter(|&&v| (0.0..end).contains(&v)).count() as f64 * base.dt;
    assert!((on - 6.0 / 4.25).abs() < 2e-3, "{on} s");
    // Bad profiles are named.
    let bad = SpeedProfile {
        end_speed: 0.5,
        ..profile
    };
    let e = runner
        .run_profile(&base, &bad, RecordedOutputs::Firmware, &mut |_| {})
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "speed profile end_speed = 0.5: must be in [1, 100] m/s"
    );
}

fn row(rows: &[SpeedRow], case: usize, ind: firmware_core::Indicator) -> &SpeedRow {
    rows.iter()
        .find(|r| r.case.name == CASES[case].name && r.studied.indicator == ind)
        .unwrap()
}

#[test]
fn fixed_frame_shift_leaks_the_road_while_braking() {
    use firmware_core::Indicator;
    let s = speed_adjustment::compute_runs(&Engine::InProcess, 2017, 4, 2).unwrap();
    eprintln!("{}\n{}", s.table, s.paragraph);
    for ind in [Indicator::CurvatureNoPitch, Indicator::Kurtosis] {
        // Constant 20 m/s: the fixed shift (100 / 50 frames) lands on the distance-indexed
        // one's sample, the same bits, the same numbers.
        let c = row(&s.rows, 2, ind);
        assert_eq!(c.leakage[0], c.leakage[1]);
        assert_eq!(c.damaged_mean[0], c.damaged_mean[1]);
        for case in [0, 1] {
            let r = row(&s.rows, case, ind);
            // Distance-indexed: no road left, only the bridge-response change between the
            // tracks, which also exists at constant speed; the speed change may alter it,
            // not multiply it (bound: 3x the constant-speed value).
            assert!(
                r.leakage[0] < 3.0 * c.leakage[0],
                "{ind:?} {}: distance {} vs constant {}",
                r.case.name,
                r.leakage[0],
                c.leakage[0]
            );
            // Fixed frames: the road of two different tracks, 10x and more.
            assert!(
                r.leakage[1] > 10.0 * r.leakage[0],
                "{ind:?} {}: fixed {} vs distance {}",
                r.case.name,
                r.leakage[1],
                r.leakage[0]
            );
            assert!(r.detected(0), "{ind:?} {}: 10 % not detected", r.case.name);
        }
    }
    assert!(s.table.lines().count() == 2 + s.rows.len());
    assert!(s.figures.iter().all(|f| !f.panels.is_empty()));
}
