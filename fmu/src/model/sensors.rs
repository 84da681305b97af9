//! TSD displacement sensors (paper section 3, eq. 8–10) and the per-sample [`Outputs`].
//!
//! Sensor k sits at offset `e_k` from the CG (3 sensors: +2, 0, -2 m; 5 sensors: +2, +1, 0, -1,
//! -2 m; front first), i.e. at `x_k = x_front - axle_spacing / 2 + e_k`. Its reading is the
//! distance down to the surface under it, with everything up-positive (see `model` docs):
//! `h_k = standoff + bounce + e_k pitch - road(x_k) - bridge(x_k)`, `bridge(x_k)` being the beam
//! displacement at the sensor's own position from the element shape functions (0 off the
//! bridge). Readings in [`Outputs::h`] include noise but are not quantised; the integer counts
//! are `round(h / sensor_resolution)`.

use std::io::{self, Write};

/// Most sensors of any layout.
pub const MAX_SENSORS: usize = 5;

/// One output sample (SI units; sign conventions in the `model` module docs).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Outputs {
    /// Time, s.
    pub t: f64,
    /// Front-axle position from the left support, m.
    pub x_front: f64,
    /// Body bounce y_s, m (up-positive).
    pub bounce: f64,
    /// Body pitch θ_s, rad (nose-up positive).
    pub pitch: f64,
    /// Axle hops y_u1 (front), y_u2 (rear), m.
    pub axle: [f64; 2],
    /// Total tyre contact forces (static + dynamic), N, compression positive.
    pub force: [f64; 2],
    /// Beam displacement at midspan, m.
    pub w_mid: f64,
    /// Sensor readings incl. noise, not quantised, m; slots >= n_sensors are 0.
    pub h: [f64; MAX_SENSORS],
    /// Road height under each sensor, m.
    pub road: [f64; MAX_SENSORS],
    /// Beam displacement under each sensor, m (0 off the bridge).
    pub bridge: [f64; MAX_SENSORS],
    /// `round(h / sensor_resolution)`, saturating.
    pub h_counts: [i32; MAX_SENSORS],
    /// Pitch plus its measurement noise, rad.
    pub pitch_measured: f64,
    /// `round(pitch_measured / pitch_resolution)`, saturating.
    pub pitch_counts: i32,
    /// `round((x_front - x_front(0)) / odometer_resolution)`, wrapping modulo 2^32.
    pub odometer_counts: i32,
    /// Number of sensors in use.
    pub n_sensors: usize,
}

impl Outputs {
    /// The noise channels' values of this sample ([`crate::model::noise::CHANNELS`]): the
    /// readings `h` (0 for sensors the layout lacks), then the pitch (the clean signal D the
    /// noise of eq. 12 is added to; the SNR's var(D) is taken over them).
    pub fn noise_channels(&self) -> [f64; MAX_SENSORS + 1] {
        let mut c = [0.0; MAX_SENSORS + 1];
        c[..MAX_SENSORS].copy_from_slice(&self.h);
        c[MAX_SENSORS] = self.pitch;
        c
    }

    /// What the 3-sensor TSD (A, B, C at +2, 0, -2 m) records on a crossing, from this sample
    /// of the 5-sensor TSD (its A, C, E) on the same crossing. Bit-identical to running the
    /// 3-sensor layout with the same other parameters: the sensors do not touch the dynamics,
    /// and each sensor's noise stream is keyed by its position
    /// ([`crate::model::SensorLayout::slots_in_five`]). `None` unless this is a 5-sensor sample.
    pub fn three_sensor_subset(&self) -> Option<Outputs> {
        use crate::model::SensorLayout;
        if self.n_sensors != SensorLayout::Five.count() {
            return None;
        }
        let mut o = Outputs {
            h: [0.0; MAX_SENSORS],
            road: [0.0; MAX_SENSORS],
            bridge: [0.0; MAX_SENSORS],
            h_counts: [0; MAX_SENSORS],
            n_sensors: SensorLayout::Three.count(),
            ..*self
        };
        for (k, &slot) in SensorLayout::Three.slots_in_five().iter().enumerate() {
            o.h[k] = self.h[slot];
            o.road[k] = self.road[slot];
            o.bridge[k] = self.bridge[slot];
            o.h_counts[k] = self.h_counts[slot];
        }
        Some(o)
    }
}

/// `round(value / resolution)` as i32, saturating (NaN gives 0).
pub fn counts(value: f64, resolution: f64) -> i32 {
    (value / resolution).round() as i32
}

/// `round(value / resolution)` modulo 2^32 as i32 (two's complement wrap).
pub fn wrapping_counts(value: f64, resolution: f64) -> i32 {
    let c = (value / resolution).round();
    (c.rem_euclid(4_294_967_296.0) as u64 as u32) as i32
}

impl Outputs {
    /// CSV header `t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1..hN,road1..roadN,
    /// bridge1..bridgeN` (no newline).
    pub fn csv_header(n_sensors: usize) -> String {
        let mut s = String::from("t,x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid");
        for prefix in ["h", "road", "bridge"] {
            for k in 1..=n_sensors {
                s.push_str(&format!(",{prefix}{k}"));
            }
        }
        s
    }

    /// Writes this sample as one CSV line (with newline) matching [`Outputs::csv_header`].
    /// Floats use Rust's shortest round-trip representation.
    pub fn write_csv_row<W: Write>(&self, w: &mut W) -> io::Result<()> {
        write!(
            w,
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            self.t,
            self.x_front,
            self.bounce,
            self.pitch,
            self.axle[0],
            self.axle[1],
            self.force[0],
            self.force[1],
            self.w_mid
        )?;
        for column in [&self.h, &self.road, &self.bridge] {
            for v in &column[..self.n_sensors] {
                write!(w, ",{v:?}")?;
            }
        }
        writeln!(w)
    }
}
