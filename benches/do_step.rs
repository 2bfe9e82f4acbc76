//! fmi2DoStep of KafoOrthosis at a 1 ms communication step, called through the exported
//! C functions in-process (argument checks, state machine and model included).

use std::ffi::CString;
use std::ptr;

use criterion::{criterion_group, criterion_main, Criterion};
use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;
use kafo_fmu::fmu::slave::FmuModel;

fn do_step(c: &mut Criterion) {
    let guid = CString::new(KafoOrthosis::model_description().1.as_str()).unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    unsafe {
        let inst = fmi2Instantiate(
            c"bench".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &callbacks,
            fmi2False,
            fmi2False,
        );
        assert!(!inst.is_null());
        assert_eq!(
            fmi2SetupExperiment(inst, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            fmi2OK
        );
        assert_eq!(fmi2EnterInitializationMode(inst), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(inst), fmi2OK);
        let h = 1e-3;
        let mut k: u64 = 0;
        c.bench_function("KafoOrthosis fmi2DoStep h=1ms", |b| {
            b.iter(|| {
                let status = fmi2DoStep(inst, k as f64 * h, h, fmi2True);
                k += 1;
                std::hint::black_box(status)
            })
        });
        fmi2FreeInstance(inst);
    }
}

criterion_group!(benches, do_step);
criterion_main!(benches);
