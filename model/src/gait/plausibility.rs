//! Plausibility of a user's gait trial (issue 20, part 3): checks that catch the mistakes a
//! converted trial typically carries, with the reason and the likely cause in the message.
//! Pure physics side (no file access, no FMI types): [`super::trial`] calls them while
//! fitting; the FMU logs the warnings under logStatusWarning at fmi2ExitInitializationMode
//! (still fmi2OK), the CLI prints them on stderr.
//!
//! **Errors** (the data cannot be what the header says; today's symptom would be a failed
//! Fourier fit), on the stride's rows:
//!
//! - an angle labelled `[rad]` with |value| > 2π ([`DEGREES_AS_RAD_VALUE`]) anywhere in the
//!   stride, or a knee labelled `[rad]` whose range over the stride exceeds π
//!   ([`DEGREES_AS_RAD_KNEE_RANGE`]): "looks like degrees: write 'knee [deg]'";
//! - a position labelled `[m]`: `hip_y` > 5 m ([`MM_AS_M_HIP_Y`]), or a range over the stride
//!   of `hip_x` or `cop_x` > 20 m ([`MM_AS_M_RANGE`]): "looks like millimetres: write
//!   'hip_y [mm]'".
//!
//! **Warnings** (the trial is used as given):
//!
//! - *negated knee*: the fitted knee is below −5° ([`NEGATED_KNEE_ANGLE`]) over more than
//!   50 % ([`NEGATED_KNEE_FRACTION`]) of the stride, or its mean over the stride is < 0
//!   (knee flexion is positive, SPEC §2; OpenSim's `knee_angle_r` is negative in flexion);
//! - *stride starts in stance*: with measured GRF, the mean `grf_y` over the first 5 %
//!   ([`STANCE_START_WINDOW`]) of the stride (at least its first row) is above 20 N
//!   ([`STANCE_START_FORCE`]): the stride must start at a right toe-off (the foot unloaded),
//!   not at heel contact;
//! - *hip height*: with the trial's `hip_y`, the right foot's lowest point (heel or toe, in
//!   the foot frame, through hip → knee → ankle → foot of
//!   [`crate::mechanics::kinematics`]) over stance (heel contact to toe-off) should
//!   touch the floor y = 0; more than 5 cm ([`HIP_HEIGHT_TOLERANCE`]) above or below it
//!   means the segment lengths or `hip_y` do not belong together.

use std::f64::consts::PI;
use std::fmt;

use super::{FourierSeries, GaitTrajectory};
use crate::mechanics::kinematics::{body_kinematics, BodyState, Geometry};

/// Knee angle (rad) below which a sample counts as hyper-extended: −5°.
pub const NEGATED_KNEE_ANGLE: f64 = -5.0 * PI / 180.0;
/// Share of the stride below [`NEGATED_KNEE_ANGLE`] above which the knee is called negated.
pub const NEGATED_KNEE_FRACTION: f64 = 0.5;
/// Mean vertical force (N) over the stride's first [`STANCE_START_WINDOW`] above which the
/// stride is called to start in stance.
pub const STANCE_START_FORCE: f64 = 20.0;
/// Phase window at the stride's start of the stance-start check.
pub const STANCE_START_WINDOW: f64 = 0.05;
/// Largest height (m) of the foot's lowest stance point above or below the floor.
pub const HIP_HEIGHT_TOLERANCE: f64 = 0.05;
/// Largest |angle| (rad) accepted in a `[rad]` column: 2π.
pub const DEGREES_AS_RAD_VALUE: f64 = 2.0 * PI;
/// Largest knee range (rad) over a stride accepted in a `[rad]` column: π.
pub const DEGREES_AS_RAD_KNEE_RANGE: f64 = PI;
/// Largest hip height (m) accepted in a `[m]` column.
pub const MM_AS_M_HIP_Y: f64 = 5.0;
/// Largest range (m) over a stride of `hip_x` or `cop_x` accepted in a `[m]` column.
pub const MM_AS_M_RANGE: f64 = 20.0;

