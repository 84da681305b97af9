//! fmi2DeSerializeFMUstate with arbitrary bytes; a state it accepts is restored
//! (fmi2SetFMUstate) and stepped (three fmi2DoStep of 1 ms), under the oracle of
//! `tsd_fuzz::fmi2` (no crash or panic, every error logged).
//!
//! Input: one mode byte, then the state bytes. Mode bit 0: the harness writes the current GUID
//! over bytes 8..46; bit 1: it recomputes the trailing checksum (SHA-256, first 8 bytes), so
//! that mutations reach the parser behind the checksum.
#![no_main]
use fmu::fmi::ffi::{Byte, FmuState, Status, FMI2_TRUE};
use libfuzzer_sys::fuzz_target;
use sha2::{Digest, Sha256};
use std::sync::OnceLock;
use tsd_fuzz::{fmi2, tsd_bridge};

fuzz_target!(|data: &[u8]| {
    static FMU: OnceLock<(fmi2::Api, fmi2::Spec)> = OnceLock::new();
    let (api, spec) = FMU.get_or_init(|| (tsd_bridge::api(), tsd_bridge::spec()));
    let Some((&mode, bytes)) = data.split_first() else {
        return;
    };
    let mut bytes = bytes.to_vec();
    let guid = fmu::fmi::model_description::guid();
    if mode & 1 != 0 && bytes.len() >= 8 + guid.len() {
        bytes[8..8 + guid.len()].copy_from_slice(guid.as_bytes());
    }
    if mode & 2 != 0 && bytes.len() >= 16 {
        let n = bytes.len() - 8;
        let sum = Sha256::digest(&bytes[..n]);
        bytes[n..].copy_from_slice(&sum[..8]);
    }
    if !tsd_bridge::cheap_enough(&bytes) {
        return;
    }
    let mut s = fmi2::Session::open(api, spec);
    let mut state: FmuState = std::ptr::null_mut();
    let status = s.call("fmi2DeSerializeFMUstate", |a, c| unsafe {
        (a.deserialize_fmu_state)(c, bytes.as_ptr() as *const Byte, bytes.len(), &mut state)
    });
    if status != Status::Ok {
        return;
    }
    assert!(!state.is_null(), "accepted state without a handle");
    if s.call("fmi2SetFMUstate", |a, c| unsafe {
        (a.set_fmu_state)(c, state)
    }) != Status::Ok
    {
        return;
    }
    let mut t = s.time().unwrap_or(0.0);
    for _ in 0..3 {
        let h = 1e-3;
        if s.call("fmi2DoStep", |a, c| unsafe {
            (a.do_step)(c, t, h, FMI2_TRUE)
        }) != Status::Ok
        {
            break;
        }
        t += h;
    }
    // The restored state serializes again (round trip of what was accepted).
    let mut size = 0usize;
    if s.call("fmi2SerializedFMUstateSize", |a, c| unsafe {
        (a.serialized_fmu_state_size)(c, state, &mut size)
    }) == Status::Ok
    {
        let mut again = vec![0u8; size];
        let st = s.call("fmi2SerializeFMUstate", |a, c| unsafe {
            (a.serialize_fmu_state)(c, state, again.as_mut_ptr() as *mut Byte, size)
        });
        assert_eq!(st, Status::Ok);
    }
});
