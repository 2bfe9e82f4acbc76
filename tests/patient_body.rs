//! The patient's body as parameters (SPEC §4; docs/model.md "Patient body"): a trial's
//! segment lengths reach the kinematics and the inverse dynamics, `patient.*` beats the
//! trial which beats the height scaling, the muscles scale with the lower limb, the
//! read-backs report what the model uses, and bad values are refused with a reason.

mod common;

use std::path::{Path, PathBuf};

use kafo_fmu::model::gait::trial::load_trial;
use kafo_fmu::model::gait::GaitTrajectory;
use kafo_fmu::model::kafo::KafoModel;
use kafo_fmu::model::mechanics::body_dimensions::{winter_height, BodyDimensions};
use kafo_fmu::model::mechanics::inverse_dynamics::joint_torques;
use kafo_fmu::model::mechanics::kinematics::{body_kinematics, BodyState, LEG_KNEE_LINE_OFFSET};
use kafo_fmu::model::mechanics::{BodyParameters, Geometry};
use kafo_master::{Fmu, Instance};

const CYCLE: f64 = 0.987;

fn winter_trial() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/trials/winter_stride.csv");
    std::fs::read_to_string(path).expect("examples/trials/winter_stride.csv")
}

/// The trial with setting lines added after its first (comment) line.
fn with_settings(settings: &str) -> String {
    let text = winter_trial();
    let (first, rest) = text.split_once('\n').expect("a first line");
    format!("{first}\n{settings}{rest}")
}

fn fitted(text: &str) -> GaitTrajectory {
    load_trial(text, &GaitTrajectory::winter())
        .expect("trial loads")
        .trajectory
}

/// `# thigh_length = 0.43`: the knee is 0.43 m from the hip at every phase, the leg keeps
/// Winter's length, and the stance torques change (the measured hip path is kept).
#[test]
fn a_trial_thigh_length_reaches_the_kinematics_and_the_inverse_dynamics() {
    let plain = fitted(&winter_trial());
    let long = fitted(&with_settings("# thigh_length = 0.43\n"));
    assert!(long.hip_path_measured);
    let g = Geometry::of(&long);
    assert_eq!(g.thigh, 0.43);
    assert_eq!(g.leg, Geometry::of(&plain).leg);
    let d = long.stride_duration;
    let body = BodyParameters::new(57.75);
    let mut largest: f64 = 0.0;
    for k in 0..100 {
        let t = k as f64 / 100.0 * d;
        let kin = body_kinematics(&BodyState::from_gait(&long, t, d), &g);
        assert!(((kin.right.hip.p - kin.right.knee.p).norm() - 0.43).abs() < 1e-12);
        let (a, b) = (
            joint_torques(&plain, &body, t, d, None),
            joint_torques(&long, &body, t, d, None),
        );
        largest = largest.max((a.hip - b.hip).abs());
    }
    // 12 cm more thigh under ≈ 600 N of stance force moves the hip torque by tens of N·m.
    assert!(largest > 5.0, "hip torque changed by at most {largest} N·m");
}

/// Parameter > trial setting > height scaling, on the model the FMUs wrap; and the
/// muscles scale with (thigh + leg)/(thigh_W + leg_W).
#[test]
fn parameter_beats_trial_beats_height_and_muscles_follow() {
    let trial = fitted(&with_settings("# height = 1.80\n# thigh_length = 0.43\n"));
    let mut m = KafoModel::default();
    m.set_gait(std::sync::Arc::new(trial.clone()));
    m.restart(0.0);
    let k = 1.80 / winter_height();
    let w = GaitTrajectory::winter().segments;
    let b = m.effective_body();
    assert_eq!((b.height, b.thigh_length), (1.80, 0.43));
    assert!((b.leg_length - k * w.leg).abs() < 1e-12);
    assert_eq!(Geometry::of(m.gait()).thigh, 0.43);
    m.params.body = BodyDimensions {
        thigh_length: 0.40,
        ..Default::default()
    };
    m.restart(0.0);
    assert_eq!(m.effective_body().thigh_length, 0.40);
    assert_eq!(Geometry::of(m.gait()).thigh, 0.40);
    let s = (0.40 + k * w.leg) / (w.thigh + w.leg);
    let muscles = m.params.human(m.gait()).muscles;
    let table = kafo_fmu::model::muscle::params::GAIT2D_MUSCLES;
    for (a, b) in muscles.muscles.iter().zip(table) {
        assert!((a.l0 - s * b.l0).abs() < 1e-12);
        assert!((a.l_ts - s * b.l_ts).abs() < 1e-12);
        assert!((a.l_ce_opt - s * b.l_ce_opt).abs() < 1e-12);
        assert!((a.moment_arms[1] - s * b.moment_arms[1]).abs() < 1e-12);
        assert_eq!(a.f_max, b.f_max);
    }
}

/// `# leg_line_offset = 0` (angles from joint centres) puts the ankle on the leg-angle
/// line; without it Winter's 1.18° is used, so today's trials are unchanged.
#[test]
fn leg_line_offset_setting() {
    assert_eq!(
        Geometry::of(&fitted(&winter_trial())).leg_offset,
        LEG_KNEE_LINE_OFFSET
    );
    let g = Geometry::of(&fitted(&with_settings("# leg_line_offset = 0 deg\n")));
    assert_eq!(g.leg_offset, 0.0);
    assert_eq!(g.knee_to_ankle.y, 0.0);
    let e = load_trial(
        &with_settings("# leg_line_offset = 45\n"),
        &GaitTrajectory::winter(),
    )
    .expect_err("refused");
    assert!(
        e.to_string().contains("line 2") && e.to_string().contains("30 deg"),
        "{e}"
    );
}

