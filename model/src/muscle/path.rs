//! Muscle–tendon path model, SPEC §5: l_mt = L0 − Σ_k d_k φ_k, with φ the clinical joint
//! angles (hip, knee, ankle). By virtual work the moment of a muscle force F at joint k is
//! then d_k F, so the joint moments of all muscles are τ = d F with d the 3×8 moment-arm
//! matrix.

use super::params::{MuscleSet, MUSCLE_COUNT};
use nalgebra::{SMatrix, SVector};

/// Moment-arm matrix d (rows hip, knee, ankle; columns muscles in the paper's order), in m.
pub type MomentArmMatrix = SMatrix<f64, 3, MUSCLE_COUNT>;

/// One muscle's path: length at zero angles and constant moment arms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MusclePath {
    /// L0 in m.
    pub l0: f64,
    /// (d_hip, d_knee, d_ankle) in m.
    pub moment_arms: [f64; 3],
}

impl MusclePath {
    /// l_mt(φ) = L0 − Σ_k d_k φ_k, angles in rad.
    pub fn length(&self, angles: [f64; 3]) -> f64 {
        let d = self.moment_arms;
        self.l0 - (d[0] * angles[0] + d[1] * angles[1] + d[2] * angles[2])
    }
}

/// The 3×8 matrix d of a muscle set.
pub fn moment_arm_matrix(set: &MuscleSet) -> MomentArmMatrix {
    MomentArmMatrix::from_fn(|joint, muscle| set.muscles[muscle].moment_arms[joint])
}

/// l_mt of all eight muscles at the given joint angles (rad).
pub fn mtu_lengths(set: &MuscleSet, angles: [f64; 3]) -> [f64; MUSCLE_COUNT] {
    set.muscles.map(|m| m.path().length(angles))
}

/// Joint moments τ = d F (N·m) of the muscle forces F (N).
pub fn joint_moments(d: &MomentArmMatrix, forces: &[f64; MUSCLE_COUNT]) -> [f64; 3] {
    let tau = d * SVector::<f64, MUSCLE_COUNT>::from_column_slice(forces);
    [tau[0], tau[1], tau[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vasti_lengthen_with_knee_flexion_and_extend_the_knee() {
        let set = MuscleSet::gait2d();
        let flexed = mtu_lengths(&set, [0.0, 1.0, 0.0]);
        assert!((flexed[4] - (0.271 + 0.042)).abs() < 1e-12);
        let d = moment_arm_matrix(&set);
        let mut forces = [0.0; MUSCLE_COUNT];
        forces[4] = 1000.0;
        let tau = joint_moments(&d, &forces);
        assert!(
            (tau[1] + 42.0).abs() < 1e-9,
            "knee extensor moment is negative"
        );
        assert_eq!(tau[0], 0.0);
    }

    #[test]
    fn moment_is_minus_length_gradient() {
        // Virtual work: τ_k = −F ∂l_mt/∂φ_k.
        let set = MuscleSet::gait2d();
        let d = moment_arm_matrix(&set);
        let base = [0.3, 0.5, -0.1];
        for k in 0..3 {
            let mut moved = base;
            moved[k] += 1e-3;
            let l0 = mtu_lengths(&set, base);
            let l1 = mtu_lengths(&set, moved);
            for j in 0..MUSCLE_COUNT {
                assert!((-(l1[j] - l0[j]) / 1e-3 - d[(k, j)]).abs() < 1e-9);
            }
        }
    }
}
