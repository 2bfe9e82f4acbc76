//! Value references are part of the FMUs' interface: a saved SSP, a script or a master
//! configuration stores them. Every released reference is committed in
//! modelDescription/<model>.vr; this test fails when one changes or disappears, when a
//! variable is not listed there (append it), and when two variables share one.

use std::collections::BTreeMap;
use std::path::Path;

use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;
use kafo_fmu::fmu::knee_controller::KneeController;
use kafo_fmu::fmu::knee_motor::KneeMotor;
use kafo_fmu::fmu::load_sharing::LoadSharing;
use kafo_fmu::fmu::patient_gait::PatientGait;
use kafo_fmu::fmu::slave::FmuModel;
use kafo_fmu::fmu::variables::{Access, Causality, Variability, Variable, VariableTable};

#[macro_use]
mod common;

fn released(model: &str) -> BTreeMap<String, u32> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("modelDescription/{model}.vr"));
    let text = std::fs::read_to_string(&path).expect("committed value references");
    let mut out = BTreeMap::new();
    for (k, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let (name, vr) = line
            .rsplit_once(' ')
            .unwrap_or_else(|| panic!("{}:{}: expected 'name vr'", path.display(), k + 1));
        let vr: u32 = vr
            .parse()
            .unwrap_or_else(|_| panic!("{}:{}: bad value reference", path.display(), k + 1));
        assert!(
            out.insert(name.to_string(), vr).is_none(),
            "{}:{}: '{name}' listed twice",
            path.display(),
            k + 1
        );
    }
    out
}

fn check<M: FmuModel>() {
    let model = M::info().model_identifier;
    let table = M::table();
    let committed = released(model);
    let mut problems = Vec::new();
    for (name, &vr) in &committed {
        match table.by_name(name) {
            None => problems.push(format!("released variable '{name}' ({vr}) is gone")),
            Some((now, _)) if now != vr => {
                problems.push(format!("'{name}' moved from value reference {vr} to {now}"))
            }
            Some(_) => {}
        }
    }
    for v in &table.variables {
        if !committed.contains_key(&v.name) {
            problems.push(format!(
                "'{}' ({}) is not in modelDescription/{model}.vr: append it",
                v.name, v.value_reference
            ));
        }
        assert_eq!(
            table.by_reference(v.value_reference).map(|w| &w.name),
            Some(&v.name),
            "lookup by reference"
        );
    }
    assert!(problems.is_empty(), "{model}:\n{}", problems.join("\n"));
    assert_eq!(committed.len(), table.variables.len());
}

test_each_model! { check:
    kafo_orthosis_references_are_the_released_ones => KafoOrthosis,
    load_sharing_references_are_the_released_ones => LoadSharing,
    knee_controller_references_are_the_released_ones => KneeController,
    knee_motor_references_are_the_released_ones => KneeMotor,
    patient_gait_references_are_the_released_ones => PatientGait,
}

fn variable(name: &str, vr: u32) -> Variable<()> {
    Variable {
        name: name.into(),
        value_reference: vr,
        description: String::new(),
        causality: Causality::Output,
        variability: Variability::Continuous,
        index: 0,
        access: Access::Float64 {
            get: |_, _| 0.0,
            set: None,
            unit: None,
            min: None,
            max: None,
        },
        depends_on: None,
    }
}

#[test]
fn a_shared_reference_is_refused() {
    let e = VariableTable::new(vec![variable("a", 3), variable("b", 7), variable("c", 3)])
        .err()
        .expect("duplicate refused");
    assert!(e.contains("'a' and 'c' share the value reference 3"), "{e}");
    // References need not be positions: a table with gaps looks them up by reference.
    let t = VariableTable::new(vec![variable("x", 10), variable("y", 2)]).unwrap();
    assert_eq!(t.by_reference(10).unwrap().name, "x");
    assert_eq!(t.by_name("y").unwrap().0, 2);
    assert!(t.by_reference(0).is_none() && t.by_reference(11).is_none());
}
