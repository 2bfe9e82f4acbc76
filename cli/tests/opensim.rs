//! `kafo import-opensim` on OpenSim's subject01 walking trial
//! (`../shared/data/opensim-subject01` or `$KAFO_DATA_DIR/opensim-subject01`; SOURCES.md
//! there), and the converted trial's net joint moments against OpenSim's published inverse
//! dynamics (docs/validation.md, "OpenSim subject01").
//!
//! The data are not in the repository: the tests that read them are `#[ignore]`d with the
//! reason (plain `cargo test` counts them as ignored); the test command runs them with
//! `--include-ignored`, and they fail when the data are missing (as tests/gait.rs does).

#[path = "../../tests/common/mod.rs"]
mod common;
mod shared;

use std::path::{Path, PathBuf};

use kafo::opensim::function::{CubicSpline, SplineEnds};
use kafo::opensim::validation::{compare, plot_svg, Comparison};
use kafo::opensim::{import, ImportOpensimArgs, Imported};

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The subject01 data; fails `test` when they are missing.
fn data_dir(test: &str) -> PathBuf {
    // $KAFO_DATA_DIR/opensim-subject01, else the workspace's ../shared/data.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data");
    let d = std::env::var_os("KAFO_DATA_DIR")
        .map(PathBuf::from)
        .unwrap_or(root)
        .join("opensim-subject01");
    assert!(
        d.join("subject01.osim").is_file(),
        "{test}: {} not found (the OpenSim subject01 data are required)",
        d.display()
    );
    d
}

fn args(d: &Path, no_grf: bool) -> ImportOpensimArgs {
    ImportOpensimArgs {
        model: d.join("subject01.osim"),
        ik: d.join("subject01_walk_IK.mot"),
        grf: d.join("subject01_walk_grf.mot"),
        external_loads: Some(d.join("subject01_walk_grf.xml")),
        right_plate: None,
        height: Some(1.803),
        no_grf,
        out: PathBuf::from("unused.csv"),
    }
}

/// Imports with one input file replaced by `text` (written to `tmp/name` and put into the
/// arguments by `put`) and asserts that the error starts with that file's path and then
/// `after_path`; returns the error.
fn assert_import_error(
    d: &Path,
    tmp: &Path,
    (name, text): (&str, String),
    put: fn(&mut ImportOpensimArgs, PathBuf),
    after_path: &str,
) -> String {
    let p = tmp.join(name);
    std::fs::write(&p, text).unwrap();
    let mut a = args(d, false);
    put(&mut a, p.clone());
    let e = import(&a).unwrap_err();
    assert!(
        e.starts_with(&format!("{}: {after_path}", p.display())),
        "{e}"
    );
    e
}

fn subject01(test: &str) -> (PathBuf, Imported) {
    let d = data_dir(test);
    let imported = import(&args(&d, false)).expect("import subject01");
    (d, imported)
}

