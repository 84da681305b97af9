//! The bridge model's FMU on the generic FMI 2.0 layer, the `fmi2` crate (state machine,
//! logger, FMU-state handles, the C ABI, the model-description writer). This room holds only
//! what is the bridge's:
//!
//! - [`variables`]: the variable table (rows on the layer's [`fmi2::variables`] machinery),
//!   the one source of truth for names, value references, types, units, descriptions, allowed
//!   ranges and start values (from `Params::default()`).
//! - [`model_description`]: the bridge's model info and its table as the layer's descriptors,
//!   hence `modelDescription.xml` (GUID = content hash) and `documentation/index.html`.
//! - [`instance`]: [`instance::TsdBridge`], the [`fmi2::Model`]: get/set and fmi2DoStep on
//!   [`crate::model::Simulation`], FMU state snapshots.
//! - [`state_bytes`]: the bridge's part of a serialized FMU state.
//! - `abi`: the `fmi2*` and `fmi3*` `extern "C"` exports, one `fmi2::export_fmi2!` and one
//!   `fmi3::export_fmi3!` line (ABI), compiled with the `export` feature only, as in
//!   processor-fmu: the FMU's cdylib (`cargo xtask fmu`) has it; as a library next to
//!   `processor-fmu` (whose exports have the same names) the crate leaves it out.
//!
//! Only the ABI module may use `unsafe` (the crate denies it elsewhere).

#[cfg(feature = "export")]
pub mod abi;
pub mod instance;
pub mod model_description;
pub mod state_bytes;
pub mod variables;

pub use variables::{integer_output, parameter_values};

/// The frame's channel names (`h1_counts` .. `h5_counts`, `pitch_counts`,
/// `odometer_counts`): the bridge's Integer outputs the processor consumes, name for name.
///
/// ```
/// let o = fmu::model::Outputs { pitch_counts: 4, ..Default::default() };
/// assert_eq!(fmu::fmi::integer_output(fmu::fmi::FRAME_CHANNELS[5], &o), Some(4));
/// ```
pub use frame_channels::CHANNELS as FRAME_CHANNELS;
