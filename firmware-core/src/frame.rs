//! Acquisition types: the [`Frame`] the sensor interrupt produces, the SPSC [`FrameQueue`]
//! between interrupt and main loop, and the per-frame [`Output`] with its [`status`] flags.
#![forbid(unsafe_code)]

/// Sensor slots in a frame (the 5-sensor layout; the 3-sensor layout leaves slots 3, 4 at 0).
pub const MAX_SENSORS: usize = 5;

/// Number of indicators (array length in [`Output`]).
pub const INDICATORS: usize = 3;

/// Reading code a sensor reports when it has no valid measurement (also accepted for pitch).
pub const SENSOR_INVALID: i32 = i32::MIN;

/// One acquisition frame (every 1 ms by default). `#[repr(C)]`: the C API's `TsdFrame`.
///
/// A 3-sensor frame uses slots 0..3 (slots 3, 4 stay 0). A reading outside the configured
/// range, or [`SENSOR_INVALID`], makes the processor reject the whole frame: the outputs hold
/// and the frame counts as missing.
///
/// ```rust
/// use firmware_core::frame::SENSOR_INVALID;
/// use firmware_core::{status, Config, Frame, Processor};
///
/// let mut p = Processor::new(&Config::three_sensor()).unwrap();
/// // Sensors A, B, C 0.5 m above the road (1 um counts), level body, at the start.
/// let first = Frame { seq: 0, h_counts: [500_000, 500_000, 500_000, 0, 0], ..Frame::default() };
/// let out = p.push(&first);
/// assert!(out.status & status::RESTARTED != 0); // the first frame starts the buffers
/// assert!(out.status & status::WARMING_UP != 0);
///
/// let mut bad = Frame { seq: 1, odometer_counts: 20_000, ..first };
/// bad.h_counts[1] = SENSOR_INVALID;
/// let out = p.push(&bad);
/// assert!(out.status & status::INVALID_INPUT != 0);
/// assert_eq!(out.travelled_counts, 0); // not used: the output holds
///
/// let next = Frame { seq: 2, odometer_counts: 40_000, ..first };
/// let out = p.push(&next);
/// assert!(out.status & status::DROPPED != 0); // frame 1 counts as missing
/// assert_eq!(out.travelled_m(), 0.04);
/// ```
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Frame {
    /// Sample index; consecutive frames differ by 1 (wrapping). A larger step is a dropout.
    pub seq: u32,
    /// Sensor readings = distance sensor -> surface, sensor counts, front sensor (A) first;
    /// [`SENSOR_INVALID`] marks an invalid reading.
    pub h_counts: [i32; MAX_SENSORS],
    /// Measured pitch, pitch counts, positive nose-up.
    pub pitch_counts: i32,
    /// Cumulative travelled distance, odometer counts, wraps mod 2^32 (only increments are
    /// used, computed with `wrapping_sub`).
    pub odometer_counts: i32,
}

/// Interrupt -> main-loop frame queue (lock-free SPSC, capacity 15 frames = 15 ms at 1 kHz).
///
/// The acquisition interrupt owns the `Producer` and calls `enqueue(frame)`; if the queue is
/// full it drops the frame (the main loop sees the sequence gap and flags
/// [`status::DROPPED`]). The main loop owns the `Consumer` and feeds every dequeued frame to
/// [`crate::Processor::push`].
pub type FrameQueue = heapless::spsc::Queue<Frame, 16>;

/// The indicators, in [`Output`] array order.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Indicator {
    /// Time-shifted curvature, eq. 11 (sensors A, B, C; shift one spacing).
    Curvature = 0,
    /// Time-shifted curvature with the measured pitch removed (section 4).
    CurvatureNoPitch = 1,
    /// Time-shifted kurtosis, eq. 14 (sensors A..E; shift two spacings). 5 sensors only.
    Kurtosis = 2,
}

