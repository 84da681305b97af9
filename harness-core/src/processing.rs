//! The coupling: every sample of a crossing becomes a firmware-core [`Frame`] (sensor counts,
//! measured-pitch counts, odometer counts, exactly what the FMU's Integer outputs carry) and
//! goes through [`Processor::push`], the code that runs on the vehicle. The harness adds no
//! indicator, shift or filter arithmetic of its own: it records the processor's outputs next
//! to the vehicle position and compares crossings.

use crate::clean::CleanCrossings;
use crate::engine::{HarnessError, RecordedOutputs, Runner};
use crate::error::Message;
pub use crate::frame::frame_of;
use firmware_core::{
    Channels, Config as FirmwareConfig, FilterVariant, Frame, Indicator, Output, Processor,
};
use fmu::model::{Outputs, Params, SensorLayout};

/// The refusal of a crossing whose [`firmware_config`] firmware-core refuses: bad input in
/// the fields it comes from.
pub fn cannot_process(e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Input(
        Message::text_first(format!(
            "the firmware cannot process this crossing: {e} (from "
        ))
        .then_field("dt")
        .text(" / ")
        .then_field("sensors")
        .text(" / resolutions)"),
    )
}

/// The firmware configuration matching a crossing's sensors (layout, spacing, resolutions,
/// frame rate = 1 / dt), firmware-core's [`FirmwareConfig::for_sensors`]. The firmware flags a
/// larger odometer step than `speed_max_m_s` allows as a glitch; the model accepts speeds up
/// to its own limit, so the firmware must too.
pub fn firmware_config(params: &Params) -> FirmwareConfig {
    FirmwareConfig::for_sensors(
        params.sensors.count() as u32,
        params.sensors.spacing(),
        params.dt,
        params.sensor_resolution,
        params.pitch_resolution,
        params.odometer_resolution,
        fmu::model::SPEED_RANGE.1,
    )
}

/// One processed crossing.
#[derive(Clone, Debug)]
pub struct Trace {
    pub params: Params,
    /// Front-axle position per sample, m from the left support.
    pub x_front: Vec<f64>,
    /// Firmware output per sample.
    pub firmware: Vec<Output>,
    /// Every model output per sample (only when run with [`RecordedOutputs::All`]).
    pub outputs: Vec<Outputs>,
}

/// A trace being recorded: the crossing's firmware [`Processor`] and what it has output.
struct Recorder {
    processor: Processor,
    trace: Trace,
    seq: u32,
}

/// The filter channels of the campaigns' crossings ([`process_crossing_clean`],
/// [`process_crossing_both_layouts_clean`]): every indicator through the Q31 cascade, the
/// filtered value the studies read ([`Stage::Filtered`]); the f32 cascades do not run, so
/// [`Output::filtered_float_m`] stays 0 and everything else is bit-identical to
/// [`Channels::ALL`] (firmware-core's [`Channels`] contract).
pub const CAMPAIGN_CHANNELS: Channels = Channels::new(&[FilterVariant::Q31], &Indicator::ALL);

impl Recorder {
    fn new(params: &Params) -> Result<Recorder, HarnessError> {
        Recorder::with_channels(params, Channels::ALL)
    }

    fn with_channels(params: &Params, channels: Channels) -> Result<Recorder, HarnessError> {
        let processor =
            Processor::with_channels(&firmware_config(params), channels).map_err(cannot_process)?;
        let n = crate::engine::step_count(params) + 1;
        Ok(Recorder {
            processor,
            trace: Trace {
                params: params.clone(),
                x_front: Vec::with_capacity(n),
                firmware: Vec::with_capacity(n),
                outputs: Vec::new(),
            },
            seq: 0,
        })
    }

    fn push(&mut self, o: &Outputs, channels: RecordedOutputs) {
        let t = &mut self.trace;
        t.firmware.push(self.processor.push(&frame_of(self.seq, o)));
        t.x_front.push(o.x_front);
        if channels == RecordedOutputs::All {
            t.outputs.push(*o);
        }
        self.seq = self.seq.wrapping_add(1);
    }
}

/// Simulates one crossing with `runner` and feeds it, sample by sample, to a fresh firmware
/// [`Processor`].
pub fn process_crossing(
    runner: &mut Runner<'_>,
    params: &Params,
    channels: RecordedOutputs,
) -> Result<Trace, HarnessError> {
    let mut recorder = Recorder::new(params)?;
    runner.run(params, channels, &mut |o| recorder.push(o, channels))?;
    Ok(recorder.trace)
}

