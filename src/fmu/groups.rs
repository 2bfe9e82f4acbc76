//! Variables several FMUs share, declared once: their [`Def`]s (name, type, unit, bounds,
//! description) and group macros that bind them to a model's fields given the path to the
//! sub-model, e.g. `controller_group!(|m| m.model.params)` in KafoOrthosis and
//! `controller_group!(|m| m)` in KneeController. An FMU lists each variable where it
//! belongs with its value reference: `0 => c.take("controller.kp")`.

use crate::fmu::variables::{Decl, Group};
use crate::model::sharing::SolverChoice;
pub use defs::*;

#[rustfmt::skip] // one line per variable
mod defs {
    use crate::fmu::gait_trial;
    use crate::fmu::variables::{
        calculated, float, input, int, output, param, Def, BOOLEAN, STRING,
    };
    use crate::model::kafo::MAX_CYCLE_DURATION;
    use crate::model::mechanics::body_dimensions::{MAX_HEIGHT, MAX_LENGTH};

    /// A body length's description with the meaning of 0.
    macro_rules! body {
        ($d:literal) => {
            concat!($d, "; 0: from the gait trial if it gives one, else scaled with the height")
        };
    }

    pub const CONTROLLER_KP: Def = param("controller.kp", float("V/rad").min(0.0), "Proportional gain k_p of the PI controller");
    pub const CONTROLLER_KI: Def = param("controller.ki", float("V/(rad.s)").min(0.0), "Integral gain k_i of the PI controller");
    pub const MOTOR_USE_VOLTAGE_LIMIT: Def = param("motor.use_voltage_limit", BOOLEAN, "Limit the motor voltage to +-motor.voltage_max (with clamping anti-windup)");
    pub const MOTOR_VOLTAGE_MAX: Def = param("motor.voltage_max", float("V").min(0.0), "Voltage limit when motor.use_voltage_limit, > 0");
    pub const MOTOR_VOLTAGE_DISTURBANCE: Def = input("motor.voltage_disturbance", float("V"), "Voltage added to the PI command before the limit");
    pub const MOTOR_GAIN: Def = param("motor.gain", float("rad/(V.s)").min(0.0), "Motor gain K of P(s) = K/(s(tau s + 1)), > 0");
    pub const MOTOR_TIME_CONSTANT: Def = param("motor.time_constant", float("s").min(0.0), "Motor time constant tau of P(s), > 0");

    pub const PATIENT_WEAKNESS: Def = param("patient.weakness", float("1").range(0.0, 1.0), "Weakness factor p_j (1 innervated, 0 denervated), the activation of the f* contraction dynamics; muscles 1 iliopsoas, 2 rectus femoris, 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus (default: AIS C patient)").array(8);
    pub const ORTHOSIS_MAX_TORQUE: Def = param("orthosis.max_torque", float("N.m").min(0.0), "Maximal orthosis torque T*_o per joint (1 hip, 2 knee, 3 ankle), >= 0; 0 = no actuator at that joint").array(3);
    pub const SHARING_SOLVER: Def = param("sharing.solver", int(1, 2), "Load-sharing solver: 1 = structured exact solver, KKT-certified, clarabel fallback (default); 2 = clarabel only (reference)");
    pub const SHARING_WEIGHT_MUSCLE: Def = param("sharing.weight_muscle", float("1").min(0.0), "Weight w_mt of the muscle power term of the sharing cost, >= 0");
    pub const SHARING_WEIGHT_ORTHOSIS: Def = param("sharing.weight_orthosis", float("1").min(0.0), "Weight w_o of the orthosis power term of the sharing cost, >= 0 (not both weights 0)");
    pub const PASSIVE_SCALE: Def = param("passive.scale", float("1").min(0.0), "Factor on the passive joint moments (elastic and damping), >= 0 (SCI patients: > 1)");
    pub const MUSCLE_B_R: Def = param("muscle.b_r", float("1/s").min(0.0), "Hill constant B_r of the force-velocity relation, > 0; 5.2 (van Soest & Bobbert 1993, default); the paper prints 0.52");
    pub const FMI_WARNING_STATUS: Def = param("fmi.warning_status", BOOLEAN, "Return a Warning status (fmi2Warning, fmi3Warning) from the doStep that starts an infeasible load-sharing episode (default false: such a step returns OK, logs the episode once under logStatusWarning and reports it in sharing.residual; some masters abort on a Warning from a step)");
    pub const GAIT_TRIAL_FILE: Def = param("gait.trial_file", STRING, gait_trial::DESCRIPTION);

