//! Tracking accuracy and cost of SPEC §8.
//!
//! MISE = (1/t_f) ∫₀^{t_f} e² dt over one cycle [rad²], e = θ_ref − θ_k.
//!
//! J = ∫ [β (P_m/P_ref)² + (1 − β)(e/e_ref)²] dt (paper eq. 13, normalized as SPEC §8 says:
//! e_ref = RMS of the reference knee angle about its mean, P_ref = RMS muscle power of the
//! same patient following the reference exactly). Until the human model provides P_m, the
//! cost carries the tracking term only.

/// The definitions of MISE and J as the shipped documentation states them
/// (documentation/index.html is generated from this; tests/documentation.rs checks the
/// FMU's outputs against it).
pub const EQUATIONS: &str = "\
error            e = theta_ref - theta_k                                   [rad]
MISE             MISE = (1/t_f) * integral_{t0}^{t0+t_f} e^2 dt             [rad^2]
                 metrics.mise = (1/t_f) * integral_{t0}^{t} e^2 dt (running; = MISE at t = t0 + t_f)
cost (eq. 13)    J = integral [beta (P_m/P_ref)^2 + (1 - beta) (e/e_ref)^2] dt   [s]
                 metrics.cost_muscle   = beta * integral (P_m/P_ref)^2 dt   (trapezoid on the 1 ms grid)
                 metrics.cost_tracking = (1 - beta) * integral (e/e_ref)^2 dt
                 metrics.cost          = metrics.cost_muscle + metrics.cost_tracking
raw integrals    metrics.squared_error_integral     = integral e^2 dt          [rad^2 s]
                 metrics.squared_power_integral     = integral P_m^2 dt        [W^2 s]
                 metrics.squared_power_sum_integral = integral sum_j (F_j v_ce,j)^2 dt   [W^2 s]
                 (same trapezoids; the paper's literal J = beta * squared_power_integral
                  + (1 - beta) * squared_error_integral, i.e. P_ref = e_ref = 1)
normalizers      e_ref = cost.e_ref, or (0) the RMS of the reference knee angle about its mean
                 P_ref = cost.p_ref, or (0) the RMS muscle power of one cycle of the same
                         patient following the reference exactly (computed at initialization)
";

use crate::check;
/// Running MISE at time t: (1/t_f) ∫₀ᵗ e² dt, equal to MISE at t = t_f.
pub fn mise(squared_error_integral: f64, cycle_duration: f64) -> f64 {
    squared_error_integral / cycle_duration
}

/// Weights and normalizers of J.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostWeights {
    /// β ∈ [0, 1]: weight of muscle power against tracking error.
    pub beta: f64,
    /// e_ref [rad], > 0.
    pub e_ref: f64,
}

impl CostWeights {
    /// Tracking term (1 − β) ∫ (e/e_ref)² dt [s].
    pub fn tracking(&self, squared_error_integral: f64) -> f64 {
        (1.0 - self.beta) * squared_error_integral / (self.e_ref * self.e_ref)
    }

    pub fn validate(&self) -> Result<(), String> {
        check::fraction("cost.beta", self.beta)?;
        check::positive("cost.e_ref", self.e_ref)?;
        Ok(())
    }
}
