//! A random program of TsdBridge's fmi2* functions (in-process, through the C ABI) under the
//! oracle of `tsd_fuzz::fmi2`.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use tsd_fuzz::{fmi2, tsd_bridge};

fuzz_target!(|data: &[u8]| {
    static FMU: OnceLock<(fmi2::Functions, fmi2::Spec)> = OnceLock::new();
    let (api, spec) = FMU.get_or_init(|| (tsd_bridge::api(), tsd_bridge::spec()));
    fmi2::run_program(api, spec, data);
});