    pub const COST_BETA: Def = param("cost.beta", float("1").range(0.0, 1.0), "Weight beta of muscle power against tracking error in J");
    pub const COST_E_REF: Def = param("cost.e_ref", float("rad").min(0.0), "Normalizer e_ref of the tracking term of J; 0 = RMS of the reference knee angle about its mean");
    pub const COST_P_REF: Def = param("cost.p_ref", float("W").min(0.0), "Normalizer P_ref of the muscle-power term of J; 0 = RMS muscle power of one cycle following the reference exactly");
    pub const GAIT_DURATION: Def = param("gait.duration", float("s").range(0.0, MAX_CYCLE_DURATION), "Duration t_f of one gait cycle (Winter's stride: 0.987 s), in (0, 100] s");
    pub const PATIENT_BODY_MASS: Def = param("patient.body_mass", float("kg").min(0.0), "Body mass of the patient, > 0");

    pub const PATIENT_HEIGHT: Def = param("patient.height", float("m").range(0.0, MAX_HEIGHT), "Body height; 0: the gait trial's height, else Winter's subject (1.4875 m = (thigh + leg)/(0.245 + 0.246), Winter Fig. 4.1); lengths not given scale with it");
    pub const PATIENT_THIGH_LENGTH: Def = param("patient.thigh_length", float("m").range(0.0, MAX_LENGTH), body!("Thigh length, hip -> knee joint"));
    pub const PATIENT_LEG_LENGTH: Def = param("patient.leg_length", float("m").range(0.0, MAX_LENGTH), body!("Leg (shank) length, knee -> ankle joint"));
    pub const PATIENT_HAT_LENGTH: Def = param("patient.hat_length", float("m").range(0.0, MAX_LENGTH), body!("HAT length, hip -> shoulder joint"));
    pub const PATIENT_HEEL_LENGTH: Def = param("patient.heel_length", float("m").range(0.0, MAX_LENGTH), body!("Foot: ankle -> heel, along the foot"));
    pub const PATIENT_TOE_LENGTH: Def = param("patient.toe_length", float("m").range(0.0, MAX_LENGTH), body!("Foot: ankle -> toe, along the foot"));
    pub const PATIENT_ANKLE_HEIGHT: Def = param("patient.ankle_height", float("m").range(0.0, MAX_LENGTH), body!("Foot: ankle above the sole"));
    pub const PATIENT_EFFECTIVE_HEIGHT: Def = calculated("patient.effective_height", float("m"), "Body height the model uses");
    pub const PATIENT_EFFECTIVE_THIGH_LENGTH: Def = calculated("patient.effective_thigh_length", float("m"), "Thigh length the model uses (hip -> knee)");
    pub const PATIENT_EFFECTIVE_LEG_LENGTH: Def = calculated("patient.effective_leg_length", float("m"), "Leg length the model uses (knee -> ankle)");
    pub const PATIENT_EFFECTIVE_HAT_LENGTH: Def = calculated("patient.effective_hat_length", float("m"), "HAT length the model uses (hip -> shoulder)");
    pub const PATIENT_EFFECTIVE_HEEL_LENGTH: Def = calculated("patient.effective_heel_length", float("m"), "Ankle -> heel length the model uses");
    pub const PATIENT_EFFECTIVE_TOE_LENGTH: Def = calculated("patient.effective_toe_length", float("m"), "Ankle -> toe length the model uses");
    pub const PATIENT_EFFECTIVE_ANKLE_HEIGHT: Def = calculated("patient.effective_ankle_height", float("m"), "Ankle height above the sole the model uses");

    pub const COST_P_REF_USED: Def = calculated("cost.p_ref_used", float("W"), "P_ref actually used in J");
    pub const COST_E_REF_USED: Def = calculated("cost.e_ref_used", float("rad"), "e_ref actually used in J");
    pub const METRICS_MISE: Def = output("metrics.mise", float("rad2"), "Running MISE (1/t_f) * integral of e^2 from the start time; equals MISE at t = t_f");
    pub const METRICS_COST: Def = output("metrics.cost", float("s"), "Running cost J = metrics.cost_muscle + metrics.cost_tracking");
    pub const METRICS_COST_MUSCLE: Def = output("metrics.cost_muscle", float("s"), "Muscle term of J: beta * integral of (P_m/P_ref)^2");
    pub const METRICS_COST_TRACKING: Def = output("metrics.cost_tracking", float("s"), "Tracking term of J: (1-beta) * integral of (e/e_ref)^2");

