//! The exported FMI 2.0 functions (common + Co-Simulation). Each one checks its
//! arguments and the state, then calls into [`Instance`]; `guard` catches panics so that
//! none crosses the C boundary, and escalates fmi2Error/fmi2Fatal into the state.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use super::instance::{c_str, Instance, MAGIC};
use super::state_machine::{self as state, State};
use super::types::*;
use super::uri::file_uri_to_path;
use crate::fmu;
use crate::fmu::slave::Slave;
use crate::fmu::variables::SetContext;

fn panic_text(payload: Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// Runs `f` on the instance behind `c`, with panics caught and status escalation.
unsafe fn guard(
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Instance) -> fmi2Status,
) -> fmi2Status {
    let p = c as *mut Instance;
    if p.is_null() || (*p).magic != MAGIC {
        // No instance, so no logger to report through.
        return fmi2Error;
    }
    match catch_unwind(AssertUnwindSafe(|| f(&mut *p))) {
        Ok(status) => (*p).escalate(status),
        Err(payload) => {
            let inst = &mut *p;
            inst.error(
                function,
                &format!("internal error: {}", panic_text(payload)),
            );
            inst.escalate(fmi2Error)
        }
    }
}

/// `guard` with the state check first.
unsafe fn checked(
    c: fmi2Component,
    function: &str,
    allowed: &[State],
    f: impl FnOnce(&mut Instance) -> fmi2Status,
) -> fmi2Status {
    guard(c, function, |inst| match inst.require(function, allowed) {
        Ok(()) => f(inst),
        Err(status) => status,
    })
}

/// Borrows a C array of `n` elements; NULL is only legal when n = 0.
unsafe fn array<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(p, n))
    }
}

unsafe fn array_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(p, n))
    }
}

