//! A model sample as the firmware frame the vehicle's processor receives: its sensor counts,
//! measured-pitch counts and odometer counts, exactly what the FMU's Integer outputs carry.

use firmware_core::Frame;
use fmu::model::Outputs;

/// The firmware frame of one model sample (sequence number = sample index).
///
/// ```rust
/// use fmu::model::{Params, RoadKind, Simulation};
/// use harness_core::frame::frame_of;
///
/// let sim = Simulation::new(Params { road: RoadKind::Smooth, ..Params::default() }).unwrap();
/// let frame = frame_of(0, sim.outputs());
/// assert_eq!(frame.h_counts, [500_000; 5]); // 0.5 m standoff at rest, 1 um counts
/// assert_eq!((frame.pitch_counts, frame.odometer_counts), (0, 0));
/// ```
pub fn frame_of(seq: u32, o: &Outputs) -> Frame {
    Frame {
        seq,
        h_counts: o.h_counts,
        pitch_counts: o.pitch_counts,
        odometer_counts: o.odometer_counts,
    }
}
