//! TsdBridge's `fmi2DeSerializeFMUstate` on arbitrary bytes (`tsd_fuzz::state_bytes`), states
//! whose parameters would rebuild an expensive model skipped (`tsd_bridge::cheap_enough`).
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;
use tsd_fuzz::{fmi2, state_bytes, tsd_bridge};

fuzz_target!(|data: &[u8]| {
    static FMU: OnceLock<(fmi2::Functions, fmi2::Spec)> = OnceLock::new();
    let (api, spec) = FMU.get_or_init(|| (tsd_bridge::api(), tsd_bridge::spec()));
    state_bytes::run(api, spec, data, tsd_bridge::cheap_enough);
});
