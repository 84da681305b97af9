//! A model's variable table: typed rows with get/set accessors, value-reference lookup and its
//! error messages, the atomic vector fmi2Set*, the `<ScalarVariable>`s and unit definitions of
//! the model description, and the parameter values' part of a serialized FMU state. A model
//! crate writes only its rows ([`Variable`]) and implements [`Variables`] (where its values
//! live, where its outputs are read, how an accepted fmi2Set* is stored); its
//! [`crate::Model`] methods then delegate to [`get_real`], [`set_real`], ... .
//!
//! Value references are row indices. `V` is the model's settable values (parameters and
//! inputs; a vector fmi2Set* stages a clone), `O` what its outputs are read from.
//!
//! ```
//! use fmi2::description::{BaseType, Causality, Initial, Variability};
//! use fmi2::variables::{Access, Table, Value, Variable};
//!
//! #[derive(Clone, Default)]
//! struct Values { gain: f64 }
//! let table: Table<Values, f64> = Table::new(
//!     vec![
//!         Variable::new("gain", Causality::Parameter, Variability::Fixed, Some(Initial::Exact),
//!             Access::Real { get: |v: &Values| v.gain, set: |v: &mut Values, x| { v.gain = x; Ok(()) } }),
//!         Variable::new("out", Causality::Output, Variability::Discrete, Some(Initial::Calculated),
//!             Access::RealOutput(|o: &f64| *o)),
//!     ],
//!     &Values { gain: 2.0 },
//!     &[],
//! );
//! assert_eq!(table.value_reference("out"), Some(1));
//! assert_eq!(table.rows()[1].var_type(), BaseType::Real);
//! assert_eq!(table.parameter_values(&Values { gain: 3.0 }), vec![("gain", Value::Real(3.0))]);
//! let xml_rows = table.scalar_variables();
//! assert_eq!(xml_rows[0].start.as_deref(), Some("2"));
//! assert_eq!(
//!     table.row(5).err().unwrap().message,
//!     "unknown value reference 5 (valid: 0..=1)"
//! );
//! ```

use crate::allowed::Allowed;
use crate::description::{
    format_real, BaseType, Causality, Initial, ScalarVariable, Unit, Variability,
};
use crate::error::{CallError, CallResult};
use crate::logger::Category;
use crate::model::Context;
use crate::state::{StateReader, StateWriter};
use crate::state_machine::Phase;
use crate::Status;
use std::fmt;

/// A typed value of a variable.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    String(String),
}

impl fmt::Display for Value {
    /// As a logAll trace writes it: numbers as they are, strings quoted.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(v) => write!(f, "{v}"),
            Value::Integer(v) => write!(f, "{v}"),
            Value::String(v) => write!(f, "\"{v}\""),
        }
    }
}

/// How a row is read and written. The table has checked a number against the row's
/// [`Allowed`] before its setter runs; a setter checks what is its own (a spelling, a rule the
/// range cannot say) and returns the message naming the variable if it refuses the value.
pub enum Access<V: 'static, O: 'static> {
    /// A Real parameter or input.
    Real {
        get: fn(&V) -> f64,
        set: fn(&mut V, f64) -> Result<(), String>,
    },
    /// An Integer parameter or input.
    Integer {
        get: fn(&V) -> i32,
        set: fn(&mut V, i32) -> Result<(), String>,
    },
    /// A String parameter or input.
    String {
        get: fn(&V) -> String,
        set: fn(&mut V, &str) -> Result<(), String>,
    },
    /// A Real output.
    RealOutput(fn(&O) -> f64),
    /// An Integer output.
    IntegerOutput(fn(&O) -> i32),
}

impl<V, O> Clone for Access<V, O> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<V, O> Copy for Access<V, O> {}