/// The events are SOURCES.md's (20 N, interpolated) within 1 ms; the body mass is the sum
/// of the model's bodies; the lengths are the model's offsets evaluated independently
/// here: the leg is the tibia → talus offset (0.425065 m), the thigh the femur → tibia
/// translation (its SimmSpline × 1.14724) at the stride's knee angles.
#[test]
#[ignore = "needs ../shared/data/opensim-subject01 (the test command runs it)"]
// The knots are the .osim's printed values, not fractions of π.
#[allow(clippy::approx_constant)]
fn subject01_events_body_and_lengths() {
    let (d, im) = subject01("subject01_events_body_and_lengths");
    let e = im.events;
    for (got, want) in [
        (e.toe_off, 0.16481),
        (e.heel_contact, 0.61818),
        (e.next_toe_off, 1.40865),
    ] {
        assert!(
            (got - want).abs() < 1e-3,
            "event {got} vs SOURCES.md {want}"
        );
    }
    assert!((im.body_mass - 72.6).abs() < 1e-3, "{}", im.body_mass);
    assert!((im.leg_length - 0.425065).abs() < 1e-3, "{}", im.leg_length);
    // The femur → tibia translation: the knee's two SimmSplines, scaled, over the stride's
    // knee angles (mean of the norm), independent of the model reader.
    let tx = CubicSpline::new(
        vec![
            -2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344,
            0.337395, 0.490178, 1.52146, 2.0944,
        ],
        vec![
            -0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435,
            -0.005574, -0.005435, -0.00525,
        ],
        SplineEnds::Simm,
    )
    .unwrap();
    let ty = CubicSpline::new(
        vec![
            -2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944,
        ],
        vec![
            -0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396,
        ],
        SplineEnds::Simm,
    )
    .unwrap();
    let stride: Vec<_> = im
        .rows
        .iter()
        .filter(|r| r.time >= e.toe_off && r.time < e.next_toe_off)
        .collect();
    let thigh = stride
        .iter()
        .map(|r| {
            let q = -r.opensim[1];
            1.14724 * tx.eval(q).hypot(ty.eval(q))
        })
        .sum::<f64>()
        / stride.len() as f64;
    assert!(
        (im.thigh_length - thigh).abs() < 1e-3,
        "thigh {} vs {thigh}",
        im.thigh_length
    );
    // The trial carries them as settings (parsed back by the project's parser).
    let fit = kafo_fmu::model::gait::trial::load_trial(
        &im.csv,
        &kafo_fmu::model::gait::GaitTrajectory::winter(),
    )
    .expect("fit");
    let body = fit.trajectory.body;
    assert_eq!(body.height, Some(1.803));
    assert!((body.body_mass.unwrap() - 72.6).abs() < 1e-6);
    assert!((body.thigh_length.unwrap() - im.thigh_length).abs() < 1e-6);
    assert!((fit.stride_start - e.toe_off).abs() < 1e-6);
    assert!((fit.stride_duration - (e.next_toe_off - e.toe_off)).abs() < 1e-6);
    // The heel and toe points are the model's R.Heel and R.Toe.Tip markers.
    assert_eq!(
        im.foot_points,
        ("R.Heel".to_string(), "R.Toe.Tip".to_string())
    );
    let _ = d;
}

/// The exported angles rebuild OpenSim's joint centres through the project's chain (hip
/// centre, θ_thigh = θ_HAT + hip, θ_leg = θ_thigh − knee, lengths from the rows), and the
/// knee is −knee_angle_r up to the femur → tibia translation's direction (< 1°), the ankle
/// ankle_angle_r exactly; the hip differs by the HAT line (hip → HAT centre of mass) vs
/// the pelvis frame.
#[test]
#[ignore = "needs ../shared/data/opensim-subject01 (the test command runs it)"]
fn subject01_angles_reproduce_the_joint_centres() {
    let (_, im) = subject01("subject01_angles_reproduce_the_joint_centres");
    let mut worst = 0.0f64;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for r in &im.rows {
        let thigh = r.hat + r.angles[0];
        let leg = thigh - r.angles[1];
        let hip = nalgebra::Vector2::new(r.hip_x, r.hip_y);
        let knee = r.knee_centre - nalgebra::Vector2::new(0.0, -0.0075);
        let l_thigh = (hip - knee).norm();
        if r.time >= im.events.toe_off && r.time < im.events.next_toe_off {
            lo = lo.min(l_thigh);
            hi = hi.max(l_thigh);
        }
        let knee_chain = hip - l_thigh * nalgebra::Vector2::new(thigh.cos(), thigh.sin());
        let ankle_chain = knee_chain - im.leg_length * nalgebra::Vector2::new(leg.cos(), leg.sin());
        let ankle = r.ankle_centre - nalgebra::Vector2::new(0.0, -0.0075);
        worst = worst
            .max((knee_chain - knee).norm())
            .max((ankle_chain - ankle).norm());
        // Knee: −knee_angle_r within 1°; ankle: ankle_angle_r.
        assert!(
            (r.angles[1] - r.opensim[1]).abs() * DEG < 1.0,
            "knee at {}: {} vs {}",
            r.time,
            r.angles[1] * DEG,
            r.opensim[1] * DEG
        );
        assert!(
            (r.angles[2] - r.opensim[2]).abs() * DEG < 1e-6,
            "ankle at {}",
            r.time
        );
    }
    assert!(worst < 1e-9, "chain vs OpenSim joint centres: {worst} m");
    // The knee's translation: the hip → knee distance over the stride (the model's constant
    // thigh_length is their mean).
    eprintln!(
        "hip → knee centre over the stride: {lo:.4} … {hi:.4} m (mean {:.4})",
        im.thigh_length
    );
    assert!(
        hi - lo > 0.01 && hi - lo < 0.02 && lo <= im.thigh_length && im.thigh_length <= hi,
        "{lo} {hi}"
    );
    let [h, k, a] = im.angle_rms_deg;
    eprintln!("angles vs OpenSim coordinates (RMS over the stride): hip {h:.3}°, knee {k:.3}°, ankle {a:.6}°");
    assert!(k > 0.1 && k < 1.0, "knee {k}");
    assert!(a < 1e-6, "ankle {a}");
}

