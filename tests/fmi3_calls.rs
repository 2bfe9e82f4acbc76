//! The FMI 3.0 C functions called directly (as a C master would, including a careless or
//! hostile one): the life cycle and doStep's out-arguments, FMU states, the refusals with
//! their logged reasons, argument checks and the state machine. Nothing here may crash.

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr;
use std::sync::Mutex;

use kafo_fmu::fmi3::exports::*;
use kafo_fmu::fmi3::types::*;
use kafo_fmu::fmu::model_description::TIME_VALUE_REFERENCE;

const KNEE_ANGLE: u32 = 40;
const MISE: u32 = 45;
const KP: u32 = 0;
const USE_VOLTAGE_LIMIT: u32 = 4;
const TRIAL_FILE: u32 = 78;

/// What the FMU logged: (status, category, message).
type Log = Mutex<Vec<(fmi3Status, String, String)>>;

unsafe extern "C" fn logger(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    cat: fmi3String,
    msg: fmi3String,
) {
    let log = &*(env as *const Log);
    let s = |p: fmi3String| CStr::from_ptr(p).to_string_lossy().into_owned();
    log.lock().unwrap().push((status, s(cat), s(msg)));
}

fn token(model: &str) -> CString {
    let e = kafo_fmu::fmu::registry()
        .into_iter()
        .find(|e| e.model_identifier == model)
        .unwrap();
    CString::new((e.token)()).unwrap()
}

/// An instance with its log; freed on drop.
struct Fmu {
    c: fmi3Instance,
    log: Box<Log>,
}

impl Fmu {
    fn try_new(event_mode: bool, token: &CStr) -> (Option<Fmu>, Vec<String>) {
        let log: Box<Log> = Box::default();
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                c"test".as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                false,
                event_mode,
                false,
                ptr::null(),
                0,
                &*log as *const Log as *mut c_void,
                Some(logger),
                None,
            )
        };
        let messages = log.lock().unwrap().iter().map(|m| m.2.clone()).collect();
        ((!c.is_null()).then_some(Fmu { c, log }), messages)
    }
    fn new(model: &str) -> Fmu {
        Fmu::try_new(false, &token(model)).0.expect("instantiate")
    }
    fn last(&self) -> String {
        self.log
            .lock()
            .unwrap()
            .last()
            .map(|m| m.2.clone())
            .unwrap_or_default()
    }
    fn init(&self, stop: f64) {
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(self.c, false, 0.0, 0.0, true, stop),
                fmi3OK
            );
            assert_eq!(
                fmi3ExitInitializationMode(self.c),
                fmi3OK,
                "{}",
                self.last()
            );
        }
    }
    fn f64(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        assert_eq!(
            unsafe { fmi3GetFloat64(self.c, &vr, 1, &mut v, 1) },
            fmi3OK,
            "{}",
            self.last()
        );
        v
    }
    /// One step: (status, eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime).
    fn step(&self, t: f64, h: f64) -> (fmi3Status, bool, bool, bool, f64) {
        let (mut ev, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        let s = unsafe {
            fmi3DoStep(
                self.c, t, h, false, &mut ev, &mut term, &mut early, &mut last,
            )
        };
        (s, ev, term, early, last)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi3FreeInstance(self.c) }
    }
}

#[test]
fn a_cycle_with_do_step_out_arguments_and_the_stop_time() {
    let f = Fmu::new("KafoOrthosis");
    f.init(0.01);
    assert_eq!(f.f64(TIME_VALUE_REFERENCE), 0.0);
    for k in 0..10 {
        let t = k as f64 * 1e-3;
        let (s, ev, term, early, last) = f.step(t, 1e-3);
        assert_eq!(
            (s, ev, term, early),
            (fmi3OK, false, false, false),
            "{}",
            f.last()
        );
        assert_eq!(last, t + 1e-3);
        assert_eq!(f.f64(TIME_VALUE_REFERENCE), t + 1e-3);
    }
    assert!(f.f64(KNEE_ANGLE).is_finite() && f.f64(MISE) > 0.0);
    // Past the stop time: Discard, terminateSimulation, the time stays.
    let (s, _, term, early, last) = f.step(0.01, 1e-3);
    assert_eq!((s, term, early), (fmi3Discard, true, false));
    assert!((last - 0.01).abs() < 1e-15, "{last}");
    assert!(f.last().contains("past the stop time"), "{}", f.last());
    // Step Discarded allows getters and fmi3Terminate, not another step.
    assert!(f.f64(KNEE_ANGLE).is_finite());
    assert_eq!(f.step(0.01, 1e-3).0, fmi3Error);
    assert!(f.last().contains("illegal call in state"), "{}", f.last());
}

