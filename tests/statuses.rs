//! SPEC §9, statuses every master accepts: with default parameters (and for the paper's
//! three patients) a full cycle returns fmi2OK from every call of both FMUs and logs
//! nothing at warning level or above — OMSimulator aborts on any fmi2DoStep status other
//! than fmi2OK / fmi2Discard. `fmi.warning_status` restoring fmi2Warning is tested in
//! tests/kafo_human.rs and tests/load_sharing_fmu.rs.

use kafo_fmu::fmi2::types::fmi2OK;
use kafo_fmu::model::gait::GaitTrajectory;
use kafo_fmu::model::mechanics::inverse_dynamics::joint_torques;
use kafo_fmu::model::mechanics::segments::BodyParameters;
use kafo_fmu::model::patient::PRESETS;
use kafo_master::{Causality, Fmu, Instance, Status, VarType};

mod common;

const CYCLE: f64 = 0.987;
const H: f64 = 1e-3;

fn ok(s: kafo_master::Result<Status>, what: &str) {
    assert_eq!(
        s.unwrap_or_else(|e| panic!("{what}: {e}")),
        Status::Ok,
        "{what}"
    );
}

fn real_outputs(fmu: &Fmu) -> Vec<u32> {
    fmu.model_description()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|v| v.value_reference)
        .collect()
}

/// Instantiate → setup → parameters → init → one cycle (inputs set every step where the
/// model has them) → terminate → free, every status fmi2OK, no warning in the log.
fn cycle(fmu: &Fmu, reals: &[(String, f64)], inputs: impl Fn(&mut Instance, usize)) {
    let mut i = fmu.instantiate("statuses", false, true).unwrap();
    ok(i.set_debug_logging(true, &[]), "fmi2SetDebugLogging");
    ok(
        i.setup_experiment(None, 0.0, Some(CYCLE)),
        "fmi2SetupExperiment",
    );
    ok(i.enter_initialization_mode(), "fmi2EnterInitializationMode");
    for (name, v) in reals {
        ok(i.set_real_by_name(name, *v), name);
    }
    inputs(&mut i, 0);
    ok(i.exit_initialization_mode(), "fmi2ExitInitializationMode");
    let outputs = real_outputs(fmu);
    let mut values = vec![0.0; outputs.len()];
    let steps = (CYCLE / H).round() as usize;
    for k in 0..steps {
        let s = i.raw_do_step(k as f64 * H, H, 1);
        assert_eq!(s, fmi2OK, "fmi2DoStep at step {k}");
        ok(i.get_real(&outputs, &mut values), "fmi2GetReal");
        inputs(&mut i, k + 1);
    }
    ok(i.terminate(), "fmi2Terminate");
    let loud: Vec<_> = i
        .take_log()
        .into_iter()
        .filter(|r| r.status != fmi2OK)
        .collect();
    assert!(loud.is_empty(), "{loud:?}");
}

#[test]
fn kafo_orthosis_default_cycle_is_all_ok() {
    let fmu = Fmu::open(common::kafo_fmu()).unwrap();
    cycle(&fmu, &[], |_, _| {});
}

#[test]
fn kafo_orthosis_presets_are_all_ok() {
    let fmu = Fmu::open(common::kafo_fmu()).unwrap();
    for p in &PRESETS {
        cycle(&fmu, &p.fmu_parameters(), |_, _| {});
    }
}

#[test]
fn load_sharing_over_winter_gait_is_all_ok() {
    let fmu = Fmu::open(common::load_sharing_fmu()).unwrap();
    let gait = GaitTrajectory::winter();
    let body = BodyParameters::default();
    let names: Vec<String> = ["angle", "velocity", "torque"]
        .iter()
        .flat_map(|q| (1..=3).map(move |k| format!("joint.{q}[{k}]")))
        .collect();
    let feed = |i: &mut Instance, k: usize| {
        let t = k as f64 * H;
        let s = gait.sample(t, CYCLE);
        let tq = joint_torques(&gait, &body, t, CYCLE, None).torques();
        let v = [
            s.hip.q, s.knee.q, s.ankle.q, s.hip.dq, s.knee.dq, s.ankle.dq, tq[0], tq[1], tq[2],
        ];
        for (n, x) in names.iter().zip(v) {
            ok(i.set_real_by_name(n, x), n);
        }
    };
    cycle(&fmu, &[], feed);
    // The paper's patients' weakness in the block too.
    for p in &PRESETS {
        let w: Vec<(String, f64)> = p
            .weakness
            .iter()
            .enumerate()
            .map(|(j, x)| (format!("patient.weakness[{}]", j + 1), *x))
            .collect();
        cycle(&fmu, &w, feed);
    }
}

#[test]
fn composable_fmus_default_cycles_are_all_ok() {
    for id in ["KneeController", "KneeMotor"] {
        let fmu = Fmu::open(common::fmu_dir().join(format!("{id}.fmu"))).unwrap();
        cycle(&fmu, &[], |_, _| {});
    }
    // The patient with a knee that walks (Winter's reference knee as its inputs); a knee
    // held still while the gait goes on is, rightly, infeasible at times.
    let fmu = Fmu::open(common::fmu_dir().join("PatientGait.fmu")).unwrap();
    let gait = GaitTrajectory::winter();
    cycle(&fmu, &[], |i, k| {
        let knee = gait.sample(k as f64 * H, CYCLE).knee;
        for (n, x) in [
            ("knee.angle", knee.q),
            ("knee.velocity", knee.dq),
            ("knee.acceleration", knee.ddq),
        ] {
            ok(i.set_real_by_name(n, x), n);
        }
    });
}
