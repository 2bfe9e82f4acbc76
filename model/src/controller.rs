//! PI controller of the orthosis knee (SPEC §7): C(s) = k_p + k_i / s on e = θ_ref − θ_k,
//! with an optional symmetric voltage limit and conditional-integration anti-windup.

/// The PI controller on its own (the KneeController FMU), as its documentation states it.
pub const EQUATIONS: &str = "\
error            e = knee.angle_ref - knee.angle
command          u = k_p e + k_i z + d              (d = motor.voltage_disturbance)
output           motor.voltage = u, or clamp(u, -V_max, V_max) with motor.use_voltage_limit
                 (direct feed-through of the inputs at a communication point)
integrator       z' = e while |u| < V_max (or without limit), z' = 0 while saturated
                 (clamping anti-windup); z(t0) = controller.integral_start
step             the inputs are held over [t, t+h]: z(t+h) = z(t) + e h, stopped exactly
                 where u reaches the limit; when the inputs at t+h are set, the step is
                 taken again with the mean (e(t) + e(t+h))/2 held (the trapezoid)
";

use crate::check;
use serde::{Deserialize, Serialize};

/// Gains and limit of the PI controller.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PiController {
    /// Proportional gain k_p [V/rad].
    pub kp: f64,
    /// Integral gain k_i [V/(rad·s)].
    pub ki: f64,
    /// |V| ≤ limit when `Some`; `None` is the paper's unlimited amplifier.
    pub voltage_limit: Option<f64>,
}

impl Default for PiController {
    /// The paper's β = 0.5 ("fair") gains: k_p = 15, k_i = 20.
    fn default() -> Self {
        PiController {
            kp: 15.0,
            ki: 20.0,
            voltage_limit: None,
        }
    }
}

/// Which branch of the saturation the loop is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Saturation {
    Linear,
    High,
    Low,
}

impl PiController {
    /// Unsaturated command u = k_p e + k_i ∫e plus the external voltage disturbance d.
    pub fn command(&self, error: f64, integral: f64, disturbance: f64) -> f64 {
        self.kp * error + self.ki * integral + disturbance
    }

    /// The branch the command u lies on.
    pub fn saturation(&self, command: f64) -> Saturation {
        match self.voltage_limit {
            Some(limit) if command > limit => Saturation::High,
            Some(limit) if command < -limit => Saturation::Low,
            _ => Saturation::Linear,
        }
    }

    /// The voltage applied to the motor: u clipped to the limit.
    pub fn voltage(&self, command: f64) -> f64 {
        match self.voltage_limit {
            Some(limit) => command.clamp(-limit, limit),
            None => command,
        }
    }

    /// The integrator z = ∫e dt after h with the error e and disturbance d held, exactly
    /// (clamping anti-windup: ż = e while the command lies inside the limit, ż = 0 while it
    /// is beyond it). With held inputs u(t) = k_p e + k_i (z + e t) + d is linear in t, so
    /// z stops where u reaches the limit.
    pub fn advance_integral(&self, integral: f64, error: f64, disturbance: f64, h: f64) -> f64 {
        let next = integral + error * h;
        let Some(limit) = self.voltage_limit else {
            return next;
        };
        match self.saturation(self.command(error, integral, disturbance)) {
            Saturation::Linear => {}
            // Beyond the limit and moving further out: frozen. Moving back in: the
            // conditional integration of the knee loop freezes it too (ż = 0 while saturated).
            _ => return integral,
        }
        let bound = match self.saturation(self.command(error, next, disturbance)) {
            Saturation::Linear => return next,
            Saturation::High => limit,
            Saturation::Low => -limit,
        };
        // k_i > 0 here: with k_i = 0 the command does not depend on z.
        (bound - self.kp * error - disturbance) / self.ki
    }

    pub fn validate(&self) -> Result<(), String> {
        check::non_negative("controller.kp", self.kp)?;
        check::non_negative("controller.ki", self.ki)?;
        if let Some(limit) = self.voltage_limit {
            check::positive("motor.voltage_max", limit)?;
        }
        Ok(())
    }
}
