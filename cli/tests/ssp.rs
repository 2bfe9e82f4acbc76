//! fmu-out/KafoSystem.ssp and the per-patient packages (SPEC §10): every SSD and SSV
//! validates against fmpy's SSP 1.0 schemas and reads back as written; each system
//! description binds exactly one patient; fmpy's simulate_ssp, libcosim and the Rust
//! system master run the same patient from each (gains and weakness read back from the
//! components) and reproduce the monolithic KafoOrthosis preset; fmpy's simulate_ssp and
//! the Rust master in fmpy mode agree on every recorded connector.

#[path = "../../tests/common/mod.rs"]
mod common;
mod shared;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use kafo::ssp::{
    component_parameter_sets, parameter_set, patients, ssd_file, ssv_file, system_name,
    system_structure, system_structure_of, write_kafo_system, DEFAULT_PATIENT,
};
use kafo_fmu::model::kafo::{periodic_start, KafoParameters};
use kafo_fmu::model::knee_loop::LoopState;
use kafo_fmu::model::patient::{Patient, PRESETS};
use kafo_master::ssp::{read_ssd, read_ssv, write_ssd, write_ssv, ParameterValue};
use kafo_master::system::{Algorithm, SspPackage, SystemOptions, DEFAULT_SSD};
use kafo_master::{simulate, Fmu, SimulationOptions, Value};

const CYCLE: f64 = 0.987;
const STEP: f64 = 1e-3;

/// The packages, written once per test binary around its FMUs: KafoSystem.ssp first.
fn packages() -> Vec<PathBuf> {
    static SSP: std::sync::OnceLock<Vec<PathBuf>> = std::sync::OnceLock::new();
    SSP.get_or_init(|| write_kafo_system(&common::fmu_dir()).expect("write KafoSystem.ssp"))
        .clone()
}

fn package() -> PathBuf {
    packages()[0].clone()
}

/// The package whose SystemStructure.ssd is this patient's (for masters that read only
/// SystemStructure.ssd).
fn package_of(p: &Patient) -> PathBuf {
    let want = format!("{}.ssp", system_name(p));
    packages()
        .into_iter()
        .find(|f| f.file_name().unwrap().to_str() == Some(want.as_str()))
        .unwrap_or_else(|| panic!("{want} not written"))
}

/// `python cli/tests/python/<name>`.
fn python_script(name: &str) -> Command {
    let mut cmd = Command::new(common::python());
    cmd.arg(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/python")
            .join(name),
    );
    cmd
}

/// The periodic start KafoOrthosis starts from with the patient's gains.
fn periodic_start_of(p: &Patient) -> LoopState {
    periodic_start(
        &KafoParameters {
            kp: p.kp,
            ki: p.ki,
            ..KafoParameters::default()
        },
        0.0,
    )
    .unwrap()
}

#[test]
#[ignore = "needs fmpy and lxml in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn every_ssd_and_ssv_validates_against_the_ssp_schemas() {
    let ssp = packages();
    assert_eq!(ssp.len(), PRESETS.len(), "{ssp:?}");
    for (k, file) in ssp.iter().enumerate() {
        let text = shared::stdout_ok(
            &format!("fmpy_ssp.py {}", file.display()),
            python_script("fmpy_ssp.py").arg(file),
        );
        // KafoSystem.ssp: every patient; KafoSystem-<patient>.ssp: that patient alone.
        let inside: Vec<&Patient> = if k == 0 {
            patients()
        } else {
            patients()
                .into_iter()
                .filter(|p| file.ends_with(format!("{}.ssp", system_name(p))))
                .collect()
        };
        assert_eq!(inside.len(), if k == 0 { PRESETS.len() } else { 1 });
        let mut expected = vec![DEFAULT_SSD.to_string()];
        if k == 0 {
            expected.extend(patients().iter().skip(1).map(|p| ssd_file(p)));
        }
        for p in &inside {
            for c in ["Patient", "Motor", "Controller"] {
                expected.push(ssv_file(p, c));
            }
        }
        let validated: Vec<&str> = text
            .lines()
            .filter_map(|l| l.strip_prefix("valid "))
            .collect();
        let mut want: Vec<&str> = expected.iter().map(String::as_str).collect();
        want.sort();
        let mut got = validated.clone();
        got.sort();
        assert_eq!(got, want, "{}", file.display());
    }
}

