//! `LoadSharing`: the muscle/orthosis load-sharing optimizer (SPEC §6) as a parameterized
//! co-simulation block — joint kinematics and net torques in, muscle activations/forces and
//! orthosis torques out. Its variable table and life cycle; the physics is
//! [`crate::model::human::HumanModel`].

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::documentation::*;
use super::groups::*;
use super::model_description::FmuInfo;
use super::slave::{condition_outcome, saved_whole, Experiment, FmuModel, StepOutcome};
use super::variables::{float, input, output, param, Decl, SetContext, BOOLEAN, INT};
use crate::model::human::{
    HumanFrame, HumanModel, HumanParameters, InfeasibleEpisode, RESIDUAL_THRESHOLD,
};
use crate::model::sharing::SolverKind;
use crate::{body_group, frame_group, ro, rw, sharing_group, table};

/// `sharing.solver` values.
pub const SOLVER_STRUCTURED: i32 = 1;
pub const SOLVER_CLARABEL: i32 = 2;

const JOINT_NAMES: [&str; 3] = ["hip", "knee", "ankle"];

/// Parameters of the block: the human/orthosis parameters as the user sees them, plus the
/// switch for the passive moments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoadSharingParameters {
    pub human: HumanParameters,
    /// Subtract M_passive from the net torque (SPEC §5: T = T_net − M_passive).
    pub passive_enabled: bool,
    /// `patient.height`, `patient.thigh_length`, `patient.leg_length` (the others stay 0):
    /// the muscle table (Winter-sized) is scaled with the lower limb, as in KafoOrthosis
    /// and PatientGait ([`crate::model::mechanics::body_dimensions`]).
    #[serde(default)]
    pub body: crate::model::mechanics::BodyDimensions,
}

impl Default for LoadSharingParameters {
    fn default() -> Self {
        LoadSharingParameters {
            human: HumanParameters::default(),
            passive_enabled: true,
            body: Default::default(),
        }
    }
}

impl LoadSharingParameters {
    /// The parameters the human model runs with: with `passive.enabled` false the passive
    /// moments are scaled by 0 (exactly zero, whatever the angles).
    pub fn effective(&self) -> HumanParameters {
        let mut p = self.human.clone();
        p.muscles = p.muscles.scaled(self.effective_body().muscle_scale);
        if !self.passive_enabled {
            p.passive.scale = 0.0;
        }
        p
    }

    /// The body the muscles are scaled for (no gait trial here: Winter's lengths scaled
    /// with the height, unless given).
    pub fn effective_body(&self) -> crate::model::mechanics::EffectiveBody {
        self.body.resolve(&crate::model::gait::coefficients::WINTER)
    }

    /// Every parameter checked, each error naming its variable.
    pub fn validate(&self) -> Result<(), String> {
        self.body.validate()?;
        let h = &self.human;
        let check = |ok: bool, name: String, value: f64, what: &str| {
            if ok {
                Ok(())
            } else {
                Err(format!("'{name}' = {value} {what}"))
            }
        };
        let finite = |name: String, v: f64| check(v.is_finite(), name, v, "must be finite");
        let positive = |name: String, v: f64| {
            check(v.is_finite() && v > 0.0, name, v, "must be finite and > 0")
        };
        let non_negative = |name: String, v: f64| {
            check(
                v.is_finite() && v >= 0.0,
                name,
                v,
                "must be finite and >= 0",
            )
        };
        for (j, &p) in h.weakness.iter().enumerate() {
            check(
                (0.0..=1.0).contains(&p),
                format!("patient.weakness[{}]", j + 1),
                p,
                "must be in [0, 1]",
            )?;
        }
        non_negative("sharing.weight_muscle".into(), h.weights.muscle)?;
        non_negative("sharing.weight_orthosis".into(), h.weights.orthosis)?;
        if h.weights.muscle.max(h.weights.orthosis) <= 0.0 {
            return Err(
                "'sharing.weight_muscle' and 'sharing.weight_orthosis' are both 0; at least one must be > 0"
                    .into(),
            );
        }
        for (k, &t) in h.orthosis_max_torque.iter().enumerate() {
            non_negative(format!("orthosis.max_torque[{}]", k + 1), t)?;
        }
        for (j, m) in h.muscles.muscles.iter().enumerate() {
            let n = |base: &str| format!("{base}[{}]", j + 1);
            positive(n("muscle.max_force"), m.f_max)?;
            positive(n("muscle.optimal_fiber_length"), m.l_ce_opt)?;
            positive(n("muscle.width"), m.width)?;
            positive(n("muscle.tendon_slack_length"), m.l_ts)?;
            positive(n("muscle.reference_length"), m.l0)?;
            finite(n("muscle.moment_arm_hip"), m.moment_arms[0])?;
            finite(n("muscle.moment_arm_knee"), m.moment_arms[1])?;
            finite(n("muscle.moment_arm_ankle"), m.moment_arms[2])?;
        }
        positive("muscle.tendon_strain".into(), h.muscles.hill.eps0)?;
        positive("muscle.b_r".into(), h.muscles.hill.b_r)?;
        non_negative("passive.scale".into(), h.passive.scale)?;
        for (k, &c) in h.passive.damping.iter().enumerate() {
            non_negative(format!("passive.damping[{}]", k + 1), c)?;
        }
        Ok(())
    }
}

