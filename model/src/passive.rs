//! Passive joint moments of the SCI subject, SPEC §5: Riener & Edrich (1999)
//! double-exponential elastic moments plus viscous damping, times `passive_scale`.
//!
//! Elastic part, angles h, k, a (hip, knee, ankle) in degrees, flexion/dorsiflexion
//! positive, moments in N·m positive in the flexion/dorsiflexion direction (SPEC §2):
//!
//!   hip   M = exp(1.4655 − 0.0034k − 0.0750h) − exp(1.3403 − 0.0226k + 0.0305h) + 8.072
//!   knee  M = exp(1.800 + 0.0460a − 0.0352k + 0.0217h) − exp(−3.971 + 0.0004a + 0.0495k − 0.0128h)
//!             − 4.820 + exp(2.220 − 0.150k)
//!   ankle M = exp(−7.9763 − 0.1949a + 0.0008k) − exp(2.1016 + 0.0843a − 0.0176k) + 1.792
//!
//! Knee hyperextension stop: the SPEC's transcription prints 1.50 per degree; 0.150 is used.
//! Both give 9.2 N·m from the stop term at 0°, but at −5° (hyperextension) 1.50 gives a
//! total of ≈ 16 650 N·m and at −10° ≈ 3·10⁷ N·m — a rigid wall no soft tissue produces,
//! and a needlessly stiff term for any simulation — while 0.150 gives 21.9 N·m and 45 N·m,
//! a stop of the size of the other passive moments. With 0.150 the stop term has decayed
//! to 1.5 N·m at 10° flexion (with 1.50 it vanishes by 2°). Independent implementations of
//! Riener & Edrich in public code also use 0.150. [`KNEE_STOP_RATE_AS_TRANSCRIBED`] keeps
//! the other value for comparison.
//!
//! Rest posture (all three moments zero) of this formula: hip ≈ 37°, knee ≈ 16°,
//! ankle ≈ −15° (flexed, plantarflexed: the relaxed posture of a limb without muscle tone).
//!
//! Damping: M_d = −c_k θ̇_k with c = [`DEFAULT_DAMPING`] = 1 N·m·s/rad per joint. Riener &
//! Edrich identified only the elastic part and Amankwah et al.'s values are not at hand, so
//! this is an order-of-magnitude choice, not a fit: musculoskeletal gait models use about
//! 0.1–1 N·m·s/rad, and the upper end is taken because SCI joints are stiffer and more
//! viscous than healthy ones. At swing knee rates (≈ 6 rad/s) it gives ≈ 6 N·m, the size of
//! the elastic moments. It is a parameter.
//!
//! `scale` (the SPEC's `passive_scale`) multiplies elastic and damping parts alike.

/// The passive moments as the shipped documentation states them.
pub const EQUATIONS: &str = "\
passive moments  M_passive,k = passive.scale * (M_RE,k(hip, knee, ankle) - c_k theta'_k)
                 M_RE: Riener & Edrich (1999) double exponentials (angles in deg, N.m),
                 knee hyperextension stop exp(2.220 - 0.150 k); c_k = 1 N.m.s/rad
active demand    T_k = T_net,k - M_passive,k           (k = hip, knee, ankle)
";

use serde::{Deserialize, Serialize};

/// Knee stop exponent rate used, per degree.
pub const KNEE_STOP_RATE: f64 = 0.150;
/// The rate as printed in the SPEC's transcription, per degree (rejected, see module docs).
pub const KNEE_STOP_RATE_AS_TRANSCRIBED: f64 = 1.50;
/// Default viscous damping per joint (hip, knee, ankle), N·m·s/rad.
pub const DEFAULT_DAMPING: [f64; 3] = [1.0, 1.0, 1.0];
/// Angles are clamped to ±180° before the exponentials, which keeps every term finite.
const ANGLE_LIMIT_DEG: f64 = 180.0;

/// Riener & Edrich elastic moments (hip, knee, ankle) in N·m at angles in degrees, with the
/// knee-stop rate `knee_stop_rate` (per degree).
pub fn riener_edrich_deg(angles_deg: [f64; 3], knee_stop_rate: f64) -> [f64; 3] {
    let [h, k, a] = angles_deg.map(|x| x.clamp(-ANGLE_LIMIT_DEG, ANGLE_LIMIT_DEG));
    let hip =
        (1.4655 - 0.0034 * k - 0.0750 * h).exp() - (1.3403 - 0.0226 * k + 0.0305 * h).exp() + 8.072;
    let knee = (1.800 + 0.0460 * a - 0.0352 * k + 0.0217 * h).exp()
        - (-3.971 + 0.0004 * a + 0.0495 * k - 0.0128 * h).exp()
        - 4.820
        + (2.220 - knee_stop_rate * k).exp();
    let ankle = (-7.9763 - 0.1949 * a + 0.0008 * k).exp()
        - (2.1016 + 0.0843 * a - 0.0176 * k).exp()
        + 1.792;
    [hip, knee, ankle]
}

/// Passive joint moments: scaled Riener & Edrich elasticity plus viscous damping.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PassiveMoments {
    /// `passive_scale`: 1 for the Riener & Edrich subjects, > 1 for stiffer SCI joints.
    pub scale: f64,
    /// Viscous damping (hip, knee, ankle), N·m·s/rad.
    pub damping: [f64; 3],
}

impl Default for PassiveMoments {
    fn default() -> Self {
        Self {
            scale: 1.0,
            damping: DEFAULT_DAMPING,
        }
    }
}

impl PassiveMoments {
    /// Passive moments (hip, knee, ankle) in N·m at joint angles (rad) and angular
    /// velocities (rad/s), sign convention of SPEC §2.
    pub fn moments(&self, angles_rad: [f64; 3], velocities: [f64; 3]) -> [f64; 3] {
        let elastic = riener_edrich_deg(angles_rad.map(f64::to_degrees), KNEE_STOP_RATE);
        std::array::from_fn(|k| self.scale * (elastic[k] - self.damping[k] * velocities[k]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg(angles: [f64; 3]) -> [f64; 3] {
        riener_edrich_deg(angles, KNEE_STOP_RATE)
    }

    #[test]
    fn knee_stop_values_at_0_minus5_10_degrees() {
        let total = |k: f64, rate: f64| riener_edrich_deg([0.0, k, 0.0], rate)[1];
        assert!((total(0.0, KNEE_STOP_RATE) - 10.42).abs() < 0.01);
        assert!((total(-5.0, KNEE_STOP_RATE) - 21.87).abs() < 0.01);
        assert!((total(10.0, KNEE_STOP_RATE) - 1.46).abs() < 0.01);
        assert!((total(0.0, KNEE_STOP_RATE_AS_TRANSCRIBED) - 10.42).abs() < 0.01);
        assert!(total(-5.0, KNEE_STOP_RATE_AS_TRANSCRIBED) > 16_000.0);
        assert!((total(10.0, KNEE_STOP_RATE_AS_TRANSCRIBED) + 0.60).abs() < 0.01);
    }

    #[test]
    fn rest_posture_is_where_the_docs_say() {
        let m = deg([37.16, 15.68, -14.70]);
        assert!(m.iter().all(|x| x.abs() < 0.05), "{m:?}");
    }

    #[test]
    fn finite_at_extreme_angles() {
        let m = deg([1e6, -1e6, 1e6]);
        assert!(m.iter().all(|x| x.is_finite()));
    }
}