impl Indicator {
    /// All indicators in array order.
    pub const ALL: [Indicator; 3] = [
        Indicator::Curvature,
        Indicator::CurvatureNoPitch,
        Indicator::Kurtosis,
    ];
    /// Short name for files and plots.
    pub const fn name(self) -> &'static str {
        match self {
            Indicator::Curvature => "curvature",
            Indicator::CurvatureNoPitch => "curvature_no_pitch",
            Indicator::Kurtosis => "kurtosis",
        }
    }
    /// Name of the raw indicator as a column or variable: [`Indicator::name`] + `_raw`.
    pub const fn raw_name(self) -> &'static str {
        match self {
            Indicator::Curvature => "curvature_raw",
            Indicator::CurvatureNoPitch => "curvature_no_pitch_raw",
            Indicator::Kurtosis => "kurtosis_raw",
        }
    }
    /// Name of the filtered indicator as a column or variable: [`Indicator::name`] +
    /// `_filtered`.
    pub const fn filtered_name(self) -> &'static str {
        match self {
            Indicator::Curvature => "curvature_filtered",
            Indicator::CurvatureNoPitch => "curvature_no_pitch_filtered",
            Indicator::Kurtosis => "kurtosis_filtered",
        }
    }
    /// Sensors the indicator needs: 3 for the curvatures (A, B, C), 5 for the kurtosis.
    ///
    /// ```rust
    /// use firmware_core::Indicator;
    /// assert_eq!(Indicator::Kurtosis.sensors(), 5);
    /// assert_eq!(Indicator::CurvatureNoPitch.sensors(), 3);
    /// ```
    pub const fn sensors(self) -> usize {
        match self {
            Indicator::Curvature | Indicator::CurvatureNoPitch => 3,
            Indicator::Kurtosis => 5,
        }
    }
    /// Whether it uses the measured pitch (only the curvature without pitch removes it).
    pub const fn uses_pitch(self) -> bool {
        matches!(self, Indicator::CurvatureNoPitch)
    }
    /// Whether it detects damage: not the curvature with the pitch left in, which the body's
    /// pitch dominates (the paper's section 4).
    pub const fn is_damage_indicator(self) -> bool {
        !matches!(self, Indicator::Curvature)
    }
    /// Whether a TSD of `sensors` sensors, with or without a pitch measurement, gives it.
    ///
    /// ```rust
    /// use firmware_core::Indicator;
    /// assert!(Indicator::Curvature.available(3, false));
    /// assert!(!Indicator::CurvatureNoPitch.available(5, false));
    /// assert!(!Indicator::Kurtosis.available(3, true));
    /// ```
    pub const fn available(self, sensors: usize, pitch: bool) -> bool {
        sensors >= self.sensors() && (pitch || !self.uses_pitch())
    }
    /// The sensors (0-based, front first) of a `sensors`-sensor TSD that feed the indicator's
    /// processor, and that processor's spacing in TSD spacings: a 5-sensor TSD's curvatures
    /// come from the 3-sensor TSD of its sensors 1, 3 and 5 (spacing doubled). `None` when the
    /// TSD lacks the sensors.
    ///
    /// ```rust
    /// use firmware_core::Indicator;
    /// assert_eq!(Indicator::Curvature.sensor_slots(5), Some((&[0, 2, 4][..], 2.0)));
    /// assert_eq!(Indicator::Curvature.sensor_slots(3), Some((&[0, 1, 2][..], 1.0)));
    /// assert_eq!(Indicator::Kurtosis.sensor_slots(5), Some((&[0, 1, 2, 3, 4][..], 1.0)));
    /// assert_eq!(Indicator::Kurtosis.sensor_slots(3), None);
    /// ```
    pub const fn sensor_slots(self, sensors: usize) -> Option<(&'static [usize], f64)> {
        match (self.sensors(), sensors) {
            (3, 3) => Some((&[0, 1, 2], 1.0)),
            (3, 5) => Some((&[0, 2, 4], 2.0)),
            (5, 5) => Some((&[0, 1, 2, 3, 4], 1.0)),
            _ => None,
        }
    }
    /// Where a sample's reference point lies, in processor spacings from sensor 1 (negative:
    /// behind it): 1.5 for the curvatures (between B and C), 3 for the kurtosis (under D).
    pub const fn offset_spacings(self) -> f64 {
        match self {
            Indicator::Curvature | Indicator::CurvatureNoPitch => -1.5,
            Indicator::Kurtosis => -3.0,
        }
    }
    /// Half the length of road a sample spans around its reference point, in processor
    /// spacings: B to C (0.5) for the curvatures, C to E (1) for the kurtosis.
    pub const fn half_span_spacings(self) -> f64 {
        match self {
            Indicator::Curvature | Indicator::CurvatureNoPitch => 0.5,
            Indicator::Kurtosis => 1.0,
        }
    }
    /// The indicator whose [`Indicator::name`] is `name`.
    pub fn from_name(name: &str) -> Option<Indicator> {
        Indicator::ALL.into_iter().find(|i| i.name() == name)
    }
}

