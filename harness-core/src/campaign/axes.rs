//! The grid's swept axes, declared once: [`AXES`].
//!
//! A row names the axis's column (in the campaign CSV and in the studies' tables), the
//! [`Condition`] field it lives in, its unit, how its value is written as a CSV field and
//! read back, and how it sets a crossing's parameters. From the table come
//! [`Grid::crossing_params`](super::Grid::crossing_params), the condition columns of the
//! campaign CSV ([`super::csv_header`], [`super::csv_row`]), [`read_condition`] (the
//! detectability study's parser) and the studies' condition columns ([`axis_columns`]).
//!
//! A new swept parameter is a [`Condition`] field (and its default), one row here and one
//! entry in [`axis_columns`] (the compiler counts them).

use super::{youngs_factor, Condition};
use fmu::model::{Noise, Params, SensorLayout};
use report::csv::{self as csvw, column, Column};

/// One swept parameter of the campaign grid.
pub struct Axis {
    /// The column in the campaign CSV and in the studies' tables.
    pub column: &'static str,
    /// The [`Condition`] field holding the value (`noise` holds two axes: an SNR or a
    /// standard deviation).
    pub field: &'static str,
    /// Unit of the value ("" for a count or a ratio).
    pub unit: &'static str,
    /// The condition's value as a CSV field (floats round-trip).
    pub text: fn(&Condition) -> String,
    /// Reads a field written by `text` back into a condition; `None` if it is not one.
    pub parse: fn(&mut Condition, &str) -> Option<()>,
    /// Sets the condition's value in a crossing's parameters (the grid's base with the
    /// crossing's damage and seed).
    pub apply: fn(&Condition, &mut Params),
}

/// The axes, in column order (the campaign CSV puts the first `LEADING_AXES` (4)
/// before its comparisons and the others after them).
pub const AXES: [Axis; 6] = [
    Axis {
        column: "sensors",
        field: "sensors",
        unit: "",
        text: |c| c.sensors.count().to_string(),
        parse: |c, s| {
            c.sensors = SensorLayout::from_count(s.parse().ok()?)?;
            Some(())
        },
        apply: |c, p| p.sensors = c.sensors,
    },
    Axis {
        column: "speed",
        field: "speed",
        unit: "m/s",
        text: |c| csvw::float(c.speed),
        parse: |c, s| {
            c.speed = s.parse().ok()?;
            Some(())
        },
        apply: |c, p| p.speed = c.speed,
    },
    Axis {
        column: "snr",
        field: "noise",
        unit: "dB",
        text: |c| match c.noise {
            Noise::SnrDb(v) => csvw::float(v),
            _ => "none".to_owned(),
        },
        parse: |c, s| {
            if s != "none" {
                c.noise = Noise::SnrDb(s.parse().ok()?);
            }
            Some(())
        },
        apply: |c, p| p.noise = c.noise,
    },
    Axis {
        column: "noise_std",
        field: "noise",
        unit: "m",
        text: |c| match c.noise {
            Noise::Std(v) => csvw::float(v),
            _ => String::new(),
        },
        parse: |c, s| {
            if !s.is_empty() {
                // Not both an SNR and a standard deviation.
                if let Noise::SnrDb(_) = c.noise {
                    return None;
                }
                c.noise = Noise::Std(s.parse().ok()?);
            }
            Some(())
        },
        apply: |c, p| p.noise = c.noise,
    },
    Axis {
        column: "crack_position",
        field: "crack_position",
        unit: "m",
        text: |c| csvw::float(c.crack_position),
        parse: |c, s| {
            c.crack_position = s.parse().ok()?;
            Some(())
        },
        apply: |c, p| p.crack_position = c.crack_position,
    },
    Axis {
        column: "youngs_sigma",
        field: "youngs_sigma",
        unit: "",
        text: |c| csvw::float(c.youngs_sigma),
        parse: |c, s| {
            c.youngs_sigma = s.parse().ok()?;
            Some(())
        },
        // E / E0 of the crossing's own seed; exactly 1 (the base's E) for sigma 0.
        apply: |c, p| p.youngs_modulus *= youngs_factor(p.seed, c.youngs_sigma),
    },
];