/// [`process_crossing`] with [`RecordedOutputs::Firmware`], the crossing's noiseless physics
/// simulated only if `clean` does not hold it yet and its noise added by the model's code
/// ([`CleanCrossings::frames`]), through a processor of [`CAMPAIGN_CHANNELS`]: the same
/// trace, bit for bit, but for `filtered_float_m` (0).
pub fn process_crossing_clean(
    runner: &mut Runner<'_>,
    clean: &CleanCrossings,
    params: &Params,
) -> Result<Trace, HarnessError> {
    let mut firmware = Vec::with_capacity(crate::engine::step_count(params) + 1);
    let x_front =
        stream_crossing_clean(runner, clean, params, &mut |_, out, _| firmware.push(*out))?;
    Ok(Trace {
        params: params.clone(),
        x_front,
        firmware,
        outputs: Vec::new(),
    })
}

fn campaign_processor(params: &Params) -> Result<Processor, HarnessError> {
    Recorder::with_channels(params, CAMPAIGN_CHANNELS).map(|r| r.processor)
}

/// [`process_crossing_clean`] with each output handed to `sink` as it is made instead of
/// kept (a comparison needs nothing else: [`Comparer`]); returns the front-axle positions.
/// A sink gets the frame index k, the processor's output and the front-axle positions of
/// frames 0 ..= k (generic: the per-frame call inlines).
pub fn stream_crossing_clean<S: FnMut(usize, &Output, &[f64]) + ?Sized>(
    runner: &mut Runner<'_>,
    clean: &CleanCrossings,
    params: &Params,
    sink: &mut S,
) -> Result<Vec<f64>, HarnessError> {
    let mut processor = campaign_processor(params)?;
    let mut x_front = Vec::with_capacity(crate::engine::step_count(params) + 1);
    clean.frames(runner, params, &mut |x, f| {
        x_front.push(x);
        sink(x_front.len() - 1, processor.push_ref(f), &x_front);
    })?;
    Ok(x_front)
}

/// [`process_crossing_both_layouts_clean`] with the 5-sensor TSD's outputs handed to `five`
/// and the 3-sensor TSD's to `three` as they are made ([`stream_crossing_clean`]); returns
/// the front-axle positions (one motion for both).
pub fn stream_both_layouts_clean<
    S5: FnMut(usize, &Output, &[f64]) + ?Sized,
    S3: FnMut(usize, &Output, &[f64]) + ?Sized,
>(
    runner: &mut Runner<'_>,
    clean: &CleanCrossings,
    params: &Params,
    five: &mut S5,
    three: &mut S3,
) -> Result<Vec<f64>, HarnessError> {
    needs_five_sensors(params)?;
    let three_params = Params {
        sensors: SensorLayout::Three,
        ..params.clone()
    };
    let mut five_processor = campaign_processor(params)?;
    let mut three_processor = campaign_processor(&three_params)?;
    let mut x_front = Vec::with_capacity(crate::engine::step_count(params) + 1);
    clean.frames(runner, params, &mut |x, f| {
        x_front.push(x);
        let k = x_front.len() - 1;
        five(k, five_processor.push_ref(f), &x_front);
        three(
            k,
            three_processor.push_ref(&three_sensor_frame(f)),
            &x_front,
        );
    })?;
    Ok(x_front)
}

/// The error of processing a crossing as both layouts unless it is the 5-sensor one.
fn needs_five_sensors(params: &Params) -> Result<(), HarnessError> {
    if params.sensors != SensorLayout::Five {
        return Err(HarnessError::Runtime(
            "process_crossing_both_layouts needs the 5-sensor layout".into(),
        ));
    }
    Ok(())
}

/// One 5-sensor crossing (`params.sensors` must be [`SensorLayout::Five`]) processed twice:
/// as the 5-sensor TSD, and as the 3-sensor TSD its sensors A, C, E form
/// ([`Outputs::three_sensor_subset`]), each through its own firmware [`Processor`]. The
/// 3-sensor trace is bit-identical to [`process_crossing`] of the 3-sensor layout with the
/// same other parameters (the model guarantees the subset; tested end to end), at half the
/// simulation cost.
pub fn process_crossing_both_layouts(
    runner: &mut Runner<'_>,
    params: &Params,
    channels: RecordedOutputs,
) -> Result<(Trace, Trace), HarnessError> {
    needs_five_sensors(params)?;
    both_layouts(params, channels, &mut |on_sample| {
        runner.run(params, channels, on_sample)
    })
}

