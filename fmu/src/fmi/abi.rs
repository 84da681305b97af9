//! The FMI 2.0 and FMI 3.0 functions of TsdBridge, `extern "C"`, unmangled: the layers'
//! generic functions ([`fmi2::abi`], [`fmi3::abi`]) for [`TsdBridge`]. The one binary is the
//! FMI 2.0 FMU's `binaries/linux64/TsdBridge.so` and the FMI 3.0 FMU's
//! `binaries/x86_64-linux/TsdBridge.so`. The one module of the crate that may use `unsafe` (the
//! exports are `unsafe extern "C" fn`s; their contract is the standard's).
#![allow(unsafe_code)]

use super::instance::TsdBridge;

fmi2::export_fmi2!(TsdBridge);
fmi3::export_fmi3!(TsdBridge);

/// The names of the exported functions (the 34 of FMI 2.0 common + Co-Simulation), for tests.
pub use fmi2::ffi::FUNCTION_NAMES as EXPORTED;

/// The names of the exported FMI 3.0 functions (every function of `fmi3Functions.h`).
pub use fmi3::ffi::FUNCTION_NAMES as EXPORTED_FMI3;
