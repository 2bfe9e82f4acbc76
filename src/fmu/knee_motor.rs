//! `KneeMotor`: the orthosis knee motor P(s) = K/(s(τs+1)) alone (SPEC §7, §10): motor
//! voltage in, knee angle, velocity and acceleration out. The physics is
//! [`crate::model::motor::Motor`]; the voltage is held over a step, which the motor
//! integrates exactly (closed form, [`Motor::step_exact`]).

use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use super::documentation::ModelText;
use super::model_description::{self, DefaultExperiment, FmuInfo};
use super::slave::{FmuModel, StepOutcome};
use super::variables::{
    Causality as C, RealSpec, SetContext, TableBuilder, Variability as V, VariableTable,
};
use crate::model::kafo::{periodic_start, KafoParameters};
use crate::model::motor::Motor;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KneeMotor {
    pub motor: Motor,
    pub angle_start: f64,
    pub velocity_start: f64,
    /// Input V [V], held over a step.
    pub voltage: f64,
    pub angle: f64,
    pub velocity: f64,
    time: f64,
    start_time: f64,
    initialized: bool,
}

pub const INFO: FmuInfo = FmuInfo {
    model_name: "KneeMotor",
    model_identifier: "KneeMotor",
    description: "Orthosis knee motor P(s)=K/(s(tau s+1)): motor voltage in, knee angle, velocity and acceleration out (exact integration with the voltage held)",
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
    summary: r#"<p>The knee motor of the KafoOrthosis loop as a separate block, so that a master
can couple it with its own controller (or replace it by its own actuator). Connector names
and units are those of KneeController and PatientGait. The default start values are the
fair patient's periodic orbit at t = 0 (k_p = 15, k_i = 20), the state KafoOrthosis starts
from by default.</p>"#,
    equations: &[("Knee motor (SPEC §7)", crate::model::motor::EQUATIONS)],
    notes: r#"<p>The solution is exact for a held voltage (1 - E by expm1), so results do not depend on
the communication step size beyond the hold of the input.</p>"#,
};

type M = KneeMotor;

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
            "motor.gain",
            "Motor gain K of P(s) = K/(s(tau s + 1)), > 0",
            "rad/(V.s)",
            |m, _| m.motor.gain,
            Some(|m, _, v| m.motor.gain = v),
        )),
    );
    par(
        &mut t,
        positive(real(
            1,
            "motor.time_constant",
            "Motor time constant tau of P(s), > 0",
            "s",
            |m, _| m.motor.time_constant,
            Some(|m, _, v| m.motor.time_constant = v),
        )),
    );
    par(
        &mut t,
        real(
            2,
            "knee.angle_start",
            "Knee angle at the start time (default: the fair patient's periodic orbit at t = 0)",
            "rad",
            |m, _| m.angle_start,
            Some(|m, _, v| m.angle_start = v),
        ),
    );
    par(
        &mut t,
        real(
            3,
            "knee.velocity_start",
            "Knee angular velocity at the start time (default: the fair patient's periodic orbit at t = 0)",
            "rad/s",
            |m, _| m.velocity_start,
            Some(|m, _, v| m.velocity_start = v),
        ),
    );
    t.real(
        C::Input,
        V::Continuous,
        real(
            4,
            "motor.voltage",
            "Motor voltage V, held over a communication step",
            "V",
            |m, _| m.voltage,
            Some(|m, _, v| m.voltage = v),
        ),
        0,
        None,
    );
    let out = |t: &mut TableBuilder<M>, spec: RealSpec<M>, deps: Vec<&'static str>| {
        t.real(C::Output, V::Continuous, spec, 0, Some(deps));
    };
    out(
        &mut t,
        real(
            5,
            "knee.angle",
            "Knee angle theta (orthosis = knee)",
            "rad",
            |m, _| m.angle,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            6,
            "knee.velocity",
            "Knee angular velocity omega",
            "rad/s",
            |m, _| m.velocity,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            7,
            "knee.acceleration",
            "Knee angular acceleration (K V - omega)/tau at the current voltage",
            "rad/s2",
            |m, _| m.motor.acceleration(m.velocity, m.voltage),
            None,
        ),
        vec!["motor.voltage"],
    );
    t.build()
}

impl FmuModel for KneeMotor {
    fn info() -> &'static FmuInfo {
        &INFO
    }

    fn text() -> &'static ModelText {
        &TEXT
    }

    fn table() -> &'static VariableTable<Self> {
        static TABLE: OnceLock<VariableTable<KneeMotor>> = OnceLock::new();
        TABLE.get_or_init(build_table)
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
            self.angle = self.angle_start;
            self.velocity = self.velocity_start;
        }
    }

    fn exit_initialization(&mut self) -> Result<Vec<String>, String> {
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
        self.time = self.start_time;
        self.initialized = true;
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
        self.time = t + h;
        StepOutcome::Ok
    }

    fn time(&self) -> f64 {
        self.time
    }

    type Saved = KneeMotor;

    fn save(&self) -> KneeMotor {
        self.clone()
    }

    fn restore(&mut self, saved: KneeMotor) -> Result<(), String> {
        *self = saved;
        Ok(())
    }
}