/// The axis of a column.
pub fn axis(column: &str) -> Option<&'static Axis> {
    AXES.iter().find(|a| a.column == column)
}

/// A table row that has a grid condition: a campaign row, a study's cell.
pub trait HasCondition {
    fn condition(&self) -> &Condition;
}

impl HasCondition for Condition {
    fn condition(&self) -> &Condition {
        self
    }
}

/// The column of axis `I` for rows of `T`.
const fn axis_column<T: HasCondition, const I: usize>() -> Column<T> {
    column(AXES[I].column, |r: &T| (AXES[I].text)(r.condition()))
}

/// One [`report::csv`] column per axis, in [`AXES`] order, for any row with a condition.
pub const fn axis_columns<T: HasCondition>() -> [Column<T>; AXES.len()] {
    [
        axis_column::<T, 0>(),
        axis_column::<T, 1>(),
        axis_column::<T, 2>(),
        axis_column::<T, 3>(),
        axis_column::<T, 4>(),
        axis_column::<T, 5>(),
    ]
}

/// The condition a CSV line's fields describe, read over `start` (the value of an axis whose
/// column `field` does not give). `field(column)` is the line's field of a column, if any.
/// Errors name the column whose field is no value of its axis.
pub fn read_condition<'a>(
    start: Condition,
    field: impl Fn(&str) -> Option<&'a str>,
) -> Result<Condition, &'static str> {
    let mut c = start;
    for a in &AXES {
        if let Some(s) = field(a.column) {
            (a.parse)(&mut c, s).ok_or(a.column)?;
        }
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn conditions() -> Vec<Condition> {
        let mut v = Vec::new();
        for sensors in [SensorLayout::Three, SensorLayout::Five] {
            for noise in [Noise::None, Noise::SnrDb(75.0), Noise::Std(1e-6)] {
                v.push(Condition {
                    sensors,
                    speed: 12.5,
                    noise,
                    crack_position: 5.0,
                    youngs_sigma: 0.01,
                });
            }
        }
        v
    }

    #[test]
    fn every_condition_field_has_an_axis_and_every_axis_a_field() {
        // The fields as Debug names them: `Condition { sensors: Five, speed: 20.0, ... }`.
        let debug = format!("{:?}", Condition::default());
        let fields: Vec<&str> = debug
            .split([',', '{'])
            .skip(1)
            .filter_map(|f| f.split(':').next())
            .map(str::trim)
            .collect();
        let mut declared: Vec<&str> = AXES.iter().map(|a| a.field).collect();
        declared.dedup();
        assert_eq!(fields, declared);
        assert!(AXES.iter().all(|a| axis(a.column).is_some()));
    }

    #[test]
    fn each_field_reads_back_into_the_condition_it_was_written_from() {
        for c in conditions() {
            let texts: Vec<(&str, String)> =
                AXES.iter().map(|a| (a.column, (a.text)(&c))).collect();
            let field = |col: &str| {
                texts
                    .iter()
                    .find(|(n, _)| *n == col)
                    .map(|(_, t)| t.as_str())
            };
            assert_eq!(read_condition(Condition::default(), field), Ok(c));
        }
        let bad = read_condition(Condition::default(), |col| {
            (col == "sensors").then_some("4")
        });
        assert_eq!(bad, Err("sensors"));
    }

    #[test]
    fn each_axis_sets_its_parameter() {
        let c = Condition {
            youngs_sigma: 0.0,
            ..conditions()[5]
        };
        let mut p = Params::default();
        for a in &AXES {
            (a.apply)(&c, &mut p);
        }
        assert_eq!(
            (p.sensors, p.speed, p.noise, p.crack_position),
            (c.sensors, c.speed, c.noise, c.crack_position)
        );
        assert_eq!(p.youngs_modulus, Params::default().youngs_modulus);
    }
}
