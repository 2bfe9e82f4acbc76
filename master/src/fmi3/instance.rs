//! One FMI 3.0 Co-Simulation instance: safe wrappers around the CS functions, with the
//! FMU's log collected through FMI 3.0's (non-variadic) logger.

use std::ffi::{c_void, CStr};
use std::ptr;
use std::sync::Arc;

use kafo_fmi3_types::*;

use super::library::{Fmi3Functions, Fmu3, Loaded3};
use crate::instance::{c_string, lossy, same_len, FmuState, LogCollector, LogRecord, Status};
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
    fmu: Arc<Loaded3>,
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

impl Instance3 {
    pub fn name(&self) -> &str {
        &self.name
    }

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

    pub fn functions(&self) -> &Fmi3Functions {
        &self.fmu.functions
    }

    /// Remove and return everything logged so far.
    pub fn take_log(&self) -> Vec<LogRecord> {
        self.log.take()
    }

    /// A copy of everything logged and not yet taken.
    pub fn log_records(&self) -> Vec<LogRecord> {
        self.log.since(0)
    }

    /// Echo log records to stderr as they arrive.
    pub fn set_log_echo(&self, on: bool) {
        self.log.set_echo(on);
    }

    /// fmi3FreeInstance now (dropping does the same).
    pub fn free(mut self) {
        self.free_now();
    }

    fn free_now(&mut self) {
        let c = std::mem::replace(&mut self.instance, ptr::null_mut());
        if !c.is_null() {
            // SAFETY: `c` came from fmi3InstantiateCoSimulation and is freed only here.
            unsafe { (self.fmu.functions.fmi3FreeInstance)(c) }
        }
    }

    /// Run one FMI call and turn its status into a Result carrying what it logged.
    fn call(
        &mut self,
        function: &'static str,
        f: impl FnOnce(&Fmi3Functions, fmi3Instance) -> fmi3Status,
    ) -> Result<Status> {
        let mark = self.log.len();
        let status = f(&self.fmu.functions, self.instance);
        if status == fmi3OK {
            Ok(Status::Ok)
        } else if status == fmi3Warning {
            Ok(Status::Warning)
        } else {
            Err(MasterError::Status {
                function,
                status,
                log: self.log.since(mark),
            })
        }
    }

    // ---- life cycle ------------------------------------------------------------

    /// fmi3SetDebugLogging; an empty `categories` means all categories.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Result<Status> {
        let owned = categories
            .iter()
            .map(|c| c_string(c, "log category"))
            .collect::<Result<Vec<_>>>()?;
        let ptrs: Vec<fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        let p = if ptrs.is_empty() {
            ptr::null()
        } else {
            ptrs.as_ptr()
        };
        self.call("fmi3SetDebugLogging", |f, c| {
            // SAFETY: `ptrs` holds `len` valid C strings (or p is NULL with len 0).
            unsafe { (f.fmi3SetDebugLogging)(c, logging_on, ptrs.len(), p) }
        })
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

    pub fn exit_initialization_mode(&mut self) -> Result<Status> {
        // SAFETY (all no-argument calls below): a live instance.
        self.call("fmi3ExitInitializationMode", |f, c| unsafe {
            (f.fmi3ExitInitializationMode)(c)
        })
    }

    pub fn terminate(&mut self) -> Result<Status> {
        self.call("fmi3Terminate", |f, c| unsafe { (f.fmi3Terminate)(c) })
    }

    pub fn reset(&mut self) -> Result<Status> {
        self.call("fmi3Reset", |f, c| unsafe { (f.fmi3Reset)(c) })
    }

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

    /// fmi3GetBoolean; the FMU's bytes are read as "non-zero is true".
    pub fn get_boolean(
        &mut self,
        vrs: &[fmi3ValueReference],
        values: &mut [bool],
    ) -> Result<Status> {
        same_len(vrs.len(), values.len(), "fmi3GetBoolean")?;
        let mut raw = vec![0u8; vrs.len()];
        let st = self.call("fmi3GetBoolean", |f, c| unsafe {
            // SAFETY: both buffers hold vrs.len() elements.
            (f.fmi3GetBoolean)(c, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr(), vrs.len())
        })?;
        for (v, r) in values.iter_mut().zip(&raw) {
            *v = *r != 0;
        }
        Ok(st)
    }