/// Which check a warning comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WarningKind {
    NegatedKnee,
    StartsInStance,
    HipHeight,
}

/// A plausibility warning: where (lines of the stride, column) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialWarning {
    pub kind: WarningKind,
    /// 1-based text lines the warning is about (first, last).
    pub lines: (u64, u64),
    /// 1-based column and its header name.
    pub column: Option<(usize, String)>,
    pub message: String,
}

impl fmt::Display for TrialWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (a, b) = self.lines;
        let lines = if a == b {
            format!("line {a}")
        } else {
            format!("lines {a}-{b}")
        };
        match &self.column {
            Some((c, n)) => write!(f, "{lines}, column {c} ({n}): {}", self.message),
            None => write!(f, "{lines}: {}", self.message),
        }
    }
}

/// Samples of the stride on which the fitted series are judged (uniform in phase).
const GRID: usize = 1000;

/// The negated-knee rule on the fitted knee series (rad): `Some((fraction below −5°,
/// mean))` when it fires.
pub fn negated_knee(knee: &FourierSeries) -> Option<(f64, f64)> {
    let values: Vec<f64> = (0..GRID)
        .map(|k| knee.value(k as f64 / GRID as f64))
        .collect();
    let below = values.iter().filter(|&&q| q < NEGATED_KNEE_ANGLE).count() as f64 / GRID as f64;
    let mean = values.iter().sum::<f64>() / GRID as f64;
    (below > NEGATED_KNEE_FRACTION || mean < 0.0).then_some((below, mean))
}

/// The warning of [`negated_knee`], about the stride's `lines` and the knee's file column.
pub fn check_knee_sign(
    knee: &FourierSeries,
    lines: (u64, u64),
    column: usize,
) -> Option<TrialWarning> {
    let (below, mean) = negated_knee(knee)?;
    Some(TrialWarning {
        kind: WarningKind::NegatedKnee,
        lines,
        column: Some((column, "knee".to_string())),
        message: format!(
            "the knee is below -5 deg over {:.0} % of the stride and its mean is {:.1} deg: \
             knee flexion is positive here (SPEC §2), so this looks like a negated knee \
             (e.g. OpenSim's knee_angle_r, negative in flexion: write knee = -knee_angle_r); \
             rule: warned when more than 50 % of the stride is below -5 deg or the mean is < 0",
            100.0 * below,
            mean.to_degrees()
        ),
    })
}

/// The stance-start rule on the stride's rows: `phase` and `grf_y` (N) per row, `lines`
/// their text lines; `after` the rows after the stride (phase ≥ 1 excluded), `grf_column`
/// the file column of grf_y. Fires when the mean force over the first
/// [`STANCE_START_WINDOW`] of the stride exceeds [`STANCE_START_FORCE`].
pub fn check_stance_start(
    phase: &[f64],
    grf_y: &[f64],
    lines: &[u64],
    time: &[f64],
    column: usize,
) -> Option<TrialWarning> {
    let n = phase
        .iter()
        .take_while(|&&s| s < STANCE_START_WINDOW)
        .count()
        .max(1)
        .min(grf_y.len());
    if n == 0 {
        return None;
    }
    let mean = grf_y[..n].iter().sum::<f64>() / n as f64;
    if mean <= STANCE_START_FORCE {
        return None;
    }
    // Where the loaded foot first unloads: a likely toe-off to start from.
    let loaded = grf_y
        .iter()
        .position(|&f| f > STANCE_START_FORCE)
        .unwrap_or(0);
    let unload = grf_y[loaded..]
        .iter()
        .position(|&f| f < STANCE_START_FORCE)
        .map(|k| k + loaded)
        .map(|k| {
            format!(
                "; grf_y first falls below {STANCE_START_FORCE} N at t = {} s (line {}), \
                 a likely toe-off: set '# toe_off = {}'",
                time[k], lines[k], time[k]
            )
        })
        .unwrap_or_default();
    Some(TrialWarning {
        kind: WarningKind::StartsInStance,
        lines: (lines[0], lines[n - 1]),
        column: Some((column, "grf_y".to_string())),
        message: format!(
            "the right foot carries {mean:.0} N on average over the first {:.0} % of the stride: \
             the stride should start at a right toe-off (the foot unloaded; SPEC §3), not at heel \
             contact{unload}; rule: warned when the mean grf_y over the first 5 % of the stride \
             is above {STANCE_START_FORCE} N",
            100.0 * STANCE_START_WINDOW
        ),
    })
}

