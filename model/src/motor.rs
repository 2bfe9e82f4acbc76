//! Orthosis knee motor (SPEC §7): P(s) = θ_o / V = K / (s (τ s + 1)).
//!
//! In the time domain: θ̇ = ω, τ ω̇ + ω = K V. K in rad/(V·s), τ in s.

/// The knee motor on its own (the KneeMotor FMU), as its documentation states it.
pub const EQUATIONS: &str = "\
motor          P(s) = theta/V = K / (s (tau s + 1)):  theta' = omega,  tau omega' + omega = K V
step (V held)  E = exp(-h/tau)
               omega(t+h) = K V + (omega(t) - K V) E
               theta(t+h) = theta(t) + K V h + (omega(t) - K V) tau (1 - E)
outputs        knee.angle = theta, knee.velocity = omega,
               knee.acceleration = (K V - omega)/tau   (direct feed-through of motor.voltage)
start          theta(t0) = knee.angle_start, omega(t0) = knee.velocity_start
";

use crate::check;
use serde::{Deserialize, Serialize};

/// Parameters of the first-order-lag-plus-integrator motor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Motor {
    /// K, steady-state speed per volt [rad/(V·s)].
    pub gain: f64,
    /// τ, mechanical time constant [s].
    pub time_constant: f64,
}

impl Default for Motor {
    /// The paper's motor: K = 3.58 rad/(V·s), τ = 0.01 s.
    fn default() -> Self {
        Motor {
            gain: 3.58,
            time_constant: 0.01,
        }
    }
}

impl Motor {
    /// ω̇ = (K V − ω) / τ.
    pub fn acceleration(&self, velocity: f64, voltage: f64) -> f64 {
        (self.gain * voltage - velocity) / self.time_constant
    }

    /// Exact solution over h with the voltage V held: with E = e^(−h/τ),
    /// ω(h) = K V + (ω₀ − K V) E and θ(h) = θ₀ + K V h + (ω₀ − K V) τ (1 − E)
    /// (1 − E and the difference are taken with `expm1` so a short step loses no digits).
    pub fn step_exact(&self, angle: f64, velocity: f64, voltage: f64, h: f64) -> (f64, f64) {
        let w_inf = self.gain * voltage;
        let one_minus_e = -(-h / self.time_constant).exp_m1();
        let dw = velocity - w_inf;
        (
            angle + w_inf * h + dw * self.time_constant * one_minus_e,
            velocity - dw * one_minus_e,
        )
    }

    pub fn validate(&self) -> Result<(), String> {
        check::positive("motor.gain", self.gain)?;
        check::positive("motor.time_constant", self.time_constant)?;
        Ok(())
    }
}
