//! Forward kinematics of the 7-segment planar model (SPEC §3–§4): HAT, and per side a
//! thigh, leg and foot, from the generalized coordinates (hip-marker position, HAT angle,
//! hip, knee and ankle angles) and their first and second time derivatives.
//!
//! Segment angles (CCW from +X, SPEC §3's definitions inverted):
//!
//!   θ_thigh = θ_HAT + φ_hip,   θ_leg = θ_thigh − φ_knee,   θ_foot = θ_leg + φ_ankle − 90°,
//!
//! and the same for ω = θ̇ and α = θ̈ (the relations are linear).
//!
//! A point fixed in a segment at body-frame offset r (R(θ) the rotation by θ,
//! J = R(90°)) moves with the segment's reference point o as
//!
//!   p = p_o + R(θ) r,
//!   v = v_o + ω J R(θ) r,
//!   a = a_o + α J R(θ) r − ω² R(θ) r,
//!
//! so all velocities and accelerations are analytic in (q, q̇, q̈): no finite differences.
//!
//! Chain: hip marker → knee = hip − L_thigh u(θ_thigh) → ankle = knee − L_leg u(θ_leg + δ)
//! → foot points (ankle + R(θ_foot) r_foot). The leg *angle* is the ankle → fibula-head
//! line but its length the ankle → knee marker distance; δ is the mean angle between the
//! two lines ([`LEG_KNEE_LINE_OFFSET`]).
//!
//! Simplifications, stated: the left leg is the right leg half a stride later (its joint
//! angles are the reference at t + t_f/2) and its hip is the same hip marker as the right
//! (pelvic width is out of the plane and pelvic rotation is neglected); the HAT is one rigid
//! body along the hip → rib-cage line (arms not modelled separately). This is the 7-segment
//! reduction of the paper's 12-body model.

use nalgebra::{Matrix2, Vector2};

use super::segments::{FOOT, HAT, HAT_LENGTH_PER_LOWER_LIMB, LEG, THIGH};
use crate::gait::{CoordinateSample, FourierSeries, GaitTrajectory, SegmentLengths};

/// Mean angle (rad) of the ankle → knee-marker line counter-clockwise from the
/// ankle → fibula-head line: +1.18° over Winter's Appendix A record (raw markers of
/// Table A.1, frames 1–106; s.d. 3.1°). The spread is not marker noise: the knee marker is a
/// point of the thigh, so the angle follows knee flexion (filtered stride: −2.1° … +6.9°,
/// correlation 0.987 with the knee angle) and this rigid vector puts the ankle up to 2.2 cm
/// ahead of its marker in mid-to-late stance (`gait::knee_marker`, feature `diagnostics`; a hinge
/// would fix the kinematics but not, with the estimated ground reaction, the published
/// moments: see the `ground_reaction` module docs).
pub const LEG_KNEE_LINE_OFFSET: f64 = 1.18 * std::f64::consts::PI / 180.0;

/// Position, velocity and acceleration of a point in the plane (m, m/s, m/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointKinematics {
    pub p: Vector2<f64>,
    pub v: Vector2<f64>,
    pub a: Vector2<f64>,
}

/// Angle (θ, ω, α in `q`, `dq`, `ddq`) and centre-of-mass kinematics of a segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentKinematics {
    pub angle: CoordinateSample,
    pub com: PointKinematics,
}

/// Clinical joint angles of one leg (rad, with rad/s and rad/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointKinematics {
    pub hip: CoordinateSample,
    pub knee: CoordinateSample,
    pub ankle: CoordinateSample,
}

/// The generalized coordinates of the whole body at one time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyState {
    /// Phase s ∈ [0, 1) of the right leg (0 = right toe-off).
    pub phase: f64,
    /// Absolute hip-marker position (m).
    pub hip_x: CoordinateSample,
    pub hip_y: CoordinateSample,
    /// HAT segment angle (rad, CCW from +X).
    pub hat: CoordinateSample,
    pub right: JointKinematics,
    pub left: JointKinematics,
}

