//! KafoOrthosis.fmu through the Rust FMI master: equality with the in-process model,
//! step-size independence, independent instances, and the FMI details tests/hostile.rs
//! does not cover (its bad-argument and illegal-call cases are not repeated here).

mod common;

use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;
use kafo_fmu::fmu::slave::{FmuModel, ModelSlave, Slave, StepOutcome};
use kafo_fmu::fmu::variables::SetContext;
use kafo_master::{simulate, Fmu, SimulationOptions, Value};

const CYCLE: f64 = 0.987;

fn fmu() -> Fmu {
    Fmu::open(common::kafo_fmu()).expect("open KafoOrthosis.fmu")
}

fn outputs() -> Vec<String> {
    KafoOrthosis::table()
        .variables
        .iter()
        .filter(|v| v.causality == kafo_fmu::fmu::variables::Causality::Output)
        .map(|v| v.name.clone())
        .collect()
}

fn options(step: f64, parameters: &[(&str, f64)]) -> SimulationOptions {
    SimulationOptions {
        start_time: 0.0,
        stop_time: CYCLE,
        step_size: step,
        parameters: parameters
            .iter()
            .map(|(n, v)| (n.to_string(), Value::Real(*v)))
            .collect(),
        outputs: outputs(),
        logging_on: false,
    }
}

/// The same run in-process, through the Slave trait the FMI layer calls.
fn in_process(step: f64, parameters: &[(&str, f64)]) -> Vec<Vec<f64>> {
    let table = KafoOrthosis::table();
    let mut s = ModelSlave::<KafoOrthosis>::new(None).unwrap();
    s.setup_experiment(0.0, Some(CYCLE));
    for (n, v) in parameters {
        let vr = table.by_name(n).unwrap().0;
        s.set_reals(&[vr], &[*v], SetContext::InitializationMode)
            .unwrap();
    }
    s.exit_initialization().unwrap();
    let vrs: Vec<u32> = outputs()
        .iter()
        .map(|n| table.by_name(n).unwrap().0)
        .collect();
    let sample = |s: &ModelSlave<KafoOrthosis>| {
        vrs.iter()
            .map(|&vr| s.get_real(vr).unwrap())
            .collect::<Vec<f64>>()
    };
    let n = (CYCLE / step).round() as usize;
    let mut rows = vec![sample(&s)];
    for k in 0..n {
        let outcome = s.do_step(k as f64 * step, step);
        assert!(
            matches!(outcome, StepOutcome::Ok | StepOutcome::Warning(_)),
            "{outcome:?}"
        );
        rows.push(sample(&s));
    }
    rows
}

#[test]
fn master_run_equals_the_in_process_model_to_the_last_bit() {
    let params = [
        ("controller.kp", 40.0),
        ("controller.ki", 45.0),
        ("cost.beta", 0.1),
    ];
    let r = simulate(&fmu(), &options(1e-3, &params)).unwrap();
    let rows = in_process(1e-3, &params);
    assert_eq!(r.time.len(), rows.len());
    for (k, row) in rows.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            assert_eq!(
                r.columns[c][k].to_bits(),
                v.to_bits(),
                "{} at row {k}",
                r.names[c]
            );
        }
    }
    // One full cycle: the phase wrapped back to 0 and MISE is the cycle's MISE.
    let phase = r.column("gait.phase").unwrap();
    assert!(phase.last().unwrap().abs() < 1e-9 || (1.0 - phase.last().unwrap()).abs() < 1e-9);
    let mise = *r.column("metrics.mise").unwrap().last().unwrap();
    assert!(mise > 0.0 && mise < 0.01, "MISE {mise}");
}

