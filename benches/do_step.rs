//! fmi2DoStep of KafoOrthosis at a 1 ms communication step, called through the exported
//! C functions in-process (argument checks, state machine and model included).

#[path = "../tests/common/in_process.rs"]
mod in_process;

use criterion::{criterion_group, criterion_main, Criterion};
use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;

fn do_step(c: &mut Criterion) {
    let guid = in_process::guid::<KafoOrthosis>();
    let inst = in_process::initialized(c"bench", &guid, |_| {});
    let h = 1e-3;
    let mut k: u64 = 0;
    c.bench_function("KafoOrthosis fmi2DoStep h=1ms", |b| {
        b.iter(|| {
            let status = unsafe { fmi2DoStep(inst, k as f64 * h, h, fmi2True) };
            k += 1;
            std::hint::black_box(status)
        })
    });
    unsafe { fmi2FreeInstance(inst) };
}

criterion_group!(benches, do_step);
criterion_main!(benches);