impl BodyState {
    /// The reference gait at time `t` of a cycle of length `duration` (s); the left leg's
    /// joint angles are the reference half a cycle later.
    pub fn from_gait(gait: &GaitTrajectory, t: f64, duration: f64) -> Self {
        let s = gait.sample(t, duration);
        // The left leg's angles at phase s + ½ (only the three angle series are needed).
        let left_phase = (s.phase + 0.5).rem_euclid(1.0);
        let inv = 1.0 / duration;
        let at = |f: &FourierSeries| f.sample(left_phase, inv);
        BodyState {
            phase: s.phase,
            hip_x: s.hip_x,
            hip_y: s.hip_y,
            hat: s.hat,
            right: JointKinematics {
                hip: s.hip,
                knee: s.knee,
                ankle: s.ankle,
            },
            left: JointKinematics {
                hip: at(&gait.hip),
                knee: at(&gait.knee),
                ankle: at(&gait.ankle),
            },
        }
    }

    /// The same state with the right knee replaced, e.g. by the closed loop's actual knee
    /// angle, velocity and acceleration; hip, ankle, HAT and the left leg are unchanged.
    pub fn with_right_knee(mut self, knee: CoordinateSample) -> Self {
        self.right.knee = knee;
        self
    }
}

/// Lengths and foot geometry of the model (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Hip → knee.
    pub thigh: f64,
    /// Knee → ankle.
    pub leg: f64,
    /// Angle of the ankle → knee line from the leg-angle line (rad), see
    /// [`LEG_KNEE_LINE_OFFSET`].
    pub leg_offset: f64,
    /// Hip → shoulder (greater trochanter → glenohumeral joint), see
    /// [`HAT_LENGTH_PER_LOWER_LIMB`].
    pub hat: f64,
    /// Knee → ankle vector in the leg-angle frame, −L_leg (cos δ, sin δ).
    pub knee_to_ankle: Vector2<f64>,
    /// Foot landmarks in the foot frame, relative to the ankle.
    pub heel: Vector2<f64>,
    pub mt5: Vector2<f64>,
    pub toe: Vector2<f64>,
}

impl Geometry {
    pub fn new(segments: &SegmentLengths) -> Self {
        let f = &segments.foot;
        Geometry {
            thigh: segments.thigh,
            leg: segments.leg,
            leg_offset: LEG_KNEE_LINE_OFFSET,
            knee_to_ankle: -segments.leg
                * Vector2::new(LEG_KNEE_LINE_OFFSET.cos(), LEG_KNEE_LINE_OFFSET.sin()),
            hat: HAT_LENGTH_PER_LOWER_LIMB * (segments.thigh + segments.leg),
            heel: Vector2::new(f.heel[0], f.heel[1]),
            mt5: Vector2::new(f.mt5[0], f.mt5[1]),
            toe: Vector2::new(f.toe[0], f.toe[1]),
        }
    }

    /// The geometry of a trajectory: its segments and the body its trial describes
    /// (`# thigh_length = …`, `# height = …`), resolved by
    /// [`super::body_dimensions::BodyDimensions`]'s rule with no parameters given. For
    /// Winter's stride exactly [`Geometry::new`] of its segments.
    pub fn of(gait: &GaitTrajectory) -> Self {
        super::body_dimensions::BodyDimensions::default().geometry(gait)
    }

    /// Foot length for Table 4.1 (ankle → 5th metatarsal marker).
    pub fn foot_length(&self) -> f64 {
        self.mt5.norm()
    }

    /// Foot centre of mass in the foot frame: half-way from the ankle to the 5th
    /// metatarsal (Table 4.1: 0.5 of LMAL–MT2).
    pub fn foot_com(&self) -> Vector2<f64> {
        self.mt5 * FOOT.com_from_proximal
    }
}

/// Joint positions and segment kinematics of one leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegKinematics {
    pub hip: PointKinematics,
    pub knee: PointKinematics,
    pub ankle: PointKinematics,
    pub thigh: SegmentKinematics,
    pub leg: SegmentKinematics,
    pub foot: SegmentKinematics,
    /// R(θ_foot).
    pub foot_rotation: Matrix2<f64>,
}

