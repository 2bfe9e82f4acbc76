//! The human side of `KafoOrthosis` without the knee loop (SPEC §10): the gait reference,
//! inverse dynamics at the knee trajectory received from outside (hip and ankle on the
//! reference), passive moments, muscles, load sharing, MISE and J. The human code is the
//! one KafoOrthosis runs ([`super::kafo::human_piece`], [`super::kafo::share_frame`],
//! [`super::kafo::reference_muscle_power`]); the parameters are [`KafoParameters`]
//! (the loop's fields — gains, motor, start — are not used here).
//!
//! Inside a communication step [t_c, t_c + h] the knee inputs (θ, θ̇, θ̈ at t_c) are
//! extrapolated as the quadratic θ(t) = θ + θ̇ τ + θ̈ τ²/2, τ = t − t_c; the contraction
//! dynamics follow it, and frames are shared on the same 1 ms human grid as KafoOrthosis.
//! When the master sets new knee inputs at a communication point, the frame at that time is
//! shared again with them, so the outputs there are those of the inputs set there.
//! ∫e² dt (e = θ_ref − θ) is integrated along the extrapolation by 3-point Gauss–Legendre
//! per piece.

/// The PatientGait block (the human side with the knee as input), as its documentation states it.
pub const EQUATIONS: &str = "\
reference     theta_ref(t) = q_knee(frac(t/t_f)), hip and ankle q(t) likewise
knee inside   theta(t) = theta_c + omega_c tau + alpha_c tau^2 / 2,  tau = t - t_c
a step        (theta_c, omega_c, alpha_c: the inputs knee.angle, knee.velocity,
              knee.acceleration set at the communication point t_c)
frames        every 1 ms of the human grid and at every communication point: inverse
              dynamics (reference hip/ankle, knee as above) -> T_net; T = T_net - M_passive;
              load sharing of T between muscles and orthosis (as KafoOrthosis)
              new inputs at a communication point: the frame there is shared again
error         e = theta_ref - theta, integrated by 3-point Gauss per piece (MISE, J below)
";

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::gait::{wrap_phase, CoordinateSample, GaitTrajectory};
use super::human::{HumanFrame, HumanModel, InfeasibleEpisode};
use super::kafo::{
    hip_ankle, human_piece, knee_sample, reference_muscle_power, share_frame, KafoParameters,
    ModelGait, HUMAN_STEP,
};
use super::mechanics::body_dimensions::BodyDimensions;
use super::mechanics::segments::BodyParameters;
use super::metrics::{self, CostWeights};

/// The knee kinematics received from the orthosis (held at a communication point).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct KneeInputs {
    pub angle: f64,
    pub velocity: f64,
    pub acceleration: f64,
}

impl KneeInputs {
    /// The quadratic extrapolation τ after the communication point.
    pub fn at(&self, tau: f64) -> CoordinateSample {
        CoordinateSample {
            q: self.angle + self.velocity * tau + 0.5 * self.acceleration * tau * tau,
            dq: self.velocity + self.acceleration * tau,
            ddq: self.acceleration,
        }
    }
}

/// What PatientGait reports at the current time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PatientOutputs {
    pub knee_angle_ref: f64,
    pub knee_velocity_ref: f64,
    pub hip_angle: f64,
    pub ankle_angle: f64,
    pub knee_error: f64,
    pub squared_error_integral: f64,
    pub mise: f64,
    pub cost: f64,
    pub cost_muscle: f64,
    pub cost_tracking: f64,
    pub e_ref: f64,
    pub p_ref: f64,
    pub human: HumanFrame,
}

#[derive(Clone, Debug)]
pub struct PatientGaitModel {
    pub params: KafoParameters,
    pub inputs: KneeInputs,
    /// The trajectory the model runs on: `trial` under `params.body` (as KafoModel).
    gait: ModelGait,
    trial: Arc<GaitTrajectory>,
    gait_body: BodyDimensions,
    state: PatientState,
}

/// Everything that evolves (and what a saved FMU state carries besides parameters and
/// inputs).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PatientState {
    time: f64,
    start_time: f64,
    human: Option<HumanModel>,
    body_mass: f64,
    /// Time of the knee inputs (the last communication point).
    input_time: f64,
    squared_error_integral: f64,
    squared_power_integral: f64,
    p_ref: f64,
    infeasible: InfeasibleEpisode,
    human_error: Option<String>,
    outputs: PatientOutputs,
}

