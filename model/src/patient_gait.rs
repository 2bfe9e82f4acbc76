//! The human side of `KafoOrthosis` without the knee loop (SPEC §10): the gait reference,
//! inverse dynamics at the knee trajectory received from outside (hip and ankle on the
//! reference), passive moments, muscles, load sharing, MISE and J. The human code is the
//! one KafoOrthosis runs ([`super::kafo::human_piece`], [`super::kafo::share_frame`],
//! [`super::kafo::reference_muscle_power`]); the parameters are [`KafoParameters`]
//! (the loop's fields — gains, motor, start — are not used here).
//!
//! A step [t_c, t_k] is first integrated along the quadratic extrapolation of the knee
//! inputs at t_c, θ(t) = θ + θ̇ τ + θ̈ τ²/2 (τ = t − t_c): the contraction dynamics follow
//! it, frames are shared on the same 1 ms human grid as KafoOrthosis, and ∫e² dt
//! (e = θ_ref − θ) is taken by 3-point Gauss–Legendre per piece. That step is provisional:
//! when the master sets the knee inputs at t_k, the step is integrated again from its start
//! along the cubic Hermite between the knee (θ, θ̇) at t_c and at t_k — the path
//! KafoOrthosis's muscles follow — and ∫P_m² dt takes the frame at each communication point
//! with the mean of the two one-sided knee accelerations there (a held voltage makes it
//! jump; the monolithic loop's is continuous). The outputs at t_k are those of the inputs
//! set there. The knee at t0 is the inputs last set at t0, unless the first step's end contradicts them (a master that
//! has not exchanged outputs before the first step: fmpy's simulate_ssp sets them to 0);
//! then it is extrapolated back from t1 and the muscles start in equilibrium there
//! (docs/ssp.md, "Right from the first step").

/// The PatientGait block (the human side with the knee as input), as its documentation states it.
pub const EQUATIONS: &str = "\
reference     theta_ref(t) = q_knee(frac(t/t_f)), hip and ankle q(t) likewise
knee inside   theta(t) = theta_c + omega_c tau + alpha_c tau^2 / 2,  tau = t - t_c
a step        (theta_c, omega_c, alpha_c: the inputs knee.angle, knee.velocity,
              knee.acceleration set at the communication point t_c), until the inputs
              at the step's end t_k are set: then the step is integrated again along the
              cubic Hermite of (theta, omega) at t_c and at t_k; the frames for the
              integral at t_c and t_k with the mean of the one-sided accelerations
              (at t0: the knee set there, or back from t1 if t1 contradicts it)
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
    hip_ankle, human_piece, knee_sample, reference_muscle_power, Hermite, KafoParameters,
    ModelGait, Walk, HUMAN_STEP,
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
    /// The start of the step last taken (or t0 before the first one), from which that
    /// step is integrated again when the inputs at its end are set; `None` before
    /// initialization.
    open: Option<OpenStep>,
    /// The human model at `open.start` (advancing and sharing state only).
    open_human: Option<HumanModel>,
    /// An infeasible episode that started in a step integrated again (reported by the
    /// next step).
    pending_message: Option<String>,
    /// The end of the step last integrated again, at the current time.
    node: Option<NodeEnd>,
}

/// The end of a step integrated again: what its trapezoid of ∫P_m² dt took there.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
struct NodeEnd {
    /// The knee acceleration at the end, from that step's Hermite (the left limit).
    acceleration: f64,
    /// P_m of the frame there.
    power: f64,
    /// Its trapezoid weight (half the last piece).
    weight: f64,
}

/// What a step starts from: enough to integrate it again.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
struct OpenStep {
    start: f64,
    /// The knee at `start`: the inputs there (at t0 those of initialization).
    knee: KneeInputs,
    squared_error_integral: f64,
    squared_power_integral: f64,
    infeasible: InfeasibleEpisode,
    /// The provisional integration already reported an episode's start.
    reported: bool,
    /// (θ, θ̇) at the end of the last integration again (none after the provisional one).
    end: Option<(f64, f64)>,
    /// The end of the previous step as integrated again (none at t0).
    left: Option<NodeEnd>,
    /// The first step: the knee angle the muscles are in equilibrium at (initialization).
    first: Option<f64>,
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
                open: None,
                open_human: None,
                pending_message: None,
                node: None,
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
        s.open = None;
        s.open_human = None;
        s.pending_message = None;
        s.node = None;
        if self.params.validate().is_ok() {
            let duration = self.params.cycle_duration;
            let (hip, ankle) = hip_ankle(&self.gait, duration, t0);
            let body = self.body();
            let knee = self.inputs.at(0.0);
            let walk = Walk {
                gait: &self.gait,
                body: &body,
                duration,
            };
            let built = HumanModel::new(self.params.human(&self.gait), [hip.q, knee.q, ankle.q])
                .and_then(|mut h| {
                    walk.share_frame(&mut h, t0, knee)?;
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
                &Walk {
                    gait: &self.gait,
                    body: &self.body(),
                    duration: self.params.cycle_duration,
                },
                t0,
            )?
            .max(1e-9)
        };
        // The first step starts from this state whatever is set at t0 afterwards.
        let s = &mut self.state;
        s.open = Some(OpenStep {
            start: t0,
            knee: self.inputs,
            squared_error_integral: 0.0,
            squared_power_integral: 0.0,
            infeasible: s.infeasible,
            reported: false,
            end: None,
            left: None,
            first: Some(self.inputs.angle),
        });
        s.open_human = s.human.clone();
        self.refresh_outputs();
        Ok(())
    }

