//! Contraction dynamics of one muscle, SPEC §5.
//!
//! State: the contractile-element length l_ce. Given activation a and muscle–tendon length
//! l_mt (pennation α = 0, no parallel element):
//!
//!   F = f_se(l_mt − l_ce),   v_ce = v(F, a, f_iso(l_ce))  (inverse force–velocity),
//!   dl_ce/dt = v_ce.
//!
//! The ODE is stiff (time constant ≈ CE damping / tendon stiffness, tens of ms at high force,
//! and a force-dependent tendon stiffness) and has an infinite right-hand side once the
//! tendon force exceeds the eccentric asymptote. It is therefore integrated with TR-BDF2
//! (Bank et al. 1985; L-stable, second order, γ = 2 − √2). Each implicit stage is written as
//! "v_ce is an affine function of the unknown l_ce" and solved in force-balance form,
//!
//!   f_se(l_mt − l)/F_max = f_ce(a, f_iso(l), (l − l_base)/(κ h l_ce,opt)),
//!
//! which has no singularity, by Newton's method safeguarded by a bracket that is valid for
//! every input (see `MuscleDynamics::solve_stage`).
//!
//! a → 0 limit ([`super::force_velocity::MIN_ACTIVATION`]): the CE cannot shorten and yields
//! to any tendon force, so the tendon stays slack (F = 0) and l_ce only grows, to
//! max(l_ce, l_mt − l_ts). This is the limit of the equations for a → 0⁺ (the maximal
//! shortening velocity c f_iso/A_r vanishes with a), so results are continuous in a.

use super::force_length::ForceLength;
use super::force_velocity::{ForceVelocity, MIN_ACTIVATION};
use super::params::{HillParams, MuscleParams};
use super::tendon::Tendon;

/// TR-BDF2 stage fraction γ = 2 − √2.
pub const TR_BDF2_GAMMA: f64 = 2.0 - std::f64::consts::SQRT_2;

/// Convergence tolerance of the stage solves on l_ce, in m, plus a few ulps of l_ce: the
/// solves converge to rounding. (With 1e-13 m, v_ce = Δl/(κh) was reproducible only to
/// ≈ 3·10⁻¹⁰ m/s, so a one-ulp change of the step size — fmpy passes t_{n+1} − t_n —
/// changed the muscle power by ≈ 2·10⁻⁷ W; 1e-15 m brings that to 2·10⁻¹⁴ W at about
/// 2 µs more per LoadSharing step than 1e-13, 1e-16 m costs twice that for nothing.)
const LENGTH_TOL: f64 = 1e-15;
const LENGTH_TOL_ULPS: f64 = 4.0 * f64::EPSILON;
const MAX_NEWTON_ITERATIONS: usize = 200;
/// Convergence tolerance of the stage solves on the force balance, in units of F_max.
const FORCE_TOL: f64 = 1e-13;

/// Muscle–tendon lengths at the three TR-BDF2 stage times t, t + γh, t + h.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageLengths {
    pub start: f64,
    pub gamma: f64,
    pub end: f64,
}

/// Result of one integration step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepResult {
    /// l_ce at the end of the step, m.
    pub l_ce: f64,
    /// v_ce at the end of the step, m/s (lengthening positive).
    pub v_ce: f64,
}

/// One muscle's tendon, force–length and force–velocity relations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleDynamics {
    pub f_max: f64,
    pub tendon: Tendon,
    pub force_length: ForceLength,
    pub force_velocity: ForceVelocity,
}

impl MuscleDynamics {
    pub fn new(muscle: &MuscleParams, hill: &HillParams) -> Self {
        Self {
            f_max: muscle.f_max,
            tendon: Tendon::new(muscle.f_max, muscle.l_ts, hill.eps0),
            force_length: ForceLength {
                l_opt: muscle.l_ce_opt,
                width: muscle.width,
            },
            force_velocity: ForceVelocity::new(hill),
        }
    }

    fn l_opt(&self) -> f64 {
        self.force_length.l_opt
    }

    /// F = f_se(l_mt − l_ce), N.
    pub fn tendon_force(&self, l_mt: f64, l_ce: f64) -> f64 {
        self.tendon.force(l_mt - l_ce)
    }

    /// Right-hand side dl_ce/dt in m/s (closed-form inverse force–velocity); +∞ when the
    /// tendon force exceeds what the CE can hold eccentrically.
    pub fn fiber_velocity(&self, a: f64, l_mt: f64, l_ce: f64) -> f64 {
        let force = self.tendon_force(l_mt, l_ce) / self.f_max;
        let f_iso = self.force_length.f_iso(l_ce);
        self.force_velocity.velocity(a, f_iso, force) * self.l_opt()
    }