impl Default for PatientGaitModel {
    fn default() -> Self {
        let gait = Arc::new(GaitTrajectory::winter());
        let params = KafoParameters::default();
        let r = knee_sample(&gait, params.cycle_duration, 0.0);
        let mut m = PatientGaitModel {
            inputs: KneeInputs {
                angle: r.q,
                velocity: r.dq,
                acceleration: r.ddq,
            },
            params,
            gait: ModelGait::new(BodyDimensions::default().apply(&gait)),
            trial: gait,
            gait_body: BodyDimensions::default(),
            state: PatientState {
                time: 0.0,
                start_time: 0.0,
                human: None,
                body_mass: 0.0,
                input_time: 0.0,
                squared_error_integral: 0.0,
                squared_power_integral: 0.0,
                p_ref: 1.0,
                infeasible: InfeasibleEpisode::default(),
                human_error: None,
                outputs: PatientOutputs::default(),
            },
        };
        m.restart(0.0);
        m
    }
}

impl PatientGaitModel {
    pub fn time(&self) -> f64 {
        self.state.time
    }

    pub fn outputs(&self) -> &PatientOutputs {
        &self.state.outputs
    }

    fn body(&self) -> BodyParameters {
        BodyParameters::new(self.params.body_mass)
    }

    /// At t0: integrals 0, muscles in static equilibrium at (reference hip, input knee,
    /// reference ankle), the frame at t0 shared.
    pub fn restart(&mut self, t0: f64) {
        if self.gait_body != self.params.body {
            self.gait = ModelGait::new(self.params.body.apply(&self.trial));
            self.gait_body = self.params.body;
        }
        let s = &mut self.state;
        s.time = t0;
        s.start_time = t0;
        s.input_time = t0;
        s.body_mass = self.params.body_mass;
        s.squared_error_integral = 0.0;
        s.squared_power_integral = 0.0;
        s.infeasible = InfeasibleEpisode::default();
        s.human = None;
        s.human_error = None;
        if self.params.validate().is_ok() {
            let duration = self.params.cycle_duration;
            let (hip, ankle) = hip_ankle(&self.gait, duration, t0);
            let body = self.body();
            let knee = self.inputs.at(0.0);
            let built = HumanModel::new(self.params.human(&self.gait), [hip.q, knee.q, ankle.q])
                .and_then(|mut h| {
                    share_frame(&mut h, &self.gait, &body, duration, t0, knee)?;
                    Ok(h)
                });
            match built {
                Ok(h) => self.state.human = Some(h),
                Err(e) => self.state.human_error = Some(e),
            }
        }
        self.refresh_outputs();
    }

    /// Checks the parameters, restarts at t0 and fixes P_ref (as KafoOrthosis).
    pub fn initialize(&mut self, t0: f64) -> Result<(), String> {
        self.params.validate()?;
        self.restart(t0);
        if let Some(e) = &self.state.human_error {
            return Err(format!("human model at the start time: {e}"));
        }
        self.state.p_ref = if self.params.p_ref > 0.0 {
            self.params.p_ref
        } else {
            reference_muscle_power(
                self.params.human(&self.gait),
                &self.gait,
                &self.body(),
                self.params.cycle_duration,
                t0,
            )?
            .max(1e-9)
        };
        self.refresh_outputs();
        Ok(())
    }

    /// New knee inputs at the current communication point: the frame there is shared
    /// again with them.
    pub fn set_inputs(&mut self, inputs: KneeInputs) -> Result<(), String> {
        self.inputs = inputs;
        self.state.input_time = self.state.time;
        let duration = self.params.cycle_duration;
        let body = self.body();
        if let Some(h) = self.state.human.as_mut() {
            share_frame(
                h,
                &self.gait,
                &body,
                duration,
                self.state.time,
                inputs.at(0.0),
            )?;
        }
        self.refresh_outputs();
        Ok(())
    }

    /// Sets the time without integrating (the FMI layer snaps to the master's clock);
    /// the knee inputs keep the time they were set at.
    pub fn set_time(&mut self, t: f64) {
        self.state.time = t;
        self.refresh_outputs();
    }

