//! Every FMU of the binary through the Rust master (FMI 2.0) and through the fmi3 exports
//! (FMI 3.0), as valgrind memcheck sees it
//! (tests/run-all.sh runs this binary under it, with leak checking): instantiate,
//! initialize, one full gait cycle (0.987 s) with every Real input set each step to its
//! start value, an FMU-state round trip (get, set, serialize, deserialize into a second
//! instance, free) and a few refused calls, then free. A plain test otherwise.
//!
//! Step sizes keep the memcheck run short: 1 ms for the models whose step is a few
//! arithmetic operations (KneeController, KneeMotor), 5 ms for the three that solve the
//! load-sharing QP every step (KafoOrthosis, LoadSharing, PatientGait) — the same code per
//! step as at 1 ms, a fifth of the steps.
//!
//! The FMUs are loaded straight from target/release/libkafo_fmu.so (one library for all, as
//! in the archives) and kept loaded until the process exits: the library's process-wide
//! tables (variable tables, model descriptions, built once on first use) are then "still
//! reachable", and every definite or indirect leak valgrind reports is a real one. (A master
//! that dlcloses the library loses those tables, about 250 KB per load, not per instance.)

use kafo_fmu::fmi2::types::*;
use std::sync::Mutex;

mod common;

use kafo_master::{Causality, Fmu, Value, VarType};

static KEEP_LOADED: Mutex<Vec<Fmu>> = Mutex::new(Vec::new());

/// One gait cycle (s).
const CYCLE: f64 = 0.987;

fn load(xml: &str) -> Fmu {
    let library = common::host_library();
    let resources = std::env::temp_dir();
    let fmu = Fmu::from_parts(library, xml, resources).expect("load");
    KEEP_LOADED.lock().unwrap().push(fmu.clone());
    fmu
}

/// Step size of the memcheck cycle of model `id` (see the module documentation).
fn step_size(id: &str) -> f64 {
    match id {
        "KneeController" | "KneeMotor" => 1e-3,
        _ => 5e-3,
    }
}

fn real_refs(fmu: &Fmu, causality: Causality) -> Vec<(u32, f64)> {
    fmu.model_description()
        .variables
        .iter()
        .filter(|v| v.causality == causality && v.var_type == VarType::Real)
        .map(|v| {
            let start = match v.start {
                Some(Value::Real(x)) => x,
                _ => 0.0,
            };
            (v.value_reference, start)
        })
        .collect()
}

