//! Inverse dynamics of Winter's trial (SPEC §4): physical landmarks at 56.7 kg, and the
//! CLI table. The same checks run as unit tests in `model/src/mechanics`.

use kafo_fmu::model::gait::GaitTrajectory;
use kafo_fmu::model::mechanics::{
    inverse_dynamics_csv, joint_torques, BodyParameters, JointTorques, GRAVITY, WINTER_BODY_MASS,
};

fn stride(n: usize) -> Vec<JointTorques> {
    let gait = GaitTrajectory::winter();
    let body = BodyParameters::new(WINTER_BODY_MASS);
    let d = gait.stride_duration;
    (0..n)
        .map(|k| joint_torques(&gait, &body, d * k as f64 / n as f64, d, None))
        .collect()
}

fn min_by(rows: &[JointTorques], f: impl Fn(&JointTorques) -> f64) -> (f64, f64) {
    rows.iter()
        .map(|r| (r.phase, f(r)))
        .fold((0.0, f64::MAX), |b, x| if x.1 < b.1 { x } else { b })
}

#[test]
fn vertical_grf_peaks_near_body_weight() {
    let gait = GaitTrajectory::winter();
    let rows = stride(2000);
    let weight = WINTER_BODY_MASS * GRAVITY;
    let peak = rows.iter().map(|r| r.grf[1]).fold(f64::MIN, f64::max) / weight;
    // Winter (SPEC §4): ≈ 1.1 BW; the model's GRF estimate gives 1.151 BW (docs/validation.md).
    assert!((peak - 1.151).abs() <= 0.002, "vertical GRF peak {peak} BW");
    assert!(rows
        .iter()
        .filter(|r| r.phase < gait.heel_contact_phase)
        .all(|r| r.grf == [0.0, 0.0]));
}

#[test]
fn ankle_plantarflexor_peak_near_push_off() {
    let (phase, t) = min_by(&stride(2000), |r| r.ankle);
    let peak = -t / WINTER_BODY_MASS;
    // Winter: 1.58 N·m/kg (Table A.5, frame 61, phase 0.870); the model's GRF estimate
    // gives 1.305, at phase 0.902 (docs/validation.md; 1.270 before the angles shared one N).
    assert!(
        (peak - 1.305).abs() <= 0.002,
        "ankle plantarflexor peak {peak} N·m/kg"
    );
    assert!((phase - 0.902).abs() <= 0.002, "at phase {phase}");
}

#[test]
fn knee_extensor_peak_in_early_stance() {
    let hc = GaitTrajectory::winter().heel_contact_phase;
    let early: Vec<_> = stride(2000)
        .into_iter()
        .filter(|r| r.phase >= hc && r.phase <= hc + 0.25 * (1.0 - hc))
        .collect();
    let (_, t) = min_by(&early, |r| r.knee);
    let peak = -t / WINTER_BODY_MASS;
    // Winter: 0.67 N·m/kg (Table A.5: 37.8 N·m / 56.7 kg at frame 37); the model's GRF
    // estimate gives 0.661 (docs/validation.md; 0.705 before the angles shared one N).
    assert!(
        (peak - 0.661).abs() <= 0.002,
        "knee extensor peak {peak} N·m/kg"
    );
}

#[test]
fn swing_ankle_torque_is_small() {
    let hc = GaitTrajectory::winter().heel_contact_phase;
    assert!(stride(2000)
        .iter()
        .filter(|r| r.phase < hc)
        .all(|r| r.ankle.abs() / WINTER_BODY_MASS < 0.5));
}

#[test]
fn torques_are_linear_in_body_mass() {
    let a = inverse_dynamics_csv(50.0);
    let b = inverse_dynamics_csv(100.0);
    for (la, lb) in a.lines().skip(1).zip(b.lines().skip(1)) {
        let va: Vec<f64> = la.split(',').filter_map(|v| v.parse().ok()).collect();
        let vb: Vec<f64> = lb.split(',').filter_map(|v| v.parse().ok()).collect();
        for j in [9, 10, 11] {
            assert!((2.0 * va[j] - vb[j]).abs() < 1e-3, "{la} / {lb}");
        }
    }
}

#[test]
fn csv_table_has_the_trial_frames() {
    let csv = inverse_dynamics_csv(WINTER_BODY_MASS);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 71);
    assert!(lines[0].starts_with("frame,time,phase,hip_angle,knee_angle,ankle_angle,"));
    assert!(lines[70].starts_with("70,"));
}

