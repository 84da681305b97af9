//! firmware-core's on-vehicle [`firmware_core::Processor`] as an FMI 2.0 Co-Simulation FMU,
//! `TsdProcessor.fmu`: connected to `TsdBridge.fmu`'s Integer outputs (name for name) it
//! processes the simulated TSD frames exactly as the `tsd` harness and the vehicle do.
//!
//! The model room knows nothing of FMI:
//! - [`parameters`]: the parameters (firmware-core's `Config` fields, `filter`,
//!   `indicators`) and their defaults, the paper scenario as the harness runs it.
//! - [`variables`]: the variable table (names, types, units, ranges, start values) as rows
//!   of the layer's `fmi2::variables` machinery.
//! - [`run`]: the processing run and the timing rule (a step of k frame periods pushes k
//!   frames with the held inputs).
//! - [`model`]: [`model::ProcessorModel`], one instance's settings (parameters, inputs) and
//!   run, and its step.
//! - [`state_bytes`]: the model's part of a serialized FMU state, on the layer's writer
//!   (the run exact: firmware-core's state codec).
//!
//! The FMI side:
//! - [`fmi`]: [`fmi::TsdProcessorFmu`], the shared `fmi2` layer's `Model` on
//!   [`model::ProcessorModel`];
//!   the model description and documentation from the variable table.
//! - `abi`: the 34 `fmi2*` exports, one `fmi2::export_fmi2!` line (the only unsafe code is
//!   the layer's), compiled with the `export` feature only: the FMU's cdylib
//!   (`cargo xtask fmu`) has it; as a library next to `fmu` (whose exports have the same
//!   names) the crate leaves it out.
#![deny(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "export")]
mod abi;
pub mod fmi;
pub mod model;
pub mod parameters;
pub mod run;
pub mod state_bytes;
pub mod variables;
