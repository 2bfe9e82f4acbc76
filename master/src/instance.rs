//! One FMU instance: safe wrappers around every FMI 2.0 function, log collection,
//! and raw entry points for tests that call the FMU wrongly on purpose.

use std::ffi::{c_char, c_int, c_void, CString};
use std::io::Write;
use std::ptr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use kafo_fmi2_types::*;

use super::binding::{
    c_string, c_strings, fmu_state_methods, instance_common, lossy, no_argument_calls, pointers,
    same_len, with_categories, Loaded,
};
use super::cosim::CoSimInstance;
use super::library::{fmi2GetTYPE, Fmi2, Fmi2Functions, Fmu};
use super::value::Value;
use super::{MasterError, Result};

unsafe extern "C" {
    // src/master/logger_shim.c: formats the variadic message, calls LogSink::sink.
    fn kafo_master_logger(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
    // FMI 2.0 requires the master to supply an allocator; the C one is what FMUs expect.
    fn calloc(nobj: usize, size: usize) -> *mut c_void;
    fn free(obj: *mut c_void);
}

/// One message an FMU logged through the callback (already formatted).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogRecord {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// Non-error outcome of an FMI call (errors become [`MasterError::Status`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
}

/// Where the C shim delivers messages; the FMU gets its address as the component
/// environment. Layout must match `kafo_master_log_sink` in logger_shim.c.
#[repr(C)]
struct LogSink {
    sink: extern "C" fn(
        user: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        text: *const c_char,
    ),
    user: *mut c_void,
}

#[derive(Default)]
pub(crate) struct LogCollector {
    records: Mutex<Vec<LogRecord>>,
    echo: AtomicBool,
}

impl LogCollector {
    pub(crate) fn new() -> LogCollector {
        let log = LogCollector::default();
        log.echo.store(env_echo(), Ordering::Relaxed);
        log
    }

    /// Keep a record (and echo it to stderr if asked to).
    pub(crate) fn record(&self, record: LogRecord, status_name: fn(c_int) -> &'static str) {
        if self.echo.load(Ordering::Relaxed) {
            // Ignore stderr failures: logging must never abort the FMU call.
            let _ = writeln!(
                std::io::stderr().lock(),
                "[{}] {} [{}] {}",
                record.instance,
                status_name(record.status),
                record.category,
                record.message
            );
        }
        self.lock().push(record);
    }

    pub(crate) fn set_echo(&self, on: bool) {
        self.echo.store(on, Ordering::Relaxed);
    }

    pub(crate) fn take(&self) -> Vec<LogRecord> {
        std::mem::take(&mut *self.lock())
    }

    fn lock(&self) -> MutexGuard<'_, Vec<LogRecord>> {
        // A poisoned log is still a log: never let it turn into a panic.
        self.records.lock().unwrap_or_else(|e| e.into_inner())
    }
    pub(crate) fn len(&self) -> usize {
        self.lock().len()
    }
    pub(crate) fn since(&self, mark: usize) -> Vec<LogRecord> {
        let records = self.lock();
        records[mark.min(records.len())..].to_vec()
    }
}

extern "C" fn collect_log(
    user: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    text: *const c_char,
) {
    if user.is_null() {
        return;
    }
    // SAFETY: `user` is the LogCollector the owning Instance keeps alive (Arc) for
    // longer than the FMU instance exists.
    let collector = unsafe { &*(user as *const LogCollector) };
    let record = LogRecord {
        instance: lossy(instance),
        status,
        category: lossy(category),
        message: lossy(text),
    };
    collector.record(record, status_name);
}

/// A snapshot of an instance's state made by fmi2GetFMUstate. It belongs to the
/// instance that made it; free it with [`Instance::free_fmu_state`] (or let
/// fmi2FreeInstance release it).
#[derive(Debug)]
pub struct FmuState(pub(crate) fmi2FMUstate);

// SAFETY: an opaque handle used only through the (Send) instance that owns it.
unsafe impl Send for FmuState {}

impl FmuState {
    pub fn as_raw(&self) -> fmi2FMUstate {
        self.0
    }
    /// # Safety
    /// Passing the result to the FMU is only sound if `raw` came from that FMU.
    pub unsafe fn from_raw(raw: fmi2FMUstate) -> FmuState {
        FmuState(raw)
    }
}