/// One row of a table: everything the model description says of a variable, and its access.
pub struct Variable<V: 'static, O: 'static> {
    pub name: &'static str,
    /// The full description, as written into the XML.
    pub description: String,
    /// A unit of the model's declared units (Real only).
    pub unit: Option<&'static str>,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    /// Declared `min` / `max`.
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// The numbers a Real or Integer parameter or input accepts, checked by the table before
    /// its setter ([`Variable::with_allowed`]).
    pub allowed: Option<Allowed>,
    /// The `start` attribute's text. [`Table::new`] sets it for every parameter and input
    /// from the default values; give it for a constant output.
    pub start: Option<String>,
    /// An Integer carrying an unsigned 32-bit count's bits ([`ScalarVariable::unsigned`]:
    /// FMI 3.0 `UInt32`).
    pub unsigned: bool,
    pub access: Access<V, O>,
}

impl<V, O> Variable<V, O> {
    /// A row without description, unit, range or start value (set the fields after).
    pub fn new(
        name: &'static str,
        causality: Causality,
        variability: Variability,
        initial: Option<Initial>,
        access: Access<V, O>,
    ) -> Self {
        Variable {
            name,
            description: String::new(),
            unit: None,
            causality,
            variability,
            initial,
            min: None,
            max: None,
            allowed: None,
            start: None,
            unsigned: false,
            access,
        }
    }

    /// The row as an unsigned 32-bit count (FMI 3.0 `UInt32`; FMI 2.0 `Integer` with the same
    /// bits). Panics (a bug of the table) on a non-Integer row.
    pub fn unsigned(mut self) -> Self {
        assert_eq!(
            self.var_type(),
            BaseType::Integer,
            "{}: unsigned on a non-Integer",
            self.name
        );
        self.unsigned = true;
        self
    }

    /// The row with `description`.
    pub fn described(mut self, description: impl Into<String>) -> Self {
        self.description = description.into();
        self
    }

    /// The row with `unit`.
    pub fn with_unit(mut self, unit: Option<&'static str>) -> Self {
        self.unit = unit;
        self
    }

    /// The row accepting only `allowed` (`None`: any value its setter takes), declared as its
    /// `min` / `max`.
    pub fn with_allowed(mut self, allowed: Option<Allowed>) -> Self {
        self.allowed = allowed;
        self.min = allowed.and_then(|a| a.min());
        self.max = allowed.and_then(|a| a.max());
        self
    }

    /// Checks the number `v` against the row's [`Allowed`]; the refusal names the row, the
    /// value and what it must be (numbers written by `number`).
    pub fn check(&self, v: f64, number: fn(f64) -> String) -> Result<(), String> {
        match &self.allowed {
            Some(a) if !a.contains(v) => Err(a.refusal(self.name, self.unit, v, number)),
            _ => Ok(()),
        }
    }

    /// The row's causality.
    pub fn causality(&self) -> Causality {
        self.causality
    }

    /// The FMI base type of the row.
    pub fn var_type(&self) -> BaseType {
        match self.access {
            Access::Real { .. } | Access::RealOutput(_) => BaseType::Real,
            Access::Integer { .. } | Access::IntegerOutput(_) => BaseType::Integer,
            Access::String { .. } => BaseType::String,
        }
    }

    /// Whether the row is an output (read from `O`, not settable).
    pub fn is_output(&self) -> bool {
        matches!(
            self.access,
            Access::RealOutput(_) | Access::IntegerOutput(_)
        )
    }

    /// The value of a parameter or input in `values` (`None` for an output).
    pub fn value(&self, values: &V) -> Option<Value> {
        match self.access {
            Access::Real { get, .. } => Some(Value::Real(get(values))),
            Access::Integer { get, .. } => Some(Value::Integer(get(values))),
            Access::String { get, .. } => Some(Value::String(get(values))),
            Access::RealOutput(_) | Access::IntegerOutput(_) => None,
        }
    }

    /// The `<ScalarVariable>` of this row with value reference `vr`.
    pub fn scalar_variable(&self, vr: u32) -> ScalarVariable {
        ScalarVariable {
            name: self.name.to_string(),
            value_reference: vr,
            description: self.description.clone(),
            causality: self.causality,
            variability: self.variability,
            initial: self.initial,
            base_type: self.var_type(),
            start: self.start.clone(),
            unit: self.unit.map(str::to_string),
            min: self.min,
            max: self.max,
            unsigned: self.unsigned,
        }
    }
}

