//! The typed fmi3Get* and fmi3Set* (Float64, Int32, UInt32, Boolean, String, Binary, Clock)
//! and their guard: slices, `nValues` (scalars only), the FMI 3.0 type of each value
//! reference, then the `fmi2` layer's table get/set through the model.
//!
//! The safety contract of every `unsafe fn` is the module's ([`super`]).
#![allow(unsafe_code, non_snake_case, clippy::too_many_arguments)]

use crate::ffi::*;
use crate::model::{time_value_reference, variable, Model, Type};
use fmi2::abi::{call, instance, slice, slice_mut, text};
use fmi2::state_machine::mask;
use fmi2::{CallError, CallResult, Instance as Inst};

/// `nValues` of scalars: one per value reference.
fn scalars(nvr: usize, n_values: usize) -> CallResult {
    if nvr == n_values {
        Ok(())
    } else {
        Err(CallError::error(format!(
            "nValues = {n_values}, but the {nvr} value references are scalars: {nvr} values"
        )))
    }
}

/// Every value reference in `vrs` names a variable of type `ty` (settable: not `time`).
fn check_types<M: Model>(vrs: &[u32], ty: Type, function: &str, set: bool) -> CallResult {
    for &vr in vrs {
        let (t, name) = variable::<M>(vr)?;
        if t != ty {
            return Err(CallError::error(format!(
                "value reference {vr} ({name}) is {} variable, {function} cannot access it",
                t.with_article()
            )));
        }
        if set && vr == time_value_reference::<M>() {
            return Err(CallError::error(format!(
                "value reference {vr} (time) is the independent variable: it cannot be set"
            )));
        }
    }
    Ok(())
}

/// The guard around one typed fmi3Get*: slices, `nValues`, types, then `read`.
///
/// # Safety
/// FMI 3.0 contract for every pointer argument.
unsafe fn get<M: Model, T>(
    c: Instance,
    function: &'static str,
    ty: Type,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    read: impl FnOnce(&mut Inst<M>, &[u32], &mut [T]) -> CallResult,
) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, function, mask::GET, |inst| {
        // SAFETY: FMI contract.
        let vrs = unsafe { slice(vr, nvr, "valueReferences")? };
        scalars(nvr, n_values)?;
        // SAFETY: FMI contract.
        let values = unsafe { slice_mut(values, n_values, "values")? };
        check_types::<M>(vrs, ty, function, false)?;
        read(inst, vrs, values)
    }) as StatusCode
}

/// The guard around one typed fmi3Set*.
///
/// # Safety
/// FMI 3.0 contract for every pointer argument.
unsafe fn set<M: Model, T>(
    c: Instance,
    function: &'static str,
    ty: Type,
    vr: *const ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    write: impl FnOnce(&mut Inst<M>, &[u32], &[T]) -> CallResult,
) -> StatusCode {
    // SAFETY: FMI 3.0 contract for `c`.
    let inst = unsafe { instance::<M>(c) };
    call(inst, function, mask::SET, |inst| {
        // SAFETY: FMI contract.
        let vrs = unsafe { slice(vr, nvr, "valueReferences")? };
        scalars(nvr, n_values)?;
        // SAFETY: FMI contract.
        let values = unsafe { slice(values, n_values, "values")? };
        check_types::<M>(vrs, ty, function, true)?;
        write(inst, vrs, values)
    }) as StatusCode
}

// ---------------------------------------------------------------- get / set

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetFloat64<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut Float64,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        get::<M, f64>(
            c,
            "fmi3GetFloat64",
            Type::Float64,
            vr,
            nvr,
            values,
            n_values,
            |inst, vrs, values| {
                let time = time_value_reference::<M>();
                if !vrs.contains(&time) {
                    return inst.get_real(vrs, values);
                }
                let model: Vec<u32> = vrs.iter().copied().filter(|v| *v != time).collect();
                let mut read = vec![0.0; model.len()];
                inst.get_real(&model, &mut read)?;
                let mut read = read.into_iter();
                for (v, vr) in values.iter_mut().zip(vrs) {
                    *v = if *vr == time {
                        inst.time()
                    } else {
                        read.next().expect("one value per model vr")
                    };
                }
                Ok(())
            },
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetInt32<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut i32,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        get::<M, i32>(
            c,
            "fmi3GetInt32",
            Type::Int32,
            vr,
            nvr,
            values,
            n_values,
            |inst, vrs, values| inst.get_integer(vrs, values),
        )
    }
}

/// The row's `i32` bits as the UInt32 they carry.
///
/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetUInt32<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut u32,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        get::<M, u32>(
            c,
            "fmi3GetUInt32",
            Type::UInt32,
            vr,
            nvr,
            values,
            n_values,
            |inst, vrs, values| {
                let mut bits = vec![0i32; vrs.len()];
                inst.get_integer(vrs, &mut bits)?;
                for (v, b) in values.iter_mut().zip(bits) {
                    *v = b as u32;
                }
                Ok(())
            },
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetBoolean<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut Boolean,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        get::<M, bool>(
            c,
            "fmi3GetBoolean",
            Type::Boolean,
            vr,
            nvr,
            values,
            n_values,
            |inst, vrs, values| inst.get_boolean(vrs, values),
        )
    }
}

