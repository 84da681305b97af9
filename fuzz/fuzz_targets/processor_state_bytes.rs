//! TsdProcessor's `fmi2DeSerializeFMUstate` on arbitrary bytes (`tsd_fuzz::state_bytes`):
//! every state is cheap to restore (firmware-core's state codec, no rebuild).
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use tsd_fuzz::{fmi2, state_bytes, tsd_processor};

fuzz_target!(|data: &[u8]| {
    static FMU: OnceLock<(fmi2::Functions, fmi2::Spec)> = OnceLock::new();
    let (api, spec) = FMU.get_or_init(|| (tsd_processor::api(), tsd_processor::spec()));
    state_bytes::run(api, spec, data, |_| true);
});
