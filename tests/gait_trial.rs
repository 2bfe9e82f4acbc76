//! User gait trials (SPEC §3, last bullet; docs/gait-trials.md) in the physics: Winter's
//! stride exported as a trial CSV and loaded back, measured ground reaction in stance only,
//! and the parser's refusals.

use kafo_fmu::model::gait::fit::{ANGLE_TOLERANCE, POSITION_TOLERANCE};
use kafo_fmu::model::gait::trial::parse_trial;
use kafo_fmu::model::gait::trial::{export_csv, load_trial, CoordinateSource};
use kafo_fmu::model::gait::GaitTrajectory;
use kafo_fmu::model::mechanics::inverse_dynamics::joint_torques;
use kafo_fmu::model::mechanics::measured_grf::estimated_rows;
use kafo_fmu::model::mechanics::BodyParameters;

const SAMPLES: usize = 200;

fn winter_csv(grf: bool) -> String {
    let w = GaitTrajectory::winter();
    let rows = estimated_rows(&w, 57.75, SAMPLES);
    export_csv(&w, SAMPLES, grf.then_some(&rows), "Winter's stride").expect("export")
}

/// RMS of the difference of two series over a fine phase grid.
fn rms_diff(
    a: &kafo_fmu::model::gait::FourierSeries,
    b: &kafo_fmu::model::gait::FourierSeries,
) -> f64 {
    let n = 2000;
    let ss: f64 = (0..n)
        .map(|k| {
            let s = k as f64 / n as f64;
            (a.value(s) - b.value(s)).powi(2)
        })
        .sum();
    (ss / n as f64).sqrt()
}

#[test]
fn winter_round_trip_within_the_fit_tolerance() {
    let w = GaitTrajectory::winter();
    let fit = load_trial(&winter_csv(false), &w).expect("Winter's stride loads");
    println!("{}", fit.report());
    let t = &fit.trajectory;
    assert!((t.stride_duration - w.stride_duration).abs() < 1e-8);
    assert!((t.forward_speed - w.forward_speed).abs() < 1e-6);
    assert!((t.heel_contact_phase - w.heel_contact_phase).abs() < 1e-8);
    for (c, (a, b)) in t.series().iter().zip(w.series()).enumerate() {
        let tol = if c < 2 {
            POSITION_TOLERANCE
        } else {
            ANGLE_TOLERANCE
        };
        let d = rms_diff(a, b);
        println!("coordinate {c}: RMS difference to the embedded series {d:e}");
        assert!(d <= tol, "coordinate {c}: {d} > {tol}");
        assert!(matches!(fit.sources[c], CoordinateSource::Fitted { rms, .. } if rms <= tol));
    }
}

/// The same kinematics with and without measured ground reaction (the estimate + 10 %):
/// swing torques bit-identical, stance torques changed, and the measured force is the one
/// the inverse dynamics reports.
#[test]
fn measured_grf_changes_only_stance_torques() {
    let w = GaitTrajectory::winter();
    let rows = estimated_rows(&w, 57.75, SAMPLES);
    let scaled: Vec<[f64; 3]> = rows
        .iter()
        .map(|r| [1.1 * r[0], 1.1 * r[1], r[2]])
        .collect();
    let with = export_csv(&w, SAMPLES, Some(&scaled), "GRF + 10 %").expect("export");
    let a = load_trial(&winter_csv(false), &w)
        .expect("without")
        .trajectory;
    let b = load_trial(&with, &w).expect("with").trajectory;
    assert!(a.measured_grf.is_none() && b.measured_grf.is_some());
    let (hc, d) = (a.heel_contact_phase, a.stride_duration);
    let body = BodyParameters::new(57.75);
    let (mut swing, mut stance, mut changed) = (0, 0, 0);
    for k in 0..1000 {
        let t = d * k as f64 / 1000.0;
        let (x, y) = (
            joint_torques(&a, &body, t, d, None),
            joint_torques(&b, &body, t, d, None),
        );
        if x.right_share == 0.0 {
            swing += 1;
            assert_eq!(x, y, "swing at phase {}", x.phase);
        } else {
            stance += 1;
            if x.torques() != y.torques() {
                changed += 1;
            }
        }
        // At a sample instant in stance the reported force is the measured one.
        if k % 5 == 0 && x.right_share > 0.0 {
            let m = scaled[k / 5];
            assert!(
                (y.grf[1] - m[1]).abs() < 1e-6 * (1.0 + m[1].abs()),
                "{} vs {}",
                y.grf[1],
                m[1]
            );
        }
    }
    println!("swing {swing} samples identical, stance {stance} samples, {changed} changed (phase of heel contact {hc:.4})");
    assert!(swing > 300 && stance > 500);
    assert!(changed as f64 > 0.95 * stance as f64);
}

#[test]
fn a_trial_with_only_joint_angles_keeps_the_embedded_body_coordinates() {
    let csv: String = winter_csv(false)
        .lines()
        .map(|l| l.split(',').take(4).collect::<Vec<_>>().join(","))
        .collect::<Vec<_>>()
        .join("\n");
    let trial = parse_trial(&csv).expect("parse");
    assert_eq!(trial.rows(), SAMPLES + 1);
    let w = GaitTrajectory::winter();
    let fit = load_trial(&csv, &w).expect("fit");
    assert_eq!(fit.sources[0], CoordinateSource::Embedded);
    assert_eq!(fit.sources[2], CoordinateSource::Embedded);
    assert_eq!(fit.trajectory.hip_x, w.hip_x);
    assert_eq!(fit.trajectory.hat, w.hat);
}