/// A typed get or set whose values pass to the FMU unconverted; buffers of one length.
macro_rules! typed {
    ($name:ident, $function:ident, $values:ident: $t:ty, $ptr:ident) => {
        pub fn $name(&mut self, vrs: &[fmi2ValueReference], $values: $t) -> Result<Status> {
            same_len(vrs.len(), $values.len(), stringify!($function))?;
            self.call(stringify!($function), |f, c| unsafe {
                // SAFETY: both buffers hold vrs.len() elements.
                (f.$function)(c, vrs.as_ptr(), vrs.len(), $values.$ptr())
            })
        }
    };
    // The input/output derivatives: one derivative order per value reference as well.
    ($name:ident, $function:ident, orders, $values:ident: $t:ty, $ptr:ident) => {
        pub fn $name(
            &mut self,
            vrs: &[fmi2ValueReference],
            orders: &[i32],
            $values: $t,
        ) -> Result<Status> {
            let function = stringify!($function);
            same_len(
                vrs.len(),
                orders.len(),
                concat!(stringify!($function), " (orders)"),
            )?;
            same_len(vrs.len(), $values.len(), function)?;
            self.call(function, |f, c| unsafe {
                // SAFETY: all buffers hold vrs.len() elements.
                (f.$function)(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), $values.$ptr())
            })
        }
    };
}

/// An instantiated FMU component. Freed exactly once, by [`Instance::free`] or drop.
pub struct Instance {
    component: fmi2Component,
    name: String,
    // Boxed: the FMU keeps these addresses, so they must not move with the Instance.
    _callbacks: Box<fmi2CallbackFunctions>,
    _sink: Box<LogSink>,
    log: Arc<LogCollector>,
    // Last: the library stays loaded until everything above is gone.
    pub(crate) fmu: Arc<Loaded<Fmi2>>,
}

// SAFETY: FMI 2.0 lets an instance be used from any thread, one call at a time,
// which `&mut self` on every call guarantees; the log is behind a Mutex.
unsafe impl Send for Instance {}

fn env_echo() -> bool {
    std::env::var_os("KAFO_MASTER_ECHO_LOG").is_some_and(|v| !v.is_empty() && v != "0")
}

impl Fmu {
    /// fmi2Instantiate as Co-Simulation with the description's GUID and the unpacked
    /// resources' URI. Log records are collected (see [`Instance::take_log`]) and
    /// echoed to stderr if KAFO_MASTER_ECHO_LOG is set.
    pub fn instantiate(
        &self,
        instance_name: &str,
        visible: bool,
        logging_on: bool,
    ) -> Result<Instance> {
        let guid = self.model_description().guid.clone();
        let resources = self.resource_uri().to_string();
        self.instantiate_raw(
            Some(instance_name),
            fmi2CoSimulation,
            Some(&guid),
            Some(&resources),
            visible,
            logging_on,
        )
    }

    /// fmi2Instantiate with caller-chosen arguments (None passes NULL), so tests can
    /// hand the FMU a wrong GUID, type or resource location.
    pub fn instantiate_raw(
        &self,
        instance_name: Option<&str>,
        fmu_type: fmi2Type,
        guid: Option<&str>,
        resource_location: Option<&str>,
        visible: bool,
        logging_on: bool,
    ) -> Result<Instance> {
        let opt = |s: Option<&str>, what| s.map(|s| c_string(s, what)).transpose();
        let c_name = opt(instance_name, "instance name")?;
        let c_guid = opt(guid, "GUID")?;
        let c_res = opt(resource_location, "resource location")?;
        let as_ptr = |c: &Option<CString>| c.as_ref().map_or(ptr::null(), |c| c.as_ptr());

        let log = Arc::new(LogCollector::new());
        let mut sink = Box::new(LogSink {
            sink: collect_log,
            user: Arc::as_ptr(&log) as *mut c_void,
        });
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(kafo_master_logger),
            allocateMemory: Some(calloc),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: &mut *sink as *mut LogSink as *mut c_void,
        });
        let f = &self.inner.functions;
        // SAFETY: every pointer is NULL or valid for the call; `callbacks`, `sink` and
        // `log` are moved into the Instance (heap addresses unchanged) and outlive it.
        let component = unsafe {
            (f.fmi2Instantiate)(
                as_ptr(&c_name),
                fmu_type,
                as_ptr(&c_guid),
                as_ptr(&c_res),
                &*callbacks,
                if visible { fmi2True } else { fmi2False },
                if logging_on { fmi2True } else { fmi2False },
            )
        };
        if component.is_null() {
            return Err(MasterError::Instantiate {
                function: "fmi2Instantiate",
                log: log.since(0),
            });
        }
        Ok(Instance {
            component,
            name: instance_name.unwrap_or_default().to_string(),
            _callbacks: callbacks,
            _sink: sink,
            log,
            fmu: Arc::clone(&self.inner),
        })
    }
}

