//! The SSP package of the composed orthosis loop (SPEC §10), `fmu-out/KafoSystem.ssp`, and
//! `kafo simulate --ssp`: the system of KneeController, KneeMotor and PatientGait, one
//! system description per paper patient (SystemStructure.ssd: the default patient, fair;
//! `KafoSystem-low.ssd`, `KafoSystem-high.ssd`: variants at the archive root, SSP 1.0
//! §"SSP archive"), each binding exactly one parameter set; and, for masters that read only
//! SystemStructure.ssd (fmpy's `simulate_ssp`), one package per other patient
//! (`KafoSystem-low.ssp`, `KafoSystem-high.ssp`). Run by the Rust system master
//! ([`kafo_master::system`]).

use std::path::{Path, PathBuf};

use kafo_fmu::fmu::knee_controller::KneeController;
use kafo_fmu::fmu::knee_motor::KneeMotor;
use kafo_fmu::fmu::patient_gait::PatientGait;
use kafo_fmu::fmu::slave::FmuModel;
use kafo_fmu::fmu::units;
use kafo_fmu::fmu::variables::{Access, Causality, VariableTable};
use kafo_fmu::model::kafo::{periodic_signals, KafoParameters};
use kafo_fmu::model::patient::{Patient, PRESETS};
use kafo_master::ssp::{
    self, Component, Connection, Connector, ConnectorKind, Experiment, FixedStep, ParameterSet,
    ParameterValue, SystemStructure, Unit,
};
use kafo_master::system::{Algorithm, SspPackage, SystemOptions};

pub const SYSTEM_NAME: &str = "KafoSystem";
/// The default patient: the one SystemStructure.ssd binds (the Rust master's default
/// before variants existed; the SSP text gives no reason to prefer another).
pub const DEFAULT_PATIENT: &str = "fair";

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

/// The default system description (SystemStructure.ssd: the fair patient).
pub fn system_structure() -> SystemStructure {
    system_structure_of(default_patient())
}

fn default_patient() -> &'static Patient {
    PRESETS
        .iter()
        .find(|p| p.name == DEFAULT_PATIENT)
        .expect("the default patient is a preset")
}

/// The paper patients: the default first, then the variants.
pub fn patients() -> Vec<&'static Patient> {
    let mut v = vec![default_patient()];
    v.extend(PRESETS.iter().filter(|p| p.name != DEFAULT_PATIENT));
    v
}

/// The `name` of a patient's system description (unique among the archive's root SSDs,
/// as SSP 1.0.1 requires): KafoSystem for the default, KafoSystem-<patient> otherwise.
pub fn system_name(p: &Patient) -> String {
    if p.name == DEFAULT_PATIENT {
        SYSTEM_NAME.to_string()
    } else {
        format!("{SYSTEM_NAME}-{}", p.name)
    }
}

/// The archive-root file of a patient's system description.
pub fn ssd_file(p: &Patient) -> String {
    if p.name == DEFAULT_PATIENT {
        "SystemStructure.ssd".to_string()
    } else {
        format!("{}.ssd", system_name(p))
    }
}

/// A patient's system description: the components, connectors, connections, units and
/// experiment of every variant, and exactly one parameter binding, resources/<patient>.ssv.
pub fn system_structure_of(p: &Patient) -> SystemStructure {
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
                parameter_bindings: vec![ssv_file(p, name)],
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
        name: system_name(p),
        description: format!("Stance-control KAFO loop as three FMUs, {} patient (beta = {}): PatientGait (gait reference, inverse dynamics, muscles, load sharing, MISE and J), KneeMotor (P(s) = K/(s(tau s+1))), KneeController (PI)", p.name, p.beta),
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
        // Bound per component (bare names): libcosim applies component bindings only.
        parameter_bindings: vec![],
    }
}

/// The .ssv of one component for one patient: resources/<patient>/<Component>.ssv.
pub fn ssv_file(p: &Patient, component: &str) -> String {
    format!("resources/{}/{component}.ssv", p.name)
}

/// A patient's parameter set split by component, with bare variable names (what each
/// component of the patient's system description binds).
pub fn component_parameter_sets(p: &Patient) -> Result<Vec<(String, ParameterSet)>, String> {
    let all = parameter_set(p)?;
    Ok(COMPONENTS
        .iter()
        .map(|(c, _)| {
            let prefix = format!("{c}.");
            let parameters = all
                .parameters
                .iter()
                .filter_map(|(n, v)| n.strip_prefix(&prefix).map(|n| (n.to_string(), v.clone())))
                .collect();
            (
                c.to_string(),
                ParameterSet {
                    name: p.name.to_string(),
                    description: all.description.clone(),
                    parameters,
                },
            )
        })
        .collect())
}

