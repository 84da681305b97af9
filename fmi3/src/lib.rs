//! The FMI 3.0 Co-Simulation ABI of the workspace's FMUs, on the shared pieces of the `fmi2`
//! layer: a model is written once ([`fmi2::Model`] on a [`fmi2::variables::Table`]) and
//! exported through both ABIs from one binary, `fmi2::export_fmi2!(M)` and
//! [`export_fmi3!`]`(M)`.
//!
//! Shared with FMI 2.0 (in `fmi2`): the instance ([`fmi2::Instance`], called through
//! [`fmi2::Standard::Fmi3`]), the variable table's get/set and checks, the state machine and
//! its masks, the FMU-state handles and the serialized-state frame, the logger and its
//! categories, the guard of every call (`catch_unwind`, logging, error-state transitions).
//! Here:
//!
//! - [`ffi`]: the FMI 3.0 C ABI declared once: types, statuses, callbacks, one function-pointer
//!   type per function (the exporter and the importer use the same declarations) (ABI).
//! - [`model`]: [`Model`] (the instantiation token on top of the fmi2 model) and the FMI 3.0
//!   [`model::Type`] of each row (Float64, Int32, UInt32, String).
//! - [`abi`]: the FMI 3.0 functions generic over the model (ABI).
//! - [`export_fmi3!`]: the `#[no_mangle]` exports for one model.
//! - [`description`]: the FMI 3.0 `modelDescription.xml` from the model's info and rows.
//! - `import` (feature `import`): the FMI 3.0 importer (ABI).
#![deny(unsafe_code, unsafe_op_in_unsafe_fn)]

pub mod abi;
pub mod description;
mod export;
pub mod ffi;
#[cfg(feature = "import")]
pub mod import;
pub mod model;

pub use model::Model;
