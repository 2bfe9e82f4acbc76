//! The one variable table per FMU: names, value references, causality and the accessors
//! the getters/setters use. modelDescription.xml is generated from the same table.
//!
//! Value references are explicit in each table entry (an array's elements take
//! consecutive references from its first), never positions: adding a variable renumbers
//! nothing. `VariableTable::new` refuses two variables with one reference, and
//! tests/value_references.rs holds every released reference to its committed value
//! (modelDescription/<model>.vr).

use std::fmt;

pub use kafo_fmi2_types::{Causality, Variability};

/// Where in the FMI life cycle a set call happens (the FMI layer maps its states here).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetContext {
    Instantiated,
    InitializationMode,
    StepComplete,
}

/// Base type of a variable, interface-neutral (FMI 3.0 names; the FMI 2.0 writer calls
/// Float64 "Real" and Int32 "Integer", see [`BaseType::fmi2_name`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    Float64,
    Int32,
    Boolean,
    String,
}

impl BaseType {
    /// The element name of this type in an FMI 2.0 modelDescription.xml.
    pub fn fmi2_name(self) -> &'static str {
        match self {
            BaseType::Float64 => "Real",
            BaseType::Int32 => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        }
    }
}

impl fmt::Display for BaseType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// Typed accessors; `index` is the variable's array index (0 for scalars).
pub enum Access<M> {
    Float64 {
        get: fn(&M, usize) -> f64,
        set: Option<fn(&mut M, usize, f64)>,
        unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Int32 {
        get: fn(&M, usize) -> i32,
        set: Option<fn(&mut M, usize, i32)>,
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean {
        get: fn(&M, usize) -> bool,
        set: Option<fn(&mut M, usize, bool)>,
    },
    String {
        get: fn(&M, usize) -> String,
        set: Option<fn(&mut M, usize, String)>,
    },
}

impl<M> Access<M> {
    pub fn base_type(&self) -> BaseType {
        match self {
            Access::Float64 { .. } => BaseType::Float64,
            Access::Int32 { .. } => BaseType::Int32,
            Access::Boolean { .. } => BaseType::Boolean,
            Access::String { .. } => BaseType::String,
        }
    }
}

pub struct Variable<M> {
    pub name: String,
    /// The fixed value reference (unique across types within the FMU).
    pub value_reference: u32,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    pub index: usize,
    pub access: Access<M>,
    /// For outputs: the inputs this output depends on directly (names). `None` = all.
    pub depends_on: Option<&'static [&'static str]>,
}

impl<M> Variable<M> {
    /// Whether FMI 2.0 allows setting this variable in `ctx`.
    pub fn settable_in(&self, ctx: SetContext) -> bool {
        match (self.causality, self.variability) {
            (_, Variability::Constant) => false,
            (Causality::Parameter, Variability::Tunable) => true,
            (Causality::Parameter, _) => ctx != SetContext::StepComplete,
            (Causality::Input, _) => true,
            _ => false,
        }
    }

    /// Whether the variable has a start value in modelDescription.xml.
    pub fn has_start(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
            || self.variability == Variability::Constant
    }
}

/// An error of a get/set call, with the message the FMI layer logs.
#[derive(Clone, Debug, PartialEq)]
pub struct VariableError(pub String);

impl fmt::Display for VariableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

pub struct VariableTable<M> {
    /// In declaration order (the order of modelDescription.xml).
    pub variables: Vec<Variable<M>>,
    /// Position in `variables` of each value reference (dense: references are small).
    by_reference: Vec<Option<usize>>,
}

impl<M> VariableTable<M> {
    /// The table, or the names of two variables that share a value reference.
    pub fn new(variables: Vec<Variable<M>>) -> Result<Self, String> {
        let len = variables
            .iter()
            .map(|v| v.value_reference as usize + 1)
            .max()
            .unwrap_or(0);
        let mut by_reference = vec![None; len];
        for (i, v) in variables.iter().enumerate() {
            let slot = &mut by_reference[v.value_reference as usize];
            if let Some(j) = *slot {
                let other: &Variable<M> = &variables[j];
                return Err(format!(
                    "'{}' and '{}' share the value reference {}",
                    other.name, v.name, v.value_reference
                ));
            }
            *slot = Some(i);
        }
        Ok(VariableTable {
            variables,
            by_reference,
        })
    }

