//! `KneeController`: the PI controller of the orthosis knee alone (SPEC §7, §10): knee
//! reference and measured knee angle in, motor voltage out. The physics is
//! [`crate::model::controller::PiController`]; the inputs are held over a step and the
//! integrator follows them exactly ([`PiController::advance_integral`]). When the master
//! sets the inputs at the step's end, z over that step is taken again with the trapezoid
//! of the errors at both ends (second order instead of first: the held rectangle is one
//! side or the other of ∫e dt depending on whether a master passes the inputs of the
//! step's start or end).

use serde::{Deserialize, Serialize};

use super::documentation::*;
use super::groups::MOTOR_VOLTAGE_DISTURBANCE;
use super::model_description::FmuInfo;
use super::slave::{saved_whole, Experiment, FmuModel, StepOutcome};
use super::variables::{float, input, output, param, Decl, SetContext};
use crate::model::controller::PiController;
use crate::model::kafo::{periodic_start, KafoParameters};
use crate::{controller_group, ro, rw, table};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KneeController {
    pub kp: f64,
    pub ki: f64,
    pub use_voltage_limit: bool,
    pub voltage_max: f64,
    pub integral_start: f64,
    /// Inputs, held over a step.
    pub angle_ref: f64,
    pub angle: f64,
    pub disturbance: f64,
    /// z = ∫e dt [rad·s].
    pub integral: f64,
    /// The step last taken: z, e and d at its start and its size, so that z is taken
    /// again with the trapezoid when the inputs at its end are set.
    pub open: Option<OpenStep>,
}

/// The start of the step last taken.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OpenStep {
    pub integral: f64,
    pub error: f64,
    pub disturbance: f64,
    pub h: f64,
}

impl KneeController {
    pub fn controller(&self) -> PiController {
        PiController {
            kp: self.kp,
            ki: self.ki,
            voltage_limit: self.use_voltage_limit.then_some(self.voltage_max),
        }
    }

    /// V for the current inputs and integrator.
    pub fn voltage(&self) -> f64 {
        let pi = self.controller();
        pi.voltage(pi.command(self.angle_ref - self.angle, self.integral, self.disturbance))
    }
}

pub const INFO: FmuInfo = FmuInfo::new("KneeController", "PI controller of the orthosis knee with optional voltage limit and clamping anti-windup: knee reference and knee angle in, motor voltage out");

pub const TEXT: ModelText = ModelText {
    summary: include_str!("text/KneeController.summary.html"),
    equations: &[CONTROLLER],
    notes: "",
};

type M = KneeController;

impl FmuModel for KneeController {
    const INFO: &'static FmuInfo = &INFO;
    const TEXT: &'static ModelText = &TEXT;

    #[rustfmt::skip]
    fn variables() -> Vec<(u32, Decl<M>)> {
        let mut g = controller_group!(|m| m);
        table! {
            0 => g.take("controller.kp"),
            1 => g.take("controller.ki"),
            2 => g.take("motor.use_voltage_limit"),
            3 => g.take("motor.voltage_max"),
            4 => param("controller.integral_start", float("rad.s"), "Integrator state z = integral of e at the start time (default: the fair patient's periodic orbit at t = 0)").with(rw!(|m| m.integral_start)),
            5 => input("knee.angle_ref", float("rad"), "Knee angle reference, held over a communication step").with(rw!(|m| m.angle_ref)),
            6 => input("knee.angle", float("rad"), "Measured knee angle, held over a communication step").with(rw!(|m| m.angle)),
            7 => MOTOR_VOLTAGE_DISTURBANCE.with(rw!(|m| m.disturbance)),
            8 => output("motor.voltage", float("V"), "Motor voltage V = k_p e + k_i z + d (clipped with the limit)").deps(&["knee.angle_ref", "knee.angle", "motor.voltage_disturbance"]).with(ro!(|m| m.voltage())),
            9 => output("controller.integral", float("rad.s"), "Integrator state z").with(ro!(|m| m.integral)),
        }
    }

    fn defaults() -> Self {
        let p = KafoParameters::default();
        let z0 = periodic_start(&p, 0.0).map_or(0.0, |s| s.integral);
        KneeController {
            kp: p.kp,
            ki: p.ki,
            use_voltage_limit: p.use_voltage_limit,
            voltage_max: p.voltage_max,
            integral_start: z0,
            angle_ref: 0.0,
            angle: 0.0,
            disturbance: 0.0,
            integral: z0,
            open: None,
        }
    }

    fn after_set(&mut self, _ctx: SetContext, x: &Experiment) {
        if !x.initialized {
            self.integral = self.integral_start;
            self.open = None;
        } else if let Some(o) = self.open {
            // The inputs at the end of the step: z over it by the trapezoid of e (the mean
            // error held, with the same clamping).
            self.integral = self.controller().advance_integral(
                o.integral,
                0.5 * (o.error + (self.angle_ref - self.angle)),
                0.5 * (o.disturbance + self.disturbance),
                o.h,
            );
        }
    }

    fn exit_initialization(&mut self, _x: &Experiment) -> Result<Vec<String>, String> {
        self.controller().validate()?;
        if !self.integral_start.is_finite() {
            return Err(format!(
                "controller.integral_start must be finite, got {}",
                self.integral_start
            ));
        }
        self.integral = self.integral_start;
        self.open = None;
        Ok(Vec::new())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> StepOutcome {
        let error = self.angle_ref - self.angle;
        self.open = Some(OpenStep {
            integral: self.integral,
            error,
            disturbance: self.disturbance,
            h,
        });
        self.integral =
            self.controller()
                .advance_integral(self.integral, error, self.disturbance, h);
        StepOutcome::Ok
    }

    saved_whole!();
}