fn comparisons(d: &Path) -> (Comparison, Comparison) {
    let id = d.join("subject01_walk_ID.sto");
    let measured = import(&args(d, false)).expect("import");
    let estimated = import(&args(d, true)).expect("import without GRF");
    (
        compare(&measured.csv, &id, 72.6).expect("measured"),
        compare(&estimated.csv, &id, 72.6).expect("estimated"),
    )
}

fn report(name: &str, c: &Comparison) {
    let kp = c.knee_extensor_peak;
    let ap = c.plantarflexor_peak;
    eprintln!(
        "{name}: swing / stance RMS % hip {:.1}/{:.1} knee {:.1}/{:.1} ankle {:.1}/{:.1}",
        c.swing_percent[0],
        c.stance_percent[0],
        c.swing_percent[1],
        c.stance_percent[1],
        c.swing_percent[2],
        c.stance_percent[2]
    );
    eprintln!(
        "{name}: RMS % of range hip {:.1} knee {:.1} ankle {:.1} (ranges {:.1} {:.1} {:.1} N·m); knee-extensor peak {:.1} vs {:.1} ({:+.1} %), plantarflexor peak {:.1} vs {:.1} ({:+.1} %)",
        c.rms_percent[0], c.rms_percent[1], c.rms_percent[2], c.range[0], c.range[1], c.range[2],
        kp.0, kp.1, Comparison::peak_error_percent(kp), ap.0, ap.1, Comparison::peak_error_percent(ap)
    );
}

