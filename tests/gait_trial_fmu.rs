//! `gait.trial_file` through the C ABI (the Rust master): Winter's stride exported as a
//! trial CSV and loaded back reproduces the embedded outputs within the fit tolerance
//! (0.5° RMS on the angles); a packed trial is found relative to resources/; every class
//! of bad input makes fmi2ExitInitializationMode return fmi2Error with a logged reason
//! naming line and column, and leaves the instance as it was.

mod common;

use std::path::{Path, PathBuf};

use kafo_fmu::fmi2::types::*;
use kafo_fmu::model::gait::fit::ANGLE_TOLERANCE;
use kafo_fmu::model::gait::trial::export_csv;
use kafo_fmu::model::gait::GaitTrajectory;
use kafo_fmu::model::mechanics::measured_grf::estimated_rows;
use kafo_master::{Fmu, Instance};

const CYCLE: f64 = 0.987;
const STEP: f64 = 1e-3;
const SAMPLES: usize = 200;

fn winter_csv() -> String {
    export_csv(&GaitTrajectory::winter(), SAMPLES, None, "Winter's stride").expect("export")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gait_trial_fmu");
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir.join(name)
}

fn write(name: &str, text: &str) -> PathBuf {
    let p = scratch(name);
    std::fs::write(&p, text).expect("write trial");
    p
}

fn start(fmu: &Fmu, trial: Option<&str>) -> Instance {
    let mut i = fmu.instantiate("trial", false, true).expect("instantiate");
    i.setup_experiment(None, 0.0, Some(CYCLE)).expect("setup");
    i.enter_initialization_mode().expect("enter init");
    if let Some(t) = trial {
        i.set_string_by_name("gait.trial_file", t)
            .expect("set trial");
    }
    i
}

const SIGNALS: [&str; 5] = [
    "knee.angle_ref",
    "knee.angle",
    "joint.torque[1]",
    "joint.torque[2]",
    "joint.torque[3]",
];

/// One cycle; the signals per step.
fn run(mut i: Instance) -> Vec<[f64; 5]> {
    let vrs: Vec<u32> = SIGNALS
        .iter()
        .map(|n| i.value_reference(n).expect("variable"))
        .collect();
    let mut rows = Vec::new();
    let n = (CYCLE / STEP).round() as usize;
    for k in 0..n {
        i.do_step(k as f64 * STEP, STEP, true).expect("step");
        let mut v = [0.0; 5];
        i.get_real(&vrs, &mut v).expect("get");
        rows.push(v);
    }
    i.free();
    rows
}

fn rms(a: &[[f64; 5]], b: &[[f64; 5]], j: usize) -> f64 {
    let ss: f64 = a.iter().zip(b).map(|(x, y)| (x[j] - y[j]).powi(2)).sum();
    (ss / a.len() as f64).sqrt()
}

fn log_text(i: &Instance) -> String {
    common::log_messages(&i.log_records())
}

#[test]
fn winter_stride_through_the_csv_reproduces_the_embedded_outputs() {
    let fmu = Fmu::open(common::kafo_fmu()).expect("open");
    let path = write("winter.csv", &winter_csv());
    let mut embedded = start(&fmu, None);
    embedded.exit_initialization_mode().expect("init");
    let mut trial = start(&fmu, Some(path.to_str().expect("UTF-8 path")));
    trial
        .set_debug_logging(true, &["logEvents"])
        .expect("logging");
    trial
        .exit_initialization_mode()
        .expect("init with the trial");
    let log = log_text(&trial);
    println!("{log}");
    assert!(log.contains("fit (RMS residual"), "{log}");
    let (a, b) = (run(embedded), run(trial));
    for (j, name) in SIGNALS.iter().enumerate() {
        let d = rms(&a, &b, j);
        println!("{name}: RMS difference {d:.3e}");
        if j < 2 {
            assert!(d <= ANGLE_TOLERANCE, "{name}: {d} > {ANGLE_TOLERANCE}");
        }
    }
}

#[test]
fn a_trial_packed_into_resources_is_found_by_its_relative_name_and_as_a_file_uri() {
    let dir = scratch("packed");
    let library = common::host_library();
    let entry = kafo_fmu::fmu::registry()
        .into_iter()
        .find(|e| e.model_identifier == "KafoOrthosis")
        .expect("KafoOrthosis");
    let documentation = (entry.documentation)();
    let fmu_path = kafo_master::package::write_fmu(
        &kafo_master::package::FmuContents {
            fmi3: false,
            model_identifier: entry.model_identifier,
            model_description: (entry.model_description)(),
            documentation: &documentation,
            binaries: &[(kafo_master::package::Platform::Linux64, library)],
            resources: &[("trials/winter.csv".to_string(), winter_csv().into_bytes())],
        },
        &dir,
    )
    .expect("package");
    let fmu = Fmu::open(fmu_path).expect("open");
    let mut i = start(&fmu, Some("trials/winter.csv"));
    i.exit_initialization_mode().expect("relative name");
    i.free();
    let absolute = write("uri.csv", &winter_csv());
    let uri = format!("file://{}", absolute.display());
    let mut i = start(&fmu, Some(&uri));
    i.exit_initialization_mode().expect("file: URI");
    i.free();
}

