//! TsdProcessor's `fmi2DeSerializeFMUstate`, then its `fmi3DeserializeFMUState`, on arbitrary
//! bytes (`tsd_fuzz::state_bytes`, `tsd_fuzz::fmi3::run_state_bytes`).
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use tsd_fuzz::{fmi2, fmi3, state_bytes, tsd_processor};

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
            tsd_processor::api(),
            tsd_processor::spec(),
            tsd_processor::api3(),
            tsd_processor::spec3(),
        )
    });
    state_bytes::run(api, spec, data, |_| true);
    fmi3::run_state_bytes(api3, spec, spec3, data, |_| true);
});