/// [`process_crossing_both_layouts`] with [`RecordedOutputs::Firmware`] from `clean`
/// ([`process_crossing_clean`]: [`CAMPAIGN_CHANNELS`]): the same traces, bit for bit, but
/// for `filtered_float_m` (0). The 3-sensor frame is the 5-sensor frame's A, C, E
/// ([`three_sensor_frame`]).
pub fn process_crossing_both_layouts_clean(
    runner: &mut Runner<'_>,
    clean: &CleanCrossings,
    params: &Params,
) -> Result<(Trace, Trace), HarnessError> {
    let n = crate::engine::step_count(params) + 1;
    let (mut five, mut three) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let x_front = stream_both_layouts_clean(
        runner,
        clean,
        params,
        &mut |_, out, _| five.push(*out),
        &mut |_, out, _| three.push(*out),
    )?;
    let trace = |params: Params, firmware: Vec<Output>, x_front: Vec<f64>| Trace {
        params,
        x_front,
        firmware,
        outputs: Vec::new(),
    };
    let three_params = Params {
        sensors: SensorLayout::Three,
        ..params.clone()
    };
    Ok((
        trace(params.clone(), five, x_front.clone()),
        trace(three_params, three, x_front),
    ))
}

/// The frame of the 3-sensor TSD (A, B, C) that is a 5-sensor frame's A, C, E: the frame
/// [`frame_of`] makes of [`Outputs::three_sensor_subset`] of the 5-sensor sample.
#[inline]
pub fn three_sensor_frame(five: &Frame) -> Frame {
    let mut h_counts = [0; firmware_core::MAX_SENSORS];
    for (h, &slot) in h_counts.iter_mut().zip(SensorLayout::Three.slots_in_five()) {
        *h = five.h_counts[slot];
    }
    Frame { h_counts, ..*five }
}

/// A crossing's samples, given one by one to the callback.
type SampleSource<'a> = dyn FnMut(&mut dyn FnMut(&Outputs)) -> Result<(), HarnessError> + 'a;

/// The samples `run` gives, processed as the 5-sensor and the 3-sensor TSD.
fn both_layouts(
    params: &Params,
    channels: RecordedOutputs,
    run: &mut SampleSource<'_>,
) -> Result<(Trace, Trace), HarnessError> {
    needs_five_sensors(params)?;
    let three = Params {
        sensors: SensorLayout::Three,
        ..params.clone()
    };
    let mut five_recorder = Recorder::new(params)?;
    let mut three_recorder = Recorder::new(&three)?;
    run(&mut |o| {
        five_recorder.push(o, channels);
        if let Some(subset) = o.three_sensor_subset() {
            three_recorder.push(&subset, channels);
        }
    })?;
    Ok((five_recorder.trace, three_recorder.trace))
}

/// Low-frequency (DC) group delay of firmware-core's compiled-in Butterworth cascade, in
/// samples (45.77 for the 9th-order 20 Hz filter at 1 kHz): firmware-core computes it, with
/// its own f32 cascade.
pub use firmware_core::butterworth::group_delay_samples as filter_group_delay_samples;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indicator_geometry_of_the_paper_layouts() {
        // 3 sensors at +2, 0, -2: curvature compares the points under B and C (0 and -2).
        assert_eq!(
            indicator_offset(SensorLayout::Three, Indicator::Curvature),
            -1.0
        );
        assert_eq!(
            indicator_half_span(SensorLayout::Three, Indicator::Curvature),
            1.0
        );
        // 5 sensors: curvature on A, B, C (B, C at +1, 0), kurtosis on C..E (0..-2).
        assert_eq!(
            indicator_offset(SensorLayout::Five, Indicator::CurvatureNoPitch),
            0.5
        );
        assert_eq!(
            indicator_offset(SensorLayout::Five, Indicator::Kurtosis),
            -1.0
        );
        assert_eq!(
            indicator_half_span(SensorLayout::Five, Indicator::Kurtosis),
            1.0
        );
    }
}

/// Which firmware value of an indicator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The raw time-shifted indicator.
    Raw,
    /// Butterworth-filtered, fixed-point (Q31) path, plotted at the group-delay-compensated
    /// position.
    Filtered,
}

/// Position (m from the left support) of the point an indicator sample refers to when the
/// front axle is at `x_front`: the CG plus [`indicator_offset`].
pub fn indicator_position(params: &Params, indicator: Indicator, x_front: f64) -> f64 {
    params.cg_position(x_front) + indicator_offset(params.sensors, indicator)
}

