//! fmi2DeSerializeFMUstate with arbitrary bytes; a state it accepts is restored
//! (fmi2SetFMUstate) and stepped (three fmi2DoStep of 1 ms), then serialized again, and those
//! bytes must be accepted too; under the oracle of `tsd_fuzz::fmi2` (no crash or panic, every
//! error logged).
//!
//! Input: one mode byte, then the state bytes. Mode bit 0: the harness writes the current GUID
//! over bytes 8..46; bit 1: it recomputes the trailing checksum (SHA-256, first 8 bytes), so
//! that mutations reach the parser behind the checksum.
#![no_main]
use ::fmi2::ffi::{Byte, FmuState, Status, FMI2_TRUE};
use libfuzzer_sys::fuzz_target;
use sha2::{Digest, Sha256};
use std::cell::RefCell;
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
    // One instance for all inputs (instantiation would dominate). It keeps the last restored
    // simulation, which the FMU clones for a state with the same parameters, as for an
    // importer restoring states of its own run.
    thread_local! {
        static SESSION: RefCell<Option<fmi2::Session<'static>>> = const { RefCell::new(None) };
    }
    SESSION.with(|cell| {
        let mut cell = cell.borrow_mut();
        let s = cell.get_or_insert_with(|| fmi2::Session::open(api, spec));
        fmi2::clear_log();
        restore_and_step(s, &bytes);
    });
});

fn restore_and_step(s: &mut fmi2::Session, bytes: &[u8]) {
    let mut state: FmuState = std::ptr::null_mut();
    let status = s.call("fmi2DeSerializeFMUstate", |a, c| unsafe {
        (a.deserialize_fmu_state)(c, bytes.as_ptr() as *const Byte, bytes.len(), &mut state)
    });
    if status != Status::Ok {
        return;
    }
    assert!(!state.is_null(), "accepted state without a handle");
    let restored = s.call("fmi2SetFMUstate", |a, c| unsafe {
        (a.set_fmu_state)(c, state)
    });
    assert_eq!(restored, Status::Ok, "an accepted state cannot be restored");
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
        // What the FMU writes it reads back.
        let mut back: FmuState = std::ptr::null_mut();
        let st = s.call("fmi2DeSerializeFMUstate", |a, c| unsafe {
            (a.deserialize_fmu_state)(c, again.as_ptr() as *const Byte, size, &mut back)
        });
        assert_eq!(st, Status::Ok, "the re-serialized state is rejected");
        let freed = s.call("fmi2FreeFMUstate", |a, c| unsafe {
            (a.free_fmu_state)(c, &mut back)
        });
        assert_eq!(freed, Status::Ok);
    }
    let freed = s.call("fmi2FreeFMUstate", |a, c| unsafe {
        (a.free_fmu_state)(c, &mut state)
    });
    assert_eq!(freed, Status::Ok);
}