/// The continuous inputs, held over a communication step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointInputs {
    /// θ (hip, knee, ankle), rad.
    pub angle: [f64; 3],
    /// θ̇, rad/s.
    pub velocity: [f64; 3],
    /// Net joint torque demand T_net, N·m.
    pub torque: [f64; 3],
}

/// The FMU's model: parameters, inputs, the human model once built, and the last frame.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LoadSharing {
    pub params: LoadSharingParameters,
    pub inputs: JointInputs,
    /// Built from the parameters at the input angles (muscles in static equilibrium).
    human: Option<HumanModel>,
    frame: HumanFrame,
    /// Inside a run of steps whose residual exceeds [`RESIDUAL_THRESHOLD`].
    reserve_episode: InfeasibleEpisode,
    /// `fmi.warning_status`: infeasible episodes as fmi2Warning instead of fmi2OK.
    warning_status: bool,
}

pub const INFO: FmuInfo = FmuInfo::new("LoadSharing", "Muscle/orthosis load sharing by physiological static optimization: joint kinematics and net torques in, Hill-muscle activations and forces and orthosis torques out (Alonso et al. 2012; HosseinNia et al., BIODEVICES 2012)");

pub const TEXT: ModelText = ModelText {
    summary: include_str!("text/LoadSharing.summary.html"),
    equations: &[PASSIVE, MUSCLES, SHARING],
    notes: include_str!("text/LoadSharing.notes.html"),
};

type M = LoadSharing;
#[rustfmt::skip]
const ANGLES_AND_VELOCITIES: &[&str] = &["joint.angle[1]", "joint.angle[2]", "joint.angle[3]", "joint.velocity[1]", "joint.velocity[2]", "joint.velocity[3]"];

impl LoadSharing {
    /// The human model (None until the parameters have been valid once).
    pub fn human(&self) -> Option<&HumanModel> {
        self.human.as_ref()
    }

    /// The last shared frame.
    pub fn frame(&self) -> &HumanFrame {
        &self.frame
    }

    /// Builds the human model from the parameters with the muscles in static equilibrium
    /// at the input angles, and shares one frame.
    fn build(&mut self) -> Result<(), String> {
        self.params.validate()?;
        let human = HumanModel::new(self.params.effective(), self.inputs.angle)?;
        self.human = Some(human);
        self.share()
    }

    /// Shares the current inputs at the muscles' current state.
    fn share(&mut self) -> Result<(), String> {
        let human = self.human.as_mut().ok_or("the model is not initialized")?;
        let i = self.inputs;
        let frame = human.share(i.angle, i.velocity, i.torque)?;
        self.frame = *frame;
        Ok(())
    }

    fn reserve_message(&self, time: f64) -> String {
        let r = self.frame.reserve_torque;
        format!(
            "the torque demand cannot be met by the muscles and the orthosis at t = {}: residual |r| = {:.6e} N.m (reserve {} {:.6} N.m, {} {:.6} N.m, {} {:.6} N.m); reported in sharing.residual, no further warning until it falls below {:e} N.m",
            time,
            self.frame.residual,
            JOINT_NAMES[0],
            r[0],
            JOINT_NAMES[1],
            r[1],
            JOINT_NAMES[2],
            r[2],
            RESIDUAL_THRESHOLD
        )
    }

    /// Updates the episode flag; `Some(message)` when a new episode starts at `time`.
    fn check_reserve(&mut self, time: f64) -> Option<String> {
        self.reserve_episode
            .update(self.frame.residual)
            .then(|| self.reserve_message(time))
    }
}

impl FmuModel for LoadSharing {
    const INFO: &'static FmuInfo = &INFO;
    const TEXT: &'static ModelText = &TEXT;