/// Horizontal GRF (inverted-pendulum model, impulse-balanced aim): braking then propulsive
/// (force plates ≈ ±0.2 body weight; the marker-driven Σ mᵢ aᵢ,ₓ gives −0.20 … +0.60).
#[test]
fn horizontal_grf_is_braking_then_propulsive_and_bounded() {
    let hc = GaitTrajectory::winter().heel_contact_phase;
    let weight = WINTER_BODY_MASS * GRAVITY;
    let stance: Vec<_> = stride(2000).into_iter().filter(|r| r.phase >= hc).collect();
    let (braking_phase, braking) = min_by(&stance, |r| r.grf[0] / weight);
    let (propulsive_phase, neg_propulsive) = min_by(&stance, |r| -r.grf[0] / weight);
    let propulsive = -neg_propulsive;
    // Winter's force plate (Table A.5): −0.205 BW (frame 35) and +0.208 BW (frame 63);
    // the model gives −0.199 and +0.266 (docs/validation.md; −0.190 / +0.251 before the
    // angles shared one N).
    assert!((braking + 0.199).abs() <= 0.002, "braking {braking} BW");
    assert!(
        (propulsive - 0.266).abs() <= 0.002,
        "propulsive {propulsive} BW"
    );
    assert!(braking_phase < propulsive_phase);
}

/// Knee small in mid-stance (stance fraction 0.25–0.6; Winter ≲ 0.3 N·m/kg), knee and hip
/// of order 0.5–1 N·m/kg over the whole stance.
#[test]
fn knee_and_hip_stance_torques_are_plausible() {
    let hc = GaitTrajectory::winter().heel_contact_phase;
    let rows = stride(2000);
    let per_kg = |t: f64| (t / WINTER_BODY_MASS).abs();
    for r in rows.iter().filter(|r| r.phase >= hc) {
        let tau = (r.phase - hc) / (1.0 - hc);
        assert!(per_kg(r.hip) <= 1.0, "hip {} at {}", r.hip, r.phase);
        assert!(per_kg(r.knee) <= 1.0, "knee {} at {}", r.knee, r.phase);
        if (0.25..=0.6).contains(&tau) {
            assert!(
                per_kg(r.knee) <= 0.5,
                "mid-stance knee {} at {}",
                r.knee,
                r.phase
            );
        }
    }
}

/// The comparison with Winter's published moments (Table A.5, every third frame of the
/// stride; `kafo_fmu::model::mechanics::winter_reference`): RMS error per joint as % of
/// the published range. The figures of earlier variants: docs/validation.md.
#[test]
fn joint_moments_compared_with_winter() {
    use kafo_fmu::model::mechanics::winter_reference::compare_with_winter;
    let c = compare_with_winter(&GaitTrajectory::winter());
    let [hip, knee, ankle] = c.rms_percent_of_range;
    println!("hip {hip:.2} %, knee {knee:.2} %, ankle {ankle:.2} %");
    assert!((hip - 14.2).abs() < 0.1 && (knee - 10.9).abs() < 0.1 && (ankle - 8.4).abs() < 0.1);
}

/// Winter's trial with his force-plate forces (Table A.5 RX, RY on the tabulated stance
/// rows, interpolated between them) in place of the estimate, and the CoP of each row
/// `cop_from_hip(frame, foot-roll CoP − hip-marker x)` (m from the hip marker).
fn with_plate_forces(cop_from_hip: impl Fn(u32, f64) -> f64) -> GaitTrajectory {
    use kafo_fmu::model::mechanics::measured_grf::MeasuredGrf;
    use kafo_fmu::model::mechanics::winter_reference::{
        frame_phase, model_at_frame, WINTER_TABLE_A5,
    };
    use kafo_fmu::model::mechanics::BodyState;
    let mut gait = GaitTrajectory::winter();
    let d = gait.stride_duration;
    let mut rows: Vec<_> = WINTER_TABLE_A5.iter().filter(|r| r.0 <= 70).collect();
    rows.sort_by(|a, b| frame_phase(a.0).total_cmp(&frame_phase(b.0)));
    let (mut phase, mut fx, mut fy, mut cop) = (vec![], vec![], vec![], vec![]);
    for r in rows {
        let s = frame_phase(r.0);
        let estimate = model_at_frame(&gait, r.0);
        let hip_x = BodyState::from_gait(&gait, s * d, d).hip_x.q;
        phase.push(s);
        fx.push(r.1);
        fy.push(r.2);
        cop.push(cop_from_hip(r.0, estimate.cop_x - hip_x));
    }
    gait.measured_grf = Some(MeasuredGrf::new(phase, fx, fy, cop).expect("samples"));
    gait
}

