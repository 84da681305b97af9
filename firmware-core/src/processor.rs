//! The per-frame pipeline: acquisition checks -> indicator halves -> time-shift lines ->
//! indicators -> Butterworth (fixed and f32) -> [`Output`].
#![forbid(unsafe_code)]

use crate::butterworth::{
    coefficients, FixedCascadeState, FixedSectionCoefficients, FloatCascadeState,
    FloatSectionCoefficients, FIXED_INPUT_LIMIT, SECTIONS,
};
use crate::channels::Channels;
use crate::config::{Config, ConfigError, Derived, ShiftMode};
use crate::frame::{status, Frame, Indicator, Output};
use crate::shift::ShiftLines;
use crate::INDICATOR_FRAC_BITS;

/// Entries of the curvature (short) line, one spacing: see [`crate::shift`] for the speed
/// range.
pub const CURVATURE_LINE_ENTRIES: usize = 128;
/// Entries of the kurtosis (long) line, two spacings.
pub const KURTOSIS_LINE_ENTRIES: usize = 256;

/// The on-vehicle processing state. Fixed size (no heap): see [`core::mem::size_of`] in the
/// report / `arm-none-eabi-size`.
#[derive(Clone, Debug)]
pub struct Processor {
    d: Derived,
    /// `indicator_lsb_m` as f32: the f32 filter's input scale.
    lsb_f32: f32,
    started: bool,
    last_seq: u32,
    last_odometer: u32,
    travelled: u32,
    /// Frames elapsed since the last restart (wrapping): the lines' position with
    /// [`ShiftMode::FixedFrames`].
    frames: u32,
    /// [`ShiftMode::FixedFrames`]: the lines are indexed by `frames`, not by `travelled`.
    fixed_frames: bool,
    lines: ShiftLines<KURTOSIS_LINE_ENTRIES, CURVATURE_LINE_ENTRIES>,
    /// The shared coefficient tables (a reference, so the kernels load them with LDM instead
    /// of materialising every constant).
    // Read on Cortex-M only (the host build folds the same table into the code); kept on
    // every target so the layout, and the C API's sizes, are one.
    #[cfg_attr(not(target_os = "none"), allow(dead_code))]
    fixed_table: &'static [FixedSectionCoefficients; SECTIONS],
    float_table: &'static [FloatSectionCoefficients; SECTIONS],
    fixed: [FixedCascadeState; crate::frame::INDICATORS],
    float: [FloatCascadeState; crate::frame::INDICATORS],
    channels: Channels,
    /// `channels` as one mask: bit `2 i` the fixed, bit `2 i + 1` the f32 filter of
    /// indicator `i`.
    channel_mask: u32,
    /// Short-line halves to look up (bit 0 curvature, bit 1 curvature without pitch; 0: no
    /// lookup) and whether to look up the long (kurtosis) line.
    short_select: u32,
    long_on: bool,
    /// `reading_max_counts - reading_min_counts`: a reading `h` is in range iff
    /// `(h - reading_min_counts) mod 2^32 <= reading_span`.
    reading_span: u32,
    /// `pitch_max_counts + 1` (exclusive limit of |pitch|); 0 if no reading can be in range
    /// (`reading_min_counts > reading_max_counts`), so every frame is rejected as before.
    pitch_limit: u32,
    /// `2^(pitch_shift - 1)`: the rounding term of the pitch product, hoisted out of `push`.
    pitch_round: i64,
    held: Output,
}

impl Processor {
    /// Validates `config` (the error names the field and its allowed range). Runs every
    /// filter channel ([`Channels::ALL`]).
    ///
    /// ```rust
    /// use firmware_core::{Config, ConfigField, Processor};
    ///
    /// assert!(Processor::new(&Config::three_sensor()).is_ok());
    /// let bad = Config { sensor_count: 4, ..Config::five_sensor() };
    /// let e = Processor::new(&bad).unwrap_err();
    /// assert_eq!(e.field, ConfigField::SensorCount);
    /// assert_eq!(e.to_string(), "sensor_count = 4: must be 3 or 5");
    /// ```
    pub fn new(config: &Config) -> Result<Processor, ConfigError> {
        Processor::with_channels(config, Channels::ALL)
    }