    #[rustfmt::skip]
    fn variables() -> Vec<(u32, Decl<M>)> {
        let (mut g, mut f) = (sharing_group!(|m| m.params.human), frame_group!(|m| m.frame));
        let mut b = body_group!(|m| m.params.body, m.params.effective_body());
        table! {
            0 => g.take("patient.weakness"),
            8 => SHARING_WEIGHT_MUSCLE.with(rw!(|m| m.params.human.weights.muscle)),
            9 => SHARING_WEIGHT_ORTHOSIS.with(rw!(|m| m.params.human.weights.orthosis)),
            10 => g.take("sharing.solver"),
            11 => g.take("orthosis.max_torque"),
            14 => param("passive.enabled", BOOLEAN, "Subtract the passive joint moments from joint.torque (T = T_net - M_passive); false: the muscles and orthosis share T_net").with(rw!(|m| m.params.passive_enabled)),
            15 => PASSIVE_SCALE.with(rw!(|m| m.params.human.passive.scale)),
            16 => param("passive.damping", float("N.m.s/rad").min(0.0), "Viscous damping c_k of the passive moments per joint (1 hip, 2 knee, 3 ankle), >= 0").array(3).with(rw!(|m, i| m.params.human.passive.damping[i])),
            19 => param("muscle.max_force", float("N").min(0.0), "Maximal isometric force F_max per muscle (SPEC order), > 0").array(8).with(rw!(|m, i| m.params.human.muscles.muscles[i].f_max)),
            27 => param("muscle.optimal_fiber_length", float("m").min(0.0), "Optimal contractile-element length l_ce,opt per muscle, > 0").array(8).with(rw!(|m, i| m.params.human.muscles.muscles[i].l_ce_opt)),
            35 => param("muscle.width", float("1").min(0.0), "Width of the force-length Gaussian per muscle, > 0").array(8).with(rw!(|m, i| m.params.human.muscles.muscles[i].width)),
            43 => param("muscle.tendon_slack_length", float("m").min(0.0), "Tendon slack length l_ts per muscle, > 0").array(8).with(rw!(|m, i| m.params.human.muscles.muscles[i].l_ts)),
            51 => param("muscle.reference_length", float("m").min(0.0), "Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), > 0").array(8).with(rw!(|m, i| m.params.human.muscles.muscles[i].l0)),
            59 => param("muscle.moment_arm_hip", float("m"), "Hip moment arm d_hip per muscle (hip flexor +)").array(8).with(rw!(|m, i| m.params.human.muscles.muscles[i].moment_arms[0])),
            67 => param("muscle.moment_arm_knee", float("m"), "Knee moment arm d_knee per muscle (knee flexor +)").array(8).with(rw!(|m, i| m.params.human.muscles.muscles[i].moment_arms[1])),
            75 => param("muscle.moment_arm_ankle", float("m"), "Ankle moment arm d_ankle per muscle (dorsiflexor +)").array(8).with(rw!(|m, i| m.params.human.muscles.muscles[i].moment_arms[2])),
            83 => param("muscle.tendon_strain", float("1").min(0.0), "Tendon strain eps0 at F_max (k_t = F_max/(eps0 l_ts)^2), > 0 (paper: 3-5 %)").with(rw!(|m| m.params.human.muscles.hill.eps0)),
            84 => MUSCLE_B_R.with(rw!(|m| m.params.human.muscles.hill.b_r)),
            85 => input("joint.angle", float("rad"), "Joint angle theta (1 hip flexion +, 2 knee flexion +, 3 ankle dorsiflexion +) at the communication point, held over the step").array(3).with(rw!(|m, i| m.inputs.angle[i])),
            88 => input("joint.velocity", float("rad/s"), "Joint angular velocity; also extrapolates the angle path theta_in + theta'_in (t - t_c) within a step").array(3).with(rw!(|m, i| m.inputs.velocity[i])),
            91 => input("joint.torque", float("N.m"), "NET joint torque demand T_net (e.g. inverse dynamics; flexor/dorsiflexor +); the passive moment is subtracted inside when passive.enabled").array(3).with(rw!(|m, i| m.inputs.torque[i])),
            94 => f.take("muscle.activation").deps_all(),
            102 => f.take("muscle.force").deps_all(),
            110 => output("muscle.max_force_available", float("N"), "f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)").array(8).with(ro!(|m, i| m.frame.max_force[i])),
            118 => output("muscle.fiber_velocity", float("m/s"), "Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)").array(8).with(ro!(|m, i| m.frame.fiber_velocity[i])),
            126 => f.take("orthosis.torque").deps_all(),
            129 => f.take("muscle.power").deps_all(),
            130 => f.take("orthosis.power").deps_all(),
            131 => f.take("sharing.reserve_torque").deps_all(),
            134 => f.take("sharing.residual").deps_all(),
            135 => output("passive.torque", float("N.m"), "Passive joint moment M_passive per joint (0 when passive.enabled is false)").array(3).deps(ANGLES_AND_VELOCITIES).with(ro!(|m, i| m.frame.passive_torque[i])),
            138 => output("sharing.iterations", INT, "Iterations of the solver that answered the last frame (Newton steps or interior-point iterations)").discrete().deps_all().with(ro!(|m| i32::try_from(m.frame.iterations).unwrap_or(i32::MAX))),
            139 => output("sharing.solver_used", INT, "Solver that answered the last frame: 1 structured, 2 clarabel (0 before the first frame)").discrete().deps_all().with(ro!(|m| m.frame.solver.map_or(0, |s| match s { SolverKind::Structured => SOLVER_STRUCTURED, SolverKind::Clarabel => SOLVER_CLARABEL }))),
            140 => FMI_WARNING_STATUS.with(rw!(|m| m.warning_status)),
            200 => b.take("patient.height"),
            201 => b.take("patient.thigh_length"),
            202 => b.take("patient.leg_length"),
            210 => b.take("patient.effective_height"),
            211 => b.take("patient.effective_thigh_length"),
            212 => b.take("patient.effective_leg_length"),
        }
    }

