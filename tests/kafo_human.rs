//! The human model inside KafoOrthosis (SPEC §7–§8), through the Rust master: β only
//! weights J, the gains move muscle power the way the physics says, results do not depend
//! on the communication step, and infeasible demand is a warning, not a failure.

mod common;

use kafo_fmu::fmi2::types::*;
use kafo_master::{simulate, Fmu, SimulationOptions, SimulationResult, Value};

const CYCLE: f64 = 0.987;

fn run(step: f64, stop: f64, parameters: &[(&str, f64)]) -> SimulationResult {
    let fmu = Fmu::open(common::kafo_fmu()).unwrap();
    simulate(
        &fmu,
        &SimulationOptions {
            start_time: 0.0,
            stop_time: stop,
            step_size: step,
            parameters: parameters
                .iter()
                .map(|(n, v)| (n.to_string(), Value::Real(*v)))
                .collect(),
            outputs: vec![],
            logging_on: false,
        },
    )
    .unwrap()
}

fn last(r: &SimulationResult, name: &str) -> f64 {
    *r.column(name).unwrap().last().unwrap()
}

#[test]
fn beta_only_weights_the_cost_never_the_trajectory() {
    let a = run(1e-3, CYCLE, &[("cost.beta", 0.1)]);
    let b = run(1e-3, CYCLE, &[("cost.beta", 0.9)]);
    for name in [
        "knee.angle",
        "muscle.power",
        "orthosis.torque[2]",
        "muscle.force[5]",
        "joint.torque[2]",
    ] {
        let (x, y) = (a.column(name).unwrap(), b.column(name).unwrap());
        assert!(
            x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()),
            "{name} depends on beta"
        );
    }
    // The two terms are the same integrals, weighted by β and 1 − β.
    let muscle = |r: &SimulationResult, beta: f64| last(r, "metrics.cost_muscle") / beta;
    let tracking =
        |r: &SimulationResult, beta: f64| last(r, "metrics.cost_tracking") / (1.0 - beta);
    assert!((muscle(&a, 0.1) - muscle(&b, 0.9)).abs() < 1e-12 * muscle(&a, 0.1));
    assert!((tracking(&a, 0.1) - tracking(&b, 0.9)).abs() < 1e-12 * tracking(&a, 0.1));
    assert!(
        (last(&a, "metrics.cost")
            - last(&a, "metrics.cost_muscle")
            - last(&a, "metrics.cost_tracking"))
        .abs()
            < 1e-15
    );
}

#[test]
fn better_tracking_brings_muscle_power_to_that_of_normal_gait() {
    // β = 1: the cost is ∫(P_m/P_ref)² dt with P_ref the RMS muscle power of the patient
    // following the reference exactly, so the reference itself scores t_f. Starting on the
    // loop's periodic orbit (no start transient), the muscle cost falls towards t_f as the
    // gains grow: a lagging knee puts the stance leg in a posture that costs the muscles
    // more, and exact tracking gives back the muscle power of normal gait.
    let costs: Vec<f64> = [(1.0, 6.0), (15.0, 20.0), (40.0, 45.0), (200.0, 200.0)]
        .iter()
        .map(|&(kp, ki)| {
            let fmu = Fmu::open(common::kafo_fmu()).unwrap();
            let r = simulate(
                &fmu,
                &SimulationOptions {
                    start_time: 0.0,
                    stop_time: CYCLE,
                    step_size: 1e-3,
                    parameters: vec![
                        ("controller.kp".into(), Value::Real(kp)),
                        ("controller.ki".into(), Value::Real(ki)),
                        ("cost.beta".into(), Value::Real(1.0)),
                        ("controller.periodic_start".into(), Value::Boolean(true)),
                    ],
                    outputs: vec!["metrics.cost_muscle".into()],
                    logging_on: false,
                },
            )
            .unwrap();
            last(&r, "metrics.cost_muscle")
        })
        .collect();
    assert!(
        costs.windows(2).all(|w| w[0] > w[1]),
        "muscle cost not falling with the gains: {costs:?}"
    );
    assert!(costs.iter().all(|&c| c > 0.97 * CYCLE), "{costs:?}");
    let tight = costs.last().unwrap();
    assert!(
        (tight - CYCLE).abs() < 0.03 * CYCLE,
        "tight tracking should give about t_f, got {tight}"
    );
}

