//! The FMI 3.0 archives through the project's master (kafo-master's `Fmu3`) and through
//! rust-fmi's `fmi` crate, against the FMI 2.0 archives of the same build: every output
//! bit for bit over a default cycle of each FMU and over the three paper patients, the
//! same `kafo simulate` CSV, the FMU-state round trip, and the refusals of a wrong token
//! or of event mode.

#[path = "../../tests/common/mod.rs"]
mod common;
mod shared;

use std::path::{Path, PathBuf};
use std::process::Command;

use kafo::study::report::record_cycle;
use kafo::study::StudyPatient;
use kafo_fmu::model::patient::PRESETS;
use kafo_master::{
    simulate, AnyFmu, CoSimInstance, FmiVersion, Fmu, Fmu3, MasterError, SimulationOptions,
    SimulationResult,
};

const MODELS: [&str; 5] = [
    "KafoOrthosis",
    "LoadSharing",
    "KneeController",
    "KneeMotor",
    "PatientGait",
];

/// One gait cycle at the 1 ms communication step.
const CYCLE: f64 = 0.987;
const STEP: f64 = 1e-3;

fn fmi2_fmu(model: &str) -> PathBuf {
    common::fmu_dir().join(format!("{model}.fmu"))
}

fn fmi3_fmu(model: &str) -> PathBuf {
    common::fmi3_fmu_dir().join(format!("{model}.fmu"))
}

/// Every column and every time bit for bit (NaN equal to NaN of the same bits); returns
/// the number of values compared.
fn assert_bit_identical(what: &str, a: &SimulationResult, b: &SimulationResult) -> usize {
    assert_eq!(a.names, b.names, "{what}: recorded variables");
    assert_eq!(a.time.len(), b.time.len(), "{what}: samples");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.time), bits(&b.time), "{what}: time");
    let mut n = 0;
    for (k, name) in a.names.iter().enumerate() {
        let (x, y) = (&a.columns[k], &b.columns[k]);
        if let Some(i) = (0..x.len()).find(|&i| x[i].to_bits() != y[i].to_bits()) {
            panic!(
                "{what}: {name} differs first at t = {}: FMI 2.0 {:?}, FMI 3.0 {:?}",
                a.time[i], x[i], y[i]
            );
        }
        n += x.len();
    }
    n
}

#[test]
fn every_fmi3_fmu_matches_its_fmi2_twin_bit_for_bit_over_a_cycle() {
    let mut total = 0;
    for model in MODELS {
        let fmu2 = Fmu::open(fmi2_fmu(model)).unwrap();
        let fmu3 = Fmu3::open(fmi3_fmu(model)).unwrap();
        let md2 = fmu2.model_description();
        let md3 = fmu3.model_description();
        assert_eq!(md3.version, FmiVersion::Fmi3);
        // The same names and value references, so a user can switch versions.
        for v in &md2.variables {
            let w = md3
                .variable(&v.name)
                .unwrap_or_else(|| panic!("{model}: FMI 3.0 lacks {}", v.name));
            assert_eq!(
                (w.value_reference, w.var_type, w.causality),
                (v.value_reference, v.var_type, v.causality),
                "{model}: {}",
                v.name
            );
        }
        let opts = SimulationOptions::from_default_experiment(&fmu2, 0.0, CYCLE, STEP);
        let (a, b) = (
            simulate(&fmu2, &opts).unwrap(),
            simulate(&fmu3, &opts).unwrap(),
        );
        assert!(
            a.time.len() > 1 && !a.names.is_empty(),
            "{model}: a real run"
        );
        let n = assert_bit_identical(model, &a, &b);
        println!(
            "{model}: {} outputs × {} samples to {} s bit-identical",
            a.names.len(),
            a.time.len(),
            opts.stop_time
        );
        total += n;
    }
    println!("all five FMUs: {total} values bit-identical between FMI 2.0 and FMI 3.0");
}

