//! `KafoOrthosis`: the closed-loop model as an FMU — its variable table and life cycle.

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use super::documentation::ModelText;
use super::gait_trial::{self, AppliedTrial};
use super::model_description::{self, DefaultExperiment, FmuInfo};
use super::patient_body::{self, HasBody};
use super::slave::{condition_outcome, FmuModel, StepOutcome};
use super::variables::{
    Causality as C, RealSpec, SetContext, TableBuilder, Variability as V, VariableTable,
};
use crate::model::kafo::{KafoModel, KafoState, MAX_CYCLE_DURATION};
use crate::model::sharing::SolverChoice;

/// The FMU's model plus what the FMU layer adds: start/stop time, initialization flag.
#[derive(Clone, Debug)]
pub struct KafoOrthosis {
    pub model: KafoModel,
    start_time: f64,
    stop_time: Option<f64>,
    initialized: bool,
    /// `fmi.warning_status`: infeasible episodes as fmi2Warning instead of fmi2OK.
    warning_status: bool,
    /// `gait.trial_file` as set (applied at fmi2ExitInitializationMode).
    trial_file: String,
    /// The trial in use (None: Winter's embedded stride).
    trial: Option<Arc<AppliedTrial>>,
    /// The decoded resource directory, for relative trial names.
    resources: Option<PathBuf>,
}

pub const INFO: FmuInfo = FmuInfo {
    model_name: "KafoOrthosis",
    model_identifier: "KafoOrthosis",
    description: "Stance-control knee-ankle-foot orthosis: gait reference, PI-controlled knee motor P(s)=K/(s(tau s+1)), tracking metrics (HosseinNia et al., BIODEVICES 2012)",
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
    summary: r#"<p>The closed loop of a powered stance-control knee-ankle-foot orthosis after
HosseinNia, Romero, Vinagre, Alonso and Tejado, "Controller design for a stance-control
knee-ankle-foot orthosis based on optimization techniques" (BIODEVICES 2012). The knee
reference is Winter's normal-gait stride (Appendix A, toe-off to toe-off, 0.987 s) as a
periodic Fourier series per coordinate; <code>gait.duration</code> rescales it in time.
<code>gait.trial_file</code> replaces it by a user trial (a CSV of joint angles, optionally
hip position, trunk angle and measured ground reaction), fitted at initialization.
The orthosis motor drives the knee under a PI controller; hip and ankle follow the
reference. Alternatively the knee reference can come from the input
<code>knee.angle_ref_in</code>.</p>
<p>With <code>human.enabled</code> (default) every step also computes the human side at the
actual knee: net joint torques by inverse dynamics of a 7-segment planar body, passive joint
moments, the contraction dynamics of eight Hill-type muscle groups at the patient's
weakness factors, and the sharing of the remaining torque between the muscles and the
orthosis by physiological static optimization (the same block as the LoadSharing FMU). The
muscle power enters the cost J; MISE measures the tracking.</p>"#,
    equations: &[
        (
            "Gait reference, PI controller and knee motor (SPEC §3, §7)",
            crate::model::knee_loop::EQUATIONS,
        ),
        (
            "Inverse dynamics (SPEC §4)",
            crate::model::mechanics::EQUATIONS,
        ),
        (
            "Passive moments (SPEC §5)",
            crate::model::passive::EQUATIONS,
        ),
        ("Muscles (SPEC §5)", crate::model::muscle::EQUATIONS),
        ("Load sharing (SPEC §6)", crate::model::sharing::EQUATIONS),
        (
            "MISE and cost J (SPEC §8)",
            crate::model::metrics::EQUATIONS,
        ),
    ],
    notes: r#"<p><strong>Time stepping.</strong> Inputs are held over a communication step.
The human model is evaluated on the grid t0 + k·1 ms and at every communication point: the
muscles follow the hip/ankle reference and a cubic Hermite path of the knee, and the frame
at the end of each piece is shared. The loop integration makes results independent of the
communication step (better than 1e-9 rad between 1 ms and 20 ms).</p>
<p><strong>Status.</strong> fmi2DoStep returns fmi2OK while the demand is feasible and also
when it is not (the reserve torques then carry the excess and <code>sharing.residual</code>
reports it); the first step of each infeasible episode logs it once under
logStatusWarning. <code>fmi.warning_status</code> = true makes that step return fmi2Warning
instead. A step that cannot be completed (a numerical fault, an unstable loop) returns
fmi2Discard and leaves the model as before the step.</p>"#,
};

