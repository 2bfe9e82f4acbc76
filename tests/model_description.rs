//! The committed modelDescription files (FMI 2.0, and FMI 3.0 in modelDescription/fmi3)
//! are exactly what the variable tables generate, and the GUID is a function of the
//! content.

use kafo_fmu::fmu::kafo_orthosis::{KafoOrthosis, INFO};
use kafo_fmu::fmu::model_description::{content_guid, render};
use kafo_fmu::fmu::registry;
use kafo_fmu::fmu::slave::FmuModel;

#[test]
fn committed_model_descriptions_match_the_tables() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription");
    for entry in registry() {
        for (dir, generated) in [
            (dir.clone(), (entry.model_description)()),
            (dir.join("fmi3"), (entry.model_description3)()),
        ] {
            let path = dir.join(format!("{}.xml", entry.model_identifier));
            let committed = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(
                committed == generated,
                "{} differs from the variable table; regenerate with `cargo run --release -- model-description`",
                path.display()
            );
        }
    }
}

#[test]
fn guid_is_derived_from_the_content() {
    let (xml, guid) = KafoOrthosis::model_description();
    assert!(xml.contains(&format!("guid=\"{guid}\"")));
    assert_eq!(guid.len(), 38, "{{8-4-4-4-12}}");
    // Same content, same GUID; other defaults, other GUID.
    let table = KafoOrthosis::table();
    assert_eq!(&content_guid(&INFO, table, &KafoOrthosis::defaults()), guid);
    let mut other = KafoOrthosis::defaults();
    other.model.params.kp += 1.0;
    assert_ne!(&content_guid(&INFO, table, &other), guid);
    assert_ne!(render(&INFO, table, &other, guid), *xml);
}

#[test]
fn required_variables_are_declared_with_the_right_causality() {
    let xml = &KafoOrthosis::model_description().0;
    let declared = |name: &str, causality: &str| {
        let needle = format!("name=\"{name}\"");
        let at = xml
            .find(&needle)
            .unwrap_or_else(|| panic!("{name} not declared"));
        let tail = &xml[at..at + xml[at..].find('>').unwrap()];
        assert!(
            tail.contains(&format!("causality=\"{causality}\"")),
            "{name}: {tail}"
        );
    };
    for p in [
        "controller.kp",
        "controller.ki",
        "cost.beta",
        "gait.duration",
        "motor.gain",
        "motor.time_constant",
        "patient.body_mass",
        "gait.use_external_reference",
    ] {
        declared(p, "parameter");
    }
    for j in 1..=8 {
        declared(&format!("patient.weakness[{j}]"), "parameter");
    }
    for i in ["knee.angle_ref_in", "motor.voltage_disturbance"] {
        declared(i, "input");
    }
    for o in [
        "gait.phase",
        "knee.angle_ref",
        "knee.angle",
        "knee.velocity",
        "knee.error",
        "motor.voltage",
        "metrics.mise",
        "metrics.cost",
    ] {
        declared(o, "output");
    }
    assert!(xml.contains("variableNamingConvention=\"structured\""));
}
