//! A processor that runs only some filter channels gives, for those, exactly what the full
//! processor gives, and 0 / clear flags for the rest (see `Channels`).
use firmware_core::golden::Golden;
use firmware_core::{status, Channels, FilterVariant, Indicator, Output, Processor};

fn run(name: &str, channels: Channels) -> Vec<Output> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../tests/golden/{name}.bin"));
    let bytes = std::fs::read(path).unwrap();
    let g = Golden::parse(&bytes).unwrap();
    let mut p = Processor::with_channels(&g.config(), channels).unwrap();
    assert_eq!(p.channels(), channels);
    g.frames().map(|f| p.push(&f)).collect()
}

#[test]
fn default_runs_every_channel() {
    assert_eq!(Channels::default(), Channels::ALL);
    for i in Indicator::ALL {
        assert!(Channels::ALL.fixed(i) && Channels::ALL.float(i));
    }
    let c = Channels::new(&[FilterVariant::Q31], &[Indicator::Kurtosis]);
    assert!(c.fixed(Indicator::Kurtosis) && !c.float(Indicator::Kurtosis));
    assert!(!c.selected(Indicator::Curvature) && !c.selected(Indicator::CurvatureNoPitch));
}

#[test]
fn selected_channels_match_the_full_processor() {
    use Indicator::*;
    let selections = [
        Channels::new(&FilterVariant::ALL, &[CurvatureNoPitch, Kurtosis]),
        Channels::new(&[FilterVariant::Q31], &[CurvatureNoPitch, Kurtosis]),
        Channels::new(&[FilterVariant::F32], &[Curvature]),
        Channels::new(&FilterVariant::ALL, &[Kurtosis]),
        Channels::new(&FilterVariant::ALL, &[]),
    ];
    for name in ["crossing5", "engine5", "crossing3"] {
        let full = run(name, Channels::ALL);
        for ch in selections {
            let part = run(name, ch);
            let short = ch.selected(Curvature) || ch.selected(CurvatureNoPitch);
            let long = ch.selected(Kurtosis);
            // Flags of the groups not looked up are clear; the rest is identical.
            let mut mask = !0u32;
            if !short {
                mask &= !status::CURVATURE_VALID;
            }
            if !long {
                mask &= !status::KURTOSIS_VALID;
            }
            if !short || !long {
                // WARMING_UP may come from the group left out.
                mask &= !status::WARMING_UP;
            }
            if Indicator::ALL.iter().any(|&i| !ch.selected(i)) {
                // SATURATED may come from an indicator left out.
                mask &= !status::SATURATED;
            }
            for (k, (a, b)) in full.iter().zip(&part).enumerate() {
                assert_eq!(a.status & mask, b.status & mask, "{name} {ch:?} frame {k}");
                assert_eq!(
                    b.status & !mask & (status::CURVATURE_VALID | status::KURTOSIS_VALID),
                    0
                );
                assert_eq!((a.seq, a.travelled_counts), (b.seq, b.travelled_counts));
                for i in Indicator::ALL {
                    let u = i as usize;
                    let raw = if ch.selected(i) { a.raw_q14[u] } else { 0 };
                    assert_eq!(b.raw_q14[u], raw, "{name} {ch:?} frame {k} {i:?}");
                    let fixed = if ch.fixed(i) {
                        a.filtered_fixed_q14[u]
                    } else {
                        0
                    };
                    assert_eq!(b.filtered_fixed_q14[u], fixed, "{name} {ch:?} {k} {i:?}");
                    let float = if ch.float(i) {
                        a.filtered_float_m[u]
                    } else {
                        0.0
                    };
                    assert_eq!(
                        b.filtered_float_m[u].to_bits(),
                        float.to_bits(),
                        "{name} {ch:?} {k} {i:?}"
                    );
                }
            }
        }
    }
}