type M = KafoOrthosis;

impl HasBody for KafoOrthosis {
    fn body(&self) -> &crate::model::mechanics::BodyDimensions {
        &self.model.params.body
    }
    fn body_mut(&mut self) -> &mut crate::model::mechanics::BodyDimensions {
        &mut self.model.params.body
    }
    fn effective_body(&self) -> crate::model::mechanics::EffectiveBody {
        self.model.effective_body()
    }
}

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

fn build_table() -> VariableTable<M> {
    let mut t = TableBuilder::<M>::default();
    let par = |t: &mut TableBuilder<M>, spec: RealSpec<M>| {
        t.real(C::Parameter, V::Fixed, spec, 0, None);
    };
    par(
        &mut t,
        bounded(
            real(
                0,
                "controller.kp",
                "Proportional gain k_p of the PI controller",
                Some("V/rad"),
                |m, _| m.model.params.kp,
                Some(|m, _, v| m.model.params.kp = v),
            ),
            Some(0.0),
            None,
        ),
    );
    par(
        &mut t,
        bounded(
            real(
                1,
                "controller.ki",
                "Integral gain k_i of the PI controller",
                Some("V/(rad.s)"),
                |m, _| m.model.params.ki,
                Some(|m, _, v| m.model.params.ki = v),
            ),
            Some(0.0),
            None,
        ),
    );
    par(
        &mut t,
        bounded(
            real(
                2,
                "motor.gain",
                "Motor gain K of P(s) = K/(s(tau s + 1)), > 0",
                Some("rad/(V.s)"),
                |m, _| m.model.params.motor.gain,
                Some(|m, _, v| m.model.params.motor.gain = v),
            ),
            Some(0.0),
            None,
        ),
    );
    par(
        &mut t,
        bounded(
            real(
                3,
                "motor.time_constant",
                "Motor time constant tau of P(s), > 0",
                Some("s"),
                |m, _| m.model.params.motor.time_constant,
                Some(|m, _, v| m.model.params.motor.time_constant = v),
            ),
            Some(0.0),
            None,
        ),
    );
    t.boolean(
        4,
        "motor.use_voltage_limit",
        "Limit the motor voltage to +-motor.voltage_max (with clamping anti-windup)",
        C::Parameter,
        V::Fixed,
        |m, _| m.model.params.use_voltage_limit,
        Some(|m, _, v| m.model.params.use_voltage_limit = v),
    );
    par(
        &mut t,
        bounded(
            real(
                5,
                "motor.voltage_max",
                "Voltage limit when motor.use_voltage_limit, > 0",
                Some("V"),
                |m, _| m.model.params.voltage_max,
                Some(|m, _, v| m.model.params.voltage_max = v),
            ),
            Some(0.0),
            None,
        ),
    );
    par(
        &mut t,
        bounded(
            real(
                6,
                "cost.beta",
                "Weight beta of muscle power against tracking error in J",
                Some("1"),
                |m, _| m.model.params.beta,
                Some(|m, _, v| m.model.params.beta = v),
            ),
            Some(0.0),
            Some(1.0),
        ),
    );
    par(&mut t, bounded(real(7, "cost.e_ref", "Normalizer e_ref of the tracking term of J; 0 = RMS of the reference knee angle about its mean", Some("rad"), |m, _| m.model.params.e_ref, Some(|m, _, v| m.model.params.e_ref = v)), Some(0.0), None));
    par(
        &mut t,
        bounded(
            real(
                8,
                "gait.duration",
                "Duration t_f of one gait cycle (Winter's stride: 0.987 s), in (0, 100] s",
                Some("s"),
                |m, _| m.model.params.cycle_duration,
                Some(|m, _, v| m.model.params.cycle_duration = v),
            ),
            Some(0.0),
            Some(MAX_CYCLE_DURATION),
        ),
    );
    t.boolean(
        9,
        "gait.use_external_reference",
        "Track the input knee.angle_ref_in instead of the embedded gait",
        C::Parameter,
        V::Fixed,
        |m, _| m.model.params.use_external_reference,
        Some(|m, _, v| m.model.params.use_external_reference = v),
    );
    par(
        &mut t,
        bounded(
            real(
                10,
                "patient.body_mass",
                "Body mass of the patient, > 0 (human model)",
                Some("kg"),
                |m, _| m.model.params.body_mass,
                Some(|m, _, v| m.model.params.body_mass = v),
            ),
            Some(0.0),
            None,
        ),
    );
    t.real(
        C::Parameter,
        V::Fixed,
        bounded(
            real(11, "patient.weakness", "Weakness factor p_j (1 innervated, 0 denervated); muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus", Some("1"), |m, i| m.model.params.weakness[i], Some(|m, i, v| m.model.params.weakness[i] = v)),
            Some(0.0),
            Some(1.0),
        ),
        8,
        None,
    );
    par(
        &mut t,
        real(
            19,
            "knee.angle_start_offset",
            "Initial knee angle minus the reference at the start time",
            Some("rad"),
            |m, _| m.model.params.knee_angle_start_offset,
            Some(|m, _, v| m.model.params.knee_angle_start_offset = v),
        ),
    );
    par(
        &mut t,
        real(
            20,
            "knee.velocity_start_offset",
            "Initial knee velocity minus the reference velocity at the start time",
            Some("rad/s"),
            |m, _| m.model.params.knee_velocity_start_offset,
            Some(|m, _, v| m.model.params.knee_velocity_start_offset = v),
        ),
    );
    par(&mut t, bounded(real(21, "cost.p_ref", "Normalizer P_ref of the muscle-power term of J; 0 = RMS muscle power of one cycle following the reference exactly", Some("W"), |m, _| m.model.params.p_ref, Some(|m, _, v| m.model.params.p_ref = v)), Some(0.0), None));
    t.boolean(22, "controller.periodic_start", "Start on the periodic orbit of the loop (a patient already walking; default) instead of on the reference with the integrator at 0 (a ~20 ms start transient)", C::Parameter, V::Fixed, |m, _| m.model.params.periodic_start, Some(|m, _, v| m.model.params.periodic_start = v));
    t.boolean(
        23,
        "human.enabled",
        "Couple the human model (inverse dynamics, muscles, load sharing) into each step",
        C::Parameter,
        V::Fixed,
        |m, _| m.model.params.human_enabled,
        Some(|m, _, v| m.model.params.human_enabled = v),
    );
    t.real(
        C::Parameter,
        V::Fixed,
        bounded(
            real(
                24,
                "orthosis.max_torque",
                "Maximal orthosis torque T*_o at hip, knee, ankle",
                Some("N.m"),
                |m, i| m.model.params.orthosis_max_torque[i],
                Some(|m, i, v| m.model.params.orthosis_max_torque[i] = v),
            ),
            Some(0.0),
            None,
        ),
        3,
        None,
    );
    par(
        &mut t,
        bounded(
            real(
                27,
                "passive.scale",
                "Factor on the passive joint moments (SCI patients: > 1)",
                Some("1"),
                |m, _| m.model.params.passive_scale,
                Some(|m, _, v| m.model.params.passive_scale = v),
            ),
            Some(0.0),
            None,
        ),
    );
    par(
        &mut t,
        bounded(
            real(
                28,
                "sharing.weight_muscle",
                "Weight omega_mt of muscle power in the load-sharing cost, > 0",
                Some("1"),
                |m, _| m.model.params.sharing_weights.muscle,
                Some(|m, _, v| m.model.params.sharing_weights.muscle = v),
            ),
            Some(0.0),
            None,
        ),
    );
    par(
        &mut t,
        bounded(
            real(
                29,
                "sharing.weight_orthosis",
                "Weight omega_o of orthosis power in the load-sharing cost, > 0",
                Some("1"),
                |m, _| m.model.params.sharing_weights.orthosis,
                Some(|m, _, v| m.model.params.sharing_weights.orthosis = v),
            ),
            Some(0.0),
            None,
        ),
    );
    t.integer(
        30,
        "sharing.solver",
        "Load-sharing solver: 1 = structured exact solver with clarabel fallback, 2 = clarabel",
        C::Parameter,
        V::Fixed,
        (Some(1), Some(2)),
        |m, _| match m.model.params.solver {
            SolverChoice::Structured => 1,
            SolverChoice::Clarabel => 2,
        },
        Some(|m, _, v| {
            m.model.params.solver = if v == 2 {
                SolverChoice::Clarabel
            } else {
                SolverChoice::Structured
            }
        }),
    );
    t.real(
        C::CalculatedParameter,
        V::Fixed,
        real(
            31,
            "cost.p_ref_used",
            "P_ref actually used in J",
            Some("W"),
            |m, _| m.model.outputs().p_ref,
            None,
        ),
        0,
        None,
    );
    t.real(
        C::CalculatedParameter,
        V::Fixed,
        real(
            32,
            "cost.e_ref_used",
            "e_ref actually used in J",
            Some("rad"),
            |m, _| m.model.outputs().e_ref,
            None,
        ),
        0,
        None,
    );

    let input = |t: &mut TableBuilder<M>, spec: RealSpec<M>| {
        t.real(C::Input, V::Continuous, spec, 0, None);
    };
    input(
        &mut t,
        real(
            33,
            "knee.angle_ref_in",
            "External knee reference (used when gait.use_external_reference), knee flexion +",
            Some("rad"),
            |m, _| m.model.inputs.knee_angle_ref_in,
            Some(|m, _, v| m.model.inputs.knee_angle_ref_in = v),
        ),
    );
    input(
        &mut t,
        real(
            34,
            "motor.voltage_disturbance",
            "Voltage added to the controller output before the limit",
            Some("V"),
            |m, _| m.model.inputs.voltage_disturbance,
            Some(|m, _, v| m.model.inputs.voltage_disturbance = v),
        ),
    );

    const REF: &str = "knee.angle_ref_in";
    const DIST: &str = "motor.voltage_disturbance";
    let out = |t: &mut TableBuilder<M>, spec: RealSpec<M>, deps: Vec<&'static str>| {
        t.real(C::Output, V::Continuous, spec, 0, Some(deps));
    };
    out(
        &mut t,
        real(
            35,
            "gait.phase",
            "Phase s = frac(t/t_f) of the gait cycle, 0 = right toe-off",
            Some("1"),
            |m, _| m.model.outputs().phase,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            36,
            "hip.angle",
            "Hip flexion angle (follows the gait reference)",
            Some("rad"),
            |m, _| m.model.outputs().hip_angle_ref,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            37,
            "ankle.angle",
            "Ankle dorsiflexion angle (follows the gait reference)",
            Some("rad"),
            |m, _| m.model.outputs().ankle_angle_ref,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            38,
            "knee.angle_ref",
            "Knee reference theta_ref, knee flexion +",
            Some("rad"),
            |m, _| m.model.outputs().knee_angle_ref,
            None,
        ),
        vec![REF],
    );
    out(
        &mut t,
        real(
            39,
            "knee.velocity_ref",
            "Knee reference velocity (0 with an external reference)",
            Some("rad/s"),
            |m, _| m.model.outputs().knee_velocity_ref,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            40,
            "knee.angle",
            "Knee angle theta_k = orthosis motor angle",
            Some("rad"),
            |m, _| m.model.outputs().knee_angle,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            41,
            "knee.velocity",
            "Knee angular velocity",
            Some("rad/s"),
            |m, _| m.model.outputs().knee_velocity,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            42,
            "knee.acceleration",
            "Knee angular acceleration",
            Some("rad/s2"),
            |m, _| m.model.outputs().knee_acceleration,
            None,
        ),
        vec![REF, DIST],
    );
    out(
        &mut t,
        real(
            43,
            "knee.error",
            "Tracking error e = theta_ref - theta_k",
            Some("rad"),
            |m, _| m.model.outputs().knee_error,
            None,
        ),
        vec![REF],
    );
    out(
        &mut t,
        real(
            44,
            "motor.voltage",
            "Motor voltage V (after the limit)",
            Some("V"),
            |m, _| m.model.outputs().motor_voltage,
            None,
        ),
        vec![REF, DIST],
    );
    out(
        &mut t,
        real(
            45,
            "metrics.mise",
            "Running MISE (1/t_f) * integral of e^2 from the start time; equals MISE at t = t_f",
            Some("rad2"),
            |m, _| m.model.outputs().mise,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            46,
            "metrics.cost",
            "Running cost J = metrics.cost_muscle + metrics.cost_tracking",
            Some("s"),
            |m, _| m.model.outputs().cost,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            47,
            "metrics.cost_muscle",
            "Muscle term of J: beta * integral of (P_m/P_ref)^2",
            Some("s"),
            |m, _| m.model.outputs().cost_muscle,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            48,
            "metrics.cost_tracking",
            "Tracking term of J: (1-beta) * integral of (e/e_ref)^2",
            Some("s"),
            |m, _| m.model.outputs().cost_tracking,
            None,
        ),
        vec![],
    );
    let arr = |t: &mut TableBuilder<M>, spec: RealSpec<M>, count: usize| {
        t.real(C::Output, V::Continuous, spec, count, Some(vec![REF, DIST]));
    };
    arr(
        &mut t,
        real(
            49,
            "joint.torque",
            "Net joint torque (hip, knee, ankle) by inverse dynamics at the actual knee kinematics",
            Some("N.m"),
            |m, i| m.model.outputs().human.net_torque[i],
            None,
        ),
        3,
    );
    arr(
        &mut t,
        real(
            52,
            "passive.torque",
            "Passive joint moment (hip, knee, ankle)",
            Some("N.m"),
            |m, i| m.model.outputs().human.passive_torque[i],
            None,
        ),
        3,
    );
    arr(
        &mut t,
        real(
            55,
            "orthosis.torque",
            "Orthosis torque (hip, knee, ankle) from the load sharing",
            Some("N.m"),
            |m, i| m.model.outputs().human.orthosis_torque[i],
            None,
        ),
        3,
    );
    arr(
        &mut t,
        real(
            58,
            "muscle.activation",
            "Muscle activation a_j relative to the maximum force f*_j (order of patient.weakness)",
            Some("1"),
            |m, i| m.model.outputs().human.activation[i],
            None,
        ),
        8,
    );
    arr(
        &mut t,
        real(
            66,
            "muscle.force",
            "Muscle force F_j = a_j f*_j",
            Some("N"),
            |m, i| m.model.outputs().human.muscle_force[i],
            None,
        ),
        8,
    );
    arr(
        &mut t,
        real(
            74,
            "muscle.power",
            "Muscle power P_m = sum of -F_j v_ce,j (positive = concentric)",
            Some("W"),
            |m, _| m.model.outputs().human.muscle_power,
            None,
        ),
        0,
    );
    arr(
        &mut t,
        real(
            75,
            "orthosis.power",
            "Orthosis power = sum of orthosis torque times joint velocity",
            Some("W"),
            |m, _| m.model.outputs().human.orthosis_power,
            None,
        ),
        0,
    );
    arr(
        &mut t,
        real(
            76,
            "sharing.residual",
            "Norm of the reserve torques the muscles and orthosis cannot supply (0 when feasible)",
            Some("N.m"),
            |m, _| m.model.outputs().human.residual,
            None,
        ),
        0,
    );
    par(
        &mut t,
        bounded(
            real(
                90,
                "muscle.b_r",
                "Hill constant B_r of the muscles' force-velocity relation, > 0 (default 5.2, van Soest & Bobbert; the paper prints 0.52)",
                Some("1/s"),
                |m, _| m.model.params.muscle_b_r,
                Some(|m, _, v| m.model.params.muscle_b_r = v),
            ),
            Some(0.0),
            None,
        ),
    );
    out(
        &mut t,
        real(
            91,
            "metrics.squared_error_integral",
            "Running integral of e^2 from the start time (the tracking term without 1-beta and e_ref)",
            Some("rad2.s"),
            |m, _| m.model.outputs().squared_error_integral,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            92,
            "metrics.squared_power_integral",
            "Running integral of P_m^2 (the muscle term without beta and P_ref; 0 with the human model off)",
            Some("W2.s"),
            |m, _| m.model.outputs().squared_power_integral,
            None,
        ),
        vec![],
    );
    out(
        &mut t,
        real(
            93,
            "metrics.squared_power_sum_integral",
            "Running integral of sum_j (F_j v_ce,j)^2, the muscle power squared per muscle (0 with the human model off)",
            Some("W2.s"),
            |m, _| m.model.outputs().squared_power_sum_integral,
            None,
        ),
        vec![],
    );
    t.boolean(
        77,
        "fmi.warning_status",
        "Return fmi2Warning from the fmi2DoStep that starts an infeasible load-sharing episode (default false: such a step returns fmi2OK, logs the episode once under logStatusWarning and reports it in sharing.residual; some masters abort on fmi2Warning)",
        C::Parameter,
        V::Fixed,
        |m, _| m.warning_status,
        Some(|m, _, v| m.warning_status = v),
    );
    t.string(
        78,
        "gait.trial_file",
        gait_trial::DESCRIPTION,
        C::Parameter,
        V::Fixed,
        |m, _| m.trial_file.clone(),
        Some(|m, _, v| m.trial_file = v.to_string()),
    );
    // The patient's body (value references 200-216).
    patient_body::add(&mut t, 200, 7, true);
    t.build()
}

