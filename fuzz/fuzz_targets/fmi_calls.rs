//! A random program of TsdBridge's fmi2* functions, then the same bytes as a program of its
//! fmi3* functions (in-process, through the C ABI), under the oracles of `tsd_fuzz::fmi2` and
//! `tsd_fuzz::fmi3`.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use tsd_fuzz::{fmi2, fmi3, tsd_bridge};

type Fmu = (
    fmi2::Functions,
    fmi2::Spec,
    ::fmi3::import::Functions,
    fmi3::Spec3,
);

fuzz_target!(|data: &[u8]| {
    static FMU: OnceLock<Fmu> = OnceLock::new();
    let (api, spec, api3, spec3) = FMU.get_or_init(|| {
        (
            tsd_bridge::api(),
            tsd_bridge::spec(),
            tsd_bridge::api3(),
            tsd_bridge::spec3(),
        )
    });
    fmi2::run_program(api, spec, data);
    fmi3::run_program(api3, spec, spec3, data);
});
