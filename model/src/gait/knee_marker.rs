//! Where the knee marker sits: a check of the leg chain's rigid ankle → knee-marker vector
//! against Winter's filtered markers (diagnostic; the model does not use it).
//!
//! The kinematic chain ([`crate::mechanics::kinematics`]) places the ankle at a
//! fixed vector from the knee marker in the leg frame (the ankle → fibula-head line):
//! length L̄ (the mean ankle → knee-marker distance) at the mean angle δ̄ from that line.
//! But the knee marker is on the lateral femoral epicondyle, a point of the *thigh*, so in
//! the leg frame it moves with knee flexion. Per frame of the stride (filtered markers,
//! frames 1–69), with v_k the knee marker minus the ankle marker in the leg frame:
//!
//!   rigid vector:  e_k = R(θ_leg,k) (v_k − v̄)      (the chain's ankle minus the marker),
//!
//! with v̄ the stride's mean of v_k (the chain's constant angle is the mean over the raw
//! record instead, kinematics.rs; the two differ by a fraction of a degree),
//! and a planar hinge: a point C fixed in the thigh frame (offset c_T from the knee marker,
//! axes along the knee → hip line) and in the leg frame (offset c_L from the ankle marker),
//!
//!   R(θ_thigh,k) c_T − R(θ_leg,k) c_L = p_ankle,k − p_knee,k,
//!
//! linear in (c_T, c_L): four unknowns, two equations per frame, solved by least squares.
//! Its residual is how far a hinge model of the knee would place the ankle from its marker.
//! Figures on Winter's trial: tests/gait.rs `knee_marker_moves_in_the_leg_frame_with_knee_flexion`;
//! what they mean for the inverse dynamics: `crate::mechanics::ground_reaction`.

use nalgebra::{Matrix2x4, Matrix4, Vector2, Vector4};

use super::angles::segment_angle;
use super::fit::filter_markers;
use crate::mechanics::kinematics::rotation;

use super::winter::{parse_marker_table, Marker, NEXT_TOE_OFF_FRAME, TOE_OFF_FRAME};

/// The check's figures over the stride (frames 1–69).
#[derive(Debug, Clone, PartialEq)]
pub struct KneeMarkerCheck {
    /// Range (min, max) of the ankle → knee-marker distance (m).
    pub length_range: (f64, f64),
    /// Range (min, max) of the ankle → knee-marker line's angle from the ankle →
    /// fibula-head line (rad).
    pub offset_range: (f64, f64),
    /// Pearson correlation of that angle with the knee angle θ_thigh − θ_leg.
    pub offset_knee_correlation: f64,
    /// Rigid vector: RMS of the ankle error e_k (x, y), m.
    pub rigid_rms: [f64; 2],
    /// Rigid vector: the ankle error e_k per frame (x, y), m, frame 1 first.
    pub rigid_error: Vec<[f64; 2]>,
    /// Hinge: offset c_T (thigh frame, from the knee marker), m.
    pub hinge_in_thigh: [f64; 2],
    /// Hinge: offset c_L (leg frame, from the ankle marker), m.
    pub hinge_in_leg: [f64; 2],
    /// Hinge: RMS residual per coordinate (m).
    pub hinge_rms: f64,
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    })
}

/// Runs the check on the raw marker table's text (Winter's Table A.1 format).
pub fn knee_marker_check(raw_text: &str) -> Result<KneeMarkerCheck, String> {
    let raw = parse_marker_table(raw_text)?;
    let f = filter_markers(&raw)?;
    let (first, end) = (f.row_of(TOE_OFF_FRAME)?, f.row_of(NEXT_TOE_OFF_FRAME)?);
    let (hip, knee, fibula, ankle) = (
        f.marker(Marker::Hip),
        f.marker(Marker::Knee),
        f.marker(Marker::Fibula),
        f.marker(Marker::Ankle),
    );
    let thigh = segment_angle(knee, hip)?;
    let leg = segment_angle(ankle, fibula)?;
    let rows = first..end;
    let vec2 = |p: [f64; 2]| Vector2::new(p[0], p[1]);
    // v_k: knee marker − ankle marker in the leg frame.
    let v: Vec<Vector2<f64>> = rows
        .clone()
        .map(|k| rotation(-leg[k]) * (vec2(knee[k]) - vec2(ankle[k])))
        .collect();
    let n = v.len() as f64;
    let v_mean = v.iter().sum::<Vector2<f64>>() / n;
    let offset: Vec<f64> = v.iter().map(|w| w.y.atan2(w.x)).collect();
    let flexion: Vec<f64> = rows.clone().map(|k| thigh[k] - leg[k]).collect();
    let correlation = {
        let (mo, mf) = (
            offset.iter().sum::<f64>() / n,
            flexion.iter().sum::<f64>() / n,
        );
        let (mut sof, mut soo, mut sff) = (0.0, 0.0, 0.0);
        for (o, fl) in offset.iter().zip(&flexion) {
            sof += (o - mo) * (fl - mf);
            soo += (o - mo).powi(2);
            sff += (fl - mf).powi(2);
        }
        sof / (soo * sff).sqrt()
    };
    let rigid_error: Vec<[f64; 2]> = rows
        .clone()
        .zip(&v)
        .map(|(k, w)| {
            let e = rotation(leg[k]) * (w - v_mean);
            [e.x, e.y]
        })
        .collect();
    let rigid_rms =
        [0, 1].map(|c| (rigid_error.iter().map(|e| e[c] * e[c]).sum::<f64>() / n).sqrt());

    // Normal equations of [R(θ_thigh) | −R(θ_leg)] (c_T, c_L) = p_ankle − p_knee.
    let (mut ata, mut atb) = (Matrix4::<f64>::zeros(), Vector4::<f64>::zeros());
    let block = |k: usize| {
        let (rt, rl) = (rotation(thigh[k]), -rotation(leg[k]));
        Matrix2x4::new(
            rt[(0, 0)],
            rt[(0, 1)],
            rl[(0, 0)],
            rl[(0, 1)],
            rt[(1, 0)],
            rt[(1, 1)],
            rl[(1, 0)],
            rl[(1, 1)],
        )
    };
    for k in rows.clone() {
        let a = block(k);
        let b = vec2(ankle[k]) - vec2(knee[k]);
        ata += a.transpose() * a;
        atb += a.transpose() * b;
    }
    let x = ata
        .lu()
        .solve(&atb)
        .ok_or_else(|| "knee hinge: singular normal equations".to_string())?;
    let hinge_sq: f64 = rows
        .clone()
        .map(|k| (block(k) * x - (vec2(ankle[k]) - vec2(knee[k]))).norm_squared())
        .sum();
    Ok(KneeMarkerCheck {
        length_range: range(v.iter().map(|w| w.norm())),
        offset_range: range(offset.iter().copied()),
        offset_knee_correlation: correlation,
        rigid_rms,
        rigid_error,
        hinge_in_thigh: [x[0], x[1]],
        hinge_in_leg: [x[2], x[3]],
        hinge_rms: (hinge_sq / (2.0 * n)).sqrt(),
    })
}