#[test]
fn fmi3_kafo_orthosis_matches_fmi2_for_the_three_paper_patients() {
    let fmu2 = Fmu::open(fmi2_fmu("KafoOrthosis")).unwrap();
    let fmu3 = Fmu3::open(fmi3_fmu("KafoOrthosis")).unwrap();
    for p in &PRESETS {
        let patient = StudyPatient::from_preset(p);
        let a = record_cycle(&fmu2, &patient, p.kp, p.ki, CYCLE).unwrap();
        let b = record_cycle(&fmu3, &patient, p.kp, p.ki, CYCLE).unwrap();
        let n = assert_bit_identical(p.name, &a, &b);
        let mise = *b.column("metrics.mise").unwrap().last().unwrap();
        assert!(mise.is_finite() && mise > 0.0, "{}: MISE {mise}", p.name);
        println!("{}: {n} values bit-identical, MISE {mise:e} rad²", p.name);
    }
}

/// A fresh scratch directory under the target's temporary directory.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("fmi3-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

fn kafo_simulate(fmu: &Path, out: &Path) {
    shared::run_ok(
        &format!("kafo simulate --fmu {}", fmu.display()),
        Command::new(env!("CARGO_BIN_EXE_kafo"))
            .arg("simulate")
            .arg("--fmu")
            .arg(fmu)
            .args(["--stop-time", "0.987", "--step", "0.001"])
            .args(["--set", "controller.kp=40", "--set", "controller.ki=45"])
            .arg("--out")
            .arg(out),
    );
}

#[test]
fn kafo_simulate_writes_the_same_csv_for_both_fmi_versions() {
    let dir = scratch("simulate");
    let (a, b) = (dir.join("fmi2.csv"), dir.join("fmi3.csv"));
    kafo_simulate(&fmi2_fmu("KafoOrthosis"), &a);
    kafo_simulate(&fmi3_fmu("KafoOrthosis"), &b);
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(a.len() > 100_000, "{} bytes", a.len());
    assert!(a == b, "the FMI 3.0 CSV differs from the FMI 2.0 one");
    println!("kafo simulate: {} identical bytes", a.len());
}

#[test]
fn the_version_is_detected_and_a_wrong_one_is_refused_clearly() {
    assert!(matches!(
        AnyFmu::open(fmi3_fmu("KneeMotor")).unwrap(),
        AnyFmu::Fmi3(_)
    ));
    assert!(matches!(
        AnyFmu::open(fmi2_fmu("KneeMotor")).unwrap(),
        AnyFmu::Fmi2(_)
    ));
    let e = Fmu::open(fmi3_fmu("KneeMotor")).unwrap_err().to_string();
    assert!(e.contains("not 2.x") && e.contains("Fmu3"), "{e}");
    let e = Fmu3::open(fmi2_fmu("KneeMotor")).unwrap_err().to_string();
    assert!(e.contains("not 3.x") && e.contains("AnyFmu"), "{e}");
}

#[test]
fn a_wrong_token_and_event_mode_are_refused_with_a_logged_reason() {
    let fmu = Fmu3::open(fmi3_fmu("KneeController")).unwrap();
    let token = fmu.model_description().guid.clone();
    let res = fmu.resource_path().to_owned();
    let refused = |e: MasterError| {
        assert!(
            matches!(
                e,
                MasterError::Instantiate {
                    function: "fmi3InstantiateCoSimulation",
                    ..
                }
            ),
            "{e}"
        );
        assert!(!e.log().is_empty(), "no reason logged: {e}");
        e.to_string()
    };
    let e = fmu
        .instantiate_raw(
            Some("k"),
            Some("{not-the-token}"),
            Some(&res),
            false,
            true,
            false,
            false,
        )
        .unwrap_err();
    println!("wrong token: {}", refused(e));
    let e = fmu
        .instantiate_raw(
            Some("k"),
            Some(&token),
            Some(&res),
            false,
            true,
            true,
            false,
        )
        .unwrap_err();
    println!("event mode: {}", refused(e));
    // The right arguments instantiate.
    fmu.instantiate("k", false, false).unwrap().free();
}

