//! The harness's core: crossings of the TsdBridge FMU (driven through the FMI 2.0 C ABI) or of
//! the in-process model (the test oracle), processed by firmware-core; the bridge↔processor
//! contract, co-simulation of both FMUs, their SSP package, and Monte Carlo campaigns. No
//! command line and no figures: the `tsd` binary parses options, `studies` writes reports.
//!
//! - the FMU is driven through the layer's importer, `fmi2::import`.
//! - [`engine`]: crossings from the FMU (the product path) or the in-process model (oracle);
//!   [`speed_profile`]: crossings whose speed changes along the road;
//!   [`default_fmu`]: where `tsd` looks for the default FMU (`$TSD_FMU`, next to itself).
//! - [`frame`]: a model sample as a firmware-core frame.
//! - [`processing`]: samples → firmware-core frames → `Processor`; position axis, group
//!   delay, comparison of a damaged crossing with its healthy reference.
//! - [`clean`]: each distinct noiseless crossing simulated once, its noise added per
//!   crossing by the model's code (what campaigns run).
//! - [`processed`]: the processor's outputs by TsdProcessor.fmu's names.
//! - [`crossing_csv`]: one crossing as CSV (`tsd simulate`).
//! - [`coupling`], [`cosim`], [`ssp`]: TsdBridge.fmu coupled with TsdProcessor.fmu: by
//!   this importer as the master (`tsd cosim`) and as an SSP package (`tsd ssp`).
//! - [`recording`]: recordings from a TSD's logger (`tsd process`, `tsd compare`): the CSV
//!   dialects read in one streaming pass, the stretch around each bridge kept, odometers
//!   aligned by the road, the healthy expectation regressed on speed, one verdict per crossing.
//! - [`campaign`]: Monte Carlo grids on worker threads (one FMU instance each), shards,
//!   merge; [`journal`]: campaign output that survives kills.
//! - [`user_commands`]: the commands messages tell the user to run.
//! - [`atomic`]: files written whole or not at all; [`output`]: `--out` file or stdout; [`error`]: the error type and its exit codes; bad input names its settings field
//!   ([`error::Message`]), the binary spells the field as its option.
#![deny(unsafe_code, unsafe_op_in_unsafe_fn)]

pub mod atomic;
pub mod campaign;
pub mod clean;
pub mod cosim;
pub mod coupling;
pub mod crossing_csv;
pub mod default_fmu;
pub mod engine;
pub mod error;
pub mod frame;
pub mod journal;
pub mod output;
pub mod processed;
pub mod processing;
pub mod recording;
pub mod speed_profile;
pub mod ssp;
pub mod user_commands;

pub use error::HarnessError;
