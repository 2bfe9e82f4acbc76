//! The exported FMI 3.0 functions: every function of fmi3Functions.h. The Co-Simulation
//! ones check their arguments and the state and call the instance core shared with FMI
//! 2.0; those of Model Exchange, Scheduled Execution, Event Mode, clocks, configuration
//! and derivatives return fmi3Error with the reason (the model description declares none
//! of them). Written out one by one so that cbindgen declares each in the header that
//! tests/header.rs compiles against the official fmi3Functions.h.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::ptr;

use super::state_machine::{self as state, State};
use super::types::*;
use crate::fmu::model_description::TIME_VALUE_REFERENCE;
use crate::instance::{array, c_str, calls, checked, Instance, Logger, Status};

const NO_EVENT_MODE: &str = "hasEventMode is false: the FMU has no Event Mode \
    (fmi3ExitInitializationMode enters Step Mode)";
const NO_CLOCKS: &str = "the FMU has no clocks";
const ME_ONLY: &str = "a Model Exchange function: this FMU is Co-Simulation only";
const NO_STRUCTURAL: &str =
    "the FMU has no structural parameters, so there is no Configuration Mode";

fn refuse(c: fmi3Instance, function: &str, why: &str) -> fmi3Status {
    // SAFETY: `c` is what the master passed to an fmi3 function: NULL or a pointer it got
    // from fmi3InstantiateCoSimulation ([`guard`]'s contract; it reads the instance's
    // magic through any other non-NULL pointer, which the FMI standard does not allow).
    unsafe { calls::unsupported(c, function, state::ANY_BUT_FATAL, why).code() }
}

// ---------------------------------------------------------------- inquire, log, create

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    let f = "fmi3SetDebugLogging";
    calls::set_debug_logging(
        instance,
        f,
        state::ANY_BUT_FATAL,
        loggingOn,
        nCategories,
        categories,
    )
    .code()
}

/// Logs through the master's callback before an instance exists.
fn early_log(logger: &Logger, name: &CStr, status: Status, text: &str) {
    logger.send(name, status, crate::instance::status_category(status), text);
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    refuse_instantiation(
        "fmi3InstantiateModelExchange",
        instanceName,
        instanceEnvironment,
        logMessage,
        "this FMU provides Co-Simulation only (no <ModelExchange> in its model description)",
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    refuse_instantiation(
        "fmi3InstantiateScheduledExecution",
        instanceName,
        instanceEnvironment,
        logMessage,
        "this FMU provides Co-Simulation only (no <ScheduledExecution> in its model description)",
    )
}

unsafe fn refuse_instantiation(
    function: &str,
    name: fmi3String,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    why: &str,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let name = c_str(name).unwrap_or(c"?");
        let logger = Logger::Fmi3 {
            environment,
            log_message,
        };
        early_log(&logger, name, Status::Error, &format!("{function}: {why}"));
    }));
    ptr::null_mut()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // No user interface; steps never return early, so allowing it changes nothing; the
    // intermediate-update callback is never called (providesIntermediateUpdate = false).
    let _ = (visible, earlyReturnAllowed, intermediateUpdate);
    let _ = requiredIntermediateVariables;
    let logger = Logger::Fmi3 {
        environment: instanceEnvironment,
        log_message: logMessage,
    };
    catch_unwind(AssertUnwindSafe(|| {
        instantiate(
            instanceName,
            instantiationToken,
            resourcePath,
            loggingOn,
            eventModeUsed,
            nRequiredIntermediateVariables,
            logger,
        )
    }))
    .unwrap_or(ptr::null_mut())
}