impl LegKinematics {
    /// World position of a point given in the foot frame (relative to the ankle).
    pub fn foot_point(&self, r: Vector2<f64>) -> Vector2<f64> {
        self.ankle.p + self.foot_rotation * r
    }
}

/// The whole body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyKinematics {
    pub hat: SegmentKinematics,
    pub right: LegKinematics,
    pub left: LegKinematics,
}

/// R(θ).
#[inline]
pub fn rotation(theta: f64) -> Matrix2<f64> {
    let (s, c) = theta.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// J v: the vector rotated by +90°.
#[inline]
fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// The point at body-frame offset `r` of a segment at angle `theta` whose reference point
/// is `origin`: p = p_o + R r, v = v_o + ω J R r, a = a_o + α J R r − ω² R r;
/// `rot` is R(θ) = [`rotation`]`(theta.q)`, computed once per segment.
#[inline]
pub fn point_on_segment(
    origin: &PointKinematics,
    theta: &CoordinateSample,
    rot: &Matrix2<f64>,
    r: Vector2<f64>,
) -> PointKinematics {
    let rr = rot * r;
    let jr = perp(rr);
    PointKinematics {
        p: origin.p + rr,
        v: origin.v + theta.dq * jr,
        a: origin.a + theta.ddq * jr - theta.dq * theta.dq * rr,
    }
}

/// θ_a + θ_b (with derivatives).
#[inline]
fn add(a: CoordinateSample, b: CoordinateSample, sign: f64) -> CoordinateSample {
    CoordinateSample {
        q: a.q + sign * b.q,
        dq: a.dq + sign * b.dq,
        ddq: a.ddq + sign * b.ddq,
    }
}

/// Segment angles of a leg: θ_thigh = θ_HAT + φ_hip, θ_leg = θ_thigh − φ_knee,
/// θ_foot = θ_leg + φ_ankle − 90°.
pub fn segment_angles(hat: CoordinateSample, joints: &JointKinematics) -> [CoordinateSample; 3] {
    let thigh = add(hat, joints.hip, 1.0);
    let leg = add(thigh, joints.knee, -1.0);
    let mut foot = add(leg, joints.ankle, 1.0);
    foot.q -= std::f64::consts::FRAC_PI_2;
    [thigh, leg, foot]
}

/// Forward kinematics of one leg hanging from the hip point.
pub fn leg_kinematics(
    hip: &PointKinematics,
    hat: CoordinateSample,
    joints: &JointKinematics,
    geometry: &Geometry,
) -> LegKinematics {
    let [thigh, leg, foot] = segment_angles(hat, joints);
    let (r_thigh, r_leg, r_foot) = (rotation(thigh.q), rotation(leg.q), rotation(foot.q));
    let knee = point_on_segment(hip, &thigh, &r_thigh, Vector2::new(-geometry.thigh, 0.0));
    let thigh_com = point_on_segment(
        hip,
        &thigh,
        &r_thigh,
        Vector2::new(-THIGH.com_from_proximal * geometry.thigh, 0.0),
    );
    let knee_to_ankle = geometry.knee_to_ankle;
    let ankle = point_on_segment(&knee, &leg, &r_leg, knee_to_ankle);
    let leg_com = point_on_segment(&knee, &leg, &r_leg, LEG.com_from_proximal * knee_to_ankle);
    let foot_com = point_on_segment(&ankle, &foot, &r_foot, geometry.foot_com());
    LegKinematics {
        hip: *hip,
        knee,
        ankle,
        thigh: SegmentKinematics {
            angle: thigh,
            com: thigh_com,
        },
        leg: SegmentKinematics {
            angle: leg,
            com: leg_com,
        },
        foot: SegmentKinematics {
            angle: foot,
            com: foot_com,
        },
        foot_rotation: r_foot,
    }
}

/// Forward kinematics of the 7-segment body.
pub fn body_kinematics(state: &BodyState, geometry: &Geometry) -> BodyKinematics {
    let hip = PointKinematics {
        p: Vector2::new(state.hip_x.q, state.hip_y.q),
        v: Vector2::new(state.hip_x.dq, state.hip_y.dq),
        a: Vector2::new(state.hip_x.ddq, state.hip_y.ddq),
    };
    let hat_com = point_on_segment(
        &hip,
        &state.hat,
        &rotation(state.hat.q),
        Vector2::new(HAT.com_from_proximal * geometry.hat, 0.0),
    );
    BodyKinematics {
        hat: SegmentKinematics {
            angle: state.hat,
            com: hat_com,
        },
        right: leg_kinematics(&hip, state.hat, &state.right, geometry),
        left: leg_kinematics(&hip, state.hat, &state.left, geometry),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(t: f64) -> (BodyState, Geometry) {
        let gait = GaitTrajectory::winter();
        (
            BodyState::from_gait(&gait, t, gait.stride_duration),
            Geometry::new(&gait.segments),
        )
    }

    #[test]
    fn joint_angles_are_recovered_from_segment_angles() {
        let (s, g) = state(0.3);
        let k = body_kinematics(&s, &g);
        let r = &k.right;
        assert!((r.thigh.angle.q - k.hat.angle.q - s.right.hip.q).abs() < 1e-12);
        assert!((r.thigh.angle.q - r.leg.angle.q - s.right.knee.q).abs() < 1e-12);
        let ankle = r.foot.angle.q - r.leg.angle.q + std::f64::consts::FRAC_PI_2;
        assert!((ankle - s.right.ankle.q).abs() < 1e-12);
        assert!(((r.hip.p - r.knee.p).norm() - g.thigh).abs() < 1e-12);
        assert!(((r.knee.p - r.ankle.p).norm() - g.leg).abs() < 1e-12);
    }

    #[test]
    fn velocities_and_accelerations_match_finite_differences() {
        let gait = GaitTrajectory::winter();
        let g = Geometry::new(&gait.segments);
        let d = gait.stride_duration;
        let h = 1e-5;
        for &t in &[0.05, 0.3, 0.5, 0.8, 0.95] {
            let k = |t: f64| body_kinematics(&BodyState::from_gait(&gait, t, d), &g);
            let (km, k0, kp) = (k(t - h), k(t), k(t + h));
            let pts = |b: &BodyKinematics| {
                [
                    b.hat.com,
                    b.right.knee,
                    b.right.ankle,
                    b.right.foot.com,
                    b.left.leg.com,
                    b.left.foot.com,
                ]
            };
            for ((m, z), p) in pts(&km).iter().zip(pts(&k0).iter()).zip(pts(&kp).iter()) {
                let v = (p.p - m.p) / (2.0 * h);
                let a = (p.v - m.v) / (2.0 * h);
                assert!((v - z.v).norm() < 1e-5, "v {v} vs {}", z.v);
                assert!((a - z.a).norm() < 1e-4, "a {a} vs {}", z.a);
            }
        }
    }

    #[test]
    fn left_leg_is_right_leg_half_a_stride_later() {
        let gait = GaitTrajectory::winter();
        let d = gait.stride_duration;
        let a = BodyState::from_gait(&gait, 0.2, d);
        let b = BodyState::from_gait(&gait, 0.2 + 0.5 * d, d);
        assert!((a.left.knee.q - b.right.knee.q).abs() < 1e-12);
        assert!((a.left.ankle.ddq - b.right.ankle.ddq).abs() < 1e-9);
    }

    #[test]
    fn knee_override_changes_only_the_right_knee() {
        let (s, _) = state(0.4);
        let knee = CoordinateSample {
            q: 0.3,
            dq: -1.0,
            ddq: 5.0,
        };
        let o = s.with_right_knee(knee);
        assert_eq!(o.right.knee, knee);
        assert_eq!(o.right.hip, s.right.hip);
        assert_eq!(o.left, s.left);
        assert_eq!(o.hat, s.hat);
    }
}