/// Net joint moments of the converted trial against OpenSim's published ID over the right
/// stride, with the measured and with the estimated ground reaction (figures and bounds:
/// docs/validation.md). Writes the figure to docs/ with KAFO_WRITE_FIGURES=1.
#[test]
#[ignore = "needs ../shared/data/opensim-subject01 (the test command runs it)"]
fn subject01_moments_against_opensim_id() {
    let d = data_dir("subject01_moments_against_opensim_id");
    let (m, e) = comparisons(&d);
    report("measured GRF", &m);
    report("estimated GRF", &e);
    let measured = import(&args(&d, false)).expect("import");
    let estimated = import(&args(&d, true)).expect("import without GRF");
    let gap = kafo::opensim::validation::ground_reaction_gap(&measured.csv, &estimated.csv, 72.6)
        .expect("gap");
    for (name, (v, n)) in [
        "first double support",
        "single support",
        "second double support",
    ]
    .iter()
    .zip(gap)
    {
        eprintln!("estimated − measured GRF, {name} ({n} samples): RMS Fx {:.1} N, Fy {:.1} N, CoP x {:.1} mm", v[0], v[1], 1000.0 * v[2]);
    }
    // Which part of the estimate bounds the estimated mode: the estimate with parts of it
    // replaced by the measured samples.
    use kafo::opensim::validation::{compare_with, hybrid_torques, Measured};
    let id = d.join("subject01_walk_ID.sto");
    for (name, swap) in [
        (
            "estimate, no part measured",
            Measured {
                fx: false,
                fy: false,
                cop: false,
            },
        ),
        (
            "estimate with the measured CoP",
            Measured {
                fx: false,
                fy: false,
                cop: true,
            },
        ),
        (
            "estimate with the measured Fx",
            Measured {
                fx: true,
                fy: false,
                cop: false,
            },
        ),
        (
            "estimate with the measured Fy",
            Measured {
                fx: false,
                fy: true,
                cop: false,
            },
        ),
        (
            "estimate with the measured force",
            Measured {
                fx: true,
                fy: true,
                cop: false,
            },
        ),
        (
            "estimate with the measured Fy and CoP",
            Measured {
                fx: false,
                fy: true,
                cop: true,
            },
        ),
        (
            "estimate with the measured Fx and CoP",
            Measured {
                fx: true,
                fy: false,
                cop: true,
            },
        ),
        (
            "all measured",
            Measured {
                fx: true,
                fy: true,
                cop: true,
            },
        ),
    ] {
        let h = compare_with(&measured.csv, &id, 72.6, |g, b, s| {
            hybrid_torques(g, b, s, swap)
        })
        .expect("hybrid");
        report(name, &h);
        // What bounds the estimated mode: the CoP and the horizontal force. With both
        // measured every joint is within the 15 % goal; the measured vertical force alone
        // leaves hip and knee above it.
        if swap
            == (Measured {
                fx: true,
                fy: false,
                cop: true,
            })
        {
            assert!(
                h.rms_percent.iter().all(|&p| p <= 15.0),
                "{name}: {:?}",
                h.rms_percent
            );
        }
        if swap
            == (Measured {
                fx: false,
                fy: true,
                cop: false,
            })
        {
            assert!(
                h.rms_percent[0] > 15.0 && h.rms_percent[1] > 15.0,
                "{name}: {:?}",
                h.rms_percent
            );
        }
        // The decomposition is the project's own path at both ends.
        let ends = match (swap.fx, swap.fy, swap.cop) {
            (false, false, false) => Some(&e),
            (true, true, true) => Some(&m),
            _ => None,
        };
        if let Some(c) = ends {
            for j in 0..3 {
                assert!(
                    (h.rms_percent[j] - c.rms_percent[j]).abs() < 1e-9,
                    "{name}: joint {j}"
                );
            }
        }
    }
    let svg = plot_svg(&m, &e);
    let out = if std::env::var_os("KAFO_WRITE_FIGURES").is_some() {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/opensim_subject01_moments.svg")
    } else {
        std::env::temp_dir().join("opensim_subject01_moments.svg")
    };
    std::fs::write(&out, &svg).expect("write the figure");
    // A PNG copy to look at (the temp dir; docs/ keeps the SVG only).
    if kafo::study::report::png::AVAILABLE {
        let png = std::env::temp_dir().join("opensim_subject01_moments.png");
        kafo::study::report::png::svg_to_png(&svg, &png).expect("PNG");
    }
    eprintln!("figure: {}", out.display());
    // The goals (issue 20, SPEC §4) with the measured GRF and the subject's geometry: every
    // joint within 5 % of its range, both peaks within 10 %.
    for (j, p) in m.rms_percent.iter().enumerate() {
        assert!(*p <= 5.0, "measured GRF, joint {j}: {p:.2} % of range");
    }
    for p in [m.knee_extensor_peak, m.plantarflexor_peak] {
        assert!(
            Comparison::peak_error_percent(p).abs() <= 10.0,
            "measured GRF peak {p:?}"
        );
    }
    // With the estimated GRF: the ankle meets the 15 % goal; hip and knee do not (bounded by
    // the foot-roll CoP and the estimated horizontal force, above): their figures, tight.
    assert!(
        e.rms_percent[2] <= 15.0,
        "estimated GRF ankle {:.2}",
        e.rms_percent[2]
    );
    assert!(
        (e.rms_percent[0] - 21.6).abs() < 0.5,
        "estimated GRF hip {:.2}",
        e.rms_percent[0]
    );
    assert!(
        (e.rms_percent[1] - 22.2).abs() < 0.5,
        "estimated GRF knee {:.2}",
        e.rms_percent[1]
    );
    // OpenSim's landmarks (SOURCES.md): knee extensor +32.7 N·m (−32.7 here), ankle −130.3.
    assert!(
        (m.knee_extensor_peak.1 + 32.7).abs() < 0.5,
        "{:?}",
        m.knee_extensor_peak
    );
    assert!(
        (m.plantarflexor_peak.1 + 130.3).abs() < 0.5,
        "{:?}",
        m.plantarflexor_peak
    );
}

