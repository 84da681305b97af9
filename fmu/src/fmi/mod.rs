//! The bridge model's FMU on the generic FMI 2.0 layer, the `fmi2` crate (state machine,
//! logger, FMU-state handles, the C ABI, the model-description writer). This room holds only
//! what is the bridge's:
//!
//! - [`variables`]: the variable table, the one source of truth for names, value references,
//!   types, units, descriptions, allowed ranges and start values (from `Params::default()`).
//! - [`model_description`]: the bridge's model info and its table as the layer's descriptors,
//!   hence `modelDescription.xml` (GUID = content hash) and `documentation/index.html`.
//! - [`instance`]: [`instance::TsdBridge`], the [`fmi2::Model`]: get/set and fmi2DoStep on
//!   [`crate::model::Simulation`], FMU state snapshots.
//! - [`state_bytes`]: the bridge's part of a serialized FMU state.
//! - [`abi`]: the 34 `extern "C"` exports, one `fmi2::export_fmi2!` line (ABI).
//!
//! Only the ABI module, [`abi`], may use `unsafe` (the crate denies it elsewhere).

pub mod abi;
pub mod instance;
pub mod model_description;
pub mod state_bytes;
pub mod variables;
