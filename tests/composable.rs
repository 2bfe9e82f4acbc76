//! The three composable FMUs (SPEC §10): each alone against its analytic behaviour, and
//! the composed loop (PatientGait + KneeMotor + KneeController through the Rust system
//! master, Gauss–Seidel and Jacobi) against the monolithic KafoOrthosis with the same
//! gains and the same periodic start.

mod common;

use std::path::Path;

use kafo_fmu::model::gait::GaitTrajectory;
use kafo_fmu::model::kafo::{knee_sample, periodic_start, KafoParameters};
use kafo_fmu::model::mechanics::{joint_torques, BodyParameters};
use kafo_fmu::model::patient::{Patient, PRESETS};
use kafo_master::ssp::{Component, Connection, Connector, ConnectorKind, SystemStructure};
use kafo_master::system::{Algorithm, System, SystemOptions};
use kafo_master::{simulate, Fmu, Instance, SimulationOptions, Value};

const CYCLE: f64 = 0.987;

fn open(model: &str) -> Fmu {
    Fmu::open(common::fmu_dir().join(format!("{model}.fmu"))).expect("open FMU")
}

fn start(fmu: &Fmu, name: &str, reals: &[(&str, f64)]) -> Instance {
    let mut i = fmu.instantiate(name, false, false).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    for (n, v) in reals {
        i.set_real_by_name(n, *v).unwrap();
    }
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

#[test]
fn motor_step_response_is_the_analytic_solution() {
    let fmu = open("KneeMotor");
    let (k, tau, q0, w0, v) = (3.58, 0.01, 0.1, 0.5, 2.0);
    let mut m = start(
        &fmu,
        "motor",
        &[("knee.angle_start", q0), ("knee.velocity_start", w0)],
    );
    m.set_real_by_name("motor.voltage", v).unwrap();
    let exact = |t: f64| {
        let e = (-t / tau).exp();
        (
            q0 + k * v * t + (w0 - k * v) * tau * (1.0 - e),
            k * v + (w0 - k * v) * e,
        )
    };
    // Unequal steps: the closed form does not depend on how the interval is cut.
    let mut t = 0.0;
    for (n, h) in [(10, 1e-4), (20, 1e-3), (3, 0.02), (1, 0.1)] {
        for _ in 0..n {
            m.do_step(t, h, true).unwrap();
            t += h;
            let (q, w) = exact(t);
            let got_q = m.get_real_by_name("knee.angle").unwrap();
            let got_w = m.get_real_by_name("knee.velocity").unwrap();
            let got_a = m.get_real_by_name("knee.acceleration").unwrap();
            assert!(
                (got_q - q).abs() <= 1e-13 * (1.0 + q.abs()),
                "t {t}: θ {got_q} vs {q}"
            );
            assert!(
                (got_w - w).abs() <= 1e-12 * (1.0 + w.abs()),
                "t {t}: ω {got_w} vs {w}"
            );
            let a = (k * v - got_w) / tau;
            assert!(
                (got_a - a).abs() <= 1e-12 * (1.0 + a.abs()),
                "t {t}: α {got_a} vs {a}"
            );
        }
    }
    // The acceleration follows the voltage directly (feed-through), the state does not.
    let q = m.get_real_by_name("knee.angle").unwrap();
    let w = m.get_real_by_name("knee.velocity").unwrap();
    m.set_real_by_name("motor.voltage", -1.0).unwrap();
    assert_eq!(m.get_real_by_name("knee.angle").unwrap(), q);
    let a = m.get_real_by_name("knee.acceleration").unwrap();
    assert!((a - (-k - w) / tau).abs() < 1e-9);
    m.free();
}

#[test]
fn controller_output_is_kp_e_plus_ki_z() {
    let fmu = open("KneeController");
    let (kp, ki, z0) = (15.0, 20.0, 0.01);
    let mut c = start(
        &fmu,
        "pi",
        &[
            ("controller.kp", kp),
            ("controller.ki", ki),
            ("controller.integral_start", z0),
        ],
    );
    let mut z = z0;
    let mut t = 0.0;
    // (z, e, h) at the start of the step last taken.
    let mut last: Option<(f64, f64, f64)> = None;
    for k in 0..200 {
        let r = 0.5 * (0.03 * k as f64).sin();
        let q = 0.1 * (0.05 * k as f64).cos();
        c.set_real_by_name("knee.angle_ref", r).unwrap();
        c.set_real_by_name("knee.angle", q).unwrap();
        // The inputs at the end of a step: z over it is the trapezoid of e.
        if let Some((z_start, e_start, h)) = last {
            z = z_start + 0.5 * (e_start + (r - q)) * h;
        }
        let v = c.get_real_by_name("motor.voltage").unwrap();
        assert!((v - (kp * (r - q) + ki * z)).abs() < 1e-12, "k {k}: {v}");
        let got = c.get_real_by_name("controller.integral").unwrap();
        assert!((got - z).abs() < 1e-15, "k {k}: z {got} vs {z}");
        let h = if k % 3 == 0 { 1e-3 } else { 2.5e-3 };
        c.do_step(t, h, true).unwrap();
        t += h;
        last = Some((z, r - q, h));
        z += (r - q) * h; // until then the inputs are held: z integrates e exactly
        let got = c.get_real_by_name("controller.integral").unwrap();
        assert!((got - z).abs() < 1e-15, "k {k}: z {got} vs {z}");
    }
    c.free();

    // Limit with clamping anti-windup: V = ±V_max and z stops where k_p e + k_i z = V_max.
    let mut c = fmu.instantiate("pi-limited", false, false).unwrap();
    c.setup_experiment(None, 0.0, None).unwrap();
    c.set_boolean_by_name("motor.use_voltage_limit", true)
        .unwrap();
    c.set_real_by_name("motor.voltage_max", 5.0).unwrap();
    c.set_real_by_name("controller.integral_start", 0.0)
        .unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    c.set_real_by_name("knee.angle_ref", 0.2).unwrap();
    c.set_real_by_name("knee.angle", 0.0).unwrap();
    assert!((c.get_real_by_name("motor.voltage").unwrap() - 3.0).abs() < 1e-12);
    c.do_step(0.0, 1.0, true).unwrap(); // z would be 0.2; it stops at (5 − 3)/20 = 0.1
    assert!((c.get_real_by_name("controller.integral").unwrap() - 0.1).abs() < 1e-15);
    assert_eq!(c.get_real_by_name("motor.voltage").unwrap(), 5.0);
    c.do_step(1.0, 1.0, true).unwrap(); // saturated: frozen
    assert!((c.get_real_by_name("controller.integral").unwrap() - 0.1).abs() < 1e-15);
    c.set_real_by_name("knee.angle", 0.4).unwrap(); // e = −0.2: back inside, integrates
    assert!((c.get_real_by_name("motor.voltage").unwrap() - (-3.0 + 2.0)).abs() < 1e-12);
    c.do_step(2.0, 0.1, true).unwrap();
    assert!((c.get_real_by_name("controller.integral").unwrap() - 0.08).abs() < 1e-15);
    c.free();
}

#[test]
fn patient_on_the_reference_knee_gives_the_inverse_dynamics_of_the_reference() {
    let fmu = open("PatientGait");
    let gait = GaitTrajectory::winter();
    let body = BodyParameters::new(57.75);
    let mut p = start(&fmu, "patient", &[]);
    let h = 1e-3;
    let mut worst = 0.0f64;
    for k in 0..=987 {
        let t = k as f64 * h;
        if k > 0 {
            p.do_step(t - h, h, true).unwrap();
        }
        let r = knee_sample(&gait, CYCLE, t);
        p.set_real_by_name("knee.angle", r.q).unwrap();
        p.set_real_by_name("knee.velocity", r.dq).unwrap();
        p.set_real_by_name("knee.acceleration", r.ddq).unwrap();
        let id = joint_torques(&gait, &body, t, CYCLE, None).torques();
        for (j, want) in id.iter().enumerate() {
            let got = p
                .get_real_by_name(&format!("joint.torque[{}]", j + 1))
                .unwrap();
            worst = worst.max((got - want).abs());
        }
        let reference = p.get_real_by_name("knee.angle_ref").unwrap();
        assert!((reference - r.q).abs() < 1e-15);
    }
    assert!(worst < 1e-9, "joint torques differ by {worst} N·m");
    // Within a step the knee is extrapolated (quadratic): tracking error O(h³), MISE ~ 0.
    let mise = p.get_real_by_name("metrics.mise").unwrap();
    assert!(mise < 1e-12, "MISE on the reference {mise}");
    p.free();
}

/// PatientGait driven by KafoOrthosis's own knee (θ, θ̇, θ̈ at every 1 ms point, set after
/// each step as a master does) reproduces KafoOrthosis's MISE and J for the three
/// patients: what is left between the composed system and KafoOrthosis is the knee
/// trajectory of the composed loop (docs/ssp.md, "Right from the first step").
#[test]
fn patient_on_the_monolithic_knee_reproduces_its_mise_and_j() {
    let fmu = open("PatientGait");
    let h = 1e-3;
    for p in &PRESETS {
        let knee = ["knee.angle", "knee.velocity", "knee.acceleration"];
        let r = simulate(
            &open("KafoOrthosis"),
            &SimulationOptions {
                start_time: 0.0,
                stop_time: CYCLE,
                step_size: h,
                parameters: p
                    .fmu_parameters()
                    .into_iter()
                    .map(|(n, v)| (n, Value::Real(v)))
                    .collect(),
                outputs: knee
                    .iter()
                    .chain(&["metrics.mise", "metrics.cost"])
                    .map(|n| n.to_string())
                    .collect(),
                logging_on: false,
            },
        )
        .unwrap();
        let columns: Vec<&[f64]> = knee.iter().map(|n| r.column(n).unwrap()).collect();
        let at = |k: usize| -> Vec<(&str, f64)> {
            knee.iter().zip(&columns).map(|(n, c)| (*n, c[k])).collect()
        };
        let named: Vec<(String, f64)> = p
            .fmu_parameters()
            .into_iter()
            .filter(|(n, _)| !n.starts_with("controller."))
            .collect();
        let mut reals: Vec<(&str, f64)> = named.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        reals.extend(at(0));
        let mut i = start(&fmu, "patient", &reals);
        for k in 0..r.time.len() {
            for (n, v) in at(k) {
                i.set_real_by_name(n, v).unwrap();
            }
            if k + 1 < r.time.len() {
                i.do_step(r.time[k], h, true).unwrap();
            }
        }
        let last = |n: &str| *r.column(n).unwrap().last().unwrap();
        let mut rel = |n: &str| (i.get_real_by_name(n).unwrap() - last(n)) / last(n);
        let (e_mise, e_cost) = (rel("metrics.mise"), rel("metrics.cost"));
        println!("{}: MISE {e_mise:+.2e}, J {e_cost:+.2e}", p.name);
        // The knee path is the Hermite KafoOrthosis's muscles follow; the only difference
        // is the acceleration at the communication points (the mean of the Hermites' one-
        // sided values against the loop's own): measured 3e-5 of J, 3e-10 of MISE.
        assert!(e_mise.abs() <= 1e-8, "{}: MISE {e_mise:+e}", p.name);
        assert!(e_cost.abs() <= 1e-4, "{}: J {e_cost:+e}", p.name);
        i.free();
    }
}

// ------------------------------------------------------------- composed vs monolithic

fn connectors(fmu: &Fmu) -> Vec<Connector> {
    fmu.model_description()
        .variables
        .iter()
        .filter_map(|v| {
            let kind = match v.causality {
                kafo_master::Causality::Input => ConnectorKind::Input,
                kafo_master::Causality::Output => ConnectorKind::Output,
                _ => return None,
            };
            Some(Connector {
                name: v.name.clone(),
                kind,
                unit: v.unit.clone(),
            })
        })
        .collect()
}

fn composed_system() -> System {
    let dir = common::fmu_dir();
    let component = |name: &str, model: &str| Component {
        name: name.into(),
        source: format!("{model}.fmu"),
        connectors: connectors(&open(model)),
        parameter_bindings: vec![],
    };
    let connection = |a: &str, con: &str, b: &str| Connection {
        start_element: a.into(),
        start_connector: con.into(),
        end_element: b.into(),
        end_connector: con.into(),
    };
    let s = SystemStructure {
        name: "KafoSystem".into(),
        description: String::new(),
        components: vec![
            component("Patient", "PatientGait"),
            component("Motor", "KneeMotor"),
            component("Controller", "KneeController"),
        ],
        connections: vec![
            connection("Patient", "knee.angle_ref", "Controller"),
            connection("Motor", "knee.angle", "Controller"),
            connection("Controller", "motor.voltage", "Motor"),
            connection("Motor", "knee.angle", "Patient"),
            connection("Motor", "knee.velocity", "Patient"),
            connection("Motor", "knee.acceleration", "Patient"),
        ],
        units: vec![],
        experiment: None,
        fixed_step: None,
        parameter_bindings: vec![],
    };
    System::open(&s, Path::new(&dir)).expect("open the system")
}

fn composed_parameters(p: &Patient) -> Vec<(String, Value)> {
    let params = KafoParameters {
        kp: p.kp,
        ki: p.ki,
        ..KafoParameters::default()
    };
    let s = periodic_start(&params, 0.0).unwrap();
    // The patient's parameters on the element that has them (controller.* on the
    // controller, cost.* and patient.* on the patient), and the periodic start.
    let element = |name: &str| {
        if name.starts_with("controller.") {
            "Controller"
        } else {
            "Patient"
        }
    };
    p.fmu_parameters()
        .into_iter()
        .map(|(n, x)| (format!("{}.{n}", element(&n)), x))
        .chain([
            (
                "Controller.controller.integral_start".to_string(),
                s.integral,
            ),
            ("Motor.knee.angle_start".to_string(), s.angle),
            ("Motor.knee.velocity_start".to_string(), s.velocity),
        ])
        .map(|(n, x)| (n, Value::Real(x)))
        .collect()
}

struct Monolithic {
    time: Vec<f64>,
    knee: Vec<f64>,
    mise: f64,
    cost: f64,
}

fn monolithic(p: &Patient, h: f64, stop: f64) -> Monolithic {
    let parameters = p
        .fmu_parameters()
        .into_iter()
        .map(|(n, v)| (n, Value::Real(v)))
        .collect();
    let r = simulate(
        &open("KafoOrthosis"),
        &SimulationOptions {
            start_time: 0.0,
            stop_time: stop,
            step_size: h,
            parameters,
            outputs: vec![
                "knee.angle".into(),
                "metrics.mise".into(),
                "metrics.cost".into(),
            ],
            logging_on: false,
        },
    )
    .unwrap();
    Monolithic {
        time: r.time.clone(),
        knee: r.column("knee.angle").unwrap().to_vec(),
        mise: *r.column("metrics.mise").unwrap().last().unwrap(),
        cost: *r.column("metrics.cost").unwrap().last().unwrap(),
    }
}

/// (max |Δθ| [rad], MISE relative error, J relative error) of one composed run.
fn coupling_error(
    system: &System,
    p: &Patient,
    h: f64,
    algorithm: Algorithm,
    m: &Monolithic,
) -> (f64, f64, f64) {
    let r = system
        .run(&SystemOptions {
            start_time: 0.0,
            stop_time: *m.time.last().unwrap(),
            step_size: h,
            algorithm,
            parameters: composed_parameters(p),
        })
        .unwrap();
    assert_eq!(r.time.len(), m.time.len());
    let knee = r.column("Motor.knee.angle").unwrap();
    let mut dmax = 0.0f64;
    for (k, q) in knee.iter().enumerate() {
        assert!((r.time[k] - m.time[k]).abs() < 1e-9);
        dmax = dmax.max((q - m.knee[k]).abs());
    }
    let mise = *r.column("Patient.metrics.mise").unwrap().last().unwrap();
    let cost = *r.column("Patient.metrics.cost").unwrap().last().unwrap();

    (
        dmax,
        (mise - m.mise).abs() / m.mise,
        (cost - m.cost).abs() / m.cost,
    )
}

#[test]
fn composed_loop_converges_to_the_monolithic_model() {
    let system = composed_system();
    let fair = &PRESETS[1];
    println!("fair patient, 0.98 s: coupling error of the composed system vs KafoOrthosis");
    println!(
        "{:<13} {:>8} {:>14} {:>12} {:>12} {:>7}",
        "algorithm", "h [s]", "max|Δθ| [rad]", "MISE rel.", "J rel.", "order"
    );
    let steps = [1e-2, 1e-3, 1e-4];
    let mono: Vec<Monolithic> = steps.iter().map(|&h| monolithic(fair, h, 0.98)).collect();
    for algorithm in [Algorithm::GaussSeidel, Algorithm::Jacobi] {
        let mut prev: Option<f64> = None;
        for (h, m) in steps.iter().zip(&mono) {
            let (d, e_mise, e_cost) = coupling_error(&system, fair, *h, algorithm, m);
            let order = prev.map(|p| (p / d).log10());
            // First order in h: the held voltage (and, for Jacobi, the held knee).
            assert!(
                order.is_none_or(|o| (0.9..1.1).contains(&o)),
                "{algorithm:?} order {order:?}"
            );
            let order = order.map_or(String::new(), |o| format!("{o:.2}"));
            println!(
                "{:<13} {:>8.0e} {:>14.3e} {:>12.3e} {:>12.3e} {:>7}",
                format!("{algorithm:?}"),
                h,
                d,
                e_mise,
                e_cost,
                order
            );
            prev = Some(d);
        }
    }
}

#[test]
fn composed_loop_at_1ms_matches_the_monolithic_model_for_the_three_patients() {
    let system = composed_system();
    for p in &PRESETS {
        let m = monolithic(p, 1e-3, CYCLE);
        for algorithm in [Algorithm::GaussSeidel, Algorithm::Jacobi] {
            let (d, e_mise, e_cost) = coupling_error(&system, p, 1e-3, algorithm, &m);
            println!("{} {algorithm:?}: max|Δθ| {d:.3e} rad, MISE rel. {e_mise:.3e}, J rel. {e_cost:.3e}", p.name);
            assert!(d <= 0.01, "{} {algorithm:?}: max |Δθ| = {d} rad", p.name);
            assert!(
                e_mise <= 0.05,
                "{} {algorithm:?}: MISE relative error {e_mise}",
                p.name
            );
        }
    }
}

/// Each composable FMU: a serialized state restored into the same instance reproduces
/// the continuation bit for bit (inputs driven the same way after the restore).
#[test]
fn composable_fmus_restore_their_state_bit_for_bit() {
    for (model, inputs) in [
        ("KneeController", vec!["knee.angle_ref", "knee.angle"]),
        ("KneeMotor", vec!["motor.voltage"]),
        (
            "PatientGait",
            vec!["knee.angle", "knee.velocity", "knee.acceleration"],
        ),
    ] {
        let fmu = open(model);
        let outputs: Vec<String> = fmu
            .model_description()
            .variables
            .iter()
            .filter(|v| v.causality == kafo_master::Causality::Output)
            .map(|v| v.name.clone())
            .collect();
        let mut i = start(&fmu, model, &[]);
        let h = 1e-3;
        let drive = |i: &mut Instance, k: usize| {
            let t = k as f64 * h;
            for (j, n) in inputs.iter().enumerate() {
                let v = 0.6 + 0.3 * (7.0 * t + j as f64).sin();
                i.set_real_by_name(n, v).unwrap();
            }
            i.do_step(t, h, false).unwrap();
            outputs
                .iter()
                .map(|n| i.get_real_by_name(n).unwrap().to_bits())
                .collect::<Vec<u64>>()
        };
        for k in 0..100 {
            drive(&mut i, k);
        }
        let state = i.get_fmu_state().unwrap();
        let bytes = i.serialize_fmu_state(&state).unwrap();
        let first: Vec<Vec<u64>> = (100..200).map(|k| drive(&mut i, k)).collect();
        let restored = i.deserialize_fmu_state(&bytes).unwrap();
        i.set_fmu_state(&restored).unwrap();
        let again: Vec<Vec<u64>> = (100..200).map(|k| drive(&mut i, k)).collect();
        assert_eq!(first, again, "{model}");
        i.free_fmu_state(state).unwrap();
        i.free_fmu_state(restored).unwrap();
        i.free();
    }
}