    /// New knee inputs at the current communication point: the frame there is shared
    /// again with them (the outputs). After a step, that step is also integrated again
    /// from its start along the cubic Hermite between the knee (θ, θ̇) there and here. The
    /// trapezoid of ∫P_m² dt takes the frame at the start with the mean of the two
    /// one-sided accelerations there (the previous step's Hermite and this one's; the
    /// previous half-sample is taken again with it) and the frame at the end with this
    /// Hermite's, until the next step gives the other side: a knee acceleration that jumps
    /// at communication points (a voltage held over a step) enters as its mean. The first
    /// step starts from the knee last set at t0, or from the one back from t1 when that
    /// contradicts it ([`first_knee`]), with the muscles in equilibrium there.
    pub fn set_inputs(&mut self, inputs: KneeInputs) -> Result<(), String> {
        self.inputs = inputs;
        self.state.input_time = self.state.time;
        let duration = self.params.cycle_duration;
        let body = self.body();
        let end = inputs.at(0.0);
        let (gait, s) = (&self.gait, &mut self.state);
        let walk = Walk {
            gait,
            body: &body,
            duration,
        };
        let result = match s.open {
            Some(open) if s.time > open.start && open.end != Some((end.q, end.dq)) => {
                let t = s.time;
                s.reopen(open);
                // Only the last integration of this step reports (a master may set the
                // inputs one by one).
                s.pending_message = None;
                let knee0 = match open.first {
                    Some(angle) => {
                        let k = first_knee(open.knee.at(0.0), end, t - open.start);
                        if k.q != angle {
                            if let Some(h) = s.human.as_mut() {
                                let (hip, ankle) = hip_ankle(gait, duration, open.start);
                                h.reset_to_equilibrium([hip.q, k.q, ankle.q]);
                            }
                        }
                        k
                    }
                    None => open.knee.at(0.0),
                };
                let path = Hermite::new(open.start, t, knee0.q, knee0.dq, end.q, end.dq);
                // The start: the mean of the two one-sided accelerations there, and the
                // previous step's end half-sample taken again with it.
                let mut start = path.sample(open.start);
                if let Some(left) = open.left {
                    start.ddq = 0.5 * (start.ddq + left.acceleration);
                }
                let m = s
                    .human
                    .as_mut()
                    .map_or(Ok(()), |h| {
                        let p = walk.share_frame(h, open.start, start)?.muscle_power;
                        if let Some(left) = open.left {
                            s.squared_power_integral +=
                                left.weight * (p * p - left.power * left.power);
                        }
                        Ok(())
                    })
                    .and_then(|()| {
                        integrate(
                            s,
                            &walk,
                            (open.start, t),
                            &|t| path.sample(t),
                            path.sample(t),
                        )
                    });
                s.time = t;
                s.node = match (&m, &s.human) {
                    (Ok((_, last)), Some(h)) => Some(NodeEnd {
                        acceleration: path.sample(t).ddq,
                        power: h.frame().muscle_power,
                        weight: 0.5 * last,
                    }),
                    _ => None,
                };
                let m = m.map(|(m, _)| m);
                if let Some(o) = s.open.as_mut() {
                    o.end = Some((end.q, end.dq));
                }
                match m {
                    Ok(Some(m)) if !open.reported => {
                        s.pending_message = Some(m);
                        Ok(())
                    }
                    Ok(_) => Ok(()),
                    Err(e) => Err(e),
                }
            }
            // Before the first step: the knee at t0 is the one last set.
            Some(open) if open.first.is_some() && s.time <= open.start => {
                s.open = Some(OpenStep {
                    knee: inputs,
                    ..open
                });
                Ok(())
            }
            _ => Ok(()),
        }
        .and_then(|()| {
            s.human
                .as_mut()
                .map_or(Ok(()), |h| walk.share_frame(h, s.time, end).map(|_| ()))
        });
        self.refresh_outputs();
        result
    }

    /// Sets the time without integrating (the FMI layer snaps to the master's clock);
    /// the knee inputs keep the time they were set at.
    pub fn set_time(&mut self, t: f64) {
        self.state.time = t;
        self.refresh_outputs();
    }