    /// Like [`Processor::new`] but runs only the filter channels in `channels` (see
    /// [`Channels`] for what the others output).
    pub fn with_channels(config: &Config, channels: Channels) -> Result<Processor, ConfigError> {
        let d = config.derive()?;
        let held = Output {
            indicator_lsb_m: d.indicator_lsb_m,
            odometer_resolution_m: d.odometer_resolution_m,
            ..Output::default()
        };
        Ok(Processor {
            d,
            lsb_f32: d.indicator_lsb_m as f32,
            started: false,
            last_seq: 0,
            last_odometer: 0,
            travelled: 0,
            frames: 0,
            fixed_frames: d.shift_mode == ShiftMode::FixedFrames,
            lines: match d.shift_mode {
                ShiftMode::Distance => ShiftLines::new(
                    d.curvature_shift_counts,
                    if d.five_sensors {
                        d.kurtosis_shift_counts
                    } else {
                        0
                    },
                ),
                // The same lines indexed by frame count: "distance" advances one per frame.
                ShiftMode::FixedFrames => ShiftLines::new(
                    d.curvature_shift_frames,
                    if d.five_sensors {
                        d.kurtosis_shift_frames
                    } else {
                        0
                    },
                ),
            },
            fixed_table: &coefficients::SECTIONS_FIXED,
            float_table: &coefficients::SECTIONS_FLOAT,
            fixed: [FixedCascadeState::new(); crate::frame::INDICATORS],
            float: [FloatCascadeState::new(); crate::frame::INDICATORS],
            channels,
            channel_mask: Indicator::ALL.iter().fold(0, |m, &i| {
                m | (channels.fixed(i) as u32) << (2 * i as u32)
                    | (channels.float(i) as u32) << (2 * i as u32 + 1)
            }),
            short_select: channels.selected(Indicator::Curvature) as u32
                | (channels.selected(Indicator::CurvatureNoPitch) as u32) << 1,
            long_on: d.five_sensors && channels.selected(Indicator::Kurtosis),
            reading_span: d.reading_max_counts.wrapping_sub(d.reading_min_counts) as u32,
            pitch_limit: if d.reading_min_counts <= d.reading_max_counts {
                d.pitch_max_counts as u32 + 1
            } else {
                0
            },
            pitch_round: 1i64 << (d.pitch_shift - 1),
            held,
        })
    }

    /// The filter channels this processor runs.
    pub fn channels(&self) -> Channels {
        self.channels
    }

    /// The derived integer constants (shift distances in counts, limits, scales).
    pub fn derived(&self) -> &Derived {
        &self.d
    }

    /// Processes one frame. Never panics; see [`status`] for what happens on bad input.
    ///
    /// A 5-sensor TSD (sensors at +2 … -2 m, 1 m apart) driving at 20 m/s (20 000 odometer
    /// counts of 1 um per 1 ms frame) over a flat road; at frame 200 the body pitches nose-up
    /// by 1e-4 rad and stays there. Each reading is `standoff + e * pitch` (crate docs), so
    /// `hA - hB = s * pitch` with `s` = 1 m. The curvature (eq. 11) compares that half 1 m
    /// (50 frames) back with the current one: it is `s * (pitch(t1) - pitch(t2))` = -100 um
    /// for exactly the 50 frames whose `t1` is before the step, and 0 otherwise. The curvature
    /// without pitch removes the measured pitch and the kurtosis' pitch weights cancel: both
    /// stay 0.
    ///
    /// ```rust
    /// use firmware_core::{status, Config, Frame, Indicator, Processor};
    ///
    /// let mut p = Processor::new(&Config::five_sensor()).unwrap();
    /// let offsets_m = [2.0, 1.0, 0.0, -1.0, -2.0];
    /// let frame = |k: u32| {
    ///     let pitch_rad = if k >= 200 { 1e-4 } else { 0.0 };
    ///     let mut h_counts = [0; 5];
    ///     for (h, e) in h_counts.iter_mut().zip(offsets_m) {
    ///         *h = ((0.5 + e * pitch_rad) / 1e-6_f64).round() as i32; // 1 um counts
    ///     }
    ///     Frame {
    ///         seq: k,
    ///         h_counts,
    ///         pitch_counts: (pitch_rad / 1e-8) as i32, // 1e-8 rad counts
    ///         odometer_counts: (k * 20_000) as i32,    // 20 mm per frame
    ///     }
    /// };
    /// for k in 0..400 {
    ///     let out = p.push(&frame(k));
    ///     if k < 50 {
    ///         // The vehicle has not yet covered the 1 m shift.
    ///         assert!(out.status & status::WARMING_UP != 0);
    ///         continue;
    ///     }
    ///     assert!(out.is_valid(Indicator::Curvature));
    ///     let expected_m = if (200..250).contains(&k) { -100e-6 } else { 0.0 };
    ///     assert!((out.raw_m(Indicator::Curvature) - expected_m).abs() < 1e-12);
    ///     assert!(out.raw_m(Indicator::CurvatureNoPitch).abs() < 1e-12);
    ///     if k >= 100 {
    ///         assert_eq!(out.raw_q14[Indicator::Kurtosis as usize], 0);
    ///     }
    /// }
    /// ```
    // Out of line: inlined into the C API, LLVM merged the copies held -> result -> `*out`
    // into a `memmove` call (+2.3 KB flash for compiler_builtins' memmove).
    #[inline(never)]
    pub fn push(&mut self, frame: &Frame) -> Output {
        *self.push_ref(frame)
    }

