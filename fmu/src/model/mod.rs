//! The model room: physics of a TSD half-car crossing a simply supported FE beam with a Sinha
//! crack (paper sections 2–5). Nothing here knows about FMI.
//!
//! # Sign conventions (the one place they are written)
//! - Vertical displacements (bounce, axle hops, bridge, road height) are **up-positive**, in m.
//! - Pitch is **positive nose-up** (front of the body moves up), in rad.
//! - Longitudinal position `x` is measured in m from the bridge's **left support** in the
//!   direction of travel; the approach is at negative `x`, the bridge occupies `0 ..= span`.
//! - Sensor and axle offsets are measured from the body's centre of gravity, positive forward.
//!   A point at offset `e` on the body moves up by `bounce + e * pitch`.
//! - Contact forces are the total tyre force (static + dynamic), **compression positive**.
//! - Vehicle DOFs are measured from the static-equilibrium position on a level rigid road;
//!   gravity enters only through the static axle loads `P` (eq. 2).
//! - A sensor reading is the distance from the sensor down to the surface under it
//!   (eq. 8–10), with everything up-positive:
//!   `h = standoff + (bounce + e * pitch) - road(x) - bridge(x)`, `bridge(x)` being the bridge
//!   displacement at the sensor's own position (0 off the bridge). The paper's eq. 8–10 are the
//!   same equation written with bounce and bridge displacement measured downwards.
//!
//! # Modelling choices not fixed by the paper
//! - Pitch inertia 24 000 kg m² (the paper gives none); CG midway between the axles.
//! - The tyres never lose contact: loss of contact is **not modelled** (a negative total tyre
//!   force would be reported as is).
//! - The vehicle starts in static equilibrium on the road under its wheels with the front axle
//!   `approach_length` (100 m) before the bridge; the beam starts at rest (self-weight
//!   deflection excluded: beam displacements are measured from it).
//! - Road, carpet, track draw and tyre patch: see [`road`]. Noise: see [`noise`].
//!
//! The public contract used by the FMI layer and the harness is [`Params`], [`Outputs`] and
//! [`Simulation`].

pub mod banded;
pub mod beam;
pub mod coupling;
pub mod floor;
pub mod half_car;
pub mod integrator;
pub mod noise;
pub mod noise_adder;
pub mod params;
pub mod pre_run_cache;
pub mod ranges;
pub mod road;
pub mod sensors;
pub mod simulation;
pub mod sinha_crack;
pub mod spellings;

pub use noise_adder::{NoiseAdder, NormalDraws};
pub use params::*;
pub use pre_run_cache::PreRunCache;
pub use ranges::{readable, ParamError, Range};
pub use sensors::Outputs;
pub use simulation::{DynamicState, ModelError, Simulation};

/// Inputs of the tests that compare the library-call-free roundings (floor, counts) with the
/// library's.
#[cfg(test)]
pub(crate) mod test_values {
    /// `n` pseudo-random f64 bit patterns (every exponent, NaNs and infinities included), each
    /// followed by a value uniform in `[-half, half)`.
    pub fn patterns_and_uniform(n: usize, half: f64) -> Vec<f64> {
        let mut z = 0x9E37_79B9_7F4A_7C15u64;
        let mut xs = Vec::with_capacity(2 * n);
        for _ in 0..n {
            z = z
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            xs.push(f64::from_bits(z));
            xs.push((z >> 11) as f64 / (1u64 << 53) as f64 * (2.0 * half) - half);
        }
        xs
    }
}
