//! Ground reaction force (GRF) and centre of pressure (CoP) estimated from whole-body
//! kinematics (SPEC §4), for trials without force-plate data.
//!
//! **Total external force.** Newton's second law for the 7 segments, the ground being the
//! only external contact:
//!
//!   F_ext = Σᵢ mᵢ (aᵢ − g),   g = (0, −9.81) m/s².
//!
//! **Contact phases.** Right foot: heel contact at s_hc (27/69 in Winter's trial), toe-off
//! at s = 0 ≡ 1. Left foot: the same half a stride later (heel contact s_hc − ½, toe-off ½).
//! Double support: [s_hc, ½] (right loading, left unloading) and [s_hc + ½, 1] (left
//! loading, right unloading).
//!
//! **Double-support split.** With u ∈ [0, 1] the fraction of the double-support interval
//! elapsed, the loading foot takes the share S(u) of F_ext and the unloading foot 1 − S(u),
//! S(u) = u³(10 − 15u + 6u²) (quintic smoothstep: S, S′ and S″ continuous, so the shares
//! join the single-support values 0 and 1 without a kink). The same share is used for both
//! force components. Single support: all of F_ext on the stance foot; no force on a foot in
//! swing.
//!
//! **CoP, foot-roll model (the one used).** Over a foot's stance (fraction τ ∈ [0, 1] from
//! heel contact to toe-off) a point moves linearly in the foot frame from the heel marker to
//! the toe marker, r(τ) = r_heel + τ (r_toe − r_heel); the CoP is its vertical projection on
//! the floor y = 0 (Winter's markers are 2–3 cm above it).
//!
//! **CoP, whole-body moment balance (the alternative, for comparison).** Moments about the
//! origin give x_cop = M / F_ext,y with M = Σᵢ [rᵢ × mᵢ (aᵢ − g) + Iᵢ αᵢ]. It needs the
//! HAT's angular acceleration and the arms, which are not measured, and divides by a
//! vanishing vertical force near toe-off; on Winter's trial it leaves the foot.
//!
//! **Horizontal force: inverted pendulum (the one used).** Σ mᵢ aᵢ,ₓ from these markers
//! gives implausible stance torques (the greater-trochanter marker rides on the femur). So
//! each foot's force is directed from its CoP to an aim point a = c + (δ, 0) near the
//! whole-body centre of mass c = Σ mᵢ rᵢ / M:
//!
//!   F_foot,x = F_foot,y (c_x + δ − x_cop)/(c_y − y_cop),   F_foot,y = share · Σ mᵢ (aᵢ,y + g).
//!
//! δ = [`PENDULUM_AIM_OFFSET_X`] zeroes the net horizontal impulse over the stride, as steady
//! walking requires (test `pendulum_impulse_balance`, from the trial's kinematics alone).
//! The vertical balance holds to round-off and the ground reaction has zero moment about a.
//! The horizontal balance does not close: the legs' Newton–Euler chains are exact, so the
//! difference ΔFₓ = F_R,x + F_L,x − Σ mᵢ aᵢ,ₓ lands on the HAT (test `pendulum_balances`).
//! [`HorizontalModel`] also keeps the whole-body sum for comparison.
//!
//! Why these models were chosen, the figures against Winter's published moments, the
//! candidates measured and not adopted, and what bounds the estimate: docs/validation.md.

use nalgebra::Vector2;

use super::kinematics::{
    body_kinematics, BodyKinematics, BodyState, Geometry, LegKinematics, SegmentKinematics,
};
use super::segments::{BodyParameters, SegmentFractions, FOOT, GRAVITY, HAT, LEG, THIGH};
use crate::gait::GaitTrajectory;

/// Height of the floor (m) in the trial's coordinates.
pub const FLOOR_Y: f64 = 0.0;

/// Which CoP estimate to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CopModel {
    /// Heel → toe roll over the stance (default, robust).
    #[default]
    FootRoll,
    /// Whole-body moment balance (noisy; falls back to the foot roll when the foot's
    /// vertical force is below [`MIN_MOMENT_BALANCE_FORCE`]). A diagnostic for the tests
    /// (feature `diagnostics`), not in the shipped binary.
    #[cfg(any(test, feature = "diagnostics"))]
    MomentBalance,
}