/// The .ssv files of a patient: (package path, bytes).
pub fn ssv_files(p: &Patient) -> Result<Vec<(String, Vec<u8>)>, String> {
    Ok(component_parameter_sets(p)?
        .iter()
        .map(|(c, set)| (ssv_file(p, c), ssp::write_ssv(set).into_bytes()))
        .collect())
}

/// A paper patient: β, Table 1 gains, weakness, body mass, and the loop's periodic start
/// (names `<Component>.<variable>`; the package binds it split by component).
pub fn parameter_set(p: &Patient) -> Result<ParameterSet, String> {
    let params = KafoParameters {
        kp: p.kp,
        ki: p.ki,
        ..KafoParameters::default()
    };
    let signals = periodic_signals(&params, 0.0)?;
    let start = signals.state;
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
        // The connected inputs start on the orbit too: a master that sets no input before
        // the first step (it keeps the start values) starts from what the others exchange.
        real(
            "Controller",
            "knee.angle_ref",
            signals.angle_ref,
            unit_of(c, "knee.angle_ref"),
        ),
        real(
            "Controller",
            "knee.angle",
            start.angle,
            unit_of(c, "knee.angle"),
        ),
        real(
            "Motor",
            "motor.voltage",
            signals.voltage,
            unit_of(m, "motor.voltage"),
        ),
        real(
            "Patient",
            "knee.angle",
            start.angle,
            unit_of(g, "knee.angle"),
        ),
        real(
            "Patient",
            "knee.velocity",
            start.velocity,
            unit_of(g, "knee.velocity"),
        ),
        real(
            "Patient",
            "knee.acceleration",
            signals.acceleration,
            unit_of(g, "knee.acceleration"),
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
            "{} (beta = {}, Table 1 gains k_p = {}, k_i = {}), loop and connected inputs on the periodic orbit at t = 0",
            p.disability, p.beta, p.kp, p.ki
        )),
        parameters,
    })
}

/// Writes `<fmu_dir>/KafoSystem.ssp` (SystemStructure.ssd for the default patient, a
/// variant .ssd per other patient, every patient's .ssv) and, for masters that read only
/// SystemStructure.ssd, `<fmu_dir>/KafoSystem-<patient>.ssp` per other patient (its
/// SystemStructure.ssd is that patient's). Returns the paths, KafoSystem.ssp first.
pub fn write_kafo_system(fmu_dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut fmus = Vec::new();
    for (_, model) in COMPONENTS {
        let path = fmu_dir.join(format!("{model}.fmu"));
        let bytes =
            std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        fmus.push((format!("resources/{model}.fmu"), bytes));
    }
    let mut ssvs = Vec::new();
    for p in patients() {
        ssvs.push(ssv_files(p)?);
    }
    let mut files = Vec::new();
    for p in patients().into_iter().skip(1) {
        files.push((
            ssd_file(p),
            ssp::write_ssd(&system_structure_of(p)).into_bytes(),
        ));
    }
    files.extend(fmus.iter().cloned());
    files.extend(ssvs.iter().flatten().cloned());
    let out = fmu_dir.join(format!("{SYSTEM_NAME}.ssp"));
    ssp::write_ssp(&out, &system_structure(), &files).map_err(|e| e.to_string())?;
    let mut paths = vec![out];
    for (p, ssv) in patients().into_iter().zip(&ssvs).skip(1) {
        let mut files = fmus.clone();
        files.extend(ssv.iter().cloned());
        let out = fmu_dir.join(format!("{}.ssp", system_name(p)));
        ssp::write_ssp(&out, &system_structure_of(p), &files).map_err(|e| e.to_string())?;
        paths.push(out);
    }
    Ok(paths)
}

/// What `kafo simulate --ssp FILE [--variant NAME] [--stop-time T] [--step H] --out
/// FILE.csv [--start-time T0] [--algorithm gauss-seidel|jacobi|fmpy]` was asked for (None:
/// the package's defaults).
pub struct SspRun<'a> {
    pub path: &'a Path,
    /// A patient (low, fair, high), a root .ssd file or its name; None: SystemStructure.ssd.
    pub variant: Option<&'a str>,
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
    let package = SspPackage::open_variant(path, run.variant).map_err(|e| e.to_string())?;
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
    let parameters = package.bound_parameters();
    let sets = package.parameter_set_names().join(", ");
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
        "{} rows of {} connectors written to {out} ({algorithm:?}, {} with parameter set {sets}, {elapsed:.3} s)",
        r.time.len(),
        r.names.len(),
        package.variant
    );
    Ok(())
}