    pub fn by_name(&self, name: &str) -> Option<(u32, &Variable<M>)> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| (v.value_reference, v))
    }

    /// The variable with value reference `vr`.
    pub fn by_reference(&self, vr: u32) -> Option<&Variable<M>> {
        let i = (*self.by_reference.get(vr as usize)?)?;
        Some(&self.variables[i])
    }

    fn lookup(&self, vr: u32, wanted: BaseType) -> Result<&Variable<M>, VariableError> {
        let v = self
            .by_reference(vr)
            .ok_or_else(|| VariableError(format!("unknown value reference {vr}")))?;
        let actual = v.access.base_type();
        if actual != wanted {
            return Err(VariableError(format!(
                "value reference {vr} ('{}') is a {actual} variable, not {wanted}",
                v.name
            )));
        }
        Ok(v)
    }

    fn check_settable(
        &self,
        v: &Variable<M>,
        vr: u32,
        ctx: SetContext,
    ) -> Result<(), VariableError> {
        if v.settable_in(ctx) {
            return Ok(());
        }
        let when = match ctx {
            SetContext::Instantiated => "before initialization",
            SetContext::InitializationMode => "in initialization mode",
            SetContext::StepComplete => "after initialization",
        };
        Err(VariableError(format!(
            "'{}' (value reference {vr}, causality {}, variability {}) cannot be set {when}",
            v.name,
            v.causality.as_str(),
            v.variability.as_str()
        )))
    }

    /// The value of `vr`, a variable of type `T`.
    pub fn get<T: Value>(&self, m: &M, vr: u32) -> Result<T, VariableError> {
        let v = self.lookup(vr, T::TYPE)?;
        Ok(T::get(&v.access, m, v.index).expect("lookup checked the type"))
    }

    /// Checks an assignment without applying it (so a batch can be all-or-nothing).
    pub fn check<T: Value>(
        &self,
        vr: u32,
        value: &T,
        ctx: SetContext,
    ) -> Result<(), VariableError> {
        let v = self.lookup(vr, T::TYPE)?;
        self.check_settable(v, vr, ctx)?;
        match value.invalid(&v.access) {
            Some(why) => Err(VariableError(format!("'{}' {why}", v.name))),
            None => Ok(()),
        }
    }

    /// Applies a checked assignment.
    pub fn set<T: Value>(&self, m: &mut M, vr: u32, value: T) {
        if let Some(v) = self.by_reference(vr) {
            T::set(&v.access, m, v.index, value);
        }
    }
}

// ---- Declarations -------------------------------------------------------------------
//
// An FMU declares its variables once, one line each (see `kafo_orthosis.rs`):
//
//     6 => param("cost.beta", float("1").range(0.0, 1.0), "Weight beta ...").with(rw!(|m| m.p.beta)),
//
// A [`Def`] is everything but the value reference and the accessor, so that several FMUs
// can share it (`groups.rs`); nothing in it is specific to FMI 2.0.

/// A variable's type with its type-specific attributes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Type {
    Float64 {
        unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Int32 {
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean,
    String,
}

/// A Float64 in `unit`.
pub const fn float(unit: &'static str) -> Type {
    Type::Float64 {
        unit: Some(unit),
        min: None,
        max: None,
    }
}

/// An Int32 in `[min, max]`.
pub const fn int(min: i32, max: i32) -> Type {
    Type::Int32 {
        min: Some(min),
        max: Some(max),
    }
}

pub const BOOLEAN: Type = Type::Boolean;
pub const STRING: Type = Type::String;
/// An unbounded Int32.
pub const INT: Type = Type::Int32 {
    min: None,
    max: None,
};

impl Type {
    /// With the lower bound `lo` (Float64).
    pub const fn min(mut self, lo: f64) -> Self {
        if let Type::Float64 { min, .. } = &mut self {
            *min = Some(lo);
        }
        self
    }
    /// With the bounds `[lo, hi]` (Float64).
    pub const fn range(mut self, lo: f64, hi: f64) -> Self {
        if let Type::Float64 { min, max, .. } = &mut self {
            *min = Some(lo);
            *max = Some(hi);
        }
        self
    }
}

/// A variable without value reference and accessor.
#[derive(Clone, Copy, Debug)]
pub struct Def {
    pub name: &'static str,
    pub ty: Type,
    pub causality: Causality,
    pub variability: Variability,
    /// 0: a scalar; n: the array `name[1]..name[n]` on consecutive value references.
    pub count: usize,
    /// For outputs: the inputs it depends on directly (names); `None` = all.
    pub depends_on: Option<&'static [&'static str]>,
    pub description: &'static str,
}

const fn def(
    name: &'static str,
    ty: Type,
    causality: Causality,
    variability: Variability,
    depends_on: Option<&'static [&'static str]>,
    description: &'static str,
) -> Def {
    Def {
        name,
        ty,
        causality,
        variability,
        count: 0,
        depends_on,
        description,
    }
}