    pub const PASSIVE_TORQUE: Def = output("passive.torque", float("N.m"), "Passive joint moment (hip, knee, ankle)").array(3);
    pub const ORTHOSIS_TORQUE: Def = output("orthosis.torque", float("N.m"), "Orthosis torque T_o,k = o_k T*_o,k per joint (1 hip, 2 knee, 3 ankle) from the load sharing").array(3);
    pub const MUSCLE_ACTIVATION: Def = output("muscle.activation", float("1"), "Muscle activation a_j in [0, 1] relative to the maximum force f*_j (F_j = a_j f*_j; order of patient.weakness)").array(8);
    pub const MUSCLE_FORCE: Def = output("muscle.force", float("N"), "Muscle force F_j = a_j f*_j").array(8);
    pub const MUSCLE_POWER: Def = output("muscle.power", float("W"), "Muscle power P_m = sum_j -F_j v_ce,j (positive = concentric)");
    pub const ORTHOSIS_POWER: Def = output("orthosis.power", float("W"), "Orthosis power P_o = sum_k T_o,k theta'_k (positive = motor)");
    pub const SHARING_RESIDUAL: Def = output("sharing.residual", float("N.m"), "Residual |r|, the Euclidean norm of the reserve torques the muscles and orthosis cannot supply (0 when feasible; above 1e-6 N.m the demand is not met)");
    pub const SHARING_RESERVE_TORQUE: Def = output("sharing.reserve_torque", float("N.m"), "Reserve torque r_k per joint: the part of the demand neither muscles nor orthosis can give").array(3);
}

/// `sharing.solver`'s value of a choice.
pub fn solver_code(s: SolverChoice) -> i32 {
    match s {
        SolverChoice::Structured => 1,
        SolverChoice::Clarabel => 2,
    }
}

/// The body group's variables at the value references KafoOrthosis and PatientGait give
/// them: the dimensions as set at 200-206, as the model uses them at 210-216, in the
/// group's order.
pub fn body_variables<M>(body: Group<M>) -> Vec<(u32, Decl<M>)> {
    let references = (200..207).chain(210..217);
    assert_eq!(
        body.0.len(),
        references.clone().count(),
        "the body group changed"
    );
    references.zip(body.0).collect()
}

/// The choice of a `sharing.solver` value (in [1, 2], checked by the table).
pub fn solver_choice(v: i32) -> SolverChoice {
    if v == 2 {
        SolverChoice::Clarabel
    } else {
        SolverChoice::Structured
    }
}

/// The PI controller's parameters of a sub-model with fields `kp`, `ki`,
/// `use_voltage_limit`, `voltage_max` (`KafoParameters`, `KneeController`).
#[macro_export]
macro_rules! controller_group {
    (|$m:ident| $p:expr) => {{
        use $crate::fmu::groups::*;
        $crate::fmu::variables::Group(vec![
            CONTROLLER_KP.with($crate::rw!(|$m| $p.kp)),
            CONTROLLER_KI.with($crate::rw!(|$m| $p.ki)),
            MOTOR_USE_VOLTAGE_LIMIT.with($crate::rw!(|$m| $p.use_voltage_limit)),
            MOTOR_VOLTAGE_MAX.with($crate::rw!(|$m| $p.voltage_max)),
        ])
    }};
}

/// The motor's parameters of a [`crate::model::motor::Motor`].
#[macro_export]
macro_rules! motor_group {
    (|$m:ident| $p:expr) => {{
        use $crate::fmu::groups::*;
        $crate::fmu::variables::Group(vec![
            MOTOR_GAIN.with($crate::rw!(|$m| $p.gain)),
            MOTOR_TIME_CONSTANT.with($crate::rw!(|$m| $p.time_constant)),
        ])
    }};
}

/// The patient and load-sharing parameters of a sub-model with fields `weakness`,
/// `orthosis_max_torque`, `solver` (`KafoParameters`, `HumanParameters`).
#[macro_export]
macro_rules! sharing_group {
    (|$m:ident| $p:expr) => {{
        use $crate::fmu::groups::*;
        use $crate::fmu::variables::Acc;
        $crate::fmu::variables::Group(vec![
            PATIENT_WEAKNESS.with($crate::rw!(|$m, i| $p.weakness[i])),
            ORTHOSIS_MAX_TORQUE.with($crate::rw!(|$m, i| $p.orthosis_max_torque[i])),
            SHARING_SOLVER.with(Acc::Int32(
                |$m: &M, _| solver_code($p.solver),
                Some(|$m: &mut M, _, v| $p.solver = solver_choice(v)),
            )),
        ])
    }};
}

/// Every `KafoParameters` variable of KafoOrthosis and PatientGait, the sharing group's
/// included, given the path to the parameters.
#[macro_export]
macro_rules! kafo_params_group {
    (|$m:ident| $p:expr) => {{
        use $crate::fmu::groups::*;
        let mut g = $crate::fmu::variables::Group(vec![
            COST_BETA.with($crate::rw!(|$m| $p.beta)),
            COST_E_REF.with($crate::rw!(|$m| $p.e_ref)),
            COST_P_REF.with($crate::rw!(|$m| $p.p_ref)),
            GAIT_DURATION.with($crate::rw!(|$m| $p.cycle_duration)),
            PATIENT_BODY_MASS.with($crate::rw!(|$m| $p.body_mass)),
            PASSIVE_SCALE.with($crate::rw!(|$m| $p.passive_scale)),
            SHARING_WEIGHT_MUSCLE.with($crate::rw!(|$m| $p.sharing_weights.muscle)),
            SHARING_WEIGHT_ORTHOSIS.with($crate::rw!(|$m| $p.sharing_weights.orthosis)),
            MUSCLE_B_R.with($crate::rw!(|$m| $p.muscle_b_r)),
        ]);
        g.0.extend($crate::sharing_group!(|$m| $p).0);
        g
    }};
}