/// Height above the floor (m) of the right foot's lowest point over stance, and the phase
/// where it is lowest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorClearance {
    /// min over stance of min(heel y, toe y) (m; > 0: the foot floats above the floor).
    pub lowest: f64,
    pub phase: f64,
}

/// The right foot's lowest point (heel or toe of `geometry`, in the foot frame, through
/// hip → knee → ankle → foot) over stance (heel contact to toe-off) of `gait`.
pub fn floor_clearance(gait: &GaitTrajectory, geometry: &Geometry) -> FloorClearance {
    let d = gait.stride_duration;
    let hc = gait.heel_contact_phase;
    let mut best = FloorClearance {
        lowest: f64::INFINITY,
        phase: hc,
    };
    for k in 0..=GRID {
        let phase = hc + (1.0 - hc) * k as f64 / GRID as f64;
        // Phase 1 is the next toe-off: sample just before it.
        let phase = phase.min(1.0 - 1e-9);
        let state = BodyState::from_gait(gait, phase * d, d);
        let leg = body_kinematics(&state, geometry).right;
        let y = leg
            .foot_point(geometry.heel)
            .y
            .min(leg.foot_point(geometry.toe).y);
        if y < best.lowest {
            best = FloorClearance { lowest: y, phase };
        }
    }
    best
}

/// The hip-height rule: the warning when the foot's lowest stance point of
/// [`floor_clearance`] is more than [`HIP_HEIGHT_TOLERANCE`] above or below the floor;
/// `lines` the stride's, `column` the file column of hip_y.
pub fn check_hip_height(
    gait: &GaitTrajectory,
    geometry: &Geometry,
    lines: (u64, u64),
    column: usize,
) -> Option<TrialWarning> {
    let c = floor_clearance(gait, geometry);
    if c.lowest.abs() <= HIP_HEIGHT_TOLERANCE {
        return None;
    }
    let (how, by) = if c.lowest > 0.0 {
        ("above", c.lowest)
    } else {
        ("below", -c.lowest)
    };
    Some(TrialWarning {
        kind: WarningKind::HipHeight,
        lines,
        column: Some((column, "hip_y".to_string())),
        message: format!(
            "with this hip_y and the model's segment lengths (thigh {:.3} m, leg {:.3} m, heel \
             {:.3} m and toe {:.3} m below the ankle), the right foot's lowest point over stance \
             is {:.1} cm {how} the floor (at t = {:.3} s; tolerance {:.0} cm): the segment \
             lengths (settings thigh_length, leg_length, ankle_height, ... or the patient.* \
             parameters) or hip_y are likely wrong",
            geometry.thigh,
            geometry.leg,
            -geometry.heel.y,
            -geometry.toe.y,
            100.0 * by,
            c.phase * gait.stride_duration,
            100.0 * HIP_HEIGHT_TOLERANCE
        ),
    })
}

/// What a column measures, for the unit checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnitCheck {
    /// An angle labelled `[rad]` (the knee also by its range).
    Radians { knee: bool },
    /// `hip_y` labelled `[m]` (by its values).
    HipHeightMetres,
    /// `hip_x` or `cop_x` labelled `[m]` (by their range).
    PositionMetres,
}