/// The trial is refused at fmi2ExitInitializationMode with fmi2Error and a reason that
/// contains `expected`; the instance's outputs are the embedded gait's, and after
/// fmi2Reset the embedded stride initializes and runs exactly as a fresh instance.
fn refused(text: Option<&str>, expected: &str) {
    let fmu = Fmu::open(common::kafo_fmu()).expect("open");
    let name = match text {
        Some(t) => write(&format!("bad-{:016x}.csv", fnv(t)), t)
            .to_string_lossy()
            .into_owned(),
        None => scratch("does-not-exist.csv").to_string_lossy().into_owned(),
    };
    let mut i = start(&fmu, Some(&name));
    let before = i.get_real_by_name("knee.angle_ref").expect("get");
    let err = i.exit_initialization_mode().expect_err("refused");
    assert_eq!(err.status(), Some(fmi2Error), "{err}");
    let log = log_text(&i);
    println!("{log}");
    assert!(
        log.contains("fmi2ExitInitializationMode: gait.trial_file") && log.contains(expected),
        "expected '{expected}' in:\n{log}"
    );
    // Unchanged: the getters (allowed in the error state) read the embedded start.
    assert_eq!(i.get_real_by_name("knee.angle_ref").expect("get"), before);
    i.reset().expect("reset");
    i.setup_experiment(None, 0.0, Some(CYCLE)).expect("setup");
    i.enter_initialization_mode().expect("enter");
    assert_eq!(i.get_string_by_name("gait.trial_file").expect("get"), "");
    i.exit_initialization_mode()
        .expect("the embedded stride after reset");
    let fresh = {
        let mut f = start(&fmu, None);
        f.exit_initialization_mode().expect("init");
        run(f)
    };
    assert_eq!(run(i), fresh);
}

fn fnv(s: &str) -> u64 {
    kafo_fmu::model::gait::fit::fnv1a64(s.as_bytes())
}

/// Winter's CSV with one line (1-based, of the data rows after the two comment lines and
/// the header) replaced.
fn with_line(line: usize, replacement: &str) -> String {
    winter_csv()
        .lines()
        .enumerate()
        .map(|(k, l)| if k + 1 == line { replacement } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn missing_file() {
    refused(None, "cannot read");
}

#[test]
fn missing_column() {
    refused(
        Some("time [s],hip [deg],ankle [deg]\n0,1,2\n0.1,1,2\n"),
        "line 1: missing column 'knee'",
    );
}

#[test]
fn duplicate_column() {
    refused(
        Some("time [s],hip [deg],knee [deg],knee [rad],ankle [deg]\n"),
        "line 1, column 4 (knee): duplicate column 'knee' (also column 3)",
    );
}

#[test]
fn unknown_unit() {
    let text = winter_csv().replace("knee [deg]", "knee [grad]");
    refused(
        Some(&text),
        "line 3, column 3 (knee): unknown unit 'grad' (accepted: deg or rad)",
    );
}

#[test]
fn non_monotonic_time() {
    // Line 10 is data row 7 (t = 6 T/200): give it the time of row 6.
    let rows: Vec<String> = winter_csv().lines().map(str::to_string).collect();
    let prev_time = rows[8].split(',').next().expect("time").to_string();
    let mut fields: Vec<&str> = rows[9].split(',').collect();
    fields[0] = &prev_time;
    let text = with_line(10, &fields.join(","));
    refused(Some(&text), "line 10, column 1 (time): time");
}

#[test]
fn too_short_time() {
    // Ten rows of the stride, and a stride_duration the rows do not cover.
    let csv = winter_csv();
    let head: Vec<&str> = csv.lines().take(13).collect();
    refused(
        Some(&head.join("\n")),
        "line 12: too short: 9 rows in the stride (lines 4-12), at least 17 needed",
    );
    let text = format!("# stride_duration = 2.0\n{}", winter_csv());
    refused(Some(&text), "too short: the stride ends at 2 s");
}

#[test]
fn nan_value() {
    let rows: Vec<String> = winter_csv().lines().map(str::to_string).collect();
    let mut fields: Vec<&str> = rows[19].split(',').collect();
    fields[2] = "NaN";
    let text = with_line(20, &fields.join(","));
    refused(
        Some(&text),
        "line 20, column 3 (knee): 'NaN' is not a finite number",
    );
}

#[test]
fn a_stride_the_fit_cannot_reproduce() {
    // The knee alternates by ±20° from row to row: no ≤ 8-harmonic series comes near.
    let rows: Vec<String> = winter_csv()
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k < 3 {
                return l.to_string();
            }
            let mut f: Vec<String> = l.split(',').map(str::to_string).collect();
            let knee: f64 = f[2].parse().expect("number");
            f[2] = format!("{}", knee + if k % 2 == 0 { 20.0 } else { -20.0 });
            f.join(",")
        })
        .collect();
    refused(
        Some(&rows.join("\n")),
        "column 3 (knee): the stride (lines 4-203) cannot be reproduced by the Fourier fit",
    );
}

