//! What a model adds to be an FMI 3.0 FMU as well: [`Model`], one function on top of the
//! `fmi2` layer's model and variable table, and the FMI 3.0 type of each row ([`Type`]).

use fmi2::description::BaseType;
use fmi2::variables::Variables;
use fmi2::{CallError, CallResult};

/// A model of the `fmi2` layer ([`fmi2::Model`]: variables, step, state body) whose variables
/// are a [`fmi2::variables::Table`] ([`Variables`]), exported through FMI 3.0 too. The rows,
/// the step, the state body and every check are the same code as its FMI 2.0 FMU's; the FMI 3.0
/// layer adds the independent variable `time` (value reference = the number of rows).
pub trait Model: fmi2::Model + Variables {
    /// The `instantiationToken` of this binary's FMI 3.0 `modelDescription.xml`
    /// ([`crate::description::Description`]); fmi3InstantiateCoSimulation refuses another.
    fn instantiation_token() -> &'static str;
}

/// The FMI 3.0 variable types.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
}

impl Type {
    /// The element name, e.g. `"Float64"`.
    pub fn name(self) -> &'static str {
        match self {
            Type::Float32 => "Float32",
            Type::Float64 => "Float64",
            Type::Int8 => "Int8",
            Type::UInt8 => "UInt8",
            Type::Int16 => "Int16",
            Type::UInt16 => "UInt16",
            Type::Int32 => "Int32",
            Type::UInt32 => "UInt32",
            Type::Int64 => "Int64",
            Type::UInt64 => "UInt64",
            Type::Boolean => "Boolean",
            Type::String => "String",
            Type::Binary => "Binary",
            Type::Clock => "Clock",
        }
    }

    /// The FMI 3.0 type of an FMI 2.0 row: Real is Float64, Integer is Int32 (UInt32 if the
    /// row is `unsigned`).
    pub fn of(base: BaseType, unsigned: bool) -> Type {
        match base {
            BaseType::Real => Type::Float64,
            BaseType::Integer if unsigned => Type::UInt32,
            BaseType::Integer => Type::Int32,
            BaseType::Boolean => Type::Boolean,
            BaseType::String => Type::String,
            BaseType::Enumeration => Type::Int64,
        }
    }

    /// With its article, for messages: `"a Float64"`, `"an Int32"`.
    pub fn with_article(self) -> String {
        let n = self.name();
        let article = if n.starts_with('I') { "an" } else { "a" };
        format!("{article} {n}")
    }
}

/// The value reference of the independent variable `time`: the row after the table's last.
pub fn time_value_reference<M: Model>() -> u32 {
    M::table().rows().len() as u32
}

/// The FMI 3.0 type of `vr` and its name; an unknown value reference is the error naming the
/// valid ones.
pub fn variable<M: Model>(vr: u32) -> CallResult<(Type, &'static str)> {
    let time = time_value_reference::<M>();
    if vr == time {
        return Ok((Type::Float64, "time"));
    }
    match M::table().rows().get(vr as usize) {
        Some(row) => Ok((Type::of(row.var_type(), row.unsigned), row.name)),
        None => Err(CallError::error(format!(
            "unknown value reference {vr} (valid: 0..={time})"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmi2_types_map_to_fmi3_types() {
        assert_eq!(Type::of(BaseType::Real, false), Type::Float64);
        assert_eq!(Type::of(BaseType::Integer, false), Type::Int32);
        assert_eq!(Type::of(BaseType::Integer, true), Type::UInt32);
        assert_eq!(Type::Int32.with_article(), "an Int32");
        assert_eq!(Type::UInt32.with_article(), "a UInt32");
        assert_eq!(Type::Float64.with_article(), "a Float64");
    }
}