/// Bad input names the file, the line or element and the cause.
#[test]
#[ignore = "needs ../shared/data/opensim-subject01 (the test command runs it)"]
fn subject01_errors_name_file_line_and_cause() {
    let d = data_dir("subject01_errors_name_file_line_and_cause");
    let tmp = tempfile::tempdir().unwrap();
    let osim = std::fs::read_to_string(d.join("subject01.osim")).unwrap();
    // An unsupported function in the right knee (its first SimmSpline).
    let bad = osim.replacen("<SimmSpline>", "<GCVSpline>", 1).replacen(
        "</SimmSpline>",
        "</GCVSpline>",
        1,
    );
    let line = bad.lines().position(|l| l.contains("<GCVSpline>")).unwrap() + 1;
    assert_import_error(
        &d,
        tmp.path(),
        ("bad.osim", bad),
        |a, p| a.model = p,
        &format!("line {line}: <GCVSpline>: unsupported function 'GCVSpline'"),
    );
    // An IK column the model does not have.
    let ik = std::fs::read_to_string(d.join("subject01_walk_IK.mot"))
        .unwrap()
        .replacen("knee_angle_r", "knee_angle_x", 1);
    let line = ik.lines().position(|l| l.starts_with("time")).unwrap() + 1;
    let e = assert_import_error(
        &d,
        tmp.path(),
        ("bad.mot", ik),
        |a, p| a.ik = p,
        &format!("line {line}: column 'knee_angle_x':"),
    );
    assert!(e.contains("unknown coordinate 'knee_angle_x'"), "{e}");
    // A plate prefix the force file does not have.
    let mut a = args(&d, false);
    a.external_loads = None;
    a.right_plate = Some("2_ground_force_".into());
    let e = import(&a).unwrap_err();
    assert_eq!(
        e,
        format!(
            "{}: line 7: missing column '2_ground_force_vx'",
            d.join("subject01_walk_grf.mot").display()
        )
    );
    // A model without the right knee's coordinate.
    assert_import_error(
        &d,
        tmp.path(),
        ("noknee.osim", osim.replace("knee_angle_r", "knee_r_angle")),
        |a, p| a.model = p,
        "unknown coordinate 'knee_angle_r' (the model has: ",
    );
}

/// The command a user runs: `kafo import-opensim` writes the trial and prints the events;
/// `kafo inverse-dynamics --trial` takes it (the trial's body: 72.6 kg, its lengths).
#[test]
#[ignore = "needs ../shared/data/opensim-subject01 (the test command runs it)"]
fn subject01_through_the_cli() {
    let d = data_dir("subject01_through_the_cli");
    let tmp = tempfile::tempdir().unwrap();
    let trial = tmp.path().join("subject01.csv");
    let stdout = shared::stdout_ok(
        "kafo import-opensim",
        std::process::Command::new(env!("CARGO_BIN_EXE_kafo"))
            .arg("import-opensim")
            .args(["--model", d.join("subject01.osim").to_str().unwrap()])
            .args(["--ik", d.join("subject01_walk_IK.mot").to_str().unwrap()])
            .args(["--grf", d.join("subject01_walk_grf.mot").to_str().unwrap()])
            .args([
                "--external-loads",
                d.join("subject01_walk_grf.xml").to_str().unwrap(),
            ])
            .args(["--height", "1.803", "--out", trial.to_str().unwrap()]),
    );
    assert!(
        stdout.starts_with(
            "right stride: toe-off 0.16481 s, heel contact 0.61818 s, toe-off 1.40865 s"
        ),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&trial).unwrap();
    assert!(
        text.contains("\n# leg_line_offset = 0\n") && text.contains("\n# body_mass = 72.600000\n")
    );
    let id = tmp.path().join("id.csv");
    let stdout = shared::stdout_ok(
        "kafo inverse-dynamics",
        std::process::Command::new(env!("CARGO_BIN_EXE_kafo")).args([
            "inverse-dynamics",
            "--trial",
            trial.to_str().unwrap(),
            "--body-mass",
            "72.6",
            "--out",
            id.to_str().unwrap(),
        ]),
    );
    // One row per sample of the stride plus the next toe-off: the rows with
    // 0.16481 ≤ t < 1.40865 at the plate's 600 Hz.
    let rows = std::fs::read_to_string(&id).unwrap().lines().count() - 1;
    assert_eq!(rows, 748, "{stdout}");
}

