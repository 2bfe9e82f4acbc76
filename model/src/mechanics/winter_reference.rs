//! Winter's published net joint moments and ground reaction for the Appendix A trial, used
//! **only as a reference** to measure the kinematic GRF/CoP estimate against (never fitted).
//!
//! Source: D. A. Winter, *Biomechanics and Motor Control of Human Movement*, 4th ed.,
//! Wiley 2009, Appendix A, Table A.5(a) (ground reaction RX, RY; ankle moment on the foot;
//! knee moment on the leg, pp. 346–349) and Table A.5(b) (hip moment on the thigh,
//! pp. 350–352); body mass 56.7 kg, 69.9 frames/s. Every third frame of one stride, right
//! heel contact (frame 28) to the next (frame 97), as transcribed in a public summary of
//! the appendix (rows checked there against the printed pages). The force-plate values and
//! the moments come from Winter's own measurement and inverse dynamics; they are not part
//! of the project's input data.
//!
//! Signs: Winter's moments act on the named segment, counter-clockwise positive, so in
//! SPEC §2's convention T_hip = M_hip(thigh), T_knee = −M_knee(leg),
//! T_ankle = M_ankle(foot).
//!
//! **Comparison method** ([`compare_with_winter`]): the model's torques at 56.7 kg at the
//! phase of each tabulated frame, s = (frame − 1)/69 mod 1 (right toe-off at frame 1 ≡ 70),
//! at the trial's own stride duration; per joint the RMS difference over the 24 rows,
//! divided by the published range (max − min) over the same rows.

use super::inverse_dynamics::{joint_torques, JointTorques};
use super::segments::{BodyParameters, GRAVITY, WINTER_BODY_MASS};
use crate::gait::GaitTrajectory;

/// One tabulated frame: (frame, GRF RX N, GRF RY N, M_ankle(foot), M_knee(leg),
/// M_hip(thigh) N·m), Winter's signs.
pub type WinterRow = (u32, f64, f64, f64, f64, f64);

/// Every third frame, HCR 28 → HCR 97 (Winter 2009, Table A.5; see module docs).
pub const WINTER_TABLE_A5: [WinterRow; 24] = [
    (28, 37.3, 87.1, -1.7, -33.8, -54.4),
    (31, -74.0, 404.2, 2.8, -4.5, -20.8),
    (34, -110.5, 552.9, 5.0, 24.8, -0.4),
    (37, -98.1, 604.5, 0.2, 37.8, 9.9),
    (40, -48.7, 516.7, -6.6, 24.8, 4.7),
    (43, -27.0, 400.3, -14.1, 15.8, 12.5),
    (46, -16.6, 362.3, -25.3, 6.6, 11.2),
    (49, -14.5, 386.1, -33.5, 5.9, 17.7),
    (52, 2.2, 441.0, -45.4, -0.1, 14.6),
    (55, 26.8, 523.9, -64.8, -7.9, 16.6),
    (58, 68.1, 595.8, -82.7, -12.4, 18.3),
    (61, 101.5, 602.3, -89.8, -2.2, 34.4),
    (64, 114.5, 463.0, -68.6, 10.1, 33.6),
    (67, 65.7, 190.1, -24.2, 12.5, 15.2),
    (70, 0.0, 0.0, 1.4, 3.6, 9.0),
    (73, 0.0, 0.0, 1.3, 6.4, 13.6),
    (76, 0.0, 0.0, 0.7, 4.3, 9.4),
    (79, 0.0, 0.0, 0.5, 0.6, 2.0),
    (82, 0.0, 0.0, 0.6, -2.2, -1.4),
    (85, 0.0, 0.0, 0.8, -3.6, -3.0),
    (88, 0.0, 0.0, 0.6, -7.4, -9.4),
    (91, 0.0, 0.0, -0.2, -14.5, -19.0),
    (94, 0.0, 0.0, -0.6, -14.5, -15.7),
    (97, 0.0, 0.0, 0.0, -4.9, -2.9),
];

/// Phase s ∈ [0, 1) of a trial frame (right toe-off at frames 1 and 70).
#[inline]
pub fn frame_phase(frame: u32) -> f64 {
    (f64::from(frame - 1) / 69.0).rem_euclid(1.0)
}

/// The model's right-leg torques at 56.7 kg at the phase of trial frame `frame`, at the
/// gait's own stride duration (the comparison method of the module docs).
pub fn model_at_frame(gait: &GaitTrajectory, frame: u32) -> JointTorques {
    let d = gait.stride_duration;
    let body = BodyParameters::new(WINTER_BODY_MASS);
    joint_torques(gait, &body, frame_phase(frame) * d, d, None)
}

/// Winter's row in SPEC §2 torque signs (hip, knee, ankle; N·m) and GRF (x, y; N).
pub fn published_torques(row: &WinterRow) -> ([f64; 3], [f64; 2]) {
    let &(_, rx, ry, ankle, knee, hip) = row;
    ([hip, -knee, ankle], [rx, ry])
}

/// Model vs Winter on the tabulated frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinterComparison {
    /// RMS error / published range, per joint (hip, knee, ankle), in %.
    pub rms_percent_of_range: [f64; 3],
    /// RMS error per joint (N·m).
    pub rms: [f64; 3],
    /// Published range per joint (N·m).
    pub range: [f64; 3],
    /// RMS error of the right foot's GRF (x, y) over the tabulated frames, / body weight.
    pub grf_rms_bw: [f64; 2],
}

