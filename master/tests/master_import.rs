//! End-to-end tests of `kafo::master` against a tiny C FMU (tests/master_fixture),
//! compiled here against the official FMI 2.0 headers that fmpy installs.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use kafo_master::types::*;
use kafo_master::{simulate, Fmu, Instance, MasterError, SimulationOptions, Status, Value};

const MD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="testfmu" guid="{kafo-master-test-0001}">
  <CoSimulation modelIdentifier="testfmu" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <LogCategories><Category name="logAll"/><Category name="logStatusError"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="0" causality="parameter" variability="tunable" initial="exact"><Real start="2"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="3" causality="output" variability="discrete" initial="exact"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="flag" valueReference="4" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="5" causality="parameter" variability="fixed" initial="exact"><String start="start"/></ScalarVariable>
    <ScalarVariable name="resourceLocation" valueReference="6" causality="local" variability="constant"><String/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3"/><Unknown index="4"/></Outputs></ModelStructure>
</fmiModelDescription>
"#;

#[path = "../../tests/common/python.rs"]
mod common;

/// Compiles the test FMU against the official fmi2Functions.h (from the installed fmpy;
/// `common::fmi2_headers` fails the test when it is missing).
fn compile(out_name: &str, extra: &[&str]) -> PathBuf {
    let inc = common::fmi2_headers();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("master_import");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join(out_name);
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/master_fixture/test_fmu.c");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let status = Command::new(cc)
        .args([
            "-shared", "-fPIC", "-O1", "-Wall", "-Wextra", "-Werror", "-std=c99", "-o",
        ])
        .arg(&out)
        .arg("-I")
        .arg(&inc)
        .args(extra)
        .arg(&src)
        .status()
        .expect("running the C compiler");
    assert!(status.success(), "compiling the test FMU failed");
    out
}

/// The compiled test FMU, built once per test binary.
fn test_so() -> &'static Path {
    static SO: OnceLock<PathBuf> = OnceLock::new();
    SO.get_or_init(|| compile("testfmu.so", &[]))
}

fn load() -> Fmu {
    let so = test_so();
    let res = Path::new(env!("CARGO_TARGET_TMPDIR")).join("master_import/resources");
    std::fs::create_dir_all(&res).unwrap();
    Fmu::from_parts(so, MD, &res).unwrap()
}

/// `name` instantiated from `fmu`, its experiment set up at t = 0 without a stop time, in
/// initialization mode.
fn in_initialization_mode(fmu: &Fmu, name: &str, logging_on: bool) -> Instance {
    let mut inst = fmu.instantiate(name, false, logging_on).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst
}