    fn defaults() -> Self {
        LoadSharing {
            params: LoadSharingParameters::default(),
            inputs: JointInputs::default(),
            human: None,
            frame: HumanFrame::default(),
            reserve_episode: InfeasibleEpisode::default(),
            warning_status: false,
        }
    }

    fn instantiate(_resources: Option<&Path>) -> Result<Self, String> {
        let mut m = Self::defaults();
        // Outputs are defined from the start (default parameters and inputs).
        m.build()?;
        Ok(m)
    }

    fn after_set(&mut self, ctx: SetContext, x: &Experiment) {
        if ctx == SetContext::StepComplete || x.initialized {
            // Inputs at a communication point: the muscles keep their state, the frame is
            // re-shared. A failure keeps the previous outputs; the next step reports it.
            let _ = self.share();
        } else if self.params.validate().is_ok() {
            // Parameters or inputs before/in initialization: outputs follow as soon as the
            // parameters are valid (errors are reported at fmi2ExitInitializationMode).
            let _ = self.build();
        }
    }

    fn exit_initialization(&mut self, x: &Experiment) -> Result<Vec<String>, String> {
        self.reserve_episode = InfeasibleEpisode::default();
        self.build()?;
        Ok(self.check_reserve(x.start_time).into_iter().collect())
    }

    fn do_step(&mut self, t: f64, h: f64) -> StepOutcome {
        let Some(human) = self.human.as_mut() else {
            return StepOutcome::Error("the model is not initialized".into());
        };
        let JointInputs {
            angle, velocity, ..
        } = self.inputs;
        let path = move |tau: f64| -> [f64; 3] {
            std::array::from_fn(|k| angle[k] + velocity[k] * (tau - t))
        };
        human.advance(t, h, &path);
        if let Err(e) = self.share() {
            return StepOutcome::Discard(format!("at t = {}: {e}", t + h));
        }
        condition_outcome(self.check_reserve(t + h), self.warning_status)
    }

    // The whole block is plain data but for the human model, which saves what it
    // cannot derive (see `model::human`).
    saved_whole!();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::slave::{ModelSlave, Slave};

    #[test]
    fn validation_names_the_variable() {
        let mut m = LoadSharing::defaults();
        m.params.human.muscles.muscles[4].f_max = 0.0;
        let x = Experiment::default();
        let e = m.exit_initialization(&x).unwrap_err();
        assert!(e.contains("'muscle.max_force[5]'"), "{e}");
        let mut m = LoadSharing::defaults();
        m.params.human.weights.muscle = 0.0;
        m.params.human.weights.orthosis = 0.0;
        let e = m.exit_initialization(&x).unwrap_err();
        assert!(e.contains("sharing.weight_muscle"), "{e}");
        let mut m = LoadSharing::defaults();
        m.params.human.muscles.hill.b_r = 0.0;
        assert!(m
            .exit_initialization(&x)
            .unwrap_err()
            .contains("muscle.b_r"));
    }

    #[test]
    fn outputs_defined_from_instantiation_and_steps_in_process() {
        let mut s = ModelSlave::<LoadSharing>::new(None).unwrap();
        // Static, standing-like demand: f* > 0 for innervated muscles already.
        assert!(s.get_real(s.vr("muscle.max_force_available[1]")).unwrap() > 0.0);
        assert_eq!(s.get_integer(s.vr("sharing.solver_used")).unwrap(), 1);
        s.setup_experiment(0.0, None);
        s.set_reals(
            &[s.vr("joint.torque[2]"), s.vr("joint.velocity[2]")],
            &[-20.0, 1.0],
            SetContext::InitializationMode,
        )
        .unwrap();
        assert!(s.exit_initialization().unwrap().is_empty());
        for k in 0..10 {
            assert_eq!(s.do_step(k as f64 * 1e-3, 1e-3), StepOutcome::Ok);
        }
        assert!((s.time() - 0.01).abs() < 1e-15);
        assert!(s.get_real(s.vr("sharing.residual")).unwrap() <= RESIDUAL_THRESHOLD);
        assert!(s
            .set_reals(&[s.vr("muscle.b_r")], &[0.52], SetContext::StepComplete)
            .is_err());
    }
}
