//! fmi2DoStep of LoadSharing at a 1 ms communication step, called through the exported C
//! functions in-process (argument checks, state machine and model included), driven by
//! Winter's stride: per step the nine inputs are set (fmi2SetReal re-shares the frame with
//! them) and the step advances the muscles and shares again.

#[path = "../tests/common/in_process.rs"]
mod in_process;
#[path = "../tests/common/load_sharing_inputs.rs"]
mod load_sharing_inputs;

use criterion::{criterion_group, criterion_main, Criterion};
use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::load_sharing::LoadSharing;
use kafo_fmu::fmu::slave::FmuModel;
use load_sharing_inputs::{winter_inputs, INPUT_NAMES};

const CYCLE: f64 = 0.987;
const STEPS: usize = 987;
const H: f64 = 1e-3;

fn do_step(c: &mut Criterion) {
    let guid = in_process::guid::<LoadSharing>();
    let table = LoadSharing::table();
    let vrs: Vec<u32> = INPUT_NAMES
        .iter()
        .map(|n| table.by_name(n).unwrap().0)
        .collect();
    let svr = table.by_name("sharing.solver").unwrap().0;
    let inputs = winter_inputs(CYCLE, H, STEPS);
    for (name, solver) in [("structured", 1), ("clarabel", 2)] {
        let inst = in_process::initialized(c"bench", &guid, |inst| unsafe {
            assert_eq!(fmi2SetInteger(inst, &svr, 1, &solver), fmi2OK);
            assert_eq!(
                fmi2SetReal(inst, vrs.as_ptr(), 9, inputs[0].as_ptr()),
                fmi2OK
            );
        });
        unsafe {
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
