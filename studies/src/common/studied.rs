//! The two indicators every study reads, each on the sensor layout it needs: section 4.1's
//! curvature without pitch on the 3-sensor TSD (A, B, C at +2, 0, -2 m, as Fig. 8) and
//! section 5's kurtosis on the 5-sensor TSD (A to E at 1 m spacing). The 3-sensor TSD is the
//! 5-sensor TSD's A, C, E, so both are read from one simulated crossing
//! ([`harness_core::campaign`]).

use firmware_core::Indicator;
use fmu::model::SensorLayout;

/// One studied indicator, the layout it is read on and its names in the studies' outputs.
#[derive(Clone, Copy, Debug)]
pub struct Studied {
    pub indicator: Indicator,
    pub layout: SensorLayout,
    /// Short name in CSVs and file names.
    pub key: &'static str,
    /// Its RMS column in the campaign CSV.
    pub column: &'static str,
    /// One word for prose ("the curvature difference peaks …").
    pub word: &'static str,
    /// With its layout spelled out: report.md's headings, tables and figures.
    pub title: &'static str,
    /// With its sensor count and spacing: detectability.md and its figures.
    pub short_title: &'static str,
    /// With its sensor count: the speed adjustment's table and figures.
    pub name: &'static str,
    /// The paper's figure of its RMS per run (Fig. 12 or 15).
    pub rms_figure: u32,
}

/// The curvature without pitch ([`CURVATURE`]) and the kurtosis ([`KURTOSIS`]), in this
/// order everywhere (grid conditions, CSV rows, tables).
pub const STUDIED: [Studied; 2] = [
    Studied {
        indicator: Indicator::CurvatureNoPitch,
        layout: SensorLayout::Three,
        key: "curvature_no_pitch",
        column: "rms_curvature_no_pitch",
        word: "curvature",
        title: "time-shifted curvature without pitch (3-sensor TSD, A, B, C at 2 m spacing)",
        short_title: "curvature without pitch (3 sensors, 2 m)",
        name: "curvature without pitch (3 sensors)",
        rms_figure: 12,
    },
    Studied {
        indicator: Indicator::Kurtosis,
        layout: SensorLayout::Five,
        key: "kurtosis",
        column: "rms_kurtosis",
        word: "kurtosis",
        title: "time-shifted kurtosis (5-sensor TSD, A to E at 1 m spacing)",
        short_title: "kurtosis (5 sensors, 1 m)",
        name: "kurtosis (5 sensors)",
        rms_figure: 15,
    },
];

/// Index of the curvature without pitch (3-sensor) in [`STUDIED`].
pub const CURVATURE: usize = 0;
/// Index of the kurtosis (5-sensor) in [`STUDIED`].
pub const KURTOSIS: usize = 1;

#[cfg(test)]
mod tests {
    use super::*;
    use harness_core::campaign::csv_header;

    #[test]
    fn each_column_is_the_campaign_csvs_and_each_layout_spaced_as_titled() {
        let header: Vec<&str> = csv_header().split(',').collect();
        for s in &STUDIED {
            assert!(header.contains(&s.column), "{}", s.column);
            assert_eq!(s.column, format!("rms_{}", s.key));
            let sensors = format!("({} sensors", s.layout.count());
            assert!(s.name.contains(&sensors) && s.short_title.contains(&sensors));
            let spacing = format!(", {} m)", s.layout.spacing());
            assert!(s.short_title.ends_with(&spacing), "{}", s.short_title);
        }
        assert_eq!(STUDIED[CURVATURE].indicator, Indicator::CurvatureNoPitch);
        assert_eq!(STUDIED[KURTOSIS].indicator, Indicator::Kurtosis);
    }
}
