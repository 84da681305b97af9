//! The names of the TSD frame's channels, in `firmware_core::Frame` order (`h_counts[0..5]`,
//! `pitch_counts`, `odometer_counts`): TsdBridge's Integer outputs and TsdProcessor's inputs,
//! name for name. Its own crate so that both FMU crates (which know nothing of each other, and
//! the bridge nothing of firmware-core) and the harness take them from one place.
//!
//! ```
//! assert_eq!(frame_channels::CHANNELS[0], "h1_counts");
//! assert_eq!(frame_channels::CHANNELS.len(), frame_channels::SENSORS + 2);
//! ```
#![no_std]

/// Sensor channels of a frame (`h1_counts` .. `h5_counts`).
pub const SENSORS: usize = 5;

/// Every channel of a frame, in frame order.
pub const CHANNELS: [&str; SENSORS + 2] = [
    "h1_counts",
    "h2_counts",
    "h3_counts",
    "h4_counts",
    "h5_counts",
    "pitch_counts",
    "odometer_counts",
];