/// The start attribute's text of a value.
fn start_text(v: Value) -> String {
    match v {
        Value::Real(v) => format_real(v),
        Value::Integer(v) => v.to_string(),
        Value::String(v) => v,
    }
}

/// A model's variables in value-reference order.
pub struct Table<V: 'static, O: 'static> {
    rows: Vec<Variable<V, O>>,
    /// How refusals write numbers ([`format_real`] unless [`Table::numbers_written_by`]).
    number: fn(f64) -> String,
}

impl<V, O> Table<V, O> {
    /// The table of `rows`; the start value of every parameter and input is its value in
    /// `defaults`. Panics (a bug of the table) if two rows share a name, or a row's unit is
    /// not one of `units` or is on a non-Real row.
    pub fn new(mut rows: Vec<Variable<V, O>>, defaults: &V, units: &[Unit]) -> Self {
        for row in rows.iter_mut() {
            if let Some(v) = row.value(defaults) {
                row.start = Some(start_text(v));
            }
            if let Some(u) = row.unit {
                assert!(
                    units.iter().any(|x| x.name == u),
                    "{}: undeclared unit {u}",
                    row.name
                );
                assert_eq!(
                    row.var_type(),
                    BaseType::Real,
                    "{}: unit on a non-Real",
                    row.name
                );
            }
        }
        for (i, a) in rows.iter().enumerate() {
            assert!(
                rows[i + 1..].iter().all(|b| b.name != a.name),
                "two variables named {}",
                a.name
            );
        }
        Table {
            rows,
            number: format_real,
        }
    }

    /// The table whose refusals write numbers with `number` (e.g. a model's readable form,
    /// `1e-6` rather than `0.000001`).
    pub fn numbers_written_by(mut self, number: fn(f64) -> String) -> Self {
        self.number = number;
        self
    }

    /// Checks a number for row `row` ([`Variable::check`] with this table's number text).
    pub fn check(&self, row: &Variable<V, O>, v: f64) -> Result<(), String> {
        row.check(v, self.number)
    }

    /// Every row, value reference = index.
    pub fn rows(&self) -> &[Variable<V, O>] {
        &self.rows
    }

    /// The row of `vr`; an unknown value reference is the error naming the valid ones.
    pub fn row(&self, vr: u32) -> CallResult<&Variable<V, O>> {
        self.rows.get(vr as usize).ok_or_else(|| {
            CallError::error(format!(
                "unknown value reference {vr} (valid: 0..={})",
                self.rows.len().saturating_sub(1)
            ))
        })
    }

    /// The row named `name`.
    pub fn by_name(&self, name: &str) -> Option<&Variable<V, O>> {
        self.rows.iter().find(|v| v.name == name)
    }

    /// The value reference of `name`.
    pub fn value_reference(&self, name: &str) -> Option<u32> {
        self.rows
            .iter()
            .position(|v| v.name == name)
            .map(|i| i as u32)
    }

    /// The rows as the description writer's `<ScalarVariable>`s, in value-reference order.
    pub fn scalar_variables(&self) -> Vec<ScalarVariable> {
        self.rows
            .iter()
            .enumerate()
            .map(|(vr, v)| v.scalar_variable(vr as u32))
            .collect()
    }

    fn parameters(&self) -> impl Iterator<Item = &Variable<V, O>> {
        self.rows
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
    }

    /// Every parameter's name and value in `values`, in table order.
    pub fn parameter_values(&self, values: &V) -> Vec<(&'static str, Value)> {
        self.parameters()
            .filter_map(|v| Some((v.name, v.value(values)?)))
            .collect()
    }

