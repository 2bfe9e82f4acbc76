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
//! the floor y = 0 (Winter's trial: markers 2–3 cm above it). On Winter's trial it travels
//! 0.245 m from heel contact to toe-off (SPEC: about 0.26 m on the force plate; the real CoP
//! ends under the tip of the toes, a little ahead of the toe marker).
//!
//! **CoP, whole-body moment balance (the alternative).** Moments about the origin:
//!
//!   M = Σᵢ [rᵢ × mᵢ (aᵢ − g) + Iᵢ αᵢ] = r_cop × F_ext,   r_cop = (x_cop, 0)
//!   ⇒ x_cop = M / F_ext,y
//!
//! — the CoP of the *total* ground reaction; in double support the right foot's CoP follows
//! from subtracting the left foot's (foot-roll) share. It needs the HAT's angular
//! acceleration and the arms, which are not measured, and divides by a vanishing vertical
//! force near toe-off. [`cop_model_comparison`] measures the difference on Winter's trial
//! (test `cop_models_compared`, 56.7 kg): over the right single support the moment-balance
//! CoP differs from the foot-roll CoP by 0.135 m RMS (0.22 m at worst, mean +0.03 m; 0.21 /
//! 0.33 m before the angles shared one number of harmonics, gait/fit.rs) and leaves the
//! foot, because the horizontal accelerations of the greater-trochanter marker (±8 m/s², it
//! rides on the femur) and of the hip → rib-cage line do not represent the trunk's mass.
//! Against Winter's published moments (measured with throwaway code) it gives hip 16.2 %,
//! knee 47.7 %, ankle 66.7 % of each joint's range (the foot roll: 14.2 / 10.9 / 8.4 %). The foot-roll model is
//! therefore the default.