/// Smallest vertical force (N) on the right foot for which the moment-balance CoP is used.
#[cfg(any(test, feature = "diagnostics"))]
pub const MIN_MOMENT_BALANCE_FORCE: f64 = 20.0;

/// How the horizontal ground reaction force is estimated (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HorizontalModel {
    /// Each foot's force points from its CoP to the whole-body CoM (default).
    #[default]
    Pendulum,
    /// Fₓ = Σ mᵢ aᵢ,ₓ split like the vertical force (marker-driven, implausible here).
    WholeBody,
}

/// Smallest CoM height above a CoP (m) used in the pendulum direction, so that a
/// degenerate posture of a user trial cannot divide by ~0 (Winter's trial: ≈ 0.88 m).
pub const MIN_PENDULUM_HEIGHT: f64 = 0.2;

/// The ground reaction on one foot: force (N) and its point of application on the floor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundReaction {
    pub force: Vector2<f64>,
    pub cop: Vector2<f64>,
}

/// The estimated ground reaction of both feet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundReactionEstimate {
    /// F_ext = Σ mᵢ(aᵢ − g) (N) of the segment kinematics; with
    /// [`HorizontalModel::Pendulum`] its x component is *not* the one applied (that is
    /// `right.force.x + left.force.x`); the y component always is.
    pub total: Vector2<f64>,
    /// Whole-body centre of mass (m).
    pub com: Vector2<f64>,
    /// Share of F_ext on the right foot, ∈ [0, 1].
    pub right_share: f64,
    pub right: GroundReaction,
    pub left: GroundReaction,
}

/// S(u) = u³(10 − 15u + 6u²), clamped to [0, 1].
#[inline]
pub fn smoothstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 + u * (-15.0 + 6.0 * u))
}

/// Right-foot share of the total force at phase `s` (0 = right toe-off) with right heel
/// contact at `heel_contact` ∈ (0, ½]; the left foot takes 1 − share.
pub fn right_share(s: f64, heel_contact: f64) -> f64 {
    let s = s.rem_euclid(1.0);
    let ds = 0.5 - heel_contact;
    if s < heel_contact {
        0.0
    } else if s < 0.5 {
        if ds > 0.0 {
            smoothstep((s - heel_contact) / ds)
        } else {
            1.0
        }
    } else if s < heel_contact + 0.5 {
        1.0
    } else if ds > 0.0 {
        1.0 - smoothstep((s - heel_contact - 0.5) / ds)
    } else {
        0.0
    }
}

/// Fraction τ ∈ [0, 1] of the stance elapsed at phase `s` for a foot with heel contact at
/// `heel_contact` and toe-off at 0 ≡ 1 (its own phase).
#[inline]
pub fn stance_fraction(s: f64, heel_contact: f64) -> f64 {
    let stance = 1.0 - heel_contact;
    if stance <= 0.0 {
        return 0.0;
    }
    ((s.rem_euclid(1.0) - heel_contact) / stance).clamp(0.0, 1.0)
}

/// Foot-roll CoP of a foot at stance fraction τ: the floor point below
/// r_heel + τ (r_toe − r_heel) of the foot frame.
pub fn foot_roll_cop(leg: &LegKinematics, geometry: &Geometry, tau: f64) -> Vector2<f64> {
    let r = geometry.heel + tau * (geometry.toe - geometry.heel);
    let p = leg.foot_point(r);
    Vector2::new(p.x, FLOOR_Y)
}

