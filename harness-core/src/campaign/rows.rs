//! The campaign CSV: one row per crossing, its columns a [`report::csv`] table.

use super::axes::{axis_columns, HasCondition};
use super::{youngs_factor, Condition, Row};
use report::csv::{self as csvw, column, Column};
use std::sync::LazyLock;

impl HasCondition for Row {
    fn condition(&self) -> &Condition {
        &self.condition
    }
}

/// The [`AXES`](super::AXES) written before the crossing's run, seeds and comparisons (the
/// file's first columns); the other axes follow the comparisons, in table order.
pub(super) const LEADING_AXES: usize = 4;

/// A comparison's value of indicator `I` ([`super::INDICATORS`] order), empty where absent.
fn rms<const I: usize>(r: &Row) -> String {
    csvw::opt_float(r.comparison[I].map(|c| c.rms))
}

fn peak_x<const I: usize>(r: &Row) -> String {
    csvw::opt_float(r.comparison[I].map(|c| c.peak_x))
}

/// The columns: the crossing's index, the leading axes, run, damage, seeds, per indicator the
/// RMS and the peak position, the other axes, then E / E0 of the crossing and of its reference
/// ([`youngs_factor`]).
fn columns() -> Vec<Column<Row>> {
    let mut axes = axis_columns::<Row>().into_iter();
    let mut c = vec![column("index", |r: &Row| r.index.to_string())];
    c.extend(axes.by_ref().take(LEADING_AXES));
    c.extend([
        column("run", |r: &Row| r.run.to_string()),
        column("damage", |r| csvw::float(r.damage)),
        column("seed", |r| r.seed.to_string()),
        column("reference_seed", |r| r.reference_seed.to_string()),
        column("rms_curvature", rms::<0>),
        column("rms_curvature_no_pitch", rms::<1>),
        column("rms_kurtosis", rms::<2>),
        column("peak_x_curvature", peak_x::<0>),
        column("peak_x_curvature_no_pitch", peak_x::<1>),
        column("peak_x_kurtosis", peak_x::<2>),
    ]);
    c.extend(axes);
    c.extend([
        column("youngs_factor", |r: &Row| {
            csvw::float(youngs_factor(r.seed, r.condition.youngs_sigma))
        }),
        column("reference_youngs_factor", |r| {
            csvw::float(youngs_factor(r.reference_seed, r.condition.youngs_sigma))
        }),
    ]);
    c
}

static COLUMNS: LazyLock<Vec<Column<Row>>> = LazyLock::new(columns);

static HEADER: LazyLock<String> = LazyLock::new(|| {
    let names: Vec<&str> = COLUMNS.iter().map(|c| c.name).collect();
    names.join(",")
});

/// The campaign CSV header (no newline): the column names.
pub fn csv_header() -> &'static str {
    &HEADER
}

/// One CSV line (no newline). Floats round-trip; empty fields where an indicator is absent.
/// Header and line are those [`report::csv::write`] writes for the same columns.
pub fn csv_row(r: &Row) -> String {
    let fields: Vec<String> = COLUMNS.iter().map(|c| (c.value)(r)).collect();
    fields.join(",")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::AXES;
    use crate::processing::Comparison;
    use fmu::model::{Noise, SensorLayout};

    /// The header is a contract (shards, merged files and `tsd detectability --from` compare
    /// it): pinned here.
    const PINNED: &str = "index,sensors,speed,snr,noise_std,run,damage,seed,reference_seed,\
rms_curvature,rms_curvature_no_pitch,rms_kurtosis,peak_x_curvature,peak_x_curvature_no_pitch,\
peak_x_kurtosis,crack_position,youngs_sigma,youngs_factor,reference_youngs_factor";

    fn row(noise: Noise, kurtosis: bool) -> Row {
        let c = Comparison {
            rms: 1.25e-5,
            peak_x: 13.4,
            samples: 10,
        };
        Row {
            index: 7,
            condition: Condition {
                sensors: SensorLayout::Three,
                speed: 15.0,
                noise,
                crack_position: 5.0,
                youngs_sigma: 0.01,
            },
            run: 2,
            level: 1,
            damage: 0.1,
            seed: 12345,
            reference_seed: 678,
            comparison: [Some(c), Some(c), kurtosis.then_some(c)],
        }
    }

    #[test]
    fn header_is_pinned_and_holds_every_axis_in_table_order() {
        assert_eq!(csv_header(), PINNED);
        let names: Vec<&str> = csv_header().split(',').collect();
        let at: Vec<usize> = AXES
            .iter()
            .map(|a| names.iter().position(|&n| n == a.column).unwrap())
            .collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{at:?}");
        assert!(names[at[LEADING_AXES - 1] + 1] == "run" && names[at[LEADING_AXES]] != "run");
    }

    #[test]
    fn rows_are_report_csv_and_their_axis_fields_the_tables() {
        let rows = [
            row(Noise::SnrDb(75.0), false),
            row(Noise::Std(1e-6), true),
            row(Noise::None, true),
        ];
        let mut text = format!("{}\n", csv_header());
        for r in &rows {
            text.push_str(&csv_row(r));
            text.push('\n');
        }
        assert_eq!(text, csvw::write(&columns(), &rows));
        let factor = |seed| csvw::float(youngs_factor(seed, 0.01));
        assert_eq!(
            csv_row(&rows[0]),
            format!(
                "7,3,15.0,75.0,,2,0.1,12345,678,1.25e-5,1.25e-5,,13.4,13.4,,5.0,0.01,{},{}",
                factor(12345),
                factor(678)
            )
        );
        let names: Vec<&str> = csv_header().split(',').collect();
        for r in &rows {
            let line = csv_row(r);
            let fields: Vec<&str> = line.split(',').collect();
            for a in &AXES {
                let i = names.iter().position(|&n| n == a.column).unwrap();
                assert_eq!(fields[i], (a.text)(&r.condition), "{}", a.column);
            }
        }
    }
}