#[test]
fn fmi3_state_round_trip_and_reset_repeat_the_run_exactly() {
    let fmu = Fmu3::open(fmi3_fmu("KafoOrthosis")).unwrap();
    let mut inst = fmu.instantiate("kafo", false, false).unwrap();
    let outputs: Vec<u32> = fmu
        .model_description()
        .outputs()
        .filter(|v| v.var_type == kafo_master::VarType::Real)
        .map(|v| v.value_reference)
        .collect();
    let read = |inst: &mut kafo_master::Instance3| {
        let mut v = vec![0.0; outputs.len()];
        inst.get_float64(&outputs, &mut v).unwrap();
        v.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    };
    inst.enter_initialization_mode(None, 0.0, Some(CYCLE))
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    let at_start = read(&mut inst);
    let run = |inst: &mut kafo_master::Instance3, from: usize, to: usize| {
        for k in from..to {
            let t = k as f64 * STEP;
            let r = inst.do_step(t, STEP, false).unwrap();
            assert!(!r.early_return && !r.event_handling_needed && !r.terminate_simulation);
            assert_eq!(
                r.last_successful_time,
                t + STEP,
                "lastSuccessfulTime at t = {t}"
            );
        }
    };
    run(&mut inst, 0, 300);
    let state = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&state).unwrap();
    run(&mut inst, 300, 400);
    let after = read(&mut inst);
    // Back to t = 0.3 from the serialized bytes, and the same 100 steps again.
    let restored = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&restored).unwrap();
    run(&mut inst, 300, 400);
    assert_eq!(read(&mut inst), after, "outputs after the state round trip");
    inst.free_fmu_state(restored).unwrap();
    inst.free_fmu_state(state).unwrap();
    // fmi3Reset: a new run from t = 0 gives the first outputs again.
    inst.terminate().unwrap();
    inst.reset().unwrap();
    inst.enter_initialization_mode(None, 0.0, Some(CYCLE))
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(read(&mut inst), at_start, "outputs after fmi3Reset");
    // The by-name helpers shared with FMI 2.0.
    let kp = inst.get_real_by_name("controller.kp").unwrap();
    assert!(kp.is_finite());
    inst.free();
    println!("state: {} serialized bytes", bytes.len());
}

/// rust-fmi's importer (master/rust-fmi-check, outside the workspace) built with this
/// cargo into this target directory.
fn rust_fmi_check() -> PathBuf {
    let root = common::workspace_root();
    let target = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("rust-fmi-check");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .args(["build", "--release", "--locked", "--manifest-path"])
        .arg(root.join("master/rust-fmi-check/Cargo.toml"))
        .arg("--target-dir")
        .arg(&target)
        .status()
        .unwrap_or_else(|e| panic!("cannot run {cargo}: {e}"));
    assert!(
        status.success(),
        "building master/rust-fmi-check failed ({status}); fmi-sys needs libclang \
         (Debian: apt install libclang-dev; or LIBCLANG_PATH, with BINDGEN_EXTRA_CLANG_ARGS \
         = -I<dir of stddef.h> if that libclang has no headers)"
    );
    target.join("release/kafo-rust-fmi-check")
}

#[test]
#[ignore = "needs libclang to build rust-fmi (fmi-sys runs bindgen; Debian libclang-dev)"]
fn rust_fmi_steps_kafo_orthosis_and_load_sharing_like_the_project_master() {
    let check = rust_fmi_check();
    let dir = scratch("rust-fmi");
    for model in ["KafoOrthosis", "LoadSharing"] {
        let path = fmi3_fmu(model);
        let out = dir.join(format!("{model}.rust-fmi.csv"));
        shared::run_ok(
            &format!("rust-fmi on {model}"),
            Command::new(&check)
                .arg(&path)
                .arg(CYCLE.to_string())
                .arg(STEP.to_string())
                .arg(&out),
        );
        let fmu = Fmu3::open(&path).unwrap();
        let opts = SimulationOptions {
            start_time: 0.0,
            stop_time: CYCLE,
            step_size: STEP,
            parameters: Vec::new(),
            outputs: Vec::new(),
            logging_on: false,
        };
        let ours = simulate(&fmu, &opts).unwrap();
        let mut text = Vec::new();
        ours.write_csv_to(&mut text).unwrap();
        let theirs = std::fs::read(&out).unwrap();
        // Shortest round-trip decimal form: equal text is equal bits.
        assert!(ours.time.len() == 988 && !ours.names.is_empty());
        assert!(
            text == theirs,
            "{model}: rust-fmi's outputs differ from kafo-master's FMI 3.0 run"
        );
        println!(
            "{model}: rust-fmi and kafo-master agree bit for bit ({} outputs × {} samples)",
            ours.names.len(),
            ours.time.len()
        );
    }
}