//!
//! **Horizontal force: inverted-pendulum model (the one used).** Taking the horizontal
//! force from Σ mᵢ aᵢ,ₓ as well does not work with these markers: the greater-trochanter
//! marker rides on the femur (x acceleration ±8 m/s²) and the hip → rib-cage line swings
//! ≈ 17° per stride (±14 rad/s²), so F_ext,x swung by −0.31 … +0.67 body weight in stance
//! (force plates: about ±0.2) and the knee (−1.7 … +2.4 N·m/kg) and hip (−3.4 … +2.8 N·m/kg)
//! stance torques were implausible. Instead each foot's force is directed from its CoP to
//! an aim point a = c + (δ, 0) near the whole-body centre of mass c = Σ mᵢ rᵢ / M
//! (inverted pendulum / zero moment about a):
//!
//!   F_foot,x = F_foot,y (c_x + δ − x_cop)/(c_y − y_cop),   F_foot,y = share · Σ mᵢ (aᵢ,y + g).
//!
//! *Impulse balance fixes δ.* In steady walking the forward speed is the same at the start
//! of every stride, so the horizontal ground reaction of both feet has zero net impulse
//! over a stride. Aimed at the kinematic CoM itself (δ = 0) the estimate pushed forward on
//! net, +0.029 BW·s per stride (with the per-angle harmonics of gait/fit.rs: braking too
//! little, −0.16 BW, propelling too much, +0.28 BW, its zero crossing ≈ 6 frames before the
//! force plate's). The impulse is linear in δ; [`PENDULUM_AIM_OFFSET_X`] = −2.64 cm zeroes
//! it (test `pendulum_impulse_balance`, computed from the trial's kinematics alone; −2.66 cm
//! with the per-angle harmonics). It gives braking −0.20 / propulsion +0.27 BW (Winter's
//! force plate: −0.205 / +0.208).
//!
//! *Which balances hold exactly.* (i) Vertical: F_R,y + F_L,y = Σ mᵢ (aᵢ,y + g), to
//! round-off. (ii) Moment about the aim point: each foot's force line passes through a, so
//! the ground reaction has zero moment about a (the model's assumption: no change of the
//! angular momentum about a). (iii) Horizontal: F_R,x + F_L,x ≠ Σ mᵢ aᵢ,ₓ in general;
//! the legs' Newton–Euler chains are exact, so the whole difference
//! ΔFₓ = F_R,x + F_L,x − Σ mᵢ aᵢ,ₓ lands on the HAT: the hip forces leave on it exactly
//! m_HAT a_HAT,y in y and m_HAT a_HAT,x + ΔFₓ in x (test `pendulum_balances`). In other
//! words the model replaces the marker-based trunk x acceleration by
//! a_HAT,x + ΔFₓ/m_HAT.
//!
//! *Candidates measured* on Winter's trial at 56.7 kg, right stance, with the foot-roll CoP
//! ([`stance_ranges`](super::inverse_dynamics::stance_ranges), test
//! `horizontal_models_compared`; ranges in body weight and N·m/kg, the angles with one
//! number of harmonics, gait/fit.rs): (0) Σ mᵢ aᵢ,ₓ: Fₓ −0.20 … +0.60, knee −1.42 … +1.94,
//! hip −2.52 … +2.16; (b) trunk (hip-marker x and HAT angle) reduced to its first 1/2/3
//! harmonics for the force estimate: Fₓ −0.12 … +0.15 / −0.24 … +0.26 / −0.15 … +0.26 but
//! the hip −2.4 … +2.6 / −1.4 … +2.0 / −1.3 … +1.7 (the braking/propulsion timing is
//! wrong); (a) the pendulum with the impulse-balanced aim: Fₓ −0.20 … +0.27 (braking then
//! propulsive), knee −0.66 … +0.33, hip −0.17 … +0.61. (a) is the only one near Winter's
//! landmarks, so it is the default ([`HorizontalModel::Pendulum`]); (0) stays available as
//! [`HorizontalModel::WholeBody`]. (With the harmonics chosen per angle, the figures when
//! (a) was chosen: (0) Fₓ −0.31 … +0.67, hip −3.36 … +2.79; (a) Fₓ −0.19 … +0.25.)
//!
//! **Against Winter's published moments** ([`super::winter_reference`], Table A.5 of the
//! book, every third frame of the stride at 56.7 kg; RMS error as % of the published range
//! per joint): δ = 0: hip 21.4 %, knee 14.9 %, ankle 7.6 %; the impulse-balanced aim: hip
//! 17.7 %, knee 12.3 %, ankle 8.5 %; and with the angles fitted with one number of
//! harmonics (gait/fit.rs, "One N for the angles": the thigh no longer inherits harmonics
//! of the HAT angle it does not have) **hip 14.2 %, knee 10.9 %, ankle 8.4 %**.
//! Measured with the per-angle harmonics, not adopted (each moves the ankle one way and the
//! hip and knee the other, once the impulse is rebalanced): a CoP travel stretched 3 cm
//! ahead of the toe marker (SPEC's 0.26 m): 19.6 / 15.4 / 6.0 %; a faster early roll
//! τ^0.8: 19.2 / 14.4 / 5.4 %; a linear instead of a smoothstep double-support share:
//! 17.9 / 12.5 / 8.8 %; the roll point taken down to the sole along the foot's own normal
//! (heel and toe markers 5.3 / 5.4 cm above the floor at mid-stance): 17.4 / 12.3 / 10.3 %.
//! Measured with one N, not adopted: a linear share 14.2 / 11.1 / 8.7 %; a loading share
//! 1 − (1 − u)² (heel-strike loading rate, the trailing foot leaving tangentially)
//! 15.5 / 12.9 / 10.6 % (frame 31: 519 N against the plate's 404); the whole roll path 1 cm
//! further forward 15.3 / 12.2 / 5.9 %; the aim point 0.1 / 0.2 m above the CoM (force
//! plates show walking GRFs pointing at a "virtual pivot point" above the CoM; no height is
//! known for this trial, and picking it by this comparison would be fitting):
//! 13.4 / 10.6 / 8.5 % and 14.1 / 11.4 / 8.6 %; the trunk's motion made step-periodic for
//! the force estimate (only the even harmonics of the HAT's CoM and angle, as the left leg is
//! the right one half a stride later): the vertical force at frame 37 becomes 542 N (plate
//! 604 N, the adopted estimate 426 N) but the balancing δ moves to −5.5 cm and the figures to
//! 17.2 / 14.4 / 9.5 %. With Winter's own force-plate forces in place of the estimate (and
//! the foot-roll CoP) the figures are 12.6 / 10.9 / 10.9 %, and with the roll path also
//! moved 1 / 2 / 3 cm forward 11.5 / 8.8 / 7.4 %, 11.7 / 9.2 / 4.2 %, 13.2 / 11.8 / 2.9 %:
//! with the plate's forces the CoP sits about 2 cm ahead of the heel → toe-marker path, but
//! even then the hip stays above 10 % (test `joint_moments_with_winters_plate_forces` in
//! tests/inverse_dynamics.rs); the periodicity pair below alone would leave 8.4 %.
//! The figures of the candidates not adopted were measured with throwaway code (the
//! comparison of [`super::winter_reference`] on a modified estimate), not kept.
//! What no ground-reaction estimate can remove: frames 28 and 97 are the same phase of the
//! periodic model, but Winter's hip moment there is −54.4 and −2.9 N·m and his knee moment
//! 33.8 and 4.9 N·m (heel-strike force at 28, none yet at 97): the best any periodic model
//! can do is their mean, which alone leaves 8.4 % (hip) and 5.8 % (knee) of the range over
//! the 24 rows, so a hip within 10 % would need every other row within 5 N·m RMS. This
//! model, which applies no force at heel contact, has the end-swing hip moment there
//! (−9.7 N·m): the pair alone then leaves 10.4 % (winter_reference.rs test
//! `the_heel_contact_pair_alone_puts_the_hip_above_10_percent`), so no estimate without a
//! heel-strike transient can bring the hip within 10 % with these kinematics.
//!
//! **What bounds the estimate, and where the rest lies.** Give the model Winter's
//! force-plate forces *and*, on every stance row, the CoP that makes its ankle moment equal
//! Winter's (test `joint_moments_with_winters_forces_and_his_ankle_moment`): ankle 0.4 %,
//! but hip 13.2 % and knee 11.7 %. So even an estimate that reproduced Winter's forces and
//! ankle moment would leave these two above 10 % with these kinematics (an estimate with
//! wrong forces can still do better by cancelling errors, as the hinge below shows). That
//! CoP lies 1.3–4.1 cm ahead of the heel → toe-marker roll (the heel marker sits behind the
//! heel's contact). Besides the 28/97 pair, what remains is the leg chain. The knee marker is
//! on the femur, so its vector from the ankle in the leg frame changes with knee flexion, and
//! the chain's rigid vector (kinematics.rs, [`LEG_KNEE_LINE_OFFSET`]) puts the ankle up to
//! 2.2 cm ahead of its marker in mid-to-late stance (`crate::model::gait::knee_marker`, test
//! `knee_marker_moves_in_the_leg_frame_with_knee_flexion`); there the bound's hip and knee
//! are up to 17.5 and 15.7 N·m off (frames 55 and 58, asserted in the same test).
//!
//! Measured with throwaway code, not adopted: a planar knee hinge fitted to the markers (a
//! point fixed in the thigh and in the leg frame; it reproduces the ankle marker to 3.5 mm
//! RMS per coordinate), with the moments about the knee marker as Winter takes them. It
//! brings the bound to hip 11.6 %, knee 8.1 % (every stance row but 28 within 5 N·m). With
//! the estimated forces, though, the figures get worse: 14.8 / 12.2 / 8.2 % (about the hinge
//! itself 14.8 / 11.5 / 8.2 %), and the impulse-balancing δ becomes −3.9 cm. The rigid
//! vector's forward ankle had offset part of the roll CoP's lag. With the hinge, the limit is
//! the estimated force itself: the kinematic vertical force peaks 3–6 frames before the
//! plate's (554 N at frame 34 and 638 N at 55, against 604.5 N at 37 and 602.3 N at 61, at the
//! table's 3-frame resolution), which in single support no share or CoP path changes. So
//! the hinge waits for a force estimate that needs no force plate and is better than
//! Σ mᵢ(aᵢ,y + g) of these markers.
//!
//! [`LEG_KNEE_LINE_OFFSET`]: super::kinematics::LEG_KNEE_LINE_OFFSET