    /// Static equilibrium (v_ce = 0): the l_ce with f_se(l_mt − l_ce) = a F_max f_iso(l_ce).
    /// For a → 0 it is l_mt − l_ts (tendon just slack), the limit of the equilibrium.
    pub fn static_equilibrium(&self, a: f64, l_mt: f64) -> f64 {
        let slack = l_mt - self.tendon.slack_length;
        if a.is_nan() || a < MIN_ACTIVATION {
            return slack;
        }
        let a = a.min(1.0);
        // f_se ≥ 2 F_max > a F_max f_iso at `lo`; f_se = 0 ≤ a F_max f_iso at `hi`.
        let lo = l_mt - self.tendon.length_at_force(2.0 * self.f_max);
        let residual = |l: f64| {
            let l_se = l_mt - l;
            let (f_iso, df_iso) = self.force_length.value_and_derivative(l);
            let r = self.tendon.force(l_se) / self.f_max - a * f_iso;
            let dr = -self.tendon.stiffness(l_se) / self.f_max - a * df_iso;
            (r, dr)
        };
        solve_decreasing(residual, lo, slack, slack, FORCE_TOL)
    }

    /// Solve one implicit stage: find l such that v_ce = (l − l_base)/kh is consistent with
    /// force balance at muscle–tendon length l_mt.
    ///
    /// Bracket, valid for all inputs: at lo = min(l_base, l_mt − l_se(2 F_max)) the tendon
    /// carries ≥ 2 F_max while the CE (v ≤ 0) holds at most a f_iso ≤ 1; at
    /// hi = max(l_base, l_mt − l_ts) the tendon is slack while the CE force (v ≥ 0) is ≥ 0.
    fn solve_stage(&self, a: f64, l_mt: f64, l_base: f64, kh: f64, guess: f64) -> f64 {
        let velocity_scale = 1.0 / (kh * self.l_opt());
        // The balance in newtons (f_se − F_max f_ce): the same root and Newton steps as
        // the normalised form without two divisions per iterate.
        let f_max = self.f_max;
        let residual = |l: f64| {
            let l_se = l_mt - l;
            let (f_iso, df_iso) = self.force_length.value_and_derivative(l);
            let fv = self
                .force_velocity
                .eval(a, f_iso, (l - l_base) * velocity_scale);
            let r = self.tendon.force(l_se) - f_max * fv.force;
            let dr = -self.tendon.stiffness(l_se)
                - f_max * (fv.d_dv * velocity_scale + fv.d_dfiso * df_iso);
            (r, dr)
        };
        let lo = l_base.min(l_mt - self.tendon.length_at_force(2.0 * self.f_max));
        let hi = l_base.max(l_mt - self.tendon.slack_length);
        solve_decreasing(residual, lo, hi, guess, FORCE_TOL * f_max)
    }

    /// One TR-BDF2 step of length h from l_ce, with the muscle–tendon lengths at the stage
    /// times. Falls back to backward Euler when the start derivative is infinite.
    pub fn step(&self, a: f64, l_ce: f64, l_mt: StageLengths, h: f64) -> StepResult {
        if a.is_nan() || a < MIN_ACTIVATION {
            let l_new = l_ce
                .max(l_mt.gamma - self.tendon.slack_length)
                .max(l_mt.end - self.tendon.slack_length);
            return StepResult {
                l_ce: l_new,
                v_ce: (l_new - l_ce) / h,
            };
        }
        let v_start = self.fiber_velocity(a, l_mt.start, l_ce);
        if !v_start.is_finite() {
            let l_new = self.solve_stage(a, l_mt.end, l_ce, h, l_ce);
            return StepResult {
                l_ce: l_new,
                v_ce: (l_new - l_ce) / h,
            };
        }
        let g = TR_BDF2_GAMMA;
        let h_gamma = g * h;
        // The stage guesses are second-order predictors, so that Newton needs about two
        // residual evaluations per stage (Winter's stride, 1 ms: 2.20 and 2.005; first-order
        // guesses — explicit Euler, linear extrapolation — needed 2.65 and 2.70).
        // Trapezoidal stage to t + γh, guess l_ce + γh v_start + (γh)²/2 · l̈_mt: the MTU's
        // acceleration from the quadratic through its three stage lengths (the fiber follows
        // the MTU where the tendon is stiff, the common case under load).
        let kh_tr = 0.5 * h_gamma;
        let mtu_acceleration = {
            let rate_gamma = (l_mt.gamma - l_mt.start) / h_gamma;
            let rate_end = (l_mt.end - l_mt.start) / h;
            2.0 * (rate_end - rate_gamma) / (h - h_gamma)
        };
        let l_gamma = self.solve_stage(
            a,
            l_mt.gamma,
            l_ce + kh_tr * v_start,
            kh_tr,
            l_ce + h_gamma * v_start + 0.5 * h_gamma * h_gamma * mtu_acceleration,
        );
        // BDF2 stage to t + h, guess from the quadratic through l_ce (slope v_start) and
        // l_gamma, evaluated at t + h.
        let kh_bdf = (1.0 - g) / (2.0 - g) * h;
        let l_base = (l_gamma - (1.0 - g) * (1.0 - g) * l_ce) / (g * (2.0 - g));
        let curvature = (l_gamma - l_ce - h_gamma * v_start) / (g * g);
        let l_new = self.solve_stage(a, l_mt.end, l_base, kh_bdf, l_ce + h * v_start + curvature);
        StepResult {
            l_ce: l_new,
            v_ce: (l_new - l_base) / kh_bdf,
        }
    }
}

