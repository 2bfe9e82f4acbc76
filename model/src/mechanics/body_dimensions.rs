//! The patient's body (SPEC §4): body height and segment lengths as parameters, resolved
//! against the gait trial into the model's [`Geometry`] and the muscles' scale.
//!
//! **The rule** (one place: [`BodyDimensions::resolve`]). Every length is
//!
//!   the FMU parameter if > 0, else the trial's setting (`# thigh_length = …`), else the
//!   reference length × H/H_ref,
//!
//! with H = `patient.height` if > 0, else the trial's `height`, else H_ref. The reference
//! lengths are the trajectory's [`SegmentLengths`] — Winter's (every trial this project
//! fits keeps the embedded lengths), so H_ref = [`winter_height`] = (thigh_W + leg_W) /
//! (0.245 + 0.246) ≈ 1.487 m: Winter's Fig. 4.1 gives thigh 0.245 H and leg 0.246 H, and
//! thigh + leg is the best-measured span of his Appendix A subject (her height is not
//! published). A trial's `height` is thus the subject's height, and lengths it does not
//! give scale from Winter's by height/H_ref.
//!
//! Lengths: thigh hip → knee; leg knee → ankle; HAT hip → shoulder (reference
//! [`HAT_LENGTH_PER_LOWER_LIMB`] × (thigh_W + leg_W)); foot `heel_length` ankle → heel
//! along the foot (−heel.x), `toe_length` ankle → toe (toe.x), `ankle_height` the ankle
//! above the sole (−heel.y); the 5th-metatarsal point and the toe's height scale with the
//! foot (x by (heel + toe)/(heel_W + toe_W), y by ankle_height/ankle_height_W), so heel and
//! 5th metatarsal stay on one line, the foot's x axis. The leg-line offset δ is the trial's
//! `leg_line_offset`, else Winter's 1.18° ([`LEG_KNEE_LINE_OFFSET`]). Masses, centres of
//! mass and radii of gyration stay Table 4.1's fractions of each segment.
//!
//! **Hip path.** A trial without a hip path uses Winter's hip series: then the hip height
//! and path (the periodic part of x and all of y, y above the floor at 0) and the stride
//! length are scaled by the hip height above the sole, (thigh + leg + ankle_height) /
//! (the reference sum), so the foot stays on the floor (exactly when every length scales
//! alike, e.g. by height). A measured hip path is kept as measured.
//!
//! **Muscles** (SPEC §5 paths l_mt = L0 − Σ d_k φ_k): L0, l_ts, l_ce,opt and the moment arms
//! scale with the lower limb, s = (thigh + leg)/(thigh_W + leg_W); F_max, the width and the
//! Hill constants are kept (as OpenSim's Scale tool does for the path and its optimal
//! fibre and slack lengths). At given joint angles l_mt, l_se − l_ts and l_ce scale alike,
//! so the normalized fibre length l_ce/l_ce,opt and the tendon strain are unchanged, and a
//! joint moment d·F scales with s. s = 1 leaves the table bit for bit.
//!
//! The defaults (every parameter 0, Winter's stride) give exactly today's model: every
//! factor is then exactly 1.0 and the arithmetic leaves the lengths bit for bit.

use nalgebra::Vector2;

use super::kinematics::{Geometry, LEG_KNEE_LINE_OFFSET};
use super::segments::HAT_LENGTH_PER_LOWER_LIMB;
use crate::gait::coefficients::WINTER;
use crate::gait::{FootGeometry, GaitTrajectory, SegmentLengths, TrialBody};

/// Winter's Fig. 4.1: thigh and leg lengths as fractions of the body height.
pub const FIG_4_1_THIGH: f64 = 0.245;
pub const FIG_4_1_LEG: f64 = 0.246;

/// Largest accepted body height [m] and segment length [m] (a parameter beyond is a unit
/// mistake: mm or cm for m).
pub const MAX_HEIGHT: f64 = 3.0;
pub const MAX_LENGTH: f64 = 1.5;

/// Winter's nominal height H_W [m]: (thigh_W + leg_W) / (0.245 + 0.246) ≈ 1.487 m.
pub fn winter_height() -> f64 {
    let s = &WINTER.segments;
    (s.thigh + s.leg) / (FIG_4_1_THIGH + FIG_4_1_LEG)
}

/// The body parameters as the FMU and the CLI take them (m; 0 = not given: from the
/// trial, else scaled with the height).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct BodyDimensions {
    pub height: f64,
    pub thigh_length: f64,
    pub leg_length: f64,
    pub hat_length: f64,
    pub heel_length: f64,
    pub toe_length: f64,
    pub ankle_height: f64,
}

