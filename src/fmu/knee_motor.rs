//! `KneeMotor`: the orthosis knee motor P(s) = K/(s(τs+1)) alone (SPEC §7, §10): motor
//! voltage in, knee angle, velocity and acceleration out. The physics is
//! [`crate::model::motor::Motor`]; the voltage is held over a step, which the motor
//! integrates exactly (closed form, [`Motor::step_exact`]).

use serde::{Deserialize, Serialize};

use super::documentation::*;
use super::model_description::FmuInfo;
use super::slave::{saved_whole, Experiment, FmuModel, StepOutcome};
use super::variables::{float, input, output, param, Decl, SetContext};
use crate::model::kafo::{periodic_start, KafoParameters};
use crate::model::motor::Motor;
use crate::{motor_group, ro, rw, table};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KneeMotor {
    pub motor: Motor,
    pub angle_start: f64,
    pub velocity_start: f64,
    /// Input V [V], held over a step.
    pub voltage: f64,
    pub angle: f64,
    pub velocity: f64,
}

pub const INFO: FmuInfo = FmuInfo::new("KneeMotor", "Orthosis knee motor P(s)=K/(s(tau s+1)): motor voltage in, knee angle, velocity and acceleration out (exact integration with the voltage held)");

pub const TEXT: ModelText = ModelText {
    summary: include_str!("text/KneeMotor.summary.html"),
    equations: &[MOTOR],
    notes: include_str!("text/KneeMotor.notes.html"),
};

type M = KneeMotor;

impl FmuModel for KneeMotor {
    const INFO: &'static FmuInfo = &INFO;
    const TEXT: &'static ModelText = &TEXT;

    #[rustfmt::skip]
    fn variables() -> Vec<(u32, Decl<M>)> {
        let mut g = motor_group!(|m| m.motor);
        table! {
            0 => g.take("motor.gain"),
            1 => g.take("motor.time_constant"),
            2 => param("knee.angle_start", float("rad"), "Knee angle at the start time (default: the fair patient's periodic orbit at t = 0)").with(rw!(|m| m.angle_start)),
            3 => param("knee.velocity_start", float("rad/s"), "Knee angular velocity at the start time (default: the fair patient's periodic orbit at t = 0)").with(rw!(|m| m.velocity_start)),
            4 => input("motor.voltage", float("V"), "Motor voltage V, held over a communication step").with(rw!(|m| m.voltage)),
            5 => output("knee.angle", float("rad"), "Knee angle theta (orthosis = knee)").with(ro!(|m| m.angle)),
            6 => output("knee.velocity", float("rad/s"), "Knee angular velocity omega").with(ro!(|m| m.velocity)),
            7 => output("knee.acceleration", float("rad/s2"), "Knee angular acceleration (K V - omega)/tau at the current voltage").deps(&["motor.voltage"]).with(ro!(|m| m.motor.acceleration(m.velocity, m.voltage))),
        }
    }

    fn defaults() -> Self {
        let start = periodic_start(&KafoParameters::default(), 0.0)
            .unwrap_or_else(|_| crate::model::knee_loop::LoopState::default_zero());
        KneeMotor {
            motor: Motor::default(),
            angle_start: start.angle,
            velocity_start: start.velocity,
            voltage: 0.0,
            angle: start.angle,
            velocity: start.velocity,
        }
    }

    fn after_set(&mut self, _ctx: SetContext, x: &Experiment) {
        if !x.initialized {
            self.angle = self.angle_start;
            self.velocity = self.velocity_start;
        }
    }

    fn exit_initialization(&mut self, _x: &Experiment) -> Result<Vec<String>, String> {
        self.motor.validate()?;
        for (name, v) in [
            ("knee.angle_start", self.angle_start),
            ("knee.velocity_start", self.velocity_start),
        ] {
            if !v.is_finite() {
                return Err(format!("{name} must be finite, got {v}"));
            }
        }
        self.angle = self.angle_start;
        self.velocity = self.velocity_start;
        Ok(Vec::new())
    }

    fn do_step(&mut self, t: f64, h: f64) -> StepOutcome {
        let (angle, velocity) = self
            .motor
            .step_exact(self.angle, self.velocity, self.voltage, h);
        if !(angle.is_finite() && velocity.is_finite()) {
            return StepOutcome::Discard(format!(
                "non-finite knee state after the step from t = {t} (voltage {})",
                self.voltage
            ));
        }
        self.angle = angle;
        self.velocity = velocity;
        StepOutcome::Ok
    }

    saved_whole!();
}
