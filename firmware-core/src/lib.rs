//! no_std TSD processing for the on-vehicle processor: the code that would run on the
//! TSD's embedded computer. No heap, no panic path, bit-exact on the host and on Cortex-M4F/M7.
//!
//! Every 1 ms a [`Frame`] arrives (sequence number, sensor readings in counts, measured pitch in
//! counts, cumulative odometer in counts). [`Processor::push`] turns it into an [`Output`]:
//! the travelled distance, the raw time-shifted indicators and the same indicators filtered by
//! a 9th-order Butterworth low-pass in two arithmetic variants (Q31 fixed point and f32), plus
//! status flags ([`status`]).
//!
//! # Reading model and indicators
//! A sensor at offset `e` from the CG (m, forward positive) reads (fmu/src/model/mod.rs owns the
//! sign conventions) `h = standoff + bounce + e * pitch - road(x + e) - bridge(x + e)`.
//!
//! With sensor spacing `s` (front sensor first) and `t1` the instant at which the vehicle was
//! the shift distance behind its position at `t2` (the current frame):
//! - **curvature** (eq. 11, sensors A, B, C, shift `s`):
//!   `C(t2) = (hA - hB)(t1) - (hB - hC)(t2)`. Standoff, bounce and road cancel exactly; what
//!   is left is `s * (pitch(t1) - pitch(t2))` plus the bridge's curvature-like difference.
//! - **curvature without pitch** (section 4): each half has its pitch term `s * pitch` removed
//!   using the measured pitch, `Cnp(t2) = (hA - hB - s p)(t1) - (hB - hC - s p)(t2)`, leaving
//!   only bridge terms. (Sensor offsets differ by `s`, so `(eA - eB) p = (eB - eC) p = s p`.)
//!   In sensor counts the term is `s * pitch_counts * pitch_resolution / sensor_resolution`
//!   (0.01 count per pitch count for 1 m, 1e-8 rad, 1 um), computed as one 32 x 32 -> 64-bit
//!   product with a multiplier scaled by the largest power of two that fits 31 bits
//!   (`config::Derived::pitch_multiplier`), rounded to Q14.
//! - **kurtosis** (eq. 14, 5 sensors A..E, shift `2 s`):
//!   `K(t2) = (hA - 2hB + hC)(t1) - (hC - 2hD + hE)(t2)`; the pitch weights
//!   `eA - 2 eB + eC = 0` so bounce, pitch and road all cancel.
//!
//! The first half of each indicator is stored against travelled distance in a heapless ring
//! ([`shift::ShiftLines`]) and read back by cubic (4-point Lagrange) interpolation at exactly
//! `distance - shift`, so the road still cancels while the vehicle accelerates or brakes (the
//! paper's "adjustment"); the speed range and the leakage bound are in [`shift`].
//!
//! # Number formats
//! Indicators are `i32` in **Q14 sensor counts** (`value / 2^14` counts; with 1 um counts the
//! LSB is 61 pm). Read as Q31 this is a fraction of the full scale `2^17` counts (131 mm at
//! 1 um), which is exactly what the fixed-point filter takes. With integer inputs and a shift
//! that lands on a stored sample (constant speed, shift a multiple of the step) the raw
//! curvature and kurtosis are exact integers.
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]

#[cfg(any(feature = "host", feature = "std"))]
extern crate std;

pub mod butterworth;
pub mod channels;
pub mod config;
pub mod ffi;
pub mod frame;
pub mod golden;
pub mod hash;
pub mod processor;
pub mod shift;
pub mod state;
#[cfg(feature = "host")]
pub mod synthetic;

pub use channels::{Channels, FilterVariant};
pub use config::{Config, ConfigError, ConfigField, ShiftMode};
pub use frame::{status, Frame, FrameQueue, Indicator, Output, MAX_SENSORS};
pub use processor::Processor;

/// Bare-metal panic handler, required because the C staticlib is a final artefact. It is
/// never reached: the release target build contains no panic path (no `core::panicking`
/// symbol, checked by `cargo xtask test`). A Rust firmware with its own handler enables the
/// `external-panic-handler` feature.
#[cfg(all(target_os = "none", not(feature = "external-panic-handler")))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}

/// Fractional bits of the indicator format (Q14 sensor counts, see the crate docs).
pub const INDICATOR_FRAC_BITS: u32 = 14;
/// Largest magnitude an indicator or a stored half may have, in whole sensor counts
/// (`2^17`): larger values are clamped and flagged [`status::SATURATED`].
pub const INDICATOR_LIMIT_COUNTS: i32 = 1 << (31 - INDICATOR_FRAC_BITS);
