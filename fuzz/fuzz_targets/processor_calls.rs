//! A random program of TsdProcessor's fmi2* functions (in-process; the layer's functions for
//! its model, `fmi2::fmi2_functions!`) under the oracle of `tsd_fuzz::fmi2`.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use tsd_fuzz::{fmi2, tsd_processor};

fuzz_target!(|data: &[u8]| {
    static FMU: OnceLock<(fmi2::Functions, fmi2::Spec)> = OnceLock::new();
    let (api, spec) = FMU.get_or_init(|| (tsd_processor::api(), tsd_processor::spec()));
    fmi2::run_program(api, spec, data);
});
