//! The value parsers of `tsd`'s options: each checks only the form of a value (a number,
//! one of the listed words) and names the accepted form in its message; ranges are the
//! model's (`Params::validate`).

use firmware_core::FilterVariant;
use fmu::model::{Integrator, Range, RoadClass, RoadKind, SensorLayout};
use harness_core::campaign::Shard;

/// An integer model parameter: any integer is taken (values outside `range` are refused by
/// `Params::validate`, naming the option), one that does not fit the type (a negative count
/// or seed) is refused here with `range`'s allowed values.
pub(super) fn integer_in<T: TryFrom<u64>>(
    range: Range,
) -> impl Fn(&str) -> Result<T, String> + Clone {
    move |s| {
        let v: i128 = s
            .trim()
            .parse()
            .map_err(|_| format!("expected an integer; {}", range.allowed()))?;
        u64::try_from(v)
            .ok()
            .and_then(|v| T::try_from(v).ok())
            .ok_or_else(|| range.allowed())
    }
}

pub(super) fn parse_f64(s: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .map_err(|_| "expected a number, e.g. 0.3 or 1e-6".to_owned())
}

pub(super) fn parse_u64(s: &str) -> Result<u64, String> {
    s.trim()
        .parse::<u64>()
        .map_err(|_| format!("expected an integer in [0, {}]", u64::MAX))
}

pub(super) fn parse_odometer_offset(s: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    harness_core::recording::check_odometer_offset(v)?;
    Ok(v)
}

pub(super) fn parse_odometer_scale(s: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    harness_core::recording::check_odometer_scale(v)?;
    Ok(v)
}

pub(super) fn parse_u32(s: &str) -> Result<u32, String> {
    s.parse()
        .map_err(|_| "expected a whole number in [0, 4294967295]".to_string())
}

pub(super) fn parse_count(s: &str) -> Result<usize, String> {
    s.trim()
        .parse::<usize>()
        .map_err(|_| "expected a non-negative integer".to_owned())
}

pub(super) fn parse_positive_count(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err("expected an integer >= 1".to_owned()),
    }
}

/// `--track`: `None` draws the track per crossing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TrackChoice(pub Option<usize>);

pub(super) fn parse_track(s: &str) -> Result<TrackChoice, String> {
    match s.trim().parse::<i64>() {
        Ok(-1) => Ok(TrackChoice(None)),
        Ok(n) if n >= 0 => Ok(TrackChoice(Some(n as usize))),
        _ => Err("expected -1 (draw the track) or a track index >= 0".to_owned()),
    }
}

pub(super) fn parse_road(s: &str) -> Result<RoadKind, String> {
    // A relative file is relative to the current directory, made absolute: the FMU would
    // otherwise look for it inside its own resources/.
    let cwd = std::env::current_dir().ok();
    RoadKind::parse(s, Some(cwd.as_deref().unwrap_or(std::path::Path::new("."))))
        .map_err(|_| format!("expected {}", RoadKind::SPELLINGS))
}

pub(super) fn parse_road_class(s: &str) -> Result<RoadClass, String> {
    RoadClass::from_name(s)
        .ok_or_else(|| format!("expected one of {}", RoadClass::NAMES.join(", ")))
}

pub(super) fn parse_sensors(s: &str) -> Result<SensorLayout, String> {
    s.trim()
        .parse::<i64>()
        .ok()
        .and_then(SensorLayout::from_count)
        .ok_or_else(|| format!("expected {}", SensorLayout::COUNTS))
}

pub(super) fn parse_filter(s: &str) -> Result<FilterVariant, String> {
    FilterVariant::from_name(s.trim()).ok_or_else(|| {
        format!(
            "expected {}",
            FilterVariant::ALL.map(FilterVariant::name).join(" or ")
        )
    })
}

pub(super) fn parse_integrator(s: &str) -> Result<Integrator, String> {
    Integrator::from_name(s).ok_or_else(|| format!("expected {}", Integrator::NAMES.join(" or ")))
}

/// A comma-separated list of numbers (a newtype so clap treats it as one value).
#[derive(Clone, Debug, PartialEq)]
pub struct F64List(pub Vec<f64>);
/// A comma-separated list of SNRs in dB, `None` = no noise.
#[derive(Clone, Debug, PartialEq)]
pub struct SnrList(pub Vec<Option<f64>>);
/// A comma-separated list of sensor layouts.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorsList(pub Vec<SensorLayout>);

pub(super) fn parse_list<T>(
    s: &str,
    item: fn(&str) -> Result<T, String>,
) -> Result<Vec<T>, String> {
    let v = s
        .split(',')
        .map(|x| item(x.trim()).map_err(|e| format!("item '{}': {e}", x.trim())))
        .collect::<Result<Vec<T>, String>>()?;
    if v.is_empty() {
        return Err("expected a comma-separated list".into());
    }
    Ok(v)
}

pub(super) fn parse_f64_list(s: &str) -> Result<F64List, String> {
    parse_list(s, parse_f64).map(F64List)
}

pub(super) fn parse_snr_list(s: &str) -> Result<SnrList, String> {
    parse_list(s, |x| {
        if x == "none" {
            Ok(None)
        } else {
            parse_f64(x)
                .map(Some)
                .map_err(|_| "expected a number (dB) or none".into())
        }
    })
    .map(SnrList)
}

pub(super) fn parse_sensors_list(s: &str) -> Result<SensorsList, String> {
    parse_list(s, parse_sensors).map(SensorsList)
}

pub(super) fn parse_shard(s: &str) -> Result<Shard, String> {
    let err = || "expected K/N with 1 <= K <= N, e.g. 3/8".to_owned();
    let (k, n) = s.split_once('/').ok_or_else(err)?;
    let (index, count) = (
        k.trim().parse::<usize>().map_err(|_| err())?,
        n.trim().parse::<usize>().map_err(|_| err())?,
    );
    if index == 0 || index > count {
        return Err(err());
    }
    Ok(Shard { index, count })
}
