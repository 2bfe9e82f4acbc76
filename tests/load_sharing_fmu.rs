//! LoadSharing.fmu through the Rust FMI master (driven by Winter's gait and its inverse
//! dynamics) and fmpy: torque balance and bounds, equality with the in-process model,
//! structured vs clarabel, the limiting patients, reserve warnings, refused inputs.

mod common;

use common::load_sharing_inputs::{winter_inputs, INPUT_NAMES};

use std::collections::HashMap;

use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::load_sharing::LoadSharing;
use kafo_fmu::fmu::slave::{FmuModel, ModelSlave, Slave, StepOutcome};
use kafo_fmu::fmu::variables::SetContext;
use kafo_fmu::model::human::RESIDUAL_THRESHOLD;
use kafo_fmu::model::muscle::params::GAIT2D_MUSCLES;
use kafo_fmu::model::passive::PassiveMoments;
use kafo_master::{simulate, Fmu, Instance, SimulationOptions, Status, Value};

const CYCLE: f64 = 0.987;
const H: f64 = 1e-3;
const STEPS: usize = 987;
const BALANCE_TOL: f64 = 1e-6;

#[derive(Clone, Copy, Debug)]
struct Inputs {
    angle: [f64; 3],
    velocity: [f64; 3],
    torque: [f64; 3],
}

impl Inputs {
    fn values(&self) -> [f64; 9] {
        let (a, v, t) = (self.angle, self.velocity, self.torque);
        [a[0], a[1], a[2], v[0], v[1], v[2], t[0], t[1], t[2]]
    }
}

/// Winter's stride at t_k = k·1 ms, k = 0..=STEPS (tests/common/load_sharing_inputs.rs).
fn gait_inputs() -> Vec<Inputs> {
    winter_inputs(CYCLE, H, STEPS)
        .into_iter()
        .map(|[a1, a2, a3, v1, v2, v3, t1, t2, t3]| Inputs {
            angle: [a1, a2, a3],
            velocity: [v1, v2, v3],
            torque: [t1, t2, t3],
        })
        .collect()
}

const INTEGER_OUTPUTS: [&str; 2] = ["sharing.iterations", "sharing.solver_used"];

/// Outputs read at one communication point, with the inputs the frame was shared with.
#[derive(Clone, Debug, PartialEq)]
struct Row {
    inputs: [f64; 9],
    real: Vec<f64>,
    integer: Vec<i32>,
}

#[derive(Debug)]
struct Run {
    names: HashMap<String, usize>,
    /// After initialization; then per step: after fmi2DoStep, after setting the next inputs.
    rows: Vec<Row>,
    /// Per step: 0 OK, 1 Warning.
    statuses: Vec<u8>,
}

impl Run {
    fn get(&self, row: &Row, name: &str) -> f64 {
        row.real[self.names[name]]
    }
    fn get3(&self, row: &Row, base: &str) -> [f64; 3] {
        std::array::from_fn(|k| self.get(row, &format!("{base}[{}]", k + 1)))
    }
    fn get8(&self, row: &Row, base: &str) -> [f64; 8] {
        std::array::from_fn(|j| self.get(row, &format!("{base}[{}]", j + 1)))
    }
}

fn names() -> HashMap<String, usize> {
    common::real_output_names::<LoadSharing>()
        .into_iter()
        .enumerate()
        .map(|(i, n)| (n, i))
        .collect()
}

/// The gait run through the Rust master: set inputs, read, step, read, ...
fn run_master(params: &[(&str, Value)], inputs: &[Inputs]) -> Run {
    let fmu = Fmu::open(common::load_sharing_fmu()).expect("open LoadSharing.fmu");
    let mut inst = fmu.instantiate("gait", false, false).unwrap();
    let ivr: Vec<u32> = INPUT_NAMES
        .iter()
        .map(|n| inst.value_reference(n).unwrap())
        .collect();
    let rvr: Vec<u32> = common::real_output_names::<LoadSharing>()
        .iter()
        .map(|n| inst.value_reference(n).unwrap())
        .collect();
    let zvr: Vec<u32> = INTEGER_OUTPUTS
        .iter()
        .map(|n| inst.value_reference(n).unwrap())
        .collect();
    let read = |inst: &mut Instance, used: &Inputs| {
        let mut real = vec![0.0; rvr.len()];
        inst.get_real(&rvr, &mut real).unwrap();
        let mut integer = vec![0; zvr.len()];
        inst.get_integer(&zvr, &mut integer).unwrap();
        Row {
            inputs: used.values(),
            real,
            integer,
        }
    };
    inst.setup_experiment(None, 0.0, Some(CYCLE)).unwrap();
    inst.enter_initialization_mode().unwrap();
    for (n, v) in params {
        inst.set_value_by_name(n, v).unwrap();
    }
    inst.set_real(&ivr, &inputs[0].values()).unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut rows = vec![read(&mut inst, &inputs[0])];
    let mut statuses = Vec::new();
    for k in 0..inputs.len() - 1 {
        let status = inst.do_step(k as f64 * H, H, true).unwrap();
        statuses.push(u8::from(status == Status::Warning));
        rows.push(read(&mut inst, &inputs[k]));
        inst.set_real(&ivr, &inputs[k + 1].values()).unwrap();
        rows.push(read(&mut inst, &inputs[k + 1]));
    }
    inst.terminate().unwrap();
    inst.free();
    Run {
        names: names(),
        rows,
        statuses,
    }
}