/// Bit flags of [`Output::status`].
///
/// What the outputs do:
/// - An indicator whose `*_VALID` bit is clear this frame **holds** its previous raw and
///   filtered values (0 after a restart) and its filters are not stepped.
/// - [`DROPPED`](status::DROPPED): frames were missing (sequence gap, or earlier frames were
///   invalid). If the gap is at most `max_gap_frames` the time-shift buffers bridge it by
///   interpolating over distance and processing continues (the filters miss those steps);
///   a longer gap restarts.
/// - [`INVALID_INPUT`](status::INVALID_INPUT): this frame had a reading outside
///   `[reading_min_m, reading_max_m]`, a [`SENSOR_INVALID`] code, |pitch| > `pitch_max_rad`,
///   or a sequence number not after the previous one. The frame is not used at all (outputs
///   hold) and counts as missing for the gap logic.
/// - [`RESTARTED`](status::RESTARTED): buffers and filters were cleared (first frame, gap
///   longer than `max_gap_frames`, odometer going backwards or jumping more than
///   `speed_max_m_s` allows). Indicators are then invalid until the vehicle has covered their
///   shift distance again ([`WARMING_UP`](status::WARMING_UP)).
/// - [`SATURATED`](status::SATURATED): a half or an indicator exceeded the full scale
///   (2^17 sensor counts, 131 mm at 1 um) and was clamped, or an indicator exceeded the
///   fixed-point filter's input limit (2^16 counts) and was clamped for that filter.
///
/// Nothing ever produces NaN or wraps an integer.
pub mod status {
    /// Curvature and curvature-without-pitch were computed this frame.
    pub const CURVATURE_VALID: u32 = 1 << 0;
    /// Kurtosis was computed this frame (5-sensor layout only).
    pub const KURTOSIS_VALID: u32 = 1 << 1;
    /// At least one indicator's shift buffer does not reach back far enough yet.
    pub const WARMING_UP: u32 = 1 << 2;
    /// Frames were missing before this one (sequence gap or invalid frames).
    pub const DROPPED: u32 = 1 << 3;
    /// This frame was rejected (out-of-range / invalid reading or pitch, stale sequence).
    pub const INVALID_INPUT: u32 = 1 << 4;
    /// Buffers and filters were restarted at this frame.
    pub const RESTARTED: u32 = 1 << 5;
    /// A value was clamped to the full scale.
    pub const SATURATED: u32 = 1 << 6;
}

/// What [`crate::Processor::push`] returns for every frame. `#[repr(C)]`: the C API's
/// `TsdOutput`. Arrays are indexed by [`Indicator`].
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Output {
    /// The frame's sequence number.
    pub seq: u32,
    /// [`status`] bit flags.
    pub status: u32,
    /// Odometer counts travelled since the last restart (wrapping).
    pub travelled_counts: u32,
    /// Raw indicators, Q14 sensor counts (= Q31 of the 2^17-count full scale).
    pub raw_q14: [i32; INDICATORS],
    /// Butterworth-filtered indicators, fixed-point (Q31 coefficients) path, Q14 sensor counts.
    pub filtered_fixed_q14: [i32; INDICATORS],
    /// Butterworth-filtered indicators, f32 path, m.
    pub filtered_float_m: [f32; INDICATORS],
    /// Metres per Q14 LSB (`sensor_resolution_m / 2^14`), for the accessors.
    pub indicator_lsb_m: f64,
    /// Metres per odometer count, for the accessors.
    pub odometer_resolution_m: f64,
}

impl Output {
    /// Distance travelled since the last restart, m.
    pub fn travelled_m(&self) -> f64 {
        self.travelled_counts as f64 * self.odometer_resolution_m
    }
    /// Raw indicator, m.
    pub fn raw_m(&self, i: Indicator) -> f64 {
        self.raw_q14[i as usize] as f64 * self.indicator_lsb_m
    }
    /// Fixed-point filtered indicator, m.
    pub fn filtered_fixed_m(&self, i: Indicator) -> f64 {
        self.filtered_fixed_q14[i as usize] as f64 * self.indicator_lsb_m
    }
    /// f32 filtered indicator, m.
    pub fn filtered_float_m(&self, i: Indicator) -> f64 {
        self.filtered_float_m[i as usize] as f64
    }
    /// Filtered indicator in `variant`, m.
    pub fn filtered_m(&self, i: Indicator, variant: crate::FilterVariant) -> f64 {
        match variant {
            crate::FilterVariant::Q31 => self.filtered_fixed_m(i),
            crate::FilterVariant::F32 => self.filtered_float_m(i),
        }
    }
    /// True if `i` was computed at this frame (else it holds its previous value).
    pub fn is_valid(&self, i: Indicator) -> bool {
        let bit = match i {
            Indicator::Curvature | Indicator::CurvatureNoPitch => status::CURVATURE_VALID,
            Indicator::Kurtosis => status::KURTOSIS_VALID,
        };
        self.status & bit != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_names_are_the_indicator_name_and_a_stage_suffix() {
        for i in Indicator::ALL {
            assert_eq!(i.raw_name(), std::format!("{}_raw", i.name()));
            assert_eq!(i.filtered_name(), std::format!("{}_filtered", i.name()));
            assert_eq!(Indicator::from_name(i.name()), Some(i));
        }
        assert_eq!(Indicator::from_name("curvature_raw"), None);
    }
}