unsafe fn instantiate(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: bool,
    event_mode_used: bool,
    n_intermediate: usize,
    logger: Logger,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    let name = match c_str(instance_name) {
        Some(s) if !s.to_bytes().is_empty() => s.to_owned(),
        _ => {
            let text = format!("{F}: instanceName must be a non-empty string");
            early_log(&logger, c"?", Status::Error, &text);
            return ptr::null_mut();
        }
    };
    let fail = |text: String| {
        early_log(&logger, &name, Status::Error, &format!("{F}: {text}"));
        ptr::null_mut()
    };
    if event_mode_used {
        return fail(format!(
            "eventModeUsed = true is not supported: {NO_EVENT_MODE}"
        ));
    }
    if n_intermediate > 0 {
        return fail(format!(
            "{n_intermediate} required intermediate variables: providesIntermediateUpdate is false"
        ));
    }
    let Some(token) = c_str(token).and_then(|g| g.to_str().ok()) else {
        return fail("instantiationToken is NULL or not UTF-8".into());
    };
    let resource_dir = match c_str(resource_path).map(|s| s.to_str()) {
        None | Some(Ok("")) => None,
        Some(Ok(path)) => Some(PathBuf::from(path)),
        Some(Err(_)) => {
            let text = format!("{F}: resourcePath is not UTF-8; continuing without resources");
            early_log(&logger, &name, Status::Warning, &text);
            None
        }
    };
    crate::instance::instantiate(
        F,
        name,
        logger,
        logging_on,
        ("instantiationToken", token, |e| (e.token)()),
        resource_dir,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    crate::instance::free(instance)
}

// ---------------------------------------------------------------- life cycle

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    checked(instance, F, state::ENTER_INIT, |inst| {
        let tolerance = toleranceDefined.then_some(tolerance);
        let stop = stopTimeDefined.then_some(stopTime);
        let status = inst.setup_experiment(F, tolerance, startTime, stop);
        if status == Status::Ok {
            inst.state = State::InitializationMode;
        }
        status
    })
    .code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3ExitInitializationMode";
    checked(instance, F, state::EXIT_INIT, |inst| {
        inst.exit_initialization(F)
    })
    .code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    refuse(instance, "fmi3EnterEventMode", NO_EVENT_MODE)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    checked(instance, "fmi3Terminate", state::TERMINATE, |inst| {
        inst.state = State::Terminated;
        inst.log_event("fmi3Terminate: terminated");
        Status::Ok
    })
    .code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    checked(instance, "fmi3Reset", state::ANY_BUT_FATAL, |inst| {
        inst.reset();
        Status::Ok
    })
    .code()
}

// ---------------------------------------------------------------- get / set

/// `nValues` must be the number of scalar values: every variable is a scalar.
fn count_mismatch(inst: &Instance, function: &str, nvr: usize, n_values: usize) -> Option<Status> {
    (nvr != n_values).then(|| {
        inst.error(
            function,
            &format!("nValues = {n_values}, but the {nvr} value references are scalars (nValues must be {nvr})"),
        )
    })
}

/// A getter or setter of a type no variable of this FMU has: OK for no value reference,
/// else Error naming the first one's actual type.
unsafe fn no_such_type(
    instance: fmi3Instance,
    function: &str,
    allowed: &[State],
    vr: *const fmi3ValueReference,
    nvr: usize,
    wanted: &str,
) -> fmi3Status {
    checked(instance, function, allowed, |inst| {
        let Some(vrs) = array(vr, nvr) else {
            return inst.error(function, "valueReferences is NULL but nValueReferences > 0");
        };
        match vrs.first() {
            None => Status::Ok,
            Some(&r) => {
                let what = match inst.slave.variable(r) {
                    Some((name, ty)) => {
                        format!("value reference {r} ('{name}') is a {ty} variable, not {wanted}")
                    }
                    None if r == TIME_VALUE_REFERENCE => {
                        format!("value reference {r} ('time') is a Float64 variable, not {wanted}")
                    }
                    None => format!("unknown value reference {r}"),
                };
                inst.error(
                    function,
                    &format!("{what} (this FMU has no {wanted} variables)"),
                )
            }
        }
    })
    .code()
}

