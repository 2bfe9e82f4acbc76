//! Per-frame cost of the load-sharing QP: structured solver (warm-started
//! along a slowly varying gait-like sequence, and cold) and clarabel with data
//! updating.

use criterion::{criterion_group, criterion_main, Criterion};
use kafo_fmu::model::sharing::{
    structured::StructuredSolver, ClarabelSolver, ScaledProblem, SharingProblem, SharingWeights,
};
use std::hint::black_box;

const F_MAX: [f64; 8] = [
    1500.0, 1200.0, 3000.0, 3000.0, 7000.0, 3000.0, 2500.0, 4000.0,
];
const P: [f64; 8] = [1.0, 0.2, 1.0, 0.2, 0.2, 0.2, 0.2, 0.2];

fn frame(s: f64) -> SharingProblem {
    let ph = std::f64::consts::TAU * s;
    let mut f = SharingProblem {
        max_force: [0.0; 8],
        fibre_velocity: [0.0; 8],
        joint_velocity: [0.0; 3],
        torque: [0.0; 3],
        orthosis_max_torque: [100.0; 3],
    };
    for j in 0..8 {
        let jf = j as f64;
        f.max_force[j] = F_MAX[j] * P[j] * (0.6 + 0.4 * (ph + jf).sin());
        f.fibre_velocity[j] = 0.8 * (ph + 0.7 * jf).sin();
    }
    for k in 0..3 {
        let kf = k as f64;
        f.joint_velocity[k] = 5.0 * (ph + 2.0 * kf).cos();
        f.torque[k] = 80.0 * (ph + kf).sin() + 20.0 * (2.0 * ph).cos();
    }
    f
}

fn bench(c: &mut Criterion) {
    let w = SharingWeights::default();
    let n = 1000;
    let frames: Vec<ScaledProblem> = (0..n)
        .filter_map(|i| ScaledProblem::new(&frame(i as f64 / n as f64), &w).ok())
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
