//! `target/fmu/indicator_placement.json`: where the harness places each indicator sample on
//! the bridge, per sensor layout, written next to the FMUs for scripts that couple them by
//! hand (`examples/couple_fmus.py`). The numbers are `harness_core::processing`'s
//! (`indicator_offset`, `indicator_half_span`: the reference point `Indicator::offset_spacings`
//! processor spacings from sensor 1), the ones `tsd paper` and `tsd compare` use.
use crate::util::{self, Result};
use firmware_core::Indicator;
use fmu::model::SensorLayout;
use harness_core::processing::{indicator_half_span, indicator_offset};
use std::path::PathBuf;

/// The file, always `<workspace>/target/fmu/indicator_placement.json`.
pub fn placement_path() -> PathBuf {
    util::root().join("target/fmu/indicator_placement.json")
}

/// The JSON text: per layout (keyed by its sensor count) the sensor offsets from the CG and,
/// for each indicator the layout gives (the FMU measures the pitch), the offset of its
/// reference point from the CG and half the road length a sample spans, m, forward positive.
pub fn json() -> String {
    let mut layouts = Vec::new();
    for layout in [SensorLayout::Three, SensorLayout::Five] {
        let n = layout.count();
        let offsets: Vec<String> = layout.offsets().iter().map(|o| format!("{o:?}")).collect();
        let mut fields = vec![format!("\"sensor_offsets_m\": [{}]", offsets.join(", "))];
        for indicator in Indicator::ALL.into_iter().filter(|i| i.available(n, true)) {
            fields.push(format!(
                "\"{}\": {{\"offset_from_cg_m\": {:?}, \"half_span_m\": {:?}}}",
                indicator.name(),
                indicator_offset(layout, indicator),
                indicator_half_span(layout, indicator)
            ));
        }
        layouts.push(format!(
            "    \"{n}\": {{\n      {}\n    }}",
            fields.join(",\n      ")
        ));
    }
    format!(
        "{{\n  \"about\": \"indicator reference points, m from the vehicle's CG (forward positive), per sensor count; a filtered sample belongs to the frame round(filter_group_delay / 1 ms) earlier\",\n  \"layouts\": {{\n{}\n  }}\n}}\n",
        layouts.join(",\n")
    )
}

/// Writes [`placement_path`].
pub fn write() -> Result {
    let out = placement_path();
    std::fs::write(&out, json()).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    eprintln!("xtask fmu: {}", out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_layouts_as_the_harness_places_them() {
        let text = json();
        // 5 sensors at +2 … -2: the kurtosis under D, 1 m behind the CG; the curvatures
        // between B and C, 0.5 m ahead of it.
        assert!(text.contains("\"sensor_offsets_m\": [2.0, 1.0, 0.0, -1.0, -2.0]"));
        assert!(text.contains("\"kurtosis\": {\"offset_from_cg_m\": -1.0, \"half_span_m\": 1.0}"));
        assert!(text
            .contains("\"curvature_no_pitch\": {\"offset_from_cg_m\": 0.5, \"half_span_m\": 0.5}"));
        // 3 sensors give no kurtosis.
        assert_eq!(text.matches("\"kurtosis\"").count(), 1);
    }
}
