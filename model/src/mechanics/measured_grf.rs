//! Measured ground reaction of the right foot (a user trial's `grf_x`, `grf_y`, `cop_x`
//! columns, SPEC §4: "use measured ones when a trial supplies them"): the stance force
//! source of the inverse dynamics is either the estimate of [`super::ground_reaction`] or
//! these samples.
//!
//! The samples are kept in the stride phase and interpolated linearly (periodically), not
//! fitted: a force that is zero in swing and jumps at heel contact and toe-off would ring
//! (Gibbs) in a truncated Fourier series. The CoP is stored relative to the hip marker's x
//! at the same instant, so it moves with the body over any number of cycles and under
//! duration scaling (the stride length is kept). Forces are used as measured (N): they are
//! not rescaled to `patient.body_mass` nor to a cycle duration other than the trial's.
//!
//! Where the model's contact schedule has the right foot on the ground (its share of the
//! total ground reaction > 0, from the heel-contact phase), the measured force and CoP x
//! replace the estimated ones; the CoP height stays the floor. In swing the foot is free, as
//! with the estimate, so swing torques do not depend on the measured columns at all.

use serde::{Deserialize, Serialize};

/// Samples of the right foot's measured ground reaction over one stride.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasuredGrf {
    /// Strictly increasing phases in [0, 1).
    phase: Vec<f64>,
    /// Horizontal force (N), + forward.
    force_x: Vec<f64>,
    /// Vertical force (N), + up.
    force_y: Vec<f64>,
    /// CoP x minus the hip-marker x at the same instant (m).
    cop_from_hip: Vec<f64>,
}

/// The measured ground reaction at one phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredSample {
    pub force: [f64; 2],
    /// CoP x relative to the hip marker's x (m).
    pub cop_from_hip: f64,
}

impl MeasuredGrf {
    /// Checks the samples: equal lengths, at least two, finite, phases strictly increasing
    /// in [0, 1).
    pub fn new(
        phase: Vec<f64>,
        force_x: Vec<f64>,
        force_y: Vec<f64>,
        cop_from_hip: Vec<f64>,
    ) -> Result<Self, String> {
        let n = phase.len();
        if n < 2 || force_x.len() != n || force_y.len() != n || cop_from_hip.len() != n {
            return Err(format!(
                "measured ground reaction: need at least 2 samples of equal count, got {n}, {}, {}, {}",
                force_x.len(),
                force_y.len(),
                cop_from_hip.len()
            ));
        }
        if phase
            .iter()
            .chain(&force_x)
            .chain(&force_y)
            .chain(&cop_from_hip)
            .any(|v| !v.is_finite())
        {
            return Err("measured ground reaction: samples must be finite".to_string());
        }
        let increasing = phase.windows(2).all(|w| w[0] < w[1]);
        if !increasing || phase[0] < 0.0 || phase[n - 1] >= 1.0 {
            return Err(
                "measured ground reaction: phases must increase strictly within [0, 1)".to_string(),
            );
        }
        Ok(Self {
            phase,
            force_x,
            force_y,
            cop_from_hip,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.phase.len()
    }

    pub fn is_empty(&self) -> bool {
        self.phase.is_empty()
    }

    /// Linear interpolation at phase `s` (taken mod 1), periodic across the seam.
    pub fn at(&self, s: f64) -> MeasuredSample {
        let s = s.rem_euclid(1.0);
        let n = self.phase.len();
        // First sample with phase > s; the bracket is (k − 1, k), wrapping at both ends.
        let k = self.phase.partition_point(|&p| p <= s);
        let (i, j, p0, p1) = if k == 0 {
            (n - 1, 0, self.phase[n - 1] - 1.0, self.phase[0])
        } else if k == n {
            (n - 1, 0, self.phase[n - 1], self.phase[0] + 1.0)
        } else {
            (k - 1, k, self.phase[k - 1], self.phase[k])
        };
        let u = (s - p0) / (p1 - p0);
        let lerp = |v: &[f64]| v[i] + u * (v[j] - v[i]);
        MeasuredSample {
            force: [lerp(&self.force_x), lerp(&self.force_y)],
            cop_from_hip: lerp(&self.cop_from_hip),
        }
    }
}

/// The estimated right-foot ground reaction of `gait` at `samples + 1` evenly spaced
/// instants of one stride (its own duration), as the `grf_x, grf_y, cop_x` columns of an
/// exported trial (cop_x in the frame of the exported hip_x). Zero force in swing.
pub fn estimated_rows(
    gait: &crate::gait::GaitTrajectory,
    body_mass: f64,
    samples: usize,
) -> Vec<[f64; 3]> {
    use super::inverse_dynamics::joint_torques;
    use super::segments::BodyParameters;
    let body = BodyParameters::new(body_mass);
    let d = gait.stride_duration;
    (0..=samples)
        .map(|k| {
            let t = d * k as f64 / samples.max(1) as f64;
            let tq = joint_torques(gait, &body, t, d, None);
            [tq.grf[0], tq.grf[1], tq.cop_x]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_linearly_and_wraps() {
        let m = MeasuredGrf::new(
            vec![0.1, 0.5, 0.9],
            vec![1.0, 3.0, 5.0],
            vec![10.0, 30.0, 50.0],
            vec![0.0, 0.2, 0.4],
        )
        .expect("valid");
        assert_eq!(m.at(0.1).force, [1.0, 10.0]);
        assert!((m.at(0.3).force[0] - 2.0).abs() < 1e-12);
        assert!((m.at(0.7).cop_from_hip - 0.3).abs() < 1e-12);
        // Across the seam 0.9 → 1.1: half-way at 1.0 ≡ 0.0.
        assert!((m.at(0.0).force[0] - 3.0).abs() < 1e-12);
        assert!((m.at(0.95).force[1] - 40.0).abs() < 1e-12);
        assert!((m.at(1.05).force[1] - 20.0).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_samples() {
        let ok = || vec![0.0, 0.5];
        assert!(MeasuredGrf::new(vec![0.5, 0.5], ok(), ok(), ok()).is_err());
        assert!(MeasuredGrf::new(vec![0.0, 1.0], ok(), ok(), ok()).is_err());
        assert!(MeasuredGrf::new(ok(), vec![0.0, f64::NAN], ok(), ok()).is_err());
        assert!(MeasuredGrf::new(vec![0.0], vec![0.0], vec![0.0], vec![0.0]).is_err());
    }
}
