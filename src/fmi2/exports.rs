//! The exported FMI 2.0 functions (common + Co-Simulation). Each one checks its
//! arguments and the state, then calls into [`Instance`]; `guard` catches panics so that
//! none crosses the C boundary, and escalates fmi2Error/fmi2Fatal into the state.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use super::state_machine::{self as state, State};
use super::types::*;
use crate::instance::uri::file_uri_to_path;
use crate::instance::{c_str, calls, Instance, Logger, Status};

/// `guard` with the state check first.
unsafe fn checked(
    c: fmi2Component,
    function: &str,
    allowed: &[State],
    f: impl FnOnce(&mut Instance) -> Status,
) -> fmi2Status {
    crate::instance::checked(c, function, allowed, f).code()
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
    let on = loggingOn != fmi2False;
    let f = "fmi2SetDebugLogging";
    calls::set_debug_logging(c, f, state::ANY_BUT_FATAL, on, nCategories, categories).code()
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
fn early_log(functions: &fmi2CallbackFunctions, name: &CStr, status: Status, text: &str) {
    Logger::Fmi2(*functions).send(name, status, crate::instance::status_category(status), text);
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
                c"?",
                Status::Error,
                &format!("{F}: instanceName must be a non-empty string"),
            );
            return ptr::null_mut();
        }
    };
    let fail = |text: String| {
        early_log(&functions, &name, Status::Error, &format!("{F}: {text}"));
        ptr::null_mut()
    };
    if fmu_type != fmi2CoSimulation {
        return fail(format!("fmuType {fmu_type} is not supported: this FMU is Co-Simulation only (fmi2CoSimulation = 1)"));
    }
    let Some(guid) = c_str(guid).and_then(|g| g.to_str().ok()) else {
        return fail("fmuGUID is NULL or not UTF-8".into());
    };
    let resource_dir = match c_str(resource_location).map(|s| s.to_str()) {
        None => None,
        Some(Ok("")) => None,
        Some(Ok(uri)) => match file_uri_to_path(uri) {
            Ok(p) => Some(p),
            Err(e) => {
                // Reported, not fatal: only a model that needs a resource (a packed trial)
                // fails, with its own reason.
                early_log(
                    &functions,
                    &name,
                    Status::Warning,
                    &format!("{F}: {e}; continuing without resources"),
                );
                None
            }
        },
        Some(Err(_)) => {
            early_log(
                &functions,
                &name,
                Status::Warning,
                &format!("{F}: fmuResourceLocation is not UTF-8; continuing without resources"),
            );
            None
        }
    };
    crate::instance::instantiate(
        F,
        name,
        Logger::Fmi2(functions),
        logging_on != fmi2False,
        ("fmuGUID", guid, |e| (e.guid)()),
        resource_dir,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    crate::instance::free(c)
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
            "fmi2SetupExperiment",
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
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    checked(c, "fmi2ExitInitializationMode", state::EXIT_INIT, |inst| {
        inst.exit_initialization("fmi2ExitInitializationMode")
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    checked(c, "fmi2Terminate", state::TERMINATE, |inst| {
        inst.state = State::Terminated;
        inst.log_event("fmi2Terminate: terminated");
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    checked(c, "fmi2Reset", state::ANY_BUT_FATAL, |inst| {
        inst.reset();
        Status::Ok
    })
}

// ---------------------------------------------------------------- get / set
//
// Each a one-line call of the shared body (crate::instance::calls), written out (not by a
// macro) so that cbindgen puts them in the header that tests/header.rs checks against the
// official one.

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    calls::get_values(c, "fmi2GetReal", state::GET, vr, nvr, value, |i, r| {
        i.slave.get_real(r).map_err(|e| e.0)
    })
    .code()
}
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    calls::get_values(c, "fmi2GetInteger", state::GET, vr, nvr, value, |i, r| {
        i.slave.get_integer(r).map_err(|e| e.0)
    })
    .code()
}
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    calls::get_values(c, "fmi2GetBoolean", state::GET, vr, nvr, value, |i, r| {
        let b = i.slave.get_boolean(r).map_err(|e| e.0)?;
        Ok(if b { fmi2True } else { fmi2False })
    })
    .code()
}
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    calls::get_strings(c, "fmi2GetString", state::GET, vr, nvr, value).code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    calls::set_values(
        c,
        "fmi2SetReal",
        state::SET,
        vr,
        nvr,
        value,
        |s, r, v, ctx| s.set_reals(r, v, ctx).map_err(|e| e.0),
    )
    .code()
}
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    calls::set_values(
        c,
        "fmi2SetInteger",
        state::SET,
        vr,
        nvr,
        value,
        |s, r, v, ctx| s.set_integers(r, v, ctx).map_err(|e| e.0),
    )
    .code()
}
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    calls::set_values(
        c,
        "fmi2SetBoolean",
        state::SET,
        vr,
        nvr,
        value,
        |s, r, v, ctx| {
            let bools: Vec<bool> = v.iter().map(|&b| b != fmi2False).collect();
            s.set_booleans(r, &bools, ctx).map_err(|e| e.0)
        },
    )
    .code()
}
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    calls::set_values(
        c,
        "fmi2SetString",
        state::SET,
        vr,
        nvr,
        value,
        |s, r, v, ctx| s.set_strings(r, &calls::strs(v)?, ctx).map_err(|e| e.0),
    )
    .code()
}

// ---------------------------------------------------------------- FMU state

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    calls::get_fmu_state(c, "fmi2GetFMUstate", state::ANY_BUT_FATAL, FMUstate).code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    calls::set_fmu_state(c, "fmi2SetFMUstate", state::ANY_BUT_FATAL, FMUstate).code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    calls::free_fmu_state(c, "fmi2FreeFMUstate", state::ANY_BUT_FATAL, FMUstate).code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let f = "fmi2SerializedFMUstateSize";
    calls::serialized_size(c, f, state::ANY_BUT_FATAL, FMUstate, size).code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let (f, out) = ("fmi2SerializeFMUstate", serializedState as *mut u8);
    calls::serialize(c, f, state::ANY_BUT_FATAL, FMUstate, out, size).code()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    let (f, bytes) = ("fmi2DeSerializeFMUstate", serializedState as *const u8);
    calls::deserialize(c, f, state::ANY_BUT_FATAL, bytes, size, FMUstate).code()
}

/// A function of a capability declared false.
unsafe fn unsupported(
    c: fmi2Component,
    function: &str,
    allowed: &[State],
    why: &str,
) -> fmi2Status {
    calls::unsupported(c, function, allowed, why).code()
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
        inst.do_step(
            "fmi2DoStep",
            currentCommunicationPoint,
            communicationStepSize,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Steps are synchronous, so stepInProgress never occurs and this is always illegal.
    checked(c, "fmi2CancelStep", state::CANCEL_STEP, |_| Status::Ok)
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
                Status::Ok
            }
            None => {
                inst.log_status(
                    Status::Discard,
                    &format!(
                        "{function}: {} is not available (steps are synchronous)",
                        kind_name(s)
                    ),
                );
                Status::Discard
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