/// Mass and inertia of every segment, in the order HAT, right thigh, leg, foot, left thigh,
/// leg, foot, together with its kinematics.
fn segments<'a>(
    kin: &'a BodyKinematics,
    body: &BodyParameters,
    geometry: &Geometry,
) -> [(f64, f64, &'a SegmentKinematics); 7] {
    let one = |f: &SegmentFractions, length: f64, s: &'a SegmentKinematics| {
        let i = f.inertia(body.mass, length);
        (i.mass, i.inertia, s)
    };
    let foot = geometry.foot_length();
    [
        one(&HAT, geometry.hat, &kin.hat),
        one(&THIGH, geometry.thigh, &kin.right.thigh),
        one(&LEG, geometry.leg, &kin.right.leg),
        one(&FOOT, foot, &kin.right.foot),
        one(&THIGH, geometry.thigh, &kin.left.thigh),
        one(&LEG, geometry.leg, &kin.left.leg),
        one(&FOOT, foot, &kin.left.foot),
    ]
}

#[inline]
fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// F_ext = Σᵢ mᵢ(aᵢ − g) and M = Σᵢ [rᵢ × mᵢ(aᵢ − g) + Iᵢ αᵢ] about the origin.
pub fn external_force_and_moment(
    kin: &BodyKinematics,
    body: &BodyParameters,
    geometry: &Geometry,
) -> (Vector2<f64>, f64) {
    let (force, moment, _) = force_moment_and_com(kin, body, geometry);
    (force, moment)
}

/// F_ext, M (as [`external_force_and_moment`]) and the whole-body CoM Σ mᵢ rᵢ / Σ mᵢ.
pub fn force_moment_and_com(
    kin: &BodyKinematics,
    body: &BodyParameters,
    geometry: &Geometry,
) -> (Vector2<f64>, f64, Vector2<f64>) {
    let g = Vector2::new(0.0, -GRAVITY);
    let mut force = Vector2::zeros();
    let mut moment = 0.0;
    let mut first_moment = Vector2::zeros();
    let mut mass = 0.0;
    for (m, inertia, s) in segments(kin, body, geometry) {
        let f = m * (s.com.a - g);
        force += f;
        moment += cross(s.com.p, f) + inertia * s.angle.ddq;
        first_moment += m * s.com.p;
        mass += m;
    }
    (force, moment, first_moment / mass)
}

/// Horizontal offset (m) of the pendulum's aim point from the kinematic whole-body CoM,
/// chosen so that the net horizontal impulse of both feet over the embedded stride vanishes
/// (steady walking: the mean forward speed does not change from stride to stride).
/// Aimed at the kinematic CoM itself the ground reaction pushed forward on net,
/// +0.029 BW·s per stride (test `pendulum_impulse_balance`), i.e. the CoM estimated from the
/// markers sits on average 2.6 cm ahead of where the forces say it is (arms, trunk mass
/// along the hip → rib-cage line). Computed from the trial's own kinematics, not from any
/// force-plate data.
pub const PENDULUM_AIM_OFFSET_X: f64 = -0.0264;

/// The pendulum aim point for the whole-body CoM `com`.
#[inline]
pub fn pendulum_aim(com: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(com.x + PENDULUM_AIM_OFFSET_X, com.y)
}

/// The pendulum force of a foot with vertical force `fy` at `cop`: directed at the aim
/// point [`pendulum_aim`] of `com`.
#[inline]
fn pendulum_force(fy: f64, cop: Vector2<f64>, com: Vector2<f64>) -> Vector2<f64> {
    let aim = pendulum_aim(com);
    let height = (aim.y - cop.y).max(MIN_PENDULUM_HEIGHT);
    Vector2::new(fy * (aim.x - cop.x) / height, fy)
}

/// Net horizontal impulse (N·s) of both feet over one stride of `gait` at its own duration
/// when the pendulum aims at `com + (offset, 0)`, and its derivative with respect to
/// `offset` (the impulse is linear in it): (impulse, d impulse / d offset).
pub fn pendulum_impulse(
    gait: &crate::gait::GaitTrajectory,
    body: &BodyParameters,
    samples: usize,
) -> (f64, f64) {
    let geometry = Geometry::of(gait);
    let d = gait.stride_duration;
    let n = samples.max(2);
    let (mut at_com, mut slope) = (0.0, 0.0);
    for k in 0..n {
        let (_, _, e) = estimate_on_stride(
            gait,
            &geometry,
            body,
            d * k as f64 / n as f64,
            CopModel::FootRoll,
            HorizontalModel::default(),
        );
        for f in [&e.right, &e.left] {
            let h = (e.com.y - f.cop.y).max(MIN_PENDULUM_HEIGHT);
            at_com += f.force.y * (e.com.x - f.cop.x) / h;
            slope += f.force.y / h;
        }
    }
    let dt = d / n as f64;
    (at_com * dt, slope * dt)
}

