//! One FMI 3.0 Co-Simulation instance: safe wrappers around the CS functions, with the
//! FMU's log collected through FMI 3.0's (non-variadic) logger.

use std::ffi::{c_void, CStr};
use std::ptr;
use std::sync::Arc;

use kafo_fmi3_types::*;

use super::library::{fmi3GetTYPE, Fmi3, Fmi3Functions, Fmu3};
use crate::binding::{
    c_string, c_strings, fmu_state_methods, instance_common, lossy, no_argument_calls, pointers,
    same_len, with_categories, Loaded,
};
use crate::instance::{FmuState, LogCollector, LogRecord, Status};
use crate::{MasterError, Result};

/// What the FMU passes back to the logger as its instance environment.
struct Env3 {
    log: Arc<LogCollector>,
    name: String,
}

unsafe extern "C" fn log_message(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the Env3 the owning Instance3 keeps boxed (stable address) for
    // longer than the FMU instance exists.
    let env = unsafe { &*(env as *const Env3) };
    let record = LogRecord {
        instance: env.name.clone(),
        status,
        category: lossy(category),
        message: lossy(message),
    };
    env.log.record(record, status_name);
}

/// fmi3DoStep's status and out-arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepResult {
    pub status: Status,
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// An instantiated FMI 3.0 Co-Simulation FMU. Freed exactly once, by
/// [`Instance3::free`] or drop.
pub struct Instance3 {
    instance: fmi3Instance,
    name: String,
    // Boxed: the FMU keeps this address, so it must not move with the Instance3.
    _env: Box<Env3>,
    log: Arc<LogCollector>,
    // Last: the library stays loaded until everything above is gone.
    fmu: Arc<Loaded<Fmi3>>,
}

// SAFETY: FMI 3.0 lets an instance be used from any thread, one call at a time, which
// `&mut self` on every call guarantees; the log is behind a Mutex.
unsafe impl Send for Instance3 {}

impl Fmu3 {
    /// fmi3InstantiateCoSimulation with the description's instantiationToken and the
    /// unpacked resources' path, without event mode, early return or intermediate
    /// variables. Log records are collected (see [`Instance3::take_log`]) and echoed to
    /// stderr if KAFO_MASTER_ECHO_LOG is set.
    pub fn instantiate(
        &self,
        instance_name: &str,
        visible: bool,
        logging_on: bool,
    ) -> Result<Instance3> {
        let token = self.model_description().guid.clone();
        let resources = self.resource_path().to_owned();
        self.instantiate_raw(
            Some(instance_name),
            Some(&token),
            Some(&resources),
            visible,
            logging_on,
            false,
            false,
        )
    }

    /// fmi3InstantiateCoSimulation with caller-chosen arguments (None passes NULL), so
    /// tests can hand the FMU a wrong token or ask for event mode.
    #[allow(clippy::too_many_arguments)]
    pub fn instantiate_raw(
        &self,
        instance_name: Option<&str>,
        instantiation_token: Option<&str>,
        resource_path: Option<&CStr>,
        visible: bool,
        logging_on: bool,
        event_mode_used: bool,
        early_return_allowed: bool,
    ) -> Result<Instance3> {
        let c_name = instance_name
            .map(|s| c_string(s, "instance name"))
            .transpose()?;
        let c_token = instantiation_token
            .map(|s| c_string(s, "instantiation token"))
            .transpose()?;
        let log = Arc::new(LogCollector::new());
        let env = Box::new(Env3 {
            log: Arc::clone(&log),
            name: instance_name.unwrap_or_default().to_string(),
        });
        let as_ptr = |c: Option<&CStr>| c.map_or(ptr::null(), CStr::as_ptr);
        let f = &self.inner.functions;
        // SAFETY: every pointer is NULL or valid for the call; `env` is moved into the
        // Instance3 (heap address unchanged) and outlives the FMU instance.
        let instance = unsafe {
            (f.fmi3InstantiateCoSimulation)(
                as_ptr(c_name.as_deref()),
                as_ptr(c_token.as_deref()),
                as_ptr(resource_path),
                visible,
                logging_on,
                event_mode_used,
                early_return_allowed,
                ptr::null(),
                0,
                &*env as *const Env3 as *mut c_void,
                Some(log_message),
                None,
            )
        };
        if instance.is_null() {
            return Err(MasterError::Instantiate {
                function: "fmi3InstantiateCoSimulation",
                log: log.since(0),
            });
        }
        Ok(Instance3 {
            instance,
            name: instance_name.unwrap_or_default().to_string(),
            _env: env,
            log,
            fmu: Arc::clone(&self.inner),
        })
    }
}

/// A typed get or set of scalars whose values pass to the FMU unconverted.
macro_rules! typed {
    ($name:ident, $function:ident, $values:ident: $t:ty, $ptr:ident) => {
        pub fn $name(&mut self, vrs: &[fmi3ValueReference], $values: $t) -> Result<Status> {
            same_len(vrs.len(), $values.len(), stringify!($function))?;
            self.call(stringify!($function), |f, c| unsafe {
                // SAFETY: both buffers hold vrs.len() elements (scalars: nValues = nvr).
                (f.$function)(c, vrs.as_ptr(), vrs.len(), $values.$ptr(), vrs.len())
            })
        }
    };
}

