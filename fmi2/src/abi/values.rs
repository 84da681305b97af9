//! fmi2GetReal/Integer/Boolean/String and fmi2SetReal/Integer/Boolean/String: the guard of
//! [`super::call`] around the slices of each vector call, then the model's typed get/set.
//!
//! The safety contract of every `unsafe fn` is the module's ([`super`]).
#![allow(unsafe_code)]

use super::{call, instance, slice, slice_mut, text};
use crate::ffi::*;
use crate::model::Model;
use crate::state_machine::mask;

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetReal<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetReal", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_real(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetInteger<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Integer,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetInteger", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_integer(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetBoolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Boolean,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetBoolean", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let mut flags = vec![false; nvr];
        inst.get_boolean(vr, &mut flags)?;
        for (v, f) in value.iter_mut().zip(flags) {
            *v = if f { FMI2_TRUE } else { FMI2_FALSE };
        }
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument. The strings returned stay valid until the
/// next call on this instance.
#[allow(non_snake_case)]
pub unsafe fn fmi2GetString<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut FmiString,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2GetString", mask::GET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_string(vr)?;
        for (v, s) in value.iter_mut().zip(inst.strings()) {
            *v = s.as_ptr();
        }
        Ok(())
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetReal<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Real,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2SetReal", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_real(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetInteger<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Integer,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2SetInteger", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_integer(vr, value)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetBoolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Boolean,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2SetBoolean", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let flags: Vec<bool> = value.iter().map(|v| *v != FMI2_FALSE).collect();
        inst.set_boolean(vr, &flags)
    })
}

/// # Safety
/// FMI 2.0 contract for every pointer argument.
#[allow(non_snake_case)]
pub unsafe fn fmi2SetString<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const FmiString,
) -> Status {
    // SAFETY: FMI 2.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, "fmi2SetString", mask::SET, |inst| {
        // SAFETY: FMI contract.
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let mut texts = Vec::with_capacity(nvr);
        for (i, p) in value.iter().enumerate() {
            // SAFETY: FMI contract.
            texts.push(unsafe { text(*p, &format!("value[{i}]"))? });
        }
        inst.set_string(vr, &texts)
    })
}