/// The body the model uses: every length resolved (m), δ in rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EffectiveBody {
    pub height: f64,
    pub thigh_length: f64,
    pub leg_length: f64,
    pub hat_length: f64,
    pub heel_length: f64,
    pub toe_length: f64,
    pub ankle_height: f64,
    /// δ, the ankle → knee line from the leg-angle line (rad).
    pub leg_line_offset: f64,
    /// Foot landmarks in the foot frame relative to the ankle.
    pub foot: FootGeometry,
    /// Factor on Winter's hip path and stride length (1 with a measured hip path).
    pub hip_path_scale: f64,
    /// s = (thigh + leg)/(thigh_W + leg_W), the muscles' scale.
    pub muscle_scale: f64,
}

impl BodyDimensions {
    /// The FMU parameter names, in [`BodyDimensions::values`] order.
    pub const NAMES: [&'static str; 7] = [
        "patient.height",
        "patient.thigh_length",
        "patient.leg_length",
        "patient.hat_length",
        "patient.heel_length",
        "patient.toe_length",
        "patient.ankle_height",
    ];

    /// The dimensions in [`BodyDimensions::NAMES`] order.
    pub fn values(&self) -> [f64; 7] {
        [
            self.height,
            self.thigh_length,
            self.leg_length,
            self.hat_length,
            self.heel_length,
            self.toe_length,
            self.ankle_height,
        ]
    }

    /// The dimensions of `values` in [`BodyDimensions::NAMES`] order (the inverse of
    /// [`BodyDimensions::values`]).
    pub fn from_values(values: [f64; 7]) -> Self {
        let [height, thigh, leg, hat, heel, toe, ankle] = values;
        BodyDimensions {
            height,
            thigh_length: thigh,
            leg_length: leg,
            hat_length: hat,
            heel_length: heel,
            toe_length: toe,
            ankle_height: ankle,
        }
    }

    /// Each value finite, ≥ 0 (0 = not given) and at most [`MAX_HEIGHT`] (height) or
    /// [`MAX_LENGTH`] (lengths); the message names the parameter.
    pub fn validate(&self) -> Result<(), String> {
        for (k, (name, v)) in Self::NAMES.iter().zip(self.values()).enumerate() {
            let max = if k == 0 { MAX_HEIGHT } else { MAX_LENGTH };
            if !(v.is_finite() && (0.0..=max).contains(&v)) {
                return Err(format!(
                    "{name} must be finite, >= 0 (0: from the gait trial, else scaled with \
                     the height) and <= {max} m, got {v}"
                ));
            }
        }
        Ok(())
    }

    /// The rule of the module docs. The values are assumed valid
    /// ([`BodyDimensions::validate`]; the trial's settings are checked when parsed).
    pub fn resolve(&self, gait: &GaitTrajectory) -> EffectiveBody {
        let reference = &gait.segments;
        let trial = &gait.body;
        let h_ref = winter_height();
        let given = |p: f64, t: Option<f64>| (p > 0.0).then_some(p).or(t);
        let height = given(self.height, trial.height).unwrap_or(h_ref);
        // Exactly 1.0 when the height is H_ref: x * 1.0 == x.
        let k = height / h_ref;
        let length = |p: f64, t: Option<f64>, r: f64| given(p, t).unwrap_or(r * k);
        let f = &reference.foot;
        let thigh = length(self.thigh_length, trial.thigh_length, reference.thigh);
        let leg = length(self.leg_length, trial.leg_length, reference.leg);
        let hat_ref = HAT_LENGTH_PER_LOWER_LIMB * (reference.thigh + reference.leg);
        let hat = length(self.hat_length, trial.hat_length, hat_ref);
        let heel = length(self.heel_length, trial.heel_length, -f.heel[0]);
        let toe = length(self.toe_length, trial.toe_length, f.toe[0]);
        let ankle = length(self.ankle_height, trial.ankle_height, -f.heel[1]);
        let kx = (heel + toe) / (-f.heel[0] + f.toe[0]);
        let ky = ankle / -f.heel[1];
        let foot = FootGeometry {
            heel: [-heel, -ankle],
            mt5: [f.mt5[0] * kx, f.mt5[1] * ky],
            toe: [toe, f.toe[1] * ky],
        };
        let hip_path_scale = if gait.hip_path_measured {
            1.0
        } else {
            (thigh + leg + ankle) / (reference.thigh + reference.leg - f.heel[1])
        };
        let w = &WINTER.segments;
        EffectiveBody {
            height,
            thigh_length: thigh,
            leg_length: leg,
            hat_length: hat,
            heel_length: heel,
            toe_length: toe,
            ankle_height: ankle,
            leg_line_offset: trial.leg_line_offset.unwrap_or(LEG_KNEE_LINE_OFFSET),
            foot,
            hip_path_scale,
            muscle_scale: (thigh + leg) / (w.thigh + w.leg),
        }
    }