impl FmuModel for KafoOrthosis {
    fn info() -> &'static FmuInfo {
        &INFO
    }

    fn text() -> &'static ModelText {
        &TEXT
    }

    fn table() -> &'static VariableTable<Self> {
        static TABLE: OnceLock<VariableTable<KafoOrthosis>> = OnceLock::new();
        TABLE.get_or_init(build_table)
    }

    fn defaults() -> Self {
        KafoOrthosis {
            model: KafoModel::default(),
            start_time: 0.0,
            stop_time: None,
            initialized: false,
            warning_status: false,
            trial_file: String::new(),
            trial: None,
            resources: None,
        }
    }

    fn instantiate(resources: Option<&Path>) -> Result<Self, String> {
        Ok(KafoOrthosis {
            resources: resources.map(Path::to_path_buf),
            trial_file: gait_trial::start_value(resources),
            ..Self::defaults()
        })
    }

    fn model_description() -> &'static (String, String) {
        static MD: OnceLock<(String, String)> = OnceLock::new();
        MD.get_or_init(|| {
            model_description::model_description(&INFO, Self::table(), &Self::defaults())
        })
    }

    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) {
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.model.restart(start_time);
    }

    fn after_set(&mut self, ctx: SetContext) {
        if ctx == SetContext::StepComplete || self.initialized {
            // Inputs only: the state stays, feed-through outputs follow.
            self.model.refresh_outputs();
        } else {
            // Parameters may have changed the initial state.
            self.model.restart(self.start_time);
        }
    }

    fn exit_initialization(&mut self) -> Result<Vec<String>, String> {
        // On a copy: a refused trial or a failed start leaves the instance as it was.
        let mut next = self.clone();
        let applied = gait_trial::load(&next.trial_file, next.resources.as_deref())?;
        next.model.set_gait(gait_trial::gait_of(applied.as_ref()));
        next.trial = applied.map(Arc::new);
        next.model.initialize(next.start_time)?;
        next.initialized = true;
        *self = next;
        Ok(Vec::new())
    }

    fn init_notes(&self) -> Vec<String> {
        self.trial.iter().map(|t| t.report.clone()).collect()
    }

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

    fn time(&self) -> f64 {
        self.model.time()
    }

    type Saved = SavedKafoOrthosis;

    fn save(&self) -> SavedKafoOrthosis {
        let KafoOrthosis {
            model,
            start_time,
            stop_time,
            initialized,
            warning_status,
            trial_file,
            trial,
            resources: _,
        } = self;
        SavedKafoOrthosis {
            start_time: *start_time,
            stop_time: *stop_time,
            initialized: *initialized,
            warning_status: *warning_status,
            trial_file: trial_file.clone(),
            trial: trial.as_deref().cloned(),
            model: model.save(),
        }
    }

    fn restore(&mut self, saved: SavedKafoOrthosis) -> Result<(), String> {
        self.start_time = saved.start_time;
        self.stop_time = saved.stop_time;
        self.initialized = saved.initialized;
        self.warning_status = saved.warning_status;
        self.trial_file = saved.trial_file;
        self.trial = saved.trial.map(Arc::new);
        // The saved gait (the trial's, or the embedded one), not the instance's.
        self.model
            .set_gait(gait_trial::gait_of(self.trial.as_deref()));
        self.model.restore(saved.model);
        Ok(())
    }
}