/// Offset from the body's CG (m, forward positive) of the point an indicator sample refers
/// to: the midpoint of the road points it compares. At the current frame those points are
/// under the sensors of the indicator's second half (firmware-core docs): B and C for the
/// curvatures (eq. 11), C, D and E for the kurtosis (eq. 14).
pub fn indicator_offset(layout: SensorLayout, indicator: Indicator) -> f64 {
    layout.offsets()[0] + offset_from_first_sensor(layout.spacing(), indicator)
}

/// Offset from sensor 1 (the foremost, m, forward positive) of the point an indicator sample
/// refers to, for sensors `spacing` m apart: 1.5 spacings behind it for the curvatures
/// (between B and C), 3 spacings for the kurtosis (under D).
pub fn offset_from_first_sensor(spacing: f64, indicator: Indicator) -> f64 {
    indicator.offset_spacings() * spacing
}

/// Half the length of road an indicator sample spans around its reference point, m: the
/// compared points are `reference ± this` (B to C for the curvatures, C to E for the
/// kurtosis). Near a support a sample whose span reaches off the bridge measures the
/// support, not the beam.
pub fn indicator_half_span(layout: SensorLayout, indicator: Indicator) -> f64 {
    half_span(layout.spacing(), indicator)
}

/// [`indicator_half_span`] for sensors `spacing` m apart: half a spacing for the curvatures,
/// one for the kurtosis.
pub fn half_span(spacing: f64, indicator: Indicator) -> f64 {
    indicator.half_span_spacings() * spacing
}

/// An indicator against position on the bridge.
#[derive(Clone, Debug, Default)]
pub struct PositionSeries {
    /// Position of the sample on the bridge, m from the left support.
    pub x: Vec<f64>,
    /// Indicator value, m.
    pub value: Vec<f64>,
    /// Sample index in the crossing (the value of sample i came from frame `index[i]`).
    pub index: Vec<usize>,
}

impl PositionSeries {
    /// The samples at positions in `lo ..= hi` (m), in their order.
    ///
    /// ```rust
    /// use harness_core::processing::PositionSeries;
    ///
    /// let s = PositionSeries { x: vec![-1.0, 0.0, 5.0, 21.0], value: vec![1.0, 2.0, 3.0, 4.0], index: vec![7, 8, 9, 10] };
    /// let on = s.within(0.0, 20.0);
    /// assert_eq!((on.x, on.value, on.index), (vec![0.0, 5.0], vec![2.0, 3.0], vec![8, 9]));
    /// ```
    pub fn within(&self, lo: f64, hi: f64) -> PositionSeries {
        let mut out = PositionSeries::default();
        for ((&x, &v), &k) in self.x.iter().zip(&self.value).zip(&self.index) {
            if (lo..=hi).contains(&x) {
                out.x.push(x);
                out.value.push(v);
                out.index.push(k);
            }
        }
        out
    }
}

impl Trace {
    /// Position (m from the left support) of the point an indicator refers to, per sample.
    fn reference_position(&self, indicator: Indicator, k: usize) -> f64 {
        indicator_position(&self.params, indicator, self.x_front[k])
    }

    /// The valid samples of an indicator against position. Filtered values are placed where
    /// their input was: the sample `round(group delay)` frames earlier.
    pub fn series(
        &self,
        indicator: Indicator,
        stage: Stage,
        delay_samples: usize,
    ) -> PositionSeries {
        series_of(
            &self.firmware,
            |k| self.reference_position(indicator, k),
            indicator,
            stage,
            delay_samples,
        )
    }

    /// True if the layout has this indicator (kurtosis needs five sensors).
    pub fn has(&self, indicator: Indicator) -> bool {
        indicator.available(self.params.sensors.count(), true)
    }
}

/// The valid samples of `indicator` in `firmware` (one output per frame) against position,
/// `position(k)` being where the indicator of frame k refers to. Raw values are placed at
/// their own frame's position, filtered values where their input was: `delay_samples` frames
/// earlier (frames before that are left out).
pub fn series_of(
    firmware: &[Output],
    position: impl Fn(usize) -> f64,
    indicator: Indicator,
    stage: Stage,
    delay_samples: usize,
) -> PositionSeries {
    let mut s = PositionSeries::default();
    for (k, out) in firmware.iter().enumerate() {
        if !out.is_valid(indicator) {
            continue;
        }
        let (x, v) = match stage {
            Stage::Raw => (position(k), out.raw_m(indicator)),
            Stage::Filtered => {
                if k < delay_samples {
                    continue;
                }
                (position(k - delay_samples), out.filtered_fixed_m(indicator))
            }
        };
        s.x.push(x);
        s.value.push(v);
        s.index.push(k);
    }
    s
}