#[test]
fn knee_angle_does_not_depend_on_the_communication_step() {
    let f = fmu();
    let fine = simulate(&f, &options(1e-3, &[])).unwrap();
    let coarse = simulate(&f, &options(2.1e-2, &[("gait.duration", CYCLE)])).ok();
    // 0.987 is not a multiple of 0.02: compare on the common grid of 0.021 s (47 steps).
    let coarse = coarse.expect("0.987 = 47 × 0.021");
    let fine_angle = fine.column("knee.angle").unwrap();
    let coarse_angle = coarse.column("knee.angle").unwrap();
    let mut worst: f64 = 0.0;
    for (k, &t) in coarse.time.iter().enumerate() {
        let j = (t / 1e-3).round() as usize;
        assert!((fine.time[j] - t).abs() < 1e-12);
        worst = worst.max((fine_angle[j] - coarse_angle[k]).abs());
    }
    assert!(
        worst < 1e-6,
        "knee angle differs by {worst} rad between h = 1 ms and 21 ms"
    );
    // And 20 ms exactly, over 0.98 s.
    let mut o = options(2e-2, &[]);
    o.stop_time = 0.98;
    let h20 = simulate(&f, &o).unwrap();
    let mut o = options(1e-3, &[]);
    o.stop_time = 0.98;
    let h1 = simulate(&f, &o).unwrap();
    let (a, b) = (
        h1.column("knee.angle").unwrap(),
        h20.column("knee.angle").unwrap(),
    );
    for k in 0..b.len() {
        assert!(
            (a[20 * k] - b[k]).abs() < 1e-6,
            "t = {}: {} vs {}",
            h20.time[k],
            a[20 * k],
            b[k]
        );
    }
    let mise =
        |r: &kafo_master::SimulationResult| *r.column("metrics.mise").unwrap().last().unwrap();
    assert!((mise(&h1) - mise(&h20)).abs() < 1e-9);
}

#[test]
fn two_instances_in_one_process_do_not_interfere() {
    let f = fmu();
    let alone_a = simulate(
        &f,
        &options(1e-3, &[("controller.kp", 1.0), ("controller.ki", 6.0)]),
    )
    .unwrap();
    let alone_b = simulate(
        &f,
        &options(1e-3, &[("controller.kp", 40.0), ("controller.ki", 45.0)]),
    )
    .unwrap();
    let mut a = f.instantiate("a", false, false).unwrap();
    let mut b = f.instantiate("b", false, false).unwrap();
    for (inst, kp, ki) in [(&mut a, 1.0, 6.0), (&mut b, 40.0, 45.0)] {
        inst.setup_experiment(None, 0.0, Some(CYCLE)).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.set_real_by_name("controller.kp", kp).unwrap();
        inst.set_real_by_name("controller.ki", ki).unwrap();
        inst.exit_initialization_mode().unwrap();
    }
    let angle = |r: &kafo_master::SimulationResult| r.column("knee.angle").unwrap().to_vec();
    let (want_a, want_b) = (angle(&alone_a), angle(&alone_b));
    for k in 0..987 {
        let t = k as f64 * 1e-3;
        a.do_step(t, 1e-3, true).unwrap();
        b.do_step(t, 1e-3, true).unwrap();
        assert_eq!(
            a.get_real_by_name("knee.angle").unwrap().to_bits(),
            want_a[k + 1].to_bits()
        );
        assert_eq!(
            b.get_real_by_name("knee.angle").unwrap().to_bits(),
            want_b[k + 1].to_bits()
        );
    }
}

// Bad arguments and illegal calls (wrong GUID/type/name, the state table, bad steps, NaN,
// fixed parameters, unsupported functions, unknown log categories) are covered for both
// FMUs by tests/hostile.rs; what remains here is not.

#[test]
fn instantiation_messages_and_resource_uris() {
    let f = fmu();
    let e = f
        .instantiate_raw(
            Some("x"),
            fmi2CoSimulation,
            Some("{%s%s%n-not-ours}"),
            None,
            false,
            false,
        )
        .expect_err("wrong GUID must fail");
    let log: Vec<String> = e.log().iter().map(|r| r.message.clone()).collect();
    // The message arrives verbatim: the FMU logs with a "%s" format.
    assert!(
        log.iter()
            .any(|m| m.contains("'{%s%s%n-not-ours}' matches no model")),
        "{log:?}"
    );
    // A percent-encoded file: URI is decoded and accepted (the model reads no resources).
    let guid = f.model_description().guid.clone();
    assert!(f
        .instantiate_raw(
            Some("x"),
            fmi2CoSimulation,
            Some(&guid),
            Some("file:///tmp/a%20b/"),
            false,
            false
        )
        .is_ok());
}

#[test]
fn a_rejected_batch_sets_nothing() {
    let f = fmu();
    // A bad value leaves the instance as it was: a batch is all or nothing.
    let mut i = f.instantiate("w", false, false).unwrap();
    let (beta, kp) = (
        i.value_reference("cost.beta").unwrap(),
        i.value_reference("controller.kp").unwrap(),
    );
    assert_eq!(i.raw_set_real(&[kp, beta], &[7.0, 2.0]), fmi2Error);
    i.reset().unwrap();
    i.enter_initialization_mode().unwrap();
    assert_eq!(i.get_real_by_name("controller.kp").unwrap(), 15.0);
}