#[test]
fn human_outputs_do_not_depend_on_the_communication_step() {
    let fine = run(1e-3, 0.98, &[]);
    let coarse = run(2e-2, 0.98, &[]);
    for name in [
        "muscle.power",
        "orthosis.torque[2]",
        "muscle.activation[5]",
        "joint.torque[1]",
    ] {
        let (f, c) = (fine.column(name).unwrap(), coarse.column(name).unwrap());
        let scale = f.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for k in 0..c.len() {
            assert!(
                (f[20 * k] - c[k]).abs() <= 1e-6 * scale,
                "{name} at t = {}: {} vs {}",
                coarse.time[k],
                f[20 * k],
                c[k]
            );
        }
    }
    let rel = |n: &str| (last(&fine, n) - last(&coarse, n)).abs() / last(&fine, n).abs();
    assert!(rel("metrics.cost") < 1e-9, "cost {}", rel("metrics.cost"));
}

#[test]
fn joint_torque_balance_holds_in_every_feasible_frame() {
    let r = run(1e-3, CYCLE, &[]);
    let d = kafo_fmu::model::human::moment_arm_rows(
        &kafo_fmu::model::muscle::params::MuscleSet::gait2d(),
    );
    for k in 0..r.time.len() {
        if r.column("sharing.residual").unwrap()[k] > 1e-6 {
            continue;
        }
        for (joint, row) in d.iter().enumerate() {
            let c = |n: String| r.column(&n).unwrap()[k];
            let muscles: f64 = (0..8)
                .map(|j| row[j] * c(format!("muscle.force[{}]", j + 1)))
                .sum();
            let active = c(format!("joint.torque[{}]", joint + 1))
                - c(format!("passive.torque[{}]", joint + 1));
            let supplied = muscles + c(format!("orthosis.torque[{}]", joint + 1));
            assert!(
                (supplied - active).abs() < 1e-6,
                "t = {}, joint {joint}: {supplied} vs {active}",
                r.time[k]
            );
        }
    }
}

/// One cycle of a patient whose demand is often infeasible (weak orthosis, fully
/// denervated muscles); returns (episodes by the residual output, fmi2Warning returns,
/// logStatusWarning messages about the demand).
fn infeasible_cycle(warning_status: bool) -> (usize, usize, usize) {
    let fmu = Fmu::open(common::kafo_fmu()).unwrap();
    let mut i = fmu.instantiate("x", false, false).unwrap();
    i.setup_experiment(None, 0.0, Some(CYCLE)).unwrap();
    i.enter_initialization_mode().unwrap();
    for j in 1..=8 {
        i.set_real_by_name(&format!("patient.weakness[{j}]"), 0.0)
            .unwrap();
    }
    for k in 1..=3 {
        i.set_real_by_name(&format!("orthosis.max_torque[{k}]"), 5.0)
            .unwrap();
    }
    i.set_boolean_by_name("fmi.warning_status", warning_status)
        .unwrap();
    i.exit_initialization_mode().unwrap();
    i.take_log();
    let residual = i.value_reference("sharing.residual").unwrap();
    let (mut warnings, mut episodes, mut inside) = (0, 0, false);
    for k in 0..987 {
        let status = i.raw_do_step(k as f64 * 1e-3, 1e-3, fmi2True);
        let expected = if warning_status { fmi2Warning } else { fmi2OK };
        assert!(
            status == fmi2OK || status == expected,
            "step {k}: {}",
            status_name(status)
        );
        let mut v = [0.0];
        assert_eq!(i.raw_get_real(&[residual], &mut v), fmi2OK);
        let now = v[0] > 1e-6;
        if now && !inside {
            episodes += 1;
        }
        inside = now;
        warnings += usize::from(status == fmi2Warning);
    }
    let logged = i
        .take_log()
        .iter()
        .filter(|r| {
            r.status == fmi2Warning
                && r.category == "logStatusWarning"
                && r.message.contains("exceeds muscles and orthosis")
        })
        .count();
    (episodes, warnings, logged)
}

#[test]
fn infeasible_demand_returns_ok_and_logs_once_per_episode() {
    // SPEC §9: a condition the outputs report; masters such as OMSimulator abort on
    // fmi2Warning from fmi2DoStep.
    let (episodes, warnings, logged) = infeasible_cycle(false);
    assert!(episodes > 0);
    assert_eq!(warnings, 0, "no fmi2Warning by default");
    assert_eq!(
        logged, episodes,
        "one logged warning per infeasible episode"
    );
}

#[test]
fn fmi_warning_status_restores_one_warning_per_episode() {
    let (episodes, warnings, logged) = infeasible_cycle(true);
    assert!(episodes > 0);
    assert_eq!(warnings, episodes, "one fmi2Warning per infeasible episode");
    assert_eq!(logged, episodes);
}
