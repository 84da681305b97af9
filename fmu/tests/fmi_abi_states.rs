//! FMU states through the C ABI when they are wrong: malformed or tampered serialized
//! states, freed, foreign or outstanding state pointers, a state whose time disagrees with its
//! simulation — each an error with a message, never a crash or undefined behaviour.
#[path = "fmi_importer.rs"]
mod importer;

use importer::*;
use std::ffi::c_char;

#[test]
fn malformed_serialized_states_are_errors_not_crashes() {
    let api = load();
    let inst = start(&api, 0.1, 2, "smooth", 0.0);
    assert_eq!(inst.do_step(0.0, 0.01), OK);
    let st = inst.get_state();
    let good = inst.serialize(st);
    inst.free_state(st);
    assert!(inst
        .deserialize(&[])
        .unwrap_err()
        .contains("malformed state"));
    assert!(inst
        .deserialize(b"garbage garbage garbage")
        .unwrap_err()
        .contains("bad magic"));
    for n in (0..good.len()).step_by(37).chain([good.len() - 1]) {
        assert!(
            inst.deserialize(&good[..n]).is_err(),
            "prefix of {n} bytes accepted"
        );
    }
    let mut longer = good.clone();
    longer.push(0);
    let e = inst.deserialize(&longer).unwrap_err();
    assert!(e.contains("checksum"), "{e}");
    // Every flipped byte is rejected before any value reaches the model.
    for i in 0..good.len() {
        let mut bad = good.clone();
        bad[i] ^= 0x5a;
        let e = inst.deserialize(&bad).unwrap_err();
        assert!(
            e.contains("checksum") || e.contains("magic"),
            "byte {i}: {e}"
        );
    }
    // A stale pointer tag is caught too (the state box is checked before use).
    let mut zeros = [0u64; 64];
    assert_eq!(inst.set_state(zeros.as_mut_ptr() as *mut _), ERROR);
    assert!(inst.last_error().contains("not an FMU state"));
    // In the error state steps are refused; the good bytes bring the instance back.
    assert_eq!(inst.do_step(0.01, 0.01), ERROR);
    let st = inst.deserialize(&good).unwrap();
    assert_eq!(inst.set_state(st), OK);
    assert_eq!(inst.do_step(0.01, 0.01), OK);
    inst.free_state(st);
}

/// FMU states are tracked per instance by address: the importer's pointer is never
/// dereferenced, so double frees, freed or foreign pointers are fmi2Error with a message.
#[test]
fn freed_and_foreign_fmu_states_are_errors_not_undefined_behaviour() {
    let api = load();
    let out = outputs();
    let a = start(&api, 0.1, 5, "iso", 0.0);
    let b = start(&api, 0.1, 5, "iso", 0.0);
    a.run(100, 1e-3, &out);
    let kept = a.get_state();
    let freed = a.get_state();
    assert_ne!(kept, freed);

    // Double free: the first one nulls the slot, a copy of the old pointer is rejected.
    let mut slot = freed;
    // SAFETY: valid instance and slot; the pointer is only compared by the FMU.
    assert_eq!(
        unsafe { (api.free_fmu_state)(a.component(), &mut slot) },
        OK
    );
    assert!(slot.is_null());
    let mut again = freed;
    assert_eq!(
        unsafe { (api.free_fmu_state)(a.component(), &mut again) },
        ERROR
    );
    assert_eq!(again, freed, "a rejected free leaves the slot alone");
    let e = a.last_error();
    assert!(
        e.starts_with("fmi2FreeFMUstate: *FMUstate = 0x")
            && e.contains("not an FMU state of this instance"),
        "{e}"
    );
    // The freed pointer is unusable everywhere else too.
    assert_eq!(a.set_state(freed), ERROR);
    assert!(a.last_error().starts_with("fmi2SetFMUstate: FMUstate = 0x"));
    let mut n = 0usize;
    assert_eq!(
        unsafe { (api.serialized_fmu_state_size)(a.component(), freed, &mut n) },
        ERROR
    );
    let mut buf = [0 as c_char; 16];
    assert_eq!(
        unsafe { (api.serialize_fmu_state)(a.component(), freed, buf.as_mut_ptr(), buf.len()) },
        ERROR
    );
    // fmi2GetFMUstate into a slot holding a freed pointer does not write through it.
    let mut stale = freed;
    assert_eq!(
        unsafe { (api.get_fmu_state)(a.component(), &mut stale) },
        ERROR
    );
    assert!(a.last_error().contains("not an FMU state of this instance"));

    // A state of instance A is not one of instance B (serialize it to move it across).
    let x_b = b.get_real("x_front");
    assert_eq!(b.set_state(kept), ERROR);
    assert!(b.last_error().contains("not an FMU state of this instance"));
    assert_eq!(
        b.get_real("x_front"),
        x_b,
        "a rejected fmi2SetFMUstate changes nothing"
    );
    assert_eq!(
        unsafe { (api.serialized_fmu_state_size)(b.component(), kept, &mut n) },
        ERROR
    );
    let mut foreign = kept;
    assert_eq!(
        unsafe { (api.get_fmu_state)(b.component(), &mut foreign) },
        ERROR
    );
    assert_eq!(
        unsafe { (api.free_fmu_state)(b.component(), &mut foreign) },
        ERROR
    );
    assert_eq!(foreign, kept);

    // A's state is untouched by all of the above: it still restores A at t = 0.1 s (and
    // takes A out of the error state the rejected calls left it in).
    assert_eq!(a.do_step(0.1, 1e-3), ERROR);
    assert_eq!(a.set_state(kept), OK, "{}", a.last_error());
    let ahead = a.run(50, 1e-3, &out);
    assert_eq!(a.set_state(kept), OK, "{}", a.last_error());
    assert!((a.time() - 0.1).abs() < 1e-12, "{}", a.time());
    assert_eq!(a.run(50, 1e-3, &out), ahead);
    // Moving it to B through the bytes is the supported way.
    let moved = b.deserialize(&a.serialize(kept)).unwrap();
    assert_eq!(b.set_state(moved), OK);
    assert_eq!(b.run(50, 1e-3, &out), ahead);
    a.free_state(kept);
    b.free_state(moved);
}

