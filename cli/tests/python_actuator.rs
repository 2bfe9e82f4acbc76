//! A user's own device in the SSP system (SPEC §10): the pythonfmu knee actuator of
//! examples/knee_actuator (geared DC motor: armature resistance, back-EMF, gear ratio,
//! 24 V supply) replaces KneeMotor in a second package; fmpy's simulate_ssp and the Rust
//! system master (fmpy mode) agree on it, and with the default parameters (K = 3.58
//! rad/(V·s), τ = 0.01 s, supply never reached) it reproduces the KneeMotor system.

#[path = "../../tests/common/mod.rs"]
mod common;
mod shared;

use std::path::{Path, PathBuf};
use std::process::Command;

use kafo::ssp::{ssv_files, system_structure, write_kafo_system};
use kafo_fmu::model::patient::PRESETS;
use kafo_master::ssp::write_ssp;

fn scratch() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("python-actuator");
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn python_out(args: &[&str]) -> String {
    shared::stdout_ok(
        &format!("python {args:?}"),
        Command::new(common::python()).args(args),
    )
}

#[test]
#[ignore = "needs fmpy and pythonfmu in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn pythonfmu_actuator_replaces_the_knee_motor() {
    let dir = scratch();
    let root = common::workspace_root();
    let actuator = root.join("examples/knee_actuator/knee_actuator.py");
    // pythonfmu must be installed in the project's Python (tests/run-all.sh installs it).
    python_out(&[
        "-m",
        "pythonfmu",
        "build",
        "-f",
        actuator.to_str().unwrap(),
        "-d",
        dir.to_str().unwrap(),
    ]);
    let fmus = common::fmu_dir();
    let reference_ssp = write_kafo_system(&fmus).unwrap().remove(0);

    // The second package: KneeActuator.fmu in place of KneeMotor.fmu, same connectors.
    let mut s = system_structure();
    s.name = "KafoSystemActuator".into();
    let motor = s.components.iter_mut().find(|c| c.name == "Motor").unwrap();
    motor.source = "resources/KneeActuator.fmu".into();
    let resource = |dir: &Path, model: &str| {
        let file = format!("{model}.fmu");
        (
            format!("resources/{file}"),
            std::fs::read(dir.join(&file)).unwrap(),
        )
    };
    let mut files = vec![
        resource(&dir, "KneeActuator"),
        resource(&fmus, "PatientGait"),
        resource(&fmus, "KneeController"),
    ];
    for p in &PRESETS {
        files.extend(ssv_files(p).unwrap());
    }
    let ssp = dir.join("KafoSystemActuator.ssp");
    write_ssp(&ssp, &s, &files).unwrap();

    // The Rust master loads pythonfmu's binary, which needs libpython in the process and
    // the project's site-packages on the path: a child process with them preloaded.
    let info = python_out(&[
        "-c",
        "import sysconfig, sys, site; print(sysconfig.get_config_var('LIBDIR') + '/' + sysconfig.get_config_var('LDLIBRARY')); print(sys.base_prefix); print(site.getsitepackages()[0])",
    ]);
    let mut info = info.lines();
    let (libpython, home, site) = (
        info.next().unwrap().to_string(),
        info.next().unwrap().to_string(),
        info.next().unwrap().to_string(),
    );
    assert!(
        Path::new(&libpython).is_file(),
        "{libpython}: Python without a shared libpython"
    );
    let rust = |package: &Path, out: &Path| {
        let mut o = Command::new(env!("CARGO_BIN_EXE_kafo"));
        o.args(["simulate", "--ssp", package.to_str().unwrap()])
            .args([
                "--variant",
                "fair",
                "--stop-time",
                "0.987",
                "--step",
                "0.001",
            ])
            .args(["--algorithm", "fmpy", "--out", out.to_str().unwrap()])
            .env("LD_PRELOAD", &libpython)
            .env("PYTHONHOME", &home)
            .env("PYTHONPATH", &site);
        println!("{}", shared::stdout_ok("kafo simulate", &mut o).trim());
    };
    let script = root.join("cli/tests/python/fmpy_ssp.py");
    let fmpy_csv = dir.join("fmpy.csv");
    let line = python_out(&[
        script.to_str().unwrap(),
        ssp.to_str().unwrap(),
        "--simulate",
        "fair",
        "0.987",
        "0.001",
        fmpy_csv.to_str().unwrap(),
    ]);
    println!("{}", line.lines().last().unwrap_or(""));
    let rust_csv = dir.join("rust.csv");
    rust(&ssp, &rust_csv);
    let motor_csv = dir.join("motor.csv");
    rust(&reference_ssp, &motor_csv);

    let (names, f) = shared::read_csv(&fmpy_csv);
    let (names_r, r) = shared::read_csv(&rust_csv);
    let (names_m, m) = shared::read_csv(&motor_csv);
    assert_eq!(names, names_r);
    assert_eq!(names, names_m);
    assert_eq!(f.len(), r.len());
    let mut worst_fmpy = 0.0f64;
    let mut worst_motor = 0.0f64;
    for k in 0..f.len() {
        for c in 0..names.len() {
            let d = (f[k][c] - r[k][c]).abs();
            assert!(
                d <= 1e-9,
                "{} at row {k}: fmpy {}, Rust {}",
                names[c],
                f[k][c],
                r[k][c]
            );
            worst_fmpy = worst_fmpy.max(d);
            // Same P(s) as KneeMotor up to rounding of K and τ from the motor data.
            if names[c].starts_with("Motor.knee") || names[c] == "Patient.metrics.mise" {
                worst_motor = worst_motor.max((r[k][c] - m[k][c]).abs() / (1.0 + m[k][c].abs()));
            }
        }
    }
    println!("fmpy vs Rust on the actuator system: max |difference| {worst_fmpy:e}; actuator vs KneeMotor system: {worst_motor:e}");
    assert!(worst_motor < 1e-9, "actuator vs KneeMotor: {worst_motor}");
}