/// The running metrics of an outputs struct with fields `p_ref`, `e_ref`, `mise`, `cost`,
/// `cost_muscle`, `cost_tracking` (`KafoOutputs`, `PatientOutputs`).
#[macro_export]
macro_rules! metrics_group {
    (|$m:ident| $p:expr) => {{
        use $crate::fmu::groups::*;
        $crate::fmu::variables::Group(vec![
            COST_P_REF_USED.with($crate::ro!(|$m| $p.p_ref)),
            COST_E_REF_USED.with($crate::ro!(|$m| $p.e_ref)),
            METRICS_MISE.with($crate::ro!(|$m| $p.mise)),
            METRICS_COST.with($crate::ro!(|$m| $p.cost)),
            METRICS_COST_MUSCLE.with($crate::ro!(|$m| $p.cost_muscle)),
            METRICS_COST_TRACKING.with($crate::ro!(|$m| $p.cost_tracking)),
        ])
    }};
}

/// The load-sharing outputs of a [`crate::model::human::HumanFrame`].
#[macro_export]
macro_rules! frame_group {
    (|$m:ident| $p:expr) => {{
        use $crate::fmu::groups::*;
        $crate::fmu::variables::Group(vec![
            PASSIVE_TORQUE.with($crate::ro!(|$m, i| $p.passive_torque[i])),
            ORTHOSIS_TORQUE.with($crate::ro!(|$m, i| $p.orthosis_torque[i])),
            MUSCLE_ACTIVATION.with($crate::ro!(|$m, i| $p.activation[i])),
            MUSCLE_FORCE.with($crate::ro!(|$m, i| $p.muscle_force[i])),
            MUSCLE_POWER.with($crate::ro!(|$m| $p.muscle_power)),
            ORTHOSIS_POWER.with($crate::ro!(|$m| $p.orthosis_power)),
            SHARING_RESIDUAL.with($crate::ro!(|$m| $p.residual)),
            SHARING_RESERVE_TORQUE.with($crate::ro!(|$m, i| $p.reserve_torque[i])),
        ])
    }};
}

/// The patient's body (`patient.height`, `patient.*_length`, `patient.ankle_height`; 0 = not
/// given) of a [`crate::model::mechanics::BodyDimensions`] at `$p`, and the read-backs
/// `patient.effective_*` of the [`crate::model::mechanics::EffectiveBody`] `$e` resolves to
/// ([`crate::model::mechanics::body_dimensions`] holds the rule).
#[macro_export]
macro_rules! body_group {
    (|$m:ident| $p:expr, $e:expr) => {{
        use $crate::fmu::groups::*;
        $crate::fmu::variables::Group(vec![
            PATIENT_HEIGHT.with($crate::rw!(|$m| $p.height)),
            PATIENT_THIGH_LENGTH.with($crate::rw!(|$m| $p.thigh_length)),
            PATIENT_LEG_LENGTH.with($crate::rw!(|$m| $p.leg_length)),
            PATIENT_HAT_LENGTH.with($crate::rw!(|$m| $p.hat_length)),
            PATIENT_HEEL_LENGTH.with($crate::rw!(|$m| $p.heel_length)),
            PATIENT_TOE_LENGTH.with($crate::rw!(|$m| $p.toe_length)),
            PATIENT_ANKLE_HEIGHT.with($crate::rw!(|$m| $p.ankle_height)),
            PATIENT_EFFECTIVE_HEIGHT.with($crate::ro!(|$m| $e.height)),
            PATIENT_EFFECTIVE_THIGH_LENGTH.with($crate::ro!(|$m| $e.thigh_length)),
            PATIENT_EFFECTIVE_LEG_LENGTH.with($crate::ro!(|$m| $e.leg_length)),
            PATIENT_EFFECTIVE_HAT_LENGTH.with($crate::ro!(|$m| $e.hat_length)),
            PATIENT_EFFECTIVE_HEEL_LENGTH.with($crate::ro!(|$m| $e.heel_length)),
            PATIENT_EFFECTIVE_TOE_LENGTH.with($crate::ro!(|$m| $e.toe_length)),
            PATIENT_EFFECTIVE_ANKLE_HEIGHT.with($crate::ro!(|$m| $e.ankle_height)),
        ])
    }};
}
