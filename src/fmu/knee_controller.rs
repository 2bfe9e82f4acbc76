//! `KneeController`: the PI controller of the orthosis knee alone (SPEC §7, §10): knee
//! reference and measured knee angle in, motor voltage out. The physics is
//! [`crate::model::controller::PiController`]; the inputs are held over a step and the
//! integrator follows them exactly ([`PiController::advance_integral`]).

use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use super::documentation::ModelText;
use super::model_description::{self, DefaultExperiment, FmuInfo};
use super::slave::{FmuModel, StepOutcome};
use super::variables::{
    Causality as C, RealSpec, SetContext, TableBuilder, Variability as V, VariableTable,
};
use crate::model::controller::PiController;
use crate::model::kafo::{periodic_start, KafoParameters};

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
    time: f64,
    start_time: f64,
    initialized: bool,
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

pub const INFO: FmuInfo = FmuInfo {
    model_name: "KneeController",
    model_identifier: "KneeController",
    description: "PI controller of the orthosis knee with optional voltage limit and clamping anti-windup: knee reference and knee angle in, motor voltage out",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.987,
        step_size: 1e-3,
        tolerance: 1e-6,
    },
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
};

pub const TEXT: ModelText = ModelText {
    summary: r#"<p>The PI controller of the KafoOrthosis loop as a separate block, so that a
master can couple it with its own motor, or replace it by its own controller. Connector
names and units are those of KneeMotor and PatientGait. The default integrator start is the
fair patient's periodic orbit at t = 0 (the state KafoOrthosis starts from by default).</p>"#,
    equations: &[(
        "PI controller (SPEC §7)",
        crate::model::controller::EQUATIONS,
    )],
    notes: "",
};

type M = KneeController;

fn real(
    vr: u32,
    name: &'static str,
    description: &'static str,
    unit: &'static str,
    get: fn(&M, usize) -> f64,
    set: Option<fn(&mut M, usize, f64)>,
) -> RealSpec<M> {
    RealSpec {
        vr,
        name,
        description,
        unit: Some(unit),
        min: None,
        max: None,
        get,
        set,
    }
}

fn positive(mut spec: RealSpec<M>) -> RealSpec<M> {
    spec.min = Some(0.0);
    spec
}

fn build_table() -> VariableTable<M> {
    let mut t = TableBuilder::<M>::default();
    let par = |t: &mut TableBuilder<M>, spec: RealSpec<M>| {
        t.real(C::Parameter, V::Fixed, spec, 0, None);
    };
    par(
        &mut t,
        positive(real(
            0,
            "controller.kp",
            "Proportional gain k_p",
            "V/rad",
            |m, _| m.kp,
            Some(|m, _, v| m.kp = v),
        )),
    );
    par(
        &mut t,
        positive(real(
            1,
            "controller.ki",
            "Integral gain k_i",
            "V/(rad.s)",
            |m, _| m.ki,
            Some(|m, _, v| m.ki = v),
        )),
    );
    t.boolean(
        2,
        "motor.use_voltage_limit",
        "Limit the motor voltage to +-motor.voltage_max (with clamping anti-windup)",
        C::Parameter,
        V::Fixed,
        |m, _| m.use_voltage_limit,
        Some(|m, _, v| m.use_voltage_limit = v),
    );
    par(
        &mut t,
        positive(real(
            3,
            "motor.voltage_max",
            "Voltage limit when motor.use_voltage_limit, > 0",
            "V",
            |m, _| m.voltage_max,
            Some(|m, _, v| m.voltage_max = v),
        )),
    );
    par(
        &mut t,
        real(
            4,
            "controller.integral_start",
            "Integrator state z = integral of e at the start time (default: the fair patient's periodic orbit at t = 0)",
            "rad.s",
            |m, _| m.integral_start,
            Some(|m, _, v| m.integral_start = v),
        ),
    );
    let input = |t: &mut TableBuilder<M>, spec: RealSpec<M>| {
        t.real(C::Input, V::Continuous, spec, 0, None);
    };
    input(
        &mut t,
        real(
            5,
            "knee.angle_ref",
            "Knee angle reference, held over a communication step",
            "rad",
            |m, _| m.angle_ref,
            Some(|m, _, v| m.angle_ref = v),
        ),
    );
    input(
        &mut t,
        real(
            6,
            "knee.angle",
            "Measured knee angle, held over a communication step",
            "rad",
            |m, _| m.angle,
            Some(|m, _, v| m.angle = v),
        ),
    );
    input(
        &mut t,
        real(
            7,
            "motor.voltage_disturbance",
            "Voltage added to the PI command before the limit",
            "V",
            |m, _| m.disturbance,
            Some(|m, _, v| m.disturbance = v),
        ),
    );
    t.real(
        C::Output,
        V::Continuous,
        real(
            8,
            "motor.voltage",
            "Motor voltage V = k_p e + k_i z + d (clipped with the limit)",
            "V",
            |m, _| m.voltage(),
            None,
        ),
        0,
        Some(vec![
            "knee.angle_ref",
            "knee.angle",
            "motor.voltage_disturbance",
        ]),
    );
    t.real(
        C::Output,
        V::Continuous,
        real(
            9,
            "controller.integral",
            "Integrator state z",
            "rad.s",
            |m, _| m.integral,
            None,
        ),
        0,
        Some(vec![]),
    );
    t.build()
}

impl FmuModel for KneeController {
    fn info() -> &'static FmuInfo {
        &INFO
    }

    fn text() -> &'static ModelText {
        &TEXT
    }

    fn table() -> &'static VariableTable<Self> {
        static TABLE: OnceLock<VariableTable<KneeController>> = OnceLock::new();
        TABLE.get_or_init(build_table)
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
            time: 0.0,
            start_time: 0.0,
            initialized: false,
        }
    }

    fn model_description() -> &'static (String, String) {
        static MD: OnceLock<(String, String)> = OnceLock::new();
        MD.get_or_init(|| {
            model_description::model_description(&INFO, Self::table(), &Self::defaults())
        })
    }

    fn setup_experiment(&mut self, start_time: f64, _stop_time: Option<f64>) {
        self.start_time = start_time;
        self.time = start_time;
    }

    fn after_set(&mut self, _ctx: SetContext) {
        if !self.initialized {
            self.integral = self.integral_start;
        }
    }

    fn exit_initialization(&mut self) -> Result<Vec<String>, String> {
        self.controller().validate()?;
        if !self.integral_start.is_finite() {
            return Err(format!(
                "controller.integral_start must be finite, got {}",
                self.integral_start
            ));
        }
        self.integral = self.integral_start;
        self.time = self.start_time;
        self.initialized = true;
        Ok(Vec::new())
    }

    fn do_step(&mut self, t: f64, h: f64) -> StepOutcome {
        self.integral = self.controller().advance_integral(
            self.integral,
            self.angle_ref - self.angle,
            self.disturbance,
            h,
        );
        self.time = t + h;
        StepOutcome::Ok
    }

    fn time(&self) -> f64 {
        self.time
    }

    type Saved = KneeController;

    fn save(&self) -> KneeController {
        self.clone()
    }

    fn restore(&mut self, saved: KneeController) -> Result<(), String> {
        *self = saved;
        Ok(())
    }
}
