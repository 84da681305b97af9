//! The state-bytes driver: `fmi2DeSerializeFMUstate` with arbitrary bytes; a state the FMU
//! accepts is restored (`fmi2SetFMUstate`) and stepped (three `fmi2DoStep` of 1 ms), then
//! serialized again, and those bytes must be accepted too; every call under the oracle of
//! [`crate::fmi2`] (no crash or panic, every error logged).
//!
//! Input: one mode byte, then the state bytes. Mode bit 0: the driver writes the FMU's GUID
//! over bytes 8..46; bit 1: it recomputes the trailing checksum (SHA-256, first 8 bytes), so
//! that mutations reach the parser behind the checksum. Both FMUs frame their states the same
//! way (`fmi2::state`: magic 8 bytes, GUID 38, ..., checksum 8).

use crate::fmi2::{self, Functions, Session, Spec};
use ::fmi2::ffi::{Byte, FmuState, Status, FMI2_TRUE};
use sha2::{Digest, Sha256};
use std::cell::RefCell;

/// The state bytes of a fuzz input: its first byte the mode, the rest the bytes; mode bit 0
/// writes `token` (the GUID or instantiation token) after the 8-byte magic, bit 1 the
/// checksum (SHA-256's first 8 bytes of the rest) at the end, so that the fuzzer reaches past
/// the frame's checks. `None` for an empty input. Both ABIs' state targets use it.
pub fn state_of(data: &[u8], token: &[u8]) -> Option<Vec<u8>> {
    let (&mode, bytes) = data.split_first()?;
    let mut bytes = bytes.to_vec();
    if mode & 1 != 0 && bytes.len() >= 8 + token.len() {
        bytes[8..8 + token.len()].copy_from_slice(token);
    }
    if mode & 2 != 0 && bytes.len() >= 16 {
        let n = bytes.len() - 8;
        let sum = Sha256::digest(&bytes[..n]);
        bytes[n..].copy_from_slice(&sum[..8]);
    }
    Some(bytes)
}

/// Runs one input on `api`'s FMU. `cheap(state)` says whether the state's parameters are cheap
/// enough to restore (the FMU rebuilds its model from them). One instance serves every input
/// of a target binary (instantiation would dominate), so a binary drives one FMU.
pub fn run(api: &'static Functions, spec: &'static Spec, data: &[u8], cheap: fn(&[u8]) -> bool) {
    let Some(bytes) = state_of(data, spec.guid.as_bytes()) else {
        return;
    };
    if !cheap(&bytes) {
        return;
    }
    thread_local! {
        static SESSION: RefCell<Option<Session<'static>>> = const { RefCell::new(None) };
    }
    SESSION.with(|cell| {
        let mut cell = cell.borrow_mut();
        let s = cell.get_or_insert_with(|| Session::open(api, spec));
        fmi2::clear_log();
        restore_and_step(s, &bytes);
    });
}

fn restore_and_step(s: &mut Session, bytes: &[u8]) {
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