    /// Advances by h on the 1 ms human grid (as KafoOrthosis), the knee on the quadratic
    /// extrapolation of the inputs (provisional until the inputs at the step's end are
    /// set, [`PatientGaitModel::set_inputs`]). The first step starts from the state of
    /// initialization. Returns the message of an infeasible episode that starts in this
    /// step (or started in the previous one when it was integrated again).
    pub fn step(&mut self, h: f64) -> Result<Option<String>, String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("step size must be finite and > 0, got {h}"));
        }
        let t_c = self.state.input_time;
        let knee = self.inputs;
        let body = self.body();
        let s = &mut self.state;
        match s.open {
            Some(open) if s.time <= open.start => s.reopen(open),
            _ => {
                s.open = Some(OpenStep {
                    start: s.time,
                    knee: KneeInputs::of(knee.at(s.time - t_c)),
                    squared_error_integral: s.squared_error_integral,
                    squared_power_integral: s.squared_power_integral,
                    infeasible: s.infeasible,
                    reported: false,
                    end: None,
                    left: s.node.take(),
                    first: None,
                });
                match (&s.human, &mut s.open_human) {
                    (Some(h), Some(snapshot)) => h.copy_step_state_into(snapshot),
                    (h, snapshot) => *snapshot = h.clone(),
                }
            }
        }
        let pending = s.pending_message.take();
        let (from, to) = (s.time, s.time + h);
        let end = knee.at(to - t_c);
        let walk = Walk {
            gait: &self.gait,
            body: &body,
            duration: self.params.cycle_duration,
        };
        let (message, _) = integrate(s, &walk, (from, to), &|t| knee.at(t - t_c), end)?;
        if let Some(open) = s.open.as_mut() {
            (open.reported, open.end) = (message.is_some(), None);
        }
        s.node = None;
        s.time = to;
        self.refresh_outputs();
        Ok(pending.or(message))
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

impl KneeInputs {
    fn of(c: CoordinateSample) -> Self {
        KneeInputs {
            angle: c.q,
            velocity: c.dq,
            acceleration: c.ddq,
        }
    }
}

impl PatientState {
    /// Back to the start of the open step.
    fn reopen(&mut self, open: OpenStep) {
        self.time = open.start;
        self.squared_error_integral = open.squared_error_integral;
        self.squared_power_integral = open.squared_power_integral;
        self.infeasible = open.infeasible;
        if let (Some(snapshot), Some(h)) = (&self.open_human, self.human.as_mut()) {
            snapshot.copy_step_state_into(h);
        }
    }
}

/// Integrates [from, to] on the 1 ms human grid along `path`: ∫e² dt by Gauss per piece,
/// the contraction dynamics, the frames at the grid points (`path` there, `end` at `to`)
/// and ∫P_m² dt. Returns the message of an infeasible episode that starts and the length
/// of the last piece.
fn integrate(
    s: &mut PatientState,
    walk: &Walk,
    (from, to): (f64, f64),
    path: &dyn Fn(f64) -> CoordinateSample,
    end: CoordinateSample,
) -> Result<(Option<String>, f64), String> {
    let snap = 1e-9 * HUMAN_STEP;
    let mut message = None;
    let mut a = from;
    let mut last = 0.0;
    while to - a > snap {
        let k = ((a - s.start_time) / HUMAN_STEP + 1e-9).floor() + 1.0;
        let mut b = s.start_time + k * HUMAN_STEP;
        if b > to - snap {
            b = to;
        }
        s.squared_error_integral += squared_error(walk.gait, walk.duration, &|t| path(t).q, a, b);
        if let Some(human) = s.human.as_mut() {
            let m = human_piece(
                human,
                walk,
                (a, b),
                &|t| path(t).q,
                if b == to { end } else { path(b) },
                &mut s.squared_power_integral,
                None,
                &mut s.infeasible,
            )?;
            if message.is_none() {
                message = m;
            }
        }
        last = b - a;
        a = b;
    }
    Ok((message, last))
}

/// The knee at t0 for the first step [t0, t0 + h], given the inputs at both ends: those at
/// t0, unless the step's end contradicts them — the trapezoid of θ̇ explains less than
/// half of the step's displacement, a jump no smooth knee makes (the master has not set
/// the knee there: fmpy's zeros, or start values off the motor's) — then the quadratic
/// back from the end, θ₁ − θ̇₁ h + θ̈₁ h²/2.
fn first_knee(start: CoordinateSample, end: CoordinateSample, h: f64) -> CoordinateSample {
    let residual = end.q - start.q - 0.5 * h * (start.dq + end.dq);
    let motion = (end.q - start.q).abs() + 0.5 * h * (start.dq.abs() + end.dq.abs());
    if residual.abs() <= 0.5 * motion {
        return start;
    }
    CoordinateSample {
        q: end.q - end.dq * h + 0.5 * end.ddq * h * h,
        dq: end.dq - end.ddq * h,
        ddq: end.ddq,
    }
}

/// ∫_a^b (θ_ref − θ)² dt along the knee path θ(t), 3-point Gauss–Legendre (exact for
/// polynomials of degree 5; the reference is smooth on a 1 ms piece).
fn squared_error(
    gait: &GaitTrajectory,
    duration: f64,
    knee: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
) -> f64 {
    const X: f64 = 0.774_596_669_241_483_4; // sqrt(3/5)
    let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
    let e2 = |t: f64| {
        let e = gait.knee.value(wrap_phase(t / duration)) - knee(t);
        e * e
    };
    r * (5.0 / 9.0 * e2(m - r * X) + 8.0 / 9.0 * e2(m) + 5.0 / 9.0 * e2(m + r * X))
}
