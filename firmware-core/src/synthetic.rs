//! Synthetic TSD crossings from the reading model (host only): tests and the golden vectors
//! use these until recorded crossings from the engine are committed.
//!
//! A sensor at offset `e` reads `h = standoff + bounce + e * pitch - road(x + e) - bridge(x + e)`
//! (fmu/src/model/mod.rs owns the signs). Positions are integers in odometer counts, so the
//! same road point read by two sensors at two instants gives bit-identical heights; with
//! `quantise_components` every component is rounded to counts before summing, which makes the
//! cancellations in the indicators exact in integers.
#![forbid(unsafe_code)]

use crate::frame::{Frame, MAX_SENSORS};
use std::vec::Vec;

/// Everything that defines one synthetic crossing. SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// 3 or 5 sensors, front first, offsets `+spacing * ((n-1)/2 - i)` from the CG.
    pub sensor_count: usize,
    /// Sensor spacing, m.
    pub spacing_m: f64,
    /// Sensor height above the road at rest, m.
    pub standoff_m: f64,
    /// Frame rate, Hz.
    pub rate_hz: f64,
    /// Number of frames.
    pub frames: usize,
    /// CG position at frame 0, m from the bridge's left support.
    pub start_x_m: f64,
    /// Speed at frame 0, m/s.
    pub speed_m_s: f64,
    /// Constant acceleration, m/s^2 (speed is kept >= 0).
    pub acceleration_m_s2: f64,
    /// ISO 8608 level Gd(n0), m^3 (0 = smooth road); waviness 2, 0.05-4 cycle/m.
    pub road_gd: f64,
    /// Road phases seed.
    pub road_seed: u64,
    /// Tyre-patch moving average applied to the road, m (paper: 0.24 m; 0 = none): every
    /// road sinusoid is scaled by `sinc(n * tyre_patch_m)`.
    pub tyre_patch_m: f64,
    /// Bounce amplitude, m (0.956 Hz + 0.3 x amplitude at 8.83 Hz axle hop frequency).
    pub bounce_m: f64,
    /// Pitch amplitude, rad (1.651 Hz).
    pub pitch_rad: f64,
    /// Static bridge deflection under the two axles of the paper's vehicle (20 m span).
    pub bridge: bool,
    /// Sinha crack depth ratio at 13.5 m (0 = healthy).
    pub damage: f64,
    /// Gaussian noise on every reading, m (std).
    pub noise_m: f64,
    /// Gaussian noise on the measured pitch, rad (std).
    pub pitch_noise_rad: f64,
    /// Noise seed.
    pub noise_seed: u64,
    /// Round each component to counts before summing (exact-cancellation tests).
    pub quantise_components: bool,
    /// Round the pitch to a multiple of this many pitch counts (1 = plain rounding).
    pub pitch_quantum_counts: i64,
    /// Sensor resolution, m per count.
    pub sensor_resolution_m: f64,
    /// Pitch resolution, rad per count.
    pub pitch_resolution_rad: f64,
    /// Odometer resolution, m per count.
    pub odometer_resolution_m: f64,
    /// Odometer value at frame 0 (counts; wraps).
    pub odometer_start_counts: u32,
}

impl Scenario {
    /// The paper's 5-sensor crossing at 20 m/s: class A road (8e-6), bounce 2 mm, pitch 1 mrad,
    /// static bridge, 30 % crack, 5 um / 1e-7 rad noise; CG from -30 m to +30 m (3 s).
    pub fn paper_crossing() -> Scenario {
        Scenario {
            sensor_count: 5,
            spacing_m: 1.0,
            standoff_m: 0.5,
            rate_hz: 1000.0,
            frames: 3000,
            start_x_m: -30.0,
            speed_m_s: 20.0,
            acceleration_m_s2: 0.0,
            road_gd: 8e-6,
            road_seed: 1,
            tyre_patch_m: 0.24,
            bounce_m: 2e-3,
            pitch_rad: 1e-3,
            bridge: true,
            damage: 0.3,
            noise_m: 5e-6,
            pitch_noise_rad: 1e-7,
            noise_seed: 7,
            quantise_components: false,
            pitch_quantum_counts: 1,
            sensor_resolution_m: 1e-6,
            pitch_resolution_rad: 1e-8,
            odometer_resolution_m: 1e-6,
            odometer_start_counts: 0,
        }
    }

