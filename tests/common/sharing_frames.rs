//! Load-sharing frames for the QP tests and benches: gait-like sequences whose forces,
//! velocities and torques vary smoothly over a cycle. Depends on kafo-fmu alone, so that
//! benches include it by path as well (`tests/common/in_process.rs` says why).
#![allow(dead_code)]

use kafo_fmu::model::sharing::SharingProblem;

/// Maximum isometric forces of the eight muscles [N].
pub const F_MAX: [f64; 8] = [
    1500.0, 1200.0, 3000.0, 3000.0, 7000.0, 3000.0, 2500.0, 4000.0,
];
/// Strength of an AIS C patient's muscles, per muscle (1 = unimpaired).
pub const P_AIS_C: [f64; 8] = [1.0, 0.2, 1.0, 0.2, 0.2, 0.2, 0.2, 0.2];

/// A frame without force, velocity or torque; the orthosis may give 100 N·m per joint.
pub fn empty_frame() -> SharingProblem {
    SharingProblem {
        max_force: [0.0; 8],
        fibre_velocity: [0.0; 8],
        joint_velocity: [0.0; 3],
        torque: [0.0; 3],
        orthosis_max_torque: [100.0; 3],
    }
}

/// The frame at phase s ∈ [0, 1) of a smooth cycle, φ = 2πs: muscle j has
/// F_max,j·p_j·(0.6 + 0.4 sin(φ + j)) and fibre velocity 0.8 sin(φ + 0.7 j) (through zero
/// during the cycle); joint k has velocity 5 cos(φ + 2k) and torque
/// a·sin(φ + k) + b·cos(2φ) with `[a, b] = torque`.
pub fn smooth_frame(s: f64, p: &[f64; 8], torque: [f64; 2]) -> SharingProblem {
    let ph = std::f64::consts::TAU * s;
    let mut f = empty_frame();
    for j in 0..8 {
        let jf = j as f64;
        f.max_force[j] = F_MAX[j] * p[j] * (0.6 + 0.4 * (ph + jf).sin());
        f.fibre_velocity[j] = 0.8 * (ph + 0.7 * jf).sin();
    }
    for k in 0..3 {
        let kf = k as f64;
        f.joint_velocity[k] = 5.0 * (ph + 2.0 * kf).cos();
        f.torque[k] = torque[0] * (ph + kf).sin() + torque[1] * (2.0 * ph).cos();
    }
    f
}