#[test]
fn fmu_state_round_trip_and_serialization_into_another_instance() {
    let a = Fmu::new("KafoOrthosis");
    a.init(1.0);
    for k in 0..50 {
        assert_eq!(a.step(k as f64 * 1e-3, 1e-3).0, fmi3OK);
    }
    let mut state: fmi3FMUState = ptr::null_mut();
    assert_eq!(unsafe { fmi3GetFMUState(a.c, &mut state) }, fmi3OK);
    let run = |f: &Fmu, from: usize| -> Vec<f64> {
        (from..from + 30)
            .map(|k| {
                assert_eq!(f.step(k as f64 * 1e-3, 1e-3).0, fmi3OK, "{}", f.last());
                f.f64(KNEE_ANGLE)
            })
            .collect()
    };
    let first = run(&a, 50);
    assert_eq!(unsafe { fmi3SetFMUState(a.c, state) }, fmi3OK);
    assert_eq!(a.f64(TIME_VALUE_REFERENCE), 0.05);
    assert_eq!(
        run(&a, 50),
        first,
        "the restored state continues bit for bit"
    );
    // Serialized, then deserialized into a fresh instance of the same model.
    let mut size = 0usize;
    assert_eq!(
        unsafe { fmi3SerializedFMUStateSize(a.c, state, &mut size) },
        fmi3OK
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { fmi3SerializeFMUState(a.c, state, bytes.as_mut_ptr(), size - 1) },
        fmi3Error
    );
    assert!(a.last().contains("the buffer holds"), "{}", a.last());
    let b = Fmu::new("KafoOrthosis");
    let src = Fmu::new("KafoOrthosis");
    src.init(1.0);
    for k in 0..50 {
        assert_eq!(src.step(k as f64 * 1e-3, 1e-3).0, fmi3OK);
    }
    let mut s2: fmi3FMUState = ptr::null_mut();
    unsafe {
        assert_eq!(fmi3GetFMUState(src.c, &mut s2), fmi3OK);
        assert_eq!(
            fmi3SerializeFMUState(src.c, s2, bytes.as_mut_ptr(), size),
            fmi3OK
        );
        let mut into: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(b.c, bytes.as_ptr(), size, &mut into),
            fmi3OK
        );
        assert_eq!(fmi3SetFMUState(b.c, into), fmi3OK, "{}", b.last());
        assert_eq!(fmi3FreeFMUState(b.c, &mut into), fmi3OK);
        assert!(into.is_null());
        // A state of another instance is refused, never dereferenced.
        assert_eq!(fmi3SetFMUState(b.c, s2), fmi3Error);
        assert!(
            b.last().contains("not made by this instance"),
            "{}",
            b.last()
        );
    }
    let b = {
        drop(b);
        let b = Fmu::new("KafoOrthosis");
        let mut into: fmi3FMUState = ptr::null_mut();
        unsafe {
            assert_eq!(
                fmi3DeserializeFMUState(b.c, bytes.as_ptr(), size, &mut into),
                fmi3OK
            );
            assert_eq!(fmi3SetFMUState(b.c, into), fmi3OK);
        }
        b
    };
    assert_eq!(
        run(&b, 50),
        run(&src, 50),
        "deserialized state continues bit for bit"
    );
    // Garbage bytes make no state.
    let mut none: fmi3FMUState = ptr::null_mut();
    let junk = [7u8; 40];
    assert_eq!(
        unsafe { fmi3DeserializeFMUState(b.c, junk.as_ptr(), junk.len(), &mut none) },
        fmi3Error
    );
    assert!(none.is_null());
}