    /// The integer output `name` of `outputs` (`None`: no such Integer output).
    pub fn integer_output(&self, name: &str, outputs: &O) -> Option<i32> {
        match self.by_name(name)?.access {
            Access::IntegerOutput(get) => Some(get(outputs)),
            _ => None,
        }
    }

    /// Writes every parameter's value in `values` into a serialized state: u32 count, then
    /// per parameter (table order) a type tag u8 (0 Real f64, 1 Integer i32, 2 String u32
    /// length + UTF-8) and the value.
    pub fn encode_parameters(&self, values: &V, out: &mut StateWriter) {
        let params: Vec<Value> = self.parameters().filter_map(|v| v.value(values)).collect();
        out.u32(params.len() as u32);
        for v in params {
            match v {
                Value::Real(v) => {
                    out.u8(0);
                    out.f64(v);
                }
                Value::Integer(v) => {
                    out.u8(1);
                    out.i32(v);
                }
                Value::String(v) => {
                    out.u8(2);
                    out.str(&v);
                }
            }
        }
    }

    /// Reads what [`Table::encode_parameters`] wrote into `values`, each value through its
    /// setter (checked as fmi2Set* checks it); errors name the parameter.
    pub fn decode_parameters(&self, input: &mut StateReader, values: &mut V) -> Result<(), String> {
        let params: Vec<&Variable<V, O>> = self.parameters().collect();
        let n = input.u32("parameter count")? as usize;
        if n != params.len() {
            return Err(format!("{n} parameters, this FMU has {}", params.len()));
        }
        let bad = |e: String| format!("parameter {e}");
        for var in params {
            let tag = input.u8(var.name)?;
            match (var.access, tag) {
                (Access::Real { set, .. }, 0) => {
                    let v = input.f64(var.name)?;
                    self.check(var, v).map_err(bad)?;
                    set(values, v).map_err(bad)?
                }
                (Access::Integer { set, .. }, 1) => {
                    let v = input.i32(var.name)?;
                    self.check(var, v.into()).map_err(bad)?;
                    set(values, v).map_err(bad)?
                }
                (Access::String { set, .. }, 2) => {
                    let len = input.u32(var.name)? as usize;
                    let text = std::str::from_utf8(input.take(len, var.name)?)
                        .map_err(|_| format!("parameter {} is not UTF-8", var.name))?;
                    set(values, text).map_err(bad)?
                }
                _ => return Err(format!("parameter {}: wrong type tag {tag}", var.name)),
            }
        }
        Ok(())
    }
}

impl<V, O> std::ops::Deref for Table<V, O> {
    type Target = [Variable<V, O>];
    fn deref(&self) -> &[Variable<V, O>] {
        &self.rows
    }
}

impl<'a, V, O> IntoIterator for &'a Table<V, O> {
    type Item = &'a Variable<V, O>;
    type IntoIter = std::slice::Iter<'a, Variable<V, O>>;
    fn into_iter(self) -> Self::IntoIter {
        self.rows.iter()
    }
}

/// What changed in an accepted vector fmi2Set*.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Changed {
    /// A parameter was set.
    pub parameters: bool,
    /// An input was set.
    pub inputs: bool,
}

/// What a model instance gives the table's get/set functions.
pub trait Variables {
    /// The parameters and inputs (a vector fmi2Set* stages a clone).
    type Values: Clone + 'static;
    /// What the outputs are read from.
    type Outputs: 'static;
    /// The model's table.
    fn table() -> &'static Table<Self::Values, Self::Outputs>;
    /// The current parameters and inputs.
    fn values(&self) -> &Self::Values;
    /// The outputs (a model may build what they are read from here).
    fn outputs(&mut self, ctx: &Context) -> CallResult<&Self::Outputs>;
    /// Whether a parameter may be set now. Default: before fmi2ExitInitializationMode.
    fn parameters_settable(&self, ctx: &Context) -> bool {
        matches!(ctx.phase, Phase::Instantiated | Phase::InitializationMode)
    }
    /// Stores the values of an accepted vector fmi2Set* (every value passed its checks).
    fn commit(&mut self, ctx: &mut Context, values: Self::Values, changed: Changed) -> CallResult;
}