/// The converted trial through KafoOrthosis.fmu (the Rust master): the FMU takes the
/// trial's body (its effective thigh and leg are the trial's), walks the trial's knee, and
/// its net ankle torque reaches OpenSim's plantarflexor peak (−130.3 N·m) within 10 %.
#[test]
#[ignore = "needs ../shared/data/opensim-subject01 (the test command runs it)"]
fn subject01_through_the_fmu() {
    let d = data_dir("subject01_through_the_fmu");
    let im = import(&args(&d, false)).expect("import");
    let trial = Path::new(env!("CARGO_TARGET_TMPDIR")).join("opensim_subject01_fmu.csv");
    std::fs::write(&trial, &im.csv).unwrap();
    let duration = im.events.next_toe_off - im.events.toe_off;
    let fmu = kafo_master::Fmu::open(common::kafo_fmu()).expect("open KafoOrthosis.fmu");
    let mut i = fmu
        .instantiate("subject01", false, true)
        .expect("instantiate");
    i.setup_experiment(None, 0.0, Some(duration))
        .expect("setup");
    i.enter_initialization_mode().expect("enter init");
    i.set_string_by_name("gait.trial_file", trial.to_str().unwrap())
        .expect("trial");
    let set = |i: &mut kafo_master::Instance, n: &str, v: f64| {
        let vr = i.value_reference(n).expect(n);
        i.set_real(&[vr], &[v]).expect(n);
    };
    set(&mut i, "gait.duration", duration);
    set(&mut i, "patient.body_mass", 72.6);
    i.exit_initialization_mode().expect("exit init");
    let get = |i: &mut kafo_master::Instance, n: &str| {
        let vr = i.value_reference(n).expect(n);
        let mut v = [0.0];
        i.get_real(&[vr], &mut v).expect(n);
        v[0]
    };
    assert!((get(&mut i, "patient.effective_thigh_length") - im.thigh_length).abs() < 1e-6);
    assert!((get(&mut i, "patient.effective_leg_length") - im.leg_length).abs() < 1e-6);
    let step = 1e-3;
    let n = (duration / step).floor() as usize;
    let (mut min_ankle, mut ref_err) = (f64::INFINITY, 0.0f64);
    for k in 0..n {
        let t = k as f64 * step;
        i.do_step(t, step, true).expect("step");
        min_ankle = min_ankle.min(get(&mut i, "joint.torque[3]"));
        // The knee reference against the trial's knee at the same time (linear between rows).
        let tt = im.events.toe_off + t + step;
        let r = im.rows.partition_point(|r| r.time <= tt);
        let (a, b) = (&im.rows[r - 1], &im.rows[r]);
        let w = (tt - a.time) / (b.time - a.time);
        let knee = a.angles[1] + w * (b.angles[1] - a.angles[1]);
        ref_err = ref_err.max((get(&mut i, "knee.angle_ref") - knee).abs());
    }
    i.free();
    eprintln!(
        "FMU: ankle torque minimum {min_ankle:.1} N·m; knee reference vs trial max {:.2}°",
        ref_err * DEG
    );
    assert!(ref_err * DEG < 2.0, "knee reference {:.2}°", ref_err * DEG);
    assert!((min_ankle + 130.3).abs() < 13.0, "{min_ankle}");
}
