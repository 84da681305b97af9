//! FMI 2.0 Co-Simulation layer: the only room that speaks FMI.
//!
//! Generic FMI 2.0 parts (they know nothing of the bridge model):
//! - [`state_machine`]: phases, the standard's per-function masks, what fmi2Error / fmi2Fatal
//!   do to the phase.
//! - [`logger`]: the importer's logger and the log categories.
//! - [`fmu_states`]: the FMU-state handles one instance has issued.
//! - [`error`]: a call's non-OK status and reason.
//! - [`ffi`]: the C types of the standard headers and the one call into the importer (ABI).
//! - [`abi`]: the 34 `extern "C"` functions; NULL checks, slices, `catch_unwind` (ABI).
//!
//! The bridge model's FMU:
//! - [`variables`]: the variable table, the one source of truth for names, value references,
//!   types, units, descriptions, allowed ranges and start values (from `Params::default()`).
//! - [`model_description`]: `modelDescription.xml` (GUID = content hash) and
//!   `documentation/index.html`, generated from the table.
//! - [`instance`]: one instance in safe Rust: get/set, fmi2DoStep on
//!   [`crate::model::Simulation`], FMU state snapshots.
//! - [`state_bytes`]: the serialized FMU state.
//! - [`uri`]: `fmuResourceLocation` parsing.
//!
//! Only the ABI modules, [`abi`] and [`ffi`], may use `unsafe` (the crate denies it elsewhere).

pub mod abi;
pub mod error;
pub mod ffi;
pub mod fmu_states;
pub mod instance;
pub mod logger;
pub mod model_description;
pub mod state_bytes;
pub mod state_machine;
pub mod uri;
pub mod variables;
