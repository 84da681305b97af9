//! The FMU's parameters: firmware-core's [`Config`] (every field under its Rust name), which
//! filtered value the `*_filtered` outputs carry ([`FilterVariant`]; only that variant is run) and which indicators are
//! computed ([`Parameters::indicators`]). Start values are the paper scenario as the
//! `tsd` harness runs it ([`Parameters::default`]).

use firmware_core::{Channels, Config, ConfigError, FilterVariant, Indicator, ShiftMode};
use std::fmt;

/// A parameter value outside its allowed values. Displays as one line naming the variable:
/// `sensor_spacing_m = 0: must be in [0.1, 10] m`.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterError {
    /// The variable.
    pub name: &'static str,
    /// The value as given (strings quoted).
    pub value: String,
    /// The allowed values.
    pub allowed: String,
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.name, self.value, self.allowed)
    }
}

impl std::error::Error for ParameterError {}

impl From<ConfigError> for ParameterError {
    /// firmware-core's message: it names the field (= the variable) and its range.
    fn from(e: ConfigError) -> Self {
        ParameterError {
            name: e.field.name(),
            value: format!("{}", e.value),
            allowed: e.allowed.to_string(),
        }
    }
}

/// Every parameter of the FMU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameters {
    /// firmware-core's configuration, field by field one parameter each.
    pub config: Config,
    /// The `filter` parameter.
    pub filter: FilterVariant,
    /// The `indicators` parameter: bit `i` set = [`Indicator::ALL`]`[i]` is computed.
    pub indicators: u8,
}

impl Default for Parameters {
    /// The paper scenario as the harness runs it: [`Config::for_sensors`] of 5 sensors 1 m
    /// apart, 1 kHz, 1 um / 1e-8 rad / 1 um resolutions, speeds up to the bridge model's
    /// 100 m/s limit; every indicator, the Q31 filter. (host-harness tests that `config`
    /// equals its configuration of the default crossing, field by field.)
    fn default() -> Self {
        Parameters {
            config: Config::for_sensors(5, 1.0, 1e-3, 1e-6, 1e-8, 1e-6, 100.0),
            filter: FilterVariant::Q31,
            indicators: ALL_INDICATORS,
        }
    }
}

/// Mask of every indicator.
pub const ALL_INDICATORS: u8 = (1 << Indicator::ALL.len()) - 1;

impl Parameters {
    /// The firmware channels to run: the selected indicators in the selected variant.
    pub fn channels(&self) -> Channels {
        let selected: Vec<Indicator> = Indicator::ALL
            .into_iter()
            .filter(|&i| self.indicators & (1 << i as u8) != 0)
            .collect();
        Channels::new(&[self.filter], &selected)
    }

    /// Cross-field validity: firmware-core's [`Config::validate`] (its message names the
    /// field and range), and at least one selected indicator the layout can compute (the
    /// kurtosis, eq. 14, reads five sensors: with `sensor_count = 3` it stays 0).
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.config.validate()?;
        let kurtosis = 1u8 << Indicator::Kurtosis as u8;
        if self.config.sensor_count == 3 && self.indicators == kurtosis {
            return Err(ParameterError {
                name: "indicators",
                value: format!("\"{}\"", self.indicators_text()),
                allowed: "the kurtosis needs sensor_count = 5, but sensor_count = 3: with three \
                          sensors select curvature and/or curvature_no_pitch"
                    .into(),
            });
        }
        Ok(())
    }

    /// The `shift_mode` text (`distance` / `fixed_frames`; a value no setter can produce
    /// shows as its number).
    pub fn shift_mode_name(&self) -> String {
        match ShiftMode::from_u32(self.config.shift_mode) {
            Some(m) => m.name().to_string(),
            None => self.config.shift_mode.to_string(),
        }
    }

    /// Sets `shift_mode` from its text.
    pub fn set_shift_mode(&mut self, text: &str) -> Result<(), ParameterError> {
        let mode = ShiftMode::from_name(text).ok_or_else(|| ParameterError {
            name: "shift_mode",
            value: format!("\"{text}\""),
            allowed: SHIFT_MODE_ALLOWED.into(),
        })?;
        self.config.shift_mode = mode as u32;
        Ok(())
    }

    /// Sets `filter` from its text.
    pub fn set_filter(&mut self, text: &str) -> Result<(), ParameterError> {
        self.filter = FilterVariant::from_name(text).ok_or_else(|| ParameterError {
            name: "filter",
            value: format!("\"{text}\""),
            allowed: FILTER_ALLOWED.into(),
        })?;
        Ok(())
    }

    /// The `indicators` text: the selected [`Indicator::name`]s, comma-separated, in
    /// [`Indicator::ALL`] order.
    pub fn indicators_text(&self) -> String {
        Indicator::ALL
            .into_iter()
            .filter(|&i| self.indicators & (1 << i as u8) != 0)
            .map(Indicator::name)
            .collect::<Vec<_>>()
            .join(",")
    }

    /// Sets `indicators` from its text: one or more indicator names, comma-separated (any
    /// order, spaces around names ignored).
    pub fn set_indicators(&mut self, text: &str) -> Result<(), ParameterError> {
        let error = || ParameterError {
            name: "indicators",
            value: format!("\"{text}\""),
            allowed: INDICATORS_ALLOWED.into(),
        };
        let mut mask = 0u8;
        for part in text.split(',') {
            let i = Indicator::from_name(part.trim()).ok_or_else(error)?;
            mask |= 1 << i as u8;
        }
        self.indicators = mask;
        Ok(())
    }
}