fn to_fmi_bool(b: bool) -> fmi2Boolean {
    if b {
        fmi2True
    } else {
        fmi2False
    }
}

/// One fmi2Get{Real,Integer,Boolean,String} of `vrs` into `out`.
///
/// # Safety
/// `out` holds `vrs.len()` elements; `c` is a live instance of the library `get` is from.
unsafe fn get_array<T>(
    get: fmi2GetTYPE<T>,
    c: fmi2Component,
    vrs: &[fmi2ValueReference],
    out: &mut [T],
) -> fmi2Status {
    // SAFETY: as the caller guarantees.
    unsafe { get(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
}

instance_common!(
    Instance,
    component: fmi2Component,
    Fmi2Functions,
    fmi2FreeInstance,
    get_array,
    fmi2GetTYPE,
    fmi2GetBoolean = fmi2False,
    fmi2GetString,
);

impl Instance {
    /// The FMU this instance belongs to.
    pub fn fmu(&self) -> Fmu {
        Fmu {
            inner: Arc::clone(&self.fmu),
        }
    }

    /// The raw fmi2Component, for deliberately wrong calls through [`Self::functions`].
    pub fn component(&self) -> fmi2Component {
        self.component
    }

    // ---- lifecycle -------------------------------------------------------------

    /// fmi2SetDebugLogging; an empty `categories` means all categories.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> Result<Status> {
        with_categories(categories, |n, p| {
            self.call("fmi2SetDebugLogging", |f, c| {
                // SAFETY: `p` holds `n` valid C strings (or is NULL with n = 0).
                unsafe { (f.fmi2SetDebugLogging)(c, to_fmi_bool(logging_on), n, p) }
            })
        })?
    }

    /// fmi2SetupExperiment; `None` means "not defined".
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Status> {
        self.call("fmi2SetupExperiment", |f, c| {
            // SAFETY: plain values.
            unsafe {
                (f.fmi2SetupExperiment)(
                    c,
                    to_fmi_bool(tolerance.is_some()),
                    tolerance.unwrap_or(0.0),
                    start_time,
                    to_fmi_bool(stop_time.is_some()),
                    stop_time.unwrap_or(0.0),
                )
            }
        })
    }

    no_argument_calls!(
        enter_initialization_mode: fmi2EnterInitializationMode,
        exit_initialization_mode: fmi2ExitInitializationMode,
        terminate: fmi2Terminate,
        reset: fmi2Reset,
        cancel_step: fmi2CancelStep,
    );

    pub fn do_step(
        &mut self,
        current_communication_point: f64,
        communication_step_size: f64,
        no_set_fmu_state_prior_to_current_point: bool,
    ) -> Result<Status> {
        self.call("fmi2DoStep", |f, c| unsafe {
            (f.fmi2DoStep)(
                c,
                current_communication_point,
                communication_step_size,
                to_fmi_bool(no_set_fmu_state_prior_to_current_point),
            )
        })
    }

    // ---- get / set by value reference ------------------------------------------

    typed!(get_real, fmi2GetReal, values: &mut [f64], as_mut_ptr);
    typed!(get_integer, fmi2GetInteger, values: &mut [i32], as_mut_ptr);

    typed!(set_real, fmi2SetReal, values: &[f64], as_ptr);
    typed!(set_integer, fmi2SetInteger, values: &[i32], as_ptr);

    pub fn set_boolean(&mut self, vrs: &[fmi2ValueReference], values: &[bool]) -> Result<Status> {
        same_len(vrs.len(), values.len(), "fmi2SetBoolean")?;
        let raw: Vec<fmi2Boolean> = values.iter().map(|&b| to_fmi_bool(b)).collect();
        self.call("fmi2SetBoolean", |f, c| unsafe {
            // SAFETY: both buffers hold vrs.len() elements.
            (f.fmi2SetBoolean)(c, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        })
    }

    pub fn set_string(&mut self, vrs: &[fmi2ValueReference], values: &[&str]) -> Result<Status> {
        same_len(vrs.len(), values.len(), "fmi2SetString")?;
        let owned = c_strings(values, "string value")?;
        let ptrs = pointers(&owned);
        self.call("fmi2SetString", |f, c| unsafe {
            // SAFETY: both buffers hold vrs.len() elements; the strings outlive the call.
            (f.fmi2SetString)(c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
        })
    }

    // ---- by name (shared with FMI 3.0: crate::cosim::CoSimInstance) -------------

    /// The value reference of the variable called `name`.
    pub fn value_reference(&self, name: &str) -> Result<fmi2ValueReference> {
        CoSimInstance::value_reference(self, name)
    }

    pub fn get_real_by_name(&mut self, name: &str) -> Result<f64> {
        CoSimInstance::get_real_by_name(self, name)
    }

    pub fn get_integer_by_name(&mut self, name: &str) -> Result<i32> {
        CoSimInstance::get_integer_by_name(self, name)
    }

    pub fn get_boolean_by_name(&mut self, name: &str) -> Result<bool> {
        CoSimInstance::get_boolean_by_name(self, name)
    }

    pub fn get_string_by_name(&mut self, name: &str) -> Result<String> {
        CoSimInstance::get_string_by_name(self, name)
    }

    pub fn set_real_by_name(&mut self, name: &str, value: f64) -> Result<Status> {
        CoSimInstance::set_real_by_name(self, name, value)
    }

    pub fn set_integer_by_name(&mut self, name: &str, value: i32) -> Result<Status> {
        CoSimInstance::set_integer_by_name(self, name, value)
    }

    pub fn set_boolean_by_name(&mut self, name: &str, value: bool) -> Result<Status> {
        CoSimInstance::set_boolean_by_name(self, name, value)
    }

    pub fn set_string_by_name(&mut self, name: &str, value: &str) -> Result<Status> {
        CoSimInstance::set_string_by_name(self, name, value)
    }

    /// Set a variable from a [`Value`] of its type (an Integer may set a Real).
    pub fn set_value_by_name(&mut self, name: &str, value: &Value) -> Result<Status> {
        CoSimInstance::set_value_by_name(self, name, value)
    }

    /// Read a variable as a [`Value`] of its declared type.
    pub fn get_value_by_name(&mut self, name: &str) -> Result<Value> {
        CoSimInstance::get_value_by_name(self, name)
    }

    // ---- FMU state -------------------------------------------------------------

    fmu_state_methods!(
        fmi2GetFMUstate,
        fmi2SetFMUstate,
        fmi2FreeFMUstate,
        fmi2SerializedFMUstateSize,
        fmi2SerializeFMUstate,
        fmi2DeSerializeFMUstate
    );

    // ---- derivatives -------------------------------------------------------

    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[fmi2ValueReference],
        knowns: &[fmi2ValueReference],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<Status> {
        same_len(
            knowns.len(),
            dv_known.len(),
            "fmi2GetDirectionalDerivative (knowns)",
        )?;
        same_len(
            unknowns.len(),
            dv_unknown.len(),
            "fmi2GetDirectionalDerivative (unknowns)",
        )?;
        self.call("fmi2GetDirectionalDerivative", |f, c| unsafe {
            // SAFETY: each buffer matches the length passed with it.
            (f.fmi2GetDirectionalDerivative)(
                c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                dv_known.as_ptr(),
                dv_unknown.as_mut_ptr(),
            )
        })
    }

    typed!(
        set_real_input_derivatives,
        fmi2SetRealInputDerivatives,
        orders,
        values: &[f64],
        as_ptr
    );
    typed!(
        get_real_output_derivatives,
        fmi2GetRealOutputDerivatives,
        orders,
        values: &mut [f64],
        as_mut_ptr
    );

    // ---- status queries ----------------------------------------------------

    /// One fmi2Get*Status query: the value it writes to its out-argument.
    fn query<T>(
        &mut self,
        function: &'static str,
        mut value: T,
        f: impl FnOnce(&Fmi2Functions, fmi2Component, &mut T) -> fmi2Status,
    ) -> Result<T> {
        // SAFETY (all queries below): a live component and a valid out-pointer.
        self.call(function, |fs, c| f(fs, c, &mut value))?;
        Ok(value)
    }

    pub fn get_status(&mut self, kind: fmi2StatusKind) -> Result<fmi2Status> {
        self.query("fmi2GetStatus", fmi2OK, |f, c, v| unsafe {
            (f.fmi2GetStatus)(c, kind, v)
        })
    }

    pub fn get_real_status(&mut self, kind: fmi2StatusKind) -> Result<f64> {
        self.query("fmi2GetRealStatus", 0.0, |f, c, v| unsafe {
            (f.fmi2GetRealStatus)(c, kind, v)
        })
    }

    pub fn get_integer_status(&mut self, kind: fmi2StatusKind) -> Result<i32> {
        self.query("fmi2GetIntegerStatus", 0, |f, c, v| unsafe {
            (f.fmi2GetIntegerStatus)(c, kind, v)
        })
    }

    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind) -> Result<bool> {
        let v = self.query("fmi2GetBooleanStatus", fmi2False, |f, c, v| unsafe {
            (f.fmi2GetBooleanStatus)(c, kind, v)
        })?;
        Ok(v != fmi2False)
    }

    pub fn get_string_status(&mut self, kind: fmi2StatusKind) -> Result<String> {
        let v = self.query("fmi2GetStringStatus", ptr::null(), |f, c, v| unsafe {
            (f.fmi2GetStringStatus)(c, kind, v)
        })?;
        Ok(lossy(v))
    }
}

/// Raw calls for hostile-caller tests (feature `hostile`, which the test suites enable;
/// not part of the importer's normal API).
///
/// These return the bare status and pass values unchecked (invalid value references,
/// out-of-range booleans, NULL strings, any call order). nvr is always vrs.len(); a value
/// buffer shorter than that is refused with fmi2Error without calling the FMU, since the
/// FMU would write out of bounds. For anything wilder use `functions()` and `component()`
/// directly.
/// A raw typed get or set: the values buffer must hold vrs.len() elements (else fmi2Error
/// without calling the FMU).
#[cfg(feature = "hostile")]
macro_rules! raw_typed {
    ($name:ident, $function:ident, $values:ident: $t:ty, $ptr:ident) => {
        pub fn $name(&mut self, vrs: &[fmi2ValueReference], $values: $t) -> fmi2Status {
            if $values.len() < vrs.len() {
                return fmi2Error;
            }
            // SAFETY: the buffer holds at least vrs.len() elements.
            unsafe {
                (self.fmu.functions.$function)(
                    self.component,
                    vrs.as_ptr(),
                    vrs.len(),
                    $values.$ptr(),
                )
            }
        }
    };
}

#[cfg(feature = "hostile")]
impl Instance {
    raw_typed!(raw_get_real, fmi2GetReal, out: &mut [f64], as_mut_ptr);
    raw_typed!(raw_set_real, fmi2SetReal, values: &[f64], as_ptr);
    raw_typed!(raw_get_integer, fmi2GetInteger, out: &mut [i32], as_mut_ptr);
    raw_typed!(raw_set_integer, fmi2SetInteger, values: &[i32], as_ptr);
    raw_typed!(raw_get_boolean, fmi2GetBoolean, out: &mut [fmi2Boolean], as_mut_ptr);
    // Any fmi2Boolean value (e.g. 2 or -1) is passed through unchanged.
    raw_typed!(raw_set_boolean, fmi2SetBoolean, values: &[fmi2Boolean], as_ptr);

    /// `None` passes a NULL string.
    pub fn raw_set_string(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &[Option<&std::ffi::CStr>],
    ) -> fmi2Status {
        if values.len() < vrs.len() {
            return fmi2Error;
        }
        let ptrs: Vec<fmi2String> = values
            .iter()
            .map(|v| v.map_or(ptr::null(), |s| s.as_ptr()))
            .collect();
        // SAFETY: `ptrs` holds at least vrs.len() elements, each NULL or a C string.
        unsafe {
            (self.fmu.functions.fmi2SetString)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                ptrs.as_ptr(),
            )
        }
    }

    /// Returns the status and copies of the strings (None for NULL pointers).
    pub fn raw_get_string(
        &mut self,
        vrs: &[fmi2ValueReference],
    ) -> (fmi2Status, Vec<Option<String>>) {
        let mut raw: Vec<fmi2String> = vec![ptr::null(); vrs.len()];
        // SAFETY: `raw` holds vrs.len() elements.
        let st = unsafe {
            (self.fmu.functions.fmi2GetString)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                raw.as_mut_ptr(),
            )
        };
        let strings = raw
            .iter()
            .map(|&p| (!p.is_null()).then(|| lossy(p)))
            .collect();
        (st, strings)
    }

    /// `no_set_prior` is passed as is (any fmi2Boolean).
    pub fn raw_do_step(&mut self, t: f64, h: f64, no_set_prior: fmi2Boolean) -> fmi2Status {
        // SAFETY: plain values.
        unsafe { (self.fmu.functions.fmi2DoStep)(self.component, t, h, no_set_prior) }
    }

    pub fn raw_setup_experiment(
        &mut self,
        tolerance_defined: fmi2Boolean,
        tolerance: f64,
        start_time: f64,
        stop_time_defined: fmi2Boolean,
        stop_time: f64,
    ) -> fmi2Status {
        // SAFETY: plain values.
        unsafe {
            (self.fmu.functions.fmi2SetupExperiment)(
                self.component,
                tolerance_defined,
                tolerance,
                start_time,
                stop_time_defined,
                stop_time,
            )
        }
    }
}
