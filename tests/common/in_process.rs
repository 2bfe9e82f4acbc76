//! Raw FMI setup of this crate's exported C functions, called in-process: instantiate,
//! set up, initialize, step — the sequence the tests, benches, examples and fuzz targets
//! that bypass the Rust master all start with — and the process's resident memory.
//!
//! It depends on kafo-fmu alone, so that every target can include it by path
//! (`#[path = "../tests/common/in_process.rs"] mod in_process;`): benches, examples and
//! the fuzz crate cannot use `tests/common/mod.rs`, which needs kafo-master and the
//! test-only CARGO_TARGET_TMPDIR.
#![allow(dead_code)]

use std::ffi::{CStr, CString};
use std::ptr;

use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmi3::exports::*;
use kafo_fmu::fmi3::types::*;
use kafo_fmu::fmu::slave::FmuModel;

/// No logger, default memory management, no step-finished callback.
pub const NO_CALLBACKS: fmi2CallbackFunctions = fmi2CallbackFunctions {
    logger: None,
    allocateMemory: None,
    freeMemory: None,
    stepFinished: None,
    componentEnvironment: ptr::null_mut(),
};

/// The GUID of model `M` (the FMI 2.0 instantiation check), as fmi2Instantiate takes it.
pub fn guid<M: FmuModel>() -> CString {
    CString::new(M::model_description().1.as_str()).expect("GUIDs have no NUL")
}

/// A Co-Simulation instance named `name` of the model with `guid`, without callbacks,
/// invisible, logging off; panics if it is refused.
pub fn instantiate(name: &CStr, guid: &CStr) -> fmi2Component {
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &NO_CALLBACKS,
            fmi2False,
            fmi2False,
        )
    };
    assert!(!c.is_null(), "fmi2Instantiate refused {name:?}");
    c
}

/// [`instantiate`], then initialized at t = 0 without tolerance or stop time:
/// fmi2SetupExperiment, fmi2EnterInitializationMode, `in_init` (to set parameters and
/// inputs in initialization mode), fmi2ExitInitializationMode (which may warn).
pub fn initialized(name: &CStr, guid: &CStr, in_init: impl FnOnce(fmi2Component)) -> fmi2Component {
    let c = instantiate(name, guid);
    unsafe {
        assert_eq!(
            fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            fmi2OK
        );
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        in_init(c);
        let status = fmi2ExitInitializationMode(c);
        assert!(
            status <= fmi2Warning,
            "fmi2ExitInitializationMode: {status}"
        );
    }
    c
}

/// An FMI 3.0 Co-Simulation instance named `name` with `token`, without callbacks,
/// event mode or early return; panics if it is refused.
pub fn instantiate3(name: &CStr, token: &CStr, logging_on: bool) -> fmi3Instance {
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            logging_on,
            false,
            false,
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            None,
        )
    };
    assert!(!c.is_null(), "fmi3InstantiateCoSimulation refused {name:?}");
    c
}

/// fmi3DoStep from `t` over `h`, no event handling; its status (the out-arguments are
/// not needed by the callers).
///
/// # Safety
/// `c` is a live instance of this crate's FMU.
pub unsafe fn do_step3(c: fmi3Instance, t: f64, h: f64) -> fmi3Status {
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    fmi3DoStep(
        c,
        t,
        h,
        true,
        &mut event,
        &mut terminate,
        &mut early,
        &mut last,
    )
}

/// Resident set size of this process in KiB (Linux /proc/self/statm, 4 KiB pages).
pub fn rss_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("Linux /proc/self/statm");
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|p| p.parse().ok())
        .expect("resident pages in /proc/self/statm");
    pages * 4
}