#[test]
fn stepping_past_the_stop_time_is_discarded_and_reported() {
    let f = fmu();
    let mut i = f.instantiate("x", false, false).unwrap();
    i.setup_experiment(None, 0.0, Some(0.01)).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.01, true).unwrap();
    assert_eq!(i.raw_do_step(0.01, 0.01, fmi2True), fmi2Discard);
    assert!(i.get_boolean_status(fmi2Terminated).unwrap());
    // Measured: exactly 0.01 (0 + 0.01 in floating point).
    let t = i.get_real_status(fmi2LastSuccessfulTime).unwrap();
    assert!((t - 0.01).abs() < 1e-15, "last successful time {t}");
    i.terminate().unwrap();
}

#[test]
fn unsupported_capabilities_are_declared_false() {
    // That the undeclared functions return fmi2Error "not supported": tests/hostile.rs.
    let f = fmu();
    let cs = f.model_description().co_simulation().unwrap().clone();
    assert!(cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state);
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(!cs.provides_directional_derivative);
}

#[test]
fn debug_logging_categories() {
    let f = fmu();
    let mut i = f.instantiate("x", false, true).unwrap();
    i.set_debug_logging(true, &["logEvents"]).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    assert!(i.take_log().iter().any(|r| r.category == "logEvents"));
}

#[test]
fn a_discarded_step_is_undone_exactly() {
    // Before each step the instance checkpoints only what a step changes
    // (KafoModel::copy_step_state_into); a step that fails after it ran must leave every
    // output, and every later step, as if it had never been tried.
    let disturb = |slave: &mut ModelSlave<KafoOrthosis>, v: f64| {
        let (vr, _) = KafoOrthosis::table()
            .by_name("motor.voltage_disturbance")
            .unwrap();
        slave
            .set_reals(&[vr], &[v], SetContext::StepComplete)
            .unwrap();
    };
    let start = || {
        let mut s = ModelSlave::<KafoOrthosis>::new(None).unwrap();
        s.setup_experiment(0.0, None);
        s.exit_initialization().unwrap();
        s
    };
    let encoded = |slave: &ModelSlave<KafoOrthosis>| {
        let mut bytes = Vec::new();
        slave.encode_state(&slave.save_state(), &mut bytes).unwrap();
        bytes
    };
    let h = 1e-3;
    let (mut plain, mut tried) = (start(), start());
    let mut checkpoint = None;
    let mut failures = 0;
    for k in 0..400 {
        let t = k as f64 * h;
        if k % 50 == 25 {
            // A disturbance that the knee loop integrates but no joint can take.
            disturb(&mut tried, 1e150);
            let before = encoded(&tried);
            tried.checkpoint(&mut checkpoint).unwrap();
            // The loop and the muscles advance, then the sharing refuses the frame.
            let outcome = tried.do_step(t, h);
            assert!(
                matches!(outcome, StepOutcome::Discard(_)),
                "{outcome:?} at t = {t}"
            );
            assert_ne!(
                encoded(&tried),
                before,
                "the failed step changed nothing to undo"
            );
            tried.rollback(checkpoint.as_ref().unwrap()).unwrap();
            assert_eq!(
                encoded(&tried),
                before,
                "state after the rollback at t = {t}"
            );
            disturb(&mut tried, 0.0);
            failures += 1;
        }
        tried.checkpoint(&mut checkpoint).unwrap();
        assert!(matches!(plain.do_step(t, h), StepOutcome::Ok));
        assert!(matches!(tried.do_step(t, h), StepOutcome::Ok));
        assert_eq!(encoded(&tried), encoded(&plain), "t = {}", t + h);
    }
    assert_eq!(failures, 8);

    // Through the FMI functions: fmi2Discard, and the outputs of before the step.
    let f = fmu();
    let mut i = f.instantiate("x", false, false).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, h, true).unwrap();
    i.set_real_by_name("motor.voltage_disturbance", f64::MAX)
        .unwrap();
    let names: Vec<&str> = KafoOrthosis::table()
        .variables
        .iter()
        .filter(|v| v.causality == kafo_fmu::fmu::variables::Causality::Output)
        .filter(|v| matches!(v.access, kafo_fmu::fmu::variables::Access::Float64 { .. }))
        .map(|v| v.name.as_str())
        .collect();
    let before: Vec<u64> = names
        .iter()
        .map(|n| i.get_real_by_name(n).unwrap().to_bits())
        .collect();
    assert_eq!(i.raw_do_step(h, h, fmi2True), fmi2Discard);
    let after: Vec<u64> = names
        .iter()
        .map(|n| i.get_real_by_name(n).unwrap().to_bits())
        .collect();
    assert_eq!(after, before);
}
