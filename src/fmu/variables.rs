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

/// FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
}

impl fmt::Display for BaseType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        })
    }
}

/// Typed accessors; `index` is the variable's array index (0 for scalars).
pub enum Access<M> {
    Real {
        get: fn(&M, usize) -> f64,
        set: Option<fn(&mut M, usize, f64)>,
        unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Integer {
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
        set: Option<fn(&mut M, usize, &str)>,
    },
}

impl<M> Access<M> {
    pub fn base_type(&self) -> BaseType {
        match self {
            Access::Real { .. } => BaseType::Real,
            Access::Integer { .. } => BaseType::Integer,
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
    pub depends_on: Option<Vec<&'static str>>,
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

    pub fn get_real(&self, m: &M, vr: u32) -> Result<f64, VariableError> {
        let v = self.lookup(vr, BaseType::Real)?;
        match &v.access {
            Access::Real { get, .. } => Ok(get(m, v.index)),
            _ => unreachable!("lookup checked the type"),
        }
    }

    pub fn get_integer(&self, m: &M, vr: u32) -> Result<i32, VariableError> {
        let v = self.lookup(vr, BaseType::Integer)?;
        match &v.access {
            Access::Integer { get, .. } => Ok(get(m, v.index)),
            _ => unreachable!("lookup checked the type"),
        }
    }

    pub fn get_boolean(&self, m: &M, vr: u32) -> Result<bool, VariableError> {
        let v = self.lookup(vr, BaseType::Boolean)?;
        match &v.access {
            Access::Boolean { get, .. } => Ok(get(m, v.index)),
            _ => unreachable!("lookup checked the type"),
        }
    }

    pub fn get_string(&self, m: &M, vr: u32) -> Result<String, VariableError> {
        let v = self.lookup(vr, BaseType::String)?;
        match &v.access {
            Access::String { get, .. } => Ok(get(m, v.index)),
            _ => unreachable!("lookup checked the type"),
        }
    }

    /// Checks a Real assignment without applying it (so a batch can be all-or-nothing).
    pub fn check_real(&self, vr: u32, value: f64, ctx: SetContext) -> Result<(), VariableError> {
        let v = self.lookup(vr, BaseType::Real)?;
        self.check_settable(v, vr, ctx)?;
        if let Access::Real { min, max, .. } = &v.access {
            if !value.is_finite() {
                return Err(VariableError(format!(
                    "'{}' must be finite, got {value}",
                    v.name
                )));
            }
            if min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi) {
                return Err(VariableError(format!(
                    "'{}' = {value} is outside [{}, {}]",
                    v.name,
                    min.map_or("-inf".into(), |x| x.to_string()),
                    max.map_or("inf".into(), |x| x.to_string())
                )));
            }
        }
        Ok(())
    }

    pub fn set_real(&self, m: &mut M, vr: u32, value: f64) {
        if let Some(v) = self.by_reference(vr) {
            if let Access::Real { set: Some(set), .. } = &v.access {
                set(m, v.index, value);
            }
        }
    }

    pub fn check_integer(&self, vr: u32, value: i32, ctx: SetContext) -> Result<(), VariableError> {
        let v = self.lookup(vr, BaseType::Integer)?;
        self.check_settable(v, vr, ctx)?;
        if let Access::Integer { min, max, .. } = &v.access {
            if min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi) {
                return Err(VariableError(format!(
                    "'{}' = {value} is out of range",
                    v.name
                )));
            }
        }
        Ok(())
    }

    pub fn set_integer(&self, m: &mut M, vr: u32, value: i32) {
        if let Some(v) = self.by_reference(vr) {
            if let Access::Integer { set: Some(set), .. } = &v.access {
                set(m, v.index, value);
            }
        }
    }

    pub fn check_boolean(&self, vr: u32, ctx: SetContext) -> Result<(), VariableError> {
        let v = self.lookup(vr, BaseType::Boolean)?;
        self.check_settable(v, vr, ctx)
    }

    pub fn set_boolean(&self, m: &mut M, vr: u32, value: bool) {
        if let Some(v) = self.by_reference(vr) {
            if let Access::Boolean { set: Some(set), .. } = &v.access {
                set(m, v.index, value);
            }
        }
    }