/// Ground reaction of both feet at right-leg phase `phase`, horizontal force by the
/// default [`HorizontalModel::Pendulum`].
pub fn estimate(
    kin: &BodyKinematics,
    body: &BodyParameters,
    geometry: &Geometry,
    phase: f64,
    heel_contact: f64,
    model: CopModel,
) -> GroundReactionEstimate {
    estimate_with(
        kin,
        body,
        geometry,
        phase,
        heel_contact,
        model,
        HorizontalModel::default(),
    )
}

/// The gait's own stride at time `t` (a cycle of its `stride_duration`): the body state,
/// its kinematics and the ground reaction with the trajectory's heel contact.
pub fn estimate_on_stride(
    gait: &GaitTrajectory,
    geometry: &Geometry,
    body: &BodyParameters,
    t: f64,
    model: CopModel,
    horizontal: HorizontalModel,
) -> (BodyState, BodyKinematics, GroundReactionEstimate) {
    let d = gait.stride_duration;
    let state = BodyState::from_gait(gait, t, d);
    let kin = body_kinematics(&state, geometry);
    let grf = estimate_with(
        &kin,
        body,
        geometry,
        state.phase,
        gait.heel_contact_phase,
        model,
        horizontal,
    );
    (state, kin, grf)
}

/// Ground reaction of both feet at right-leg phase `phase` with a chosen horizontal model.
pub fn estimate_with(
    kin: &BodyKinematics,
    body: &BodyParameters,
    geometry: &Geometry,
    phase: f64,
    heel_contact: f64,
    model: CopModel,
    horizontal: HorizontalModel,
) -> GroundReactionEstimate {
    // The whole-body moment feeds only the moment-balance CoP (a diagnostic).
    #[cfg_attr(not(any(test, feature = "diagnostics")), allow(unused_variables))]
    let (total, moment, com) = force_moment_and_com(kin, body, geometry);
    let share = right_share(phase, heel_contact);
    let right_force = share * total;
    let left_force = (1.0 - share) * total;
    let right_cop = foot_roll_cop(&kin.right, geometry, stance_fraction(phase, heel_contact));
    let left_cop = foot_roll_cop(
        &kin.left,
        geometry,
        stance_fraction(phase + 0.5, heel_contact),
    );
    let right_cop = match model {
        CopModel::FootRoll => right_cop,
        #[cfg(any(test, feature = "diagnostics"))]
        CopModel::MomentBalance if right_force.y > MIN_MOMENT_BALANCE_FORCE => {
            // M = x_R F_R,y + x_L F_L,y (both CoPs on the floor y = 0).
            let x = (moment - left_cop.x * left_force.y) / right_force.y;
            Vector2::new(x, FLOOR_Y)
        }
        #[cfg(any(test, feature = "diagnostics"))]
        CopModel::MomentBalance => right_cop,
    };
    // The CoPs lie on the floor, so the moment balance above does not involve Fₓ.
    let (right_force, left_force) = match horizontal {
        HorizontalModel::WholeBody => (right_force, left_force),
        HorizontalModel::Pendulum => (
            pendulum_force(right_force.y, right_cop, com),
            pendulum_force(left_force.y, left_cop, com),
        ),
    };
    GroundReactionEstimate {
        total,
        com,
        right_share: share,
        right: GroundReaction {
            force: right_force,
            cop: right_cop,
        },
        left: GroundReaction {
            force: left_force,
            cop: left_cop,
        },
    }
}

