//! The one place where the text spellings of the model's enums are written: `smooth | iso |
//! file:PATH` for [`RoadKind`], `wilson | newmark` for [`Integrator`], `3 | 5` for
//! [`SensorLayout`]. The CLI (`tsd`) and the FMU's String/Integer parameters both parse and
//! print through these.

use super::params::{Integrator, RoadKind, SensorLayout};
use std::path::Path;

/// Why a road text is not a [`RoadKind`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoadSpellingError {
    /// Not `smooth`, `iso` or `file:PATH` with a non-empty PATH.
    Unknown,
    /// `file:PATH` with a relative PATH and no base directory to resolve it against.
    RelativeWithoutBase,
}

impl RoadKind {
    /// What [`RoadKind::parse`] accepts, for error messages.
    pub const SPELLINGS: &'static str = "smooth, iso or file:PATH";

    /// Parses `smooth`, `iso` or `file:PATH`. A relative PATH is joined to `base` (the CLI's
    /// current directory, the FMU's resources folder); without a `base` it is an error.
    ///
    /// ```
    /// use fmu::model::{spellings::RoadSpellingError, RoadKind};
    /// use std::path::Path;
    /// assert_eq!(RoadKind::parse("iso", None), Ok(RoadKind::Iso));
    /// assert_eq!(
    ///     RoadKind::parse("file:a.csv", Some(Path::new("/r"))),
    ///     Ok(RoadKind::File("/r/a.csv".into()))
    /// );
    /// assert_eq!(
    ///     RoadKind::parse("file:a.csv", None),
    ///     Err(RoadSpellingError::RelativeWithoutBase)
    /// );
    /// assert_eq!(RoadKind::parse("gravel", None), Err(RoadSpellingError::Unknown));
    /// assert_eq!(RoadKind::File("/r/a.csv".into()).spelling(), "file:/r/a.csv");
    /// ```
    pub fn parse(text: &str, base: Option<&Path>) -> Result<RoadKind, RoadSpellingError> {
        match text {
            "smooth" => Ok(RoadKind::Smooth),
            "iso" => Ok(RoadKind::Iso),
            _ => {
                let path = text
                    .strip_prefix("file:")
                    .filter(|p| !p.is_empty())
                    .ok_or(RoadSpellingError::Unknown)?;
                let path = Path::new(path);
                if path.is_absolute() {
                    Ok(RoadKind::File(path.to_path_buf()))
                } else {
                    base.map(|b| RoadKind::File(b.join(path)))
                        .ok_or(RoadSpellingError::RelativeWithoutBase)
                }
            }
        }
    }

    /// The text [`RoadKind::parse`] reads back.
    pub fn spelling(&self) -> String {
        match self {
            RoadKind::Smooth => "smooth".into(),
            RoadKind::Iso => "iso".into(),
            RoadKind::File(p) => format!("file:{}", p.display()),
        }
    }
}

impl Integrator {
    /// What [`Integrator::from_name`] accepts.
    pub const NAMES: [&'static str; 2] = ["wilson", "newmark"];

    /// `wilson` or `newmark`.
    ///
    /// ```
    /// use fmu::model::Integrator;
    /// assert_eq!(Integrator::from_name("newmark"), Some(Integrator::Newmark));
    /// assert_eq!(Integrator::Wilson.name(), "wilson");
    /// assert_eq!(Integrator::from_name("euler"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Integrator> {
        match name {
            "wilson" => Some(Integrator::Wilson),
            "newmark" => Some(Integrator::Newmark),
            _ => None,
        }
    }

    /// The name [`Integrator::from_name`] reads back.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Wilson => "wilson",
            Integrator::Newmark => "newmark",
        }
    }
}

impl SensorLayout {
    /// What [`SensorLayout::from_count`] accepts.
    pub const COUNTS: &'static str = "3 or 5";

    /// The layout with `n` sensors (3 or 5).
    ///
    /// ```
    /// use fmu::model::SensorLayout;
    /// assert_eq!(SensorLayout::from_count(5), Some(SensorLayout::Five));
    /// assert_eq!(SensorLayout::from_count(4), None);
    /// assert_eq!(SensorLayout::from_count(3).map(SensorLayout::count), Some(3));
    /// ```
    pub fn from_count(n: i64) -> Option<SensorLayout> {
        match n {
            3 => Some(SensorLayout::Three),
            5 => Some(SensorLayout::Five),
            _ => None,
        }
    }
}