/// Where the remaining error lies: with Winter's own force-plate forces in place of the
/// estimate, and the foot-roll CoP as it is or moved 1 cm forward, the hip stays above 10 %
/// of its range; the pair of rows 28 and 97 (one phase of the periodic model) alone leaves
/// 8.4 %.
#[test]
fn joint_moments_with_winters_plate_forces() {
    use kafo_fmu::model::mechanics::winter_reference::compare_with_winter;
    let figures = |shift: f64| {
        compare_with_winter(&with_plate_forces(|_, cop| cop + shift)).rms_percent_of_range
    };
    let [hip, knee, ankle] = figures(0.0);
    println!("plate forces: hip {hip:.2} %, knee {knee:.2} %, ankle {ankle:.2} %");
    assert!((hip - 12.6).abs() < 0.1 && (knee - 10.9).abs() < 0.1 && (ankle - 10.9).abs() < 0.1);
    let [hip, knee, ankle] = figures(0.01);
    println!("plate forces, CoP +1 cm: hip {hip:.2} %, knee {knee:.2} %, ankle {ankle:.2} %");
    assert!((hip - 11.5).abs() < 0.1 && (knee - 8.8).abs() < 0.1 && (ankle - 7.4).abs() < 0.1);
    assert!(hip > 10.0);
}

/// The best any ground-reaction estimate could do with these kinematics: Winter's
/// force-plate forces, and on every stance row the CoP that makes the model's ankle moment
/// equal his (the ankle moment is linear in the CoP, so one secant step solves it). The
/// hip and the knee still miss 10 % of their range: what remains is kinematic (the pair of
/// rows 28/97, and the rigid ankle → knee-marker vector of the leg chain, which puts the
/// ankle up to 2.2 cm ahead of its marker in mid-to-late stance, tests/gait.rs
/// `knee_marker_moves_in_the_leg_frame_with_knee_flexion`). The CoP this needs lies
/// 1.3–4.1 cm ahead of the heel → toe-marker roll.
#[test]
fn joint_moments_with_winters_forces_and_his_ankle_moment() {
    use kafo_fmu::model::mechanics::winter_reference::{
        compare_with_winter, frame_phase, model_at_frame, published_torques, WINTER_TABLE_A5,
    };
    let mut rows: Vec<_> = WINTER_TABLE_A5.iter().filter(|r| r.0 <= 70).collect();
    rows.sort_by(|a, b| frame_phase(a.0).total_cmp(&frame_phase(b.0)));
    let ankle_moments = |gait: &GaitTrajectory| -> Vec<f64> {
        rows.iter()
            .map(|r| model_at_frame(gait, r.0).torques()[2])
            .collect()
    };
    let step = 0.01;
    let at_roll = ankle_moments(&with_plate_forces(|_, cop| cop));
    let stepped = ankle_moments(&with_plate_forces(|_, cop| cop + step));
    // (frame, CoP shift): on the swing rows and at heel contact the model applies no force
    // (its right-foot share is 0 there, though Winter's plate has 87 N at frame 28), so the
    // ankle moment does not depend on the CoP and nothing is solved.
    let shift: Vec<(u32, f64)> = (0..rows.len())
        .map(|k| {
            let slope = (stepped[k] - at_roll[k]) / step;
            let s = if slope.abs() < 1.0 {
                0.0
            } else {
                (published_torques(rows[k]).0[2] - at_roll[k]) / slope
            };
            (rows[k].0, s)
        })
        .collect();
    let shift_at = |frame: u32| shift.iter().find(|r| r.0 == frame).map_or(0.0, |r| r.1);
    let gait = with_plate_forces(|frame, cop| cop + shift_at(frame));
    let [hip, knee, ankle] = compare_with_winter(&gait).rms_percent_of_range;
    let loaded: Vec<f64> = shift.iter().map(|r| r.1).filter(|s| *s != 0.0).collect();
    let (lo, hi) = loaded
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &s| {
            (a.min(s), b.max(s))
        });
    println!(
        "plate forces, CoP matching Winter's ankle moment ({lo:.4} … {hi:.4} m ahead of the \
         roll): hip {hip:.2} %, knee {knee:.2} %, ankle {ankle:.2} %"
    );
    assert_eq!(loaded.len(), 13, "stance rows 31–67");
    assert!(
        (lo - 0.013).abs() < 0.001 && (hi - 0.041).abs() < 0.001,
        "{lo} {hi}"
    );
    assert!(ankle < 1.0, "{ankle}");
    assert!(
        (hip - 13.2).abs() < 0.1 && (knee - 11.7).abs() < 0.1,
        "{hip} {knee}"
    );
    // Where: mid-to-late stance, where the leg chain's ankle is ahead of its marker.
    let error = |frame: u32, joint: usize| {
        let row = WINTER_TABLE_A5.iter().find(|r| r.0 == frame).expect("row");
        let t = model_at_frame(&gait, frame).torques();
        t[joint] - published_torques(row).0[joint]
    };
    let (hip_55, knee_58) = (error(55, 0), error(58, 1));
    println!("hip error at frame 55 {hip_55:.2} N·m, knee error at frame 58 {knee_58:.2} N·m");
    assert!((hip_55 + 17.5).abs() < 0.1 && (knee_58 - 15.7).abs() < 0.1);
    for frame in (52..=61).step_by(3) {
        assert!(error(frame, 1) > 9.0, "knee at frame {frame}");
    }
}