    /// Advances by h on the 1 ms human grid (as KafoOrthosis), the knee on the quadratic
    /// extrapolation of the inputs. Returns the message of an infeasible episode that
    /// starts in this step.
    pub fn step(&mut self, h: f64) -> Result<Option<String>, String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("step size must be finite and > 0, got {h}"));
        }
        let t_c = self.state.input_time;
        let t_end = self.state.time + h;
        let snap = 1e-9 * HUMAN_STEP;
        let duration = self.params.cycle_duration;
        let body = self.body();
        let knee = self.inputs;
        let gait = &self.gait;
        let s = &mut self.state;
        let mut message = None;
        let mut a = s.time;
        while t_end - a > snap {
            let k = ((a - s.start_time) / HUMAN_STEP + 1e-9).floor() + 1.0;
            let mut b = s.start_time + k * HUMAN_STEP;
            if b > t_end - snap {
                b = t_end;
            }
            s.squared_error_integral += squared_error(gait, duration, &knee, t_c, a, b);
            if let Some(human) = s.human.as_mut() {
                let m = human_piece(
                    human,
                    gait,
                    &body,
                    duration,
                    (a, b),
                    &|t| knee.at(t - t_c).q,
                    knee.at(b - t_c),
                    &mut s.squared_power_integral,
                    None,
                    &mut s.infeasible,
                )?;
                if message.is_none() {
                    message = m;
                }
            }
            a = b;
        }
        s.time = t_end;
        self.refresh_outputs();
        Ok(message)
    }

    fn refresh_outputs(&mut self) {
        let t = self.state.time;
        let duration = self.params.cycle_duration;
        let r = knee_sample(&self.gait, duration, t);
        let (hip, ankle) = hip_ankle(&self.gait, duration, t);
        let knee = self.inputs.at(t - self.state.input_time);
        let e_ref = if self.params.e_ref > 0.0 {
            self.params.e_ref
        } else {
            self.gait.knee.rms_about_mean()
        };
        let sq = self.state.squared_error_integral;
        let cost_tracking = CostWeights {
            beta: self.params.beta,
            e_ref,
        }
        .tracking(sq);
        let p_ref = self.state.p_ref;
        let cost_muscle = self.params.beta * self.state.squared_power_integral / (p_ref * p_ref);
        self.state.outputs = PatientOutputs {
            knee_angle_ref: r.q,
            knee_velocity_ref: r.dq,
            hip_angle: hip.q,
            ankle_angle: ankle.q,
            knee_error: r.q - knee.q,
            squared_error_integral: sq,
            mise: metrics::mise(sq, duration),
            cost: cost_tracking + cost_muscle,
            cost_muscle,
            cost_tracking,
            e_ref,
            p_ref,
            human: self
                .state
                .human
                .as_ref()
                .map(|h| *h.frame())
                .unwrap_or_default(),
        };
    }

    /// Replaces the gait reference (a user trial); [`PatientGaitModel::initialize`] then
    /// starts from it.
    pub fn set_gait(&mut self, gait: Arc<GaitTrajectory>) {
        self.gait = ModelGait::new(self.params.body.apply(&gait));
        self.gait_body = self.params.body;
        self.trial = gait;
    }

    /// The trajectory the model runs on (the trial with the body's lengths).
    pub fn gait(&self) -> &GaitTrajectory {
        &self.gait
    }

    /// The body in use: `patient.*` resolved against the trial.
    pub fn effective_body(&self) -> crate::mechanics::EffectiveBody {
        self.params.body.resolve(&self.trial)
    }

    pub fn save(&self) -> (KafoParameters, KneeInputs, PatientState) {
        (self.params.clone(), self.inputs, self.state.clone())
    }

    /// Back to a saved state; the gait trajectory stays this model's.
    pub fn restore(&mut self, saved: (KafoParameters, KneeInputs, PatientState)) {
        (self.params, self.inputs, self.state) = saved;
        if self.gait_body != self.params.body {
            self.gait = ModelGait::new(self.params.body.apply(&self.trial));
            self.gait_body = self.params.body;
        }
    }
}

/// ∫_a^b (θ_ref − θ)² dt along the extrapolated knee, 3-point Gauss–Legendre (exact for
/// polynomials of degree 5; the reference is smooth on a 1 ms piece).
fn squared_error(
    gait: &GaitTrajectory,
    duration: f64,
    knee: &KneeInputs,
    t_c: f64,
    a: f64,
    b: f64,
) -> f64 {
    const X: f64 = 0.774_596_669_241_483_4; // sqrt(3/5)
    let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
    let e2 = |t: f64| {
        let e = gait.knee.value(wrap_phase(t / duration)) - knee.at(t - t_c).q;
        e * e
    };
    r * (5.0 / 9.0 * e2(m - r * X) + 8.0 / 9.0 * e2(m) + 5.0 / 9.0 * e2(m + r * X))
}