fn cycle(fmu: &Fmu, h: f64) {
    let outputs: Vec<u32> = real_refs(fmu, Causality::Output)
        .into_iter()
        .map(|(vr, _)| vr)
        .collect();
    let (inputs, input_values): (Vec<u32>, Vec<f64>) =
        real_refs(fmu, Causality::Input).into_iter().unzip();
    assert!(!outputs.is_empty(), "no Real outputs");
    let mut inst = fmu.instantiate("valgrind", false, true).unwrap();
    inst.set_debug_logging(true, &[]).unwrap();
    inst.setup_experiment(None, 0.0, Some(2.0)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut values = vec![0.0; outputs.len()];
    let steps = (CYCLE / h).round() as usize;
    for k in 0..steps {
        assert_eq!(inst.raw_set_real(&inputs, &input_values), fmi2OK);
        inst.do_step(k as f64 * h, h, true).unwrap();
        assert_eq!(inst.raw_get_real(&outputs, &mut values), fmi2OK);
        assert!(values.iter().all(|v| v.is_finite()), "step {k}: {values:?}");
    }
    // FMU state: save, run on, restore, serialize, deserialize into a second instance.
    let saved = inst.get_fmu_state().unwrap();
    let at_save = values.clone();
    for k in steps..steps + 10 {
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
    // The restored instance steps on as the original does.
    inst.do_step(steps as f64 * h, h, true).unwrap();
    other.do_step(steps as f64 * h, h, true).unwrap();
    assert_eq!(inst.raw_get_real(&outputs, &mut values), fmi2OK);
    assert_eq!(other.raw_get_real(&outputs, &mut v2), fmi2OK);
    assert_eq!(v2, values);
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
fn valgrind_full_cycle_of_every_fmu() {
    let registry = kafo_fmu::fmu::registry();
    let ids: Vec<&str> = registry.iter().map(|e| e.model_identifier).collect();
    for id in [
        "KafoOrthosis",
        "LoadSharing",
        "KneeController",
        "KneeMotor",
        "PatientGait",
    ] {
        assert!(ids.contains(&id), "{id} is not in the registry: {ids:?}");
    }
    for entry in &registry {
        let h = step_size(entry.model_identifier);
        let start = std::time::Instant::now();
        cycle(&load((entry.model_description)()), h);
        println!(
            "{}: {} steps of {h} s in {:.2} s",
            entry.model_identifier,
            (CYCLE / h).round(),
            start.elapsed().as_secs_f64()
        );
    }
}

/// The Float64 inputs (with their start values) and outputs of an FMI 3.0 description.
fn fmi3_float64(xml: &str) -> (Vec<(u32, f64)>, Vec<u32>) {
    let attr = |line: &str, name: &str| -> Option<String> {
        let at = line.find(&format!(" {name}=\""))? + name.len() + 3;
        Some(line[at..].split('"').next()?.to_string())
    };
    let (mut inputs, mut outputs) = (Vec::new(), Vec::new());
    for line in xml
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("<Float64 "))
    {
        let vr: u32 = attr(line, "valueReference").unwrap().parse().unwrap();
        match attr(line, "causality").as_deref() {
            Some("input") => inputs.push((vr, attr(line, "start").unwrap().parse().unwrap())),
            Some("output") => outputs.push(vr),
            _ => {}
        }
    }
    (inputs, outputs)
}

/// The FMI 3.0 cycle of one model through the fmi3 exports: the same steps, state round
/// trip and refused calls as [`cycle`].
fn cycle3(entry: &kafo_fmu::fmu::Entry, h: f64) {
    use kafo_fmu::fmi3::exports::*;
    use kafo_fmu::fmi3::types::*;
    use std::ptr;
    let (inputs, outputs) = fmi3_float64((entry.model_description3)());
    let (in_vr, in_v): (Vec<u32>, Vec<f64>) = inputs.into_iter().unzip();
    let token = std::ffi::CString::new((entry.token)()).unwrap();
    let new = |name| common::in_process::instantiate3(name, &token, true);
    let step = |c, t| unsafe { common::in_process::do_step3(c, t, h) };
    unsafe {
        let c = new(c"valgrind3");
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, 2.0),
            fmi3OK
        );
        assert_eq!(fmi3ExitInitializationMode(c), fmi3OK);
        let mut values = vec![0.0; outputs.len()];
        let n = outputs.len();
        let steps = (CYCLE / h).round() as usize;
        for k in 0..steps {
            let nin = in_vr.len();
            assert_eq!(
                fmi3SetFloat64(c, in_vr.as_ptr(), nin, in_v.as_ptr(), nin),
                fmi3OK
            );
            assert_eq!(step(c, k as f64 * h), fmi3OK);
            assert_eq!(
                fmi3GetFloat64(c, outputs.as_ptr(), n, values.as_mut_ptr(), n),
                fmi3OK
            );
            assert!(values.iter().all(|v| v.is_finite()), "step {k}: {values:?}");
        }
        let mut saved: fmi3FMUState = ptr::null_mut();
        assert_eq!(fmi3GetFMUState(c, &mut saved), fmi3OK);
        let mut size = 0;
        assert_eq!(fmi3SerializedFMUStateSize(c, saved, &mut size), fmi3OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi3SerializeFMUState(c, saved, bytes.as_mut_ptr(), size),
            fmi3OK
        );
        let other = new(c"valgrind3b");
        let mut restored: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(other, bytes.as_ptr(), size, &mut restored),
            fmi3OK
        );
        assert_eq!(fmi3SetFMUState(other, restored), fmi3OK);
        assert_eq!(step(c, steps as f64 * h), fmi3OK);
        assert_eq!(step(other, steps as f64 * h), fmi3OK);
        let mut v2 = vec![0.0; n];
        assert_eq!(
            fmi3GetFloat64(c, outputs.as_ptr(), n, values.as_mut_ptr(), n),
            fmi3OK
        );
        assert_eq!(
            fmi3GetFloat64(other, outputs.as_ptr(), n, v2.as_mut_ptr(), n),
            fmi3OK
        );
        assert_eq!(
            v2, values,
            "{}: the deserialized state steps on alike",
            entry.model_identifier
        );
        bytes[size / 2] ^= 0xff;
        let mut bad: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(other, bytes.as_ptr(), size, &mut bad),
            fmi3Error
        );
        // Strings handed out, a refused call, a state left for fmi3FreeInstance to free.
        let mut s = [ptr::null()];
        let _ = fmi3GetString(c, &u32::MAX, 1, s.as_mut_ptr(), 1);
        assert_eq!(fmi3EnterEventMode(c), fmi3Error);
        assert_eq!(fmi3Reset(c), fmi3OK);
        fmi3FreeInstance(c);
        fmi3FreeInstance(other);
    }
}

#[test]
fn valgrind_full_fmi3_cycle_of_every_fmu() {
    for entry in &kafo_fmu::fmu::registry() {
        let h = step_size(entry.model_identifier);
        let start = std::time::Instant::now();
        cycle3(entry, h);
        println!(
            "{} (FMI 3.0): {} steps of {h} s in {:.2} s",
            entry.model_identifier,
            (CYCLE / h).round(),
            start.elapsed().as_secs_f64()
        );
    }
}
