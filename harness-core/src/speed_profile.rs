//! Crossings whose speed changes along the road: [`SpeedProfile`] (the speed at each
//! front-axle position, set before every step through the FMU's `vehicle_speed` input, in
//! [`crate::engine::Runner::run_profile`]) and when such a crossing ends.

use crate::error::HarnessError;
use fmu::model::Params;

/// A crossing whose speed changes along the road, driven through the FMU's `vehicle_speed`
/// input (in-process: [`fmu::model::Simulation::set_speed`]): `start_speed` until the front axle reaches
/// `start_x`, constant acceleration (or deceleration) `(end_speed^2 - start_speed^2) /
/// (2 (end_x - start_x))` up to `end_x`, then `end_speed`. Positions in m from the bridge's
/// left support, speeds in m/s. Before each step the input is set to the speed at the front
/// axle's position at the step's start ([`SpeedProfile::speed_at`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedProfile {
    pub start_speed: f64,
    pub end_speed: f64,
    pub start_x: f64,
    pub end_x: f64,
}

impl SpeedProfile {
    /// Allowed speeds of a profile, m/s (the model allows (0, 100]; below 1 m/s a crossing
    /// would take minutes of simulated time).
    pub const SPEED_RANGE: (f64, f64) = (1.0, 100.0);

    /// Speed changing from `start_speed` to `end_speed` while the TSD is over the bridge:
    /// from the front axle (sensor A) entering, x_front = 0, to the rear axle leaving,
    /// x_front = span + axle_spacing.
    pub fn over_the_bridge(params: &Params, start_speed: f64, end_speed: f64) -> SpeedProfile {
        SpeedProfile {
            start_speed,
            end_speed,
            start_x: 0.0,
            end_x: params.span + params.axle_spacing,
        }
    }

    /// Constant acceleration between `start_x` and `end_x`, m/s^2 (negative: braking).
    pub fn acceleration(&self) -> f64 {
        (self.end_speed.powi(2) - self.start_speed.powi(2)) / (2.0 * (self.end_x - self.start_x))
    }

    /// Speed with the front axle at `x_front`, m/s: `v^2 = v0^2 + 2 a (x - start_x)`.
    pub fn speed_at(&self, x_front: f64) -> f64 {
        if x_front <= self.start_x {
            self.start_speed
        } else if x_front >= self.end_x {
            self.end_speed
        } else {
            (self.start_speed.powi(2) + 2.0 * self.acceleration() * (x_front - self.start_x)).sqrt()
        }
    }

    /// Checks the speeds ([`SpeedProfile::SPEED_RANGE`]) and `start_x < end_x`; the error
    /// names the field.
    pub fn validate(&self) -> Result<(), HarnessError> {
        let (lo, hi) = Self::SPEED_RANGE;
        for (name, v) in [
            ("start_speed", self.start_speed),
            ("end_speed", self.end_speed),
        ] {
            if !(lo..=hi).contains(&v) {
                return Err(HarnessError::Usage(format!(
                    "speed profile {name} = {v}: must be in [{lo}, {hi}] m/s"
                )));
            }
        }
        if !(self.start_x.is_finite() && self.end_x.is_finite() && self.start_x < self.end_x) {
            return Err(HarnessError::Usage(format!(
                "speed profile end_x = {}: must be finite and after start_x = {} m",
                self.end_x, self.start_x
            )));
        }
        Ok(())
    }

    /// The crossing's parameters: `params` with `speed` (the FMU's start value of
    /// `vehicle_speed`, and the speed of the noiseless pre-run that sizes SNR noise) set to
    /// `start_speed`.
    pub fn params(&self, params: &Params) -> Params {
        Params {
            speed: self.start_speed,
            ..params.clone()
        }
    }
}

/// When a speed-profile crossing ends: at the first sample with the rear axle off the bridge
/// (x_front >= span + axle_spacing, as [`Params::end_time`] at constant speed), then
/// `extra_time` more, whole steps.
pub(crate) struct ProfileEnd {
    end_x: f64,
    extra_steps: usize,
    /// Upper bound on the steps (the slowest speed all the way): an error beyond it.
    max_steps: usize,
}

impl ProfileEnd {
    pub(crate) fn new(params: &Params, profile: &SpeedProfile) -> ProfileEnd {
        let distance = params.approach_length + params.axle_spacing + params.span;
        let slowest = profile.start_speed.min(profile.end_speed);
        let extra_steps = (params.extra_time / params.dt - 1e-9).ceil().max(0.0) as usize;
        ProfileEnd {
            end_x: params.span + params.axle_spacing,
            extra_steps,
            max_steps: (distance / slowest / params.dt).ceil() as usize + extra_steps + 2,
        }
    }

    /// Whether the crossing goes on after sample `k` at `x_front`; `over` counts the
    /// samples since the end position was reached.
    pub(crate) fn more(
        &self,
        k: usize,
        x_front: f64,
        over: &mut Option<usize>,
    ) -> Result<bool, HarnessError> {
        if k >= self.max_steps {
            return Err(HarnessError::Runtime(format!(
                "speed-profile crossing did not end within {} steps",
                self.max_steps
            )));
        }
        if over.is_none() && x_front >= self.end_x {
            *over = Some(0);
        }
        Ok(match over {
            None => true,
            Some(n) if *n < self.extra_steps => {
                *n += 1;
                true
            }
            Some(_) => false,
        })
    }
}
