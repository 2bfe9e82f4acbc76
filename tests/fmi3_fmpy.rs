//! The FMI 3.0 FMUs in fmpy (installed into .venv by tests/run-all.sh), an importer
//! independent of this project: every one validates, and a default cycle of each, and of
//! KafoOrthosis for the three paper patients, gives the FMI 2.0 FMU's outputs bit for bit.

mod common;

use std::process::Command;

use kafo_fmu::model::patient::PRESETS;

/// Simulates the FMI 2.0 and the FMI 3.0 archive of one model with the same start values
/// and prints, per output, the largest difference and the number of rows.
const COMPARE: &str = r#"
import sys, json, numpy as np
from fmpy import simulate_fmu, read_model_description
fmi2, fmi3, start = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
md2, md3 = read_model_description(fmi2), read_model_description(fmi3)
assert md2.fmiVersion == '2.0' and md3.fmiVersion == '3.0', (md2.fmiVersion, md3.fmiVersion)
outputs = [v.name for v in md2.modelVariables if v.causality == 'output']
run = lambda f: simulate_fmu(f, fmi_type='CoSimulation', stop_time=0.987, step_size=1e-3,
                             output_interval=1e-3, start_values=start, output=outputs)
r2, r3 = run(fmi2), run(fmi3)
worst = max((float(np.max(np.abs(r2[n].astype(float) - r3[n].astype(float)))), n) for n in outputs)
print(json.dumps({'rows2': len(r2), 'rows3': len(r3), 'outputs': len(outputs),
                  'worst': worst[0], 'at': worst[1],
                  'time': repr(float(r3['time'][-1]))}))
"#;

fn python(args: &[&str]) -> String {
    let out = Command::new(common::python()).args(args).output().unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "python {args:?} failed:\n{text}");
    text
}

fn models() -> Vec<&'static str> {
    kafo_fmu::fmu::registry()
        .iter()
        .map(|e| e.model_identifier)
        .collect()
}

#[test]
#[ignore = "needs fmpy in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmpy_validates_every_fmi3_fmu() {
    for m in models() {
        let fmu = common::fmu_dir().join("fmi3").join(format!("{m}.fmu"));
        let text = python(&["-m", "fmpy", "validate", fmu.to_str().unwrap()]);
        assert!(
            text.contains("No problems found"),
            "{m}: fmpy validate:\n{text}"
        );
    }
}

fn compare(model: &str, start_values: &str) -> String {
    let dir = common::fmu_dir();
    let fmi2 = dir.join(format!("{model}.fmu"));
    let fmi3 = dir.join("fmi3").join(format!("{model}.fmu"));
    let line = python(&[
        "-c",
        COMPARE,
        fmi2.to_str().unwrap(),
        fmi3.to_str().unwrap(),
        start_values,
    ]);
    let line = line.lines().last().unwrap().to_string();
    println!("{model} {start_values}: {line}");
    assert!(
        line.contains("\"worst\": 0.0,"),
        "{model}: FMI 3 differs from FMI 2: {line}"
    );
    assert!(
        line.contains("\"rows2\": 988, \"rows3\": 988"),
        "{model}: {line}"
    );
    assert!(line.contains("\"time\": \"0.987\""), "{model}: {line}");
    line
}

#[test]
#[ignore = "needs fmpy in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmi3_outputs_equal_fmi2_bit_for_bit_in_fmpy() {
    for m in models() {
        compare(m, "{}");
    }
    for p in &PRESETS {
        let json = format!(
            "{{{}}}",
            p.fmu_parameters()
                .iter()
                .map(|(n, v)| format!("\"{n}\": {v:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        compare("KafoOrthosis", &json);
    }
}