    /// [`Processor::push`] returning a reference to the processor's output instead of a copy
    /// (one 64-byte copy fewer per frame; the C API and the firmware use it).
    pub fn push_ref(&mut self, frame: &Frame) -> &Output {
        let mut flags = 0u32;
        // --- acquisition checks -------------------------------------------------------
        // Frames missing since the previous one; a sequence number not after the previous one
        // (gap 0 or more than 2^31 back) wraps it to >= 2^31.
        let missing = frame.seq.wrapping_sub(self.last_seq).wrapping_sub(1);
        if !self.frame_valid(frame) || (self.started && missing >= (1 << 31)) {
            // Every valid frame rewrites `seq`, `status` (and `travelled_counts`), so the held
            // output may carry the rejected frame's.
            self.held.seq = frame.seq;
            self.held.status = status::INVALID_INPUT;
            return &self.held;
        }
        let odometer = frame.odometer_counts as u32;
        let mut restart = !self.started || self.lines.needs_restart();
        let mut step = 0u32;
        if !restart {
            if missing > self.d.max_gap_frames {
                restart = true;
            } else {
                let delta = odometer.wrapping_sub(self.last_odometer);
                // No overflow: missing <= max_gap_frames and Config::derive checks
                // max_step_counts * (max_gap_frames + 1) <= 2^30.
                let limit = self.d.max_step_counts.wrapping_mul(missing + 1);
                if delta > limit {
                    // Backwards (wraps to a huge step) or faster than speed_max_m_s.
                    restart = true;
                } else {
                    step = delta;
                    if missing > 0 {
                        flags |= status::DROPPED;
                    }
                }
            }
        }
        self.started = true;
        self.last_seq = frame.seq;
        self.last_odometer = odometer;
        if restart {
            self.restart();
            flags |= status::RESTARTED;
        } else {
            self.travelled = self.travelled.wrapping_add(step);
            self.frames = self.frames.wrapping_add(missing.wrapping_add(1));
        }
        let distance = self.travelled;
        // Where the lines store and look up: travelled distance, or elapsed frames.
        let line_pos = if self.fixed_frames {
            self.frames
        } else {
            distance
        };

        // --- indicator halves (Q14 counts) ---------------------------------------------
        // Readings are validated to [0, 2^28] counts, so every combination below fits i32.
        let h = frame.h_counts;
        let pitch_q14 = ((frame.pitch_counts as i64 * self.d.pitch_multiplier as i64
            + self.pitch_round)
            >> self.d.pitch_shift) as i32;
        let first = q14(h[0] - h[1], &mut flags);
        let second = q14(h[1] - h[2], &mut flags);
        let c_first = [first, sub_sat(first, pitch_q14, &mut flags)];
        let c_second = [second, sub_sat(second, pitch_q14, &mut flags)];
        // Slots 3, 4 are unchecked (and unused) in the 3-sensor layout.
        let (k_first, k_second) = if self.d.five_sensors {
            (
                q14(h[0] - 2 * h[1] + h[2], &mut flags),
                q14(h[2] - 2 * h[3] + h[4], &mut flags),
            )
        } else {
            (0, 0)
        };

        // Raw indicators are written straight into the held output (the ones not computed
        // this frame hold).
        // Bit 2 i / 2 i + 1: run the fixed / f32 filter of indicator i this frame.
        let mut run = 0u32;
        self.lines.push(line_pos, c_first, k_first);
        let (short, long) = self.lines.lookup(line_pos, self.short_select, self.long_on);
        if self.short_select != 0 {
            match short {
                Some(f) => {
                    // An indicator not selected stays 0 (its filters are masked off too).
                    if self.short_select & 1 != 0 {
                        self.held.raw_q14[0] = indicator(f[0], c_second[0], &mut flags);
                    }
                    if self.short_select & 2 != 0 {
                        self.held.raw_q14[1] = indicator(f[1], c_second[1], &mut flags);
                    }
                    run |= 0b1111;
                    flags |= status::CURVATURE_VALID;
                }
                None => flags |= status::WARMING_UP,
            }
        }
        if self.long_on {
            match long {
                Some(f) => {
                    self.held.raw_q14[2] = indicator(f, k_second, &mut flags);
                    run |= 0b11_0000;
                    flags |= status::KURTOSIS_VALID;
                }
                None => flags |= status::WARMING_UP,
            }
        }

        // --- Butterworth ----------------------------------------------------------------
        self.filter(run);
        let out = &mut self.held;
        out.seq = frame.seq;
        out.travelled_counts = distance;
        out.status = flags;
        out
    }

