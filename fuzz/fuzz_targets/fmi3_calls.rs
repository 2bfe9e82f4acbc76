//! Bytes → a sequence of FMI 3.0 calls with arguments against one instance (and the FMU
//! states it hands out), as fmi_calls does for FMI 2.0. Any sequence, however illegal,
//! must return a defined status and never crash, hang or leak.
#![no_main]

use std::ptr;

use libfuzzer_sys::fuzz_target;

use kafo_fmu::fmi3::exports::*;
use kafo_fmu::fmi3::types::*;

#[path = "common.rs"]
mod common;
#[path = "../../tests/common/in_process.rs"]
mod in_process;
use common::Bytes;

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let Some(which) = b.u8() else { return };
    let c = in_process::instantiate3(c"fuzz", &common::token(which), which & 0x80 != 0);
    let mut states: Vec<fmi3FMUState> = Vec::new();
    let mut t = 0.0f64;
    for _ in 0..200 {
        let Some(op) = b.u8() else { break };
        let vr = [u32::from(b.u8().unwrap_or(0))];
        let status = unsafe {
            match op % 20 {
                0 => {
                    let (stop, tol) = (b.f64().unwrap_or(1.0), b.f64().unwrap_or(1e-6));
                    fmi3EnterInitializationMode(c, op & 0x20 != 0, tol, 0.0, op & 0x40 != 0, stop)
                }
                1 => fmi3ExitInitializationMode(c),
                2 => {
                    let (h, skew) = b.step(op);
                    let s = in_process::do_step3(c, t + skew, h);
                    if s == fmi3OK || s == fmi3Warning {
                        t += h;
                    }
                    s
                }
                3 => fmi3SetFloat64(c, vr.as_ptr(), 1, [b.f64().unwrap_or(0.0)].as_ptr(), 1),
                4 => {
                    // nValues may be wrong on purpose.
                    let mut v = [0.0; 2];
                    fmi3GetFloat64(c, vr.as_ptr(), 1, v.as_mut_ptr(), usize::from(op & 1) + 1)
                }
                5 => fmi3SetInt32(
                    c,
                    vr.as_ptr(),
                    1,
                    [i32::from(b.u8().unwrap_or(0)) - 2].as_ptr(),
                    1,
                ),
                6 => {
                    let v = [b.u8().unwrap_or(0)];
                    fmi3SetBoolean(c, vr.as_ptr(), 1, v.as_ptr() as *const bool, 1)
                }
                7 => {
                    let mut v = [ptr::null()];
                    fmi3GetString(c, vr.as_ptr(), 1, v.as_mut_ptr(), 1)
                }
                8 => {
                    let mut v = [0u64];
                    fmi3GetUInt64(c, vr.as_ptr(), 1, v.as_mut_ptr(), 1)
                }
                9 => fmi3Terminate(c),
                10 => {
                    t = 0.0;
                    fmi3Reset(c)
                }
                11 => {
                    let mut s: fmi3FMUState = ptr::null_mut();
                    let st = fmi3GetFMUState(c, &mut s);
                    if !s.is_null() {
                        states.push(s);
                    }
                    st
                }
                12 => match states.get(usize::from(vr[0] as u8)) {
                    Some(&s) => fmi3SetFMUState(c, s),
                    None => fmi3SetFMUState(c, ptr::null_mut()),
                },
                13 => {
                    let Some(&s) = states.last() else { continue };
                    common::serialize_corrupt_deserialize(
                        fmi3OK,
                        |size| fmi3SerializedFMUStateSize(c, s, size),
                        |buf| fmi3SerializeFMUState(c, s, buf.as_mut_ptr(), buf.len()),
                        || Some(vr[0] as u8),
                        |buf| {
                            let mut d: fmi3FMUState = ptr::null_mut();
                            let st = fmi3DeserializeFMUState(c, buf.as_ptr(), buf.len(), &mut d);
                            if !d.is_null() {
                                states.push(d);
                            }
                            st
                        },
                    )
                }
                14 => match states.pop() {
                    Some(mut s) => fmi3FreeFMUState(c, &mut s),
                    None => fmi3FreeFMUState(c, ptr::null_mut()),
                },
                15 => {
                    let cat = [c"logAll".as_ptr(), c"nope".as_ptr()];
                    fmi3SetDebugLogging(c, true, usize::from(vr[0] as u8 % 3), cat.as_ptr())
                }
                16 => fmi3EnterEventMode(c),
                17 => fmi3EnterConfigurationMode(c),
                18 => {
                    let (mut e, mut term, mut early) = (false, false, false);
                    fmi3DoStep(
                        c,
                        t,
                        1e-3,
                        false,
                        &mut e,
                        &mut term,
                        &mut early,
                        ptr::null_mut(),
                    )
                }
                _ => fmi3EnterStepMode(c),
            }
        };
        assert!(
            (fmi3OK..=fmi3Fatal).contains(&status),
            "status {status} out of range"
        );
    }
    unsafe {
        for mut s in states.drain(..) {
            let _ = fmi3FreeFMUState(c, &mut s);
        }
        fmi3FreeInstance(c);
    }
});
