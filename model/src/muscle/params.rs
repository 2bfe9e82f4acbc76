//! SPEC §5 parameter table: the eight muscle groups of van den Bogert's gait2d set
//! (Ackermann & van den Bogert 2010) and the Hill-model constants shared by all of them.

use serde::{Deserialize, Serialize};

use super::path::MusclePath;

/// Number of muscle groups. Order is always the paper's (SPEC §2).
pub const MUSCLE_COUNT: usize = 8;

/// Muscle names in the paper's order (SPEC §2).
pub const MUSCLE_NAMES: [&str; MUSCLE_COUNT] = [
    "iliopsoas",
    "rectus femoris",
    "glutei",
    "hamstrings",
    "vasti",
    "gastrocnemius",
    "tibialis anterior",
    "soleus",
];

/// van Soest & Bobbert's (1993) B_r = 5.2 s⁻¹: maximal shortening velocity
/// B_r/A_r ≈ 12.7 l_ce,opt/s, the physiological value. Default.
pub const B_R_VAN_SOEST: f64 = 5.2;
/// The value printed in the paper, B_r = 0.52 s⁻¹. It gives a maximal shortening velocity of
/// only ≈ 1.3 l_ce,opt/s, slower than a normal swing knee; kept to reproduce the paper.
pub const B_R_PAPER: f64 = 0.52;

/// Default AIS C patient weakness factors p (SPEC §5): 1 innervated, 0 fully denervated.
pub const AIS_C_WEAKNESS: [f64; MUSCLE_COUNT] = [1.0, 0.2, 1.0, 0.2, 0.2, 0.2, 0.2, 0.2];

/// Constants of the Hill model common to all muscles.
///
/// `b_r` defaults to [`B_R_VAN_SOEST`] (5.2 s⁻¹) rather than the paper's printed 0.52
/// ([`B_R_PAPER`]): with 0.52 a fully active muscle could shorten at only about
/// 1.3 optimal lengths per second, so in swing (knee ≈ 6 rad/s) the fast muscles would be
/// unable to follow the motion at all. The printed value is most likely a decimal slip;
/// both are accepted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HillParams {
    /// Tendon strain at F_max, ε0 (paper: 3–5 %).
    pub eps0: f64,
    /// Hill constant A_r (dimensionless, relative to F_max).
    pub a_r: f64,
    /// Hill constant B_r in s⁻¹ (velocity in optimal lengths per second).
    pub b_r: f64,
    /// Gain of the activation dependence of the maximal velocity: f_ac = min(1, gain·a).
    pub f_ac_gain: f64,
}

impl Default for HillParams {
    fn default() -> Self {
        Self {
            eps0: 0.04,
            a_r: 0.41,
            b_r: B_R_VAN_SOEST,
            f_ac_gain: 3.33,
        }
    }
}

/// One muscle group's row of the SPEC §5 table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleParams {
    /// Maximal isometric force F_max in N.
    pub f_max: f64,
    /// Optimal contractile-element length l_ce,opt in m.
    pub l_ce_opt: f64,
    /// Width of the force–length Gaussian (dimensionless).
    pub width: f64,
    /// Tendon slack length l_ts in m.
    pub l_ts: f64,
    /// Muscle–tendon length at all joint angles zero, L0, in m.
    pub l0: f64,
    /// Moment arms (d_hip, d_knee, d_ankle) in m, signed per SPEC §2.
    pub moment_arms: [f64; 3],
}

impl MuscleParams {
    /// The muscle–tendon path of this muscle (SPEC §5 path model).
    pub fn path(&self) -> MusclePath {
        MusclePath {
            l0: self.l0,
            moment_arms: self.moment_arms,
        }
    }
}

/// A table row; the name labels it (the muscle order, and so the names, are SPEC §2's:
/// [`MUSCLE_NAMES`]).
const fn row(
    _name: &'static str,
    f_max: f64,
    l_ce_opt: f64,
    width: f64,
    l_ts: f64,
    l0: f64,
    moment_arms: [f64; 3],
) -> MuscleParams {
    MuscleParams {
        f_max,
        l_ce_opt,
        width,
        l_ts,
        l0,
        moment_arms,
    }
}