/// A fixed parameter.
pub const fn param(name: &'static str, ty: Type, description: &'static str) -> Def {
    def(
        name,
        ty,
        Causality::Parameter,
        Variability::Fixed,
        None,
        description,
    )
}

/// A fixed calculated parameter.
pub const fn calculated(name: &'static str, ty: Type, description: &'static str) -> Def {
    let c = Causality::CalculatedParameter;
    def(name, ty, c, Variability::Fixed, None, description)
}

/// A continuous input.
pub const fn input(name: &'static str, ty: Type, description: &'static str) -> Def {
    def(
        name,
        ty,
        Causality::Input,
        Variability::Continuous,
        None,
        description,
    )
}

/// A continuous output that depends on no input (see [`Def::deps`]).
pub const fn output(name: &'static str, ty: Type, description: &'static str) -> Def {
    let c = Causality::Output;
    def(name, ty, c, Variability::Continuous, Some(&[]), description)
}

impl Def {
    /// The array `name[1]..name[n]`.
    pub const fn array(mut self, n: usize) -> Self {
        self.count = n;
        self
    }
    /// An output depending directly on these inputs.
    pub const fn deps(mut self, inputs: &'static [&'static str]) -> Self {
        self.depends_on = Some(inputs);
        self
    }
    /// An output depending on every input.
    pub const fn deps_all(mut self) -> Self {
        self.depends_on = None;
        self
    }
    pub const fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }
    /// The declaration with its accessor.
    pub fn with<M>(self, acc: Acc<M>) -> Decl<M> {
        Decl { def: self, acc }
    }
}

/// Typed get/set functions; `usize` is the array index (0 for scalars).
pub enum Acc<M> {
    Float64(fn(&M, usize) -> f64, Option<fn(&mut M, usize, f64)>),
    Int32(fn(&M, usize) -> i32, Option<fn(&mut M, usize, i32)>),
    Boolean(fn(&M, usize) -> bool, Option<fn(&mut M, usize, bool)>),
    String(fn(&M, usize) -> String, Option<fn(&mut M, usize, String)>),
}

/// A value type a variable can have: picks the [`Acc`]/[`Access`] variant for
/// [`rw!`]/[`ro!`] and the typed get/check/set of [`VariableTable`].
pub trait Value: Sized {
    const TYPE: BaseType;
    fn read(&self) -> Self;
    fn acc<M>(get: fn(&M, usize) -> Self, set: Option<fn(&mut M, usize, Self)>) -> Acc<M>;
    fn get<M>(access: &Access<M>, m: &M, index: usize) -> Option<Self>;
    fn set<M>(access: &Access<M>, m: &mut M, index: usize, value: Self);
    /// Why `self` cannot be assigned to a variable with `access`, if it cannot.
    fn invalid<M>(&self, _access: &Access<M>) -> Option<String> {
        None
    }
}

/// Whether `x` lies outside the declared bounds.
fn outside<T: PartialOrd>(x: T, min: Option<T>, max: Option<T>) -> bool {
    min.is_some_and(|lo| x < lo) || max.is_some_and(|hi| x > hi)
}

/// `impl Value` of a type and its `Access` variant; a bounded one (`bounded |x, min, max|
/// ...`) refuses a value as the check says, given the variable's declared bounds.
macro_rules! value {
    ($t:ty, $variant:ident, $read:expr $(, bounded $check:expr)?) => {
        impl Value for $t {
            const TYPE: BaseType = BaseType::$variant;
            fn read(&self) -> Self {
                $read(self)
            }
            fn acc<M>(get: fn(&M, usize) -> Self, set: Option<fn(&mut M, usize, Self)>) -> Acc<M> {
                Acc::$variant(get, set)
            }
            fn get<M>(access: &Access<M>, m: &M, index: usize) -> Option<Self> {
                match access {
                    Access::$variant { get, .. } => Some(get(m, index)),
                    _ => None,
                }
            }
            fn set<M>(access: &Access<M>, m: &mut M, index: usize, value: Self) {
                if let Access::$variant { set: Some(set), .. } = access {
                    set(m, index, value);
                }
            }
            $(
                fn invalid<M>(&self, access: &Access<M>) -> Option<String> {
                    let &Access::$variant { min, max, .. } = access else {
                        return None;
                    };
                    $check(*self, min, max)
                }
            )?
        }
    };
}
value!(f64, Float64, |v: &f64| *v, bounded |x: f64, min, max| {
    if !x.is_finite() {
        return Some(format!("must be finite, got {x}"));
    }
    let bound = |b: Option<f64>, inf: &str| b.map_or(inf.into(), |b| b.to_string());
    outside(x, min, max).then(|| {
        format!(
            "= {x} is outside [{}, {}]",
            bound(min, "-inf"),
            bound(max, "inf")
        )
    })
});
value!(i32, Int32, |v: &i32| *v, bounded |x: i32, min, max| {
    outside(x, min, max).then(|| format!("= {x} is out of range"))
});
value!(bool, Boolean, |v: &bool| *v);
value!(String, String, |v: &String| v.clone());