    /// The model's geometry for a trajectory and these parameters.
    pub fn geometry(&self, gait: &GaitTrajectory) -> Geometry {
        self.resolve(gait).geometry()
    }

    /// The trajectory the model runs on: the resolved lengths in its segments and body
    /// (every setting given, so resolving it again with no parameters changes nothing),
    /// and Winter's hip path and stride length scaled (module docs). A trajectory the
    /// parameters do not change is returned as an equal clone.
    pub fn apply(&self, gait: &GaitTrajectory) -> GaitTrajectory {
        let b = self.resolve(gait);
        let mut out = gait.clone();
        out.segments = SegmentLengths {
            thigh: b.thigh_length,
            leg: b.leg_length,
            hat: gait.segments.hat,
            foot: b.foot,
        };
        out.body = TrialBody {
            height: Some(b.height),
            body_mass: gait.body.body_mass,
            thigh_length: Some(b.thigh_length),
            leg_length: Some(b.leg_length),
            hat_length: Some(b.hat_length),
            heel_length: Some(b.heel_length),
            toe_length: Some(b.toe_length),
            ankle_height: Some(b.ankle_height),
            leg_line_offset: Some(b.leg_line_offset),
        };
        let s = b.hip_path_scale;
        if s != 1.0 {
            // y above the floor (at 0): all of it; x: the periodic part about its mean
            // and the stride length (forward speed at the same duration).
            let times = |c: &[f64]| c.iter().map(|c| c * s).collect::<Vec<f64>>().into();
            out.hip_y.mean *= s;
            out.hip_y.cos = times(&gait.hip_y.cos);
            out.hip_y.sin = times(&gait.hip_y.sin);
            out.hip_x.cos = times(&gait.hip_x.cos);
            out.hip_x.sin = times(&gait.hip_x.sin);
            out.forward_speed *= s;
        }
        out
    }
}

impl EffectiveBody {
    /// The lengths as the kinematics use them.
    pub fn geometry(&self) -> Geometry {
        let d = self.leg_line_offset;
        let f = &self.foot;
        Geometry {
            thigh: self.thigh_length,
            leg: self.leg_length,
            leg_offset: d,
            knee_to_ankle: -self.leg_length * Vector2::new(d.cos(), d.sin()),
            hat: self.hat_length,
            heel: Vector2::new(f.heel[0], f.heel[1]),
            mt5: Vector2::new(f.mt5[0], f.mt5[1]),
            toe: Vector2::new(f.toe[0], f.toe[1]),
        }
    }
}