#[test]
fn instantiation_refuses_what_the_fmu_does_not_provide_with_a_reason() {
    let (f, log) = Fmu::try_new(true, &token("KafoOrthosis"));
    assert!(f.is_none());
    assert!(
        log.iter()
            .any(|m| m.contains("eventModeUsed") && m.contains("hasEventMode is false")),
        "{log:?}"
    );
    let (f, log) = Fmu::try_new(false, c"{not-a-token}");
    assert!(f.is_none());
    assert!(
        log.iter()
            .any(|m| m.contains("matches no model") && m.contains("KafoOrthosis {")),
        "{log:?}"
    );
    let (f, log) = Fmu::try_new(false, &token("LoadSharing"));
    assert!(f.is_some(), "{log:?}"); // the token picks the model
    let log: Box<Log> = Box::default();
    let env = &*log as *const Log as *mut c_void;
    unsafe {
        let t = token("KafoOrthosis");
        let me = fmi3InstantiateModelExchange(
            c"me".as_ptr(),
            t.as_ptr(),
            ptr::null(),
            false,
            false,
            env,
            Some(logger),
        );
        let se = fmi3InstantiateScheduledExecution(
            c"se".as_ptr(),
            t.as_ptr(),
            ptr::null(),
            false,
            false,
            env,
            Some(logger),
            None,
            None,
            None,
        );
        // Co-Simulation with intermediate variables, without a name, without a token.
        let vr = 0u32;
        let refused: [(*const c_char, *const c_char, &[u32], fmi3LogMessageCallback); 3] = [
            (c"x".as_ptr(), t.as_ptr(), &[vr], Some(logger)),
            (ptr::null(), t.as_ptr(), &[], Some(logger)),
            (c"y".as_ptr(), ptr::null(), &[], None),
        ];
        let co_simulation = refused.map(|(name, token, required, log_message)| {
            fmi3InstantiateCoSimulation(
                name,
                token,
                ptr::null(),
                false,
                false,
                false,
                false,
                if required.is_empty() {
                    ptr::null()
                } else {
                    required.as_ptr()
                },
                required.len(),
                env,
                log_message,
                None,
            )
        });
        assert!(me.is_null() && se.is_null() && co_simulation.iter().all(|c| c.is_null()));
    }
    let log: Vec<String> = log.lock().unwrap().iter().map(|m| m.2.clone()).collect();
    for want in [
        "fmi3InstantiateModelExchange: this FMU provides Co-Simulation only",
        "fmi3InstantiateScheduledExecution: this FMU provides Co-Simulation only",
        "required intermediate variables",
        "instanceName must be a non-empty string",
    ] {
        assert!(
            log.iter().any(|m| m.contains(want)),
            "{want} not in {log:?}"
        );
    }
    assert_eq!(log.len(), 4, "{log:?}");
    assert_eq!(unsafe { CStr::from_ptr(fmi3GetVersion()) }, c"3.0");
}