/// A serialized KafoOrthosis state: the FMU-level fields and the model's.
#[derive(Serialize, Deserialize)]
pub struct SavedKafoOrthosis {
    start_time: f64,
    stop_time: Option<f64>,
    initialized: bool,
    warning_status: bool,
    trial_file: String,
    /// The applied trial, fitted gait included (a decoding instance need not read the file).
    trial: Option<AppliedTrial>,
    model: KafoState,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::slave::{ModelSlave, Slave};

    fn vr(name: &str) -> u32 {
        KafoOrthosis::table().by_name(name).unwrap().0
    }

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
        let mise = s.get_real(vr("metrics.mise")).unwrap();
        assert!(mise > 0.0 && mise < 0.01, "MISE {mise}");
        // Fixed parameters are refused after initialization, inputs are not.
        assert!(s
            .set_reals(&[vr("controller.kp")], &[1.0], SetContext::StepComplete)
            .is_err());
        assert!(s
            .set_reals(
                &[vr("motor.voltage_disturbance")],
                &[1.0],
                SetContext::StepComplete
            )
            .is_ok());
        assert!(s
            .set_reals(
                &[vr("motor.voltage_disturbance")],
                &[f64::NAN],
                SetContext::StepComplete
            )
            .is_err());
        assert!(s.get_boolean(vr("controller.kp")).is_err());
    }
}