    /// fmi3GetString; the strings are copied before the FMU may reuse its buffers.
    pub fn get_string(
        &mut self,
        vrs: &[fmi3ValueReference],
        values: &mut [String],
    ) -> Result<Status> {
        same_len(vrs.len(), values.len(), "fmi3GetString")?;
        let mut raw: Vec<fmi3String> = vec![ptr::null(); vrs.len()];
        let st = self.call("fmi3GetString", |f, c| unsafe {
            // SAFETY: both buffers hold vrs.len() elements.
            (f.fmi3GetString)(c, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr(), vrs.len())
        })?;
        for ((v, r), vr) in values.iter_mut().zip(&raw).zip(vrs) {
            if r.is_null() {
                return Err(MasterError::Library(format!(
                    "fmi3GetString returned a NULL string for value reference {vr}"
                )));
            }
            *v = lossy(*r);
        }
        Ok(st)
    }

    pub fn set_string(&mut self, vrs: &[fmi3ValueReference], values: &[&str]) -> Result<Status> {
        same_len(vrs.len(), values.len(), "fmi3SetString")?;
        let owned = values
            .iter()
            .map(|s| c_string(s, "string value"))
            .collect::<Result<Vec<_>>>()?;
        let ptrs: Vec<fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        self.call("fmi3SetString", |f, c| unsafe {
            // SAFETY: both buffers hold vrs.len() elements; the strings outlive the call.
            (f.fmi3SetString)(c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr(), vrs.len())
        })
    }

    // ---- FMU state -------------------------------------------------------------

    pub fn get_fmu_state(&mut self) -> Result<FmuState> {
        let mut state: fmi3FMUState = ptr::null_mut();
        self.call("fmi3GetFMUState", |f, c| unsafe {
            // SAFETY: `state` is a valid out-pointer (NULL asks for a new state).
            (f.fmi3GetFMUState)(c, &mut state)
        })?;
        Ok(FmuState(state))
    }

    /// fmi3GetFMUState into an existing state (the FMU overwrites it).
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Result<Status> {
        self.call("fmi3GetFMUState", |f, c| unsafe {
            // SAFETY: a handle from this FMU, passed by pointer.
            (f.fmi3GetFMUState)(c, &mut state.0)
        })
    }

    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<Status> {
        self.call("fmi3SetFMUState", |f, c| unsafe {
            // SAFETY: the handle came from this FMU (FmuState::from_raw is unsafe).
            (f.fmi3SetFMUState)(c, state.0)
        })
    }

    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<Status> {
        let mut raw = state.0;
        self.call("fmi3FreeFMUState", |f, c| unsafe {
            // SAFETY: a handle from this FMU, passed by pointer as the standard wants.
            (f.fmi3FreeFMUState)(c, &mut raw)
        })
    }

    pub fn serialized_fmu_state_size(&mut self, state: &FmuState) -> Result<usize> {
        let mut size = 0usize;
        self.call("fmi3SerializedFMUStateSize", |f, c| unsafe {
            // SAFETY: valid handle and out-pointer.
            (f.fmi3SerializedFMUStateSize)(c, state.0, &mut size)
        })?;
        Ok(size)
    }

    /// fmi3SerializedFMUStateSize followed by fmi3SerializeFMUState.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
        let size = self.serialized_fmu_state_size(state)?;
        let mut bytes = vec![0u8; size];
        self.call("fmi3SerializeFMUState", |f, c| unsafe {
            // SAFETY: `bytes` holds exactly `size` bytes.
            (f.fmi3SerializeFMUState)(c, state.0, bytes.as_mut_ptr(), size)
        })?;
        Ok(bytes)
    }

    /// fmi3DeserializeFMUState into a new state.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
        let mut state: fmi3FMUState = ptr::null_mut();
        self.call("fmi3DeserializeFMUState", |f, c| unsafe {
            // SAFETY: `bytes` is valid for its length; `state` is a valid out-pointer.
            (f.fmi3DeserializeFMUState)(c, bytes.as_ptr(), bytes.len(), &mut state)
        })?;
        Ok(FmuState(state))
    }
}

impl Drop for Instance3 {
    fn drop(&mut self) {
        self.free_now();
    }
}

impl std::fmt::Debug for Instance3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance3")
            .field("name", &self.name)
            .field("instance", &self.instance)
            .finish_non_exhaustive()
    }
}