#[test]
fn argument_checks_log_the_reason_and_set_nothing() {
    let f = Fmu::new("KafoOrthosis");
    let mut v = [0.0f64; 2];
    let vrs = [KP, KNEE_ANGLE];
    unsafe {
        // nValues must count the scalars.
        assert_eq!(
            fmi3SetFloat64(f.c, vrs.as_ptr(), 1, [3.0].as_ptr(), 2),
            fmi3Error
        );
        assert!(f.last().contains("nValues = 2"), "{}", f.last());
        assert_eq!(fmi3Reset(f.c), fmi3OK);
        // An output cannot be set; nothing of the batch is.
        assert_eq!(
            fmi3SetFloat64(f.c, vrs.as_ptr(), 2, [3.0, 1.0].as_ptr(), 2),
            fmi3Error
        );
        assert!(f.last().contains("nothing was set"), "{}", f.last());
        assert_eq!(fmi3Reset(f.c), fmi3OK);
        assert_eq!(
            fmi3SetFloat64(f.c, &TIME_VALUE_REFERENCE, 1, [3.0].as_ptr(), 1),
            fmi3Error
        );
        assert!(f.last().contains("independent variable"), "{}", f.last());
        assert_eq!(fmi3Reset(f.c), fmi3OK);
        // Types no variable has: the reason names the variable's own type.
        let mut i8s = [0i8; 1];
        assert_eq!(
            fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0),
            fmi3OK
        );
        assert_eq!(fmi3GetInt8(f.c, ptr::null(), 0, ptr::null_mut(), 0), fmi3OK);
        assert_eq!(fmi3GetInt8(f.c, &KP, 1, i8s.as_mut_ptr(), 1), fmi3Error);
        assert!(
            f.last()
                .contains("'controller.kp') is a Float64 variable, not Int8"),
            "{}",
            f.last()
        );
        assert_eq!(fmi3Reset(f.c), fmi3OK);
        assert_eq!(
            fmi3GetInt8(f.c, ptr::null(), 0, ptr::null_mut(), 0),
            fmi3Error,
            "getters need a started instance"
        );
        assert_eq!(fmi3Reset(f.c), fmi3OK);
        // A C bool array with a byte that is neither 0 nor 1.
        let odd: [u8; 1] = [2];
        assert_eq!(
            fmi3SetBoolean(f.c, &USE_VOLTAGE_LIMIT, 1, odd.as_ptr() as *const bool, 1),
            fmi3OK
        );
        assert_eq!(fmi3SetFloat64(f.c, &KP, 1, [21.0].as_ptr(), 1), fmi3OK);
        let name = c"none.csv";
        let p: *const c_char = name.as_ptr();
        assert_eq!(fmi3SetString(f.c, &TRIAL_FILE, 1, &p, 1), fmi3OK);
        assert_eq!(
            fmi3SetString(f.c, &TRIAL_FILE, 1, [c"".as_ptr()].as_ptr(), 1),
            fmi3OK
        );
        // Wrong states.
        assert_eq!(f.step(0.0, 1e-3).0, fmi3Error);
        assert!(
            f.last().contains("illegal call in state instantiated"),
            "{}",
            f.last()
        );
        assert_eq!(fmi3Reset(f.c), fmi3OK);
        f.init(1.0);
        assert_eq!(
            fmi3GetFloat64(f.c, vrs.as_ptr(), 2, v.as_mut_ptr(), 2),
            fmi3OK
        );
        assert_eq!(v[0], 15.0, "reset restores the start values");
        let mut b = [false; 1];
        assert_eq!(
            fmi3GetBoolean(f.c, &USE_VOLTAGE_LIMIT, 1, b.as_mut_ptr(), 1),
            fmi3OK
        );
        // NULL out-arguments of fmi3DoStep.
        let (mut e, mut t, mut r) = (false, false, false);
        assert_eq!(
            fmi3DoStep(
                f.c,
                0.0,
                1e-3,
                false,
                &mut e,
                &mut t,
                &mut r,
                ptr::null_mut()
            ),
            fmi3Error
        );
        assert!(f.last().contains("must not be NULL"), "{}", f.last());
        // The error state refuses steps until fmi3Reset.
        assert_eq!(f.step(0.0, 1e-3).0, fmi3Error);
        assert!(
            f.last().contains("illegal call in state error"),
            "{}",
            f.last()
        );
        // NULL and foreign instances: Error, no crash.
        assert_eq!(fmi3Terminate(ptr::null_mut()), fmi3Error);
        let mut not_an_instance = [0u64; 64];
        assert_eq!(
            fmi3Reset(not_an_instance.as_mut_ptr() as fmi3Instance),
            fmi3Error
        );
        fmi3FreeInstance(ptr::null_mut());
    }
}

