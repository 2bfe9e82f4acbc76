//! fmu-out/KafoSystem.ssp (SPEC §10): the SSD and every SSV validate against fmpy's SSP
//! 1.0 schemas, read back as written, and fmpy's simulate_ssp and the Rust system master in
//! fmpy mode agree on every recorded connector.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use kafo::ssp::{parameter_set, system_structure, write_kafo_system};
use kafo_fmu::model::kafo::{periodic_start, KafoParameters};
use kafo_fmu::model::patient::PRESETS;
use kafo_master::ssp::{read_ssd, read_ssv, write_ssd, write_ssv, ParameterValue};
use kafo_master::system::{Algorithm, SspPackage, SystemOptions};

/// The package, written once per test binary around its FMUs.
fn package() -> PathBuf {
    static SSP: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    SSP.get_or_init(|| write_kafo_system(&common::fmu_dir()).expect("write KafoSystem.ssp"))
        .clone()
}

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/fmpy_ssp.py")
}

#[test]
#[ignore = "needs fmpy and lxml in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn ssd_and_every_ssv_validate_against_the_ssp_schemas() {
    let ssp = package();
    let out = Command::new(common::python())
        .arg(script())
        .arg(&ssp)
        .output()
        .expect("run python");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in [
        "SystemStructure.ssd",
        "resources/low.ssv",
        "resources/fair.ssv",
        "resources/high.ssv",
    ] {
        assert!(text.contains(&format!("valid {name}")), "{text}");
    }
}

#[test]
fn the_package_reads_back_as_written() {
    let s = system_structure();
    assert_eq!(read_ssd(&write_ssd(&s)).unwrap(), s);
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
        assert_eq!(read_ssv(&write_ssv(&set)).unwrap(), set);
        // The periodic start is the one KafoOrthosis starts from with these gains.
        let start = periodic_start(
            &KafoParameters {
                kp: p.kp,
                ki: p.ki,
                ..KafoParameters::default()
            },
            0.0,
        )
        .unwrap();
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

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
#[ignore = "needs fmpy and lxml in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmpy_simulate_ssp_and_the_rust_master_in_fmpy_mode_agree() {
    let ssp = package();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let package = SspPackage::open(&ssp).unwrap();
    let system = package.system().unwrap();
    for set in ["low", "fair", "high"] {
        let (stop, step) = (0.987, 1e-3);
        let fmpy_csv = dir.join(format!("fmpy-ssp-{set}.csv"));
        let out = Command::new(common::python())
            .arg(script())
            .arg(&ssp)
            .args(["--simulate", set, &stop.to_string(), &step.to_string()])
            .arg(&fmpy_csv)
            .output()
            .expect("run python");
        assert!(
            out.status.success(),
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        let started = std::time::Instant::now();
        let rust = system
            .run(&SystemOptions {
                start_time: 0.0,
                stop_time: stop,
                step_size: step,
                algorithm: Algorithm::Fmpy,
                parameters: package.parameters(set).unwrap(),
            })
            .unwrap();
        println!(
            "{set}: Rust master {:.3} s, {}",
            started.elapsed().as_secs_f64(),
            String::from_utf8_lossy(&out.stdout)
                .lines()
                .last()
                .unwrap_or("")
        );
        let (names, rows) = read_csv(&fmpy_csv);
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
