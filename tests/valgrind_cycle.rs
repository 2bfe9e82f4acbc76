//! A full gait cycle (0.987 s at 1 ms) of both FMUs through the Rust master plus an FMU-state round trip
//! (get, set, serialize, deserialize, free) and a few refused calls: small enough to run
//! under valgrind memcheck (tests/run-all.sh does, with leak checking), and a plain test
//! otherwise.
//!
//! The FMUs are loaded straight from target/release/libkafo_fmu.so (one library for both, as
//! in the archives) and kept loaded until the process exits: the library's process-wide
//! tables (variable tables, model descriptions, built once on first use) are then "still
//! reachable", and every definite or indirect leak valgrind reports is a real one. (A master
//! that dlcloses the library loses those tables, about 250 KB per load, not per instance.)

use kafo_fmu::fmi2::types::*;
use std::sync::Mutex;

mod common;

use kafo_fmu::fmu::slave::FmuModel;
use kafo_master::{Causality, Fmu, VarType};

static KEEP_LOADED: Mutex<Vec<Fmu>> = Mutex::new(Vec::new());

fn load(xml: &str) -> Fmu {
    let library = common::host_library();
    let resources = std::env::temp_dir();
    let fmu = Fmu::from_parts(library, xml, resources).expect("load");
    KEEP_LOADED.lock().unwrap().push(fmu.clone());
    fmu
}

fn cycle(fmu: &Fmu) {
    let outputs: Vec<u32> = fmu
        .model_description()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|v| v.value_reference)
        .collect();
    let mut inst = fmu.instantiate("valgrind", false, true).unwrap();
    inst.set_debug_logging(true, &[]).unwrap();
    inst.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let h = 1e-3;
    let mut values = vec![0.0; outputs.len()];
    const CYCLE_STEPS: usize = 987;
    for k in 0..CYCLE_STEPS {
        inst.do_step(k as f64 * h, h, true).unwrap();
        assert_eq!(inst.raw_get_real(&outputs, &mut values), fmi2OK);
    }
    // FMU state: save, run on, restore, serialize, deserialize into a second instance.
    let saved = inst.get_fmu_state().unwrap();
    let at_save = values.clone();
    for k in CYCLE_STEPS..CYCLE_STEPS + 10 {
        inst.do_step(k as f64 * h, h, true).unwrap();
    }
    inst.set_fmu_state(&saved).unwrap();
    assert_eq!(inst.raw_get_real(&outputs, &mut values), fmi2OK);
    assert_eq!(values, at_save);
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    let mut other = fmu.instantiate("valgrind2", false, false).unwrap();
    let restored = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(&restored).unwrap();
    let mut v2 = vec![0.0; outputs.len()];
    assert_eq!(other.raw_get_real(&outputs, &mut v2), fmi2OK);
    assert_eq!(v2, at_save);
    // Corrupted bytes are refused; a state left unfreed is freed with its instance.
    let mut bad = bytes.clone();
    bad[bytes.len() / 2] ^= 0xff;
    assert!(other.deserialize_fmu_state(&bad).is_err());
    other.reset().unwrap();
    inst.free_fmu_state(saved).unwrap();
    // Strings handed out and a refused call with logging.
    let _ = inst.raw_get_string(&[u32::MAX]);
    inst.reset().unwrap();
    inst.setup_experiment(None, 0.0, Some(0.01)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(inst.raw_do_step(0.0, 1.0, fmi2True), fmi2Discard);
    inst.terminate().unwrap();
    inst.free();
    other.free();
}

#[test]
fn valgrind_full_cycle_of_both_fmus() {
    use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;
    use kafo_fmu::fmu::load_sharing::LoadSharing;
    cycle(&load(&KafoOrthosis::model_description().0));
    cycle(&load(&LoadSharing::model_description().0));
}