#[test]
fn every_function_of_an_absent_capability_returns_error_with_the_reason() {
    type Call = (&'static str, unsafe fn(fmi3Instance) -> fmi3Status);
    let calls: [Call; 26] = [
        ("fmi3EnterEventMode", |c| unsafe { fmi3EnterEventMode(c) }),
        ("fmi3EnterStepMode", |c| unsafe { fmi3EnterStepMode(c) }),
        ("fmi3EnterConfigurationMode", |c| unsafe {
            fmi3EnterConfigurationMode(c)
        }),
        ("fmi3ExitConfigurationMode", |c| unsafe {
            fmi3ExitConfigurationMode(c)
        }),
        ("fmi3EvaluateDiscreteStates", |c| unsafe {
            fmi3EvaluateDiscreteStates(c)
        }),
        ("fmi3UpdateDiscreteStates", |c| unsafe {
            let (mut a, mut b, mut d, mut e, mut f, mut t) =
                (false, false, false, false, false, 0.0);
            fmi3UpdateDiscreteStates(c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut t)
        }),
        ("fmi3EnterContinuousTimeMode", |c| unsafe {
            fmi3EnterContinuousTimeMode(c)
        }),
        ("fmi3CompletedIntegratorStep", |c| unsafe {
            let (mut a, mut b) = (false, false);
            fmi3CompletedIntegratorStep(c, false, &mut a, &mut b)
        }),
        ("fmi3SetTime", |c| unsafe { fmi3SetTime(c, 0.0) }),
        ("fmi3SetContinuousStates", |c| unsafe {
            fmi3SetContinuousStates(c, ptr::null(), 0)
        }),
        ("fmi3GetContinuousStateDerivatives", |c| unsafe {
            fmi3GetContinuousStateDerivatives(c, ptr::null_mut(), 0)
        }),
        ("fmi3GetEventIndicators", |c| unsafe {
            fmi3GetEventIndicators(c, ptr::null_mut(), 0)
        }),
        ("fmi3GetContinuousStates", |c| unsafe {
            fmi3GetContinuousStates(c, ptr::null_mut(), 0)
        }),
        ("fmi3GetNominalsOfContinuousStates", |c| unsafe {
            fmi3GetNominalsOfContinuousStates(c, ptr::null_mut(), 0)
        }),
        ("fmi3GetNumberOfEventIndicators", |c| unsafe {
            fmi3GetNumberOfEventIndicators(c, &mut 0)
        }),
        ("fmi3GetNumberOfContinuousStates", |c| unsafe {
            fmi3GetNumberOfContinuousStates(c, &mut 0)
        }),
        ("fmi3GetDirectionalDerivative", |c| unsafe {
            fmi3GetDirectionalDerivative(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null_mut(),
                0,
            )
        }),
        ("fmi3GetAdjointDerivative", |c| unsafe {
            fmi3GetAdjointDerivative(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null_mut(),
                0,
            )
        }),
        ("fmi3GetOutputDerivatives", |c| unsafe {
            fmi3GetOutputDerivatives(c, ptr::null(), 0, ptr::null(), ptr::null_mut(), 0)
        }),
        ("fmi3GetNumberOfVariableDependencies", |c| unsafe {
            fmi3GetNumberOfVariableDependencies(c, 0, &mut 0)
        }),
        ("fmi3GetVariableDependencies", |c| unsafe {
            fmi3GetVariableDependencies(
                c,
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                0,
            )
        }),
        ("fmi3GetIntervalDecimal", |c| unsafe {
            fmi3GetIntervalDecimal(c, ptr::null(), 0, ptr::null_mut(), ptr::null_mut())
        }),
        ("fmi3GetShiftDecimal", |c| unsafe {
            fmi3GetShiftDecimal(c, ptr::null(), 0, ptr::null_mut())
        }),
        ("fmi3SetIntervalFraction", |c| unsafe {
            fmi3SetIntervalFraction(c, ptr::null(), 0, ptr::null(), ptr::null())
        }),
        ("fmi3SetShiftFraction", |c| unsafe {
            fmi3SetShiftFraction(c, ptr::null(), 0, ptr::null(), ptr::null())
        }),
        ("fmi3ActivateModelPartition", |c| unsafe {
            fmi3ActivateModelPartition(c, 0, 0.0)
        }),
    ];
    for (name, call) in calls {
        let f = Fmu::new("LoadSharing");
        f.init(1.0);
        assert_eq!(unsafe { call(f.c) }, fmi3Error, "{name}");
        let last = f.last();
        assert!(
            last.starts_with(&format!("{name}: not supported: ")),
            "{name}: {last}"
        );
        // The error state: a step is refused, fmi3Reset recovers.
        assert_eq!(f.step(0.0, 1e-3).0, fmi3Error);
        assert_eq!(unsafe { fmi3Reset(f.c) }, fmi3OK);
        f.init(1.0);
        assert_eq!(f.step(0.0, 1e-3).0, fmi3OK, "{name}: {}", f.last());
    }
}
