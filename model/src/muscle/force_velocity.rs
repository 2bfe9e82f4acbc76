//! Contractile-element force–velocity relation (van Soest & Bobbert 1993), SPEC §5.
//!
//! Velocities here are normalised, ṽ = v_ce / l_ce,opt (s⁻¹, lengthening positive); forces are
//! normalised by F_max. With f_ac = min(1, 3.33 a) and c = B_r f_ac:
//!
//! * concentric (ṽ ≤ 0): f = a [B_r(f_iso + A_r) − A_r(B_r − ṽ/f_ac)] / (B_r − ṽ/f_ac)
//!   = a [c (f_iso + A_r)/(c − ṽ) − A_r]  (multiply through by f_ac);
//! * eccentric (ṽ > 0): f = a f_iso [E − (E − 1) b/(b + ṽ)], E = 1.5 (asymptote
//!   1.5·a·f_iso), with b = (E − 1) c f_iso / (2 (f_iso + A_r)) so that the slope at ṽ = 0
//!   is twice the concentric one, a (f_iso + A_r)/c.
//!
//! Both branches equal a·f_iso at ṽ = 0, and both invert in closed form
//! ([`ForceVelocity::velocity`]).
//!
//! Limit a → 0: c → 0 and b → 0, so the maximal shortening velocity c f_iso / A_r → 0 and the
//! force an eccentric CE can hold, 1.5 a f_iso, → 0. Below [`MIN_ACTIVATION`] the CE is
//! treated as that limit exactly: it produces no force at any velocity, cannot shorten, and
//! yields (lengthens without resistance) under any positive force. This avoids the 0/0 of
//! c(f_iso + A_r)/(c − ṽ) at ṽ = 0 and keeps results continuous in a.

use super::params::HillParams;

/// Eccentric asymptote as a multiple of the isometric force a·f_iso.
pub const ECCENTRIC_ASYMPTOTE: f64 = 1.5;
/// Eccentric slope at ṽ = 0 as a multiple of the concentric slope there.
pub const ECCENTRIC_SLOPE_RATIO: f64 = 2.0;
/// Activations below this are the a → 0 limit (forces ≤ 1e-9 F_max, i.e. µN).
pub const MIN_ACTIVATION: f64 = 1e-9;

/// Normalised CE force and its partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FvEval {
    /// f_ce / F_max.
    pub force: f64,
    /// ∂f/∂ṽ in s.
    pub d_dv: f64,
    /// ∂f/∂f_iso.
    pub d_dfiso: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceVelocity {
    pub a_r: f64,
    pub b_r: f64,
    pub f_ac_gain: f64,
}

/// The two hyperbolas for one (a, f_iso); only exists for a ≥ MIN_ACTIVATION.
struct Hyperbolas {
    a: f64,
    f_iso: f64,
    a_r: f64,
    /// Concentric velocity scale c = B_r f_ac.
    c: f64,
}

impl Hyperbolas {
    /// Eccentric velocity scale b and ∂b/∂f_iso (one division; computed only on the
    /// eccentric branch, which the Newton iterates of shortening muscles never reach).
    fn eccentric_scale(&self) -> (f64, f64) {
        let k = (ECCENTRIC_ASYMPTOTE - 1.0) * self.c / ECCENTRIC_SLOPE_RATIO;
        let s_inv = 1.0 / (self.f_iso + self.a_r);
        (k * self.f_iso * s_inv, k * self.a_r * s_inv * s_inv)
    }
}

impl ForceVelocity {
    pub fn new(hill: &HillParams) -> Self {
        Self {
            a_r: hill.a_r,
            b_r: hill.b_r,
            f_ac_gain: hill.f_ac_gain,
        }
    }

    /// f_ac = min(1, 3.33 a).
    pub fn f_ac(&self, a: f64) -> f64 {
        (self.f_ac_gain * a).min(1.0)
    }

    /// Maximal shortening velocity c f_iso / A_r in l_ce,opt/s (positive number).
    pub fn max_shortening_velocity(&self, a: f64, f_iso: f64) -> f64 {
        match self.hyperbolas(a, f_iso) {
            Some(h) => h.c * f_iso / self.a_r,
            None => 0.0,
        }
    }

    fn hyperbolas(&self, a: f64, f_iso: f64) -> Option<Hyperbolas> {
        if a.is_nan() || a < MIN_ACTIVATION {
            return None;
        }
        let a = a.min(1.0);
        let f_iso = f_iso.max(0.0);
        let c = self.b_r * self.f_ac(a);
        Some(Hyperbolas {
            a,
            f_iso,
            a_r: self.a_r,
            c,
        })
    }

    /// f_ce/F_max at activation `a`, force–length factor `f_iso`, normalised velocity `v`.
    pub fn force(&self, a: f64, f_iso: f64, v: f64) -> f64 {
        self.eval(a, f_iso, v).force
    }

