//! The FMI 2.0 Co-Simulation layer every FMU of the workspace is built on, as in the modelica
//! Reference-FMUs: the generic parts here, each model in its own crate implementing
//! [`Model`] and exporting the C ABI with one [`export_fmi2!`] line.
//!
//! - [`ffi`]: the C ABI declared once: types, [`Status`], constants, callbacks, and one
//!   function-pointer type per exported function (the importer's view) (ABI).
//! - [`model`]: the [`Model`] trait and the [`Context`] each call gets.
//! - [`instance`]: [`Instance`], one instance in safe Rust: phase, experiment and time, logger,
//!   resources directory, string buffer, FMU-state handles, the model.
//! - [`abi`]: the 34 functions generic over the model: NULL checks, slices, phase masks,
//!   `catch_unwind`, logging and error-state transitions (ABI).
//! - [`export_fmi2!`]: the 34 `#[no_mangle] extern "C"` exports for one model.
//! - [`state_machine`]: phases, the standard's per-function masks, what fmi2Error / fmi2Fatal
//!   do to the phase.
//! - [`logger`]: the importer's logger and the log categories.
//! - [`fmu_states`]: the FMU-state handles one instance has issued.
//! - [`state`]: the framing of a serialized FMU state and the byte reader / writer a model uses.
//! - [`error`]: a call's non-OK status and reason.
//! - [`description`]: `modelDescription.xml` (GUID = content hash) and
//!   `documentation/index.html` from the model's info and scalar variables.
//! - [`allowed`]: [`allowed::Allowed`], the numbers a row accepts (declared `min`/`max`,
//!   checked by the table before the row's setter) and the texts of a refusal.
//! - [`variables`]: a model's variable table: typed rows, value-reference lookup, the atomic
//!   vector fmi2Set*, `<ScalarVariable>`s, the parameters' part of a serialized state.
//! - [`uri`]: `fmuResourceLocation` parsing.
//! - `import` (feature `import`): the FMI 2.0 importer: the 34 functions as one table (from a
//!   shared library or linked statically, `import_functions!`), an `.fmu` unpacked and loaded,
//!   instances freed on drop, a logger sound for any FMU, the model-description reader (ABI).
//!
//! Only the ABI modules, [`abi`], [`ffi`] and `import`, may use `unsafe` (the crate denies it
//! elsewhere).
#![deny(unsafe_code, unsafe_op_in_unsafe_fn)]

pub mod abi;
pub mod allowed;
pub mod description;
pub mod error;
mod export;
pub mod ffi;
pub mod fmu_states;
#[cfg(feature = "import")]
pub mod import;
pub mod instance;
pub mod logger;
pub mod model;
pub mod state;
pub mod state_machine;
pub mod uri;
pub mod variables;

pub use error::{CallError, CallResult};
pub use ffi::Status;
pub use instance::{Instance, MAX_COMMUNICATION_STEP, TIME_TOLERANCE};
pub use logger::{Category, Logger};
pub use model::{no_variables_of_type, Context, Experiment, Model};
pub use state::{StateReader, StateWriter, Stored};
pub use state_machine::{Phase, Standard};