    pub fn check_string(&self, vr: u32, ctx: SetContext) -> Result<(), VariableError> {
        let v = self.lookup(vr, BaseType::String)?;
        self.check_settable(v, vr, ctx)
    }

    pub fn set_string(&self, m: &mut M, vr: u32, value: &str) {
        if let Some(v) = self.by_reference(vr) {
            if let Access::String { set: Some(set), .. } = &v.access {
                set(m, v.index, value);
            }
        }
    }
}

/// Builder that keeps table definitions short and readable.
pub struct TableBuilder<M> {
    variables: Vec<Variable<M>>,
}

impl<M> Default for TableBuilder<M> {
    fn default() -> Self {
        TableBuilder {
            variables: Vec::new(),
        }
    }
}

/// A Real variable under construction.
pub struct RealSpec<M> {
    /// The value reference (of the first element, for an array).
    pub vr: u32,
    pub name: &'static str,
    pub description: &'static str,
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub get: fn(&M, usize) -> f64,
    pub set: Option<fn(&mut M, usize, f64)>,
}

#[allow(clippy::too_many_arguments)] // each argument is one column of the table
impl<M> TableBuilder<M> {
    fn push(
        &mut self,
        value_reference: u32,
        name: String,
        description: &str,
        causality: Causality,
        variability: Variability,
        index: usize,
        access: Access<M>,
        depends_on: Option<Vec<&'static str>>,
    ) {
        self.variables.push(Variable {
            name,
            value_reference,
            description: description.to_string(),
            causality,
            variability,
            index,
            access,
            depends_on,
        });
    }

    /// A Real parameter, or `count` of them named `name[1]..name[count]` when count > 0.
    pub fn real(
        &mut self,
        causality: Causality,
        variability: Variability,
        spec: RealSpec<M>,
        count: usize,
        depends_on: Option<Vec<&'static str>>,
    ) -> &mut Self {
        // Element i of an array gets the reference spec.vr + i.
        let names: Vec<(String, usize)> = if count == 0 {
            vec![(spec.name.to_string(), 0)]
        } else {
            (0..count)
                .map(|i| (format!("{}[{}]", spec.name, i + 1), i))
                .collect()
        };
        for (name, index) in names {
            let access = Access::Real {
                get: spec.get,
                set: spec.set,
                unit: spec.unit,
                min: spec.min,
                max: spec.max,
            };
            self.push(
                spec.vr + index as u32,
                name,
                spec.description,
                causality,
                variability,
                index,
                access,
                depends_on.clone(),
            );
        }
        self
    }

    pub fn boolean(
        &mut self,
        vr: u32,
        name: &'static str,
        description: &'static str,
        causality: Causality,
        variability: Variability,
        get: fn(&M, usize) -> bool,
        set: Option<fn(&mut M, usize, bool)>,
    ) -> &mut Self {
        self.push(
            vr,
            name.to_string(),
            description,
            causality,
            variability,
            0,
            Access::Boolean { get, set },
            None,
        );
        self
    }

    pub fn integer(
        &mut self,
        vr: u32,
        name: &'static str,
        description: &'static str,
        causality: Causality,
        variability: Variability,
        range: (Option<i32>, Option<i32>),
        get: fn(&M, usize) -> i32,
        set: Option<fn(&mut M, usize, i32)>,
    ) -> &mut Self {
        let access = Access::Integer {
            get,
            set,
            min: range.0,
            max: range.1,
        };
        self.push(
            vr,
            name.to_string(),
            description,
            causality,
            variability,
            0,
            access,
            None,
        );
        self
    }

    pub fn string(
        &mut self,
        vr: u32,
        name: &'static str,
        description: &'static str,
        causality: Causality,
        variability: Variability,
        get: fn(&M, usize) -> String,
        set: Option<fn(&mut M, usize, &str)>,
    ) -> &mut Self {
        self.push(
            vr,
            name.to_string(),
            description,
            causality,
            variability,
            0,
            Access::String { get, set },
            None,
        );
        self
    }

    /// The table; panics on a duplicate value reference (a programming error that
    /// tests/value_references.rs catches for every FMU).
    pub fn build(self) -> VariableTable<M> {
        match VariableTable::new(self.variables) {
            Ok(t) => t,
            Err(e) => panic!("variable table: {e}"),
        }
    }
}
