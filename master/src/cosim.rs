//! What a fixed-step Co-Simulation master needs of an FMU, over both FMI versions:
//! [`CoSimFmu`] and [`CoSimInstance`], implemented by the FMI 2.0 [`Fmu`]/[`Instance`],
//! the FMI 3.0 [`Fmu3`]/[`Instance3`] and the version-detecting [`AnyFmu`]/[`AnyInstance`].
//! The by-name helpers are written once here, as provided methods.

use std::path::Path;

use crate::fmi3::{Fmu3, Instance3};
use crate::instance::{LogRecord, Status};
use crate::model_description::{FmiVersion, ModelDescription, ScalarVariable, VarType};
use crate::value::{coerce, Value};
use crate::{Fmu, Instance, MasterError, Result};

/// An imported Co-Simulation FMU of either FMI version.
pub trait CoSimFmu {
    type Instance: CoSimInstance;
    fn model_description(&self) -> &ModelDescription;
    /// Instantiate for Co-Simulation with the description's GUID/token and resources.
    fn instantiate_cs(
        &self,
        instance_name: &str,
        visible: bool,
        logging_on: bool,
    ) -> Result<Self::Instance>;
}

/// The variable of `name`, which must be of one of the types `want`.
fn typed_var<'a>(
    md: &'a ModelDescription,
    name: &str,
    want: &[VarType],
) -> Result<&'a ScalarVariable> {
    let var = md.require(name)?;
    if !want.contains(&var.var_type) {
        return Err(MasterError::InvalidArgument(format!(
            "variable '{name}' is of type {:?}, not {:?}",
            var.var_type, want[0]
        )));
    }
    Ok(var)
}

