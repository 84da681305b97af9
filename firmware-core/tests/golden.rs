//! The committed golden vectors still produce the committed output-stream hashes (the same
//! hashes the QEMU firmware must print: `cargo xtask qemu`).
use firmware_core::golden::{hash_text, Golden};

#[test]
fn golden_vectors_give_the_committed_hashes() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden");
    for name in ["engine5", "crossing5", "crossing3"] {
        let bytes = std::fs::read(dir.join(format!("{name}.bin"))).unwrap();
        let g = Golden::parse(&bytes).unwrap();
        assert!(g.len() > 2000);
        let want = std::fs::read_to_string(dir.join(format!("{name}.hashes"))).unwrap();
        assert_eq!(
            hash_text(&bytes).unwrap(),
            want,
            "{name}: regenerate with `cargo xtask golden` if intended"
        );
    }
}

/// The recorded engine crossing (damage 0.3, SNR 75 dB, 5 sensors) honours the frame contract:
/// continuous sequence and odometer, readings in range, and the measured pitch removes the
/// pitch from the curvature (same sign conventions as the engine's reading model).
#[test]
fn engine_crossing_follows_the_frame_contract() {
    use firmware_core::{status, Indicator, Processor};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden/engine5.bin");
    let bytes = std::fs::read(path).unwrap();
    let g = Golden::parse(&bytes).unwrap();
    let mut p = Processor::new(&g.config()).unwrap();
    let outs: Vec<_> = g.frames().map(|f| p.push(&f)).collect();
    let bad = status::DROPPED | status::INVALID_INPUT | status::SATURATED;
    assert!(outs.iter().all(|o| o.status & bad == 0));
    assert!(outs
        .iter()
        .skip(1)
        .all(|o| o.status & status::RESTARTED == 0));
    // 20 m/s at 1 kHz: valid after one (50 frames) and two (100 frames) spacings.
    assert_eq!(
        outs.iter()
            .filter(|o| o.is_valid(Indicator::Curvature))
            .count(),
        outs.len() - 50
    );
    assert_eq!(
        outs.iter()
            .filter(|o| o.is_valid(Indicator::Kurtosis))
            .count(),
        outs.len() - 100
    );
    let peak = |i| outs.iter().map(|o| o.raw_m(i).abs()).fold(0.0, f64::max);
    let (c, cnp) = (
        peak(Indicator::Curvature),
        peak(Indicator::CurvatureNoPitch),
    );
    assert!(
        cnp < 0.2 * c,
        "pitch removal: curvature peak {c} m, without pitch {cnp} m"
    );
    let travelled = outs.last().unwrap().travelled_m();
    assert!(
        (travelled - 20.0 * (outs.len() - 1) as f64 / 1000.0).abs() < 1e-3,
        "{travelled} m"
    );
}