    /// Steps the filter channels whose bits are set in `run` (bit `2 i` fixed, `2 i + 1` f32
    /// of indicator `i`) and are selected, storing into `held`. Out of line: fewer
    /// instructions per frame (register pressure in `push`).
    // An index loop: measured fewer instructions per frame than an iterator.
    #[allow(clippy::needless_range_loop)]
    #[inline(never)]
    fn filter(&mut self, run: u32) {
        let raw = self.held.raw_q14;
        let run = run & self.channel_mask;
        for i in 0..crate::frame::INDICATORS {
            if run & (1 << (2 * i)) != 0 {
                // The host build folds the compiled-in table into the code (the same bits,
                // 1.14x faster per frame there); on Cortex-M the table stays data (a load
                // per tap instead of building each 32-bit constant in two instructions).
                #[cfg(not(target_os = "none"))]
                let y = self.fixed[i].step_compiled_table(raw[i]);
                #[cfg(target_os = "none")]
                let y = self.fixed[i].step(self.fixed_table, raw[i]);
                self.held.filtered_fixed_q14[i] = y;
            }
            if run & (2 << (2 * i)) != 0 {
                self.held.filtered_float_m[i] =
                    self.float[i].step(self.float_table, raw[i] as f32 * self.lsb_f32);
            }
        }
    }

    fn frame_valid(&self, frame: &Frame) -> bool {
        // h in [reading_min, reading_max] as one unsigned compare (see `reading_span`).
        let ok = |h: i32| h.wrapping_sub(self.d.reading_min_counts) as u32 <= self.reading_span;
        let h = &frame.h_counts;
        let readings_ok =
            ok(h[0]) && ok(h[1]) && ok(h[2]) && (!self.d.five_sensors || (ok(h[3]) && ok(h[4])));
        readings_ok && frame.pitch_counts.unsigned_abs() < self.pitch_limit
    }

    fn restart(&mut self) {
        self.travelled = 0;
        self.frames = 0;
        self.lines.reset();
        self.fixed = [FixedCascadeState::new(); crate::frame::INDICATORS];
        self.float = [FloatCascadeState::new(); crate::frame::INDICATORS];
        self.held.raw_q14 = [0; crate::frame::INDICATORS];
        self.held.filtered_fixed_q14 = [0; crate::frame::INDICATORS];
        self.held.filtered_float_m = [0.0; crate::frame::INDICATORS];
    }
}

impl Processor {
    /// The run-time fields in [`crate::state`]'s order (after the magic).
    pub(crate) fn save_fields(&self, w: &mut crate::state::Writer<'_>) {
        w.u32(self.started as u32);
        w.u32(self.last_seq);
        w.u32(self.last_odometer);
        w.u32(self.travelled);
        w.u32(self.frames);
        self.lines.save(w);
        for f in &self.fixed {
            f.save(w);
        }
        for f in &self.float {
            f.save(w);
        }
        let o = &self.held;
        w.u32(o.seq);
        w.u32(o.status);
        w.u32(o.travelled_counts);
        w.i32s(&o.raw_q14);
        w.i32s(&o.filtered_fixed_q14);
        w.f32s(&o.filtered_float_m);
    }

