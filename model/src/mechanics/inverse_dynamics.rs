//! Net joint torques of the right leg by planar Newton–Euler, distal to proximal
//! (SPEC §4): foot → leg → thigh.
//!
//! For each segment with centre of mass c, proximal joint p and distal load point d
//! (the CoP for the foot, the next joint otherwise), the unknown force F_p and moment M_p
//! that the proximal segment exerts on it follow from
//!
//!   m a_c = F_p + F_d + m g            ⇒  F_p = m (a_c − g) − F_d,
//!   I α   = M_p + M_d + (r_p − c) × F_p + (r_d − c) × F_d
//!                                      ⇒  M_p = I α − M_d − (r_p − c) × F_p − (r_d − c) × F_d,
//!
//! with F_d, M_d the load from the distal side: the ground reaction (M_d = 0) on the foot,
//! and the reaction −F_p, −M_p of the segment below on the leg and the thigh. Vectors are
//! nalgebra `Vector2`, × the planar cross product a × b = a_x b_y − a_y b_x (+Z, CCW).
//!
//! **Sign convention.** M_p is Winter's joint moment: the moment of the proximal on the
//! distal segment, counter-clockwise positive viewed from the right (X forward, Y up).
//! A CCW moment on the distal segment increases its angle, and
//! φ_hip = θ_thigh − θ_HAT, φ_knee = θ_thigh − θ_leg, φ_ankle = θ_foot − θ_leg + 90°, so
//! in SPEC §2's convention (torque positive in the positive-angle direction):
//!
//!   T_hip = M_hip (flexor +),  T_knee = −M_knee (flexor +),  T_ankle = M_ankle (dorsiflexor +).
//!
//! Winter's knee extensor moment is thus a negative T_knee, a plantarflexor moment a
//! negative T_ankle.

use nalgebra::Vector2;

use super::ground_reaction::{self, CopModel, GroundReaction, HorizontalModel};
use super::kinematics::{body_kinematics, BodyState, Geometry, LegKinematics, SegmentKinematics};
use super::measured_grf::MeasuredGrf;
use super::segments::{BodyParameters, SegmentFractions, FOOT, GRAVITY, LEG, THIGH};
use crate::gait::{CoordinateSample, GaitTrajectory};

/// Net joint torques (N·m, SPEC §2 signs) and the ground reaction used (right leg).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointTorques {
    pub hip: f64,
    pub knee: f64,
    pub ankle: f64,
    /// Ground reaction force on the right foot (N).
    pub grf: [f64; 2],
    /// Centre of pressure of the right foot on the floor (m; meaningful when in contact).
    pub cop_x: f64,
    /// Share of the total ground reaction carried by the right foot, ∈ [0, 1].
    pub right_share: f64,
    /// Phase s ∈ [0, 1) of the right leg.
    pub phase: f64,
}

impl JointTorques {
    /// (hip, knee, ankle).
    pub fn torques(&self) -> [f64; 3] {
        [self.hip, self.knee, self.ankle]
    }
}

/// Force and moment at the proximal joint of a segment (acting on it from above).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLoad {
    pub force: Vector2<f64>,
    pub moment: f64,
}

#[inline]
fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// One Newton–Euler step: the proximal load F_p, M_p on a segment of mass `m` and
/// inertia `inertia` about its CoM, given its kinematics, the proximal joint position and
/// the distal load (force `f_d` at `r_d`, moment `m_d`).
pub fn newton_euler_step(
    m: f64,
    inertia: f64,
    segment: &SegmentKinematics,
    r_p: Vector2<f64>,
    r_d: Vector2<f64>,
    f_d: Vector2<f64>,
    m_d: f64,
) -> JointLoad {
    let g = Vector2::new(0.0, -GRAVITY);
    let c = segment.com.p;
    let force = m * (segment.com.a - g) - f_d;
    let moment = inertia * segment.angle.ddq - m_d - cross(r_p - c, force) - cross(r_d - c, f_d);
    JointLoad { force, moment }
}

