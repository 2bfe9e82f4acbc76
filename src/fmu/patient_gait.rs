//! `PatientGait`: the human side of KafoOrthosis without the knee loop (SPEC §10) — the
//! gait reference, inverse dynamics at the knee trajectory it receives, passive moments,
//! muscles, load sharing, MISE and J. Its variable table and life cycle; the physics is
//! [`crate::model::patient_gait::PatientGaitModel`], which runs KafoOrthosis's human code.

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use super::documentation::ModelText;
use super::gait_trial::{self, AppliedTrial};
use super::model_description::{self, DefaultExperiment, FmuInfo};
use super::patient_body;
use super::slave::{condition_outcome, FmuModel, StepOutcome};
use super::variables::{
    Causality as C, RealSpec, SetContext, TableBuilder, Variability as V, VariableTable,
};
use crate::model::kafo::{KafoParameters, MAX_CYCLE_DURATION};
use crate::model::patient_gait::{KneeInputs, PatientGaitModel, PatientState};
use crate::model::sharing::SolverChoice;

#[derive(Clone, Debug)]
pub struct PatientGait {
    pub model: PatientGaitModel,
    start_time: f64,
    initialized: bool,
    /// `fmi.warning_status`: infeasible episodes as fmi2Warning instead of fmi2OK.
    warning_status: bool,
    /// A failure of the frame shared again after new inputs (reported by the next step).
    pending_error: Option<String>,
    /// `gait.trial_file` as set (applied at fmi2ExitInitializationMode).
    trial_file: String,
    /// The trial in use (None: Winter's embedded stride).
    trial: Option<Arc<AppliedTrial>>,
    /// The decoded resource directory, for relative trial names.
    resources: Option<PathBuf>,
}