fn wrong_type(vr: u32, name: &str, ty: BaseType, function: &str) -> CallError {
    CallError::error(format!(
        "value reference {vr} ({name}) is {} variable, {function} cannot access it",
        ty.with_article()
    ))
}

/// fmi2GetReal through the table.
pub fn get_real<M: Variables>(
    m: &mut M,
    ctx: &Context,
    vrs: &[u32],
    out: &mut [f64],
) -> CallResult {
    let table = M::table();
    for (&vr, out) in vrs.iter().zip(out) {
        let row = table.row(vr)?;
        *out = match row.access {
            Access::Real { get, .. } => get(m.values()),
            Access::RealOutput(get) => get(m.outputs(ctx)?),
            _ => return Err(wrong_type(vr, row.name, row.var_type(), "fmi2GetReal")),
        };
    }
    Ok(())
}

/// fmi2GetInteger through the table.
pub fn get_integer<M: Variables>(
    m: &mut M,
    ctx: &Context,
    vrs: &[u32],
    out: &mut [i32],
) -> CallResult {
    let table = M::table();
    for (&vr, out) in vrs.iter().zip(out) {
        let row = table.row(vr)?;
        *out = match row.access {
            Access::Integer { get, .. } => get(m.values()),
            Access::IntegerOutput(get) => get(m.outputs(ctx)?),
            _ => return Err(wrong_type(vr, row.name, row.var_type(), "fmi2GetInteger")),
        };
    }
    Ok(())
}

/// fmi2GetString through the table.
pub fn get_string<M: Variables>(m: &M, vrs: &[u32]) -> CallResult<Vec<String>> {
    vrs.iter()
        .map(|&vr| {
            let row = M::table().row(vr)?;
            match row.access {
                Access::String { get, .. } => Ok(get(m.values())),
                _ => Err(wrong_type(vr, row.name, row.var_type(), "fmi2GetString")),
            }
        })
        .collect()
}

/// fmi2GetBoolean / fmi2SetBoolean of a table without Boolean variables: the first value
/// reference is unknown or of another type, either one an error naming it.
pub fn no_booleans<M: Variables>(vrs: &[u32], function: &str) -> CallResult {
    match vrs.first() {
        None => Ok(()),
        Some(&vr) => {
            let row = M::table().row(vr)?;
            Err(wrong_type(vr, row.name, row.var_type(), function))
        }
    }
}

/// The vector fmi2Set* of one type: every value is checked (value reference, type, output,
/// fixed parameter, the row's [`Allowed`], the setter's own check) and staged on a copy of the
/// values; only if all pass does [`Variables::commit`] get the copy. Under logAll each
/// accepted value is traced. `number`: the value as a number (`None` for a String).
#[allow(clippy::too_many_arguments)]
fn set_all<M: Variables, T: Copy>(
    m: &mut M,
    ctx: &mut Context,
    vrs: &[u32],
    values: &[T],
    ty: BaseType,
    function: &str,
    number: fn(T) -> Option<f64>,
    stage: impl Fn(Access<M::Values, M::Outputs>, &mut M::Values, T) -> Option<Result<(), String>>,
) -> CallResult {
    let table = M::table();
    let mut staged = m.values().clone();
    let mut changed = Changed::default();
    for (&vr, &value) in vrs.iter().zip(values) {
        let row = table.row(vr)?;
        if row.var_type() != ty {
            return Err(wrong_type(vr, row.name, row.var_type(), function));
        }
        if row.is_output() {
            return Err(CallError::error(format!(
                "value reference {vr} ({}) is an output: it cannot be set",
                row.name
            )));
        }
        let parameter = row.causality == Causality::Parameter;
        if parameter && !m.parameters_settable(ctx) {
            return Err(CallError::error(format!(
                "{} is a fixed parameter: it can only be set before \
                 {}ExitInitializationMode",
                row.name,
                ctx.standard.prefix()
            )));
        }
        if let Some(v) = number(value) {
            table.check(row, v).map_err(CallError::error)?;
        }
        match stage(row.access, &mut staged, value) {
            Some(result) => result.map_err(CallError::error)?,
            None => return Err(wrong_type(vr, row.name, row.var_type(), function)),
        }
        if parameter {
            changed.parameters = true;
        } else {
            changed.inputs = true;
        }
        if ctx.logger.is_on(Category::All) {
            if let Some(v) = row.value(&staged) {
                ctx.logger.log(
                    Status::Ok,
                    Category::All,
                    &format!("set {} = {v}", row.name),
                );
            }
        }
    }
    m.commit(ctx, staged, changed)
}

