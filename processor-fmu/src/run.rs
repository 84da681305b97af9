//! One processing run: the firmware [`Processor`], the frames pushed so far and the last
//! [`Output`], plus the communication-step rule ([`frames_in_step`]).
//!
//! # Timing
//! The processor samples the held inputs once per frame period `dt = 1 / sample_rate_hz`. A
//! communication step of `h = k dt` (k a whole number >= 1, to 1e-9 relative) pushes k frames,
//! all carrying the inputs set at the step's start, with sequence numbers continuing from the
//! frames pushed so far (the first frame of a run has seq 0). So the frame pushed by the step
//! starting at `t = n dt` has seq n and carries the inputs set at t: with inputs connected to
//! the bridge FMU's outputs and 1-frame steps, frame n is the bridge's output at `n dt`, as
//! the `tsd` harness numbers frames. The outputs after a step are the last frame's
//! [`Output`]; before the first step every output is 0.

use crate::parameters::{ParameterError, Parameters};
use firmware_core::{Frame, Output, Processor, MAX_SENSORS};

/// The held inputs (the bridge FMU's Integer outputs), in variable order: `h1_counts` ..
/// `h5_counts`, `pitch_counts`, `odometer_counts`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Inputs(pub [i32; INPUTS]);

/// Number of input variables.
pub const INPUTS: usize = MAX_SENSORS + 2;

impl Inputs {
    /// The frame these inputs make with sequence number `seq`. In the 3-sensor layout
    /// `h4_counts`, `h5_counts` are ignored (slots 3, 4 are 0). `odometer_counts` is the
    /// model's wrapping u32 odometer as the bridge FMU writes it, two's complement in an i32:
    /// the frame takes the same bits.
    pub fn frame(&self, seq: u32, sensor_count: u32) -> Frame {
        let mut h_counts = [0; MAX_SENSORS];
        let used = if sensor_count == 3 { 3 } else { MAX_SENSORS };
        h_counts[..used].copy_from_slice(&self.0[..used]);
        Frame {
            seq,
            h_counts,
            pitch_counts: self.0[MAX_SENSORS],
            odometer_counts: self.0[MAX_SENSORS + 1],
        }
    }
}

/// Longest communication step, frames (1e5 s at 1 kHz, the bridge FMU's limit).
pub const MAX_FRAMES_PER_STEP: u64 = 100_000_000;

/// Relative tolerance of "a whole number of frame periods".
pub const STEP_TOLERANCE: f64 = 1e-9;

/// The number of frames a communication step of `h` seconds covers at `sample_rate_hz`; an
/// error (naming h and the frame period) unless h is a whole number >= 1 of frame periods to
/// [`STEP_TOLERANCE`] relative, at most [`MAX_FRAMES_PER_STEP`].
///
/// ```rust
/// use processor_fmu::run::frames_in_step;
///
/// assert_eq!(frames_in_step(0.001, 1000.0), Ok(1));
/// assert_eq!(frames_in_step(0.1, 1000.0), Ok(100)); // 0.1 * 1000 = 100.00000000000001
/// assert!(frames_in_step(0.0015, 1000.0).unwrap_err().contains("h = 0.0015 s"));
/// ```
pub fn frames_in_step(h: f64, sample_rate_hz: f64) -> Result<u64, String> {
    let periods = h * sample_rate_hz;
    let k = periods.round();
    if k >= 1.0 && k <= MAX_FRAMES_PER_STEP as f64 && (periods - k).abs() <= STEP_TOLERANCE * k {
        Ok(k as u64)
    } else {
        Err(format!(
            "communicationStepSize h = {h} s is not a whole number (1 to {MAX_FRAMES_PER_STEP}) \
             of frame periods 1 / sample_rate_hz = {} s (h / period = {periods})",
            1.0 / sample_rate_hz
        ))
    }
}

/// A processing run.
#[derive(Clone, Debug)]
pub struct Run {
    pub(crate) processor: Processor,
    /// Frames pushed so far (wrapping): the next frame's seq.
    pub(crate) frames: u32,
    /// The last frame's output (all 0 before the first).
    pub(crate) output: Output,
    pub(crate) sensor_count: u32,
}

impl Run {
    /// A fresh run; the error is firmware-core's (it names the field and range).
    pub fn new(params: &Parameters) -> Result<Run, ParameterError> {
        let processor = Processor::with_channels(&params.config, params.channels())?;
        Ok(Run {
            processor,
            frames: 0,
            output: Output::default(),
            sensor_count: params.config.sensor_count,
        })
    }

    /// Pushes `k` frames carrying `inputs` (one communication step).
    pub fn push_frames(&mut self, inputs: &Inputs, k: u64) {
        let mut frame = inputs.frame(self.frames, self.sensor_count);
        for _ in 0..k {
            frame.seq = self.frames;
            self.output = *self.processor.push_ref(&frame);
            self.frames = self.frames.wrapping_add(1);
        }
    }

    /// The last frame's output.
    pub fn output(&self) -> &Output {
        &self.output
    }

    /// Frames pushed so far (wrapping mod 2^32).
    pub fn frames(&self) -> u32 {
        self.frames
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_must_be_whole_frame_periods() {
        assert_eq!(frames_in_step(0.001, 1000.0), Ok(1));
        assert_eq!(frames_in_step(0.003, 1000.0), Ok(3));
        // 1e-9 relative: 1 ms * (1 + 5e-10) is one frame, 1 ms * (1 + 2e-9) is not.
        assert_eq!(frames_in_step(0.001 * (1.0 + 5e-10), 1000.0), Ok(1));
        assert!(frames_in_step(0.001 * (1.0 + 2e-9), 1000.0).is_err());
        for bad in [0.0, -0.001, 0.0004, 0.0015, f64::NAN, f64::INFINITY, 1e6] {
            let e = frames_in_step(bad, 1000.0).unwrap_err();
            assert!(e.contains(&format!("h = {bad} s")), "{e}");
            assert!(e.contains("1 / sample_rate_hz = 0.001 s"), "{e}");
        }
    }

    #[test]
    fn a_step_pushes_k_frames_numbered_from_zero() {
        let params = Parameters::default();
        let mut run = Run::new(&params).unwrap();
        let mut reference = Processor::with_channels(&params.config, params.channels()).unwrap();
        let inputs = Inputs([500_000, 500_001, 500_002, 500_003, 500_004, 7, 0]);
        run.push_frames(&inputs, 3);
        let mut last = Output::default();
        for seq in 0..3 {
            last = reference.push(&inputs.frame(seq, 5));
        }
        assert_eq!(run.frames(), 3);
        assert_eq!(run.output(), &last);
        assert_eq!(run.output().seq, 2);
    }

    #[test]
    fn odometer_bits_pass_unchanged_and_three_sensors_ignore_h4_h5() {
        let inputs = Inputs([1, 2, 3, 4, 5, -6, -1]);
        let f = inputs.frame(9, 3);
        assert_eq!(f.h_counts, [1, 2, 3, 0, 0]);
        assert_eq!((f.seq, f.pitch_counts), (9, -6));
        assert_eq!(f.odometer_counts as u32, u32::MAX);
        assert_eq!(inputs.frame(0, 5).h_counts, [1, 2, 3, 4, 5]);
    }
}