/// Winter's joint loads (proximal on distal, CCW +) at hip, knee and ankle of one leg,
/// given the ground reaction on its foot (`None` in swing).
pub fn leg_joint_loads(
    leg: &LegKinematics,
    body: &BodyParameters,
    geometry: &Geometry,
    ground: Option<&GroundReaction>,
) -> [JointLoad; 3] {
    let inertia = |f: &SegmentFractions, length: f64| f.inertia(body.mass, length);
    let foot = inertia(&FOOT, geometry.foot_length());
    let shank = inertia(&LEG, geometry.leg);
    let thigh = inertia(&THIGH, geometry.thigh);
    let (f_grf, r_cop) = match ground {
        Some(g) => (g.force, g.cop),
        None => (Vector2::zeros(), leg.ankle.p),
    };
    let ankle = newton_euler_step(
        foot.mass,
        foot.inertia,
        &leg.foot,
        leg.ankle.p,
        r_cop,
        f_grf,
        0.0,
    );
    let knee = newton_euler_step(
        shank.mass,
        shank.inertia,
        &leg.leg,
        leg.knee.p,
        leg.ankle.p,
        -ankle.force,
        -ankle.moment,
    );
    let hip = newton_euler_step(
        thigh.mass,
        thigh.inertia,
        &leg.thigh,
        leg.hip.p,
        leg.knee.p,
        -knee.force,
        -knee.moment,
    );
    [hip, knee, ankle]
}

/// SPEC §2 torques from Winter's moments: T_hip = M_hip, T_knee = −M_knee,
/// T_ankle = M_ankle.
#[inline]
pub fn clinical_torques(loads: &[JointLoad; 3]) -> [f64; 3] {
    [loads[0].moment, -loads[1].moment, loads[2].moment]
}

/// Net joint torques of the right leg for a given body state, with the ground reaction
/// estimated from the whole-body kinematics ([`ground_reaction::estimate`]).
pub fn joint_torques_for_state(
    gait: &GaitTrajectory,
    body: &BodyParameters,
    state: &BodyState,
    cop_model: CopModel,
) -> JointTorques {
    joint_torques_in(&Geometry::of(gait), gait, body, state, cop_model)
}

/// [`joint_torques_for_state`] with the trajectory's geometry ([`Geometry::of`]) given, so
/// that a caller on the per-frame path computes it once per trajectory.
pub fn joint_torques_in(
    geometry: &Geometry,
    gait: &GaitTrajectory,
    body: &BodyParameters,
    state: &BodyState,
    cop_model: CopModel,
) -> JointTorques {
    let kin = body_kinematics(state, geometry);
    let grf = ground_reaction::estimate(
        &kin,
        body,
        geometry,
        state.phase,
        gait.heel_contact_phase,
        cop_model,
    );
    // The stance force source: the estimate, or the trial's measured samples in its place.
    let right = match &gait.measured_grf {
        Some(m) if grf.right_share > 0.0 => measured_reaction(m, state, &grf.right),
        _ => grf.right,
    };
    let ground = (grf.right_share > 0.0).then_some(&right);
    let [hip, knee, ankle] = clinical_torques(&leg_joint_loads(&kin.right, body, geometry, ground));
    JointTorques {
        hip,
        knee,
        ankle,
        grf: [right.force.x, right.force.y],
        cop_x: right.cop.x,
        right_share: grf.right_share,
        phase: state.phase,
    }
}

/// The measured ground reaction at the state's phase: force as measured, CoP x relative to
/// the hip marker, on the floor height of the estimate.
fn measured_reaction(
    measured: &MeasuredGrf,
    state: &BodyState,
    estimate: &GroundReaction,
) -> GroundReaction {
    let m = measured.at(state.phase);
    GroundReaction {
        force: Vector2::new(m.force[0], m.force[1]),
        cop: Vector2::new(state.hip_x.q + m.cop_from_hip, estimate.cop.y),
    }
}