/// fmi2SetReal through the table (atomic).
pub fn set_real<M: Variables>(
    m: &mut M,
    ctx: &mut Context,
    vrs: &[u32],
    values: &[f64],
) -> CallResult {
    set_all(
        m,
        ctx,
        vrs,
        values,
        BaseType::Real,
        "fmi2SetReal",
        Some,
        |a, s, v| match a {
            Access::Real { set, .. } => Some(set(s, v)),
            _ => None,
        },
    )
}

/// fmi2SetInteger through the table (atomic).
pub fn set_integer<M: Variables>(
    m: &mut M,
    ctx: &mut Context,
    vrs: &[u32],
    values: &[i32],
) -> CallResult {
    set_all(
        m,
        ctx,
        vrs,
        values,
        BaseType::Integer,
        "fmi2SetInteger",
        |v| Some(v.into()),
        |a, s, v| match a {
            Access::Integer { set, .. } => Some(set(s, v)),
            _ => None,
        },
    )
}

/// fmi2SetString through the table (atomic).
pub fn set_string<M: Variables>(
    m: &mut M,
    ctx: &mut Context,
    vrs: &[u32],
    values: &[&str],
) -> CallResult {
    set_all(
        m,
        ctx,
        vrs,
        values,
        BaseType::String,
        "fmi2SetString",
        |_| None,
        |a, s, v| match a {
            Access::String { set, .. } => Some(set(s, v)),
            _ => None,
        },
    )
}

