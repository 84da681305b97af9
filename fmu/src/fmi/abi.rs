//! The 34 FMI 2.0 common and Co-Simulation functions of TsdBridge, `extern "C"`, unmangled:
//! the layer's generic functions ([`fmi2::abi`]) for [`TsdBridge`]. The one module of the
//! crate that may use `unsafe` (the exports are `unsafe extern "C" fn`s; their contract is the
//! FMI 2.0 one).
#![allow(unsafe_code)]

use super::instance::TsdBridge;

fmi2::export_fmi2!(TsdBridge);

/// The names of the exported functions (the 34 of FMI 2.0 common + Co-Simulation), for tests.
pub use fmi2::ffi::FUNCTION_NAMES as EXPORTED;