/// Read-write accessor of a place: `rw!(|m| m.params.kp)`, `rw!(|m, i| m.params.w[i])`.
/// The model type is `M` where it is used.
#[macro_export]
macro_rules! rw {
    (|$m:ident| $e:expr) => {
        $crate::fmu::variables::Value::acc(
            |$m: &M, _: usize| $crate::fmu::variables::Value::read(&$e),
            Some(|$m: &mut M, _: usize, v| $e = v),
        )
    };
    (|$m:ident, $i:ident| $e:expr) => {
        $crate::fmu::variables::Value::acc(
            |$m: &M, $i: usize| $crate::fmu::variables::Value::read(&$e),
            Some(|$m: &mut M, $i: usize, v| $e = v),
        )
    };
}

/// Read-only accessor: `ro!(|m| m.outputs().phase)`, `ro!(|m, i| m.frame.force[i])`.
#[macro_export]
macro_rules! ro {
    (|$m:ident| $e:expr) => {
        $crate::fmu::variables::Value::acc(|$m: &M, _: usize| $e, None)
    };
    (|$m:ident, $i:ident| $e:expr) => {
        $crate::fmu::variables::Value::acc(|$m: &M, $i: usize| $e, None)
    };
}

/// A model's variables in modelDescription order, each `value_reference => declaration`.
#[macro_export]
macro_rules! table {
    ($($vr:literal => $decl:expr),* $(,)?) => {
        vec![$(($vr, $decl)),*]
    };
}

/// A declared variable: its [`Def`] and accessor.
pub struct Decl<M> {
    pub def: Def,
    pub acc: Acc<M>,
}

impl<M> Decl<M> {
    pub fn deps(mut self, inputs: &'static [&'static str]) -> Self {
        self.def.depends_on = Some(inputs);
        self
    }
    pub fn deps_all(mut self) -> Self {
        self.def.depends_on = None;
        self
    }
}

/// Declarations shared by several FMUs, taken out by name where each FMU lists them.
pub struct Group<M>(pub Vec<Decl<M>>);

impl<M> Group<M> {
    /// The declaration named `name`; panics if the group has none (a programming error
    /// every FMU test catches at the first use of the table).
    pub fn take(&mut self, name: &str) -> Decl<M> {
        match self.0.iter().position(|d| d.def.name == name) {
            Some(i) => self.0.remove(i),
            None => panic!("no variable '{name}' in the group"),
        }
    }
}

impl<M> VariableTable<M> {
    /// The table of `decls` (arrays expanded); panics on a duplicate value reference or an
    /// accessor of another type than declared (programming errors that
    /// tests/value_references.rs catches for every FMU).
    pub fn declare(decls: Vec<(u32, Decl<M>)>) -> Self {
        let mut variables = Vec::new();
        for (vr, Decl { def, acc }) in decls {
            let names: Vec<(String, usize)> = if def.count == 0 {
                vec![(def.name.to_string(), 0)]
            } else {
                (0..def.count)
                    .map(|i| (format!("{}[{}]", def.name, i + 1), i))
                    .collect()
            };
            for (name, index) in names {
                let access = match (def.ty, &acc) {
                    (Type::Float64 { unit, min, max }, &Acc::Float64(get, set)) => {
                        Access::Float64 {
                            get,
                            set,
                            unit,
                            min,
                            max,
                        }
                    }
                    (Type::Int32 { min, max }, &Acc::Int32(get, set)) => {
                        Access::Int32 { get, set, min, max }
                    }
                    (Type::Boolean, &Acc::Boolean(get, set)) => Access::Boolean { get, set },
                    (Type::String, &Acc::String(get, set)) => Access::String { get, set },
                    (ty, _) => panic!("'{}': the accessor is not of type {ty:?}", def.name),
                };
                variables.push(Variable {
                    name,
                    value_reference: vr + index as u32,
                    description: def.description.to_string(),
                    causality: def.causality,
                    variability: def.variability,
                    index,
                    access,
                    depends_on: def.depends_on,
                });
            }
        }
        match VariableTable::new(variables) {
            Ok(t) => t,
            Err(e) => panic!("variable table: {e}"),
        }
    }
}
