//! `PatientGait`: the human side of KafoOrthosis without the knee loop (SPEC §10) — the
//! gait reference, inverse dynamics at the knee trajectory it receives, passive moments,
//! muscles, load sharing, MISE and J. Its variable table and life cycle; the physics is
//! [`crate::model::patient_gait::PatientGaitModel`], which runs KafoOrthosis's human code.

use super::documentation::*;
use super::groups::{body_variables, FMI_WARNING_STATUS, GAIT_TRIAL_FILE};
use super::model_description::FmuInfo;
use super::slave::{condition_outcome, Experiment, FmuModel, StepOutcome};
use super::trial_parameter::{trial_lifecycle, SavedTrial, TrialParameter};
use super::variables::{float, input, output, Decl, SetContext};
use crate::model::kafo::KafoParameters;
use crate::model::patient_gait::{KneeInputs, PatientGaitModel, PatientState};
use crate::{body_group, frame_group, kafo_params_group, metrics_group, ro, rw, table};

#[derive(Clone, Debug)]
pub struct PatientGait {
    pub model: PatientGaitModel,
    /// `fmi.warning_status`: infeasible episodes as fmi2Warning instead of fmi2OK.
    warning_status: bool,
    /// A failure of the frame shared again after new inputs (reported by the next step).
    pending_error: Option<String>,
    trial: TrialParameter,
}

pub const INFO: FmuInfo = FmuInfo::new("PatientGait", "Patient side of the KAFO loop: gait reference, inverse dynamics at the received knee trajectory, passive moments, muscles, muscle/orthosis load sharing, MISE and J");

pub const TEXT: ModelText = ModelText {
    summary: include_str!("text/PatientGait.summary.html"),
    equations: &[
        KNEE_INPUT,
        INVERSE_DYNAMICS,
        PASSIVE,
        MUSCLES,
        SHARING,
        METRICS,
    ],
    notes: "",
};

type M = PatientGait;
const ALL: &[&str] = &["knee.angle", "knee.velocity", "knee.acceleration"];

impl FmuModel for PatientGait {
    const INFO: &'static FmuInfo = &INFO;
    const TEXT: &'static ModelText = &TEXT;

    #[rustfmt::skip]
    fn variables() -> Vec<(u32, Decl<M>)> {
        let (mut p, mut k) = (kafo_params_group!(|m| m.model.params), metrics_group!(|m| m.model.outputs()));
        let mut f = frame_group!(|m| m.model.outputs().human);
        let b = body_group!(|m| m.model.params.body, m.model.effective_body());
        let mut table = table! {
            0 => p.take("cost.beta"),
            1 => p.take("cost.e_ref"),
            2 => p.take("cost.p_ref"),
            3 => p.take("gait.duration"),
            4 => p.take("patient.body_mass"),
            5 => p.take("patient.weakness"),
            13 => p.take("orthosis.max_torque"),
            16 => p.take("passive.scale"),
            17 => p.take("sharing.weight_muscle"),
            18 => p.take("sharing.weight_orthosis"),
            19 => p.take("sharing.solver"),
            20 => FMI_WARNING_STATUS.with(rw!(|m| m.warning_status)),
            21 => k.take("cost.p_ref_used"),
            22 => k.take("cost.e_ref_used"),
            23 => input("knee.angle", float("rad"), "Knee angle of the orthosis at the communication point").with(rw!(|m| m.model.inputs.angle)),
            24 => input("knee.velocity", float("rad/s"), "Knee angular velocity at the communication point").with(rw!(|m| m.model.inputs.velocity)),
            25 => input("knee.acceleration", float("rad/s2"), "Knee angular acceleration at the communication point (extrapolation inside a step: theta + omega tau + alpha tau^2/2)").with(rw!(|m| m.model.inputs.acceleration)),
            26 => output("knee.angle_ref", float("rad"), "Knee angle reference theta_ref from the gait").with(ro!(|m| m.model.outputs().knee_angle_ref)),
            27 => output("knee.velocity_ref", float("rad/s"), "Knee angular velocity of the reference").with(ro!(|m| m.model.outputs().knee_velocity_ref)),
            28 => output("hip.angle", float("rad"), "Hip angle (on the gait reference)").with(ro!(|m| m.model.outputs().hip_angle)),
            29 => output("ankle.angle", float("rad"), "Ankle angle (on the gait reference)").with(ro!(|m| m.model.outputs().ankle_angle)),
            30 => output("knee.error", float("rad"), "Tracking error e = theta_ref - theta").deps(&["knee.angle"]).with(ro!(|m| m.model.outputs().knee_error)),
            31 => output("joint.torque", float("N.m"), "Net joint torque (hip, knee, ankle) by inverse dynamics at the received knee kinematics").array(3).deps(ALL).with(ro!(|m, i| m.model.outputs().human.net_torque[i])),
            34 => f.take("passive.torque").deps(&["knee.angle", "knee.velocity"]),
            37 => f.take("orthosis.torque").deps(ALL),
            40 => f.take("muscle.activation").deps(ALL),
            48 => f.take("muscle.force").deps(ALL),
            56 => f.take("muscle.power").deps(ALL),
            57 => f.take("orthosis.power").deps(ALL),
            58 => f.take("sharing.residual").deps(ALL),
            59 => f.take("sharing.reserve_torque").deps(ALL),
            62 => k.take("metrics.mise"),
            63 => k.take("metrics.cost"),
            64 => k.take("metrics.cost_muscle"),
            65 => k.take("metrics.cost_tracking"),
            66 => GAIT_TRIAL_FILE.with(rw!(|m| m.trial.file)),
        };
        table.extend(body_variables(b));
        table
    }

    fn defaults() -> Self {
        let (warning_status, pending_error, trial) = (false, None, TrialParameter::default());
        PatientGait {
            model: PatientGaitModel::default(),
            warning_status,
            pending_error,
            trial,
        }
    }

    fn after_set(&mut self, ctx: SetContext, x: &Experiment) {
        if ctx == SetContext::StepComplete || x.initialized {
            let inputs = self.model.inputs;
            if let Err(e) = self.model.set_inputs(inputs) {
                self.pending_error = Some(e);
            }
        } else {
            self.model.restart(x.start_time);
        }
    }

    trial_lifecycle!();

    fn do_step(&mut self, t: f64, h: f64) -> StepOutcome {
        if let Some(e) = self.pending_error.take() {
            return StepOutcome::Discard(format!("at t = {t}: {e}"));
        }
        self.model.set_time(t);
        match self.model.step(h) {
            Ok(message) => condition_outcome(message, self.warning_status),
            Err(msg) => StepOutcome::Discard(msg),
        }
    }

    /// The FMU-level fields, then the model's parameters, inputs and state.
    type Saved = (
        bool,
        Option<String>,
        SavedTrial,
        (KafoParameters, KneeInputs, PatientState),
    );

    fn save(&self) -> Self::Saved {
        let pending = self.pending_error.clone();
        (
            self.warning_status,
            pending,
            self.trial.save(),
            self.model.save(),
        )
    }

    fn restore(
        &mut self,
        (warning_status, pending, trial, model): Self::Saved,
    ) -> Result<(), String> {
        (self.warning_status, self.pending_error) = (warning_status, pending);
        self.model.set_gait(self.trial.restore(trial));
        self.model.restore(model);
        Ok(())
    }
}