    /// Sensor offsets from the CG, m, front first.
    pub fn offsets_m(&self) -> Vec<f64> {
        let half = (self.sensor_count as f64 - 1.0) / 2.0;
        (0..self.sensor_count)
            .map(|i| self.spacing_m * (half - i as f64))
            .collect()
    }

    /// CG position of frame `k`, odometer counts from the bridge's left support.
    pub fn position_counts(&self, k: usize) -> i64 {
        let t = k as f64 / self.rate_hz;
        let a = self.acceleration_m_s2;
        let t_stop = if a < 0.0 {
            -self.speed_m_s / a
        } else {
            f64::INFINITY
        };
        let tt = t.min(t_stop);
        let x = self.start_x_m + self.speed_m_s * tt + 0.5 * a * tt * tt;
        (x / self.odometer_resolution_m).round() as i64
    }

    /// Road height at `x_counts` (odometer counts), m.
    pub fn road_m(&self, x_counts: i64) -> f64 {
        road_at(
            &self.road_components(),
            x_counts as f64 * self.odometer_resolution_m,
        )
    }

    /// The road as `(amplitude m, spatial frequency cycle/m, phase rad)` sinusoids: 120
    /// log-spaced bands in 0.05-4 cycle/m with amplitude `sqrt(2 Gd (n/0.1)^-2 dn)`.
    pub fn road_components(&self) -> Vec<(f64, f64, f64)> {
        if self.road_gd == 0.0 {
            return Vec::new();
        }
        let mut rng = SplitMix(self.road_seed);
        let bands = 120;
        let (lo, hi) = (0.05f64, 4.0f64);
        let r = (hi / lo).powf(1.0 / bands as f64);
        (0..bands)
            .map(|j| {
                let n = lo * r.powf(j as f64 + 0.5);
                let dn = lo * r.powi(j) * (r - 1.0);
                let psd = self.road_gd * (n / 0.1).powi(-2);
                let arg = std::f64::consts::PI * n * self.tyre_patch_m;
                let patch = if arg == 0.0 { 1.0 } else { arg.sin() / arg };
                (
                    (2.0 * psd * dn).sqrt() * patch,
                    n,
                    2.0 * std::f64::consts::PI * rng.uniform(),
                )
            })
            .collect()
    }

    /// Largest |second derivative| the road can have, 1/m (sum of `|amp| (2 pi n)^2`).
    pub fn road_curvature_bound(&self) -> f64 {
        if self.road_gd == 0.0 {
            return 0.0;
        }
        self.road_components()
            .iter()
            .map(|&(a, n, _)| a.abs() * (2.0 * std::f64::consts::PI * n).powi(2))
            .sum()
    }

    /// Largest |fourth derivative| the road can have, 1/m^3 (sum of `|amp| (2 pi n)^4`).
    pub fn road_fourth_derivative_bound(&self) -> f64 {
        self.road_components()
            .iter()
            .map(|&(a, n, _)| a.abs() * (2.0 * std::f64::consts::PI * n).powi(4))
            .sum()
    }

    /// Bounce at time `t`, m.
    pub fn bounce_m(&self, t: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI;
        self.bounce_m * ((w * 0.956 * t).sin() + 0.3 * (w * 8.83 * t + 0.4).sin())
    }

    /// Pitch at time `t`, rad, positive nose-up.
    pub fn pitch_at(&self, t: f64) -> f64 {
        self.pitch_rad * (2.0 * std::f64::consts::PI * 1.651 * t + 1.0).sin()
    }

