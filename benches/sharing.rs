//! Per-frame cost of the load-sharing QP: structured solver (warm-started
//! along a slowly varying gait-like sequence, and cold) and clarabel with data
//! updating.

use criterion::{criterion_group, criterion_main, Criterion};
use kafo_fmu::model::sharing::{
    structured::StructuredSolver, ClarabelSolver, ScaledProblem, SharingWeights,
};
use std::hint::black_box;

#[path = "../tests/common/sharing_frames.rs"]
mod sharing_frames;
use sharing_frames::{smooth_frame, P_AIS_C};

fn bench(c: &mut Criterion) {
    let w = SharingWeights::default();
    let n = 1000;
    let frames: Vec<ScaledProblem> = (0..n)
        .filter_map(|i| {
            ScaledProblem::new(
                &smooth_frame(i as f64 / n as f64, &P_AIS_C, [80.0, 20.0]),
                &w,
            )
            .ok()
        })
        .collect();
    let solver = StructuredSolver::default();
    c.bench_function("structured_warm_per_frame", |b| {
        let mut i = 0;
        let mut warm = None;
        b.iter(|| {
            let p = &frames[i % frames.len()];
            i += 1;
            let out = solver.solve(black_box(p), warm);
            warm = out.as_ref().ok().map(|o| o.lambda);
            black_box(out.is_ok())
        })
    });
    c.bench_function("structured_cold_per_frame", |b| {
        let mut i = 0;
        b.iter(|| {
            let p = &frames[i % frames.len()];
            i += 1;
            black_box(solver.solve(black_box(p), None).is_ok())
        })
    });
    if let Ok(mut cl) = ClarabelSolver::new(&frames[0]) {
        c.bench_function("clarabel_update_per_frame", |b| {
            let mut i = 0;
            b.iter(|| {
                let p = &frames[i % frames.len()];
                i += 1;
                black_box(cl.solve(black_box(p)).is_ok())
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
