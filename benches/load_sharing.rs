//! fmi2DoStep of LoadSharing at a 1 ms communication step, called through the exported C
//! functions in-process (argument checks, state machine and model included), driven by
//! Winter's stride: per step the nine inputs are set (fmi2SetReal re-shares the frame with
//! them) and the step advances the muscles and shares again.

use std::ffi::CString;
use std::ptr;

use criterion::{criterion_group, criterion_main, Criterion};
use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::load_sharing::LoadSharing;
use kafo_fmu::fmu::slave::FmuModel;
use kafo_fmu::model::gait::GaitTrajectory;
use kafo_fmu::model::mechanics::inverse_dynamics::joint_torques;
use kafo_fmu::model::mechanics::segments::BodyParameters;

const CYCLE: f64 = 0.987;
const STEPS: usize = 987;
const H: f64 = 1e-3;

fn gait_inputs() -> Vec<[f64; 9]> {
    let gait = GaitTrajectory::winter();
    let body = BodyParameters::default();
    (0..STEPS)
        .map(|k| {
            let t = k as f64 * H;
            let s = gait.sample(t, CYCLE);
            let [th, tk, ta] = joint_torques(&gait, &body, t, CYCLE, None).torques();
            [
                s.hip.q, s.knee.q, s.ankle.q, s.hip.dq, s.knee.dq, s.ankle.dq, th, tk, ta,
            ]
        })
        .collect()
}

fn do_step(c: &mut Criterion) {
    let guid = CString::new(LoadSharing::model_description().1.as_str()).unwrap();
    let table = LoadSharing::table();
    let vrs: Vec<u32> = [
        "joint.angle[1]",
        "joint.angle[2]",
        "joint.angle[3]",
        "joint.velocity[1]",
        "joint.velocity[2]",
        "joint.velocity[3]",
        "joint.torque[1]",
        "joint.torque[2]",
        "joint.torque[3]",
    ]
    .iter()
    .map(|n| table.by_name(n).unwrap().0)
    .collect();
    let inputs = gait_inputs();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    for (name, solver) in [("structured", 1), ("clarabel", 2)] {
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
            let svr = table.by_name("sharing.solver").unwrap().0;
            assert_eq!(fmi2SetInteger(inst, &svr, 1, &solver), fmi2OK);
            assert_eq!(
                fmi2SetReal(inst, vrs.as_ptr(), 9, inputs[0].as_ptr()),
                fmi2OK
            );
            assert_eq!(fmi2ExitInitializationMode(inst), fmi2OK);
            let mut k: u64 = 0;
            // The step alone (inputs of the gait frame set beforehand, outside the timing).
            c.bench_function(&format!("LoadSharing fmi2DoStep h=1ms ({name})"), |b| {
                b.iter_custom(|iters| {
                    let mut total = std::time::Duration::ZERO;
                    for _ in 0..iters {
                        let u = &inputs[(k as usize + 1) % STEPS];
                        fmi2SetReal(inst, vrs.as_ptr(), 9, u.as_ptr());
                        let start = std::time::Instant::now();
                        let status = fmi2DoStep(inst, k as f64 * H, H, fmi2True);
                        total += start.elapsed();
                        std::hint::black_box(status);
                        k += 1;
                    }
                    total
                })
            });
            // Set the nine inputs (one re-share) and step (advance + share).
            c.bench_function(
                &format!("LoadSharing fmi2SetReal(9 inputs) + fmi2DoStep h=1ms ({name})"),
                |b| {
                    b.iter(|| {
                        let u = &inputs[(k as usize + 1) % STEPS];
                        fmi2SetReal(inst, vrs.as_ptr(), 9, u.as_ptr());
                        let status = fmi2DoStep(inst, k as f64 * H, H, fmi2True);
                        k += 1;
                        std::hint::black_box(status)
                    })
                },
            );
            fmi2FreeInstance(inst);
        }
    }
}

criterion_group!(benches, do_step);
criterion_main!(benches);