#[test]
fn each_system_description_binds_one_patient_and_reads_back_as_written() {
    let mut names = Vec::new();
    for p in patients() {
        let s = system_structure_of(p);
        assert_eq!(read_ssd(&write_ssd(&s)).unwrap(), s);
        names.push(s.name.clone());
        // Exactly one parameter set: each component binds that patient's own .ssv.
        assert!(s.parameter_bindings.is_empty());
        for c in &s.components {
            assert_eq!(c.parameter_bindings, vec![ssv_file(p, &c.name)]);
        }
        let sets = component_parameter_sets(p).unwrap();
        for (_, set) in &sets {
            assert_eq!(set.name, p.name);
            assert_eq!(read_ssv(&write_ssv(set)).unwrap(), *set);
        }
        // Split by component, the sets are the patient's whole parameter set.
        let mut split: Vec<(String, ParameterValue)> = sets
            .iter()
            .flat_map(|(c, set)| {
                set.parameters
                    .iter()
                    .map(move |(n, v)| (format!("{c}.{n}"), v.clone()))
            })
            .collect();
        let mut whole = parameter_set(p).unwrap().parameters;
        split.sort_by(|a, b| a.0.cmp(&b.0));
        whole.sort_by(|a, b| a.0.cmp(&b.0));
        assert_eq!(split, whole);
    }
    // SSP 1.0.1: the root system descriptions have different names.
    let mut unique = names.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), names.len(), "{names:?}");
    assert_eq!(system_structure(), system_structure_of(patients()[0]));
    assert_eq!(patients()[0].name, DEFAULT_PATIENT);

    let s = system_structure();
    let ssd = write_ssd(&s);
    assert!(ssd.contains(r#"<oms:FixedStepMaster description="oms-ma" stepSize="0.001" absoluteTolerance="0.0001" relativeTolerance="0.0001"/>"#), "{ssd}");
    assert!(ssd.contains(r#"xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd""#));
    // Connector units equal on both sides of every connection.
    let unit = |el: &str, con: &str| {
        s.components
            .iter()
            .find(|c| c.name == el)
            .and_then(|c| c.connectors.iter().find(|k| k.name == con))
            .map(|k| k.unit.clone())
            .expect("connector declared")
    };
    for c in &s.connections {
        assert_eq!(c.start_connector, c.end_connector);
        assert_eq!(
            unit(&c.start_element, &c.start_connector),
            unit(&c.end_element, &c.end_connector)
        );
    }
    for p in &PRESETS {
        let set = parameter_set(p).unwrap();
        // The periodic start is the one KafoOrthosis starts from with these gains.
        let start = periodic_start_of(p);
        let value = |n: &str| match set.parameters.iter().find(|(m, _)| m == n) {
            Some((_, ParameterValue::Real { value, .. })) => *value,
            _ => panic!("{n} missing"),
        };
        assert_eq!(value("Motor.knee.angle_start"), start.angle);
        assert_eq!(
            value("Controller.controller.integral_start"),
            start.integral
        );
        assert_eq!(value("Controller.controller.kp"), p.kp);
        assert_eq!(value("Patient.cost.beta"), p.beta);
    }
}

#[test]
fn the_rust_master_selects_a_variant_by_patient_file_or_name() {
    let ssp = package();
    let variants = SspPackage::variants(&ssp).unwrap();
    assert_eq!(variants[0].file, DEFAULT_SSD);
    assert_eq!(variants.len(), PRESETS.len());
    for p in patients() {
        let v = variants.iter().find(|v| v.file == ssd_file(p)).unwrap();
        assert_eq!(v.name, system_name(p));
        assert_eq!(v.parameter_sets, vec![p.name.to_string()]);
        let want = SspPackage::open_variant(&ssp, Some(p.name)).unwrap();
        assert_eq!(want.variant, ssd_file(p));
        assert_eq!(want.structure, system_structure_of(p));
        let stem = ssd_file(p).trim_end_matches(".ssd").to_string();
        for key in [ssd_file(p), stem, system_name(p)] {
            let other = SspPackage::open_variant(&ssp, Some(&key)).unwrap();
            assert_eq!(other.variant, want.variant, "{key}");
        }
        assert_eq!(
            want.bound_parameters(),
            want.parameters(p.name).unwrap(),
            "{}",
            p.name
        );
        // The patient's package: its SystemStructure.ssd is that patient's.
        let own = SspPackage::open(&package_of_or_default(p)).unwrap();
        assert_eq!(own.structure, system_structure_of(p));
    }
    let default = SspPackage::open(&ssp).unwrap();
    assert_eq!(default.variant, DEFAULT_SSD);
    assert_eq!(default.structure.name, "KafoSystem");
    let e = SspPackage::open_variant(&ssp, Some("medium"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("no system description matches variant 'medium'"),
        "{e}"
    );
    assert!(
        e.contains("KafoSystem-low.ssd (name KafoSystem-low, parameter sets low)"),
        "{e}"
    );
    // The removed option says what replaces it.
    let out = Command::new(env!("CARGO_BIN_EXE_kafo"))
        .args([
            "simulate",
            "--ssp",
            ssp.to_str().unwrap(),
            "--parameter-set",
            "low",
        ])
        .args(["--out", "/dev/null"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--parameter-set was removed") && err.contains("--variant low"),
        "{err}"
    );
}

/// KafoSystem.ssp for the default patient, else KafoSystem-<patient>.ssp.
fn package_of_or_default(p: &Patient) -> PathBuf {
    if p.name == DEFAULT_PATIENT {
        package()
    } else {
        package_of(p)
    }
}

/// `key value` lines of cosim_ssp.py.
fn python_master(args: &[&str]) -> HashMap<String, String> {
    let text = shared::stdout_ok(
        &format!("cosim_ssp.py {args:?}"),
        python_script("cosim_ssp.py").args(args),
    );
    text.lines()
        .filter_map(|l| l.split_once(' '))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// What every master must have given the components: the preset's FMU parameters
/// (`Patient::fmu_parameters`, what the monolithic preset sets) on their component, and the
/// motor's periodic start.
fn expected_patient(p: &Patient) -> Vec<(String, f64)> {
    let on_component = |(name, value): (String, f64)| {
        let component = if name.starts_with("controller.") {
            "Controller"
        } else {
            "Patient"
        };
        (format!("{component}.{name}"), value)
    };
    let mut v: Vec<(String, f64)> = p.fmu_parameters().into_iter().map(on_component).collect();
    v.push((
        "Motor.knee.angle_start".to_string(),
        periodic_start_of(p).angle,
    ));
    v
}

/// Two masters' (label, final MISE, final J) agree to 1e-12 relative to `want`'s.
fn assert_same_metrics(got: (&str, f64, f64), want: (&str, f64, f64)) {
    assert!(
        (got.1 - want.1).abs() <= 1e-12 * want.1,
        "MISE: {got:?} {want:?}"
    );
    assert!(
        (got.2 - want.2).abs() <= 1e-12 * want.2,
        "J: {got:?} {want:?}"
    );
}

/// Final MISE and J of the monolithic KafoOrthosis preset at a 1 ms step.
fn monolithic(p: &Patient) -> (f64, f64) {
    let parameters = p
        .fmu_parameters()
        .into_iter()
        .map(|(n, v)| (n, Value::Real(v)))
        .collect();
    let fmu = Fmu::open(common::fmu_dir().join("KafoOrthosis.fmu")).unwrap();
    let r = simulate(
        &fmu,
        &SimulationOptions {
            start_time: 0.0,
            stop_time: CYCLE,
            step_size: STEP,
            parameters,
            outputs: vec!["metrics.mise".into(), "metrics.cost".into()],
            logging_on: false,
        },
    )
    .unwrap();
    (
        *r.column("metrics.mise").unwrap().last().unwrap(),
        *r.column("metrics.cost").unwrap().last().unwrap(),
    )
}

#[test]
#[ignore = "needs fmpy and libcosimpy in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn every_master_runs_the_same_patient_from_each_ssd_and_reproduces_the_preset() {
    let ssp = package();
    println!("master × patient, 1 ms, one cycle: MISE and J relative to KafoOrthosis");
    for p in patients() {
        let want = expected_patient(p);
        let (mise0, cost0) = monolithic(p);
        let mut rows: Vec<(&str, f64, f64)> = Vec::new();

        // The Rust master: the variant of KafoSystem.ssp.
        let pkg = SspPackage::open_variant(&ssp, Some(p.name)).unwrap();
        let system = pkg.system().unwrap();
        for (label, algorithm) in [
            ("Rust Gauss-Seidel", Algorithm::GaussSeidel),
            ("Rust Jacobi", Algorithm::Jacobi),
            ("Rust fmpy mode", Algorithm::Fmpy),
            ("Rust no exchange", Algorithm::JacobiStartValues),
        ] {
            let o = SystemOptions {
                start_time: 0.0,
                stop_time: CYCLE,
                step_size: STEP,
                algorithm,
                parameters: pkg.bound_parameters(),
            };
            let names: Vec<&str> = want.iter().map(|(n, _)| n.as_str()).collect();
            let got = system.initial_values(&o, &names).unwrap();
            for ((n, w), g) in want.iter().zip(&got) {
                assert_eq!(g, w, "{} {label}: {n}", p.name);
            }
            let r = system.run(&o).unwrap();
            let last = |n: &str| *r.column(n).unwrap().last().unwrap();
            rows.push((
                label,
                last("Patient.metrics.mise"),
                last("Patient.metrics.cost"),
            ));
        }
        // A master that sets no input before the first step starts from the inputs' start
        // values, which the .ssv files put on the periodic orbit: Jacobi exactly. Without
        // those bindings (the FMUs' default inputs) it does not.
        let (jacobi, no_exchange) = (rows[1], rows[3]);
        assert_same_metrics(no_exchange, jacobi);
        let inputs = [
            "Controller.knee.angle_ref",
            "Controller.knee.angle",
            "Motor.motor.voltage",
            "Patient.knee.angle",
            "Patient.knee.velocity",
            "Patient.knee.acceleration",
        ];
        let without: Vec<(String, Value)> = pkg
            .bound_parameters()
            .into_iter()
            .filter(|(n, _)| !inputs.contains(&n.as_str()))
            .collect();
        assert_eq!(without.len() + inputs.len(), pkg.bound_parameters().len());
        let r = system
            .run(&SystemOptions {
                start_time: 0.0,
                stop_time: CYCLE,
                step_size: STEP,
                algorithm: Algorithm::JacobiStartValues,
                parameters: without,
            })
            .unwrap();
        let unbound = (
            *r.column("Patient.metrics.mise").unwrap().last().unwrap(),
            *r.column("Patient.metrics.cost").unwrap().last().unwrap(),
        );
        let (e_mise, e_cost) = (
            (unbound.0 - jacobi.1) / jacobi.1,
            (unbound.1 - jacobi.2) / jacobi.2,
        );
        println!(
            "{:<5} no exchange, default input start values: MISE {e_mise:+.2e}, J {e_cost:+.2e} relative to the bound ones",
            p.name
        );
        // PatientGait's knee on the reference at t0 contradicts the motor's at t1: it takes
        // the knee at t0 back from t1 (docs/ssp.md); the controller and the motor still
        // start from inputs at 0 (measured ≤ 0.56 % and ≤ 0.96 %).
        assert!(e_mise.abs() <= 0.01, "{}: MISE {e_mise:+e}", p.name);
        assert!(e_cost.abs() <= 0.015, "{}: J {e_cost:+e}", p.name);
        // fmpy and libcosim read only SystemStructure.ssd: the patient's own package.
        let own = package_of_or_default(p);
        let (stop, step) = (CYCLE.to_string(), STEP.to_string());
        for (label, master) in [("fmpy simulate_ssp", "fmpy"), ("libcosim", "libcosim")] {
            let kv = python_master(&[master, own.to_str().unwrap(), &stop, &step]);
            for (n, w) in &want {
                let g: f64 = kv
                    .get(n)
                    .unwrap_or_else(|| panic!("{label}: {n} not read back: {kv:?}"))
                    .parse()
                    .unwrap();
                assert_eq!(g, *w, "{} {label}: {n}", p.name);
            }
            let num = |n: &str| kv[n].parse::<f64>().unwrap();
            rows.push((
                label,
                num("Patient.metrics.mise"),
                num("Patient.metrics.cost"),
            ));
        }
        for (label, mise, cost) in &rows {
            let (e_mise, e_cost) = ((mise - mise0) / mise0, (cost - cost0) / cost0);
            println!(
                "{:<5} {label:<18} MISE {mise:.4e} ({e_mise:+.2e})  J {cost:.4} ({e_cost:+.2e})",
                p.name
            );
            // The Rust master (Gauss–Seidel, Jacobi, and Jacobi with no exchange before
            // the first step) reproduces the preset within 1 % in both. libcosim and fmpy
            // apply the controller's voltage a step late (their knee is that of a loop with
            // a 1 ms dead time, fmpy's also starts from inputs at 0): docs/ssp.md, "Right
            // from the first step", measured MISE ≤ 0.80 % and J ≤ 2.4 % (libcosim), MISE
            // ≤ 1.74 % and J ≤ 3.2 % (fmpy). The patients' MISE differ by factors 7 to 380,
            // J by 5 to 22.
            let (mise_bound, cost_bound) =
                if label.starts_with("Rust fmpy") || label.starts_with("fmpy") {
                    (0.02, 0.035)
                } else if *label == "libcosim" {
                    (0.01, 0.03)
                } else {
                    (0.01, 0.01)
                };
            assert!(
                e_mise.abs() <= mise_bound,
                "{} {label}: MISE {e_mise:+e}",
                p.name
            );
            assert!(
                e_cost.abs() <= cost_bound,
                "{} {label}: J {e_cost:+e}",
                p.name
            );
        }
        // fmpy's simulate_ssp and the Rust master's fmpy mode are the same algorithm.
        let (rust, fmpy) = (rows[2], rows[4]);
        assert_same_metrics(rust, fmpy);
    }
}

#[test]
#[ignore = "needs fmpy and lxml in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmpy_simulate_ssp_and_the_rust_master_in_fmpy_mode_agree() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    for p in patients() {
        let set = p.name;
        // fmpy runs the patient's own package; the Rust master the variant of KafoSystem.ssp.
        let ssp = package_of_or_default(p);
        let package = SspPackage::open_variant(&package(), Some(set)).unwrap();
        let system = package.system().unwrap();
        let (stop, step) = (CYCLE, STEP);
        let fmpy_csv = dir.join(format!("fmpy-ssp-{set}.csv"));
        let out = shared::stdout_ok(
            &format!("fmpy_ssp.py --simulate {set}"),
            python_script("fmpy_ssp.py")
                .arg(&ssp)
                .args(["--simulate", set, &stop.to_string(), &step.to_string()])
                .arg(&fmpy_csv),
        );
        let started = std::time::Instant::now();
        let rust = system
            .run(&SystemOptions {
                start_time: 0.0,
                stop_time: stop,
                step_size: step,
                algorithm: Algorithm::Fmpy,
                parameters: package.bound_parameters(),
            })
            .unwrap();
        println!(
            "{set}: Rust master {:.3} s, {}",
            started.elapsed().as_secs_f64(),
            out.lines().last().unwrap_or("")
        );
        let (names, rows) = shared::read_csv(&fmpy_csv);
        assert_eq!(names[0], "time");
        assert_eq!(&names[1..], rust.names.as_slice());
        assert_eq!(rows.len(), rust.time.len());
        let mut worst = 0.0f64;
        for (k, row) in rows.iter().enumerate() {
            assert_eq!(row[0], rust.time[k], "time of row {k}");
            for (c, v) in row[1..].iter().enumerate() {
                let d = (v - rust.columns[c][k]).abs();
                assert!(
                    d <= 1e-9,
                    "{set}: {} at t = {}: fmpy {v}, Rust {}",
                    names[c + 1],
                    row[0],
                    rust.columns[c][k]
                );
                worst = worst.max(d);
            }
        }
        println!(
            "{set}: {} connectors × {} rows, max |difference| {worst:e}",
            names.len() - 1,
            rows.len()
        );
    }
}
