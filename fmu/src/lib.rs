//! Vehicle–bridge interaction model of a Traffic Speed Deflectometer (TSD) crossing a simply
//! supported, Sinha-cracked FE beam, exported as an FMI 2.0 Co-Simulation FMU.
//!
//! Two rooms, as in the modelica Reference-FMUs:
//! - [`model`]: the physics (beam, crack, half-car, road, coupled integration, sensors, noise).
//!   It knows nothing of FMI.
//! - [`fmi`]: the bridge's FMU on the generic FMI 2.0 layer (the `fmi2` crate): variable table,
//!   model description, the [`fmi2::Model`] implementation, and the one `export_fmi2!` line
//!   that exports the C ABI (the only module that uses `unsafe`).
#![deny(unsafe_code, unsafe_op_in_unsafe_fn)]

pub mod fmi;
pub mod model;