    /// Static bridge displacement (up-positive, m) at `x` (m) with the CG at `x_cg` (m): two
    /// 95 157 N axles at `x_cg +- 2 m` on a 20 m simply supported beam, E I0 = 35e9 * 0.3333,
    /// with the Sinha crack (lc = 1.5 m at 13.5 m) by the unit-load method.
    pub fn bridge_m(&self, x: f64, x_cg: f64) -> f64 {
        if !self.bridge {
            return 0.0;
        }
        const L: f64 = 20.0;
        const EI0: f64 = 35e9 * 0.3333;
        const P: f64 = 95_157.0;
        if !(0.0..=L).contains(&x) {
            return 0.0;
        }
        let moment = |at: f64, xi: f64| {
            if xi <= at {
                xi * (L - at) / L
            } else {
                at * (L - xi) / L
            }
        };
        let mut w = 0.0;
        for a in [x_cg + 2.0, x_cg - 2.0] {
            if !(0.0..=L).contains(&a) {
                continue;
            }
            let (lo, hi) = if x <= a { (x, a) } else { (a, x) };
            // Healthy: w = P b x (L^2 - b^2 - x^2) / (6 E I L), x <= a, b = L - a.
            let b = L - hi;
            w += P * b * lo * (L * L - b * b - lo * lo) / (6.0 * EI0 * L);
            if self.damage > 0.0 {
                let (xc, lc) = (13.5, 1.5);
                let ic = (1.0 - self.damage).powi(3);
                let n = 120;
                let h = 2.0 * lc / n as f64;
                let mut extra = 0.0;
                for i in 0..=n {
                    let xi = xc - lc + i as f64 * h;
                    let ratio = 1.0 - (1.0 - ic) * (1.0 - (xi - xc).abs() / lc);
                    let wgt = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    extra += wgt * moment(a, xi) * moment(x, xi) * (1.0 / ratio - 1.0);
                }
                w += P * extra * h / 3.0 / EI0;
            }
        }
        -w
    }

    /// The frames (seq from 0, all sensor slots beyond `sensor_count` 0).
    pub fn frames(&self) -> Vec<Frame> {
        let mut noise = SplitMix(self.noise_seed);
        let offsets: Vec<i64> = self
            .offsets_m()
            .iter()
            .map(|e| (e / self.odometer_resolution_m).round() as i64)
            .collect();
        let res = self.sensor_resolution_m;
        let q = |v: f64| {
            if self.quantise_components {
                (v / res).round() * res
            } else {
                v
            }
        };
        let x0 = self.position_counts(0);
        let road = self.road_components();
        (0..self.frames)
            .map(|k| {
                let t = k as f64 / self.rate_hz;
                let x = self.position_counts(k);
                let x_m = x as f64 * self.odometer_resolution_m;
                let quantum = self.pitch_quantum_counts.max(1);
                let pitch_counts = (self.pitch_at(t) / self.pitch_resolution_rad / quantum as f64)
                    .round() as i64
                    * quantum;
                let pitch = pitch_counts as f64 * self.pitch_resolution_rad;
                let bounce = q(self.bounce_m(t));
                let mut h = [0i32; MAX_SENSORS];
                for (i, &e) in offsets.iter().enumerate() {
                    let e_m = e as f64 * self.odometer_resolution_m;
                    let xs = x + e;
                    let v = q(self.standoff_m) + bounce + q(e_m * pitch)
                        - q(road_at(&road, xs as f64 * self.odometer_resolution_m))
                        - q(self.bridge_m(xs as f64 * self.odometer_resolution_m, x_m))
                        + self.noise_m * noise.gauss();
                    h[i] = (v / res).round() as i32;
                }
                let measured = pitch + self.pitch_noise_rad * noise.gauss();
                Frame {
                    seq: k as u32,
                    h_counts: h,
                    pitch_counts: if self.pitch_noise_rad == 0.0 {
                        pitch_counts as i32
                    } else {
                        (measured / self.pitch_resolution_rad).round() as i32
                    },
                    odometer_counts: self.odometer_start_counts.wrapping_add((x - x0) as u32)
                        as i32,
                }
            })
            .collect()
    }
}

fn road_at(components: &[(f64, f64, f64)], x: f64) -> f64 {
    components
        .iter()
        .map(|&(amp, n, ph)| amp * (2.0 * std::f64::consts::PI * n * x + ph).cos())
        .sum()
}

/// SplitMix64: small, portable, seeded.
#[derive(Clone, Debug)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Standard normal (Box-Muller).
    pub fn gauss(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}