/// Net joint torques (hip, knee, ankle; SPEC §2 signs) of the right leg at time `t` of a
/// gait cycle of length `duration` (s). The hip, ankle, HAT and the left leg follow the
/// reference gait; `knee_override` replaces the right knee's (q, q̇, q̈), e.g. by the closed
/// loop's actual knee. Allocation-free; `duration` must be positive and finite
/// ([`GaitTrajectory::check_duration`]), otherwise the result is non-finite.
pub fn joint_torques(
    gait: &GaitTrajectory,
    body: &BodyParameters,
    t: f64,
    duration: f64,
    knee_override: Option<CoordinateSample>,
) -> JointTorques {
    joint_torques_at(&Geometry::of(gait), gait, body, t, duration, knee_override)
}

/// [`joint_torques`] with the trajectory's geometry ([`Geometry::of`]) given (the models
/// keep it beside their trajectory: [`crate::kafo::ModelGait`]).
pub fn joint_torques_at(
    geometry: &Geometry,
    gait: &GaitTrajectory,
    body: &BodyParameters,
    t: f64,
    duration: f64,
    knee_override: Option<CoordinateSample>,
) -> JointTorques {
    let mut state = BodyState::from_gait(gait, t, duration);
    if let Some(knee) = knee_override {
        state = state.with_right_knee(knee);
    }
    joint_torques_in(geometry, gait, body, &state, CopModel::FootRoll)
}

/// A horizontal-force candidate for [`stance_ranges`] (see the [`ground_reaction`] docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HorizontalCandidate {
    /// One of the implemented models.
    Model(HorizontalModel),
    /// Σ mᵢ aᵢ,ₓ with the hip-marker x and HAT-angle series cut to this many harmonics for
    /// the force estimate only (the vertical force and the leg's kinematics unchanged).
    SmoothTrunk(usize),
}

/// Extremes over the right stance (share > 0) of one candidate, per body weight
/// (forces) and per kg (torques, SPEC §2 signs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StanceRanges {
    /// (min, max) of the right foot's horizontal GRF / body weight.
    pub grf_x: (f64, f64),
    /// Largest right vertical GRF / body weight.
    pub grf_y_max: f64,
    pub hip: (f64, f64),
    pub knee: (f64, f64),
    /// (min, max) of the knee torque over mid-stance, stance fraction 0.25–0.6.
    pub knee_mid_stance: (f64, f64),
    /// Largest knee extensor torque (−T_knee) in the first 25 % of stance.
    pub knee_extensor_early: f64,
    /// Largest ankle plantarflexor torque (−T_ankle).
    pub ankle_plantarflexor: f64,
}

/// Measures a horizontal-force candidate on `gait` at its own duration (`samples` phases).
pub fn stance_ranges(
    gait: &GaitTrajectory,
    body: &BodyParameters,
    samples: usize,
    candidate: HorizontalCandidate,
) -> StanceRanges {
    let geometry = Geometry::of(gait);
    let hc = gait.heel_contact_phase;
    let d = gait.stride_duration;
    let (weight, mass) = (body.mass * GRAVITY, body.mass);
    let smooth = match candidate {
        HorizontalCandidate::SmoothTrunk(n) => {
            let cut = |f: &crate::gait::FourierSeries| {
                let n = n.min(f.harmonics());
                crate::gait::FourierSeries {
                    mean: f.mean,
                    cos: f.cos[..n].to_vec().into(),
                    sin: f.sin[..n].to_vec().into(),
                }
            };
            let mut g = gait.clone();
            g.hip_x = cut(&gait.hip_x);
            g.hat = cut(&gait.hat);
            Some(g)
        }
        HorizontalCandidate::Model(_) => None,
    };
    let horizontal = match candidate {
        HorizontalCandidate::Model(m) => m,
        HorizontalCandidate::SmoothTrunk(_) => HorizontalModel::WholeBody,
    };
    let lo_hi = (f64::INFINITY, f64::NEG_INFINITY);
    let widen = |r: &mut (f64, f64), x: f64| *r = (r.0.min(x), r.1.max(x));
    let mut out = StanceRanges {
        grf_x: lo_hi,
        grf_y_max: f64::NEG_INFINITY,
        hip: lo_hi,
        knee: lo_hi,
        knee_mid_stance: lo_hi,
        knee_extensor_early: f64::NEG_INFINITY,
        ankle_plantarflexor: f64::NEG_INFINITY,
    };
    let n = samples.max(2);
    for k in 0..n {
        let s = k as f64 / n as f64;
        let (state, kin, mut grf) = ground_reaction::estimate_on_stride(
            gait,
            &geometry,
            body,
            s * d,
            CopModel::FootRoll,
            horizontal,
        );
        if grf.right_share <= 0.0 {
            continue;
        }
        if let Some(g) = &smooth {
            let mut st = BodyState::from_gait(g, s * d, d);
            st.right = state.right;
            st.left = state.left;
            st.hip_y = state.hip_y;
            let (f, _) = ground_reaction::external_force_and_moment(
                &body_kinematics(&st, &geometry),
                body,
                &geometry,
            );
            grf.right.force.x = grf.right_share * f.x;
        }
        let [hip, knee, ankle] = clinical_torques(&leg_joint_loads(
            &kin.right,
            body,
            &geometry,
            Some(&grf.right),
        ));
        widen(&mut out.grf_x, grf.right.force.x / weight);
        out.grf_y_max = out.grf_y_max.max(grf.right.force.y / weight);
        widen(&mut out.hip, hip / mass);
        widen(&mut out.knee, knee / mass);
        let tau = ground_reaction::stance_fraction(state.phase, hc);
        if (0.25..=0.6).contains(&tau) {
            widen(&mut out.knee_mid_stance, knee / mass);
        }
        if tau <= 0.25 {
            out.knee_extensor_early = out.knee_extensor_early.max(-knee / mass);
        }
        out.ankle_plantarflexor = out.ankle_plantarflexor.max(-ankle / mass);
    }
    out
}