/// Compares the model's right-leg torques and GRF at 56.7 kg with [`WINTER_TABLE_A5`].
pub fn compare_with_winter(gait: &GaitTrajectory) -> WinterComparison {
    let (mut sum2, mut lo, mut hi) = ([0.0; 3], [f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let mut grf2 = [0.0; 2];
    for row in &WINTER_TABLE_A5 {
        let (published, grf) = published_torques(row);
        let model = model_at_frame(gait, row.0);
        let t = model.torques();
        for j in 0..3 {
            sum2[j] += (t[j] - published[j]).powi(2);
            lo[j] = lo[j].min(published[j]);
            hi[j] = hi[j].max(published[j]);
        }
        for (k, g) in grf2.iter_mut().enumerate() {
            *g += (model.grf[k] - grf[k]).powi(2);
        }
    }
    let n = WINTER_TABLE_A5.len() as f64;
    let rms = sum2.map(|s| (s / n).sqrt());
    let range = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let weight = WINTER_BODY_MASS * GRAVITY;
    WinterComparison {
        rms_percent_of_range: [
            100.0 * rms[0] / range[0],
            100.0 * rms[1] / range[1],
            100.0 * rms[2] / range[2],
        ],
        rms,
        range,
        grf_rms_bw: grf2.map(|s| (s / n).sqrt() / weight),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `cargo test --release --lib winter_reference -- --nocapture` prints the figures.
    #[test]
    fn comparison_with_winter_table() {
        let c = compare_with_winter(&GaitTrajectory::winter());
        let [hip, knee, ankle] = c.rms_percent_of_range;
        println!(
            "RMS error / published range: hip {hip:.1} %, knee {knee:.1} %, ankle {ankle:.1} % \
             (RMS {:.1}, {:.1}, {:.1} N·m; ranges {:.1}, {:.1}, {:.1} N·m); \
             right-foot GRF RMS x {:.3} BW, y {:.3} BW",
            c.rms[0],
            c.rms[1],
            c.rms[2],
            c.range[0],
            c.range[1],
            c.range[2],
            c.grf_rms_bw[0],
            c.grf_rms_bw[1]
        );
        // The figures of earlier variants of the estimate: docs/validation.md.
        assert!((hip - 14.2).abs() < 0.1, "{hip}");
        assert!((knee - 10.9).abs() < 0.1, "{knee}");
        assert!((ankle - 8.4).abs() < 0.1, "{ankle}");
        assert_eq!(c.range, [88.8, 71.6, 94.8].map(|r: f64| r));
    }

    /// The swing rows (frames 70–97; no ground reaction, kinematics and segment parameters
    /// only): the largest hip error is 6.9 N·m, 20.5 N·m when each angle had its own number
    /// of harmonics (the thigh then carried harmonics of the HAT angle, gait/fit.rs).
    #[test]
    fn swing_rows_follow_from_the_kinematics_within_7_nm() {
        let gait = GaitTrajectory::winter();
        let worst = WINTER_TABLE_A5
            .iter()
            .filter(|row| row.0 >= 70)
            .map(|row| {
                let (published, _) = published_torques(row);
                let model = model_at_frame(&gait, row.0);
                (model.torques()[0] - published[0]).abs()
            })
            .fold(0.0, f64::max);
        println!("largest swing-row hip error {worst:.2} N·m");
        assert!(worst < 7.0, "{worst}");
    }

    /// Heel contact: the model loads the right foot smoothly from zero at the heel-contact
    /// phase (as Winter's frame 97, no force yet, requires), but his frame 28 of the same
    /// phase already carries the heel-strike force (87 N up, 37 N forward) and a hip moment
    /// of −54.4 N·m. The two rows alone put the hip error at 10.4 % of its range over the
    /// 24 rows, whatever the other 22 rows do. At that phase the model's hip moment comes
    /// from the swing kinematics alone, so with these kinematics no force estimate that
    /// applies no force at heel contact (no heel-strike transient) can bring the hip within
    /// 10 %.
    #[test]
    fn the_heel_contact_pair_alone_puts_the_hip_above_10_percent() {
        let gait = GaitTrajectory::winter();
        let range = compare_with_winter(&gait).range[0];
        let sum2: f64 = WINTER_TABLE_A5
            .iter()
            .filter(|row| row.0 == 28 || row.0 == 97)
            .map(|row| {
                let model = model_at_frame(&gait, row.0);
                assert_eq!(model.grf[1], 0.0, "no vertical force at heel contact");
                (model.torques()[0] - published_torques(row).0[0]).powi(2)
            })
            .sum();
        let percent = 100.0 * (sum2 / WINTER_TABLE_A5.len() as f64).sqrt() / range;
        println!("rows 28 and 97 alone: hip {percent:.2} % of its range");
        assert!((percent - 10.4).abs() < 0.1, "{percent}");
    }

    /// Frames 28 and 97 are the same phase of the periodic model but Winter's hip moments
    /// there differ by 51.5 N·m (heel-strike force at 28, none yet at 97); with the swing
    /// frames, which no ground-reaction estimate touches, this bounds the hip error.
    #[test]
    fn table_rows_are_consistent() {
        assert_eq!(WINTER_TABLE_A5.len(), 24);
        for (k, row) in WINTER_TABLE_A5.iter().enumerate() {
            assert_eq!(row.0, 28 + 3 * k as u32);
            if row.0 >= 70 {
                assert_eq!((row.1, row.2), (0.0, 0.0));
            }
        }
        assert!((frame_phase(28) - frame_phase(97)).abs() < 1e-12);
        assert_eq!(frame_phase(70), 0.0);
    }
}