/// Where and why a column's values look like the wrong unit: (index of the row, message).
/// `name` is the column's name, `values` its stride rows in the file's unit.
pub fn unit_mistake(name: &str, check: UnitCheck, values: &[f64]) -> Option<(usize, String)> {
    let argmax = |f: &dyn Fn(f64) -> f64| {
        values
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |b, (k, &v)| {
                if f(v) > b.1 {
                    (k, f(v))
                } else {
                    b
                }
            })
    };
    let range = || {
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        hi - lo
    };
    match check {
        UnitCheck::Radians { knee } => {
            // The first row beyond 2π.
            if let Some(k) = values.iter().position(|v| v.abs() > DEGREES_AS_RAD_VALUE) {
                return Some((
                    k,
                    format!(
                        "{name} [rad] is {:.4} here, beyond 2π rad (360 deg): the values look like \
                         degrees: write '{name} [deg]'",
                        values[k]
                    ),
                ));
            }
            let r = range();
            if knee && r > DEGREES_AS_RAD_KNEE_RANGE {
                let (k, _) = argmax(&|v| v);
                return Some((
                    k,
                    format!(
                        "{name} [rad] spans {r:.4} rad over the stride (its maximum here), more than \
                         π rad (180 deg) a knee can move: the values look like degrees: write \
                         '{name} [deg]'"
                    ),
                ));
            }
            None
        }
        UnitCheck::HipHeightMetres => {
            // The first row above 5 m.
            values.iter().position(|&v| v > MM_AS_M_HIP_Y).map(|k| {
                (
                    k,
                    format!(
                        "{name} [m] is {} here, a hip more than {MM_AS_M_HIP_Y} m above the floor: \
                         the values look like millimetres: write '{name} [mm]'",
                        values[k]
                    ),
                )
            })
        }
        UnitCheck::PositionMetres => {
            let r = range();
            (r > MM_AS_M_RANGE).then(|| {
                let (k, _) = argmax(&|v| v);
                (
                    k,
                    format!(
                        "{name} [m] spans {r} m over one stride (its maximum here), more than \
                         {MM_AS_M_RANGE} m: the values look like millimetres: write '{name} [mm]'"
                    ),
                )
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::borrow::Cow;

    fn series(mean: f64, amplitude: f64) -> FourierSeries {
        FourierSeries::new(mean, vec![amplitude], vec![0.0]).expect("series")
    }

    /// Winter's knee passes; negated it fires (mean < 0 and mostly below −5°); a knee mostly
    /// hyper-extended with a positive mean fires by the 50 % rule alone.
    #[test]
    fn negated_knee_rule() {
        let w = GaitTrajectory::winter();
        assert_eq!(negated_knee(&w.knee), None);
        let mut neg = w.knee.clone();
        neg.mean = -neg.mean;
        neg.cos = Cow::Owned(neg.cos.iter().map(|c| -c).collect());
        neg.sin = Cow::Owned(neg.sin.iter().map(|c| -c).collect());
        let (below, mean) = negated_knee(&neg).expect("negated");
        assert!(below > 0.5 && mean < 0.0, "{below} {mean}");
        let w = check_knee_sign(&neg, (4, 203), 3).expect("warning");
        assert_eq!(w.kind, WarningKind::NegatedKnee);
        assert!(
            w.to_string()
                .starts_with("lines 4-203, column 3 (knee): the knee is below -5 deg over"),
            "{w}"
        );
        // Hyper-extended throughout (−6° ± 0.5°) fires; a knee at 1° ± 5.5° (never below
        // −5°, mean > 0) does not.
        let mostly_hyper = series((-6f64).to_radians(), 0.5f64.to_radians());
        assert!(negated_knee(&mostly_hyper).is_some());
        assert_eq!(
            negated_knee(&series(1f64.to_radians(), 5.5f64.to_radians())),
            None
        );
    }

    #[test]
    fn stance_start_rule() {
        let phase: Vec<f64> = (0..100).map(|k| k as f64 / 100.0).collect();
        let time: Vec<f64> = phase.iter().map(|s| s * 1.1).collect();
        let lines: Vec<u64> = (4..104).collect();
        // Toe-off start: swing first (0 N), stance from 0.4.
        let toe_off: Vec<f64> = phase
            .iter()
            .map(|&s| if s > 0.4 { 700.0 } else { 0.0 })
            .collect();
        assert_eq!(check_stance_start(&phase, &toe_off, &lines, &time, 9), None);
        // 15 N over the window is below the threshold.
        let light = vec![15.0; 100];
        assert_eq!(check_stance_start(&phase, &light, &lines, &time, 9), None);
        // Heel-contact start: loaded from the first row, unloaded from 0.6.
        let heel: Vec<f64> = phase
            .iter()
            .map(|&s| if s < 0.6 { 30.0 + 6000.0 * s } else { 0.0 })
            .collect();
        let w = check_stance_start(&phase, &heel, &lines, &time, 9).expect("warning");
        assert_eq!(w.kind, WarningKind::StartsInStance);
        assert_eq!(w.lines, (4, 8));
        let text = w.to_string();
        assert!(
            text.starts_with("lines 4-8, column 9 (grf_y): the right foot carries 150 N"),
            "{text}"
        );
        assert!(text.contains("at t = 0.66 s (line 64)"), "{text}");
    }

    /// Winter's stride with its own geometry touches the floor within the tolerance; the
    /// hip raised by 10 cm puts the foot 10 cm higher (the clearance is linear in hip_y), and
    /// a thigh 12 cm longer puts it below.
    #[test]
    fn hip_height_rule() {
        let w = GaitTrajectory::winter();
        let g = Geometry::new(&w.segments);
        let base = floor_clearance(&w, &g);
        println!(
            "Winter: lowest stance foot point {:.4} m at phase {:.3}",
            base.lowest, base.phase
        );
        assert!(base.lowest.abs() < HIP_HEIGHT_TOLERANCE, "{base:?}");
        assert_eq!(check_hip_height(&w, &g, (4, 203), 6), None);
        let mut raised = w.clone();
        raised.hip_y.mean += 0.10;
        let c = floor_clearance(&raised, &g);
        assert!((c.lowest - base.lowest - 0.10).abs() < 1e-9, "{c:?}");
        let warning = check_hip_height(&raised, &g, (4, 203), 6).expect("warning");
        assert_eq!(warning.kind, WarningKind::HipHeight);
        let text = warning.to_string();
        assert!(
            text.contains(&format!("{:.1} cm above the floor", 100.0 * c.lowest)),
            "{text}"
        );
        let mut long = w.segments;
        long.thigh += 0.12;
        let text = check_hip_height(&w, &Geometry::new(&long), (4, 203), 6)
            .expect("warning")
            .to_string();
        assert!(text.contains("cm below the floor"), "{text}");
    }

    #[test]
    fn unit_mistakes() {
        let deg: Vec<f64> = (0..50).map(|k| 5.0 + 60.0 * (k as f64 / 49.0)).collect();
        let (k, m) = unit_mistake("knee", UnitCheck::Radians { knee: true }, &deg).expect("deg");
        assert_eq!(k, 2, "the first row beyond 2π");
        assert!(m.contains("look like degrees: write 'knee [deg]'"), "{m}");
        // A knee of 0..4 "rad" passes the 2π rule but not the range rule.
        let wide: Vec<f64> = (0..50).map(|k| 4.0 * k as f64 / 49.0).collect();
        let (_, m) = unit_mistake("knee", UnitCheck::Radians { knee: true }, &wide).expect("range");
        assert!(m.contains("spans 4.0000 rad"), "{m}");
        assert_eq!(
            unit_mistake("hip", UnitCheck::Radians { knee: false }, &wide),
            None
        );
        let rad: Vec<f64> = deg.iter().map(|d| d.to_radians()).collect();
        assert_eq!(
            unit_mistake("knee", UnitCheck::Radians { knee: true }, &rad),
            None
        );
        assert!(unit_mistake("hip_y", UnitCheck::HipHeightMetres, &[0.9, 950.0]).is_some());
        assert_eq!(
            unit_mistake("hip_y", UnitCheck::HipHeightMetres, &[0.9, 1.1]),
            None
        );
        assert!(unit_mistake("hip_x", UnitCheck::PositionMetres, &[100.0, 1500.0]).is_some());
        assert_eq!(
            unit_mistake("hip_x", UnitCheck::PositionMetres, &[0.1, 1.5]),
            None
        );
    }
}