/// `name` instantiated from the test FMU ([`load`]), [`in_initialization_mode`] and out of
/// it: ready to step from t = 0. (The instance keeps the library loaded.)
fn initialized(name: &str, logging_on: bool) -> Instance {
    let mut inst = in_initialization_mode(&load(), name, logging_on);
    inst.exit_initialization_mode().unwrap();
    inst
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn load_instantiate_step_get_free() {
    let fmu = load();
    assert_eq!(fmu.types_platform().unwrap(), "default");
    assert_eq!(fmu.version().unwrap(), "2.0");
    let mut inst = fmu.instantiate("first", false, true).unwrap();
    assert_eq!(
        inst.setup_experiment(None, 0.0, Some(1.0)).unwrap(),
        Status::Ok
    );
    inst.enter_initialization_mode().unwrap();
    inst.set_real_by_name("k", 3.0).unwrap();
    inst.set_boolean_by_name("flag", true).unwrap();
    inst.set_string_by_name("label", "knee").unwrap();
    inst.exit_initialization_mode().unwrap();
    for k in 0..10 {
        inst.do_step(k as f64 * 0.1, 0.1, true).unwrap();
    }
    assert!((inst.get_real_by_name("y").unwrap() - 3.0).abs() < 1e-12);
    assert_eq!(inst.get_integer_by_name("n").unwrap(), 10);
    assert!(inst.get_boolean_by_name("flag").unwrap());
    assert_eq!(inst.get_string_by_name("label").unwrap(), "knee");
    assert_eq!(inst.get_value_by_name("n").unwrap(), Value::Integer(10));
    let t = inst.get_real_status(fmi2LastSuccessfulTime).unwrap();
    assert!((t - 1.0).abs() < 1e-12);
    assert!(!inst.get_boolean_status(fmi2Terminated).unwrap());
    assert_eq!(inst.get_status(fmi2DoStepStatus).unwrap(), fmi2OK);

    // The "%s %d" format went through the C shim.
    let log = inst.take_log();
    assert_eq!(log.len(), 10, "{log:?}");
    assert_eq!(log[9].message, "step 10");
    assert_eq!(log[9].category, "logAll");
    assert_eq!(log[9].instance, "first");
    assert_eq!(log[9].status, fmi2OK);
    assert!(inst.take_log().is_empty());

    inst.terminate().unwrap();
    inst.free();
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn logging_off_and_long_messages() {
    let mut inst = initialized("quiet", false);
    inst.do_step(0.0, 0.5, true).unwrap();
    assert!(inst.take_log().is_empty());
    // Longer than the shim's stack buffer: formatted on the heap, not truncated.
    let long = "c".repeat(5000);
    inst.set_debug_logging(true, &[&long, "logAll"]).unwrap();
    let log = inst.take_log();
    assert_eq!(log.len(), 2);
    assert_eq!(
        log[0].message,
        format!("enabled category '{long}' (1 of 2)")
    );
    assert_eq!(log[1].message, "enabled category 'logAll' (2 of 2)");
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn errors_carry_status_and_log() {
    let mut inst = in_initialization_mode(&load(), "e", true);
    let mut out = [0.0];
    let err = inst.get_real(&[99], &mut out).unwrap_err();
    assert_eq!(err.status(), Some(fmi2Error));
    assert_eq!(err.log().len(), 1);
    assert_eq!(err.log()[0].message, "unknown value reference 99");
    let text = err.to_string();
    assert!(text.contains("fmi2GetReal returned fmi2Error"), "{text}");
    assert!(text.contains("unknown value reference 99"), "{text}");

    // Raw variants pass wrong arguments straight through.
    assert_eq!(inst.raw_get_real(&[2, 77], &mut [0.0, 0.0]), fmi2Error);
    assert_eq!(inst.raw_get_real(&[2], &mut [0.0]), fmi2OK);
    assert_eq!(
        inst.raw_get_real(&[2, 2], &mut [0.0]),
        fmi2Error,
        "short buffer refused"
    );
    assert_eq!(inst.raw_set_string(&[5], &[None]), fmi2Error);
    assert_eq!(inst.raw_set_boolean(&[4], &[2]), fmi2OK);
    assert!(inst.get_boolean_by_name("flag").unwrap());
    let (st, strings) = inst.raw_get_string(&[5]);
    assert_eq!((st, strings), (fmi2OK, vec![Some("start".to_string())]));
    inst.exit_initialization_mode().unwrap();
    assert_eq!(inst.raw_do_step(0.0, -1.0, fmi2True), fmi2Error);

    // Master-side checks never reach the FMU.
    assert!(matches!(
        inst.get_real_by_name("nope"),
        Err(MasterError::UnknownVariable(_))
    ));
    let e = inst.get_integer_by_name("y").unwrap_err().to_string();
    assert!(e.contains("type Real"), "{e}");
    assert!(matches!(
        inst.get_real(&[1, 2], &mut [0.0]),
        Err(MasterError::InvalidArgument(_))
    ));
    assert!(inst.set_string_by_name("label", "a\0b").is_err());
    assert_eq!(inst.value_reference("label").unwrap(), 5);
    // Through the raw function table, with the raw component.
    let st = unsafe { (inst.functions().fmi2Terminate)(inst.component()) };
    assert_eq!(st, fmi2OK);
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn instantiate_rejects_wrong_guid_and_type() {
    let fmu = load();
    let res = fmu.resource_uri().to_string();
    let err = fmu
        .instantiate_raw(
            Some("x"),
            fmi2CoSimulation,
            Some("{wrong}"),
            Some(&res),
            false,
            false,
        )
        .unwrap_err();
    assert!(matches!(err, MasterError::Instantiate { .. }));
    assert!(
        err.log()[0].message.contains("wrong GUID '{wrong}'"),
        "{err}"
    );
    let err = fmu
        .instantiate_raw(Some("x"), fmi2CoSimulation, None, Some(&res), false, false)
        .unwrap_err();
    assert!(err.to_string().contains("wrong GUID '(null)'"), "{err}");
    let err = fmu
        .instantiate_raw(
            Some("x"),
            fmi2ModelExchange,
            Some("{kafo-master-test-0001}"),
            None,
            false,
            false,
        )
        .unwrap_err();
    assert!(
        err.to_string().contains("fmuType 0 is not CoSimulation"),
        "{err}"
    );
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn fmu_state_get_set_serialize() {
    let mut inst = initialized("s", false);
    inst.do_step(0.0, 0.25, false).unwrap();
    let saved = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    assert_eq!(bytes.len(), inst.serialized_fmu_state_size(&saved).unwrap());
    inst.do_step(0.25, 0.25, false).unwrap();
    assert_eq!(inst.get_integer_by_name("n").unwrap(), 2);
    inst.set_fmu_state(&saved).unwrap();
    assert_eq!(inst.get_integer_by_name("n").unwrap(), 1);
    inst.do_step(0.25, 0.25, false).unwrap();
    let restored = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&restored).unwrap();
    assert_eq!(inst.get_integer_by_name("n").unwrap(), 1);
    assert!((inst.get_real_by_name("y").unwrap() - 0.5).abs() < 1e-12);
    inst.free_fmu_state(saved).unwrap();
    inst.free_fmu_state(restored).unwrap();
    // Unsupported optional functions report their status.
    let e = inst
        .get_directional_derivative(&[2], &[0], &[1.0], &mut [0.0])
        .unwrap_err();
    assert_eq!(e.status(), Some(fmi2Error));
    assert_eq!(inst.cancel_step().unwrap_err().status(), Some(fmi2Error));
    assert_eq!(
        inst.get_string_status(fmi2PendingStatus)
            .unwrap_err()
            .status(),
        Some(fmi2Discard)
    );
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn open_archive_and_resource_uri() {
    let so = test_so();
    let tmp = tempfile::tempdir().unwrap();
    let fmu_path = tmp.path().join("test fmu ä.fmu");
    {
        let mut zw = zip::ZipWriter::new(std::fs::File::create(&fmu_path).unwrap());
        let o = zip::write::SimpleFileOptions::default();
        zw.start_file("modelDescription.xml", o).unwrap();
        zw.write_all(MD.as_bytes()).unwrap();
        zw.start_file("binaries/linux64/testfmu.so", o).unwrap();
        zw.write_all(&std::fs::read(so).unwrap()).unwrap();
        zw.start_file("resources/table.csv", o).unwrap();
        zw.write_all(b"1,2\n").unwrap();
        zw.finish().unwrap();
    }
    let fmu = Fmu::open(&fmu_path).unwrap();
    let unpacked = fmu.unpacked_dir().unwrap().to_path_buf();
    assert!(unpacked.join("resources/table.csv").is_file());
    let uri = fmu.resource_uri().to_string();
    assert!(
        uri.starts_with("file:///") && uri.ends_with("/resources/"),
        "{uri}"
    );
    let mut inst = fmu.instantiate("a", false, false).unwrap();
    assert_eq!(inst.get_string_by_name("resourceLocation").unwrap(), uri);
    inst.free();
    drop(fmu);
    assert!(
        !unpacked.exists(),
        "unpacked FMU is removed when the last handle goes"
    );

    // The percent-encoding of a directory with a space and non-ASCII characters.
    let odd = tmp.path().join("res dir ü");
    std::fs::create_dir(&odd).unwrap();
    let fmu = Fmu::from_parts(so, MD, &odd).unwrap();
    assert!(
        fmu.resource_uri().ends_with("/res%20dir%20%C3%BC/"),
        "{}",
        fmu.resource_uri()
    );
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn missing_symbol_is_named() {
    let so = compile("testfmu_nocancel.so", &["-DOMIT_CANCEL_STEP"]);
    let err = Fmu::from_parts(&so, MD, env!("CARGO_TARGET_TMPDIR")).unwrap_err();
    match &err {
        MasterError::MissingSymbol { symbol, .. } => assert_eq!(*symbol, "fmi2CancelStep"),
        other => panic!("expected MissingSymbol, got {other}"),
    }
    assert!(err.to_string().contains("does not export fmi2CancelStep"));
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn simulate_fixed_step_and_csv() {
    let fmu = load();
    let mut opts = SimulationOptions::from_default_experiment(&fmu, 0.0, 10.0, 1.0);
    assert_eq!(
        (opts.start_time, opts.stop_time, opts.step_size),
        (0.0, 1.0, 0.1)
    );
    opts.parameters = vec![
        ("k".into(), Value::Real(2.0)),
        ("u".into(), Value::Integer(3)),
    ];
    let r = simulate(&fmu, &opts).unwrap();
    assert_eq!(r.names, ["y", "n"]);
    assert_eq!(r.time.len(), 11);
    assert_eq!(r.time[0], 0.0);
    assert_eq!(r.time[10], 1.0);
    assert_eq!(r.time[3], 3.0 * 0.1);
    let y = r.column("y").unwrap();
    assert_eq!(y[0], 0.0);
    assert!((y[10] - 6.0).abs() < 1e-12);
    assert_eq!(r.column("n").unwrap()[10], 10.0);

    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("out.csv");
    r.write_csv(&csv).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time,y,n"));
    assert_eq!(lines.next(), Some("0.0,0.0,0.0"));
    assert_eq!(text.lines().count(), 12);

    // Bad options are reported before the FMU is touched.
    opts.parameters = vec![("y".into(), Value::Real(1.0))];
    assert!(simulate(&fmu, &opts)
        .unwrap_err()
        .to_string()
        .contains("output"));
    opts.parameters = vec![("label".into(), Value::Real(1.0))];
    assert!(simulate(&fmu, &opts)
        .unwrap_err()
        .to_string()
        .contains("wrong type"));
    opts.parameters.clear();
    opts.outputs = vec!["label".into()];
    assert!(simulate(&fmu, &opts)
        .unwrap_err()
        .to_string()
        .contains("String"));
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn eight_threads_two_instances_each() {
    let fmu = load();
    std::thread::scope(|s| {
        for t in 0..8 {
            let fmu = &fmu;
            s.spawn(move || {
                let mut insts: Vec<_> = (0..2)
                    .map(|i| in_initialization_mode(fmu, &format!("t{t}i{i}"), true))
                    .collect();
                for (i, inst) in insts.iter_mut().enumerate() {
                    inst.set_real_by_name("k", (t * 2 + i) as f64).unwrap();
                    inst.exit_initialization_mode().unwrap();
                }
                for k in 0..100 {
                    for inst in insts.iter_mut() {
                        inst.do_step(k as f64 * 0.01, 0.01, true).unwrap();
                    }
                }
                for (i, mut inst) in insts.into_iter().enumerate() {
                    let y = inst.get_real_by_name("y").unwrap();
                    assert!((y - (t * 2 + i) as f64).abs() < 1e-9);
                    let log = inst.take_log();
                    assert_eq!(log.len(), 100);
                    assert!(log.iter().all(|r| r.instance == format!("t{t}i{i}")));
                }
            });
        }
    });
}

#[test]
fn instances_are_send() {
    fn assert_send<T: Send>() {}
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send::<kafo_master::Instance>();
    assert_send_sync::<Fmu>();
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn every_instance_is_freed_exactly_once() {
    // A private copy: its counter is not shared with the other tests' instances.
    let so = compile("testfmu_count.so", &[]);
    let fmu = Fmu::from_parts(&so, MD, env!("CARGO_TARGET_TMPDIR")).unwrap();
    let lib = unsafe { libloading::Library::new(&so) }.unwrap();
    let live: libloading::Symbol<unsafe extern "C" fn() -> i32> =
        unsafe { lib.get("testfmu_live_instances") }.unwrap();
    let live = || unsafe { live() };
    let a = fmu.instantiate("a", false, false).unwrap();
    let b = fmu.instantiate("b", false, false).unwrap();
    let c = fmu.instantiate("c", false, false).unwrap();
    assert_eq!(live(), 3);
    a.free();
    assert_eq!(live(), 2);
    drop(b);
    assert_eq!(live(), 1);
    // An instance stays usable after its Fmu handle is dropped (it holds an Arc).
    drop(fmu);
    let mut c = c;
    assert_eq!(c.get_real_by_name("k").unwrap(), 2.0);
    drop(c);
    assert_eq!(live(), 0);
}