/// Frame rate of Winter's trial (frames/s).
pub const WINTER_FRAME_RATE: f64 = 69.9;

/// One row per original trial frame of the stride (frames 1–70; time = (frame − 1)/69.9 s,
/// phase = (frame − 1)/69), SI units, for `kafo inverse-dynamics`.
pub fn inverse_dynamics_csv(body_mass: f64) -> String {
    inverse_dynamics_csv_for(&GaitTrajectory::winter(), body_mass, 70)
}

/// `frames` rows evenly over one stride of `gait` at its own duration, the first at phase
/// 0 and the last at phase 1 (the same instant of the next stride), SI units.
pub fn inverse_dynamics_csv_for(gait: &GaitTrajectory, body_mass: f64, frames: usize) -> String {
    let body = BodyParameters::new(body_mass);
    let duration = gait.stride_duration;
    let frames = frames.max(2);
    let last = (frames - 1) as f64;
    let geometry = Geometry::of(gait);
    // Into memory: writing cannot fail, and every record has the header's 12 fields.
    let mut out = csv::Writer::from_writer(Vec::new());
    let header = [
        "frame",
        "time",
        "phase",
        "hip_angle",
        "knee_angle",
        "ankle_angle",
        "grf_x",
        "grf_y",
        "cop_x",
        "hip_torque",
        "knee_torque",
        "ankle_torque",
    ];
    out.write_record(header).expect("in-memory CSV");
    for k in 0..frames {
        let phase = k as f64 / last;
        let time = phase * duration;
        let state = BodyState::from_gait(gait, time, duration);
        let tq = joint_torques_in(&geometry, gait, &body, &state, CopModel::FootRoll);
        let (f6, f4) = (|x: f64| format!("{x:.6}"), |x: f64| format!("{x:.4}"));
        out.write_record([
            (k + 1).to_string(),
            f6(time),
            f6(phase),
            f6(state.right.hip.q),
            f6(state.right.knee.q),
            f6(state.right.ankle.q),
            f4(tq.grf[0]),
            f4(tq.grf[1]),
            format!("{:.5}", tq.cop_x),
            f4(tq.hip),
            f4(tq.knee),
            f4(tq.ankle),
        ])
        .expect("in-memory CSV");
    }
    String::from_utf8(out.into_inner().expect("in-memory CSV")).expect("UTF-8 numbers")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::ground_reaction::estimate_on_stride;

    const MASS: f64 = 56.7;

    fn winter() -> (GaitTrajectory, BodyParameters) {
        (GaitTrajectory::winter(), BodyParameters::new(MASS))
    }

    /// Torques on a fine phase grid at the trial's own duration.
    fn stride(n: usize) -> Vec<JointTorques> {
        let (gait, body) = winter();
        let d = gait.stride_duration;
        (0..n)
            .map(|k| joint_torques(&gait, &body, d * k as f64 / n as f64, d, None))
            .collect()
    }

    fn static_state(mut s: BodyState) -> BodyState {
        for c in [
            &mut s.hip_x,
            &mut s.hip_y,
            &mut s.hat,
            &mut s.right.hip,
            &mut s.right.knee,
            &mut s.right.ankle,
            &mut s.left.hip,
            &mut s.left.knee,
            &mut s.left.ankle,
        ] {
            c.dq = 0.0;
            c.ddq = 0.0;
        }
        s
    }

    /// Phase and size (N·m/kg, positive) of the most negative `torque` among `rows` (the
    /// peak of an extensor or plantarflexor moment), printed and checked against the
    /// accepted ranges.
    fn assert_extension_peak<'a>(
        what: &str,
        rows: impl Iterator<Item = &'a JointTorques>,
        torque: impl Fn(&JointTorques) -> f64,
        peak_range: std::ops::RangeInclusive<f64>,
        phase_range: std::ops::RangeInclusive<f64>,
    ) {
        let (phase, t) = rows
            .map(|r| (r.phase, torque(r)))
            .fold((0.0, f64::MAX), |b, x| if x.1 < b.1 { x } else { b });
        let peak = -t / MASS;
        println!("{what} peak {peak:.3} N·m/kg at phase {phase:.3}");
        assert!(peak_range.contains(&peak), "{what}: {peak}");
        assert!(phase_range.contains(&phase), "{what}: {phase}");
    }

    #[test]
    fn vertical_grf_peaks_near_body_weight_in_stance_and_vanishes_in_swing() {
        let (gait, _) = winter();
        let hc = gait.heel_contact_phase;
        let rows = stride(2000);
        let weight = MASS * crate::mechanics::GRAVITY;
        let peak = rows.iter().map(|r| r.grf[1]).fold(f64::MIN, f64::max) / weight;
        println!("vertical GRF peak {peak:.3} BW");
        // SPEC §4: ≈ 1.1 BW (Winter's force plate 1.09 BW at frame 37); the estimate 1.151.
        assert!((1.05..=1.16).contains(&peak), "{peak}");
        for r in rows.iter().filter(|r| r.phase < hc) {
            assert_eq!(r.grf, [0.0, 0.0]);
        }
    }

    #[test]
    fn ankle_plantarflexor_peak_near_push_off() {
        // Winter 1.58 N·m/kg at frame 61 (phase 0.870; SPEC §4 ≈ 1.6); the estimate gives
        // 1.305 at 0.902 (1.270 with the per-angle harmonics): within 20 % and 0.05.
        let rows = stride(2000);
        assert_extension_peak(
            "ankle plantarflexor",
            rows.iter(),
            |r| r.ankle,
            1.26..=1.90,
            0.82..=0.92,
        );
    }

    #[test]
    fn knee_extensor_peak_in_early_stance() {
        let (gait, _) = winter();
        let hc = gait.heel_contact_phase;
        let early = hc + 0.25 * (1.0 - hc);
        let rows = stride(2000);
        let early_stance = rows.iter().filter(|r| r.phase >= hc && r.phase <= early);
        // SPEC §4 ≈ 0.67 N·m/kg (Winter 0.667 at frame 37, phase 0.522); the estimate
        // gives 0.661 at 0.481, within 10 % and 3 frames.
        assert_extension_peak(
            "early-stance knee extensor",
            early_stance,
            |r| r.knee,
            0.60..=0.74,
            0.478..=0.566,
        );
    }

    #[test]
    fn swing_torques_are_small() {
        let (gait, _) = winter();
        let rows = stride(2000);
        let swing = rows.iter().filter(|r| r.phase < gait.heel_contact_phase);
        let max = swing.fold([0.0f64; 3], |m, r| {
            let t = r.torques();
            [
                m[0].max(t[0].abs()),
                m[1].max(t[1].abs()),
                m[2].max(t[2].abs()),
            ]
        });
        println!(
            "swing |T|max / M: hip {:.3} knee {:.3} ankle {:.3} N·m/kg",
            max[0] / MASS,
            max[1] / MASS,
            max[2] / MASS
        );
        assert!(max[2] / MASS < 0.5);
    }

    /// Σ mᵢ aᵢ = F_ext + M g, and the Newton–Euler chains of both legs, fed with the split
    /// ground reaction, leave on the HAT exactly the force that accelerates it (the
    /// marker-driven [`HorizontalModel::WholeBody`], where both components are exact).
    #[test]
    fn whole_body_force_balance_closes() {
        let (gait, body) = winter();
        let geometry = Geometry::of(&gait);
        let d = gait.stride_duration;
        let g = Vector2::new(0.0, -GRAVITY);
        for k in 0..100 {
            let (state, kin, grf) = estimate_on_stride(
                &gait,
                &geometry,
                &body,
                d * k as f64 / 100.0,
                CopModel::MomentBalance,
                HorizontalModel::WholeBody,
            );
            let inertia = |f: &SegmentFractions, l: f64| f.inertia(body.mass, l);
            let parts = [
                (
                    inertia(&super::super::segments::HAT, geometry.hat),
                    &kin.hat,
                ),
                (inertia(&THIGH, geometry.thigh), &kin.right.thigh),
                (inertia(&LEG, geometry.leg), &kin.right.leg),
                (inertia(&FOOT, geometry.foot_length()), &kin.right.foot),
                (inertia(&THIGH, geometry.thigh), &kin.left.thigh),
                (inertia(&LEG, geometry.leg), &kin.left.leg),
                (inertia(&FOOT, geometry.foot_length()), &kin.left.foot),
            ];
            let ma: Vector2<f64> = parts.iter().map(|(i, s)| i.mass * s.com.a).sum();
            let residual = ma - (grf.total + body.mass * g);
            assert!(residual.norm() < 1e-9 * body.mass * GRAVITY, "{residual}");

            let right = leg_joint_loads(&kin.right, &body, &geometry, Some(&grf.right));
            let left = leg_joint_loads(&kin.left, &body, &geometry, Some(&grf.left));
            let hat = parts[0].0;
            // On the HAT act −F_hip of both thighs and its weight.
            let f_hat = -right[0].force - left[0].force + hat.mass * g;
            let r = hat.mass * kin.hat.com.a - f_hat;
            assert!(r.norm() < 1e-9 * body.mass * GRAVITY, "HAT residual {r}");
            // With the moment-balance CoP the HAT's moment balance closes too (single
            // support, where the right CoP is solved from it).
            if (0.52..0.87).contains(&state.phase) {
                let c = kin.hat.com.p;
                let m = -right[0].moment - left[0].moment
                    + cross(kin.right.hip.p - c, -right[0].force)
                    + cross(kin.left.hip.p - c, -left[0].force);
                let e = hat.inertia * kin.hat.angle.ddq - m;
                assert!(e.abs() < 1e-8 * body.mass, "HAT moment residual {e}");
            }
        }
    }

    /// The default pendulum model: the vertical whole-body balance closes to round-off, each
    /// foot's force has zero moment about the whole-body CoM, and the horizontal imbalance
    /// ΔFₓ = F_R,x + F_L,x − Σ mᵢ aᵢ,ₓ is exactly what the legs' chains leave on the HAT
    /// beyond m_HAT a_HAT,x.
    #[test]
    fn pendulum_balances() {
        let (gait, body) = winter();
        let geometry = Geometry::of(&gait);
        let d = gait.stride_duration;
        let g = Vector2::new(0.0, -GRAVITY);
        let tol = 1e-9 * body.mass * GRAVITY;
        let hat = super::super::segments::HAT.inertia(body.mass, geometry.hat);
        let mut max_dfx = 0.0f64;
        for k in 0..200 {
            let (_, kin, grf) = estimate_on_stride(
                &gait,
                &geometry,
                &body,
                d * k as f64 / 200.0,
                CopModel::FootRoll,
                HorizontalModel::default(),
            );
            let applied = grf.right.force + grf.left.force;
            // (i) vertical: F_y = Σ mᵢ(aᵢ,y + g) = F_ext,y
            assert!(
                (applied.y - grf.total.y).abs() < tol,
                "{applied} {}",
                grf.total
            );
            // (ii) zero moment about the pendulum's aim point, foot by foot
            let aim = ground_reaction::pendulum_aim(grf.com);
            for f in [&grf.right, &grf.left] {
                let m = cross(f.cop - aim, f.force);
                assert!(m.abs() < 1e-9 * body.mass * GRAVITY, "moment about CoM {m}");
            }
            // (iii) the horizontal residual lands on the HAT
            let dfx = applied.x - grf.total.x;
            max_dfx = max_dfx.max(dfx.abs());
            let right = leg_joint_loads(&kin.right, &body, &geometry, Some(&grf.right));
            let left = leg_joint_loads(&kin.left, &body, &geometry, Some(&grf.left));
            let f_hat = -right[0].force - left[0].force + hat.mass * g;
            let r = f_hat - hat.mass * kin.hat.com.a;
            assert!(r.y.abs() < tol, "HAT y residual {}", r.y);
            assert!(
                (r.x - dfx).abs() < tol,
                "HAT x residual {} vs ΔFx {dfx}",
                r.x
            );
        }
        println!(
            "pendulum: max |ΔFx| = {:.3} BW",
            max_dfx / (body.mass * GRAVITY)
        );
        assert!(max_dfx > 1.0, "the x balance is not expected to close");
    }

    #[test]
    fn horizontal_models_compared() {
        use HorizontalCandidate::*;
        let (gait, body) = winter();
        for c in [
            Model(HorizontalModel::WholeBody),
            SmoothTrunk(1),
            SmoothTrunk(2),
            SmoothTrunk(3),
            Model(HorizontalModel::Pendulum),
        ] {
            let r = stance_ranges(&gait, &body, 2000, c);
            println!(
                "{c:?}: Fx {:.3}..{:.3} BW, Fy max {:.3} BW, hip {:.2}..{:.2}, knee {:.2}..{:.2} \
                 (mid-stance {:.2}..{:.2}), knee ext early {:.2}, ankle PF {:.2} N·m/kg",
                r.grf_x.0,
                r.grf_x.1,
                r.grf_y_max,
                r.hip.0,
                r.hip.1,
                r.knee.0,
                r.knee.1,
                r.knee_mid_stance.0,
                r.knee_mid_stance.1,
                r.knee_extensor_early,
                r.ankle_plantarflexor
            );
        }
        let p = stance_ranges(&gait, &body, 2000, Model(HorizontalModel::Pendulum));
        let w = stance_ranges(&gait, &body, 2000, Model(HorizontalModel::WholeBody));
        // Braking then propulsion, both within 0.3 BW (Winter's force plate: −0.205 /
        // +0.208); Σ mᵢ aᵢ,ₓ of the markers pushes up to 0.6 BW, and the stance hip torque
        // it implies spans −2.5 … +2.2 N·m/kg against the pendulum's −0.17 … +0.61 (Winter:
        // −0.37 … +0.61, Table A.5 rows 31–67).
        assert!(p.grf_x.0 < -0.1 && p.grf_x.1 > 0.1, "{p:?}");
        assert!(p.grf_x.0 > -0.3 && p.grf_x.1 < 0.3, "{p:?}");
        assert!(w.grf_x.1 > 0.5, "{w:?}");
        assert!(p.hip.0 > -0.3 && p.hip.1 < 0.7, "{p:?}");
        assert!(w.hip.0 < -2.0 && w.hip.1 > 2.0, "{w:?}");
        assert_eq!(p.grf_y_max, w.grf_y_max);
    }

    /// All accelerations scale with 1/t_f², so T(t_f) = T_static + D/t_f² exactly:
    /// doubling the duration leaves a quarter of the dynamic part.
    #[test]
    fn torques_scale_with_duration_toward_the_static_part() {
        let (gait, body) = winter();
        let d = gait.stride_duration;
        for &s in &[0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 0.9] {
            let at = |dur: f64| {
                joint_torques_for_state(
                    &gait,
                    &body,
                    &BodyState::from_gait(&gait, s * dur, dur),
                    CopModel::FootRoll,
                )
                .torques()
            };
            let stat = joint_torques_for_state(
                &gait,
                &body,
                &static_state(BodyState::from_gait(&gait, s * d, d)),
                CopModel::FootRoll,
            )
            .torques();
            let (t1, t2) = (at(d), at(2.0 * d));
            for j in 0..3 {
                let expected = stat[j] + (t1[j] - stat[j]) / 4.0;
                assert!(
                    (t2[j] - expected).abs() < 1e-9 * (1.0 + t1[j].abs()),
                    "phase {s} joint {j}: {} vs {expected}",
                    t2[j]
                );
                if s < gait.heel_contact_phase {
                    assert!((t2[j] - stat[j]).abs() <= (t1[j] - stat[j]).abs());
                }
            }
        }
    }

    #[test]
    fn torques_are_linear_in_body_mass() {
        let gait = GaitTrajectory::winter();
        let d = gait.stride_duration;
        for &s in &[0.1, 0.45, 0.7, 0.9] {
            let a = joint_torques(&gait, &BodyParameters::new(50.0), s * d, d, None);
            let b = joint_torques(&gait, &BodyParameters::new(100.0), s * d, d, None);
            for (x, y) in a.torques().iter().zip(b.torques().iter()) {
                assert!((2.0 * x - y).abs() < 1e-9 * (1.0 + y.abs()));
            }
            assert!((2.0 * a.grf[1] - b.grf[1]).abs() < 1e-9 * (1.0 + b.grf[1].abs()));
        }
    }

    #[test]
    fn knee_override_is_used() {
        let (gait, body) = winter();
        let d = gait.stride_duration;
        let t = 0.7 * d;
        let reference = gait.sample(t, d).knee;
        let a = joint_torques(&gait, &body, t, d, None);
        let b = joint_torques(&gait, &body, t, d, Some(reference));
        assert_eq!(a, b);
        let bent = CoordinateSample {
            q: reference.q + 0.2,
            ..reference
        };
        let c = joint_torques(&gait, &body, t, d, Some(bent));
        assert!((c.knee - a.knee).abs() > 1.0);
        assert!(c.hip.is_finite() && c.ankle.is_finite());
    }

    #[test]
    fn csv_has_one_row_per_frame() {
        let csv = inverse_dynamics_csv(56.7);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 71);
        assert_eq!(
            lines[0],
            "frame,time,phase,hip_angle,knee_angle,ankle_angle,grf_x,grf_y,cop_x,\
             hip_torque,knee_torque,ankle_torque"
        );
        assert!(lines[1].starts_with("1,0.000000,0.000000,"));
        assert!(lines[70].starts_with("70,0.987124,1.000000,"));
        for l in &lines[1..] {
            assert_eq!(l.split(',').count(), 12);
            assert!(l.split(',').all(|v| v.parse::<f64>().is_ok()), "{l}");
        }
    }

    /// `cargo test --release --lib joint_torques_timing -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn joint_torques_timing() {
        let (gait, body) = winter();
        let d = gait.stride_duration;
        let n = 1_000_000;
        let start = std::time::Instant::now();
        let mut acc = 0.0;
        for k in 0..n {
            let knee = CoordinateSample {
                q: 0.3,
                dq: 0.1,
                ddq: 1.0,
            };
            let r = joint_torques(&gait, &body, k as f64 * 1e-3, d, Some(knee));
            acc += r.knee;
        }
        let ns = start.elapsed().as_nanos() as f64 / n as f64;
        println!("joint_torques: {ns:.0} ns per call ({acc:.1})");
    }
}
