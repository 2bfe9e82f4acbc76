//! The hostile caller: both FMUs (KafoOrthosis, LoadSharing) through the Rust master, called
//! in every FMI 2.0 Co-Simulation state with every exported function, and with bad arguments.
//!
//! The state matrix is [`TABLE`], a transcription of SPEC §9's "allowed in" table. For every
//! (state, function) pair a fresh instance is driven into the state and the function called
//! once: where the table allows it, the call must succeed (or give the documented outcome of
//! a capability declared false); elsewhere it must return fmi2Error and log a reason that
//! contains "illegal call".
//!
//! States reached: instantiated, initializationMode, stepComplete, stepFailed (a step past
//! the stop time gives fmi2Discard), terminated, error (after an fmi2Error). Not reached:
//! *stepInProgress* and *stepCanceled* (steps are synchronous, fmi2CancelStep is always
//! illegal) and *fatal*: no function of these FMUs returns fmi2Fatal (internal errors,
//! including caught panics, are reported as fmi2Error), so there is no path to fatal.

#![allow(non_upper_case_globals)] // matching on the standard's fmi2OK, fmi2Discard, ...

mod common;

use std::ffi::c_char;
use std::ptr;

use kafo_fmu::fmi2::types::*;
use kafo_master::{Causality, Fmu, Instance, ScalarVariable, VarType, Variability};

/// The stop time of every experiment here; the step size.
const STOP: f64 = 1.0;
const H: f64 = 1e-3;

/// Every FMU the binary serves (KafoOrthosis, LoadSharing and the composable ones).
fn fmus() -> Vec<Fmu> {
    kafo_fmu::fmu::registry()
        .iter()
        .map(|e| {
            let path = common::fmu_dir().join(format!("{}.fmu", e.model_identifier));
            Fmu::open(&path).unwrap_or_else(|err| panic!("open {}: {err}", path.display()))
        })
        .collect()
}

fn model(fmu: &Fmu) -> &str {
    &fmu.model_description().model_name
}

// ---------------------------------------------------------------- states

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum St {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}
use St::*;

const STATES: &[St] = &[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];

/// Every reachable state (the table's "every state except startAndEnd and fatal").
const ALL: &[St] = STATES;

fn messages(inst: &Instance) -> String {
    inst.log_records()
        .iter()
        .map(|r| format!("[{}] {}", status_name(r.status), r.message))
        .collect::<Vec<_>>()
        .join("\n")
}

fn first_real(fmu: &Fmu, causality: Causality) -> u32 {
    fmu.model_description()
        .variables
        .iter()
        .find(|v| v.causality == causality && v.var_type == VarType::Real)
        .expect("a Real variable of that causality")
        .value_reference
}

/// A fresh instance driven into `state`; the log is emptied afterwards.
fn instance_in(fmu: &Fmu, state: St) -> Instance {
    let mut inst = fmu
        .instantiate("hostile", false, false)
        .expect("instantiate");
    let ok = |r: kafo_master::Result<kafo_master::Status>, what: &str| {
        r.unwrap_or_else(|e| panic!("{}: driving to {state:?}, {what}: {e}", model(fmu)));
    };
    if state != Instantiated {
        ok(inst.setup_experiment(None, 0.0, Some(STOP)), "setup");
        ok(inst.enter_initialization_mode(), "enter");
    }
    match state {
        Instantiated | InitializationMode => {}
        StepComplete => ok(inst.exit_initialization_mode(), "exit"),
        StepFailed => {
            ok(inst.exit_initialization_mode(), "exit");
            assert_eq!(inst.raw_do_step(0.0, 2.0 * STOP, fmi2True), fmi2Discard);
        }
        Terminated => {
            ok(inst.exit_initialization_mode(), "exit");
            ok(inst.do_step(0.0, H, true), "step");
            ok(inst.terminate(), "terminate");
        }
        Error => {
            ok(inst.exit_initialization_mode(), "exit");
            let mut v = [0.0];
            assert_eq!(inst.raw_get_real(&[u32::MAX], &mut v), fmi2Error);
        }
    }
    inst.take_log();
    inst
}

// ---------------------------------------------------------------- functions

/// What a call allowed by the state machine returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Legal {
    /// fmi2OK (or fmi2Warning).
    Ok,
    /// fmi2Discard: the status kind asked for is not available (steps are synchronous).
    Discard,
    /// fmi2Error with "not supported": a capability declared false in modelDescription.xml.
    Unsupported,
    /// Nothing: fmi2FreeInstance returns void.
    Void,
}

/// Arguments the calls need besides the instance.
struct Ctx<'a> {
    fmu: &'a Fmu,
    /// A serialized state of this FMU (from another instance), for fmi2DeSerializeFMUstate.
    serialized: &'a [u8],
}

type Call = fn(&mut Instance, &Ctx) -> fmi2Status;

/// A new FMU state of `inst` (legal in every reachable state).
unsafe fn new_state(inst: &Instance) -> fmi2FMUstate {
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(
        (inst.functions().fmi2GetFMUstate)(inst.component(), &mut s),
        fmi2OK,
        "fmi2GetFMUstate to prepare the call"
    );
    s
}

macro_rules! f {
    ($inst:ident) => {
        $inst.functions()
    };
}