    /// Force and partial derivatives.
    pub fn eval(&self, a: f64, f_iso: f64, v: f64) -> FvEval {
        let Some(h) = self.hyperbolas(a, f_iso) else {
            return FvEval {
                force: 0.0,
                d_dv: 0.0,
                d_dfiso: 0.0,
            };
        };
        // One division per branch: the Newton solves of the contraction dynamics evaluate
        // this at every iterate, and divisions were most of its cost.
        if v <= 0.0 {
            let inv = 1.0 / (h.c - v);
            let s = h.f_iso + h.a_r;
            let ac_inv = h.a * h.c * inv;
            FvEval {
                force: h.a * (h.c * s * inv - h.a_r),
                d_dv: ac_inv * s * inv,
                d_dfiso: ac_inv,
            }
        } else {
            let e = ECCENTRIC_ASYMPTOTE;
            let (b, db_dfiso) = h.eccentric_scale();
            let inv = 1.0 / (b + v);
            let bracket = e - (e - 1.0) * b * inv;
            let af_inv2 = h.a * h.f_iso * (e - 1.0) * inv * inv;
            FvEval {
                force: h.a * h.f_iso * bracket,
                d_dv: af_inv2 * b,
                d_dfiso: h.a * bracket - af_inv2 * v * db_dfiso,
            }
        }
    }

    /// Closed-form inverse: the normalised velocity ṽ at which the CE develops `force`
    /// (normalised by F_max).
    ///
    /// * force ≤ a f_iso (concentric): ṽ = c (f − a f_iso)/(f + a A_r); −∞ for f ≤ −a A_r.
    /// * a f_iso < force < 1.5 a f_iso (eccentric): ṽ = b (f − a f_iso)/(1.5 a f_iso − f).
    /// * force ≥ 1.5 a f_iso: +∞ — the CE cannot hold the force and yields.
    ///
    /// In the a → 0 limit this gives 0 for force ≤ 0 (no shortening) and +∞ for force > 0.
    pub fn velocity(&self, a: f64, f_iso: f64, force: f64) -> f64 {
        let Some(h) = self.hyperbolas(a, f_iso) else {
            return if force > 0.0 { f64::INFINITY } else { 0.0 };
        };
        let isometric = h.a * h.f_iso;
        if force <= isometric {
            let den = force + h.a * h.a_r;
            if den <= 0.0 {
                f64::NEG_INFINITY
            } else {
                h.c * (force - isometric) / den
            }
        } else {
            let den = ECCENTRIC_ASYMPTOTE * isometric - force;
            if den <= 0.0 {
                f64::INFINITY
            } else {
                h.eccentric_scale().0 * (force - isometric) / den
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fv() -> ForceVelocity {
        ForceVelocity::new(&HillParams::default())
    }

    #[test]
    fn concentric_matches_spec_formula() {
        let fv = fv();
        let (a, f_iso) = (0.2, 0.8);
        let f_ac = fv.f_ac(a);
        for v in [-0.1, -1.0, -3.0] {
            let spec = a * (fv.b_r * (f_iso + fv.a_r) - fv.a_r * (fv.b_r - v / f_ac))
                / (fv.b_r - v / f_ac);
            assert!((fv.force(a, f_iso, v) - spec).abs() < 1e-12);
        }
        assert!(
            fv.force(a, f_iso, -fv.max_shortening_velocity(a, f_iso))
                .abs()
                < 1e-12
        );
    }

    #[test]
    fn partials_match_finite_differences() {
        let fv = fv();
        for (a, f_iso, v) in [(1.0, 0.7, -2.0), (0.2, 0.9, 0.5), (0.05, 0.3, 0.01)] {
            let e = fv.eval(a, f_iso, v);
            let h = 1e-7;
            let dv = (fv.force(a, f_iso, v + h) - fv.force(a, f_iso, v - h)) / (2.0 * h);
            let df = (fv.force(a, f_iso + h, v) - fv.force(a, f_iso - h, v)) / (2.0 * h);
            assert!(
                (dv - e.d_dv).abs() < 1e-6 * (1.0 + dv.abs()),
                "{dv} {}",
                e.d_dv
            );
            assert!(
                (df - e.d_dfiso).abs() < 1e-6 * (1.0 + df.abs()),
                "{df} {}",
                e.d_dfiso
            );
        }
    }

    #[test]
    fn zero_activation_limit_is_finite() {
        let fv = fv();
        for v in [-1.0, 0.0, 1.0] {
            let e = fv.eval(0.0, 1.0, v);
            assert_eq!((e.force, e.d_dv, e.d_dfiso), (0.0, 0.0, 0.0));
        }
        assert_eq!(fv.velocity(0.0, 1.0, 0.0), 0.0);
        assert_eq!(fv.velocity(0.0, 1.0, 1e-3), f64::INFINITY);
        assert_eq!(fv.force(f64::NAN, 1.0, 0.0), 0.0);
    }
}
