//! Bytes → fmi2DeSerializeFMUstate of an initialized instance. Anything but a state this
//! FMU serialized must be refused with fmi2Error; an accepted one must restore and step.
#![no_main]

use libfuzzer_sys::fuzz_target;

use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;

#[path = "common.rs"]
mod common;
#[path = "../../tests/common/in_process.rs"]
mod in_process;

fuzz_target!(|data: &[u8]| {
    let which = data.first().copied().unwrap_or(0);
    let c = in_process::initialized(c"fuzz", &common::guid(which), |_| {});
    unsafe {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = fmi2DeSerializeFMUstate(c, data.as_ptr().cast(), data.len(), &mut s);
        assert!(common::valid(st));
        if st == fmi2OK {
            assert!(!s.is_null());
            assert_eq!(fmi2SetFMUstate(c, s), fmi2OK);
            let mut t = 0.0;
            let _ = fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut t);
            let step = fmi2DoStep(c, t, 1e-3, fmi2True);
            assert!(common::valid(step));
            assert_eq!(fmi2FreeFMUstate(c, &mut s), fmi2OK);
        }
        fmi2FreeInstance(c);
    }
});
