//! The nine inputs of LoadSharing (joint angles, velocities, torques) along Winter's
//! stride, as the tests and benches that drive the FMU set them. Depends on kafo-fmu alone,
//! so that benches include it by path as well (`tests/common/in_process.rs` says why).
#![allow(dead_code)]

use kafo_fmu::model::gait::GaitTrajectory;
use kafo_fmu::model::mechanics::inverse_dynamics::joint_torques;
use kafo_fmu::model::mechanics::segments::BodyParameters;

/// LoadSharing's inputs, in the order of [`winter_inputs`]' values.
pub const INPUT_NAMES: [&str; 9] = [
    "joint.angle[1]",
    "joint.angle[2]",
    "joint.angle[3]",
    "joint.velocity[1]",
    "joint.velocity[2]",
    "joint.velocity[3]",
    "joint.torque[1]",
    "joint.torque[2]",
    "joint.torque[3]",
];

/// Winter's stride of period `cycle` at t_k = k·h, k = 0..=steps: the reference hip, knee
/// and ankle angles and velocities, and the net joint torques of inverse dynamics (default
/// body mass).
pub fn winter_inputs(cycle: f64, h: f64, steps: usize) -> Vec<[f64; 9]> {
    let gait = GaitTrajectory::winter();
    let body = BodyParameters::default();
    (0..=steps)
        .map(|k| {
            let t = k as f64 * h;
            let s = gait.sample(t, cycle);
            let [th, tk, ta] = joint_torques(&gait, &body, t, cycle, None).torques();
            [
                s.hip.q, s.knee.q, s.ankle.q, s.hip.dq, s.knee.dq, s.ankle.dq, th, tk, ta,
            ]
        })
        .collect()
}
