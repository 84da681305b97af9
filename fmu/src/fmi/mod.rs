//! FMI 2.0 Co-Simulation layer (issue 5): the only room that speaks FMI.
//!
//! - [`variables`]: the variable table, the one source of truth for names, value references,
//!   types, units, descriptions and start values (from `Params::default()`).
//! - [`model_description`]: `modelDescription.xml` (GUID = content hash) and
//!   `documentation/index.html`, generated from the table.
//! - [`instance`]: one instance in safe Rust: phases and per-function masks, logging
//!   categories, get/set, fmi2DoStep on [`crate::model::Simulation`], FMU state snapshots.
//! - [`state_bytes`]: the serialized FMU state.
//! - [`uri`]: `fmuResourceLocation` parsing.
//! - [`abi`]: the 34 `extern "C"` functions; NULL checks, slices, `catch_unwind`.
//! - [`ffi`]: the C types of the standard headers.

pub mod abi;
pub mod ffi;
pub mod instance;
pub mod model_description;
pub mod state_bytes;
pub mod uri;
pub mod variables;