/// SPEC §9, one row per exported function: name, the states it is allowed in, the outcome
/// of an allowed call, and the call (with valid arguments).
#[rustfmt::skip]
const TABLE: &[(&str, &[St], Legal, Call)] = &[
    ("fmi2SetupExperiment",          &[Instantiated], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2SetupExperiment)(i.component(), fmi2False, 0.0, 0.0, fmi2True, STOP) }),
    ("fmi2EnterInitializationMode",  &[Instantiated], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2EnterInitializationMode)(i.component()) }),
    ("fmi2ExitInitializationMode",   &[InitializationMode], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2ExitInitializationMode)(i.component()) }),
    ("fmi2DoStep",                   &[StepComplete], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2DoStep)(i.component(), 0.0, H, fmi2True) }),
    ("fmi2CancelStep",               &[/* stepInProgress only: never reached */], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2CancelStep)(i.component()) }),
    ("fmi2Terminate",                &[StepComplete, StepFailed], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2Terminate)(i.component()) }),
    ("fmi2Reset",                    ALL, Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2Reset)(i.component()) }),
    ("fmi2FreeInstance",             ALL, Legal::Void,
        |i, _| { let c = i.component(); let _ = c; fmi2OK }), // done by the driver, see below
    ("fmi2SetDebugLogging",          ALL, Legal::Ok,
        |i, _| unsafe {
            let cats = [c"logEvents".as_ptr()];
            (f!(i).fmi2SetDebugLogging)(i.component(), fmi2True, 1, cats.as_ptr())
        }),
    ("fmi2GetFMUstate",              ALL, Legal::Ok,
        |i, _| unsafe {
            let mut s: fmi2FMUstate = ptr::null_mut();
            (f!(i).fmi2GetFMUstate)(i.component(), &mut s)
        }),
    ("fmi2SetFMUstate",              ALL, Legal::Ok,
        |i, _| unsafe { let s = new_state(i); (f!(i).fmi2SetFMUstate)(i.component(), s) }),
    ("fmi2FreeFMUstate",             ALL, Legal::Ok,
        |i, _| unsafe { let mut s = new_state(i); (f!(i).fmi2FreeFMUstate)(i.component(), &mut s) }),
    ("fmi2SerializedFMUstateSize",   ALL, Legal::Ok,
        |i, _| unsafe {
            let s = new_state(i);
            let mut n = 0usize;
            (f!(i).fmi2SerializedFMUstateSize)(i.component(), s, &mut n)
        }),
    ("fmi2SerializeFMUstate",        ALL, Legal::Ok,
        |i, _| unsafe {
            let s = new_state(i);
            let mut buf = vec![0u8; 1 << 16];
            (f!(i).fmi2SerializeFMUstate)(i.component(), s, buf.as_mut_ptr() as *mut fmi2Byte, buf.len())
        }),
    ("fmi2DeSerializeFMUstate",      ALL, Legal::Ok,
        |i, c| unsafe {
            let mut s: fmi2FMUstate = ptr::null_mut();
            (f!(i).fmi2DeSerializeFMUstate)(i.component(), c.serialized.as_ptr() as *const fmi2Byte, c.serialized.len(), &mut s)
        }),
    ("fmi2GetReal",                  &[InitializationMode, StepComplete, StepFailed, Terminated, Error], Legal::Ok,
        |i, c| { let vr = first_real(c.fmu, Causality::Output); let mut v = [0.0]; i.raw_get_real(&[vr], &mut v) }),
    ("fmi2GetInteger",               &[InitializationMode, StepComplete, StepFailed, Terminated, Error], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2GetInteger)(i.component(), ptr::null(), 0, ptr::null_mut()) }),
    ("fmi2GetBoolean",               &[InitializationMode, StepComplete, StepFailed, Terminated, Error], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2GetBoolean)(i.component(), ptr::null(), 0, ptr::null_mut()) }),
    ("fmi2GetString",                &[InitializationMode, StepComplete, StepFailed, Terminated, Error], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2GetString)(i.component(), ptr::null(), 0, ptr::null_mut()) }),
    ("fmi2GetDirectionalDerivative", &[InitializationMode, StepComplete, StepFailed, Terminated, Error], Legal::Unsupported,
        |i, c| unsafe {
            let (u, k) = (first_real(c.fmu, Causality::Output), first_real(c.fmu, Causality::Input));
            let (dk, mut du) = ([1.0], [0.0]);
            (f!(i).fmi2GetDirectionalDerivative)(i.component(), &u, 1, &k, 1, dk.as_ptr(), du.as_mut_ptr())
        }),
    ("fmi2SetReal",                  &[Instantiated, InitializationMode, StepComplete], Legal::Ok,
        |i, c| { let vr = first_real(c.fmu, Causality::Input); i.raw_set_real(&[vr], &[0.0]) }),
    ("fmi2SetInteger",               &[Instantiated, InitializationMode, StepComplete], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2SetInteger)(i.component(), ptr::null(), 0, ptr::null()) }),
    ("fmi2SetBoolean",               &[Instantiated, InitializationMode, StepComplete], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2SetBoolean)(i.component(), ptr::null(), 0, ptr::null()) }),
    ("fmi2SetString",                &[Instantiated, InitializationMode, StepComplete], Legal::Ok,
        |i, _| unsafe { (f!(i).fmi2SetString)(i.component(), ptr::null(), 0, ptr::null()) }),
    ("fmi2SetRealInputDerivatives",  &[Instantiated, InitializationMode, StepComplete], Legal::Unsupported,
        |i, c| unsafe {
            let (vr, order, v) = (first_real(c.fmu, Causality::Input), 1, 0.0);
            (f!(i).fmi2SetRealInputDerivatives)(i.component(), &vr, 1, &order, &v)
        }),
    ("fmi2GetRealOutputDerivatives", &[StepComplete, StepFailed, Terminated, Error], Legal::Unsupported,
        |i, c| unsafe {
            let (vr, order, mut v) = (first_real(c.fmu, Causality::Output), 1, 0.0);
            (f!(i).fmi2GetRealOutputDerivatives)(i.component(), &vr, 1, &order, &mut v)
        }),
    ("fmi2GetStatus",                &[StepComplete, StepFailed, Terminated], Legal::Discard,
        |i, _| unsafe { let mut v = 0; (f!(i).fmi2GetStatus)(i.component(), fmi2DoStepStatus, &mut v) }),
    ("fmi2GetRealStatus",            &[StepComplete, StepFailed, Terminated], Legal::Ok,
        |i, _| unsafe { let mut v = 0.0; (f!(i).fmi2GetRealStatus)(i.component(), fmi2LastSuccessfulTime, &mut v) }),
    ("fmi2GetIntegerStatus",         &[StepComplete, StepFailed, Terminated], Legal::Discard,
        |i, _| unsafe { let mut v = 0; (f!(i).fmi2GetIntegerStatus)(i.component(), fmi2DoStepStatus, &mut v) }),
    ("fmi2GetBooleanStatus",         &[StepComplete, StepFailed, Terminated], Legal::Ok,
        |i, _| unsafe { let mut v = 0; (f!(i).fmi2GetBooleanStatus)(i.component(), fmi2Terminated, &mut v) }),
    ("fmi2GetStringStatus",          &[StepComplete, StepFailed, Terminated], Legal::Discard,
        |i, _| unsafe { let mut v: fmi2String = ptr::null(); (f!(i).fmi2GetStringStatus)(i.component(), fmi2DoStepStatus, &mut v) }),
];

