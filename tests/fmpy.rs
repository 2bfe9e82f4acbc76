//! KafoOrthosis.fmu in fmpy (installed into .venv by tests/run-all.sh): it validates, and
//! its co-simulation gives the same metrics as the Rust master.

mod common;

use std::process::Command;

use kafo_fmu::model::patient::PRESETS;
use kafo_master::{simulate, Fmu, SimulationOptions, Value};

#[test]
#[ignore = "needs fmpy in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmpy_validate_reports_no_problems() {
    common::assert_fmpy_validates(&common::kafo_fmu());
}

const SIMULATE: &str = r#"
import sys, time, json
from fmpy import simulate_fmu
path, stop, step, start_values = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), json.loads(sys.argv[4])
t0 = time.perf_counter()
r = simulate_fmu(path, fmi_type='CoSimulation', stop_time=stop, step_size=step, output_interval=step,
                 start_values=start_values, output=['metrics.mise', 'knee.angle'])
wall = time.perf_counter() - t0
print(json.dumps({'mise': repr(float(r['metrics.mise'][-1])), 'angle': repr(float(r['knee.angle'][-1])),
                  'rows': len(r), 'wall': wall}))
"#;

fn fmpy_run(start_values: &str) -> (f64, f64, f64) {
    let line = common::run_python_script(
        "fmpy simulate_fmu",
        SIMULATE,
        &[&common::kafo_fmu(), &"0.987", &"0.001", &start_values],
    );
    let field = |name: &str| -> f64 {
        let at = line
            .find(&format!("\"{name}\": "))
            .unwrap_or_else(|| panic!("{name} in {line}"))
            + name.len()
            + 4;
        let rest = line[at..].trim_start_matches('"');
        let end = rest.find(['"', ',', '}']).unwrap();
        rest[..end].parse().unwrap()
    };
    (field("mise"), field("angle"), field("wall"))
}

#[test]
#[ignore = "needs fmpy in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmpy_cosimulation_gives_the_rust_masters_mise() {
    let fmu = Fmu::open(common::kafo_fmu()).unwrap();
    for p in &PRESETS {
        let params = p.fmu_parameters();
        let json = common::start_values_json(&params);
        let (mise_py, angle_py, wall) = fmpy_run(&json);
        let r = simulate(
            &fmu,
            &SimulationOptions {
                start_time: 0.0,
                stop_time: 0.987,
                step_size: 1e-3,
                parameters: params
                    .into_iter()
                    .map(|(n, v)| (n, Value::Real(v)))
                    .collect(),
                outputs: vec!["metrics.mise".into(), "knee.angle".into()],
                logging_on: false,
            },
        )
        .unwrap();
        let mise_rs = *r.column("metrics.mise").unwrap().last().unwrap();
        let angle_rs = *r.column("knee.angle").unwrap().last().unwrap();
        println!(
            "{}: MISE fmpy {mise_py:e}, Rust master {mise_rs:e}; fmpy wall time {wall:.3} s",
            p.name
        );
        assert!(
            (mise_py - mise_rs).abs() < 1e-9,
            "{}: {mise_py} vs {mise_rs}",
            p.name
        );
        assert!((angle_py - angle_rs).abs() < 1e-9);
    }
}

/// fmpy as a third-party master: get/set and serialize/deserialize FMU state on both FMUs.
const FMU_STATE: &str = r#"
import sys, shutil
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave
for path in sys.argv[1:]:
    md = read_model_description(path)
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    d = extract(path)
    vrs = [v.valueReference for v in md.modelVariables
           if v.causality == 'output' and v.type == 'Real']
    def run(fmu, k0, k1):
        rows = []
        for k in range(k0, k1):
            fmu.doStep(k * 1e-3, 1e-3)
            rows.append(tuple(fmu.getReal(vrs)))
        return rows
    def start(name):
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=d,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        return fmu
    a = start('a')
    run(a, 0, 100)
    s = a.getFMUstate()
    first = run(a, 100, 200)
    a.setFMUstate(s)
    assert run(a, 100, 200) == first, path
    data = a.serializeFMUstate(s)
    a.freeFMUstate(s)
    b = start('b')
    t = b.deSerializeFMUstate(data)
    b.setFMUstate(t)
    assert run(b, 100, 200) == first, path
    b.freeFMUstate(t)
    for f in (a, b):
        f.terminate()
        f.freeInstance()
    shutil.rmtree(d, ignore_errors=True)
print('ok')
"#;

#[test]
#[ignore = "needs fmpy in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmpy_gets_sets_and_serializes_fmu_state() {
    let out = Command::new(common::python())
        .args(["-c", FMU_STATE])
        .arg(common::kafo_fmu())
        .arg(common::load_sharing_fmu())
        .output()
        .unwrap();
    assert!(
        out.status.success() && String::from_utf8_lossy(&out.stdout).lines().last() == Some("ok"),
        "fmpy FMU state failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