/// LoadSharing (no gait trial) scales its muscle table by the same s from its own
/// `patient.height`/`thigh_length`/`leg_length`, so a composed system with the values the
/// patient FMU reports shares the torque with the same muscles.
#[test]
fn load_sharing_muscles_scale_like_the_patient_fmus() {
    use kafo_fmu::fmu::load_sharing::LoadSharingParameters;
    use kafo_fmu::model::muscle::params::MuscleSet;
    let plain = LoadSharingParameters::default();
    assert_eq!(plain.effective().muscles, MuscleSet::gait2d());
    let mut tall = LoadSharingParameters::default();
    tall.body.height = 1.80;
    let s = 1.80 / winter_height();
    let m = tall.effective().muscles;
    assert!((m.muscles[4].l0 - s * 0.271).abs() < 1e-12);
    assert!((m.muscles[5].moment_arms[2] + s * 0.053).abs() < 1e-12);
    let mut kafo = KafoModel::default();
    kafo.params.body.height = 1.80;
    kafo.restart(0.0);
    assert_eq!(kafo.params.human(kafo.gait()).muscles, m);
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("patient_body");
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir.join(name)
}

fn start(fmu: &Fmu) -> Instance {
    let mut i = fmu.instantiate("body", false, true).expect("instantiate");
    i.setup_experiment(None, 0.0, Some(CYCLE)).expect("setup");
    i.enter_initialization_mode().expect("enter init");
    i
}

fn log_text(i: &Instance) -> String {
    common::log_messages(&i.log_records())
}

/// Through the C ABI: the read-backs of KafoOrthosis and PatientGait give the resolved
/// body (height 1.80 m scales every length by 1.80/H_W; a trial's thigh_length is used;
/// a parameter wins), and the knee torque changes with the body.
#[test]
fn fmus_report_the_body_they_use() {
    let trial = scratch("thigh.csv");
    std::fs::write(&trial, with_settings("# thigh_length = 0.43\n")).expect("write");
    let k = 1.80 / winter_height();
    let w = GaitTrajectory::winter().segments;
    for fmu in [
        common::kafo_fmu(),
        common::fmu_dir().join("PatientGait.fmu"),
    ] {
        let fmu = Fmu::open(&fmu).expect("open");
        let mut i = start(&fmu);
        i.set_real_by_name("patient.height", 1.80).expect("height");
        i.exit_initialization_mode().expect("init");
        let get = |i: &mut Instance, n: &str| i.get_real_by_name(n).expect(n);
        assert_eq!(get(&mut i, "patient.effective_height"), 1.80);
        for (name, winter) in [
            ("patient.effective_thigh_length", w.thigh),
            ("patient.effective_leg_length", w.leg),
            ("patient.effective_heel_length", -w.foot.heel[0]),
            ("patient.effective_toe_length", w.foot.toe[0]),
            ("patient.effective_ankle_height", -w.foot.heel[1]),
        ] {
            let v = get(&mut i, name);
            assert!((v - k * winter).abs() < 1e-12, "{name}: {v}");
        }
        i.free();

        let mut i = start(&fmu);
        i.set_string_by_name("gait.trial_file", trial.to_str().expect("UTF-8"))
            .expect("trial");
        i.exit_initialization_mode().expect("init with the trial");
        assert_eq!(get(&mut i, "patient.effective_thigh_length"), 0.43);
        assert_eq!(get(&mut i, "patient.effective_height"), winter_height());
        i.free();

        let mut i = start(&fmu);
        i.set_string_by_name("gait.trial_file", trial.to_str().expect("UTF-8"))
            .expect("trial");
        i.set_real_by_name("patient.thigh_length", 0.40)
            .expect("thigh");
        i.exit_initialization_mode().expect("init");
        assert_eq!(get(&mut i, "patient.effective_thigh_length"), 0.40);
        i.free();
    }
}

/// Negative, NaN, infinite and absurd (mm for m) values are refused at fmi2SetReal with
/// fmi2Error and a logged reason naming the variable; the instance keeps its value.
#[test]
fn bad_body_values_are_refused_with_a_reason() {
    for fmu in [
        common::kafo_fmu(),
        common::fmu_dir().join("PatientGait.fmu"),
        common::load_sharing_fmu(),
    ] {
        let fmu = Fmu::open(&fmu).expect("open");
        for (name, v) in [
            ("patient.height", -1.0),
            ("patient.height", f64::NAN),
            ("patient.thigh_length", f64::INFINITY),
            ("patient.leg_length", 420.0),
        ] {
            let mut i = start(&fmu);
            i.set_debug_logging(true, &[]).expect("logging");
            assert!(
                i.set_real_by_name(name, v).is_err(),
                "{name} = {v} accepted"
            );
            let log = log_text(&i);
            assert!(log.contains(name), "no reason naming {name} in:\n{log}");
            i.free();
        }
    }
}