    /// Reads what [`Processor::save_fields`] wrote.
    pub(crate) fn load_fields(
        &mut self,
        r: &mut crate::state::Reader<'_>,
    ) -> Result<(), crate::state::StateError> {
        self.started = r.flag()?;
        self.last_seq = r.u32();
        self.last_odometer = r.u32();
        self.travelled = r.u32();
        self.frames = r.u32();
        self.lines.load(r)?;
        for f in &mut self.fixed {
            f.load(r);
        }
        for f in &mut self.float {
            f.load(r);
        }
        let o = &mut self.held;
        o.seq = r.u32();
        o.status = r.u32();
        o.travelled_counts = r.u32();
        r.i32s(&mut o.raw_q14);
        r.i32s(&mut o.filtered_fixed_q14);
        r.f32s(&mut o.filtered_float_m);
        Ok(())
    }
}

/// Whole counts to Q14, clamped to the full scale (2^17 counts) with [`status::SATURATED`]
/// set in `flags`.
#[inline(always)]
fn q14(v: i32, flags: &mut u32) -> i32 {
    // |v| < L as one unsigned compare: v + L - 1 in [0, 2 L - 2].
    const L: i32 = crate::INDICATOR_LIMIT_COUNTS;
    if (v.wrapping_add(L - 1) as u32) <= (2 * L - 2) as u32 {
        v << INDICATOR_FRAC_BITS
    } else {
        *flags |= status::SATURATED;
        if v > 0 {
            i32::MAX
        } else {
            i32::MIN
        }
    }
}

/// An indicator `a - b` ([`sub_sat`]); `SATURATED` is also set if it exceeds the fixed-point
/// filter's input limit (the filter clamps it).
#[inline(always)]
fn indicator(a: i32, b: i32, flags: &mut u32) -> i32 {
    let v = sub_sat(a, b, flags);
    // |v| > 2^30 as one unsigned compare: v + 2^30 (wrapping) outside [0, 2^31].
    if v.wrapping_add(FIXED_INPUT_LIMIT) as u32 > 2 * FIXED_INPUT_LIMIT as u32 {
        *flags |= status::SATURATED;
    }
    v
}

/// `a - b` clamped to the i32 range with [`status::SATURATED`] set in `flags`.
#[inline(always)]
fn sub_sat(a: i32, b: i32, flags: &mut u32) -> i32 {
    match a.checked_sub(b) {
        Some(v) => v,
        None => {
            *flags |= status::SATURATED;
            if b < 0 {
                i32::MAX
            } else {
                i32::MIN
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unsigned range compares equal the plain `|v|` ones on the boundaries and a sweep.
    #[test]
    // Safe integer comparisons over 200 000 values: under Miri it takes tens of minutes and
    // finds nothing the normal run does not.
    #[cfg_attr(miri, ignore)]
    fn range_compares_match_abs() {
        let l = crate::INDICATOR_LIMIT_COUNTS;
        let f = FIXED_INPUT_LIMIT;
        let mut values = std::vec![0, 1, -1, i32::MIN, i32::MAX, i32::MIN + 1, i32::MAX - 1];
        for b in [l, f] {
            values.extend([b - 1, b, b + 1, -b - 1, -b, -b + 1]);
        }
        values.extend((0..200_000).map(|k: i32| k.wrapping_mul(21_475_363)));
        for v in values {
            let mut flags = 0;
            let got = q14(v, &mut flags);
            let sat = flags == status::SATURATED;
            let in_range = v.unsigned_abs() < l as u32;
            assert_eq!(sat, !in_range, "q14 {v}");
            if in_range {
                assert_eq!(got, v << INDICATOR_FRAC_BITS);
            } else {
                assert_eq!(got, if v > 0 { i32::MAX } else { i32::MIN });
            }
            let mut flags = 0;
            assert_eq!(indicator(v, 0, &mut flags), v);
            let sat = flags == status::SATURATED;
            assert_eq!(sat, v.unsigned_abs() > f as u32, "indicator {v}");
        }
    }
}