/// Root of a residual that is positive at `lo` and non-positive at `hi` (decreasing through
/// the root): Newton steps, replaced by bisection whenever they leave the shrinking bracket.
/// `force_tol`: |residual| accepted as zero, in the residual's unit.
fn solve_decreasing(
    residual: impl Fn(f64) -> (f64, f64),
    mut lo: f64,
    mut hi: f64,
    guess: f64,
    force_tol: f64,
) -> f64 {
    let mut x = guess.clamp(lo.min(hi), hi.max(lo));
    // |Δ| of the previous step when it was a Newton step (for the convergence-rate test).
    let mut last_newton: Option<f64> = None;
    for _ in 0..MAX_NEWTON_ITERATIONS {
        let (r, dr) = residual(x);
        // force_tol is 1e-13 F_max: far below any physical resolution, and it saves the
        // last iterations that only chase round-off.
        if r.abs() <= force_tol {
            return x;
        }
        if r > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - r / dr;
        let is_newton = newton.is_finite() && newton > lo.min(hi) && newton < hi.max(lo);
        let next = if is_newton { newton } else { 0.5 * (lo + hi) };
        let step = (next - x).abs();
        let tol = LENGTH_TOL + LENGTH_TOL_ULPS * x.abs();
        if step <= tol || (hi - lo).abs() <= tol {
            return next;
        }
        // Quadratic convergence: the error of `next` is ≈ C·step² with C ≈ step/previous²
        // (measured from the last two Newton steps). When that prediction is a tenth of the
        // tolerance, `next` is converged and the residual evaluation that would only
        // confirm it is skipped (about one of three or four evaluations per solve).
        // (Multiplied out — ratio = step/previous < 1/2 and step·ratio² ≤ tol/10 — so
        // that no division sits on the iteration's critical path.)
        if is_newton {
            if let Some(previous) = last_newton {
                let p2 = previous * previous;
                if 2.0 * step < previous && step * step * step <= 0.1 * tol * p2 {
                    return next;
                }
            }
        }
        last_newton = is_newton.then_some(step);
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::muscle::params::GAIT2D_MUSCLES;

    fn soleus() -> MuscleDynamics {
        MuscleDynamics::new(&GAIT2D_MUSCLES[7], &HillParams::default())
    }

    #[test]
    fn equilibrium_balances_forces() {
        let m = soleus();
        for a in [1.0, 0.2, 1e-6] {
            let l = m.static_equilibrium(a, 0.3);
            let f_ce = a * m.f_max * m.force_length.f_iso(l);
            assert!((m.tendon_force(0.3, l) - f_ce).abs() < 1e-6, "a = {a}");
            assert!(m.fiber_velocity(a, 0.3, l).abs() < 1e-6);
        }
    }

    #[test]
    fn slack_tendon_shortens_at_max_velocity() {
        let m = soleus();
        let a = 1.0;
        let l_ce = 0.07;
        let l_mt = 0.30; // l_se = 0.23 < l_ts: slack
        let v = m.fiber_velocity(a, l_mt, l_ce);
        let f_iso = m.force_length.f_iso(l_ce);
        let v_max = m.force_velocity.max_shortening_velocity(a, f_iso) * m.l_opt();
        assert!((v + v_max).abs() < 1e-12);
        let s = m.step(
            a,
            l_ce,
            StageLengths {
                start: l_mt,
                gamma: l_mt,
                end: l_mt,
            },
            1e-4,
        );
        assert!((s.v_ce + v_max).abs() < 0.01 * v_max);
    }

    #[test]
    fn overloaded_ce_yields_without_nan() {
        // Tendon force far above 1.5 F_max: start derivative infinite, backward Euler path.
        let m = soleus();
        let l_mt = 0.245 * 1.2 + 0.055;
        let stage = StageLengths {
            start: l_mt,
            gamma: l_mt,
            end: l_mt,
        };
        let s = m.step(1.0, 0.055, stage, 1e-3);
        assert!(s.l_ce.is_finite() && s.v_ce.is_finite() && s.v_ce > 0.0);
        assert!(m.tendon_force(l_mt, s.l_ce) < 1.5 * m.f_max);
    }
}