/// One fmi3Get{Float64,Int32,Boolean,String,...} of `vrs` into `out` (one value each).
///
/// # Safety
/// `out` holds `vrs.len()` elements; `c` is a live instance of the library `get` is from.
unsafe fn get_array<T>(
    get: fmi3GetTYPE<T>,
    c: fmi3Instance,
    vrs: &[fmi3ValueReference],
    out: &mut [T],
) -> fmi3Status {
    // SAFETY: as the caller guarantees.
    unsafe { get(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), vrs.len()) }
}

instance_common!(
    Instance3,
    instance: fmi3Instance,
    Fmi3Functions,
    fmi3FreeInstance,
    get_array,
    fmi3GetTYPE,
    fmi3GetBoolean = 0u8,
    fmi3GetString,
);

impl Instance3 {
    /// The FMU this instance belongs to.
    pub fn fmu(&self) -> Fmu3 {
        Fmu3 {
            inner: Arc::clone(&self.fmu),
        }
    }

    pub fn model_description(&self) -> &crate::ModelDescription {
        &self.fmu.model_description
    }

    /// The raw fmi3Instance, for deliberately wrong calls through [`Self::functions`].
    pub fn instance(&self) -> fmi3Instance {
        self.instance
    }

    // ---- life cycle ------------------------------------------------------------

    /// fmi3SetDebugLogging; an empty `categories` means all categories.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Result<Status> {
        with_categories(categories, |n, p| {
            self.call("fmi3SetDebugLogging", |f, c| {
                // SAFETY: `p` holds `n` valid C strings (or is NULL with n = 0).
                unsafe { (f.fmi3SetDebugLogging)(c, logging_on, n, p) }
            })
        })?
    }

    /// fmi3EnterInitializationMode; `None` means "not defined".
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Status> {
        self.call("fmi3EnterInitializationMode", |f, c| {
            // SAFETY: plain values.
            unsafe {
                (f.fmi3EnterInitializationMode)(
                    c,
                    tolerance.is_some(),
                    tolerance.unwrap_or(0.0),
                    start_time,
                    stop_time.is_some(),
                    stop_time.unwrap_or(0.0),
                )
            }
        })
    }

    no_argument_calls!(
        exit_initialization_mode: fmi3ExitInitializationMode,
        terminate: fmi3Terminate,
        reset: fmi3Reset,
    );

    /// fmi3DoStep with its four out-arguments.
    pub fn do_step(
        &mut self,
        current_communication_point: f64,
        communication_step_size: f64,
        no_set_fmu_state_prior_to_current_point: bool,
    ) -> Result<StepResult> {
        let (mut event, mut terminate, mut early) = (0u8, 0u8, 0u8);
        let mut last = f64::NAN;
        let status = self.call("fmi3DoStep", |f, c| unsafe {
            // SAFETY: plain values and four valid out-pointers.
            (f.fmi3DoStep)(
                c,
                current_communication_point,
                communication_step_size,
                no_set_fmu_state_prior_to_current_point,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        })?;
        Ok(StepResult {
            status,
            event_handling_needed: event != 0,
            terminate_simulation: terminate != 0,
            early_return: early != 0,
            last_successful_time: last,
        })
    }

    // ---- get / set by value reference ------------------------------------------

    typed!(get_float64, fmi3GetFloat64, values: &mut [f64], as_mut_ptr);
    typed!(get_int32, fmi3GetInt32, values: &mut [i32], as_mut_ptr);
    typed!(set_float64, fmi3SetFloat64, values: &[f64], as_ptr);
    typed!(set_int32, fmi3SetInt32, values: &[i32], as_ptr);
    typed!(set_boolean, fmi3SetBoolean, values: &[bool], as_ptr);

    pub fn set_string(&mut self, vrs: &[fmi3ValueReference], values: &[&str]) -> Result<Status> {
        same_len(vrs.len(), values.len(), "fmi3SetString")?;
        let owned = c_strings(values, "string value")?;
        let ptrs = pointers(&owned);
        self.call("fmi3SetString", |f, c| unsafe {
            // SAFETY: both buffers hold vrs.len() elements; the strings outlive the call.
            (f.fmi3SetString)(c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr(), vrs.len())
        })
    }

    // ---- FMU state -------------------------------------------------------------

    fmu_state_methods!(
        fmi3GetFMUState,
        fmi3SetFMUState,
        fmi3FreeFMUState,
        fmi3SerializedFMUStateSize,
        fmi3SerializeFMUState,
        fmi3DeserializeFMUState
    );

    /// fmi3GetFMUState into an existing state (the FMU overwrites it).
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Result<Status> {
        self.call("fmi3GetFMUState", |f, c| unsafe {
            // SAFETY: a handle from this FMU, passed by pointer.
            (f.fmi3GetFMUState)(c, &mut state.0)
        })
    }
}
