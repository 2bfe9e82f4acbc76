//! The SSP package of the composed orthosis loop (SPEC §10), `fmu-out/KafoSystem.ssp`, and
//! `kafo simulate --ssp`: the system of KneeController, KneeMotor and PatientGait, one
//! parameter set per paper patient, run by the Rust system master
//! ([`kafo_master::system`]).

use std::path::{Path, PathBuf};

use kafo_fmu::fmu::knee_controller::KneeController;
use kafo_fmu::fmu::knee_motor::KneeMotor;
use kafo_fmu::fmu::patient_gait::PatientGait;
use kafo_fmu::fmu::slave::FmuModel;
use kafo_fmu::fmu::units;
use kafo_fmu::fmu::variables::{Access, Causality, VariableTable};
use kafo_fmu::model::kafo::{periodic_start, KafoParameters};
use kafo_fmu::model::patient::{Patient, PRESETS};
use kafo_master::ssp::{
    self, Component, Connection, Connector, ConnectorKind, Experiment, FixedStep, ParameterSet,
    ParameterValue, SystemStructure, Unit,
};
use kafo_master::system::{Algorithm, SspPackage, SystemOptions};

pub const SYSTEM_NAME: &str = "KafoSystem";
/// The parameter set the Rust master applies when none is named.
pub const DEFAULT_SET: &str = "fair";

/// Components in stepping order (Gauss–Seidel: the patient from the knee at t_k, then the
/// motor with the held voltage, then the controller with the new knee angle).
const COMPONENTS: [(&str, &str); 3] = [
    ("Patient", "PatientGait"),
    ("Motor", "KneeMotor"),
    ("Controller", "KneeController"),
];

/// (start element, connector) → (end element, connector); names are equal on both sides.
const CONNECTIONS: [(&str, &str, &str); 6] = [
    ("Patient", "knee.angle_ref", "Controller"),
    ("Motor", "knee.angle", "Controller"),
    ("Controller", "motor.voltage", "Motor"),
    ("Motor", "knee.angle", "Patient"),
    ("Motor", "knee.velocity", "Patient"),
    ("Motor", "knee.acceleration", "Patient"),
];

fn connectors<M>(table: &VariableTable<M>) -> Vec<Connector> {
    table
        .variables
        .iter()
        .filter_map(|v| {
            let kind = match v.causality {
                Causality::Input => ConnectorKind::Input,
                Causality::Output => ConnectorKind::Output,
                _ => return None,
            };
            let Access::Float64 { unit, .. } = &v.access else {
                return None;
            };
            Some(Connector {
                name: v.name.clone(),
                kind,
                unit: unit.map(str::to_string),
            })
        })
        .collect()
}

fn unit_of<M>(table: &VariableTable<M>, name: &str) -> Option<String> {
    match &table.by_name(name)?.1.access {
        Access::Float64 { unit, .. } => unit.map(str::to_string),
        _ => None,
    }
}

/// The system structure (components, connectors, connections, units, experiment).
pub fn system_structure() -> SystemStructure {
    let components: Vec<Component> = COMPONENTS
        .iter()
        .map(|(name, model)| {
            let all = match *model {
                "PatientGait" => connectors(PatientGait::table()),
                "KneeMotor" => connectors(KneeMotor::table()),
                _ => connectors(KneeController::table()),
            };
            // Every output, and the inputs that are connected (an unconnected input —
            // the controller's motor.voltage_disturbance — keeps its start value; fmpy
            // 0.3's simulate_ssp would wire it to the previous input's source).
            let connectors = all
                .into_iter()
                .filter(|c| {
                    c.kind == ConnectorKind::Output
                        || CONNECTIONS
                            .iter()
                            .any(|(_, con, end)| end == name && *con == c.name)
                })
                .collect();
            Component {
                name: name.to_string(),
                source: format!("resources/{model}.fmu"),
                connectors,
            }
        })
        .collect();
    let mut used: Vec<String> = Vec::new();
    for c in &components {
        for k in &c.connectors {
            if let Some(u) = &k.unit {
                if !used.contains(u) {
                    used.push(u.clone());
                }
            }
        }
    }
    let units = units::UNITS
        .iter()
        .filter(|u| used.iter().any(|n| n == u.name))
        .map(|u| Unit {
            name: u.name.to_string(),
            kg: u.kg,
            m: u.m,
            s: u.s,
            a: u.a,
            rad: u.rad,
        })
        .collect();
    SystemStructure {
        name: SYSTEM_NAME.to_string(),
        description: "Stance-control KAFO loop as three FMUs: PatientGait (gait reference, inverse dynamics, muscles, load sharing, MISE and J), KneeMotor (P(s) = K/(s(tau s+1))), KneeController (PI)".to_string(),
        components,
        connections: CONNECTIONS
            .iter()
            .map(|(a, con, b)| Connection {
                start_element: a.to_string(),
                start_connector: con.to_string(),
                end_element: b.to_string(),
                end_connector: con.to_string(),
            })
            .collect(),
        units,
        experiment: Some(Experiment {
            start_time: 0.0,
            stop_time: 0.987,
        }),
        fixed_step: Some(FixedStep {
            step_size: 1e-3,
            tolerance: 1e-4,
        }),
        parameter_bindings: parameter_set_order()
            .iter()
            .map(|p| format!("resources/{}.ssv", p.name))
            .collect(),
    }
}