/// The allowed values of `shift_mode`.
pub const SHIFT_MODE_ALLOWED: &str =
    "must be \"distance\" (distance-indexed shift) or \"fixed_frames\" (fixed frame count)";
/// The allowed values of `filter`.
pub const FILTER_ALLOWED: &str = "must be \"q31\" (fixed point) or \"f32\"";
/// The allowed values of `indicators`.
pub const INDICATORS_ALLOWED: &str = "must be a comma-separated list of one or more of \
                                      curvature, curvature_no_pitch, kurtosis";

#[cfg(test)]
mod tests {
    use super::*;
    use firmware_core::FilterVariant;

    #[test]
    fn text_parameters_round_trip_and_name_themselves() {
        let mut p = Parameters::default();
        assert_eq!(p.indicators_text(), "curvature,curvature_no_pitch,kurtosis");
        assert_eq!(
            p.channels(),
            Channels::new(&[FilterVariant::Q31], &Indicator::ALL)
        );
        p.set_indicators(" kurtosis ,curvature").unwrap();
        assert_eq!(p.indicators_text(), "curvature,kurtosis");
        assert_eq!(
            p.channels(),
            Channels::new(
                &[FilterVariant::Q31],
                &[Indicator::Curvature, Indicator::Kurtosis]
            )
        );
        let e = p.set_indicators("").unwrap_err();
        assert_eq!(e.name, "indicators");
        assert_eq!(p.indicators_text(), "curvature,kurtosis");
        assert_eq!(
            p.set_indicators("curvature,pitch").unwrap_err().name,
            "indicators"
        );

        p.set_filter("f32").unwrap();
        assert_eq!(p.filter, FilterVariant::F32);
        assert!(p.channels().float(Indicator::Curvature));
        assert!(!p.channels().fixed(Indicator::Curvature));
        assert_eq!(
            p.set_filter("Q31").unwrap_err().to_string(),
            "filter = \"Q31\": must be \"q31\" (fixed point) or \"f32\""
        );

        assert_eq!(p.shift_mode_name(), "distance");
        p.set_shift_mode("fixed_frames").unwrap();
        assert_eq!(p.config.shift_mode, ShiftMode::FixedFrames as u32);
        assert_eq!(p.shift_mode_name(), "fixed_frames");
        assert_eq!(p.set_shift_mode("1").unwrap_err().name, "shift_mode");
    }

    #[test]
    fn kurtosis_alone_on_three_sensors_is_refused_naming_both_parameters() {
        let mut p = Parameters::default();
        p.config.sensor_count = 3;
        p.config.sensor_spacing_m = 2.0;
        assert!(
            p.validate().is_ok(),
            "all indicators: the curvatures are computed"
        );
        p.set_indicators("kurtosis").unwrap();
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.starts_with("indicators = \"kurtosis\": ") && e.contains("sensor_count = 3"),
            "{e}"
        );
        p.config.sensor_count = 5;
        p.config.sensor_spacing_m = 1.0;
        assert!(p.validate().is_ok());
    }

    #[test]
    fn cross_field_errors_are_firmware_cores_message() {
        let mut p = Parameters::default();
        assert!(p.validate().is_ok());
        p.config.sensor_spacing_m = 10.0; // 10 m * 0.05 rad = 5e5 counts > 2^17
        assert_eq!(
            p.validate().unwrap_err().to_string(),
            "pitch_max_rad = 0.05: sensor_spacing_m * pitch_max_rad must be below 2^17 sensor \
             counts"
        );
    }
}