/// The same calls in-process, through the Slave trait the FMI layer calls.
fn run_in_process(params: &[(&str, Value)], inputs: &[Inputs]) -> Run {
    let table = LoadSharing::table();
    let vr = |n: &str| table.by_name(n).unwrap().0;
    let ivr: Vec<u32> = INPUT_NAMES.iter().map(|n| vr(n)).collect();
    let rvr: Vec<u32> = common::real_output_names::<LoadSharing>()
        .iter()
        .map(|n| vr(n))
        .collect();
    let zvr: Vec<u32> = INTEGER_OUTPUTS.iter().map(|n| vr(n)).collect();
    let read = |s: &ModelSlave<LoadSharing>, used: &Inputs| Row {
        inputs: used.values(),
        real: rvr.iter().map(|&v| s.get_real(v).unwrap()).collect(),
        integer: zvr.iter().map(|&v| s.get_integer(v).unwrap()).collect(),
    };
    let init = SetContext::InitializationMode;
    let mut s = ModelSlave::<LoadSharing>::new(None).unwrap();
    s.setup_experiment(0.0, Some(CYCLE));
    for (n, v) in params {
        match v {
            Value::Real(x) => s.set_reals(&[vr(n)], &[*x], init).unwrap(),
            Value::Integer(x) => s.set_integers(&[vr(n)], &[*x], init).unwrap(),
            Value::Boolean(x) => s.set_booleans(&[vr(n)], &[*x], init).unwrap(),
            Value::String(x) => s.set_strings(&[vr(n)], &[x.as_str()], init).unwrap(),
        }
    }
    s.set_reals(&ivr, &inputs[0].values(), init).unwrap();
    s.exit_initialization().unwrap();
    let mut rows = vec![read(&s, &inputs[0])];
    let mut statuses = Vec::new();
    for k in 0..inputs.len() - 1 {
        statuses.push(match s.do_step(k as f64 * H, H) {
            StepOutcome::Ok => 0,
            StepOutcome::Warning(_) => 1,
            other => panic!("step {k}: {other:?}"),
        });
        rows.push(read(&s, &inputs[k]));
        s.set_reals(&ivr, &inputs[k + 1].values(), SetContext::StepComplete)
            .unwrap();
        rows.push(read(&s, &inputs[k + 1]));
    }
    Run {
        names: names(),
        rows,
        statuses,
    }
}

/// Max over joints of |Σ d F + T_o + r − (T − M_passive)|, N·m (default moment arms).
fn balance_error(run: &Run, row: &Row) -> f64 {
    let f = run.get8(row, "muscle.force");
    let o = run.get3(row, "orthosis.torque");
    let r = run.get3(row, "sharing.reserve_torque");
    let p = run.get3(row, "passive.torque");
    (0..3)
        .map(|k| {
            let muscles: f64 = (0..8)
                .map(|j| GAIT2D_MUSCLES[j].moment_arms[k] * f[j])
                .sum();
            (muscles + o[k] + r[k] - (row.inputs[6 + k] - p[k])).abs()
        })
        .fold(0.0, f64::max)
}

fn check_balance_and_bounds(run: &Run, orthosis_max: [f64; 3]) {
    for (n, row) in run.rows.iter().enumerate() {
        assert!(
            balance_error(run, row) <= BALANCE_TOL,
            "row {n}: torque balance off by {:e} N.m",
            balance_error(run, row)
        );
        for a in run.get8(row, "muscle.activation") {
            assert!((0.0..=1.0).contains(&a), "row {n}: activation {a}");
        }
        let o = run.get3(row, "orthosis.torque");
        for k in 0..3 {
            assert!(
                o[k].abs() <= orthosis_max[k] * (1.0 + 1e-12),
                "row {n}: orthosis torque {} beyond {}",
                o[k],
                orthosis_max[k]
            );
        }
    }
}