/// [`Trace::series`] of the [`Stage::Filtered`] values cut to `lo ..= hi`
/// ([`PositionSeries::within`]), built frame by frame as a crossing is processed (its
/// outputs need not be kept): the same samples, bit for bit.
pub struct FilteredSeries {
    indicator: Indicator,
    delay: usize,
    params: Params,
    lo: f64,
    hi: f64,
    series: PositionSeries,
}

impl FilteredSeries {
    /// The filtered series of `indicator` of a crossing with `params`, its samples at
    /// positions in `lo ..= hi` (m from the left support).
    pub fn new(
        params: &Params,
        indicator: Indicator,
        delay_samples: usize,
        lo: f64,
        hi: f64,
    ) -> FilteredSeries {
        FilteredSeries {
            indicator,
            delay: delay_samples,
            params: params.clone(),
            lo,
            hi,
            series: PositionSeries::default(),
        }
    }

    /// Frame `k`'s output (frames in order); `x_front` holds at least frames 0 ..= k.
    #[inline]
    pub fn push(&mut self, k: usize, out: &Output, x_front: &[f64]) {
        if !out.is_valid(self.indicator) || k < self.delay {
            return;
        }
        let x = indicator_position(&self.params, self.indicator, x_front[k - self.delay]);
        if (self.lo..=self.hi).contains(&x) {
            let s = &mut self.series;
            s.x.push(x);
            s.value.push(out.filtered_fixed_m(self.indicator));
            s.index.push(k);
        }
    }

    /// The series.
    pub fn finish(self) -> PositionSeries {
        self.series
    }
}

/// A damaged crossing compared with a healthy reference crossing of the same speed and layout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    /// RMS over the bridge of (damaged − healthy) filtered indicator, m (Fig. 12 / 15).
    pub rms: f64,
    /// Position where |damaged − healthy| peaks, m from the left support (damage location),
    /// searched where the indicator's whole span is on the bridge
    /// ([`indicator_half_span`] from either support).
    pub peak_x: f64,
    /// Samples compared.
    pub samples: usize,
}

/// Compares the filtered indicator of `damaged` with `reference` sample by sample over the
/// samples whose (group-delay-compensated) position is on the bridge. Both crossings must have
/// the same time grid and vehicle motion along the road (same speed and dt).
pub fn compare(
    damaged: &Trace,
    reference: &Trace,
    indicator: Indicator,
    delay_samples: usize,
) -> Result<Comparison, HarnessError> {
    let r = reference.series(indicator, Stage::Filtered, delay_samples);
    compare_with(damaged, reference, &r, indicator)
}

/// [`compare`] with the reference's filtered series already computed (a group compares
/// several crossings with one reference).
pub fn compare_with(
    damaged: &Trace,
    reference: &Trace,
    r: &PositionSeries,
    indicator: Indicator,
) -> Result<Comparison, HarnessError> {
    same_motion(&damaged.x_front, &reference.x_front)?;
    same_geometry(&damaged.params, &reference.params)?;
    let mut c = Comparer::new(&damaged.params, r, indicator);
    for (k, out) in damaged.firmware.iter().enumerate() {
        c.push(k, out);
    }
    c.finish()
}

/// The error of comparing crossings whose front-axle positions differ.
pub fn same_motion(x_front: &[f64], reference_x_front: &[f64]) -> Result<(), HarnessError> {
    if x_front != reference_x_front {
        return Err(HarnessError::Runtime(
            "cannot compare crossings with different vehicle motion (speed, dt, approach)".into(),
        ));
    }
    Ok(())
}

/// The error of comparing crossings whose indicators sit at different positions (layout,
/// axle spacing or span differ).
pub fn same_geometry(damaged: &Params, reference: &Params) -> Result<(), HarnessError> {
    if damaged.sensors != reference.sensors
        || damaged.axle_spacing != reference.axle_spacing
        || damaged.span != reference.span
    {
        return Err(HarnessError::Runtime(
            "cannot compare crossings of different sensor layouts, axle spacings or spans".into(),
        ));
    }
    Ok(())
}