/// The strings stay valid until the next call on this instance.
///
/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetString<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut FmiString,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        get::<M, FmiString>(
            c,
            "fmi3GetString",
            Type::String,
            vr,
            nvr,
            values,
            n_values,
            |inst, vrs, values| {
                inst.get_string(vrs)?;
                for (v, s) in values.iter_mut().zip(inst.strings()) {
                    *v = s.as_ptr();
                }
                Ok(())
            },
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3SetFloat64<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *const Float64,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        set::<M, f64>(
            c,
            "fmi3SetFloat64",
            Type::Float64,
            vr,
            nvr,
            values,
            n_values,
            |inst, vrs, values| inst.set_real(vrs, values),
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3SetInt32<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *const i32,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        set::<M, i32>(
            c,
            "fmi3SetInt32",
            Type::Int32,
            vr,
            nvr,
            values,
            n_values,
            |inst, vrs, values| inst.set_integer(vrs, values),
        )
    }
}

/// The UInt32's bits stored as the row's `i32`.
///
/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3SetUInt32<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *const u32,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        set::<M, u32>(
            c,
            "fmi3SetUInt32",
            Type::UInt32,
            vr,
            nvr,
            values,
            n_values,
            |inst, vrs, values| {
                let bits: Vec<i32> = values.iter().map(|v| *v as i32).collect();
                inst.set_integer(vrs, &bits)
            },
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3SetBoolean<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *const Boolean,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        set::<M, bool>(
            c,
            "fmi3SetBoolean",
            Type::Boolean,
            vr,
            nvr,
            values,
            n_values,
            |inst, vrs, values| inst.set_boolean(vrs, values),
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3SetString<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *const FmiString,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        set::<M, FmiString>(
            c,
            "fmi3SetString",
            Type::String,
            vr,
            nvr,
            values,
            n_values,
            |inst, vrs, values| {
                let mut texts = Vec::with_capacity(values.len());
                for (i, p) in values.iter().enumerate() {
                    // SAFETY: FMI contract.
                    texts.push(text(*p, &format!("values[{i}]"))?);
                }
                inst.set_string(vrs, &texts)
            },
        )
    }
}

/// fmi3Get<T> and fmi3Set<T> of the types these FMUs have no variables of: no value
/// reference is accepted (each is unknown or of another type, the error names which).
macro_rules! no_variables {
    ($($get:ident, $set:ident, $t:ty, $ty:ident;)*) => {$(
        /// # Safety
        /// FMI 3.0 contract for every pointer argument.
        pub unsafe fn $get<M: Model>(
            c: Instance,
            vr: *const ValueReference,
            nvr: usize,
            values: *mut $t,
            n_values: usize,
        ) -> StatusCode {
            // SAFETY: the caller's contract.
            unsafe {
                get::<M, $t>(c, stringify!($get), Type::$ty, vr, nvr, values, n_values,
                    |_, _, _| Ok(()))
            }
        }

        /// # Safety
        /// FMI 3.0 contract for every pointer argument.
        pub unsafe fn $set<M: Model>(
            c: Instance,
            vr: *const ValueReference,
            nvr: usize,
            values: *const $t,
            n_values: usize,
        ) -> StatusCode {
            // SAFETY: the caller's contract.
            unsafe {
                set::<M, $t>(c, stringify!($set), Type::$ty, vr, nvr, values, n_values,
                    |_, _, _| Ok(()))
            }
        }
    )*};
}

no_variables! {
    fmi3GetFloat32, fmi3SetFloat32, f32, Float32;
    fmi3GetInt8, fmi3SetInt8, i8, Int8;
    fmi3GetUInt8, fmi3SetUInt8, u8, UInt8;
    fmi3GetInt16, fmi3SetInt16, i16, Int16;
    fmi3GetUInt16, fmi3SetUInt16, u16, UInt16;
    fmi3GetInt64, fmi3SetInt64, i64, Int64;
    fmi3GetUInt64, fmi3SetUInt64, u64, UInt64;
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetBinary<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    _value_sizes: *mut usize,
    values: *mut Binary,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        get::<M, Binary>(
            c,
            "fmi3GetBinary",
            Type::Binary,
            vr,
            nvr,
            values,
            n_values,
            |_, _, _| Ok(()),
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3SetBinary<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    _value_sizes: *const usize,
    values: *const Binary,
    n_values: usize,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        set::<M, Binary>(
            c,
            "fmi3SetBinary",
            Type::Binary,
            vr,
            nvr,
            values,
            n_values,
            |_, _, _| Ok(()),
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3GetClock<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *mut Clock,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        get::<M, Clock>(
            c,
            "fmi3GetClock",
            Type::Clock,
            vr,
            nvr,
            values,
            nvr,
            |_, _, _| Ok(()),
        )
    }
}

/// # Safety
/// FMI 3.0 contract for every pointer argument.
pub unsafe fn fmi3SetClock<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    values: *const Clock,
) -> StatusCode {
    // SAFETY: the caller's contract.
    unsafe {
        set::<M, Clock>(
            c,
            "fmi3SetClock",
            Type::Clock,
            vr,
            nvr,
            values,
            nvr,
            |_, _, _| Ok(()),
        )
    }
}