/// The bound order: low, high, then fair, so that a tool applying every binding in order
/// (SSP semantics) ends with the fair patient, the Rust master's default.
fn parameter_set_order() -> Vec<&'static Patient> {
    ["low", "high", "fair"]
        .iter()
        .filter_map(|n| PRESETS.iter().find(|p| p.name == *n))
        .collect()
}

/// A paper patient: β, Table 1 gains, weakness, body mass, and the loop's periodic start.
pub fn parameter_set(p: &Patient) -> Result<ParameterSet, String> {
    let params = KafoParameters {
        kp: p.kp,
        ki: p.ki,
        ..KafoParameters::default()
    };
    let start = periodic_start(&params, 0.0)?;
    let real = |component: &str, name: &str, value: f64, unit: Option<String>| {
        (
            format!("{component}.{name}"),
            ParameterValue::Real { value, unit },
        )
    };
    let c = KneeController::table();
    let m = KneeMotor::table();
    let g = PatientGait::table();
    let mut parameters = vec![
        real(
            "Controller",
            "controller.kp",
            p.kp,
            unit_of(c, "controller.kp"),
        ),
        real(
            "Controller",
            "controller.ki",
            p.ki,
            unit_of(c, "controller.ki"),
        ),
        real(
            "Controller",
            "controller.integral_start",
            start.integral,
            unit_of(c, "controller.integral_start"),
        ),
        real(
            "Motor",
            "knee.angle_start",
            start.angle,
            unit_of(m, "knee.angle_start"),
        ),
        real(
            "Motor",
            "knee.velocity_start",
            start.velocity,
            unit_of(m, "knee.velocity_start"),
        ),
        real("Patient", "cost.beta", p.beta, unit_of(g, "cost.beta")),
        real(
            "Patient",
            "patient.body_mass",
            p.body_mass,
            unit_of(g, "patient.body_mass"),
        ),
    ];
    for (j, w) in p.weakness.iter().enumerate() {
        let n = format!("patient.weakness[{}]", j + 1);
        let u = unit_of(g, &n);
        parameters.push(real("Patient", &n, *w, u));
    }
    Ok(ParameterSet {
        name: p.name.to_string(),
        description: Some(format!(
            "{} (beta = {}, Table 1 gains k_p = {}, k_i = {}), loop on its periodic orbit at t = 0",
            p.disability, p.beta, p.kp, p.ki
        )),
        parameters,
    })
}

/// Writes `<fmu_dir>/KafoSystem.ssp` around the FMUs already built in `fmu_dir`.
pub fn write_kafo_system(fmu_dir: &Path) -> Result<PathBuf, String> {
    let mut files = Vec::new();
    for (_, model) in COMPONENTS {
        let path = fmu_dir.join(format!("{model}.fmu"));
        let bytes =
            std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        files.push((format!("resources/{model}.fmu"), bytes));
    }
    for p in parameter_set_order() {
        let set = parameter_set(p)?;
        files.push((
            format!("resources/{}.ssv", p.name),
            ssp::write_ssv(&set).into_bytes(),
        ));
    }
    let out = fmu_dir.join(format!("{SYSTEM_NAME}.ssp"));
    ssp::write_ssp(&out, &system_structure(), &files).map_err(|e| e.to_string())?;
    Ok(out)
}

/// `kafo simulate --ssp FILE [--parameter-set NAME] --stop-time T --step H --out FILE.csv
/// [--start-time T0] [--algorithm gauss-seidel|jacobi|fmpy]`.
/// What `kafo simulate --ssp` was asked for (None: the package's defaults).
pub struct SspRun<'a> {
    pub path: &'a Path,
    pub parameter_set: Option<&'a str>,
    pub algorithm: Option<&'a str>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step: Option<f64>,
    pub out: &'a Path,
}

/// `kafo simulate --ssp`: runs the package through the system master, writes every connector.
pub fn simulate_command(run: &SspRun) -> Result<(), String> {
    let path = run.path;
    let out = run.out.display();
    let package = SspPackage::open(path).map_err(|e| e.to_string())?;
    let experiment = package.structure.experiment;
    let start = run
        .start_time
        .or(experiment.map(|e| e.start_time))
        .unwrap_or(0.0);
    let stop = run
        .stop_time
        .or(experiment.map(|e| e.stop_time))
        .ok_or("simulate needs --stop-time T")?;
    let step = run
        .step
        .or(package.structure.fixed_step.map(|f| f.step_size))
        .ok_or("simulate needs --step H")?;
    let algorithm: Algorithm = run.algorithm.unwrap_or("gauss-seidel").parse()?;
    let set = run.parameter_set.unwrap_or(DEFAULT_SET);
    let parameters = package.parameters(set).map_err(|e| e.to_string())?;
    let system = package.system().map_err(|e| e.to_string())?;
    let started = std::time::Instant::now();
    let r = system
        .run(&SystemOptions {
            start_time: start,
            stop_time: stop,
            step_size: step,
            algorithm,
            parameters,
        })
        .map_err(|e| e.to_string())?;
    let elapsed = started.elapsed().as_secs_f64();
    r.write_csv(run.out).map_err(|e| e.to_string())?;
    println!(
        "{} rows of {} connectors written to {out} ({algorithm:?}, parameter set {set}, {elapsed:.3} s)",
        r.time.len(),
        r.names.len()
    );
    Ok(())
}
