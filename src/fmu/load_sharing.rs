//! `LoadSharing`: the muscle/orthosis load-sharing optimizer (SPEC §6) as a parameterized
//! co-simulation block — joint kinematics and net torques in, muscle activations/forces and
//! orthosis torques out. Its variable table and life cycle; the physics is
//! [`crate::model::human::HumanModel`].

use std::path::Path;
use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use super::documentation::ModelText;
use super::model_description::{self, DefaultExperiment, FmuInfo};
use super::patient_body;
use super::slave::{condition_outcome, FmuModel, StepOutcome};
use super::variables::{
    Causality as C, RealSpec, SetContext, TableBuilder, Variability as V, VariableTable,
};
use crate::model::human::{
    HumanFrame, HumanModel, HumanParameters, InfeasibleEpisode, RESIDUAL_THRESHOLD,
};
use crate::model::sharing::{SolverChoice, SolverKind};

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
    time: f64,
    start_time: f64,
    initialized: bool,
    /// Inside a run of steps whose residual exceeds [`RESIDUAL_THRESHOLD`].
    reserve_episode: InfeasibleEpisode,
    /// `fmi.warning_status`: infeasible episodes as fmi2Warning instead of fmi2OK.
    warning_status: bool,
}

pub const INFO: FmuInfo = FmuInfo {
    model_name: "LoadSharing",
    model_identifier: "LoadSharing",
    description: "Muscle/orthosis load sharing by physiological static optimization: joint kinematics and net torques in, Hill-muscle activations and forces and orthosis torques out (Alonso et al. 2012; HosseinNia et al., BIODEVICES 2012)",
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
    summary: r#"<p>The load-sharing step of "physiological static optimization" (Alonso et
al. 2012, as used by HosseinNia, Romero, Vinagre, Alonso and Tejado, BIODEVICES 2012) as a
parameterized block for co-simulation with other gait or device models. Inputs are the
joint angles, velocities and <em>net</em> joint torques (hip, knee, ankle), e.g. from an
inverse-dynamics model. The block keeps the contraction dynamics of eight Hill-type muscle
groups (van den Bogert's gait2d set: 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings,
5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus) integrated at the patient's full
activation a = p (weakness factors <code>patient.weakness</code>), which gives the largest
force f*<sub>j</sub>(t) each muscle can develop along the motion. Every step it then shares
the active torque between the muscles (F<sub>j</sub> = a<sub>j</sub> f*<sub>j</sub>) and a
powered orthosis (|T<sub>o,k</sub>| &le; T*<sub>o,k</sub>) by minimizing the squared
mechanical power. A demand the muscles and orthosis cannot meet is carried by reserve
torques, reported in <code>sharing.residual</code>; the step still succeeds.</p>
<p><strong>The torque input is the net torque.</strong> When <code>passive.enabled</code>
(default) the passive joint moments M<sub>passive</sub>(&theta;, &theta;&#775;) (Riener &amp;
Edrich 1999 elastic moments with knee-stop rate 0.150/deg, plus viscous damping, times
<code>passive.scale</code>) are subtracted inside: the muscles and orthosis share
T = T<sub>net</sub> &minus; M<sub>passive</sub>. They are reported in
<code>passive.torque</code>. With <code>passive.enabled</code> = false, T = T<sub>net</sub>
and <code>passive.torque</code> is 0.</p>"#,
    equations: &[
        (
            "Passive moments (SPEC §5)",
            crate::model::passive::EQUATIONS,
        ),
        ("Muscles (SPEC §5)", crate::model::muscle::EQUATIONS),
        ("Load sharing (SPEC §6)", crate::model::sharing::EQUATIONS),
    ],
    notes: r#"<p><strong>Regularization.</strong> The physiological cost's Hessian is only positive