pub const INFO: FmuInfo = FmuInfo {
    model_name: "PatientGait",
    model_identifier: "PatientGait",
    description: "Patient side of the KAFO loop: gait reference, inverse dynamics at the received knee trajectory, passive moments, muscles, muscle/orthosis load sharing, MISE and J",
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
    summary: r#"<p>The human part of KafoOrthosis as a separate block: it outputs the knee
reference (Winter's stride, <code>gait.duration</code>) and receives the knee kinematics
of the orthosis (from KneeMotor or the user's own actuator); hip and ankle follow the
reference. The net joint torques are computed by inverse dynamics at that kinematics,
the passive moments are subtracted and the rest is shared between the (weakened) muscles
and the orthosis, exactly as in KafoOrthosis (same code, same parameters). MISE and J
are integrated with the received knee. Default inputs: the reference knee at t = 0.</p>"#,
    equations: &[
        (
            "Knee input and frames",
            crate::model::patient_gait::EQUATIONS,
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
    notes: "",
};

type M = PatientGait;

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

fn bounded(mut spec: RealSpec<M>, min: f64, max: Option<f64>) -> RealSpec<M> {
    spec.min = Some(min);
    spec.max = max;
    spec
}

impl patient_body::HasBody for PatientGait {
    fn body(&self) -> &crate::model::mechanics::BodyDimensions {
        &self.model.params.body
    }
    fn body_mut(&mut self) -> &mut crate::model::mechanics::BodyDimensions {
        &mut p(self).body
    }
    fn effective_body(&self) -> crate::model::mechanics::EffectiveBody {
        self.model.effective_body()
    }
}

fn p(m: &mut M) -> &mut KafoParameters {
    &mut m.model.params
}

const ANGLE: &str = "knee.angle";
const VELOCITY: &str = "knee.velocity";
const ACCELERATION: &str = "knee.acceleration";

fn build_table() -> VariableTable<M> {
    let mut t = TableBuilder::<M>::default();
    let par = |t: &mut TableBuilder<M>, spec: RealSpec<M>, count: usize| {
        t.real(C::Parameter, V::Fixed, spec, count, None);
    };
    par(
        &mut t,
        bounded(
            real(
                0,
                "cost.beta",
                "Weight beta of muscle power against tracking error in J",
                "1",
                |m, _| m.model.params.beta,
                Some(|m, _, v| p(m).beta = v),
            ),
            0.0,
            Some(1.0),
        ),
        0,
    );
    par(&mut t, bounded(real(1, "cost.e_ref", "Normalizer e_ref of the tracking term of J; 0 = RMS of the reference knee angle about its mean", "rad", |m, _| m.model.params.e_ref, Some(|m, _, v| p(m).e_ref = v)), 0.0, None), 0);
    par(&mut t, bounded(real(2, "cost.p_ref", "Normalizer P_ref of the muscle-power term of J; 0 = RMS muscle power of one cycle following the reference exactly", "W", |m, _| m.model.params.p_ref, Some(|m, _, v| p(m).p_ref = v)), 0.0, None), 0);
    par(
        &mut t,
        bounded(
            real(
                3,
                "gait.duration",
                "Duration t_f of one gait cycle (Winter's stride: 0.987 s), in (0, 100] s",
                "s",
                |m, _| m.model.params.cycle_duration,
                Some(|m, _, v| p(m).cycle_duration = v),
            ),
            0.0,
            Some(MAX_CYCLE_DURATION),
        ),
        0,
    );
    par(
        &mut t,
        bounded(
            real(
                4,
                "patient.body_mass",
                "Body mass of the patient, > 0",
                "kg",
                |m, _| m.model.params.body_mass,
                Some(|m, _, v| p(m).body_mass = v),
            ),
            0.0,
            None,
        ),
        0,
    );
    par(&mut t, bounded(real(5, "patient.weakness", "Weakness factor p_j (1 innervated, 0 denervated); muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus", "1", |m, i| m.model.params.weakness[i], Some(|m, i, v| p(m).weakness[i] = v)), 0.0, Some(1.0)), 8);
    par(
        &mut t,
        bounded(
            real(
                13,
                "orthosis.max_torque",
                "Maximal orthosis torque T*_o at hip, knee, ankle",
                "N.m",
                |m, i| m.model.params.orthosis_max_torque[i],
                Some(|m, i, v| p(m).orthosis_max_torque[i] = v),
            ),
            0.0,
            None,
        ),
        3,
    );
    par(
        &mut t,
        bounded(
            real(
                16,
                "passive.scale",
                "Factor on the passive joint moments (SCI patients: > 1)",
                "1",
                |m, _| m.model.params.passive_scale,
                Some(|m, _, v| p(m).passive_scale = v),
            ),
            0.0,
            None,
        ),
        0,
    );
    par(
        &mut t,
        bounded(
            real(
                17,
                "sharing.weight_muscle",
                "Weight omega_mt of muscle power in the load-sharing cost, > 0",
                "1",
                |m, _| m.model.params.sharing_weights.muscle,
                Some(|m, _, v| p(m).sharing_weights.muscle = v),
            ),
            0.0,
            None,
        ),
        0,
    );
    par(
        &mut t,
        bounded(
            real(
                18,
                "sharing.weight_orthosis",
                "Weight omega_o of orthosis power in the load-sharing cost, > 0",
                "1",
                |m, _| m.model.params.sharing_weights.orthosis,
                Some(|m, _, v| p(m).sharing_weights.orthosis = v),
            ),
            0.0,
            None,
        ),
        0,
    );
    t.integer(
        19,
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
            p(m).solver = if v == 2 {
                SolverChoice::Clarabel
            } else {
                SolverChoice::Structured
            }
        }),
    );
    t.boolean(
        20,
        "fmi.warning_status",
        "Return fmi2Warning from the fmi2DoStep that starts an infeasible load-sharing episode (default false: such a step returns fmi2OK, logs the episode once under logStatusWarning and reports it in sharing.residual; some masters abort on fmi2Warning)",
        C::Parameter,
        V::Fixed,
        |m, _| m.warning_status,
        Some(|m, _, v| m.warning_status = v),
    );
    t.real(
        C::CalculatedParameter,
        V::Fixed,
        real(
            21,
            "cost.p_ref_used",
            "P_ref actually used in J",
            "W",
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
            22,
            "cost.e_ref_used",
            "e_ref actually used in J",
            "rad",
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
            23,
            ANGLE,
            "Knee angle of the orthosis at the communication point",
            "rad",
            |m, _| m.model.inputs.angle,
            Some(|m, _, v| m.model.inputs.angle = v),
        ),
    );
    input(
        &mut t,
        real(
            24,
            VELOCITY,
            "Knee angular velocity at the communication point",
            "rad/s",
            |m, _| m.model.inputs.velocity,
            Some(|m, _, v| m.model.inputs.velocity = v),
        ),
    );
    input(&mut t, real(25, ACCELERATION, "Knee angular acceleration at the communication point (extrapolation inside a step: theta + omega tau + alpha tau^2/2)", "rad/s2", |m, _| m.model.inputs.acceleration, Some(|m, _, v| m.model.inputs.acceleration = v)));
    let out =
        |t: &mut TableBuilder<M>, spec: RealSpec<M>, count: usize, deps: Vec<&'static str>| {
            t.real(C::Output, V::Continuous, spec, count, Some(deps));
        };
    let all = || vec![ANGLE, VELOCITY, ACCELERATION];
    out(
        &mut t,
        real(
            26,
            "knee.angle_ref",
            "Knee angle reference theta_ref from the gait",
            "rad",
            |m, _| m.model.outputs().knee_angle_ref,
            None,
        ),
        0,
        vec![],
    );
    out(
        &mut t,
        real(
            27,
            "knee.velocity_ref",
            "Knee angular velocity of the reference",
            "rad/s",
            |m, _| m.model.outputs().knee_velocity_ref,
            None,
        ),
        0,
        vec![],
    );
    out(
        &mut t,
        real(
            28,
            "hip.angle",
            "Hip angle (on the gait reference)",
            "rad",
            |m, _| m.model.outputs().hip_angle,
            None,
        ),
        0,
        vec![],
    );
    out(
        &mut t,
        real(
            29,
            "ankle.angle",
            "Ankle angle (on the gait reference)",
            "rad",
            |m, _| m.model.outputs().ankle_angle,
            None,
        ),
        0,
        vec![],
    );
    out(
        &mut t,
        real(
            30,
            "knee.error",
            "Tracking error e = theta_ref - theta",
            "rad",
            |m, _| m.model.outputs().knee_error,
            None,
        ),
        0,
        vec![ANGLE],
    );
    out(&mut t, real(31, "joint.torque", "Net joint torque (hip, knee, ankle) by inverse dynamics at the received knee kinematics", "N.m", |m, i| m.model.outputs().human.net_torque[i], None), 3, all());
    out(
        &mut t,
        real(
            34,
            "passive.torque",
            "Passive joint moment (hip, knee, ankle)",
            "N.m",
            |m, i| m.model.outputs().human.passive_torque[i],
            None,
        ),
        3,
        vec![ANGLE, VELOCITY],
    );
    out(
        &mut t,
        real(
            37,
            "orthosis.torque",
            "Orthosis torque (hip, knee, ankle) from the load sharing",
            "N.m",
            |m, i| m.model.outputs().human.orthosis_torque[i],
            None,
        ),
        3,
        all(),
    );
    out(
        &mut t,
        real(
            40,
            "muscle.activation",
            "Muscle activation a_j relative to the maximum force f*_j (order of patient.weakness)",
            "1",
            |m, i| m.model.outputs().human.activation[i],
            None,
        ),
        8,
        all(),
    );
    out(
        &mut t,
        real(
            48,
            "muscle.force",
            "Muscle force F_j = a_j f*_j",
            "N",
            |m, i| m.model.outputs().human.muscle_force[i],
            None,
        ),
        8,
        all(),
    );
    out(
        &mut t,
        real(
            56,
            "muscle.power",
            "Muscle power P_m = sum of -F_j v_ce,j (positive = concentric)",
            "W",
            |m, _| m.model.outputs().human.muscle_power,
            None,
        ),
        0,
        all(),
    );
    out(
        &mut t,
        real(
            57,
            "orthosis.power",
            "Orthosis power = sum of orthosis torque times joint velocity",
            "W",
            |m, _| m.model.outputs().human.orthosis_power,
            None,
        ),
        0,
        all(),
    );
    out(
        &mut t,
        real(
            58,
            "sharing.residual",
            "Norm of the reserve torques the muscles and orthosis cannot supply (0 when feasible)",
            "N.m",
            |m, _| m.model.outputs().human.residual,
            None,
        ),
        0,
        all(),
    );
    out(
        &mut t,
        real(
            59,
            "sharing.reserve_torque",
            "Reserve torque (hip, knee, ankle) neither muscles nor orthosis can supply",
            "N.m",
            |m, i| m.model.outputs().human.reserve_torque[i],
            None,
        ),
        3,
        all(),
    );
    out(
        &mut t,
        real(
            62,
            "metrics.mise",
            "Running MISE = (1/t_f) integral of e^2 dt since the start",
            "rad2",
            |m, _| m.model.outputs().mise,
            None,
        ),
        0,
        vec![],
    );
    out(
        &mut t,
        real(
            63,
            "metrics.cost",
            "Running cost J = metrics.cost_muscle + metrics.cost_tracking",
            "s",
            |m, _| m.model.outputs().cost,
            None,
        ),
        0,
        vec![],
    );
    out(
        &mut t,
        real(
            64,
            "metrics.cost_muscle",
            "Muscle term of J: beta * integral of (P_m/P_ref)^2",
            "s",
            |m, _| m.model.outputs().cost_muscle,
            None,
        ),
        0,
        vec![],
    );
    out(
        &mut t,
        real(
            65,
            "metrics.cost_tracking",
            "Tracking term of J: (1-beta) * integral of (e/e_ref)^2",
            "s",
            |m, _| m.model.outputs().cost_tracking,
            None,
        ),
        0,
        vec![],
    );
    t.string(
        66,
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

impl FmuModel for PatientGait {
    fn info() -> &'static FmuInfo {
        &INFO
    }

    fn text() -> &'static ModelText {
        &TEXT
    }

    fn table() -> &'static VariableTable<Self> {
        static TABLE: OnceLock<VariableTable<PatientGait>> = OnceLock::new();
        TABLE.get_or_init(build_table)
    }

    fn defaults() -> Self {
        PatientGait {
            model: PatientGaitModel::default(),
            start_time: 0.0,
            initialized: false,
            warning_status: false,
            pending_error: None,
            trial_file: String::new(),
            trial: None,
            resources: None,
        }
    }

    fn instantiate(resources: Option<&Path>) -> Result<Self, String> {
        Ok(PatientGait {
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

    fn setup_experiment(&mut self, start_time: f64, _stop_time: Option<f64>) {
        self.start_time = start_time;
        self.model.restart(start_time);
    }

    fn after_set(&mut self, ctx: SetContext) {
        if ctx == SetContext::StepComplete || self.initialized {
            let inputs = self.model.inputs;
            if let Err(e) = self.model.set_inputs(inputs) {
                self.pending_error = Some(e);
            }
        } else {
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
        if let Some(e) = self.pending_error.take() {
            return StepOutcome::Discard(format!("at t = {t}: {e}"));
        }
        self.model.set_time(t);
        match self.model.step(h) {
            Ok(message) => condition_outcome(message, self.warning_status),
            Err(msg) => StepOutcome::Discard(msg),
        }
    }

    fn time(&self) -> f64 {
        self.model.time()
    }

    type Saved = SavedPatientGait;

    fn save(&self) -> SavedPatientGait {
        let PatientGait {
            model,
            start_time,
            initialized,
            warning_status,
            pending_error,
            trial_file,
            trial,
            resources: _,
        } = self;
        let (params, inputs, state) = model.save();
        SavedPatientGait {
            start_time: *start_time,
            initialized: *initialized,
            warning_status: *warning_status,
            pending_error: pending_error.clone(),
            trial_file: trial_file.clone(),
            trial: trial.as_deref().cloned(),
            params,
            inputs,
            state,
        }
    }

    fn restore(&mut self, s: SavedPatientGait) -> Result<(), String> {
        self.start_time = s.start_time;
        self.initialized = s.initialized;
        self.warning_status = s.warning_status;
        self.pending_error = s.pending_error;
        self.trial_file = s.trial_file;
        self.trial = s.trial.map(Arc::new);
        // The saved gait (the trial's, or the embedded one), not the instance's.
        self.model
            .set_gait(gait_trial::gait_of(self.trial.as_deref()));
        self.model.restore((s.params, s.inputs, s.state));
        Ok(())
    }
}

/// A serialized PatientGait state: the FMU-level fields and the model's.
#[derive(Serialize, Deserialize)]
pub struct SavedPatientGait {
    start_time: f64,
    initialized: bool,
    warning_status: bool,
    pending_error: Option<String>,
    trial_file: String,
    /// The applied trial, fitted gait included (a decoding instance need not read the file).
    trial: Option<AppliedTrial>,
    params: KafoParameters,
    inputs: KneeInputs,
    state: PatientState,
}
