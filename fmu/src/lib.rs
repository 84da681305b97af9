//! Vehicle–bridge interaction model of a Traffic Speed Deflectometer (TSD) crossing a simply
//! supported, Sinha-cracked FE beam, exported as an FMI 2.0 Co-Simulation FMU.
//!
//! Two rooms, as in the modelica Reference-FMUs:
//! - [`model`]: the physics (beam, crack, half-car, road, coupled integration, sensors, noise).
//!   It knows nothing of FMI.
//! - [`fmi`]: the FMI 2.0 layer: variable table, state machine and the `extern "C"` ABI. It is
//!   the only module that says `extern "C"` or uses `unsafe`.
#![deny(unsafe_code, unsafe_op_in_unsafe_fn)]

pub mod fmi;
pub mod model;