/// fmi2FreeInstance frees the states the importer did not free (run this test under
/// `valgrind --leak-check=full` to see no definite leak and no invalid access).
#[test]
fn freeing_an_instance_with_outstanding_fmu_states_frees_them() {
    let api = load();
    let out = outputs();
    for _ in 0..3 {
        let inst = start(&api, 0.2, 8, "iso", 60.0);
        inst.run(20, 1e-3, &out);
        let s1 = inst.get_state();
        let bytes = inst.serialize(s1);
        inst.run(20, 1e-3, &out);
        let _s2 = inst.get_state();
        let _s3 = inst.deserialize(&bytes).unwrap();
        // A state freed before the instance is not freed twice by fmi2FreeInstance.
        inst.free_state(s1);
        // fmi2Reset keeps the states: one taken before it still restores the running crossing.
        let s4 = inst.get_state();
        assert_eq!(inst.reset(), OK);
        assert_eq!(inst.set_state(s4), OK, "{}", inst.last_error());
        assert!((inst.time() - 0.04).abs() < 1e-12, "{}", inst.time());
        drop(inst); // fmi2FreeInstance with _s2, _s3 and s4 outstanding
    }
}

/// Rewrites the checksum of edited state bytes (the first 8 bytes of SHA-256 of all before
/// it), so that the edit reaches the checks behind it.
fn reseal(bytes: &mut [u8]) {
    use sha2::{Digest, Sha256};
    let body = bytes.len() - 8;
    let sum = Sha256::digest(&bytes[..body]);
    bytes[body..].copy_from_slice(&sum[..8]);
}

/// A state whose time disagrees with its simulation's time (start time moved to -5.7e250 s,
/// checksum recomputed) is refused at fmi2DeSerializeFMUstate: restored, the next
/// fmi2DoStep would have advanced the model by 5.7e250 s (a hang found by fuzzing).
#[test]
fn a_state_whose_time_disagrees_with_its_simulation_is_refused() {
    let api = load();
    let out = outputs();
    let inst = start(&api, 0.0, 1, "smooth", 0.0);
    inst.run(20, 1e-3, &out);
    let state = inst.get_state();
    let mut bytes = inst.serialize(state);
    // magic (8) | GUID (38) | phase (4) | start time (8) ... | checksum (8)
    bytes[50..58].copy_from_slice(&(-5.7e250f64).to_le_bytes());
    reseal(&mut bytes);
    let e = inst.deserialize(&bytes).unwrap_err();
    assert!(e.contains("simulation state is at"), "{e}");
}

/// A state without a simulation (saved before initialization) whose time is not its start
/// time is refused at fmi2DeSerializeFMUstate: found by fuzzing, an instantiated instance's
/// state moved to phase StepComplete at t = 2.9e46 s; restored, the first 1 ms fmi2DoStep
/// stepped a new simulation from 0 s towards that time, without end.
#[test]
fn a_state_without_a_simulation_away_from_its_start_time_is_refused() {
    let api = load();
    let inst = new_instance(&api);
    let state = inst.get_state();
    let saved = inst.serialize(state);
    // magic (8) | GUID (38) | phase (4) | start time (8) | stop flag (1), stop (8) | time (8)
    // ... | checksum (8)
    let edit = |phase: u32, time: f64| {
        let mut bytes = saved.clone();
        bytes[46..50].copy_from_slice(&phase.to_le_bytes());
        bytes[67..75].copy_from_slice(&time.to_le_bytes());
        reseal(&mut bytes);
        bytes
    };
    const INSTANTIATED: u32 = 1;
    const STEP_COMPLETE: u32 = 4;
    assert!(inst.deserialize(&edit(INSTANTIATED, 0.0)).is_ok());
    for (phase, time) in [(STEP_COMPLETE, 2.9230042870018475e46), (INSTANTIATED, 1.0)] {
        let e = inst.deserialize(&edit(phase, time)).unwrap_err();
        assert!(
            e.contains(&format!("time {time} s minus start time 0 s"))
                && e.contains("a state without a simulation is at the start time"),
            "{e}"
        );
    }
}