// ---------------------------------------------------------------- common functions

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    checked(c, F, state::ANY_BUT_FATAL, |inst| {
        let Some(list) = array(categories, nCategories) else {
            return inst.error(F, "categories is NULL but nCategories > 0");
        };
        let mut names = Vec::with_capacity(list.len());
        for &p in list {
            match c_str(p).map(|s| s.to_str()) {
                Some(Ok(s)) => names.push(s),
                _ => return inst.error(F, "a category is NULL or not UTF-8"),
            }
        }
        inst.set_debug_logging(loggingOn != fmi2False, &names)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let _ = visible; // no user interface
    let result = catch_unwind(AssertUnwindSafe(|| {
        instantiate(
            instanceName,
            fmuType,
            fmuGUID,
            fmuResourceLocation,
            functions,
            loggingOn,
        )
    }));
    match result {
        Ok(c) => c,
        Err(_) => ptr::null_mut(),
    }
}

/// Logs through `functions` before an instance exists.
unsafe fn early_log(
    functions: &fmi2CallbackFunctions,
    name: &CString,
    status: fmi2Status,
    text: &str,
) {
    if let Some(logger) = functions.logger {
        let text = CString::new(text.replace('\0', "\\0")).unwrap_or_default();
        let category = if status == fmi2Error {
            c"logStatusError"
        } else {
            c"logStatusWarning"
        };
        logger(
            functions.componentEnvironment,
            name.as_ptr(),
            status,
            category.as_ptr(),
            c"%s".as_ptr(),
            text.as_ptr(),
        );
    }
}

unsafe fn instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    const F: &str = "fmi2Instantiate";
    if functions.is_null() {
        return ptr::null_mut();
    }
    let functions = *functions;
    let name = match c_str(instance_name) {
        Some(s) if !s.to_bytes().is_empty() => s.to_owned(),
        _ => {
            early_log(
                &functions,
                &CString::from(c"?"),
                fmi2Error,
                &format!("{F}: instanceName must be a non-empty string"),
            );
            return ptr::null_mut();
        }
    };
    let fail = |text: String| {
        early_log(&functions, &name, fmi2Error, &format!("{F}: {text}"));
        ptr::null_mut()
    };
    if fmu_type != fmi2CoSimulation {
        return fail(format!("fmuType {fmu_type} is not supported: this FMU is Co-Simulation only (fmi2CoSimulation = 1)"));
    }
    let Some(guid) = c_str(guid).and_then(|g| g.to_str().ok()) else {
        return fail("fmuGUID is NULL or not UTF-8".into());
    };
    let registry = fmu::registry();
    let Some(entry) = registry.iter().find(|e| (e.guid)() == guid) else {
        let known: Vec<String> = registry
            .iter()
            .map(|e| format!("{} {}", e.model_identifier, (e.guid)()))
            .collect();
        return fail(format!(
            "fmuGUID '{guid}' matches no model of this binary ({})",
            known.join("; ")
        ));
    };
    let resource_dir = match c_str(resource_location).map(|s| s.to_str()) {
        None => None,
        Some(Ok("")) => None,
        Some(Ok(uri)) => match file_uri_to_path(uri) {
            Ok(p) => Some(p),
            Err(e) => {
                // The models read no resources, so a bad location is reported, not fatal.
                early_log(
                    &functions,
                    &name,
                    fmi2Warning,
                    &format!("{F}: {e}; continuing without resources"),
                );
                None
            }
        },
        Some(Err(_)) => {
            early_log(
                &functions,
                &name,
                fmi2Warning,
                &format!("{F}: fmuResourceLocation is not UTF-8; continuing without resources"),
            );
            None
        }
    };
    let slave = match (entry.create)(resource_dir.as_deref()) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let inst = Box::new(Instance::new(
        name,
        functions,
        logging_on != fmi2False,
        slave,
        resource_dir,
    ));
    inst.log(
        fmi2OK,
        "logEvents",
        &format!("{F}: {} instantiated", entry.model_identifier),
    );
    Box::into_raw(inst) as fmi2Component
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let p = c as *mut Instance;
    if p.is_null() || (*p).magic != MAGIC {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        (*p).magic = 0; // a stale pointer is then refused instead of used
        drop(Box::from_raw(p));
    }));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    checked(c, "fmi2SetupExperiment", state::SETUP, |inst| {
        inst.setup_experiment(
            (toleranceDefined != fmi2False).then_some(tolerance),
            startTime,
            (stopTimeDefined != fmi2False).then_some(stopTime),
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    checked(c, "fmi2EnterInitializationMode", state::SETUP, |inst| {
        inst.state = State::InitializationMode;
        fmi2OK
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    checked(c, "fmi2ExitInitializationMode", state::EXIT_INIT, |inst| {
        inst.exit_initialization()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    checked(c, "fmi2Terminate", state::TERMINATE, |inst| {
        inst.state = State::Terminated;
        inst.log(fmi2OK, "logEvents", "fmi2Terminate: terminated");
        fmi2OK
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    checked(c, "fmi2Reset", state::ANY_BUT_FATAL, |inst| {
        inst.reset();
        fmi2OK
    })
}

// ---------------------------------------------------------------- get / set

/// Shared body of the four getters.
unsafe fn get_values<T: Copy>(
    c: fmi2Component,
    function: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    get: impl Fn(&Instance, u32) -> Result<T, String>,
) -> fmi2Status {
    checked(c, function, state::GET, |inst| {
        let (Some(vrs), Some(out)) = (array(vr, nvr), array_mut(value, nvr)) else {
            return inst.error(function, "vr or value is NULL but nvr > 0");
        };
        for (k, &r) in vrs.iter().enumerate() {
            match get(inst, r) {
                Ok(v) => out[k] = v,
                Err(e) => return inst.error(function, &e),
            }
        }
        fmi2OK
    })
}

// The typed fmi2Get<Type> / fmi2Set<Type>: each a one-line call of get_values /
// set_values, written out (not by a macro) so that cbindgen puts them in the header that
// tests/header.rs checks against the official one.

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    get_values(c, "fmi2GetReal", vr, nvr, value, |i, r| {
        i.slave.get_real(r).map_err(|e| e.0)
    })
}
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_values(c, "fmi2GetInteger", vr, nvr, value, |i, r| {
        i.slave.get_integer(r).map_err(|e| e.0)
    })
}
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get_values(c, "fmi2GetBoolean", vr, nvr, value, |i, r| {
        let b = i.slave.get_boolean(r).map_err(|e| e.0)?;
        Ok(if b { fmi2True } else { fmi2False })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetString";
    checked(c, F, state::GET, |inst| {
        let (Some(vrs), Some(out)) = (array(vr, nvr), array_mut(value, nvr)) else {
            return inst.error(F, "vr or value is NULL but nvr > 0");
        };
        let mut strings = Vec::with_capacity(nvr);
        for &r in vrs {
            match inst.slave.get_string(r) {
                Ok(s) => strings.push(s),
                Err(e) => return inst.error(F, &e.0),
            }
        }
        for (o, p) in out.iter_mut().zip(inst.hand_out_strings(strings)) {
            *o = p;
        }
        fmi2OK
    })
}

/// The body of every fmi2Set*: `set` converts the C values and hands them to the slave,
/// all or none; an error names the cause and that nothing was set.
unsafe fn set_values<T>(
    c: fmi2Component,
    function: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    set: impl FnOnce(&mut dyn Slave, &[u32], &[T], SetContext) -> Result<(), String>,
) -> fmi2Status {
    checked(c, function, state::SET, |inst| {
        let (Some(vrs), Some(vals)) = (array(vr, nvr), array(value, nvr)) else {
            return inst.error(function, "vr or value is NULL but nvr > 0");
        };
        let ctx = inst.set_context();
        match set(inst.slave.as_mut(), vrs, vals, ctx) {
            Ok(()) => fmi2OK,
            Err(e) => inst.error(function, &format!("{e}; nothing was set")),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set_values(c, "fmi2SetReal", vr, nvr, value, |s, vrs, vals, ctx| {
        s.set_reals(vrs, vals, ctx).map_err(|e| e.0)
    })
}
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set_values(c, "fmi2SetInteger", vr, nvr, value, |s, vrs, vals, ctx| {
        s.set_integers(vrs, vals, ctx).map_err(|e| e.0)
    })
}
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    set_values(c, "fmi2SetBoolean", vr, nvr, value, |s, vrs, vals, ctx| {
        let bools: Vec<bool> = vals.iter().map(|&b| b != fmi2False).collect();
        s.set_booleans(vrs, &bools, ctx).map_err(|e| e.0)
    })
}
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    set_values(c, "fmi2SetString", vr, nvr, value, |s, vrs, vals, ctx| {
        let strings: Option<Vec<&str>> = vals
            .iter()
            .map(|&p| c_str(p).and_then(|s| s.to_str().ok()))
            .collect();
        let strings = strings.ok_or("a value is NULL or not UTF-8")?;
        s.set_strings(vrs, &strings, ctx).map_err(|e| e.0)
    })
}

// ---------------------------------------------------------------- capabilities declared false

unsafe fn unsupported(
    c: fmi2Component,
    function: &str,
    allowed: &[State],
    why: &str,
) -> fmi2Status {
    checked(c, function, allowed, |inst| {
        inst.error(function, &format!("not supported: {why}"))
    })
}

// ---------------------------------------------------------------- FMU state

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    checked(c, F, state::ANY_BUT_FATAL, |inst| {
        if FMUstate.is_null() {
            return inst.error(F, "FMUstate (the fmi2FMUstate* argument) is NULL");
        }
        match inst.get_fmu_state(*FMUstate) {
            Ok(p) => {
                *FMUstate = p;
                inst.log(fmi2OK, "logEvents", &format!("{F}: state {p:?} saved"));
                fmi2OK
            }
            Err(e) => inst.error(F, &e),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    checked(c, F, state::ANY_BUT_FATAL, |inst| {
        match inst.set_fmu_state(FMUstate) {
            Ok(()) => {
                inst.log(
                    fmi2OK,
                    "logEvents",
                    &format!(
                        "{F}: state {FMUstate:?} restored (time {}, {})",
                        inst.slave.time(),
                        inst.state
                    ),
                );
                fmi2OK
            }
            Err(e) => inst.error(F, &format!("{e}; nothing was changed")),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    checked(c, F, state::ANY_BUT_FATAL, |inst| {
        if FMUstate.is_null() {
            return fmi2OK; // nothing to free
        }
        match inst.free_fmu_state(*FMUstate) {
            Ok(()) => {
                *FMUstate = ptr::null_mut();
                fmi2OK
            }
            Err(e) => inst.error(F, &e),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    checked(c, F, state::ANY_BUT_FATAL, |inst| {
        if size.is_null() {
            return inst.error(F, "size is NULL");
        }
        match inst.serialize_fmu_state(FMUstate) {
            Ok(bytes) => {
                *size = bytes.len();
                fmi2OK
            }
            Err(e) => inst.error(F, &e),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    checked(c, F, state::ANY_BUT_FATAL, |inst| {
        let bytes = match inst.serialize_fmu_state(FMUstate) {
            Ok(b) => b,
            Err(e) => return inst.error(F, &e),
        };
        if size < bytes.len() {
            return inst.error(
                F,
                &format!(
                    "the buffer holds {size} bytes, the state needs {} (fmi2SerializedFMUstateSize)",
                    bytes.len()
                ),
            );
        }
        let Some(out) = array_mut(serializedState as *mut u8, bytes.len()) else {
            return inst.error(F, "serializedState is NULL");
        };
        out.copy_from_slice(&bytes);
        fmi2OK
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    checked(c, F, state::ANY_BUT_FATAL, |inst| {
        if FMUstate.is_null() {
            return inst.error(F, "FMUstate (the fmi2FMUstate* argument) is NULL");
        }
        let Some(bytes) = array(serializedState as *const u8, size) else {
            return inst.error(F, "serializedState is NULL but size > 0");
        };
        match inst.deserialize_fmu_state(bytes, *FMUstate) {
            Ok(p) => {
                *FMUstate = p;
                fmi2OK
            }
            Err(e) => inst.error(F, &format!("{e}; no state was made")),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    unsupported(
        c,
        "fmi2GetDirectionalDerivative",
        state::GET,
        "providesDirectionalDerivative is false",
    )
}

// ---------------------------------------------------------------- co-simulation

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsupported(
        c,
        "fmi2SetRealInputDerivatives",
        state::SET_INPUT_DERIVATIVES,
        "canInterpolateInputs is false",
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsupported(
        c,
        "fmi2GetRealOutputDerivatives",
        state::GET_OUTPUT_DERIVATIVES,
        "maxOutputDerivativeOrder is 0",
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint; // no history is kept either way
    checked(c, "fmi2DoStep", state::DO_STEP, |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Steps are synchronous, so stepInProgress never occurs and this is always illegal.
    checked(c, "fmi2CancelStep", state::CANCEL_STEP, |_| fmi2OK)
}

fn kind_name(s: fmi2StatusKind) -> &'static str {
    match s {
        fmi2DoStepStatus => "fmi2DoStepStatus",
        fmi2PendingStatus => "fmi2PendingStatus",
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime",
        fmi2Terminated => "fmi2Terminated",
        _ => "an unknown fmi2StatusKind",
    }
}

/// Shared body of the status getters: `answer` gives the value for the kinds it knows.
unsafe fn get_status<T>(
    c: fmi2Component,
    function: &str,
    s: fmi2StatusKind,
    value: *mut T,
    answer: impl Fn(&Instance, fmi2StatusKind) -> Option<T>,
) -> fmi2Status {
    checked(c, function, state::GET_STATUS, |inst| {
        if value.is_null() {
            return inst.error(function, "value is NULL");
        }
        match answer(inst, s) {
            Some(v) => {
                *value = v;
                fmi2OK
            }
            None => {
                inst.log_status(
                    fmi2Discard,
                    &format!(
                        "{function}: {} is not available (steps are synchronous)",
                        kind_name(s)
                    ),
                );
                fmi2Discard
            }
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    get_status(c, "fmi2GetStatus", s, value, |_, _| None)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    get_status(c, "fmi2GetRealStatus", s, value, |inst, s| {
        (s == fmi2LastSuccessfulTime).then(|| inst.slave.time())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_status(c, "fmi2GetIntegerStatus", s, value, |_, _| None)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get_status(c, "fmi2GetBooleanStatus", s, value, |inst, s| {
        (s == fmi2Terminated).then(|| {
            if inst.terminate_requested() {
                fmi2True
            } else {
                fmi2False
            }
        })
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    get_status(c, "fmi2GetStringStatus", s, value, |_, _| None)
}