fn reserve_rows(run: &Run) -> usize {
    run.rows
        .iter()
        .filter(|r| run.get(r, "sharing.residual") > RESIDUAL_THRESHOLD)
        .count()
}

#[test]
fn gait_cycle_balances_and_equals_the_in_process_model_to_the_last_bit() {
    let inputs = gait_inputs();
    let run = run_master(&[], &inputs);
    check_balance_and_bounds(&run, [100.0; 3]);
    // Passive moments: the model's, at the input kinematics.
    let passive = PassiveMoments::default();
    for (n, row) in run.rows.iter().enumerate() {
        let a = [row.inputs[0], row.inputs[1], row.inputs[2]];
        let v = [row.inputs[3], row.inputs[4], row.inputs[5]];
        assert_eq!(
            run.get3(row, "passive.torque"),
            passive.moments(a, v),
            "{n}"
        );
        // P_m = Σ −F v_ce.
        let f = run.get8(row, "muscle.force");
        let vce = run.get8(row, "muscle.fiber_velocity");
        let pm: f64 = -(0..8).map(|j| f[j] * vce[j]).sum::<f64>();
        assert!((pm - run.get(row, "muscle.power")).abs() <= 1e-9 * (1.0 + pm.abs()));
    }
    let local = run_in_process(&[], &inputs);
    assert_eq!(run.statuses, local.statuses);
    assert_eq!(run.rows.len(), local.rows.len());
    for (n, (a, b)) in run.rows.iter().zip(&local.rows).enumerate() {
        assert_eq!(a.integer, b.integer, "row {n}");
        for (c, (x, y)) in a.real.iter().zip(&b.real).enumerate() {
            assert_eq!(x.to_bits(), y.to_bits(), "row {n} column {c}: {x} vs {y}");
        }
    }
    let clarabel = run
        .rows
        .iter()
        .filter(|r| r.integer[1] == kafo_fmu::fmu::load_sharing::SOLVER_CLARABEL)
        .count();
    let warnings: u32 = run.statuses.iter().map(|&s| u32::from(s)).sum();
    let peak_residual = run
        .rows
        .iter()
        .map(|r| run.get(r, "sharing.residual"))
        .fold(0.0, f64::max);
    let iterations: Vec<i32> = run.rows.iter().map(|r| r.integer[0]).collect();
    println!(
        "Winter gait, AIS C, T*_o = 100 N.m: {} frames, {clarabel} answered by the clarabel fallback ({:.3} %), {} frames with reserves (peak residual {peak_residual:.3e} N.m), {warnings} warning steps, max structured iterations {}",
        run.rows.len(),
        100.0 * clarabel as f64 / run.rows.len() as f64,
        reserve_rows(&run),
        iterations.iter().max().unwrap()
    );
}

#[test]
fn structured_and_clarabel_agree_on_activations() {
    let inputs = gait_inputs();
    let s = run_master(&[], &inputs);
    let c = run_master(&[("sharing.solver", Value::Integer(2))], &inputs);
    check_balance_and_bounds(&c, [100.0; 3]);
    assert!(c.rows.iter().all(|r| r.integer[1] == 2));
    let mut worst: f64 = 0.0;
    for (a, b) in s.rows.iter().zip(&c.rows) {
        let (x, y) = (
            s.get8(a, "muscle.activation"),
            c.get8(b, "muscle.activation"),
        );
        for j in 0..8 {
            worst = worst.max((x[j] - y[j]).abs());
        }
        // Same muscle state: f* is independent of the solver.
        assert_eq!(
            s.get8(a, "muscle.max_force_available"),
            c.get8(b, "muscle.max_force_available")
        );
    }
    println!("structured vs clarabel: max |delta a| = {worst:e}");
    assert!(worst <= 1e-6, "activations differ by {worst:e}");
}

#[test]
fn full_strength_without_orthosis_gives_zero_orthosis_torque() {
    let inputs = gait_inputs();
    let mut params: Vec<(String, Value)> = (1..=8)
        .map(|j| (format!("patient.weakness[{j}]"), Value::Real(1.0)))
        .collect();
    params.extend((1..=3).map(|k| (format!("orthosis.max_torque[{k}]"), Value::Real(0.0))));
    let p: Vec<(&str, Value)> = params
        .iter()
        .map(|(n, v)| (n.as_str(), v.clone()))
        .collect();
    let run = run_master(&p, &inputs);
    check_balance_and_bounds(&run, [0.0; 3]);
    for row in &run.rows {
        assert_eq!(run.get3(row, "orthosis.torque"), [0.0; 3]);
        assert_eq!(run.get(row, "orthosis.power"), 0.0);
    }
    println!(
        "p = 1, no orthosis: {} of {} frames need reserves",
        reserve_rows(&run),
        run.rows.len()
    );
}

