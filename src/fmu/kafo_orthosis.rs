//! `KafoOrthosis`: the closed-loop model as an FMU — its variable table and life cycle.

use super::documentation::*;
use super::groups::{
    body_variables, FMI_WARNING_STATUS, GAIT_TRIAL_FILE, MOTOR_VOLTAGE_DISTURBANCE,
};
use super::model_description::FmuInfo;
use super::slave::{condition_outcome, Experiment, FmuModel, StepOutcome};
use super::trial_parameter::{trial_lifecycle, SavedTrial, TrialParameter};
use super::variables::{float, input, output, param, Decl, SetContext, BOOLEAN};
use crate::model::kafo::{KafoModel, KafoState};
use crate::{
    body_group, controller_group, frame_group, kafo_params_group, metrics_group, motor_group,
};
use crate::{ro, rw, table};

/// The FMU's model plus its FMU-level parameters.
#[derive(Clone, Debug)]
pub struct KafoOrthosis {
    pub model: KafoModel,
    /// `fmi.warning_status`: infeasible episodes as fmi2Warning instead of fmi2OK.
    warning_status: bool,
    trial: TrialParameter,
}

pub const INFO: FmuInfo = FmuInfo::new("KafoOrthosis", "Stance-control knee-ankle-foot orthosis: gait reference, PI-controlled knee motor P(s)=K/(s(tau s+1)), tracking metrics (HosseinNia et al., BIODEVICES 2012)");

pub const TEXT: ModelText = ModelText {
    summary: include_str!("text/KafoOrthosis.summary.html"),
    equations: &[
        KNEE_LOOP,
        INVERSE_DYNAMICS,
        PASSIVE,
        MUSCLES,
        SHARING,
        METRICS,
    ],
    notes: include_str!("text/KafoOrthosis.notes.html"),
};

type M = KafoOrthosis;
const REF: &[&str] = &["knee.angle_ref_in"];
const BOTH: &[&str] = &["knee.angle_ref_in", "motor.voltage_disturbance"];

impl FmuModel for KafoOrthosis {
    const INFO: &'static FmuInfo = &INFO;
    const TEXT: &'static ModelText = &TEXT;

    #[rustfmt::skip]
    fn variables() -> Vec<(u32, Decl<M>)> {
        let (mut c, mut mo) = (controller_group!(|m| m.model.params), motor_group!(|m| m.model.params.motor));
        let (mut p, mut k, mut f) = (kafo_params_group!(|m| m.model.params), metrics_group!(|m| m.model.outputs()), frame_group!(|m| m.model.outputs().human));
        let b = body_group!(|m| m.model.params.body, m.model.effective_body());
        let mut table = table! {
            0 => c.take("controller.kp"),
            1 => c.take("controller.ki"),
            2 => mo.take("motor.gain"),
            3 => mo.take("motor.time_constant"),
            4 => c.take("motor.use_voltage_limit"),
            5 => c.take("motor.voltage_max"),
            6 => p.take("cost.beta"),
            7 => p.take("cost.e_ref"),
            8 => p.take("gait.duration"),
            9 => param("gait.use_external_reference", BOOLEAN, "Track the input knee.angle_ref_in instead of the embedded gait").with(rw!(|m| m.model.params.use_external_reference)),
            10 => p.take("patient.body_mass"),
            11 => p.take("patient.weakness"),
            19 => param("knee.angle_start_offset", float("rad"), "Initial knee angle minus the reference at the start time").with(rw!(|m| m.model.params.knee_angle_start_offset)),
            20 => param("knee.velocity_start_offset", float("rad/s"), "Initial knee velocity minus the reference velocity at the start time").with(rw!(|m| m.model.params.knee_velocity_start_offset)),
            21 => p.take("cost.p_ref"),
            22 => param("controller.periodic_start", BOOLEAN, "Start on the periodic orbit of the loop (a patient already walking; default) instead of on the reference with the integrator at 0 (a ~20 ms start transient)").with(rw!(|m| m.model.params.periodic_start)),
            23 => param("human.enabled", BOOLEAN, "Couple the human model (inverse dynamics, muscles, load sharing) into each step").with(rw!(|m| m.model.params.human_enabled)),
            24 => p.take("orthosis.max_torque"),
            27 => p.take("passive.scale"),
            28 => p.take("sharing.weight_muscle"),
            29 => p.take("sharing.weight_orthosis"),
            30 => p.take("sharing.solver"),
            31 => k.take("cost.p_ref_used"),
            32 => k.take("cost.e_ref_used"),
            33 => input("knee.angle_ref_in", float("rad"), "External knee reference (used when gait.use_external_reference), knee flexion +").with(rw!(|m| m.model.inputs.knee_angle_ref_in)),
            34 => MOTOR_VOLTAGE_DISTURBANCE.with(rw!(|m| m.model.inputs.voltage_disturbance)),
            35 => output("gait.phase", float("1"), "Phase s = frac(t/t_f) of the gait cycle, 0 = right toe-off").with(ro!(|m| m.model.outputs().phase)),
            36 => output("hip.angle", float("rad"), "Hip flexion angle (follows the gait reference)").with(ro!(|m| m.model.outputs().hip_angle_ref)),
            37 => output("ankle.angle", float("rad"), "Ankle dorsiflexion angle (follows the gait reference)").with(ro!(|m| m.model.outputs().ankle_angle_ref)),
            38 => output("knee.angle_ref", float("rad"), "Knee reference theta_ref, knee flexion +").deps(REF).with(ro!(|m| m.model.outputs().knee_angle_ref)),
            39 => output("knee.velocity_ref", float("rad/s"), "Knee reference velocity (0 with an external reference)").with(ro!(|m| m.model.outputs().knee_velocity_ref)),
            40 => output("knee.angle", float("rad"), "Knee angle theta_k = orthosis motor angle").with(ro!(|m| m.model.outputs().knee_angle)),
            41 => output("knee.velocity", float("rad/s"), "Knee angular velocity").with(ro!(|m| m.model.outputs().knee_velocity)),
            42 => output("knee.acceleration", float("rad/s2"), "Knee angular acceleration").deps(BOTH).with(ro!(|m| m.model.outputs().knee_acceleration)),
            43 => output("knee.error", float("rad"), "Tracking error e = theta_ref - theta_k").deps(REF).with(ro!(|m| m.model.outputs().knee_error)),
            44 => output("motor.voltage", float("V"), "Motor voltage V (after the limit)").deps(BOTH).with(ro!(|m| m.model.outputs().motor_voltage)),
            45 => k.take("metrics.mise"),
            46 => k.take("metrics.cost"),
            47 => k.take("metrics.cost_muscle"),
            48 => k.take("metrics.cost_tracking"),
            49 => output("joint.torque", float("N.m"), "Net joint torque (hip, knee, ankle) by inverse dynamics at the actual knee kinematics").array(3).deps(BOTH).with(ro!(|m, i| m.model.outputs().human.net_torque[i])),
            52 => f.take("passive.torque").deps(BOTH),
            55 => f.take("orthosis.torque").deps(BOTH),
            58 => f.take("muscle.activation").deps(BOTH),
            66 => f.take("muscle.force").deps(BOTH),
            74 => f.take("muscle.power").deps(BOTH),
            75 => f.take("orthosis.power").deps(BOTH),
            76 => f.take("sharing.residual").deps(BOTH),
            90 => p.take("muscle.b_r"),
            91 => output("metrics.squared_error_integral", float("rad2.s"), "Running integral of e^2 from the start time (the tracking term without 1-beta and e_ref)").with(ro!(|m| m.model.outputs().squared_error_integral)),
            92 => output("metrics.squared_power_integral", float("W2.s"), "Running integral of P_m^2 (the muscle term without beta and P_ref; 0 with the human model off)").with(ro!(|m| m.model.outputs().squared_power_integral)),
            93 => output("metrics.squared_power_sum_integral", float("W2.s"), "Running integral of sum_j (F_j v_ce,j)^2, the muscle power squared per muscle (0 with the human model off)").with(ro!(|m| m.model.outputs().squared_power_sum_integral)),
            77 => FMI_WARNING_STATUS.with(rw!(|m| m.warning_status)),
            78 => GAIT_TRIAL_FILE.with(rw!(|m| m.trial.file)),
        };
        table.extend(body_variables(b));
        table
    }

