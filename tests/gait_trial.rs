//! User gait trials (SPEC §3, last bullet; docs/gait-trials.md) in the physics: Winter's
//! stride exported as a trial CSV and loaded back, measured ground reaction in stance only,
//! and the parser's refusals.

use kafo_fmu::model::gait::fit::{ANGLE_TOLERANCE, POSITION_TOLERANCE};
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