semidefinite (v<sub>ce</sub> or &theta;&#775; can be 0). The regularization evaluates the power
with a velocity floor (v_eps for fibres, thd_eps for joints) and adds a power floor eta per
unit activation, so the Hessian is diagonal positive definite, the solution unique and
Lipschitz in time, and a variable that cannot contribute (f* = 0, T*<sub>o</sub> = 0) is
exactly zero. <strong>Reserves.</strong> The penalty w1|r| is exact: whenever the demand
can be met (with multipliers below w1) the reserves are exactly zero and the answer is the
equality-constrained optimum; otherwise the reserve takes exactly what the muscles and
orthosis cannot give (e.g. with f* = 0: r = T &minus; clamp(T, &plusmn;T*<sub>o</sub>)), the
quadratic part spreading an excess over the joints.</p>
<p><strong>Solvers</strong> (<code>sharing.solver</code>): 1 = a structured exact dual
semismooth-Newton solver for this shape (diagonal Hessian, three equalities, boxes), whose
every answer is certified by the KKT conditions, with clarabel as the fallback when it
cannot certify (default); 2 = clarabel (interior point) only, the reference.
<code>sharing.solver_used</code> reports which one answered the last frame,
<code>sharing.iterations</code> its iterations.</p>
<p><strong>Time stepping.</strong> Over a communication step [t<sub>c</sub>,
t<sub>c</sub>+h] the inputs are held; the joint angles seen by the contraction dynamics
follow the straight line &theta;(t) = &theta;<sub>in</sub> + &theta;&#775;<sub>in</sub>
(t &minus; t<sub>c</sub>) (the velocity input extrapolates the path). After the muscles have
been advanced to t<sub>c</sub>+h the frame is shared with the held inputs (&theta;<sub>in</sub>,
&theta;&#775;<sub>in</sub>, T<sub>net,in</sub>) and f*(t<sub>c</sub>+h). Setting inputs at a
communication point re-shares the frame at once with the new inputs and the muscles'
current state (outputs depend directly on the inputs; f* does not). At
fmi2ExitInitializationMode the muscles start in static equilibrium (v<sub>ce</sub> = 0) at
the input angles and one frame is shared, so every output is defined at the start time
(and already in initialization mode once the parameters are valid).</p>
<p><strong>Status.</strong> A step whose residual exceeds 1e-6 N·m returns fmi2OK and logs
the episode once (logStatusWarning); the residual output keeps reporting it until a step's
residual is back below the threshold. With <code>fmi.warning_status</code> = true the first
step of each episode returns fmi2Warning instead. A solver failure (e.g. inputs so large that the muscle forces overflow) returns
fmi2Discard with the reason. All parameters are checked at fmi2ExitInitializationMode,
with a message naming the offending variable.</p>
<p><strong>B<sub>r</sub>.</strong> The default 5.2 s<sup>&minus;1</sup> is van Soest and
Bobbert's value (maximal shortening velocity &asymp; 12.7 l<sub>opt</sub>/s); the paper
prints 0.52, which gives only &asymp; 1.3 l<sub>opt</sub>/s, slower than a normal swing
knee. Set <code>muscle.b_r</code> = 0.52 to reproduce the printed value.</p>"#,
};

type M = LoadSharing;

fn real(
    vr: u32,
    name: &'static str,
    description: &'static str,
    unit: Option<&'static str>,
    get: fn(&M, usize) -> f64,
    set: Option<fn(&mut M, usize, f64)>,
) -> RealSpec<M> {
    RealSpec {
        vr,
        name,
        description,
        unit,
        min: None,
        max: None,
        get,
        set,
    }
}

fn bounded(mut spec: RealSpec<M>, min: Option<f64>, max: Option<f64>) -> RealSpec<M> {
    spec.min = min;
    spec.max = max;
    spec
}

const ANGLES_AND_VELOCITIES: [&str; 6] = [
    "joint.angle[1]",
    "joint.angle[2]",
    "joint.angle[3]",
    "joint.velocity[1]",
    "joint.velocity[2]",
    "joint.velocity[3]",
];

impl patient_body::HasBody for LoadSharing {
    fn body(&self) -> &crate::model::mechanics::BodyDimensions {
        &self.params.body
    }
    fn body_mut(&mut self) -> &mut crate::model::mechanics::BodyDimensions {
        &mut self.params.body
    }
    fn effective_body(&self) -> crate::model::mechanics::EffectiveBody {
        self.params.effective_body()
    }
}

fn build_table() -> VariableTable<M> {
    let mut t = TableBuilder::<M>::default();
    // Parameters: `count` 0 = scalar, 3 = per joint, 8 = per muscle.
    let par = |t: &mut TableBuilder<M>, spec: RealSpec<M>, count: usize| {
        t.real(C::Parameter, V::Fixed, spec, count, None);
    };
    par(
        &mut t,
        bounded(
            real(
                0,
                "patient.weakness",
                "Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)",
                Some("1"),
                |m, i| m.params.human.weakness[i],
                Some(|m, i, v| m.params.human.weakness[i] = v),
            ),
            Some(0.0),
            Some(1.0),
        ),
        8,
    );
    par(
        &mut t,
        bounded(
            real(
                8,
                "sharing.weight_muscle",
                "Weight w_mt of the muscle power term of the sharing cost, >= 0",
                Some("1"),
                |m, _| m.params.human.weights.muscle,
                Some(|m, _, v| m.params.human.weights.muscle = v),
            ),
            Some(0.0),
            None,
        ),
        0,
    );
    par(
        &mut t,
        bounded(
            real(
                9,
                "sharing.weight_orthosis",
                "Weight w_o of the orthosis power term of the sharing cost, >= 0 (not both weights 0)",
                Some("1"),
                |m, _| m.params.human.weights.orthosis,
                Some(|m, _, v| m.params.human.weights.orthosis = v),
            ),
            Some(0.0),
            None,
        ),
        0,
    );
    t.integer(
        10,
        "sharing.solver",
        "QP solver: 1 = structured exact solver, KKT-certified, clarabel fallback (default); 2 = clarabel only (reference)",
        C::Parameter,
        V::Fixed,
        (Some(SOLVER_STRUCTURED), Some(SOLVER_CLARABEL)),
        |m, _| match m.params.human.solver {
            SolverChoice::Structured => SOLVER_STRUCTURED,
            SolverChoice::Clarabel => SOLVER_CLARABEL,
        },
        Some(|m, _, v| {
            m.params.human.solver = if v == SOLVER_CLARABEL {
                SolverChoice::Clarabel
            } else {
                SolverChoice::Structured
            }
        }),
    );
    par(
        &mut t,
        bounded(
            real(
                11,
                "orthosis.max_torque",
                "Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), >= 0; 0 = no actuator at that joint",
                Some("N.m"),
                |m, i| m.params.human.orthosis_max_torque[i],
                Some(|m, i, v| m.params.human.orthosis_max_torque[i] = v),
            ),
            Some(0.0),
            None,
        ),
        3,
    );
    t.boolean(
        14,
        "passive.enabled",
        "Subtract the passive joint moments from joint.torque (T = T_net - M_passive); false: the muscles and orthosis share T_net",
        C::Parameter,
        V::Fixed,
        |m, _| m.params.passive_enabled,
        Some(|m, _, v| m.params.passive_enabled = v),
    );
    par(
        &mut t,
        bounded(
            real(
                15,
                "passive.scale",
                "passive_scale: factor on the passive moments (elastic and damping), >= 0 (SCI patients: > 1)",
                Some("1"),
                |m, _| m.params.human.passive.scale,
                Some(|m, _, v| m.params.human.passive.scale = v),
            ),
            Some(0.0),
            None,
        ),
        0,
    );
    par(
        &mut t,
        bounded(
            real(
                16,
                "passive.damping",
                "Viscous damping c_k of the passive moments per joint (1 hip, 2 knee, 3 ankle), >= 0",
                Some("N.m.s/rad"),
                |m, i| m.params.human.passive.damping[i],
                Some(|m, i, v| m.params.human.passive.damping[i] = v),
            ),
            Some(0.0),
            None,
        ),
        3,
    );
    par(
        &mut t,
        bounded(
            real(
                19,
                "muscle.max_force",
                "Maximal isometric force F_max per muscle (SPEC order), > 0",
                Some("N"),
                |m, i| m.params.human.muscles.muscles[i].f_max,
                Some(|m, i, v| m.params.human.muscles.muscles[i].f_max = v),
            ),
            Some(0.0),
            None,
        ),
        8,
    );
    par(
        &mut t,
        bounded(
            real(
                27,
                "muscle.optimal_fiber_length",
                "Optimal contractile-element length l_ce,opt per muscle, > 0",
                Some("m"),
                |m, i| m.params.human.muscles.muscles[i].l_ce_opt,
                Some(|m, i, v| m.params.human.muscles.muscles[i].l_ce_opt = v),
            ),
            Some(0.0),
            None,
        ),
        8,
    );
    par(
        &mut t,
        bounded(
            real(
                35,
                "muscle.width",
                "Width of the force-length Gaussian per muscle, > 0",
                Some("1"),
                |m, i| m.params.human.muscles.muscles[i].width,
                Some(|m, i, v| m.params.human.muscles.muscles[i].width = v),
            ),
            Some(0.0),
            None,
        ),
        8,
    );
    par(
        &mut t,
        bounded(
            real(
                43,
                "muscle.tendon_slack_length",
                "Tendon slack length l_ts per muscle, > 0",
                Some("m"),
                |m, i| m.params.human.muscles.muscles[i].l_ts,
                Some(|m, i, v| m.params.human.muscles.muscles[i].l_ts = v),
            ),
            Some(0.0),
            None,
        ),
        8,
    );
    par(
        &mut t,
        bounded(
            real(
                51,
                "muscle.reference_length",
                "Muscle-tendon length L0 at all joint angles 0 (l_mt = L0 - sum_k d_k theta_k), > 0",
                Some("m"),
                |m, i| m.params.human.muscles.muscles[i].l0,
                Some(|m, i, v| m.params.human.muscles.muscles[i].l0 = v),
            ),
            Some(0.0),
            None,
        ),
        8,
    );
    par(
        &mut t,
        real(
            59,
            "muscle.moment_arm_hip",
            "Hip moment arm d_hip per muscle (hip flexor +)",
            Some("m"),
            |m, i| m.params.human.muscles.muscles[i].moment_arms[0],
            Some(|m, i, v| m.params.human.muscles.muscles[i].moment_arms[0] = v),
        ),
        8,
    );
    par(
        &mut t,
        real(
            67,
            "muscle.moment_arm_knee",
            "Knee moment arm d_knee per muscle (knee flexor +)",
            Some("m"),
            |m, i| m.params.human.muscles.muscles[i].moment_arms[1],
            Some(|m, i, v| m.params.human.muscles.muscles[i].moment_arms[1] = v),
        ),
        8,
    );
    par(
        &mut t,
        real(
            75,
            "muscle.moment_arm_ankle",
            "Ankle moment arm d_ankle per muscle (dorsiflexor +)",
            Some("m"),
            |m, i| m.params.human.muscles.muscles[i].moment_arms[2],
            Some(|m, i, v| m.params.human.muscles.muscles[i].moment_arms[2] = v),
        ),
        8,
    );
    par(
        &mut t,
        bounded(
            real(
                83,
                "muscle.tendon_strain",
                "Tendon strain eps0 at F_max (k_t = F_max/(eps0 l_ts)^2), > 0 (paper: 3-5 %)",
                Some("1"),
                |m, _| m.params.human.muscles.hill.eps0,
                Some(|m, _, v| m.params.human.muscles.hill.eps0 = v),
            ),
            Some(0.0),
            None,
        ),
        0,
    );
    par(
        &mut t,
        bounded(
            real(
                84,
                "muscle.b_r",
                "Hill constant B_r of the force-velocity relation, > 0; 5.2 (van Soest & Bobbert 1993, default); the paper prints 0.52",
                Some("1/s"),
                |m, _| m.params.human.muscles.hill.b_r,
                Some(|m, _, v| m.params.human.muscles.hill.b_r = v),
            ),
            Some(0.0),
            None,
        ),
        0,
    );

    let input = |t: &mut TableBuilder<M>, spec: RealSpec<M>| {
        t.real(C::Input, V::Continuous, spec, 3, None);
    };
    input(
        &mut t,
        real(
            85,
            "joint.angle",
            "Joint angle theta (1 hip flexion +, 2 knee flexion +, 3 ankle dorsiflexion +) at the communication point, held over the step",
            Some("rad"),
            |m, i| m.inputs.angle[i],
            Some(|m, i, v| m.inputs.angle[i] = v),
        ),
    );
    input(
        &mut t,
        real(
            88,
            "joint.velocity",
            "Joint angular velocity; also extrapolates the angle path theta_in + theta'_in (t - t_c) within a step",
            Some("rad/s"),
            |m, i| m.inputs.velocity[i],
            Some(|m, i, v| m.inputs.velocity[i] = v),
        ),
    );
    input(
        &mut t,
        real(
            91,
            "joint.torque",
            "NET joint torque demand T_net (e.g. inverse dynamics; flexor/dorsiflexor +); the passive moment is subtracted inside when passive.enabled",
            Some("N.m"),
            |m, i| m.inputs.torque[i],
            Some(|m, i, v| m.inputs.torque[i] = v),
        ),
    );

    let out = |t: &mut TableBuilder<M>,
               spec: RealSpec<M>,
               count: usize,
               deps: Option<Vec<&'static str>>| {
        t.real(C::Output, V::Continuous, spec, count, deps);
    };
    out(
        &mut t,
        real(
            94,
            "muscle.activation",
            "Activation a_j in [0, 1], relative to f*_j (F_j = a_j f*_j)",
            Some("1"),
            |m, i| m.frame.activation[i],
            None,
        ),
        8,
        None,
    );
    out(
        &mut t,
        real(
            102,
            "muscle.force",
            "Muscle force F_j = a_j f*_j",
            Some("N"),
            |m, i| m.frame.muscle_force[i],
            None,
        ),
        8,
        None,
    );
    out(
        &mut t,
        real(
            110,
            "muscle.max_force_available",
            "f*_j: the force of muscle j with its contraction dynamics at a = p_j along the motion (the most it can give now)",
            Some("N"),
            |m, i| m.frame.max_force[i],
            None,
        ),
        8,
        Some(vec![]),
    );
    out(
        &mut t,
        real(
            118,
            "muscle.fiber_velocity",
            "Contractile-element velocity v_ce,j of the f* trajectory (lengthening +)",
            Some("m/s"),
            |m, i| m.frame.fiber_velocity[i],
            None,
        ),
        8,
        Some(vec![]),
    );
    out(
        &mut t,
        real(
            126,
            "orthosis.torque",
            "Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle)",
            Some("N.m"),
            |m, i| m.frame.orthosis_torque[i],
            None,
        ),
        3,
        None,
    );
    out(
        &mut t,
        real(
            129,
            "muscle.power",
            "Muscle power P_m = sum_j -F_j v_ce,j (positive = concentric)",
            Some("W"),
            |m, _| m.frame.muscle_power,
            None,
        ),
        0,
        None,
    );
    out(
        &mut t,
        real(
            130,
            "orthosis.power",
            "Orthosis power P_o = sum_k T_o,k theta'_k (positive = motor)",
            Some("W"),
            |m, _| m.frame.orthosis_power,
            None,
        ),
        0,
        None,
    );
    out(
        &mut t,
        real(
            131,
            "sharing.reserve_torque",
            "Reserve torque r_k per joint: the part of the demand neither muscles nor orthosis can give",
            Some("N.m"),
            |m, i| m.frame.reserve_torque[i],
            None,
        ),
        3,
        None,
    );
    out(
        &mut t,
        real(
            134,
            "sharing.residual",
            "Residual |r| (Euclidean norm of the reserve torques); above 1e-6 N.m the demand is not met",
            Some("N.m"),
            |m, _| m.frame.residual,
            None,
        ),
        0,
        None,
    );
    out(
        &mut t,
        real(
            135,
            "passive.torque",
            "Passive joint moment M_passive per joint (0 when passive.enabled is false)",
            Some("N.m"),
            |m, i| m.frame.passive_torque[i],
            None,
        ),
        3,
        Some(ANGLES_AND_VELOCITIES.to_vec()),
    );
    t.integer(
        138,
        "sharing.iterations",
        "Iterations of the solver that answered the last frame (Newton steps or interior-point iterations)",
        C::Output,
        V::Discrete,
        (None, None),
        |m, _| i32::try_from(m.frame.iterations).unwrap_or(i32::MAX),
        None,
    );
    t.integer(
        139,
        "sharing.solver_used",
        "Solver that answered the last frame: 1 structured, 2 clarabel (0 before the first frame)",
        C::Output,
        V::Discrete,
        (None, None),
        |m, _| match m.frame.solver {
            None => 0,
            Some(SolverKind::Structured) => SOLVER_STRUCTURED,
            Some(SolverKind::Clarabel) => SOLVER_CLARABEL,
        },
        None,
    );
    t.boolean(
        140,
        "fmi.warning_status",
        "Return fmi2Warning from the fmi2DoStep that starts an infeasible load-sharing episode (default false: such a step returns fmi2OK, logs the episode once under logStatusWarning and reports it in sharing.residual; some masters abort on fmi2Warning)",
        C::Parameter,
        V::Fixed,
        |m, _| m.warning_status,
        Some(|m, _, v| m.warning_status = v),
    );
    // The patient's body (value references 200-216).
    patient_body::add(&mut t, 200, 3, true);
    t.build()
}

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

    fn reserve_message(&self) -> String {
        let r = self.frame.reserve_torque;
        format!(
            "the torque demand cannot be met by the muscles and the orthosis at t = {}: residual |r| = {:.6e} N.m (reserve {} {:.6} N.m, {} {:.6} N.m, {} {:.6} N.m); reported in sharing.residual, no further warning until it falls below {:e} N.m",
            self.time,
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

    /// Updates the episode flag; `Some(message)` when a new episode starts.
    fn check_reserve(&mut self) -> Option<String> {
        self.reserve_episode
            .update(self.frame.residual)
            .then(|| self.reserve_message())
    }
}

impl FmuModel for LoadSharing {
    fn info() -> &'static FmuInfo {
        &INFO
    }

    fn text() -> &'static ModelText {
        &TEXT
    }

    fn table() -> &'static VariableTable<Self> {
        static TABLE: OnceLock<VariableTable<LoadSharing>> = OnceLock::new();
        TABLE.get_or_init(build_table)
    }

    fn defaults() -> Self {
        LoadSharing {
            params: LoadSharingParameters::default(),
            inputs: JointInputs::default(),
            human: None,
            frame: HumanFrame::default(),
            time: 0.0,
            start_time: 0.0,
            initialized: false,
            reserve_episode: InfeasibleEpisode::default(),
            warning_status: false,
        }
    }

    fn model_description() -> &'static (String, String) {
        static MD: OnceLock<(String, String)> = OnceLock::new();
        MD.get_or_init(|| {
            model_description::model_description(&INFO, Self::table(), &Self::defaults())
        })
    }

    fn instantiate(_resources: Option<&Path>) -> Result<Self, String> {
        let mut m = Self::defaults();
        // Outputs are defined from the start (default parameters and inputs).
        m.build()?;
        Ok(m)
    }

    fn setup_experiment(&mut self, start_time: f64, _stop_time: Option<f64>) {
        self.start_time = start_time;
        self.time = start_time;
    }

    fn after_set(&mut self, ctx: SetContext) {
        if ctx == SetContext::StepComplete || self.initialized {
            // Inputs at a communication point: the muscles keep their state, the frame is
            // re-shared. A failure keeps the previous outputs; the next step reports it.
            let _ = self.share();
        } else if self.params.validate().is_ok() {
            // Parameters or inputs before/in initialization: outputs follow as soon as the
            // parameters are valid (errors are reported at fmi2ExitInitializationMode).
            let _ = self.build();
        }
    }

    fn exit_initialization(&mut self) -> Result<Vec<String>, String> {
        self.time = self.start_time;
        self.reserve_episode = InfeasibleEpisode::default();
        self.build()?;
        self.initialized = true;
        Ok(self.check_reserve().into_iter().collect())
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
        self.time = t + h;
        condition_outcome(self.check_reserve(), self.warning_status)
    }

    fn time(&self) -> f64 {
        self.time
    }

    /// The whole block is plain data but for the human model, which saves what it
    /// cannot derive (see `model::human`).
    type Saved = LoadSharing;

    fn save(&self) -> LoadSharing {
        self.clone()
    }

    fn restore(&mut self, saved: LoadSharing) -> Result<(), String> {
        *self = saved;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::slave::{ModelSlave, Slave};

    fn vr(name: &str) -> u32 {
        LoadSharing::table().by_name(name).unwrap().0
    }

    #[test]
    fn validation_names_the_variable() {
        let mut m = LoadSharing::defaults();
        m.params.human.muscles.muscles[4].f_max = 0.0;
        let e = m.exit_initialization().unwrap_err();
        assert!(e.contains("'muscle.max_force[5]'"), "{e}");
        let mut m = LoadSharing::defaults();
        m.params.human.weights.muscle = 0.0;
        m.params.human.weights.orthosis = 0.0;
        let e = m.exit_initialization().unwrap_err();
        assert!(e.contains("sharing.weight_muscle"), "{e}");
        let mut m = LoadSharing::defaults();
        m.params.human.muscles.hill.b_r = 0.0;
        assert!(m.exit_initialization().unwrap_err().contains("muscle.b_r"));
    }

    #[test]
    fn outputs_defined_from_instantiation_and_steps_in_process() {
        let mut s = ModelSlave::<LoadSharing>::new(None).unwrap();
        // Static, standing-like demand: f* > 0 for innervated muscles already.
        assert!(s.get_real(vr("muscle.max_force_available[1]")).unwrap() > 0.0);
        assert_eq!(s.get_integer(vr("sharing.solver_used")).unwrap(), 1);
        s.setup_experiment(0.0, None);
        s.set_reals(
            &[vr("joint.torque[2]"), vr("joint.velocity[2]")],
            &[-20.0, 1.0],
            SetContext::InitializationMode,
        )
        .unwrap();
        assert!(s.exit_initialization().unwrap().is_empty());
        for k in 0..10 {
            assert_eq!(s.do_step(k as f64 * 1e-3, 1e-3), StepOutcome::Ok);
        }
        assert!((s.time() - 0.01).abs() < 1e-15);
        assert!(s.get_real(vr("sharing.residual")).unwrap() <= RESIDUAL_THRESHOLD);
        assert!(s
            .set_reals(&[vr("muscle.b_r")], &[0.52], SetContext::StepComplete)
            .is_err());
    }
}