#[test]
fn without_muscles_the_orthosis_carries_up_to_its_max_and_the_rest_is_residual() {
    let inputs = gait_inputs();
    const T_MAX: f64 = 40.0;
    let mut params: Vec<(String, Value)> = (1..=8)
        .map(|j| (format!("patient.weakness[{j}]"), Value::Real(0.0)))
        .collect();
    params.extend((1..=3).map(|k| (format!("orthosis.max_torque[{k}]"), Value::Real(T_MAX))));
    let p: Vec<(&str, Value)> = params
        .iter()
        .map(|(n, v)| (n.as_str(), v.clone()))
        .collect();
    let run = run_master(&p, &inputs);
    check_balance_and_bounds(&run, [T_MAX; 3]);
    let (mut saturated, mut within) = (0, 0);
    for (n, row) in run.rows.iter().enumerate() {
        assert_eq!(run.get8(row, "muscle.max_force_available"), [0.0; 8]);
        assert_eq!(run.get8(row, "muscle.force"), [0.0; 8]);
        let p = run.get3(row, "passive.torque");
        let o = run.get3(row, "orthosis.torque");
        let r = run.get3(row, "sharing.reserve_torque");
        let mut r2 = 0.0;
        for k in 0..3 {
            let demand = row.inputs[6 + k] - p[k];
            let carried = demand.clamp(-T_MAX, T_MAX);
            let tol = 1e-9 * (1.0 + demand.abs());
            assert!(
                (o[k] - carried).abs() <= tol,
                "row {n} joint {k}: {} vs {carried}",
                o[k]
            );
            assert!(
                (r[k] - (demand - carried)).abs() <= tol,
                "row {n} joint {k}"
            );
            r2 += (demand - carried).powi(2);
            if demand.abs() > T_MAX {
                saturated += 1;
            } else {
                within += 1;
            }
        }
        assert!((run.get(row, "sharing.residual") - r2.sqrt()).abs() <= 1e-9 * (1.0 + r2.sqrt()));
    }
    assert!(saturated > 0 && within > 0, "{saturated} / {within}");
}

fn messages(inst: &Instance) -> Vec<String> {
    inst.take_log().into_iter().map(|r| r.message).collect()
}

fn initialized(fmu: &Fmu) -> Instance {
    initialized_with(fmu, false)
}