/// The get/set methods of a [`crate::Model`] whose variables are a [`Table`] (the model
/// implements [`Variables`]): each one line into [`get_real`], [`set_real`], ... (no Boolean
/// variables: [`no_booleans`]). Write it inside the `impl fmi2::Model for ...` block:
///
/// ```ignore
/// impl fmi2::Model for MyModel {
///     fmi2::table_accessors!();
///     // MODEL_IDENTIFIER, instantiate, do_step, states, ...
/// }
/// ```
#[macro_export]
macro_rules! table_accessors {
    () => {
        fn get_real(
            &mut self,
            ctx: &mut $crate::Context,
            vrs: &[u32],
            values: &mut [f64],
        ) -> $crate::CallResult {
            $crate::variables::get_real(self, ctx, vrs, values)
        }

        fn get_integer(
            &mut self,
            ctx: &mut $crate::Context,
            vrs: &[u32],
            values: &mut [i32],
        ) -> $crate::CallResult {
            $crate::variables::get_integer(self, ctx, vrs, values)
        }

        /// No Boolean variables: any value reference is an error naming its type.
        fn get_boolean(
            &mut self,
            ctx: &mut $crate::Context,
            vrs: &[u32],
            _: &mut [bool],
        ) -> $crate::CallResult {
            $crate::variables::no_booleans::<Self>(
                vrs,
                &format!("{}GetBoolean", ctx.standard.prefix()),
            )
        }

        fn get_string(
            &mut self,
            _: &mut $crate::Context,
            vrs: &[u32],
        ) -> $crate::CallResult<Vec<String>> {
            $crate::variables::get_string(self, vrs)
        }

        fn set_real(
            &mut self,
            ctx: &mut $crate::Context,
            vrs: &[u32],
            values: &[f64],
        ) -> $crate::CallResult {
            $crate::variables::set_real(self, ctx, vrs, values)
        }

        fn set_integer(
            &mut self,
            ctx: &mut $crate::Context,
            vrs: &[u32],
            values: &[i32],
        ) -> $crate::CallResult {
            $crate::variables::set_integer(self, ctx, vrs, values)
        }

        fn set_boolean(
            &mut self,
            ctx: &mut $crate::Context,
            vrs: &[u32],
            _: &[bool],
        ) -> $crate::CallResult {
            $crate::variables::no_booleans::<Self>(
                vrs,
                &format!("{}SetBoolean", ctx.standard.prefix()),
            )
        }

        fn set_string(
            &mut self,
            ctx: &mut $crate::Context,
            vrs: &[u32],
            values: &[&str],
        ) -> $crate::CallResult {
            $crate::variables::set_string(self, ctx, vrs, values)
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logger::Logger;

    #[derive(Clone, Default, Debug, PartialEq)]
    struct Values {
        gain: f64,
        n: i32,
        mode: String,
    }

    struct M {
        values: Values,
        out: f64,
        commits: Vec<Changed>,
    }

    fn table() -> &'static Table<Values, f64> {
        static T: std::sync::OnceLock<Table<Values, f64>> = std::sync::OnceLock::new();
        T.get_or_init(|| {
            Table::new(
                vec![
                    Variable::new(
                        "gain",
                        Causality::Parameter,
                        Variability::Fixed,
                        Some(Initial::Exact),
                        Access::Real {
                            get: |v: &Values| v.gain,
                            set: |v: &mut Values, x| {
                                if x > 0.0 {
                                    v.gain = x;
                                    Ok(())
                                } else {
                                    Err(format!("gain = {x}: must be > 0"))
                                }
                            },
                        },
                    )
                    .with_unit(Some("m")),
                    Variable::new(
                        "n",
                        Causality::Input,
                        Variability::Discrete,
                        None,
                        Access::Integer {
                            get: |v: &Values| v.n,
                            set: |v: &mut Values, x| {
                                v.n = x;
                                Ok(())
                            },
                        },
                    )
                    .with_allowed(Some(Allowed::closed(0.0, 10.0))),
                    Variable::new(
                        "mode",
                        Causality::Parameter,
                        Variability::Fixed,
                        None,
                        Access::String {
                            get: |v: &Values| v.mode.clone(),
                            set: |v: &mut Values, x| {
                                v.mode = x.into();
                                Ok(())
                            },
                        },
                    ),
                    Variable::new(
                        "out",
                        Causality::Output,
                        Variability::Discrete,
                        Some(Initial::Calculated),
                        Access::RealOutput(|o: &f64| *o),
                    ),
                ],
                &Values {
                    gain: 1.5,
                    n: 0,
                    mode: "a".into(),
                },
                &[Unit {
                    name: "m",
                    base: crate::description::BaseUnit {
                        m: 1,
                        ..Default::default()
                    },
                }],
            )
        })
    }

    impl Variables for M {
        type Values = Values;
        type Outputs = f64;
        fn table() -> &'static Table<Values, f64> {
            table()
        }
        fn values(&self) -> &Values {
            &self.values
        }
        fn outputs(&mut self, _: &Context) -> CallResult<&f64> {
            Ok(&self.out)
        }
        fn commit(&mut self, _: &mut Context, values: Values, changed: Changed) -> CallResult {
            self.values = values;
            self.commits.push(changed);
            Ok(())
        }
    }

    #[test]
    fn a_vector_set_is_atomic_and_errors_name_the_variable() {
        let logger = Logger::silent();
        let mut ctx = Context::detached(Phase::Instantiated, &logger);
        let mut m = M {
            values: Values::default(),
            out: 4.0,
            commits: vec![],
        };
        let e = set_real(&mut m, &mut ctx, &[0, 0], &[2.0, -1.0]).unwrap_err();
        assert_eq!(e.message, "gain = -1: must be > 0");
        assert_eq!(m.values.gain, 0.0, "nothing stored");
        let e = set_real(&mut m, &mut ctx, &[0, 3], &[2.0, 1.0]).unwrap_err();
        assert_eq!(
            e.message,
            "value reference 3 (out) is an output: it cannot be set"
        );
        let e = set_real(&mut m, &mut ctx, &[1], &[2.0]).unwrap_err();
        assert_eq!(
            e.message,
            "value reference 1 (n) is an Integer variable, fmi2SetReal cannot access it"
        );
        let e = set_integer(&mut m, &mut ctx, &[9], &[2]).unwrap_err();
        assert_eq!(e.message, "unknown value reference 9 (valid: 0..=3)");
        // The row's Allowed is checked by the table before the setter, atomically too.
        let e = set_integer(&mut m, &mut ctx, &[1, 1], &[3, 11]).unwrap_err();
        assert_eq!(e.message, "n = 11: must be in [0, 10]");
        assert_eq!(m.values.n, 0, "nothing stored");
        assert_eq!(
            (table().rows()[1].min, table().rows()[1].max),
            (Some(0.0), Some(10.0))
        );
        set_real(&mut m, &mut ctx, &[0], &[2.0]).unwrap();
        set_integer(&mut m, &mut ctx, &[1], &[7]).unwrap();
        set_string(&mut m, &mut ctx, &[2], &["b"]).unwrap();
        assert_eq!(
            m.commits,
            [
                Changed {
                    parameters: true,
                    inputs: false
                },
                Changed {
                    parameters: false,
                    inputs: true
                },
                Changed {
                    parameters: true,
                    inputs: false
                }
            ]
        );
        ctx.phase = Phase::StepComplete;
        let e = set_real(&mut m, &mut ctx, &[0], &[3.0]).unwrap_err();
        assert_eq!(
            e.message,
            "gain is a fixed parameter: it can only be set before fmi2ExitInitializationMode"
        );
        set_integer(&mut m, &mut ctx, &[1], &[8]).unwrap();
        let mut out = [0.0; 2];
        get_real(&mut m, &ctx, &[0, 3], &mut out).unwrap();
        assert_eq!(out, [2.0, 4.0]);
        assert_eq!(get_string(&m, &[2]).unwrap(), ["b"]);
        assert!(no_booleans::<M>(&[1], "fmi2GetBoolean")
            .unwrap_err()
            .message
            .contains("(n) is an Integer variable, fmi2GetBoolean"));
    }

    #[test]
    fn parameters_round_trip_through_a_state_and_bad_ones_are_refused() {
        let t = table();
        let v = Values {
            gain: 3.0,
            n: 5,
            mode: "xyz".into(),
        };
        let mut w = StateWriter::default();
        t.encode_parameters(&v, &mut w);
        let bytes = w.into_bytes();
        let mut back = Values::default();
        t.decode_parameters(&mut StateReader::new(&bytes), &mut back)
            .unwrap();
        assert_eq!((back.gain, back.mode.as_str()), (3.0, "xyz"));
        assert_eq!(back.n, 0, "inputs are not parameters");
        let mut bad = bytes.clone();
        bad[5..13].copy_from_slice(&(-1.0f64).to_le_bytes());
        assert_eq!(
            t.decode_parameters(&mut StateReader::new(&bad), &mut back)
                .unwrap_err(),
            "parameter gain = -1: must be > 0"
        );
        bad[4] = 1;
        assert!(t
            .decode_parameters(&mut StateReader::new(&bad), &mut back)
            .unwrap_err()
            .contains("wrong type tag 1"));
        assert_eq!(
            t.scalar_variables()[0].start.as_deref(),
            Some("1.5"),
            "start from the defaults"
        );
        assert_eq!(
            t.parameter_values(&v),
            [
                ("gain", Value::Real(3.0)),
                ("mode", Value::String("xyz".into()))
            ]
        );
        assert_eq!(t.integer_output("out", &1.0), None);
    }
}