/// Difference of the two CoP models over the right foot's single support, where the
/// moment balance determines the right CoP alone.
#[cfg(any(test, feature = "diagnostics"))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CopComparison {
    /// RMS of x_moment − x_roll (m).
    pub rms: f64,
    /// Largest |x_moment − x_roll| (m).
    pub max_abs: f64,
    /// Mean of x_moment − x_roll (m).
    pub mean: f64,
    /// Travel of the foot-roll CoP over the right stance, heel contact → toe-off (m).
    pub foot_roll_travel: f64,
}

/// Compares the CoP models on `gait` at its own duration, on `samples` phases of the right
/// single support [½, s_hc + ½].
#[cfg(any(test, feature = "diagnostics"))]
pub fn cop_model_comparison(
    gait: &crate::gait::GaitTrajectory,
    body: &BodyParameters,
    samples: usize,
) -> CopComparison {
    let geometry = Geometry::of(gait);
    let hc = gait.heel_contact_phase;
    let d = gait.stride_duration;
    let at = |s: f64, model| {
        estimate_on_stride(
            gait,
            &geometry,
            body,
            s * d,
            model,
            HorizontalModel::default(),
        )
        .2
    };
    let n = samples.max(2);
    let (mut sum, mut sum2, mut max_abs) = (0.0, 0.0, 0.0f64);
    for k in 0..n {
        let s = 0.5 + hc * k as f64 / (n - 1) as f64;
        let e = at(s, CopModel::MomentBalance).right.cop.x - at(s, CopModel::FootRoll).right.cop.x;
        sum += e;
        sum2 += e * e;
        max_abs = max_abs.max(e.abs());
    }
    let first = at(hc, CopModel::FootRoll).right.cop.x;
    let last = at(1.0 - 1e-9, CopModel::FootRoll).right.cop.x;
    CopComparison {
        rms: (sum2 / n as f64).sqrt(),
        max_abs,
        mean: sum / n as f64,
        foot_roll_travel: last - first,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::GaitTrajectory;

    #[test]
    fn shares_are_smooth_and_complementary() {
        let hc = 27.0 / 69.0;
        assert_eq!(right_share(0.2, hc), 0.0);
        assert_eq!(right_share(0.7, hc), 1.0);
        assert!((right_share(0.5 * (hc + 0.5), hc) - 0.5).abs() < 1e-12);
        assert!((right_share(0.5 * (hc + 0.5) + 0.5, hc) - 0.5).abs() < 1e-12);
        // continuous at the ends of double support
        for s in [hc, 0.5, hc + 0.5, 1.0] {
            let (a, b) = (right_share(s - 1e-9, hc), right_share(s + 1e-9, hc));
            assert!((a - b).abs() < 1e-6, "jump at {s}: {a} {b}");
        }
    }

    /// [`PENDULUM_AIM_OFFSET_X`] is the offset that zeroes the stride's net horizontal
    /// impulse (to 0.2 mm), and without it the impulse would be clearly propulsive.
    #[test]
    fn pendulum_impulse_balance() {
        let gait = GaitTrajectory::winter();
        let body = BodyParameters::new(56.7);
        let (at_com, slope) = pendulum_impulse(&gait, &body, 4000);
        let offset = -at_com / slope;
        let weight = 56.7 * GRAVITY;
        println!(
            "impulse aimed at the CoM {:.4} BW·s, balancing offset {offset:.5} m",
            at_com / weight
        );
        assert!((offset - PENDULUM_AIM_OFFSET_X).abs() < 2e-4, "{offset}");
        assert!(at_com / weight > 0.02);
    }

    #[test]
    fn cop_models_compared() {
        let gait = GaitTrajectory::winter();
        let c = cop_model_comparison(&gait, &BodyParameters::new(56.7), 200);
        println!(
            "CoP moment balance − foot roll over right single support: mean {:.3} m, RMS {:.3} m, max {:.3} m; foot-roll travel {:.3} m",
            c.mean, c.rms, c.max_abs, c.foot_roll_travel
        );
        assert!((c.foot_roll_travel - 0.26).abs() < 0.03);
        assert!(c.rms.is_finite());
    }
}