fn get_float64(inst: &Instance, vr: u32) -> Result<f64, String> {
    if vr == TIME_VALUE_REFERENCE {
        return Ok(inst.slave.time());
    }
    inst.slave.get_real(vr).map_err(|e| e.0)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetFloat64";
    let (vr, n) = (valueReferences, nValueReferences);
    with_count(instance, F, state::GET, n, nValues, || {
        calls::get_values(instance, F, state::GET, vr, n, values, get_float64)
    })
}

/// Runs `call` if `nValues` matches, else fails with the reason (in the state check's
/// order: a call in a wrong state is refused for that first).
unsafe fn with_count(
    instance: fmi3Instance,
    function: &str,
    allowed: &[State],
    nvr: usize,
    n_values: usize,
    call: impl FnOnce() -> Status,
) -> fmi3Status {
    if nvr == n_values {
        return call().code();
    }
    checked(instance, function, allowed, |inst| {
        count_mismatch(inst, function, nvr, n_values).unwrap_or(Status::Ok)
    })
    .code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetInt32";
    let (vr, n) = (valueReferences, nValueReferences);
    with_count(instance, F, state::GET, n, nValues, || {
        calls::get_values(instance, F, state::GET, vr, n, values, |i, r| {
            i.slave.get_integer(r).map_err(|e| e.0)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetBoolean";
    let (vr, n) = (valueReferences, nValueReferences);
    with_count(instance, F, state::GET, n, nValues, || {
        calls::get_values(instance, F, state::GET, vr, n, values, |i, r| {
            i.slave.get_boolean(r).map_err(|e| e.0)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3String,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetString";
    let (vr, n) = (valueReferences, nValueReferences);
    with_count(instance, F, state::GET, n, nValues, || {
        calls::get_strings(instance, F, state::GET, vr, n, values)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetFloat64";
    let (vr, n) = (valueReferences, nValueReferences);
    with_count(instance, F, state::SET, n, nValues, || {
        calls::set_values(instance, F, state::SET, vr, n, values, |s, r, v, ctx| {
            if r.contains(&TIME_VALUE_REFERENCE) {
                return Err(format!(
                    "'time' (value reference {TIME_VALUE_REFERENCE}) is the independent variable and cannot be set"
                ));
            }
            s.set_reals(r, v, ctx).map_err(|e| e.0)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetInt32";
    let (vr, n) = (valueReferences, nValueReferences);
    with_count(instance, F, state::SET, n, nValues, || {
        calls::set_values(instance, F, state::SET, vr, n, values, |s, r, v, ctx| {
            s.set_integers(r, v, ctx).map_err(|e| e.0)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetBoolean";
    let (vr, n) = (valueReferences, nValueReferences);
    // Read as bytes: a C master's bool that is neither 0 nor 1 must not become an invalid
    // Rust bool.
    let bytes = values as *const u8;
    with_count(instance, F, state::SET, n, nValues, || {
        calls::set_values(instance, F, state::SET, vr, n, bytes, |s, r, v, ctx| {
            let bools: Vec<bool> = v.iter().map(|&b| b != 0).collect();
            s.set_booleans(r, &bools, ctx).map_err(|e| e.0)
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3String,
    nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetString";
    let (vr, n) = (valueReferences, nValueReferences);
    with_count(instance, F, state::SET, n, nValues, || {
        calls::set_values(instance, F, state::SET, vr, n, values, |s, r, v, ctx| {
            s.set_strings(r, &calls::strs(v)?, ctx).map_err(|e| e.0)
        })
    })
}

// The types no variable of this FMU has: each a call of `no_such_type`.

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Float32,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3GetFloat32", state::GET, vr, n, "Float32")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Int8,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3GetInt8", state::GET, vr, n, "Int8")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3GetUInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3UInt8,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3GetUInt8", state::GET, vr, n, "UInt8")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Int16,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3GetInt16", state::GET, vr, n, "Int16")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3GetUInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3UInt16,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3GetUInt16", state::GET, vr, n, "UInt16")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3GetUInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3UInt32,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3GetUInt32", state::GET, vr, n, "UInt32")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Int64,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3GetInt64", state::GET, vr, n, "Int64")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3GetUInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3UInt64,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3GetUInt64", state::GET, vr, n, "UInt64")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    _values: *mut fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3GetBinary", state::GET, vr, n, "Binary")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3GetClock", state::GET, vr, n, "Clock")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Float32,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3SetFloat32", state::SET, vr, n, "Float32")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Int8,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3SetInt8", state::SET, vr, n, "Int8")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3SetUInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3UInt8,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3SetUInt8", state::SET, vr, n, "UInt8")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Int16,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3SetInt16", state::SET, vr, n, "Int16")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3SetUInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3UInt16,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3SetUInt16", state::SET, vr, n, "UInt16")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3SetUInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3UInt32,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3SetUInt32", state::SET, vr, n, "UInt32")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Int64,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3SetInt64", state::SET, vr, n, "Int64")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3SetUInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3UInt64,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3SetUInt64", state::SET, vr, n, "UInt64")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    _values: *const fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3SetBinary", state::SET, vr, n, "Binary")
}
#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    let (vr, n) = (valueReferences, nValueReferences);
    no_such_type(instance, "fmi3SetClock", state::SET, vr, n, "Clock")
}

// ---------------------------------------------------------------- dependencies, derivatives

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    _valueReference: fmi3ValueReference,
    _nDependencies: *mut usize,
) -> fmi3Status {
    let why = "providesPerElementDependencies is false (the model description's ModelStructure lists them)";
    refuse(instance, "fmi3GetNumberOfVariableDependencies", why)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    _dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut usize,
    _dependencyKinds: *mut fmi3DependencyKind,
    _nDependencies: usize,
) -> fmi3Status {
    let why = "providesPerElementDependencies is false (the model description's ModelStructure lists them)";
    refuse(instance, "fmi3GetVariableDependencies", why)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    let why = "providesDirectionalDerivatives is false";
    refuse(instance, "fmi3GetDirectionalDerivative", why)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    refuse(
        instance,
        "fmi3GetAdjointDerivative",
        "providesAdjointDerivatives is false",
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _nValues: usize,
) -> fmi3Status {
    refuse(
        instance,
        "fmi3GetOutputDerivatives",
        "maxOutputDerivativeOrder is 0",
    )
}

// ---------------------------------------------------------------- configuration, clocks, events

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    refuse(instance, "fmi3EnterConfigurationMode", NO_STRUCTURAL)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    refuse(instance, "fmi3ExitConfigurationMode", NO_STRUCTURAL)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _intervals: *mut fmi3Float64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    refuse(instance, "fmi3GetIntervalDecimal", NO_CLOCKS)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    refuse(instance, "fmi3GetIntervalFraction", NO_CLOCKS)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _shifts: *mut fmi3Float64,
) -> fmi3Status {
    refuse(instance, "fmi3GetShiftDecimal", NO_CLOCKS)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    refuse(instance, "fmi3GetShiftFraction", NO_CLOCKS)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _intervals: *const fmi3Float64,
) -> fmi3Status {
    refuse(instance, "fmi3SetIntervalDecimal", NO_CLOCKS)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    refuse(instance, "fmi3SetIntervalFraction", NO_CLOCKS)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _shifts: *const fmi3Float64,
) -> fmi3Status {
    refuse(instance, "fmi3SetShiftDecimal", NO_CLOCKS)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    refuse(instance, "fmi3SetShiftFraction", NO_CLOCKS)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    refuse(instance, "fmi3EvaluateDiscreteStates", NO_EVENT_MODE)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    _discreteStatesNeedUpdate: *mut fmi3Boolean,
    _terminateSimulation: *mut fmi3Boolean,
    _nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    _valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    _nextEventTimeDefined: *mut fmi3Boolean,
    _nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    refuse(instance, "fmi3UpdateDiscreteStates", NO_EVENT_MODE)
}

// ---------------------------------------------------------------- Model Exchange (refused)

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    refuse(instance, "fmi3EnterContinuousTimeMode", ME_ONLY)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    _enterEventMode: *mut fmi3Boolean,
    _terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    refuse(instance, "fmi3CompletedIntegratorStep", ME_ONLY)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, _time: fmi3Float64) -> fmi3Status {
    refuse(instance, "fmi3SetTime", ME_ONLY)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    _continuousStates: *const fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    refuse(instance, "fmi3SetContinuousStates", ME_ONLY)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    _derivatives: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    refuse(instance, "fmi3GetContinuousStateDerivatives", ME_ONLY)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    _eventIndicators: *mut fmi3Float64,
    _nEventIndicators: usize,
) -> fmi3Status {
    refuse(instance, "fmi3GetEventIndicators", ME_ONLY)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    _continuousStates: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    refuse(instance, "fmi3GetContinuousStates", ME_ONLY)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    _nominals: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    refuse(instance, "fmi3GetNominalsOfContinuousStates", ME_ONLY)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    _nEventIndicators: *mut usize,
) -> fmi3Status {
    refuse(instance, "fmi3GetNumberOfEventIndicators", ME_ONLY)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    _nContinuousStates: *mut usize,
) -> fmi3Status {
    refuse(instance, "fmi3GetNumberOfContinuousStates", ME_ONLY)
}

// ---------------------------------------------------------------- FMU state

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    calls::get_fmu_state(instance, "fmi3GetFMUState", state::ANY_BUT_FATAL, FMUState).code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    calls::set_fmu_state(instance, "fmi3SetFMUState", state::ANY_BUT_FATAL, FMUState).code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    calls::free_fmu_state(instance, "fmi3FreeFMUState", state::ANY_BUT_FATAL, FMUState).code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    let f = "fmi3SerializedFMUStateSize";
    calls::serialized_size(instance, f, state::ANY_BUT_FATAL, FMUState, size).code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    let f = "fmi3SerializeFMUState";
    calls::serialize(
        instance,
        f,
        state::ANY_BUT_FATAL,
        FMUState,
        serializedState,
        size,
    )
    .code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    let f = "fmi3DeserializeFMUState";
    calls::deserialize(
        instance,
        f,
        state::ANY_BUT_FATAL,
        serializedState,
        size,
        FMUState,
    )
    .code()
}

// ---------------------------------------------------------------- Co-Simulation

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    refuse(instance, "fmi3EnterStepMode", NO_EVENT_MODE)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    let _ = noSetFMUStatePriorToCurrentPoint; // no history is kept either way
    checked(instance, F, state::DO_STEP, |inst| {
        if eventHandlingNeeded.is_null()
            || terminateSimulation.is_null()
            || earlyReturn.is_null()
            || lastSuccessfulTime.is_null()
        {
            return inst.error(
                F,
                "eventHandlingNeeded, terminateSimulation, earlyReturn and lastSuccessfulTime must not be NULL",
            );
        }
        let status = inst.do_step(F, currentCommunicationPoint, communicationStepSize);
        *eventHandlingNeeded = false;
        *earlyReturn = false;
        *terminateSimulation = inst.terminate_requested();
        *lastSuccessfulTime = inst.slave.time();
        status
    })
    .code()
}

// ---------------------------------------------------------------- Scheduled Execution (refused)

#[no_mangle]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    _clockReference: fmi3ValueReference,
    _activationTime: fmi3Float64,
) -> fmi3Status {
    let why = "a Scheduled Execution function: this FMU is Co-Simulation only";
    refuse(instance, "fmi3ActivateModelPartition", why)
}