use nalgebra::Vector2;

use super::kinematics::{BodyKinematics, Geometry, LegKinematics, SegmentKinematics};
use super::segments::{BodyParameters, SegmentFractions, FOOT, GRAVITY, HAT, LEG, THIGH};

/// Height of the floor (m) in the trial's coordinates.
pub const FLOOR_Y: f64 = 0.0;

/// Which CoP estimate to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CopModel {
    /// Heel → toe roll over the stance (default, robust).
    #[default]
    FootRoll,
    /// Whole-body moment balance (noisy; falls back to the foot roll when the foot's
    /// vertical force is below [`MIN_MOMENT_BALANCE_FORCE`]).
    MomentBalance,
}

/// Smallest vertical force (N) on the right foot for which the moment-balance CoP is used.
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
    gait: &crate::model::gait::GaitTrajectory,
    body: &BodyParameters,
    samples: usize,
) -> (f64, f64) {
    use super::kinematics::{body_kinematics, BodyState};
    let geometry = Geometry::of(gait);
    let d = gait.stride_duration;
    let n = samples.max(2);
    let (mut at_com, mut slope) = (0.0, 0.0);
    for k in 0..n {
        let state = BodyState::from_gait(gait, d * k as f64 / n as f64, d);
        let kin = body_kinematics(&state, &geometry);
        let e = estimate(
            &kin,
            body,
            &geometry,
            state.phase,
            gait.heel_contact_phase,
            CopModel::FootRoll,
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
        CopModel::MomentBalance if right_force.y > MIN_MOMENT_BALANCE_FORCE => {
            // M = x_R F_R,y + x_L F_L,y (both CoPs on the floor y = 0).
            let x = (moment - left_cop.x * left_force.y) / right_force.y;
            Vector2::new(x, FLOOR_Y)
        }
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
pub fn cop_model_comparison(
    gait: &crate::model::gait::GaitTrajectory,
    body: &BodyParameters,
    samples: usize,
) -> CopComparison {
    use super::kinematics::{body_kinematics, BodyState};
    let geometry = Geometry::of(gait);
    let hc = gait.heel_contact_phase;
    let d = gait.stride_duration;
    let at = |s: f64, model| {
        let state = BodyState::from_gait(gait, s * d, d);
        let kin = body_kinematics(&state, &geometry);
        estimate(&kin, body, &geometry, state.phase, hc, model)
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
    use crate::model::gait::GaitTrajectory;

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