#[test]
fn measured_grf_needs_hip_position() {
    refused(
        Some("time [s],hip [deg],knee [deg],ankle [deg],grf_x [N],grf_y [N],cop_x [m]\n"),
        "line 1: missing column 'hip_x'",
    );
}

#[test]
fn serialized_state_carries_the_trial() {
    let fmu = Fmu::open(common::kafo_fmu()).expect("open");
    let rows = estimated_rows(&GaitTrajectory::winter(), 57.75, SAMPLES);
    let scaled: Vec<[f64; 3]> = rows
        .iter()
        .map(|r| [r[0] * 1.1, r[1] * 1.1, r[2]])
        .collect();
    let csv = export_csv(
        &GaitTrajectory::winter(),
        SAMPLES,
        Some(&scaled),
        "GRF + 10 %",
    )
    .expect("export");
    let path = write("grf.csv", &csv);
    let mut i = start(&fmu, Some(path.to_str().expect("UTF-8")));
    i.exit_initialization_mode().expect("init");
    for k in 0..300 {
        i.do_step(k as f64 * STEP, STEP, true).expect("step");
    }
    let state = i.get_fmu_state().expect("state");
    let bytes = i.serialize_fmu_state(&state).expect("serialize");
    // Into a fresh instance without the trial: the continuation is the trial's.
    let mut other = start(&fmu, None);
    other.exit_initialization_mode().expect("init");
    let restored = other.deserialize_fmu_state(&bytes).expect("deserialize");
    other.set_fmu_state(&restored).expect("set state");
    assert_eq!(
        other.get_string_by_name("gait.trial_file").expect("get"),
        path.to_str().expect("UTF-8")
    );
    let vr = i.value_reference("joint.torque[2]").expect("vr");
    for k in 300..600 {
        i.do_step(k as f64 * STEP, STEP, true).expect("step");
        other.do_step(k as f64 * STEP, STEP, true).expect("step");
        let (mut a, mut b) = ([0.0], [0.0]);
        i.get_real(&[vr], &mut a).expect("get");
        other.get_real(&[vr], &mut b).expect("get");
        assert_eq!(a, b, "step {k}");
    }
}

/// A knee in OpenSim's sign (Winter's stride with the knee negated) is used as given, and
/// fmi2ExitInitializationMode says why it looks wrong: one record under logStatusWarning
/// (status fmi2Warning, logged without debug logging switched on), while the call returns
/// fmi2OK; the same in PatientGait. Winter's own stride logs no such warning.
#[test]
fn a_negated_knee_is_warned_under_log_status_warning_and_initialization_returns_ok() {
    let kafo = Fmu::open(common::kafo_fmu()).expect("open");
    let patient_gait =
        Fmu::open(common::fmu_dir().join("PatientGait.fmu")).expect("open PatientGait");
    let negated = common::trial_text::negate_knee(&winter_csv());
    for (fmu, name, text, warned) in [
        (&kafo, "negated.csv", negated.clone(), true),
        (&kafo, "plain.csv", winter_csv(), false),
        (&patient_gait, "negated.csv", negated, true),
    ] {
        let path = write(name, &text);
        let mut i = start(fmu, Some(path.to_str().expect("UTF-8")));
        let status = i.exit_initialization_mode().expect("initialized");
        assert_eq!(status, kafo_master::Status::Ok, "{name}");
        let warnings: Vec<_> = i
            .log_records()
            .iter()
            .filter(|r| r.category == "logStatusWarning")
            .cloned()
            .collect();
        println!("{name}: {warnings:?}");
        if warned {
            assert_eq!(warnings.len(), 1, "{warnings:?}");
            let r = &warnings[0];
            assert_eq!(r.status, fmi2Warning);
            assert!(
                r.message
                    .starts_with("fmi2ExitInitializationMode: gait.trial_file ")
                    && r.message.contains(
                        "warning: lines 4-203, column 3 (knee): the knee is below -5 deg"
                    )
                    && r.message.contains("looks like a negated knee"),
                "{}",
                r.message
            );
        } else {
            assert!(warnings.is_empty(), "{warnings:?}");
        }
        i.free();
    }
}

#[test]
fn crlf_line_endings_and_a_bom_keep_the_line_numbers() {
    let rows: Vec<String> = winter_csv().lines().map(str::to_string).collect();
    let mut fields: Vec<&str> = rows[19].split(',').collect();
    fields[2] = "NaN";
    let text = format!(
        "\u{feff}{}",
        with_line(20, &fields.join(",")).replace('\n', "\r\n")
    );
    refused(
        Some(&text),
        "line 20, column 3 (knee): 'NaN' is not a finite number",
    );
}