/// A serialized state of `fmu` in stepComplete, made by a separate instance.
fn serialized_state(fmu: &Fmu) -> Vec<u8> {
    let mut inst = instance_in(fmu, StepComplete);
    let s = inst.get_fmu_state().unwrap();
    inst.serialize_fmu_state(&s).unwrap()
}

#[test]
fn the_table_covers_every_exported_function_but_the_two_stateless_ones() {
    let names: Vec<&str> = TABLE.iter().map(|r| r.0).collect();
    for n in kafo_master::library::FMI2_CS_FUNCTIONS.iter().copied() {
        if n == "fmi2GetTypesPlatform" || n == "fmi2GetVersion" || n == "fmi2Instantiate" {
            continue;
        }
        assert!(names.contains(&n), "{n} is missing from TABLE");
    }
    assert_eq!(
        names.len(),
        kafo_master::library::FMI2_CS_FUNCTIONS.len() - 3
    );
}

#[test]
fn every_function_in_every_state_follows_the_spec_table() {
    let mut checked = 0;
    for fmu in fmus() {
        let serialized = serialized_state(&fmu);
        let ctx = Ctx {
            fmu: &fmu,
            serialized: &serialized,
        };
        for &(name, allowed, legal, call) in TABLE {
            for &state in STATES {
                let mut inst = instance_in(&fmu, state);
                let what = format!("{}: {name} in {state:?}", model(&fmu));
                if name == "fmi2FreeInstance" {
                    // Void and legal everywhere: must not crash, and the instance is gone.
                    let c = inst.component();
                    let free = inst.functions().fmi2FreeInstance;
                    inst.free();
                    // A second free of the same pointer is outside the contract; a call
                    // with NULL is the master's usual "already freed".
                    unsafe { free(ptr::null_mut()) };
                    let _ = c;
                    checked += 1;
                    continue;
                }
                let status = call(&mut inst, &ctx);
                let log = messages(&inst);
                if allowed.contains(&state) {
                    match legal {
                        Legal::Ok => assert!(
                            status == fmi2OK || status == fmi2Warning,
                            "{what}: allowed, expected fmi2OK, got {}\n{log}",
                            status_name(status)
                        ),
                        Legal::Discard => assert_eq!(status, fmi2Discard, "{what}\n{log}"),
                        Legal::Unsupported => {
                            assert_eq!(status, fmi2Error, "{what}\n{log}");
                            assert!(log.contains("not supported"), "{what}: {log}");
                        }
                        Legal::Void => unreachable!(),
                    }
                    assert!(!log.contains("illegal call"), "{what}: {log}");
                } else {
                    assert_eq!(
                        status,
                        fmi2Error,
                        "{what}: not allowed, expected fmi2Error, got {}\n{log}",
                        status_name(status)
                    );
                    assert!(
                        log.contains("illegal call") && log.contains(name),
                        "{what}: the reason must say 'illegal call' and name the function:\n{log}"
                    );
                    // ... and the instance is now in the error state: GetReal works,
                    // DoStep is illegal.
                    let vr = first_real(&fmu, Causality::Output);
                    let mut v = [0.0];
                    assert_eq!(inst.raw_get_real(&[vr], &mut v), fmi2OK, "{what}");
                    assert_eq!(inst.raw_do_step(0.0, H, fmi2True), fmi2Error, "{what}");
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, fmus().len() * TABLE.len() * STATES.len());
}

#[test]
fn types_platform_and_version_are_answered_always() {
    for fmu in fmus() {
        assert_eq!(fmu.types_platform().unwrap(), "default");
        assert_eq!(fmu.version().unwrap(), "2.0");
    }
}

// ---------------------------------------------------------------- NULL instance

#[test]
fn a_null_instance_is_refused_by_every_function() {
    for fmu in fmus() {
        let f = fmu.functions();
        let c: fmi2Component = ptr::null_mut();
        let n = ptr::null_mut();
        let vr = [0u32];
        let mut r = [0.0];
        let mut i = [0];
        let mut s: fmi2String = ptr::null();
        let mut st: fmi2FMUstate = ptr::null_mut();
        let mut size = 0usize;
        let mut buf = [0 as c_char; 8];
        let mut status = 0;
        unsafe {
            (f.fmi2FreeInstance)(c); // no-op
            let results = [
                (
                    "SetDebugLogging",
                    (f.fmi2SetDebugLogging)(c, fmi2True, 0, ptr::null()),
                ),
                (
                    "SetupExperiment",
                    (f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
                ),
                (
                    "EnterInitializationMode",
                    (f.fmi2EnterInitializationMode)(c),
                ),
                ("ExitInitializationMode", (f.fmi2ExitInitializationMode)(c)),
                ("Terminate", (f.fmi2Terminate)(c)),
                ("Reset", (f.fmi2Reset)(c)),
                (
                    "GetReal",
                    (f.fmi2GetReal)(c, vr.as_ptr(), 1, r.as_mut_ptr()),
                ),
                (
                    "GetInteger",
                    (f.fmi2GetInteger)(c, vr.as_ptr(), 1, i.as_mut_ptr()),
                ),
                (
                    "GetBoolean",
                    (f.fmi2GetBoolean)(c, vr.as_ptr(), 1, i.as_mut_ptr()),
                ),
                ("GetString", (f.fmi2GetString)(c, vr.as_ptr(), 1, &mut s)),
                ("SetReal", (f.fmi2SetReal)(c, vr.as_ptr(), 1, r.as_ptr())),
                (
                    "SetInteger",
                    (f.fmi2SetInteger)(c, vr.as_ptr(), 1, i.as_ptr()),
                ),
                (
                    "SetBoolean",
                    (f.fmi2SetBoolean)(c, vr.as_ptr(), 1, i.as_ptr()),
                ),
                ("SetString", (f.fmi2SetString)(c, vr.as_ptr(), 1, &s)),
                ("GetFMUstate", (f.fmi2GetFMUstate)(c, &mut st)),
                ("SetFMUstate", (f.fmi2SetFMUstate)(c, n)),
                ("FreeFMUstate", (f.fmi2FreeFMUstate)(c, &mut st)),
                (
                    "SerializedFMUstateSize",
                    (f.fmi2SerializedFMUstateSize)(c, n, &mut size),
                ),
                (
                    "SerializeFMUstate",
                    (f.fmi2SerializeFMUstate)(c, n, buf.as_mut_ptr(), 8),
                ),
                (
                    "DeSerializeFMUstate",
                    (f.fmi2DeSerializeFMUstate)(c, buf.as_ptr(), 8, &mut st),
                ),
                (
                    "GetDirectionalDerivative",
                    (f.fmi2GetDirectionalDerivative)(
                        c,
                        vr.as_ptr(),
                        1,
                        vr.as_ptr(),
                        1,
                        r.as_ptr(),
                        r.as_mut_ptr(),
                    ),
                ),
                (
                    "SetRealInputDerivatives",
                    (f.fmi2SetRealInputDerivatives)(c, vr.as_ptr(), 1, i.as_ptr(), r.as_ptr()),
                ),
                (
                    "GetRealOutputDerivatives",
                    (f.fmi2GetRealOutputDerivatives)(c, vr.as_ptr(), 1, i.as_ptr(), r.as_mut_ptr()),
                ),
                ("DoStep", (f.fmi2DoStep)(c, 0.0, H, fmi2True)),
                ("CancelStep", (f.fmi2CancelStep)(c)),
                (
                    "GetStatus",
                    (f.fmi2GetStatus)(c, fmi2DoStepStatus, &mut status),
                ),
                (
                    "GetRealStatus",
                    (f.fmi2GetRealStatus)(c, fmi2LastSuccessfulTime, r.as_mut_ptr()),
                ),
                (
                    "GetIntegerStatus",
                    (f.fmi2GetIntegerStatus)(c, fmi2DoStepStatus, i.as_mut_ptr()),
                ),
                (
                    "GetBooleanStatus",
                    (f.fmi2GetBooleanStatus)(c, fmi2Terminated, i.as_mut_ptr()),
                ),
                (
                    "GetStringStatus",
                    (f.fmi2GetStringStatus)(c, fmi2DoStepStatus, &mut s),
                ),
            ];
            assert_eq!(
                results.len(),
                kafo_master::library::FMI2_CS_FUNCTIONS.len() - 4
            );
            for (name, st) in results {
                assert_eq!(st, fmi2Error, "{}: fmi2{name}(NULL)", model(&fmu));
            }
        }
        assert_eq!(st, ptr::null_mut());
        assert_eq!(r, [0.0]);
    }
}

// ---------------------------------------------------------------- arrays and value references

fn expect_error(inst: &Instance, status: fmi2Status, needle: &str, what: &str) {
    let log = messages(inst);
    assert_eq!(
        status,
        fmi2Error,
        "{what}: got {}\n{log}",
        status_name(status)
    );
    assert!(
        log.contains(needle),
        "{what}: the log must say '{needle}':\n{log}"
    );
}

/// The arrays the get/set calls of `null_arrays_with_nvr_above_zero_are_refused` pass.
struct Arrays {
    vr: [u32; 1],
    v: [f64; 1],
    iv: [i32; 1],
    sv: [fmi2String; 1],
}

type ArrayCall = fn(&Instance, &mut Arrays) -> fmi2Status;

/// Two cases for each named get/set function: `vr` NULL with a valid value array, and a
/// valid `vr` with the value array NULL. Getters are called in StepComplete, setters in
/// InitializationMode; the function's name picks the value array.
macro_rules! null_array_cases {
    (get: $($get:ident($gbuf:ident)),+; set: $($set:ident($sbuf:ident)),+;) => {
        [
            $(null_array_cases!(@pair $get, $gbuf, StepComplete, as_mut_ptr, null_mut),)+
            $(null_array_cases!(@pair $set, $sbuf, InitializationMode, as_ptr, null),)+
        ]
    };
    (@pair $f:ident, $buf:ident, $state:ident, $as_ptr:ident, $null:ident) => {
        [
            (
                concat!(stringify!($f), " vr NULL"),
                $state,
                (|i, a| unsafe { (f!(i).$f)(i.component(), ptr::null(), 1, a.$buf.$as_ptr()) })
                    as ArrayCall,
            ),
            (
                concat!(stringify!($f), " value NULL"),
                $state,
                (|i, a| unsafe { (f!(i).$f)(i.component(), a.vr.as_ptr(), 1, ptr::$null()) })
                    as ArrayCall,
            ),
        ]
    };
}

#[test]
fn null_arrays_with_nvr_above_zero_are_refused() {
    for fmu in fmus() {
        let vr = [first_real(&fmu, Causality::Output)];
        let mut arrays = Arrays {
            vr,
            v: [0.0],
            iv: [0],
            sv: [ptr::null()],
        };
        let cases = null_array_cases! {
            get: fmi2GetReal(v), fmi2GetInteger(iv), fmi2GetBoolean(iv), fmi2GetString(sv);
            set: fmi2SetReal(v), fmi2SetInteger(iv), fmi2SetBoolean(iv), fmi2SetString(sv);
        };
        for (what, state, call) in cases.into_iter().flatten() {
            let inst = instance_in(&fmu, state);
            let st = call(&inst, &mut arrays);
            expect_error(&inst, st, "NULL", &format!("{}: {what}", model(&fmu)));
        }
        // fmi2SetDebugLogging with categories NULL and nCategories > 0; a NULL category.
        let inst = instance_in(&fmu, StepComplete);
        let st =
            unsafe { (f!(inst).fmi2SetDebugLogging)(inst.component(), fmi2True, 2, ptr::null()) };
        expect_error(&inst, st, "NULL", "SetDebugLogging(categories NULL)");
        let inst = instance_in(&fmu, StepComplete);
        let cats = [ptr::null::<c_char>()];
        let st =
            unsafe { (f!(inst).fmi2SetDebugLogging)(inst.component(), fmi2True, 1, cats.as_ptr()) };
        expect_error(&inst, st, "NULL", "SetDebugLogging(category NULL)");
        // A NULL string in fmi2SetString with a valid vr array.
        let inst = instance_in(&fmu, InitializationMode);
        let st = unsafe {
            (f!(inst).fmi2SetString)(inst.component(), vr.as_ptr(), 1, [ptr::null()].as_ptr())
        };
        assert_eq!(st, fmi2Error);
        // NULL out-pointers of the FMU-state and status functions.
        let inst = instance_in(&fmu, StepComplete);
        let st = unsafe { (f!(inst).fmi2GetFMUstate)(inst.component(), ptr::null_mut()) };
        expect_error(&inst, st, "NULL", "GetFMUstate(NULL)");
        let inst = instance_in(&fmu, StepComplete);
        let st = unsafe { (f!(inst).fmi2SetFMUstate)(inst.component(), ptr::null_mut()) };
        expect_error(&inst, st, "NULL", "SetFMUstate(NULL)");
        let inst = instance_in(&fmu, StepComplete);
        let st = unsafe { (f!(inst).fmi2FreeFMUstate)(inst.component(), ptr::null_mut()) };
        assert_eq!(st, fmi2OK, "FreeFMUstate(NULL) frees nothing");
        let inst = instance_in(&fmu, StepComplete);
        let st = unsafe {
            (f!(inst).fmi2DeSerializeFMUstate)(
                inst.component(),
                ptr::null(),
                10,
                &mut ptr::null_mut(),
            )
        };
        expect_error(&inst, st, "NULL", "DeSerializeFMUstate(NULL bytes)");
        let inst = instance_in(&fmu, StepComplete);
        let st = unsafe {
            (f!(inst).fmi2GetRealStatus)(inst.component(), fmi2LastSuccessfulTime, ptr::null_mut())
        };
        expect_error(&inst, st, "NULL", "GetRealStatus(value NULL)");
        let inst = instance_in(&fmu, StepComplete);
        let st = unsafe {
            (f!(inst).fmi2SerializedFMUstateSize)(
                inst.component(),
                ptr::null_mut(),
                ptr::null_mut(),
            )
        };
        expect_error(&inst, st, "NULL", "SerializedFMUstateSize(NULL, NULL)");
    }
}

#[test]
fn nvr_zero_with_null_arrays_is_legal() {
    for fmu in fmus() {
        let inst = instance_in(&fmu, InitializationMode);
        let c = inst.component();
        let f = inst.functions();
        unsafe {
            assert_eq!((f.fmi2SetReal)(c, ptr::null(), 0, ptr::null()), fmi2OK);
            assert_eq!((f.fmi2SetInteger)(c, ptr::null(), 0, ptr::null()), fmi2OK);
            assert_eq!((f.fmi2SetBoolean)(c, ptr::null(), 0, ptr::null()), fmi2OK);
            assert_eq!((f.fmi2SetString)(c, ptr::null(), 0, ptr::null()), fmi2OK);
            assert_eq!((f.fmi2GetReal)(c, ptr::null(), 0, ptr::null_mut()), fmi2OK);
            assert_eq!(
                (f.fmi2GetInteger)(c, ptr::null(), 0, ptr::null_mut()),
                fmi2OK
            );
            assert_eq!(
                (f.fmi2GetBoolean)(c, ptr::null(), 0, ptr::null_mut()),
                fmi2OK
            );
            assert_eq!(
                (f.fmi2GetString)(c, ptr::null(), 0, ptr::null_mut()),
                fmi2OK
            );
            assert_eq!(
                (f.fmi2SetDebugLogging)(c, fmi2False, 0, ptr::null()),
                fmi2OK
            );
        }
        assert!(inst.log_records().iter().all(|r| r.status == fmi2OK));
    }
}

fn get_status(inst: &mut Instance, ty: VarType, vr: u32) -> fmi2Status {
    match ty {
        VarType::Real => inst.raw_get_real(&[vr], &mut [0.0]),
        VarType::Integer | VarType::Enumeration => inst.raw_get_integer(&[vr], &mut [0]),
        VarType::Boolean => inst.raw_get_boolean(&[vr], &mut [0]),
        VarType::String => inst.raw_get_string(&[vr]).0,
    }
}

/// Sets `var` to a value of its own type (its start value where it has one).
fn set_status(inst: &mut Instance, var: &ScalarVariable) -> fmi2Status {
    let vr = [var.value_reference];
    let start = var.start.clone();
    use kafo_master::Value as V;
    match var.var_type {
        VarType::Real => inst.raw_set_real(
            &vr,
            &[match start {
                Some(V::Real(x)) => x,
                _ => 1.0,
            }],
        ),
        VarType::Integer | VarType::Enumeration => inst.raw_set_integer(
            &vr,
            &[match start {
                Some(V::Integer(x)) => x,
                _ => 1,
            }],
        ),
        VarType::Boolean => inst.raw_set_boolean(
            &vr,
            &[match start {
                Some(V::Boolean(true)) => fmi2True,
                _ => fmi2False,
            }],
        ),
        VarType::String => inst.raw_set_string(&vr, &[Some(c"x")]),
    }
}

fn set_status_typed(inst: &mut Instance, ty: VarType, vr: u32) -> fmi2Status {
    match ty {
        VarType::Real => inst.raw_set_real(&[vr], &[0.0]),
        VarType::Integer | VarType::Enumeration => inst.raw_set_integer(&[vr], &[0]),
        VarType::Boolean => inst.raw_set_boolean(&[vr], &[fmi2False]),
        VarType::String => inst.raw_set_string(&[vr], &[Some(c"x")]),
    }
}

const TYPES: [VarType; 4] = [
    VarType::Real,
    VarType::Integer,
    VarType::Boolean,
    VarType::String,
];

#[test]
fn unknown_value_references_are_refused() {
    for fmu in fmus() {
        let n = fmu.model_description().variables.len() as u32;
        for vr in [n, n + 1, 1_000_000, u32::MAX] {
            for ty in TYPES {
                let mut inst = instance_in(&fmu, StepComplete);
                let st = get_status(&mut inst, ty, vr);
                expect_error(
                    &inst,
                    st,
                    "unknown value reference",
                    &format!("get {ty:?} vr {vr}"),
                );
                let mut inst = instance_in(&fmu, InitializationMode);
                let st = set_status_typed(&mut inst, ty, vr);
                expect_error(
                    &inst,
                    st,
                    "unknown value reference",
                    &format!("set {ty:?} vr {vr}"),
                );
            }
        }
    }
}

#[test]
fn a_value_reference_of_the_wrong_type_is_refused() {
    for fmu in fmus() {
        for var in &fmu.model_description().variables {
            for ty in TYPES {
                let own = match var.var_type {
                    VarType::Enumeration => VarType::Integer,
                    t => t,
                };
                if ty == own {
                    continue;
                }
                let mut inst = instance_in(&fmu, StepComplete);
                let st = get_status(&mut inst, ty, var.value_reference);
                expect_error(
                    &inst,
                    st,
                    "variable, not",
                    &format!("get {} as {ty:?}", var.name),
                );
            }
        }
        // Setting, once per type pair (the check is the same lookup).
        let vars = &fmu.model_description().variables;
        for own in TYPES {
            let Some(var) = vars
                .iter()
                .find(|v| v.var_type == own && v.causality == Causality::Parameter)
            else {
                continue;
            };
            for ty in TYPES.into_iter().filter(|&t| t != own) {
                let mut inst = instance_in(&fmu, InitializationMode);
                let st = set_status_typed(&mut inst, ty, var.value_reference);
                expect_error(
                    &inst,
                    st,
                    "variable, not",
                    &format!("set {} as {ty:?}", var.name),
                );
            }
        }
    }
}

#[test]
fn outputs_constants_and_calculated_parameters_cannot_be_set() {
    for fmu in fmus() {
        let mut n = 0;
        for var in &fmu.model_description().variables {
            let unsettable = matches!(
                var.causality,
                Causality::Output
                    | Causality::CalculatedParameter
                    | Causality::Local
                    | Causality::Independent
            ) || var.variability == Variability::Constant;
            if !unsettable {
                continue;
            }
            for state in [Instantiated, InitializationMode, StepComplete] {
                let mut inst = instance_in(&fmu, state);
                let st = set_status(&mut inst, var);
                expect_error(
                    &inst,
                    st,
                    "cannot be set",
                    &format!("{}: set {} in {state:?}", model(&fmu), var.name),
                );
            }
            n += 1;
        }
        assert!(n > 0, "{}: no output?", model(&fmu));
    }
}

#[test]
fn fixed_parameters_cannot_be_set_after_initialization() {
    for fmu in fmus() {
        for var in &fmu.model_description().variables {
            if var.causality != Causality::Parameter || var.variability != Variability::Fixed {
                continue;
            }
            let mut inst = instance_in(&fmu, StepComplete);
            let st = set_status(&mut inst, var);
            expect_error(&inst, st, "cannot be set after initialization", &var.name);
            // Before initialization the same call is legal.
            let mut inst = instance_in(&fmu, InitializationMode);
            assert_eq!(
                set_status(&mut inst, var),
                fmi2OK,
                "{}: {}",
                var.name,
                messages(&inst)
            );
        }
    }
}

#[test]
fn nan_and_infinity_are_refused_for_every_real_input_and_parameter() {
    for fmu in fmus() {
        let mut inst = instance_in(&fmu, InitializationMode);
        let mut n = 0;
        for var in &fmu.model_description().variables {
            let settable = matches!(var.causality, Causality::Parameter | Causality::Input)
                && var.var_type == VarType::Real;
            if !settable {
                continue;
            }
            let vr = [var.value_reference];
            let mut before = [0.0];
            assert_eq!(inst.raw_get_real(&vr, &mut before), fmi2OK);
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let st = inst.raw_set_real(&vr, &[bad]);
                expect_error(
                    &inst,
                    st,
                    "must be finite",
                    &format!("{}: {} = {bad}", model(&fmu), var.name),
                );
                // Nothing was set; the instance is in the error state, where reads work.
                let mut after = [0.0];
                assert_eq!(inst.raw_get_real(&vr, &mut after), fmi2OK);
                assert_eq!(after[0].to_bits(), before[0].to_bits(), "{}", var.name);
                // Back to initialization mode for the next value.
                inst.reset().unwrap();
                inst.setup_experiment(None, 0.0, Some(STOP)).unwrap();
                inst.enter_initialization_mode().unwrap();
                inst.take_log();
            }
            // Inputs also after initialization.
            if var.causality == Causality::Input {
                let mut inst = instance_in(&fmu, StepComplete);
                let st = inst.raw_set_real(&vr, &[f64::NAN]);
                expect_error(&inst, st, "must be finite", &var.name);
            }
            n += 1;
        }
        assert!(n > 0);
    }
}

// ---------------------------------------------------------------- time and steps

/// fmi2OK or fmi2Warning (LoadSharing warns while the muscles lack reserve).
fn stepped(status: fmi2Status) -> bool {
    status == fmi2OK || status == fmi2Warning
}

#[test]
fn bad_step_sizes_and_communication_points_are_refused() {
    for fmu in fmus() {
        for h in [0.0, -0.0, -H, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut inst = instance_in(&fmu, StepComplete);
            let st = inst.raw_do_step(0.0, h, fmi2True);
            expect_error(&inst, st, "communicationStepSize", &format!("h = {h}"));
        }
        for t in [0.1, -0.1, 1e-6, f64::NAN, f64::INFINITY] {
            let mut inst = instance_in(&fmu, StepComplete);
            let st = inst.raw_do_step(t, H, fmi2True);
            expect_error(
                &inst,
                st,
                "does not match the instance time",
                &format!("t = {t}"),
            );
        }
        // Within the tolerance (1e-9 relative) the point is accepted.
        let mut inst = instance_in(&fmu, StepComplete);
        assert!(stepped(inst.raw_do_step(0.0, H, fmi2True)));
        assert!(
            stepped(inst.raw_do_step(H + 1e-13, H, fmi2True)),
            "{}",
            messages(&inst)
        );
    }
}

#[test]
fn stepping_past_the_stop_time_is_discarded_and_terminates() {
    for fmu in fmus() {
        let mut inst = instance_in(&fmu, StepComplete);
        let vr = first_real(&fmu, Causality::Output);
        let mut before = [0.0];
        inst.raw_get_real(&[vr], &mut before);
        let st = inst.raw_do_step(0.0, STOP + 0.5, fmi2True);
        assert_eq!(st, fmi2Discard);
        assert!(messages(&inst).contains("past the stop time"));
        assert!(inst.get_boolean_status(fmi2Terminated).unwrap());
        let mut after = [0.0];
        inst.raw_get_real(&[vr], &mut after);
        assert_eq!(before[0].to_bits(), after[0].to_bits());
        // stepFailed: DoStep is illegal, Terminate legal.
        assert_eq!(inst.raw_do_step(0.0, H, fmi2True), fmi2Error);
        let mut inst = instance_in(&fmu, StepFailed);
        inst.terminate().unwrap();
        // Exactly to the stop time is fine.
        let mut inst = instance_in(&fmu, StepComplete);
        let st = inst.raw_do_step(0.0, STOP, fmi2True);
        assert!(
            matches!(st, fmi2OK | fmi2Warning),
            "{}: {st:?}: {}",
            model(&fmu),
            messages(&inst)
        );
    }
}

#[test]
fn bad_experiment_setups_are_refused() {
    for fmu in fmus() {
        for (tol_def, tol, start, stop_def, stop) in [
            (0, 0.0, f64::NAN, 0, 0.0),
            (0, 0.0, f64::INFINITY, 0, 0.0),
            (0, 0.0, 1.0, 1, 0.5),
            (0, 0.0, 0.0, 1, f64::NAN),
            (1, -1.0, 0.0, 0, 0.0),
            (1, f64::NAN, 0.0, 0, 0.0),
        ] {
            let mut inst = instance_in(&fmu, Instantiated);
            let st = inst.raw_setup_experiment(tol_def, tol, start, stop_def, stop);
            expect_error(
                &inst,
                st,
                "fmi2SetupExperiment",
                &format!("{tol} {start} {stop}"),
            );
        }
    }
}

// ---------------------------------------------------------------- instantiation

fn instantiate_log(
    fmu: &Fmu,
    name: Option<&str>,
    ty: fmi2Type,
    guid: Option<&str>,
    res: Option<&str>,
) -> Result<Instance, String> {
    fmu.instantiate_raw(name, ty, guid, res, false, false)
        .map_err(|e| common::log_messages(e.log()))
}

#[test]
fn instantiate_refuses_wrong_guid_type_and_name() {
    let all = fmus();
    for fmu in &all {
        let guid = fmu.model_description().guid.clone();
        let res = fmu.resource_uri().to_string();
        let other = all
            .iter()
            .find(|o| o.model_description().guid != guid)
            .unwrap();
        type Case<'a> = (&'a str, Option<&'a str>, fmi2Type, Option<String>, &'a str);
        let cases: [Case; 7] = [
            (
                "wrong GUID",
                Some("x"),
                fmi2CoSimulation,
                Some("{00000000-0000-0000-0000-000000000000}".into()),
                "matches no model",
            ),
            (
                "empty GUID",
                Some("x"),
                fmi2CoSimulation,
                Some(String::new()),
                "matches no model",
            ),
            (
                "NULL GUID",
                Some("x"),
                fmi2CoSimulation,
                None,
                "fmuGUID is NULL",
            ),
            (
                "ModelExchange",
                Some("x"),
                fmi2ModelExchange,
                Some(guid.clone()),
                "Co-Simulation only",
            ),
            (
                "fmuType 7",
                Some("x"),
                7,
                Some(guid.clone()),
                "not supported",
            ),
            (
                "NULL name",
                None,
                fmi2CoSimulation,
                Some(guid.clone()),
                "instanceName",
            ),
            (
                "empty name",
                Some(""),
                fmi2CoSimulation,
                Some(guid.clone()),
                "instanceName",
            ),
        ];
        for (what, name, ty, g, needle) in cases {
            let log = instantiate_log(fmu, name, ty, g.as_deref(), Some(&res))
                .err()
                .unwrap_or_else(|| panic!("{what}: instantiated"));
            assert!(log.contains(needle), "{what}: {log}");
        }
        // The other model's GUID makes the other model (one binary serves both).
        let inst = instantiate_log(
            fmu,
            Some("x"),
            fmi2CoSimulation,
            Some(&other.model_description().guid),
            Some(&res),
        )
        .unwrap();
        drop(inst);
        // NULL callback functions: NULL, no crash (nothing to log through).
        let c = unsafe {
            (fmu.functions().fmi2Instantiate)(
                c"x".as_ptr(),
                fmi2CoSimulation,
                c"g".as_ptr(),
                ptr::null(),
                ptr::null(),
                0,
                0,
            )
        };
        assert!(c.is_null());
        let g = std::ffi::CString::new(guid.clone()).unwrap();
        let c = unsafe {
            (fmu.functions().fmi2Instantiate)(
                c"x".as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                ptr::null(),
                ptr::null(),
                0,
                0,
            )
        };
        assert!(c.is_null(), "NULL callbacks must be refused");
    }
}

#[test]
fn null_or_malformed_resource_locations_are_survived_with_a_warning() {
    for fmu in fmus() {
        let guid = fmu.model_description().guid.clone();
        // NULL and "" mean "no resources": no warning.
        for res in [None, Some("")] {
            let mut inst =
                instantiate_log(&fmu, Some("x"), fmi2CoSimulation, Some(&guid), res).unwrap();
            assert!(
                inst.log_records().iter().all(|r| r.status == fmi2OK),
                "{res:?}"
            );
            full_cycle(&mut inst);
        }
        for res in [
            "not a uri",
            "http://example.com/r",
            "file://remotehost/x",
            "file:///tmp/%zz",
            "file:///%00x",
            "file:",
            "\u{7f}\u{1}",
        ] {
            let mut inst =
                instantiate_log(&fmu, Some("x"), fmi2CoSimulation, Some(&guid), Some(res))
                    .unwrap_or_else(|e| panic!("{res}: {e}"));
            let log = messages(&inst);
            assert!(
                log.contains("fmi2Warning") && log.contains("continuing without resources"),
                "{res}: {log}"
            );
            full_cycle(&mut inst);
        }
    }
}

fn full_cycle(inst: &mut Instance) {
    inst.setup_experiment(None, 0.0, Some(STOP)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    for k in 0..10 {
        inst.do_step(k as f64 * H, H, true).unwrap();
    }
    inst.terminate().unwrap();
}

#[test]
fn unknown_logging_category_is_a_warning_that_changes_nothing() {
    for fmu in fmus() {
        let mut inst = instance_in(&fmu, StepComplete);
        let err = inst.set_debug_logging(true, &["noSuchCategory"]).unwrap();
        assert_eq!(err, kafo_master::Status::Warning);
        let log = messages(&inst);
        assert!(
            log.contains("unknown log category 'noSuchCategory'"),
            "{log}"
        );
        // Still stepComplete (a warning is no error).
        assert!(stepped(inst.raw_do_step(0.0, H, fmi2True)));
        // Non-UTF-8 category: fmi2Error.
        let bad = [c"\xff\xfe".as_ptr()];
        let st =
            unsafe { (f!(inst).fmi2SetDebugLogging)(inst.component(), fmi2True, 1, bad.as_ptr()) };
        expect_error(&inst, st, "not UTF-8", "non-UTF-8 category");
        // Every declared category is accepted.
        let mut inst = instance_in(&fmu, StepComplete);
        let cats: Vec<String> = fmu
            .model_description()
            .log_categories
            .iter()
            .map(|c| c.name.clone())
            .collect();
        let refs: Vec<&str> = cats.iter().map(|s| s.as_str()).collect();
        assert_eq!(
            inst.set_debug_logging(true, &refs).unwrap(),
            kafo_master::Status::Ok
        );
    }
}

#[test]
fn log_messages_with_percent_signs_are_not_format_strings() {
    for fmu in fmus() {
        let mut inst = instance_in(&fmu, StepComplete);
        let _ = inst.set_debug_logging(true, &["%s%n%s%n"]);
        let log = messages(&inst);
        assert!(log.contains("'%s%n%s%n'"), "{log}");
    }
}

// ---------------------------------------------------------------- numerical faults

fn real_outputs(fmu: &Fmu) -> Vec<(String, u32)> {
    fmu.model_description()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|v| (v.name.clone(), v.value_reference))
        .collect()
}

fn read_outputs(inst: &mut Instance, outs: &[(String, u32)]) -> Vec<f64> {
    let vrs: Vec<u32> = outs.iter().map(|o| o.1).collect();
    let mut v = vec![0.0; vrs.len()];
    assert_eq!(inst.raw_get_real(&vrs, &mut v), fmi2OK);
    v
}

/// Steps until the FMU stops answering OK/Warning; every OK/Warning step must leave all
/// Real outputs finite, and a fault must be an fmi2Discard that keeps the last good outputs.
fn run_into_fault(fmu: &Fmu, inst: &mut Instance, steps: usize) -> Option<String> {
    let outs = real_outputs(fmu);
    let mut last = read_outputs(inst, &outs);
    for k in 0..steps {
        let st = inst.raw_do_step(k as f64 * H, H, fmi2True);
        let now = read_outputs(inst, &outs);
        match st {
            fmi2OK | fmi2Warning => {
                for (o, v) in outs.iter().zip(&now) {
                    assert!(
                        v.is_finite(),
                        "{}: step {k} returned {} with {} = {v}",
                        model(fmu),
                        status_name(st),
                        o.0
                    );
                }
                last = now;
            }
            fmi2Discard => {
                let log = messages(inst);
                for ((o, a), b) in outs.iter().zip(&last).zip(&now) {
                    assert!(
                        b.is_finite(),
                        "{}: after the discard {} = {b}",
                        model(fmu),
                        o.0
                    );
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "{}: {} changed by the failed step",
                        model(fmu),
                        o.0
                    );
                }
                // A defined state: stepFailed, time at the last good point.
                let t = inst.get_real_status(fmi2LastSuccessfulTime).unwrap();
                assert!((t - k as f64 * H).abs() < 1e-12, "{t}");
                assert!(inst.get_boolean_status(fmi2Terminated).is_ok());
                assert_eq!(inst.raw_do_step(k as f64 * H, H, fmi2True), fmi2Error);
                return Some(log);
            }
            other => panic!(
                "{}: step {k} returned {}: {}",
                model(fmu),
                status_name(other),
                messages(inst)
            ),
        }
    }
    None
}

#[test]
fn an_unstable_controller_is_discarded_with_finite_outputs() {
    let fmu = Fmu::open(common::kafo_fmu()).unwrap();
    let mut inst = fmu.instantiate("unstable", false, false).unwrap();
    inst.setup_experiment(None, 0.0, Some(10.0)).unwrap();
    inst.enter_initialization_mode().unwrap();
    // PI loop tau s^3 + s^2 + K kp s + K ki: unstable when kp < tau ki; here it grows like
    // e^(1000 t) until the model refuses it. (An unstable loop has no periodic orbit to
    // start on: start on the reference.)
    inst.set_boolean_by_name("controller.periodic_start", false)
        .unwrap();
    for (name, v) in [
        ("controller.kp", 0.0),
        ("controller.ki", 1e6),
        ("motor.time_constant", 0.1),
        ("motor.gain", 1e3),
    ] {
        inst.set_real_by_name(name, v).unwrap();
    }
    inst.exit_initialization_mode().unwrap();
    let log = run_into_fault(&fmu, &mut inst, 9000).expect("the loop diverges");
    eprintln!("{log}");
    assert!(log.contains("fmi2DoStep"), "{log}");
}

#[test]
fn a_huge_torque_demand_is_discarded_with_finite_outputs() {
    let fmu = Fmu::open(common::load_sharing_fmu()).unwrap();
    for (input, v) in [
        ("joint.torque[2]", 1e200),
        ("joint.angle[2]", 1e200),
        ("joint.velocity[1]", -1e300),
    ] {
        let mut inst = fmu.instantiate("huge", false, false).unwrap();
        inst.setup_experiment(None, 0.0, Some(10.0)).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        // A few good steps first, so that "the last good values" are not the initial ones.
        assert!(run_into_fault(&fmu, &mut inst, 3).is_none());
        inst.set_real_by_name(input, v).unwrap();
        let outs = real_outputs(&fmu);
        let before = read_outputs(&mut inst, &outs);
        let st = inst.raw_do_step(3.0 * H, H, fmi2True);
        let after = read_outputs(&mut inst, &outs);
        for ((o, a), b) in outs.iter().zip(&before).zip(&after) {
            assert!(
                b.is_finite(),
                "{input} = {v}: {} = {b} ({})",
                o.0,
                status_name(st)
            );
            if st == fmi2Discard {
                assert_eq!(a.to_bits(), b.to_bits(), "{input}: {}", o.0);
            }
        }
        assert!(
            stepped(st) || st == fmi2Discard,
            "{input}: {}",
            status_name(st)
        );
        eprintln!(
            "{input} = {v}: {} {}",
            status_name(st),
            messages(&inst).lines().last().unwrap_or("")
        );
    }
}