fn initialized_with(fmu: &Fmu, warning_status: bool) -> Instance {
    let mut i = fmu.instantiate("x", false, false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.set_boolean_by_name("fmi.warning_status", warning_status)
        .unwrap();
    let g = gait_inputs()[400];
    for (n, v) in INPUT_NAMES.iter().zip(g.values()) {
        i.set_real_by_name(n, v).unwrap();
    }
    i.exit_initialization_mode().unwrap();
    i
}

#[test]
fn infeasible_demand_is_logged_once_per_episode_and_returns_ok() {
    infeasible_episodes(false);
}

#[test]
fn fmi_warning_status_restores_one_warning_per_episode() {
    infeasible_episodes(true);
}

fn infeasible_episodes(warning_status: bool) {
    let fmu = Fmu::open(common::load_sharing_fmu()).unwrap();
    let mut i = initialized_with(&fmu, warning_status);
    let first_status = if warning_status { fmi2Warning } else { fmi2OK };
    let knee = i.value_reference("joint.torque[2]").unwrap();
    let normal = i.get_real_by_name("joint.torque[2]").unwrap();
    let mut t = 0.0;
    let mut step = |i: &mut Instance| {
        let s = i.raw_do_step(t, H, fmi2True);
        t += H;
        s
    };
    assert_eq!(step(&mut i), fmi2OK);
    assert!(i.get_real_by_name("sharing.residual").unwrap() <= RESIDUAL_THRESHOLD);
    i.take_log();
    for episode in 0..2 {
        assert_eq!(i.raw_set_real(&[knee], &[1e5]), fmi2OK);
        assert_eq!(step(&mut i), first_status, "episode {episode}");
        let log = i.take_log();
        assert_eq!(log.len(), 1, "{log:?}");
        assert!(log[0].message.contains("cannot be met"), "{log:?}");
        assert_eq!(
            (log[0].status, log[0].category.as_str()),
            (fmi2Warning, "logStatusWarning")
        );
        for _ in 0..5 {
            assert_eq!(step(&mut i), fmi2OK);
            let residual = i.get_real_by_name("sharing.residual").unwrap();
            // The knee carries all it can; the reserve takes the rest.
            assert!(residual > 9e4, "residual {residual}");
            let r = i.get_real_by_name("sharing.reserve_torque[2]").unwrap();
            assert!((residual - r.abs()).abs() <= 1e-6 * residual);
        }
        assert!(messages(&i).is_empty());
        assert_eq!(i.raw_set_real(&[knee], &[normal]), fmi2OK);
        assert_eq!(step(&mut i), fmi2OK);
        assert!(i.get_real_by_name("sharing.residual").unwrap() <= RESIDUAL_THRESHOLD);
    }
    i.terminate().unwrap();
}

#[test]
fn nan_inputs_and_bad_parameters_are_refused_with_a_reason() {
    let fmu = Fmu::open(common::load_sharing_fmu()).unwrap();
    let mut i = initialized(&fmu);
    let a = i.value_reference("joint.angle[1]").unwrap();
    assert_eq!(i.raw_set_real(&[a], &[f64::NAN]), fmi2Error);
    assert!(messages(&i).iter().any(|m| m.contains("must be finite")));

    let mut i = fmu.instantiate("y", false, false).unwrap();
    i.enter_initialization_mode().unwrap();
    i.set_real_by_name("muscle.max_force[5]", 0.0).unwrap();
    assert!(i.exit_initialization_mode().is_err());
    assert!(
        messages(&i)
            .iter()
            .any(|m| m.contains("'muscle.max_force[5]'")),
        "the message names the variable"
    );
    let mut i = fmu.instantiate("z", false, false).unwrap();
    i.enter_initialization_mode().unwrap();
    let solver = i.value_reference("sharing.solver").unwrap();
    assert_eq!(i.raw_set_integer(&[solver], &[3]), fmi2Error);
    // Inputs so large that the muscle forces overflow: the step is discarded, not failed.
    let mut i = initialized(&fmu);
    let angle = i.value_reference("joint.angle[2]").unwrap();
    assert_eq!(i.raw_set_real(&[angle], &[1e200]), fmi2OK);
    assert_eq!(i.raw_do_step(0.0, H, fmi2True), fmi2Discard);
    assert!(!messages(&i).is_empty());
}

#[test]
#[ignore = "needs fmpy in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmpy_validate_reports_no_problems() {
    common::assert_fmpy_validates(&common::load_sharing_fmu());
}

const SIMULATE: &str = r#"
import sys, json
from fmpy import simulate_fmu
path, start_values = sys.argv[1], json.loads(sys.argv[2])
r = simulate_fmu(path, fmi_type='CoSimulation', stop_time=0.1, step_size=1e-3, output_interval=1e-3,
                 start_values=start_values, output=['muscle.power'])
print(json.dumps([repr(float(x)) for x in r['muscle.power']]))
"#;

#[test]
#[ignore = "needs fmpy in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmpy_cosimulation_gives_the_rust_masters_muscle_power() {
    let constant: Vec<(&str, f64)> = INPUT_NAMES
        .iter()
        .copied()
        .zip([0.3, 0.5, -0.1, 1.0, -2.0, 0.5, 20.0, -15.0, -40.0])
        .collect();
    let json = common::start_values_json(&constant);
    let text = common::run_python_script(
        "fmpy simulate_fmu",
        SIMULATE,
        &[&common::load_sharing_fmu(), &json],
    );
    let py: Vec<f64> = text
        .trim()
        .trim_matches(['[', ']'])
        .split(',')
        .map(|s| s.trim().trim_matches('"').parse().unwrap())
        .collect();
    let fmu = Fmu::open(common::load_sharing_fmu()).unwrap();
    let r = simulate(
        &fmu,
        &SimulationOptions {
            start_time: 0.0,
            stop_time: 0.1,
            step_size: 1e-3,
            parameters: constant
                .iter()
                .map(|(n, v)| (n.to_string(), Value::Real(*v)))
                .collect(),
            outputs: vec!["muscle.power".into()],
            logging_on: false,
        },
    )
    .unwrap();
    let rs = r.column("muscle.power").unwrap();
    assert_eq!(py.len(), rs.len(), "{text}");
    let worst = py
        .iter()
        .zip(rs)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "muscle power at 0.1 s: fmpy {:e} W, Rust master {:e} W; max difference {worst:e}",
        py.last().unwrap(),
        rs.last().unwrap()
    );
    assert!(worst <= 1e-9, "max difference {worst:e}");
    assert!(rs.iter().any(|p| p.abs() > 1e-3), "a non-trivial power");
}