/// The geometry of a trajectory under body parameters (the public entry for checks that
/// need the effective geometry, e.g. a hip height against the leg).
pub fn effective_geometry(gait: &GaitTrajectory, body: &BodyDimensions) -> Geometry {
    body.geometry(gait)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::kinematics::{body_kinematics, BodyState};

    fn winter() -> GaitTrajectory {
        GaitTrajectory::winter()
    }

    #[test]
    fn defaults_are_winter_bit_for_bit() {
        let g = winter();
        let none = BodyDimensions::default();
        let mut applied = none.apply(&g);
        applied.body = g.body;
        assert_eq!(applied, g);
        assert_eq!(none.geometry(&g), Geometry::new(&g.segments));
        let b = none.resolve(&g);
        assert_eq!(b.muscle_scale, 1.0);
        assert_eq!(b.hip_path_scale, 1.0);
        assert!(
            (winter_height() - 1.4875).abs() < 1e-4,
            "{}",
            winter_height()
        );
    }

    /// Height 1.80 m on Winter's stride: every length × 1.80/H_W, the hip path and stride
    /// length too, so the sole stays where it was relative to the floor (scaled about 0).
    #[test]
    fn height_scales_every_length_and_keeps_the_foot_on_the_floor() {
        let g = winter();
        let k = 1.80 / winter_height();
        let dims = BodyDimensions {
            height: 1.80,
            ..Default::default()
        };
        let w = Geometry::new(&g.segments);
        let s = dims.geometry(&g);
        let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        close(s.thigh, k * w.thigh);
        close(s.leg, k * w.leg);
        close(s.hat, k * w.hat);
        for (a, b) in [(s.heel, w.heel), (s.mt5, w.mt5), (s.toe, w.toe)] {
            close(a.x, k * b.x);
            close(a.y, k * b.y);
        }
        let scaled = dims.apply(&g);
        close(scaled.stride_length(), k * g.stride_length());
        // The lowest point of the right foot (heel or toe) over the stride: on the floor
        // in both, i.e. Winter's floor level × k (k·0 for a floor at 0); here checked as
        // every foot point's height scaling by k at each phase.
        for i in 0..50 {
            let t = i as f64 / 50.0 * g.stride_duration;
            let a = body_kinematics(&BodyState::from_gait(&g, t, g.stride_duration), &w);
            let b = body_kinematics(
                &BodyState::from_gait(&scaled, t, g.stride_duration),
                &Geometry::of(&scaled),
            );
            for r in [w.heel, w.toe] {
                let low_w = a.right.foot_point(r).y;
                let low_s = b.right.foot_point(r * k).y;
                close(low_s, k * low_w);
            }
        }
        // The floor is y = 0: Winter's heel and toe markers come within 1.9 cm of it
        // (their shoe-top height) at their lowest over the stride, the scaled ones within
        // k × that, so the scaled foot stands on the same floor.
        let lowest = |gait: &GaitTrajectory| {
            let geometry = Geometry::of(gait);
            (0..400)
                .map(|i| {
                    let t = i as f64 / 400.0 * g.stride_duration;
                    let b = body_kinematics(
                        &BodyState::from_gait(gait, t, g.stride_duration),
                        &geometry,
                    );
                    let f = |r| b.right.foot_point(r).y;
                    f(geometry.heel).min(f(geometry.toe))
                })
                .fold(f64::INFINITY, f64::min)
        };
        let (lw, ls) = (lowest(&g), lowest(&scaled));
        assert!(
            (0.0..0.025).contains(&lw),
            "Winter's lowest foot marker {lw} m"
        );
        close(ls, k * lw);
    }

    #[test]
    fn parameter_beats_trial_setting_beats_height_scaling() {
        let mut g = winter();
        g.body.thigh_length = Some(0.43);
        g.body.height = Some(1.80);
        let k = 1.80 / winter_height();
        let b = BodyDimensions::default().resolve(&g);
        assert_eq!(b.thigh_length, 0.43);
        assert!((b.leg_length - k * g.segments.leg).abs() < 1e-12);
        assert_eq!(b.height, 1.80);
        let p = BodyDimensions {
            thigh_length: 0.40,
            height: 1.70,
            ..Default::default()
        }
        .resolve(&g);
        assert_eq!(p.thigh_length, 0.40);
        assert_eq!(p.height, 1.70);
        assert!((p.leg_length - 1.70 / winter_height() * g.segments.leg).abs() < 1e-12);
        // A measured hip path is kept; Winter's is scaled by the hip height above the sole.
        assert!((p.hip_path_scale - (0.40 + p.leg_length + p.ankle_height) / 0.785).abs() < 2e-3);
        g.hip_path_measured = true;
        assert_eq!(BodyDimensions::default().resolve(&g).hip_path_scale, 1.0);
    }

    #[test]
    fn applying_twice_changes_nothing() {
        let dims = BodyDimensions {
            height: 1.9,
            toe_length: 0.2,
            ..Default::default()
        };
        let once = dims.apply(&winter());
        let twice = BodyDimensions::default().apply(&once);
        assert_eq!(once, twice);
        assert_eq!(Geometry::of(&once), dims.geometry(&winter()));
    }

    #[test]
    fn bad_values_are_refused_by_name() {
        for (k, v) in [
            (0, -1.0),
            (1, f64::NAN),
            (2, f64::INFINITY),
            (0, 180.0),
            (3, 2.0),
        ] {
            let mut vals = [0.0; 7];
            vals[k] = v;
            let d = BodyDimensions {
                height: vals[0],
                thigh_length: vals[1],
                leg_length: vals[2],
                hat_length: vals[3],
                ..Default::default()
            };
            let e = d.validate().expect_err("refused");
            assert!(e.starts_with(BodyDimensions::NAMES[k]), "{e}");
        }
        assert!(BodyDimensions::default().validate().is_ok());
    }
}