/// Declares [`CoSimInstance`] and, from the same list of required methods, the impl for
/// [`AnyInstance`] that forwards each of them to the instance it holds; `provided` holds
/// the provided methods, which `AnyInstance` inherits.
macro_rules! co_sim_instance {
    (
        $(#[$attr:meta])*
        pub trait CoSimInstance {
            by_ref {
                $($(#[$ref_attr:meta])* fn $ref_name:ident(&self) -> $ref_ret:ty;)*
            }
            by_mut {
                $($(#[$mut_attr:meta])*
                fn $mut_name:ident(&mut self $(, $arg:ident: $t:ty)* $(,)?) -> $mut_ret:ty;)*
            }
            provided { $($provided:tt)* }
        }
    ) => {
        $(#[$attr])*
        pub trait CoSimInstance {
            $($(#[$ref_attr])* fn $ref_name(&self) -> $ref_ret;)*
            $($(#[$mut_attr])* fn $mut_name(&mut self $(, $arg: $t)*) -> $mut_ret;)*
            $($provided)*
        }

        impl CoSimInstance for AnyInstance {
            $(fn $ref_name(&self) -> $ref_ret {
                match self {
                    AnyInstance::Fmi2(i) => CoSimInstance::$ref_name(i),
                    AnyInstance::Fmi3(i) => CoSimInstance::$ref_name(i),
                }
            })*
            $(fn $mut_name(&mut self $(, $arg: $t)*) -> $mut_ret {
                match self {
                    AnyInstance::Fmi2(i) => CoSimInstance::$mut_name(i $(, $arg)*),
                    AnyInstance::Fmi3(i) => CoSimInstance::$mut_name(i $(, $arg)*),
                }
            })*
        }
    };
}

co_sim_instance! {
    /// A Co-Simulation instance of either FMI version, in the version-neutral types of the
    /// model description (Real = Float64, Integer = Int32).
    pub trait CoSimInstance {
        by_ref {
            fn model_description(&self) -> &ModelDescription;
            /// Remove and return everything logged so far.
            fn take_log(&self) -> Vec<LogRecord>;
        }
        by_mut {
            /// FMI 2.0: fmi2SetupExperiment then fmi2EnterInitializationMode; FMI 3.0:
            /// fmi3EnterInitializationMode. `None` means "not defined".
            fn initialize(
                &mut self,
                tolerance: Option<f64>,
                start_time: f64,
                stop_time: Option<f64>,
            ) -> Result<Status>;
            fn exit_initialization_mode(&mut self) -> Result<Status>;
            /// One communication step from `t` (no FMU state is set back before `t`). FMI 3.0:
            /// an event, early-return or termination request is a [`MasterError::Protocol`].
            fn step(&mut self, t: f64, h: f64) -> Result<Status>;
            fn terminate(&mut self) -> Result<Status>;
            fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<Status>;
            fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<Status>;
            fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<Status>;
            fn get_string(&mut self, vrs: &[u32], values: &mut [String]) -> Result<Status>;
            fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status>;
            fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status>;
            fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status>;
            fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status>;
        }
        provided {
            /// The value reference of the variable called `name`.
            fn value_reference(&self, name: &str) -> Result<u32> {
                Ok(self.model_description().require(name)?.value_reference)
            }

            fn get_real_by_name(&mut self, name: &str) -> Result<f64> {
                let md = self.model_description();
                let vr = typed_var(md, name, &[VarType::Real])?.value_reference;
                let mut v = [0.0];
                self.get_real(&[vr], &mut v)?;
                Ok(v[0])
            }

            fn get_integer_by_name(&mut self, name: &str) -> Result<i32> {
                let want = [VarType::Integer, VarType::Enumeration];
                let vr = typed_var(self.model_description(), name, &want)?.value_reference;
                let mut v = [0];
                self.get_integer(&[vr], &mut v)?;
                Ok(v[0])
            }

            fn get_boolean_by_name(&mut self, name: &str) -> Result<bool> {
                let md = self.model_description();
                let vr = typed_var(md, name, &[VarType::Boolean])?.value_reference;
                let mut v = [false];
                self.get_boolean(&[vr], &mut v)?;
                Ok(v[0])
            }

            fn get_string_by_name(&mut self, name: &str) -> Result<String> {
                let md = self.model_description();
                let vr = typed_var(md, name, &[VarType::String])?.value_reference;
                let mut v = [String::new()];
                self.get_string(&[vr], &mut v)?;
                let [s] = v;
                Ok(s)
            }

            fn set_real_by_name(&mut self, name: &str, value: f64) -> Result<Status> {
                let md = self.model_description();
                let vr = typed_var(md, name, &[VarType::Real])?.value_reference;
                self.set_real(&[vr], &[value])
            }

            fn set_integer_by_name(&mut self, name: &str, value: i32) -> Result<Status> {
                let want = [VarType::Integer, VarType::Enumeration];
                let vr = typed_var(self.model_description(), name, &want)?.value_reference;
                self.set_integer(&[vr], &[value])
            }

            fn set_boolean_by_name(&mut self, name: &str, value: bool) -> Result<Status> {
                let md = self.model_description();
                let vr = typed_var(md, name, &[VarType::Boolean])?.value_reference;
                self.set_boolean(&[vr], &[value])
            }

            fn set_string_by_name(&mut self, name: &str, value: &str) -> Result<Status> {
                let md = self.model_description();
                let vr = typed_var(md, name, &[VarType::String])?.value_reference;
                self.set_string(&[vr], &[value])
            }

            /// Set a variable from a [`Value`] of its type (an Integer may set a Real).
            fn set_value_by_name(&mut self, name: &str, value: &Value) -> Result<Status> {
                let var = self.model_description().require(name)?;
                let vr = var.value_reference;
                match coerce(value, var)? {
                    Value::Real(v) => self.set_real(&[vr], &[v]),
                    Value::Integer(v) => self.set_integer(&[vr], &[v]),
                    Value::Boolean(v) => self.set_boolean(&[vr], &[v]),
                    Value::String(v) => self.set_string(&[vr], &[&v]),
                }
            }

            /// Read a variable as a [`Value`] of its declared type.
            fn get_value_by_name(&mut self, name: &str) -> Result<Value> {
                let var_type = self.model_description().require(name)?.var_type;
                Ok(match var_type {
                    VarType::Real => Value::Real(self.get_real_by_name(name)?),
                    VarType::Integer | VarType::Enumeration => {
                        Value::Integer(self.get_integer_by_name(name)?)
                    }
                    VarType::Boolean => Value::Boolean(self.get_boolean_by_name(name)?),
                    VarType::String => Value::String(self.get_string_by_name(name)?),
                })
            }
        }
    }
}

fn either(a: Status, b: Status) -> Status {
    if a == Status::Warning || b == Status::Warning {
        Status::Warning
    } else {
        Status::Ok
    }
}

// ---- FMI 2.0 ------------------------------------------------------------------------

impl CoSimFmu for Fmu {
    type Instance = Instance;
    fn model_description(&self) -> &ModelDescription {
        Fmu::model_description(self)
    }
    fn instantiate_cs(&self, name: &str, visible: bool, logging_on: bool) -> Result<Instance> {
        self.instantiate(name, visible, logging_on)
    }
}

impl CoSimInstance for Instance {
    fn model_description(&self) -> &ModelDescription {
        &self.fmu.model_description
    }
    fn initialize(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Result<Status> {
        let a = self.setup_experiment(tol, start, stop)?;
        Ok(either(a, self.enter_initialization_mode()?))
    }
    fn exit_initialization_mode(&mut self) -> Result<Status> {
        Instance::exit_initialization_mode(self)
    }
    fn step(&mut self, t: f64, h: f64) -> Result<Status> {
        self.do_step(t, h, true)
    }
    fn terminate(&mut self) -> Result<Status> {
        Instance::terminate(self)
    }
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<Status> {
        Instance::get_real(self, vrs, values)
    }
    fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<Status> {
        Instance::get_integer(self, vrs, values)
    }
    fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<Status> {
        Instance::get_boolean(self, vrs, values)
    }
    fn get_string(&mut self, vrs: &[u32], values: &mut [String]) -> Result<Status> {
        Instance::get_string(self, vrs, values)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status> {
        Instance::set_real(self, vrs, values)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status> {
        Instance::set_integer(self, vrs, values)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status> {
        Instance::set_boolean(self, vrs, values)
    }
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status> {
        Instance::set_string(self, vrs, values)
    }
    fn take_log(&self) -> Vec<LogRecord> {
        Instance::take_log(self)
    }
}

// ---- FMI 3.0 ------------------------------------------------------------------------

impl CoSimFmu for Fmu3 {
    type Instance = Instance3;
    fn model_description(&self) -> &ModelDescription {
        Fmu3::model_description(self)
    }
    fn instantiate_cs(&self, name: &str, visible: bool, logging_on: bool) -> Result<Instance3> {
        self.instantiate(name, visible, logging_on)
    }
}

impl CoSimInstance for Instance3 {
    fn model_description(&self) -> &ModelDescription {
        Instance3::model_description(self)
    }
    fn initialize(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Result<Status> {
        self.enter_initialization_mode(tol, start, stop)
    }
    fn exit_initialization_mode(&mut self) -> Result<Status> {
        Instance3::exit_initialization_mode(self)
    }
    fn step(&mut self, t: f64, h: f64) -> Result<Status> {
        let r = self.do_step(t, h, true)?;
        let refused = if r.early_return {
            Some("returned early although earlyReturnAllowed = false")
        } else if r.event_handling_needed {
            Some("asked for event handling although eventModeUsed = false")
        } else if r.terminate_simulation {
            Some("asked to terminate the simulation")
        } else {
            None
        };
        match refused {
            Some(why) => Err(MasterError::Protocol(format!(
                "fmi3DoStep from t = {t} with h = {h} {why}"
            ))),
            None => Ok(r.status),
        }
    }
    fn terminate(&mut self) -> Result<Status> {
        Instance3::terminate(self)
    }
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<Status> {
        self.get_float64(vrs, values)
    }
    fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<Status> {
        self.get_int32(vrs, values)
    }
    fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<Status> {
        Instance3::get_boolean(self, vrs, values)
    }
    fn get_string(&mut self, vrs: &[u32], values: &mut [String]) -> Result<Status> {
        Instance3::get_string(self, vrs, values)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status> {
        self.set_float64(vrs, values)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status> {
        self.set_int32(vrs, values)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status> {
        Instance3::set_boolean(self, vrs, values)
    }
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status> {
        Instance3::set_string(self, vrs, values)
    }
    fn take_log(&self) -> Vec<LogRecord> {
        Instance3::take_log(self)
    }
}

// ---- either version -------------------------------------------------------------------

/// An FMU of the version its modelDescription.xml declares.
#[derive(Clone, Debug)]
pub enum AnyFmu {
    Fmi2(Fmu),
    Fmi3(Fmu3),
}

impl AnyFmu {
    /// Unpack the .fmu at `path` and load it as FMI 2.0 or 3.0 by its fmiVersion.
    pub fn open(path: impl AsRef<Path>) -> Result<AnyFmu> {
        let (extracted, md) = crate::binding::extract(path.as_ref())?;
        Ok(match md.version {
            FmiVersion::Fmi2 => AnyFmu::Fmi2(Fmu::from_extracted(extracted, md)?),
            FmiVersion::Fmi3 => AnyFmu::Fmi3(Fmu3::from_extracted(extracted, md)?),
        })
    }

    pub fn version(&self) -> FmiVersion {
        match self {
            AnyFmu::Fmi2(_) => FmiVersion::Fmi2,
            AnyFmu::Fmi3(_) => FmiVersion::Fmi3,
        }
    }
}

/// An instance of an [`AnyFmu`].
#[derive(Debug)]
pub enum AnyInstance {
    Fmi2(Instance),
    Fmi3(Instance3),
}

impl CoSimFmu for AnyFmu {
    type Instance = AnyInstance;
    fn model_description(&self) -> &ModelDescription {
        match self {
            AnyFmu::Fmi2(f) => f.model_description(),
            AnyFmu::Fmi3(f) => f.model_description(),
        }
    }
    fn instantiate_cs(&self, name: &str, visible: bool, logging_on: bool) -> Result<AnyInstance> {
        Ok(match self {
            AnyFmu::Fmi2(f) => AnyInstance::Fmi2(f.instantiate(name, visible, logging_on)?),
            AnyFmu::Fmi3(f) => AnyInstance::Fmi3(f.instantiate(name, visible, logging_on)?),
        })
    }
}
