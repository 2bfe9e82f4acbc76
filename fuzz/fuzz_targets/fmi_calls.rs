//! Bytes → a sequence of FMI calls with arguments against one instance (and the FMU states
//! it hands out). Any sequence, however illegal, must return a defined status and never
//! crash, hang or leak.
#![no_main]

use libfuzzer_sys::fuzz_target;

use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;

#[path = "common.rs"]
mod common;
#[path = "../../tests/common/in_process.rs"]
mod in_process;

use common::Bytes;

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let Some(which) = b.u8() else { return };
    let c = in_process::instantiate(c"fuzz", &common::guid(which));
    let mut states: Vec<fmi2FMUstate> = Vec::new();
    let mut t = 0.0f64;
    let mut calls = 0;
    while let Some(op) = b.u8() {
        calls += 1;
        if calls > 200 {
            break;
        }
        let status = unsafe {
            match op % 18 {
                0 => {
                    let (stop, tol) = (b.f64().unwrap_or(1.0), b.f64().unwrap_or(1e-6));
                    fmi2SetupExperiment(c, fmi2True, tol, 0.0, i32::from(op & 0x20 != 0), stop)
                }
                1 => fmi2EnterInitializationMode(c),
                2 => fmi2ExitInitializationMode(c),
                3 => {
                    let (h, skew) = b.step(op);
                    let s = fmi2DoStep(c, t + skew, h, fmi2True);
                    if s == fmi2OK || s == fmi2Warning {
                        t += h;
                    }
                    s
                }
                4 => {
                    let vr = [u32::from(b.u8().unwrap_or(0))];
                    let v = [b.f64().unwrap_or(0.0)];
                    fmi2SetReal(c, vr.as_ptr(), 1, v.as_ptr())
                }
                5 => {
                    let vr = [u32::from(b.u8().unwrap_or(0))];
                    let mut v = [0.0];
                    fmi2GetReal(c, vr.as_ptr(), 1, v.as_mut_ptr())
                }
                6 => {
                    let vr = [u32::from(b.u8().unwrap_or(0))];
                    let v = [i32::from(b.u8().unwrap_or(0)) - 2];
                    fmi2SetInteger(c, vr.as_ptr(), 1, v.as_ptr())
                }
                7 => {
                    let vr = [u32::from(b.u8().unwrap_or(0))];
                    let v = [i32::from(b.u8().unwrap_or(0))];
                    fmi2SetBoolean(c, vr.as_ptr(), 1, v.as_ptr())
                }
                8 => {
                    let vr = [u32::from(b.u8().unwrap_or(0))];
                    let mut v = [std::ptr::null()];
                    fmi2GetString(c, vr.as_ptr(), 1, v.as_mut_ptr())
                }
                9 => fmi2Terminate(c),
                10 => {
                    t = 0.0;
                    fmi2Reset(c)
                }
                11 => {
                    let mut s: fmi2FMUstate = std::ptr::null_mut();
                    let st = fmi2GetFMUstate(c, &mut s);
                    if !s.is_null() {
                        states.push(s);
                    }
                    st
                }
                12 => match states.get(usize::from(b.u8().unwrap_or(0))) {
                    Some(&s) => fmi2SetFMUstate(c, s),
                    None => fmi2SetFMUstate(c, std::ptr::null_mut()),
                },
                13 => {
                    let Some(&s) = states.last() else { continue };
                    common::serialize_corrupt_deserialize(
                        fmi2OK,
                        |size| fmi2SerializedFMUstateSize(c, s, size),
                        |buf| fmi2SerializeFMUstate(c, s, buf.as_mut_ptr().cast(), buf.len()),
                        || b.u8(),
                        |buf| {
                            let mut d: fmi2FMUstate = std::ptr::null_mut();
                            let st =
                                fmi2DeSerializeFMUstate(c, buf.as_ptr().cast(), buf.len(), &mut d);
                            if !d.is_null() {
                                states.push(d);
                            }
                            st
                        },
                    )
                }
                14 => match states.pop() {
                    Some(mut s) => fmi2FreeFMUstate(c, &mut s),
                    None => fmi2FreeFMUstate(c, std::ptr::null_mut()),
                },
                15 => {
                    let cat = [c"logAll".as_ptr(), c"nope".as_ptr()];
                    fmi2SetDebugLogging(
                        c,
                        fmi2True,
                        usize::from(b.u8().unwrap_or(0) % 3),
                        cat.as_ptr(),
                    )
                }
                16 => {
                    let mut v = 0;
                    fmi2GetBooleanStatus(c, i32::from(b.u8().unwrap_or(0) % 5), &mut v)
                }
                _ => {
                    let mut v = 0.0;
                    fmi2GetRealStatus(c, i32::from(b.u8().unwrap_or(0) % 5), &mut v)
                }
            }
        };
        assert!(common::valid(status), "status {status} out of range");
    }
    unsafe {
        for mut s in states.drain(..) {
            let _ = fmi2FreeFMUstate(c, &mut s);
        }
        fmi2FreeInstance(c);
    }
});