/// [`compare_with`] built frame by frame as the damaged crossing is processed (its outputs
/// need not be kept): the damaged crossing's filtered series ([`Trace::series`]) sample by
/// sample, frame k's value placed at frame k - delay's position, against the reference's.
/// The damaged crossing has the reference's motion (the caller checks it: [`same_motion`])
/// and geometry (layout, axle spacing, span): a sample's position is the reference's.
pub struct Comparer<'a> {
    params: &'a Params,
    r: &'a PositionSeries,
    indicator: Indicator,
    /// The reference sample to match next, and its frame (`usize::MAX` past the last).
    j: usize,
    next_frame: usize,
    span: f64,
    /// [`indicator_half_span`]: the peak is searched this far from the supports.
    margin: f64,
    /// Sum of the squared differences in frame order, and their number.
    sum_squares: f64,
    samples: usize,
    peak: f64,
    peak_x: f64,
}

impl<'a> Comparer<'a> {
    /// A comparison of `indicator` of the crossing with `params` (the damaged one) against
    /// the reference's filtered series `r` ([`Trace::series`]: it has no sample for the
    /// frames before the group delay).
    pub fn new(params: &'a Params, r: &'a PositionSeries, indicator: Indicator) -> Comparer<'a> {
        Comparer {
            params,
            r,
            indicator,
            j: 0,
            next_frame: r.index.first().copied().unwrap_or(usize::MAX),
            span: params.span,
            margin: indicator_half_span(params.sensors, indicator),
            sum_squares: 0.0,
            samples: 0,
            peak: -1.0,
            peak_x: f64::NAN,
        }
    }

    /// Frame `k`'s output (frames in order, each once).
    #[inline(always)]
    pub fn push(&mut self, k: usize, out: &Output) {
        // Most frames have no reference sample (the approach, before the group delay).
        if k >= self.next_frame {
            self.push_sample(k, out);
        }
    }

    #[inline(never)]
    fn push_sample(&mut self, k: usize, out: &Output) {
        // Reference samples are in frame order; those of frames the crossing skipped (none:
        // valid flags depend on the odometer only) are passed over.
        let r = self.r;
        while self.j < r.index.len() && r.index[self.j] < k {
            self.j += 1;
        }
        let j = self.j;
        let matched = r.index.get(j) == Some(&k);
        if matched {
            self.j += 1;
        }
        self.next_frame = r.index.get(self.j).copied().unwrap_or(usize::MAX);
        if !matched {
            return;
        }
        let x = r.x[j];
        if !(0.0..=self.span).contains(&x) || !out.is_valid(self.indicator) {
            return;
        }
        let diff = out.filtered_fixed_m(self.indicator) - r.value[j];
        if diff.abs() > self.peak && (self.margin..=self.span - self.margin).contains(&x) {
            self.peak = diff.abs();
            self.peak_x = x;
        }
        // `report::stats::rms`'s sum, in the same order.
        self.sum_squares += diff * diff;
        self.samples += 1;
    }

    /// The comparison of the frames pushed.
    pub fn finish(self) -> Result<Comparison, HarnessError> {
        if self.samples == 0 {
            return Err(HarnessError::Runtime(format!(
                "no valid {:?} sample on the bridge to compare (the firmware flagged every \
                 frame; speed {} m/s)",
                self.indicator, self.params.speed
            )));
        }
        Ok(Comparison {
            rms: (self.sum_squares / self.samples as f64).sqrt(),
            peak_x: self.peak_x,
            samples: self.samples,
        })
    }
}

/// The difference curve (damaged − healthy filtered indicator) against position on the
/// bridge, for averaging over runs.
pub fn difference_curve(
    damaged: &Trace,
    reference: &Trace,
    indicator: Indicator,
    delay_samples: usize,
) -> PositionSeries {
    let d = damaged.series(indicator, Stage::Filtered, delay_samples);
    let r = reference.series(indicator, Stage::Filtered, delay_samples);
    let mut out = PositionSeries::default();
    let mut j = 0;
    for i in 0..d.x.len() {
        while j < r.index.len() && r.index[j] < d.index[i] {
            j += 1;
        }
        if j < r.index.len()
            && r.index[j] == d.index[i]
            && (0.0..=damaged.params.span).contains(&d.x[i])
        {
            out.x.push(d.x[i]);
            out.value.push(d.value[i] - r.value[j]);
            out.index.push(d.index[i]);
        }
    }
    out
}