    fn defaults() -> Self {
        let (warning_status, trial) = (false, TrialParameter::default());
        KafoOrthosis {
            model: KafoModel::default(),
            warning_status,
            trial,
        }
    }

    fn after_set(&mut self, ctx: SetContext, x: &Experiment) {
        if ctx == SetContext::StepComplete || x.initialized {
            // Inputs only: the state stays, feed-through outputs follow.
            self.model.refresh_outputs();
        } else {
            // Parameters may have changed the initial state.
            self.model.restart(x.start_time);
        }
    }

    trial_lifecycle!();

    fn do_step(&mut self, t: f64, h: f64) -> StepOutcome {
        self.model.set_time(t);
        match self.model.step(h) {
            Ok(report) => condition_outcome(report.infeasible, self.warning_status),
            Err(msg) => StepOutcome::Discard(msg),
        }
    }

    /// A step changes the model's step state only (see `KafoModel::copy_step_state_into`).
    fn checkpoint(&self, checkpoint: &mut Self) {
        self.model.copy_step_state_into(&mut checkpoint.model);
    }

    fn rollback(&mut self, checkpoint: &Self) {
        checkpoint.model.copy_step_state_into(&mut self.model);
    }

    /// The FMU-level parameters and the model's state.
    type Saved = (bool, SavedTrial, KafoState);

    fn save(&self) -> Self::Saved {
        (self.warning_status, self.trial.save(), self.model.save())
    }

    fn restore(&mut self, (warning_status, trial, model): Self::Saved) -> Result<(), String> {
        self.warning_status = warning_status;
        self.model.set_gait(self.trial.restore(trial));
        self.model.restore(model);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::slave::{ModelSlave, Slave};

    #[test]
    fn one_cycle_in_process() {
        let mut s = ModelSlave::<KafoOrthosis>::new(None).unwrap();
        s.setup_experiment(0.0, Some(0.987));
        s.exit_initialization().unwrap();
        for k in 0..987 {
            let outcome = s.do_step(k as f64 * 1e-3, 1e-3);
            assert!(
                matches!(outcome, StepOutcome::Ok | StepOutcome::Warning(_)),
                "{outcome:?}"
            );
        }
        let mise = s.get_real(s.vr("metrics.mise")).unwrap();
        assert!(mise > 0.0 && mise < 0.01, "MISE {mise}");
        // Fixed parameters are refused after initialization, inputs are not.
        assert!(s
            .set_reals(&[s.vr("controller.kp")], &[1.0], SetContext::StepComplete)
            .is_err());
        assert!(s
            .set_reals(
                &[s.vr("motor.voltage_disturbance")],
                &[1.0],
                SetContext::StepComplete
            )
            .is_ok());
        assert!(s
            .set_reals(
                &[s.vr("motor.voltage_disturbance")],
                &[f64::NAN],
                SetContext::StepComplete
            )
            .is_err());
        assert!(s.get_boolean(s.vr("controller.kp")).is_err());
    }
}