/// The SPEC §5 table, in the paper's order. Knee moment arms are knee-flexion positive.
#[rustfmt::skip]
pub const GAIT2D_MUSCLES: [MuscleParams; MUSCLE_COUNT] = [
    //   name                 F_max   l_ce,opt width  l_ts   L0     d_hip   d_knee  d_ankle
    row("iliopsoas",         1500.0, 0.102, 1.298, 0.142, 0.248, [ 0.050,  0.000,  0.000]),
    row("rectus femoris",    1200.0, 0.081, 1.443, 0.398, 0.474, [ 0.034, -0.050,  0.000]),
    row("glutei",            3000.0, 0.200, 0.625, 0.157, 0.271, [-0.062,  0.000,  0.000]),
    row("hamstrings",        3000.0, 0.104, 1.197, 0.334, 0.383, [-0.072,  0.034,  0.000]),
    row("vasti",             7000.0, 0.093, 0.627, 0.223, 0.271, [ 0.000, -0.042,  0.000]),
    row("gastrocnemius",     3000.0, 0.055, 0.888, 0.420, 0.487, [ 0.000,  0.020, -0.053]),
    row("tibialis anterior", 2500.0, 0.082, 0.442, 0.317, 0.381, [ 0.000,  0.000,  0.037]),
    row("soleus",            4000.0, 0.055, 1.039, 0.245, 0.284, [ 0.000,  0.000, -0.053]),
];

/// The eight muscle groups with their shared Hill constants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleSet {
    pub muscles: [MuscleParams; MUSCLE_COUNT],
    pub hill: HillParams,
}

impl MuscleSet {
    /// SPEC §5 defaults: the gait2d table with ε0 = 0.04, A_r = 0.41, B_r = 5.2 s⁻¹.
    pub fn gait2d() -> Self {
        Self {
            muscles: GAIT2D_MUSCLES,
            hill: HillParams::default(),
        }
    }
}

impl MuscleSet {
    /// The set for a body whose lower limb (thigh + leg) is `s` times Winter's
    /// ([`crate::mechanics::body_dimensions`]): L0, l_ts, l_ce,opt and the moment
    /// arms × s; F_max, the widths and the Hill constants kept. The normalized fibre length
    /// l_ce/l_ce,opt at given joint angles is unchanged; s = 1 returns the set bit for bit.
    pub fn scaled(mut self, s: f64) -> Self {
        if s != 1.0 {
            for m in &mut self.muscles {
                m.l0 *= s;
                m.l_ts *= s;
                m.l_ce_opt *= s;
                for d in &mut m.moment_arms {
                    *d *= s;
                }
            }
        }
        self
    }
}

impl Default for MuscleSet {
    fn default() -> Self {
        Self::gait2d()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Scaled muscles (a 1.80 m body, s ≈ 1.21): at given joint angles and activation the
    /// static-equilibrium fibre length relative to l_ce,opt and the tendon force are
    /// Winter's; moments d·F scale with s. s = 1 is the table itself.
    #[test]
    fn scaled_muscles_keep_the_normalized_fibre_length() {
        use crate::muscle::contraction::MuscleDynamics;
        use crate::muscle::path::mtu_lengths;
        let w = MuscleSet::gait2d();
        assert_eq!(w.scaled(1.0), w);
        let s = 1.2106;
        let big = w.scaled(s);
        for angles in [[0.0, 0.0, 0.0], [0.4, 0.9, -0.2], [-0.1, 0.1, 0.25]] {
            let (lw, lb) = (mtu_lengths(&w, angles), mtu_lengths(&big, angles));
            for j in 0..MUSCLE_COUNT {
                assert!((lb[j] - s * lw[j]).abs() < 1e-12);
                let (dw, db) = (
                    MuscleDynamics::new(&w.muscles[j], &w.hill),
                    MuscleDynamics::new(&big.muscles[j], &big.hill),
                );
                for a in [0.05, 0.5, 1.0] {
                    let (cw, cb) = (
                        dw.static_equilibrium(a, lw[j]),
                        db.static_equilibrium(a, lb[j]),
                    );
                    let (nw, nb) = (cw / w.muscles[j].l_ce_opt, cb / big.muscles[j].l_ce_opt);
                    assert!((nw - nb).abs() < 1e-9, "muscle {j}: {nw} vs {nb}");
                    let (fw, fb) = (dw.tendon_force(lw[j], cw), db.tendon_force(lb[j], cb));
                    assert!((fw - fb).abs() < 1e-6 * fw.abs().max(1.0), "{fw} vs {fb}");
                }
                assert_eq!(big.muscles[j].f_max, w.muscles[j].f_max);
                for k in 0..3 {
                    assert!(
                        (big.muscles[j].moment_arms[k] - s * w.muscles[j].moment_arms[k]).abs()
                            < 1e-15
                    );
                }
            }
        }
    }

    #[test]
    fn max_shortening_velocity_of_both_b_r_choices() {
        let a_r = HillParams::default().a_r;
        assert!((B_R_VAN_SOEST / a_r - 12.68).abs() < 0.01);
        assert!((B_R_PAPER / a_r - 1.268).abs() < 0.001);
    }
}
