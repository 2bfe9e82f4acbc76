//! The `KafoOrthosis` model (SPEC §7–§8): gait reference → PI controller → knee motor →
//! knee angle, with the running metrics. Plain Rust: the FMU layer maps its variables.

use crate::check;
use serde::{Deserialize, Serialize};

use std::sync::Arc;

use super::controller::PiController;
use super::gait::{wrap_phase, CoordinateSample, GaitTrajectory};
use super::human::{HumanFrame, HumanModel, HumanParameters, InfeasibleEpisode};
use super::knee_loop::{KneeLoop, LoopState, Reference};
use super::mechanics::body_dimensions::BodyDimensions;
use super::mechanics::inverse_dynamics::joint_torques_at;
use super::mechanics::kinematics::Geometry;
use super::mechanics::segments::BodyParameters;
use super::metrics::{self, CostWeights};
use super::motor::Motor;
use super::muscle::params::{MuscleSet, B_R_VAN_SOEST};
use super::passive::PassiveMoments;
use super::sharing::{SharingWeights, SolverChoice};

/// Grid of the human model [s]: contraction dynamics, inverse dynamics and sharing are
/// evaluated at t0 + k·HUMAN_STEP and at every communication point, so results do not
/// depend on the communication step size.
pub const HUMAN_STEP: f64 = 1e-3;

/// Longest gait cycle [s]. Initialization runs one cycle (P_ref, periodic start), so the
/// bound also bounds the time fmi2ExitInitializationMode takes (≈ 0.3 s at 100 s).
pub const MAX_CYCLE_DURATION: f64 = 100.0;

/// The AIS C patient of SPEC §5 (1 = innervated, 0 = fully denervated), muscle order §2.
pub const AIS_C_WEAKNESS: [f64; 8] = [1.0, 0.2, 1.0, 0.2, 0.2, 0.2, 0.2, 0.2];

/// Everything fixed during a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KafoParameters {
    pub kp: f64,
    pub ki: f64,
    pub use_voltage_limit: bool,
    /// V_max [V] when the limit is on.
    pub voltage_max: f64,
    pub motor: Motor,
    pub beta: f64,
    /// e_ref [rad]; 0 selects SPEC §8's default, the RMS of the reference knee angle.
    pub e_ref: f64,
    /// P_ref [W]; 0 selects SPEC §8's default, the RMS muscle power of the same patient
    /// following the reference exactly.
    pub p_ref: f64,
    /// Couple the human model (inverse dynamics, muscles, sharing) into each step.
    pub human_enabled: bool,
    /// T*_o per joint [N·m].
    pub orthosis_max_torque: [f64; 3],
    /// Multiplies the passive joint moments (SCI patients: > 1).
    pub passive_scale: f64,
    pub sharing_weights: SharingWeights,
    pub solver: SolverChoice,
    /// t_f, duration of one gait cycle [s].
    pub cycle_duration: f64,
    /// Body mass [kg] (human model).
    pub body_mass: f64,
    /// Height and segment lengths [m] (0: from the trial, else scaled with the height;
    /// [`crate::mechanics::body_dimensions`]).
    #[serde(default)]
    pub body: BodyDimensions,
    /// Weakness factors p_j ∈ [0, 1] (human model).
    pub weakness: [f64; 8],
    pub use_external_reference: bool,
    /// θ_k(0) − θ_ref(0) [rad].
    pub knee_angle_start_offset: f64,
    /// θ̇_k(0) − θ̇_ref(0) [rad/s].
    pub knee_velocity_start_offset: f64,
    /// Start on the periodic orbit of the loop (a patient already walking; SPEC §7's
    /// default) instead of on the reference with the integrator at 0.
    pub periodic_start: bool,
    /// Hill constant B_r of the force–velocity relation [1/s] (default 5.2, van Soest &
    /// Bobbert; the paper prints 0.52).
    pub muscle_b_r: f64,
}

impl Default for KafoParameters {
    fn default() -> Self {
        let pi = PiController::default();
        KafoParameters {
            kp: pi.kp,
            ki: pi.ki,
            use_voltage_limit: false,
            voltage_max: 24.0,
            muscle_b_r: B_R_VAN_SOEST,
            motor: Motor::default(),
            beta: 0.5,
            e_ref: 0.0,
            p_ref: 0.0,
            human_enabled: true,
            orthosis_max_torque: [100.0; 3],
            passive_scale: 1.0,
            sharing_weights: SharingWeights::default(),
            solver: SolverChoice::Structured,
            cycle_duration: 0.987,
            body_mass: 57.75,
            body: BodyDimensions::default(),
            weakness: AIS_C_WEAKNESS,
            use_external_reference: false,
            knee_angle_start_offset: 0.0,
            knee_velocity_start_offset: 0.0,
            periodic_start: true,
        }
    }
}

impl KafoParameters {
    pub fn controller(&self) -> PiController {
        PiController {
            kp: self.kp,
            ki: self.ki,
            voltage_limit: self.use_voltage_limit.then_some(self.voltage_max),
        }
    }

    /// Checks every parameter; the message names the offending variable.
    pub fn validate(&self) -> Result<(), String> {
        self.controller().validate()?;
        self.motor.validate()?;
        check::fraction("cost.beta", self.beta)?;
        check::non_negative_or_automatic("cost.p_ref", self.p_ref)?;
        for (k, t) in self.orthosis_max_torque.iter().enumerate() {
            check::non_negative(&format!("orthosis.max_torque[{}]", k + 1), *t)?;
        }
        check::non_negative("passive.scale", self.passive_scale)?;
        self.sharing_weights
            .validate()
            .map_err(|e| format!("sharing weights: {e}"))?;
        check::non_negative_or_automatic("cost.e_ref", self.e_ref)?;
        check::positive("muscle.b_r", self.muscle_b_r)?;
        if !(self.cycle_duration.is_finite()
            && self.cycle_duration > 0.0
            && self.cycle_duration <= MAX_CYCLE_DURATION)
        {
            return Err(format!(
                "gait.duration must be in (0, {MAX_CYCLE_DURATION}] s, got {}",
                self.cycle_duration
            ));
        }
        check::positive("patient.body_mass", self.body_mass)?;
        self.body.validate()?;
        for (j, p) in self.weakness.iter().enumerate() {
            check::fraction(&format!("patient.weakness[{}]", j + 1), *p)?;
        }
        check::finite("knee.angle_start_offset", self.knee_angle_start_offset)?;
        check::finite(
            "knee.velocity_start_offset",
            self.knee_velocity_start_offset,
        )?;
        Ok(())
    }

    /// The human model's parameters on `gait` (raw or effective: the muscles scale with
    /// the body the trajectory and [`KafoParameters::body`] resolve to).
    pub fn human(&self, gait: &GaitTrajectory) -> HumanParameters {
        let mut muscles = MuscleSet::gait2d().scaled(self.body.resolve(gait).muscle_scale);
        muscles.hill.b_r = self.muscle_b_r;
        HumanParameters {
            muscles,
            weakness: self.weakness,
            passive: PassiveMoments {
                scale: self.passive_scale,
                ..PassiveMoments::default()
            },
            orthosis_max_torque: self.orthosis_max_torque,
            weights: self.sharing_weights,
            solver: self.solver,
        }
    }
}

/// Values the environment sets between steps (held over a step).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KafoInputs {
    /// θ_ref from outside [rad], used when `use_external_reference`.
    pub knee_angle_ref_in: f64,
    /// Voltage added to the controller output before the limit [V].
    pub voltage_disturbance: f64,
}

/// Everything the model reports at the current time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KafoOutputs {
    pub phase: f64,
    pub hip_angle_ref: f64,
    pub knee_angle_ref: f64,
    pub ankle_angle_ref: f64,
    pub knee_velocity_ref: f64,
    pub knee_angle: f64,
    pub knee_velocity: f64,
    pub knee_acceleration: f64,
    pub knee_error: f64,
    pub motor_voltage: f64,
    pub squared_error_integral: f64,
    pub mise: f64,
    pub cost: f64,
    /// (1 − β) ∫ (e/e_ref)² dt [s].
    pub cost_tracking: f64,
    /// β ∫ (P_m/P_ref)² dt [s].
    pub cost_muscle: f64,
    /// e_ref actually used [rad].
    pub e_ref: f64,
    /// P_ref actually used [W].
    pub p_ref: f64,
    /// ∫ P_m² dt [W²·s] (the muscle term without β and P_ref).
    pub squared_power_integral: f64,
    /// ∫ Σ_j (F_j v_ce,j)² dt [W²·s] (muscle power squared per muscle, then summed).
    pub squared_power_sum_integral: f64,
    /// The human frame at the current time (zeros when the human model is off).
    pub human: HumanFrame,
}

/// What one step reports besides the new state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Set when the demand became infeasible during this step (once per episode).
    pub infeasible: Option<String>,
}

/// The trajectory a model runs on with its geometry ([`Geometry::of`]), computed once
/// when the trajectory is (re)built: the inverse dynamics need it every frame.
#[derive(Clone, Debug)]
pub struct ModelGait {
    pub trajectory: Arc<GaitTrajectory>,
    pub geometry: Geometry,
}

impl ModelGait {
    pub fn new(trajectory: GaitTrajectory) -> Self {
        let geometry = Geometry::of(&trajectory);
        ModelGait {
            trajectory: Arc::new(trajectory),
            geometry,
        }
    }
}

impl std::ops::Deref for ModelGait {
    type Target = GaitTrajectory;
    fn deref(&self) -> &GaitTrajectory {
        &self.trajectory
    }
}

/// The closed-loop orthosis model.
#[derive(Clone, Debug)]
pub struct KafoModel {
    pub params: KafoParameters,
    pub inputs: KafoInputs,
    /// The trajectory the model runs on: `trial` under `params.body`
    /// ([`BodyDimensions::apply`], rebuilt at restart when the body changed).
    gait: ModelGait,
    /// The trial as given (Winter's stride or a user trial) and the body `gait` is for.
    trial: Arc<GaitTrajectory>,
    gait_body: BodyDimensions,
    time: f64,
    start_time: f64,
    knee_loop: KneeLoop,
    human: Option<HumanModel>,
    body: BodyParameters,
    /// ∫ P_m² dt since the start [W²·s] (trapezoid on the human grid).
    squared_power_integral: f64,
    /// ∫ Σ_j (F_j v_ce,j)² dt since the start [W²·s] (same trapezoid).
    squared_power_sum_integral: f64,
    /// P_ref in use (from the parameter or the reference run at initialization).
    p_ref: f64,
    /// Inside an infeasible episode (residual above the threshold).
    infeasible: InfeasibleEpisode,
    /// Why the human model could not be set up at the last restart.
    human_error: Option<String>,
    /// Why the periodic start could not be computed at the last restart.
    start_error: Option<String>,
    /// The last periodic start and what it was computed from (see [`PeriodicStartMemo`]).
    periodic_memo: Option<PeriodicStartMemo>,
    outputs: KafoOutputs,
}

/// A periodic start with exactly the inputs it was computed from. `restart` runs after
/// every batch of parameter sets before initialization (a master typically sends several),
/// and most batches do not touch the loop: they reuse the orbit instead of recomputing it
/// (a pure function of these inputs, so a reused orbit is bit-identical to a new one).
#[derive(Clone, Debug)]
struct PeriodicStartMemo {
    /// k_p, k_i, the voltage limit (NaN bits for none), K, τ, t_f, t0, the disturbance
    /// and the held external reference, as bit patterns.
    numbers: [u64; 9],
    external_reference: bool,
    gait: Arc<GaitTrajectory>,
    orbit: Result<LoopState, String>,
}

impl PeriodicStartMemo {
    fn numbers(model: &KafoModel, t0: f64) -> [u64; 9] {
        let c = model.params.controller();
        [
            c.kp,
            c.ki,
            c.voltage_limit.unwrap_or(f64::NAN),
            model.params.motor.gain,
            model.params.motor.time_constant,
            model.params.cycle_duration,
            t0,
            model.inputs.voltage_disturbance,
            model.inputs.knee_angle_ref_in,
        ]
        .map(f64::to_bits)
    }

    fn answers(&self, model: &KafoModel, numbers: &[u64; 9]) -> bool {
        self.numbers == *numbers
            && self.external_reference == model.params.use_external_reference
            && (Arc::ptr_eq(&self.gait, &model.gait.trajectory) || *self.gait == *model.gait)
    }
}

impl Default for KafoModel {
    fn default() -> Self {
        Self::new(Arc::new(GaitTrajectory::winter()))
    }
}

impl KafoModel {
    pub fn new(gait: Arc<GaitTrajectory>) -> Self {
        let params = KafoParameters::default();
        let knee_loop = KneeLoop::new(params.controller(), params.motor, LoopState::default_zero());
        let mut model = KafoModel {
            body: BodyParameters::new(params.body_mass),
            params,
            inputs: KafoInputs::default(),
            gait: ModelGait::new(BodyDimensions::default().apply(&gait)),
            trial: gait,
            gait_body: BodyDimensions::default(),
            time: 0.0,
            start_time: 0.0,
            knee_loop,
            human: None,
            squared_power_integral: 0.0,
            squared_power_sum_integral: 0.0,
            p_ref: 1.0,
            infeasible: InfeasibleEpisode::default(),
            human_error: None,
            start_error: None,
            periodic_memo: None,
            outputs: KafoOutputs::default(),
        };
        model.restart(0.0);
        model
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The trajectory the model runs on: the trial with the body's lengths
    /// ([`BodyDimensions::apply`]).
    pub fn gait(&self) -> &GaitTrajectory {
        &self.gait
    }

    /// The body in use: `patient.*` resolved against the trial.
    pub fn effective_body(&self) -> crate::mechanics::EffectiveBody {
        self.params.body.resolve(&self.trial)
    }

    /// Replaces the gait reference (a user trial); [`KafoModel::restart`] or
    /// [`KafoModel::initialize`] then derive the start (periodic orbit, P_ref) from it.
    pub fn set_gait(&mut self, gait: Arc<GaitTrajectory>) {
        self.gait = ModelGait::new(self.params.body.apply(&gait));
        self.gait_body = self.params.body;
        self.trial = gait;
    }

    /// Phase s = frac(t / t_f) of the gait cycle at time t (0 = right toe-off).
    pub fn phase(&self, t: f64) -> f64 {
        wrap_phase(t / self.params.cycle_duration)
    }

    /// Knee reference θ_ref and θ̇_ref at time t from the gait series.
    fn knee_reference(&self, t: f64) -> (f64, f64) {
        let (q, dq, _) = self.gait.knee.eval(self.phase(t));
        (q, dq / self.params.cycle_duration)
    }

    fn e_ref(&self) -> f64 {
        if self.params.e_ref > 0.0 {
            self.params.e_ref
        } else {
            self.gait.knee.rms_about_mean()
        }
    }

    /// Copies into `other` everything [`KafoModel::step`] changes — time, loop, muscles,
    /// sharing warm start, integrals, episode and outputs — and nothing else (parameters,
    /// inputs, gait, body and solver settings stay `other`'s). With `other` a model of the
    /// same instance, this is a checkpoint before a step, and the reverse copy undoes the
    /// step: the states, not the whole model (≈ 20 KiB), on every step. If
    /// `other`'s human model is not of the same kind (one side has none), it becomes a
    /// full copy.
    pub fn copy_step_state_into(&self, other: &mut Self) {
        match (&self.human, &mut other.human) {
            (Some(mine), Some(theirs)) => mine.copy_step_state_into(theirs),
            (None, None) => {}
            _ => {
                other.clone_from(self);
                return;
            }
        }
        other.time = self.time;
        self.knee_loop.copy_step_state_into(&mut other.knee_loop);
        other.squared_power_integral = self.squared_power_integral;
        other.infeasible = self.infeasible;
        other.outputs = self.outputs;
    }

    /// Puts the model at its initial condition at time t0 (SPEC §7: knee on the reference
    /// in angle and velocity, integrator 0, unless the start offsets say otherwise; muscles
    /// in static equilibrium). Parameters are not checked here (see
    /// [`KafoModel::validate`]); P_ref is set by [`KafoModel::initialize`].
    pub fn restart(&mut self, t0: f64) {
        if self.gait_body != self.params.body {
            self.gait = ModelGait::new(self.params.body.apply(&self.trial));
            self.gait_body = self.params.body;
        }
        self.time = t0;
        self.start_time = t0;
        let (r, dr) = if self.params.use_external_reference {
            (self.inputs.knee_angle_ref_in, 0.0)
        } else {
            self.knee_reference(t0)
        };
        let mut state = LoopState {
            integral: 0.0,
            angle: r + self.params.knee_angle_start_offset,
            velocity: dr + self.params.knee_velocity_start_offset,
        };
        self.knee_loop = KneeLoop::new(self.params.controller(), self.params.motor, state);
        self.start_error = None;
        if self.params.periodic_start {
            let numbers = PeriodicStartMemo::numbers(self, t0);
            let orbit = match &self.periodic_memo {
                Some(m) if m.answers(self, &numbers) => m.orbit.clone(),
                _ => {
                    let orbit = self.periodic_state(t0);
                    self.periodic_memo = Some(PeriodicStartMemo {
                        numbers,
                        external_reference: self.params.use_external_reference,
                        gait: Arc::clone(&self.gait.trajectory),
                        orbit: orbit.clone(),
                    });
                    orbit
                }
            };
            match orbit {
                Ok(p) => {
                    state = p;
                    self.knee_loop =
                        KneeLoop::new(self.params.controller(), self.params.motor, state);
                }
                Err(e) => self.start_error = Some(e),
            }
        }
        self.body = BodyParameters::new(self.params.body_mass);
        self.squared_power_integral = 0.0;
        self.squared_power_sum_integral = 0.0;
        self.infeasible = InfeasibleEpisode::default();
        self.human = None;
        self.human_error = None;
        if self.params.human_enabled && self.params.validate().is_ok() {
            let (hip, ankle) = self.hip_ankle(t0);
            let built =
                HumanModel::new(self.params.human(&self.gait), [hip.q, state.angle, ankle.q])
                    .and_then(|mut h| {
                        share_at(
                            &mut h,
                            &Walk {
                                gait: &self.gait,
                                body: &self.body,
                                duration: self.params.cycle_duration,
                            },
                            t0,
                            &self.knee_loop,
                            r,
                            self.inputs,
                        )?;
                        Ok(h)
                    });
            match built {
                Ok(h) => self.human = Some(h),
                Err(e) => self.human_error = Some(e),
            }
        }
        self.refresh_outputs();
    }

    /// Checks the parameters, restarts at t0 and fixes P_ref (SPEC §8: by default the RMS
    /// muscle power of one cycle of the same patient following the reference exactly).
    pub fn initialize(&mut self, t0: f64) -> Result<(), String> {
        self.validate()?;
        self.restart(t0);
        if let Some(e) = &self.start_error {
            return Err(format!("controller.periodic_start: {e}"));
        }
        if let Some(e) = &self.human_error {
            return Err(format!("human model at the start time: {e}"));
        }
        self.p_ref = if self.params.p_ref > 0.0 {
            self.params.p_ref
        } else if self.params.human_enabled {
            // No muscle power at all (every p = 0): any normalizer gives a zero term.
            self.reference_muscle_power(t0)?.max(1e-9)
        } else {
            1.0
        };
        self.refresh_outputs();
        Ok(())
    }

    /// RMS muscle power over one cycle from t0 with the knee exactly on the gait reference.
    pub fn reference_muscle_power(&self, t0: f64) -> Result<f64, String> {
        reference_muscle_power(
            self.params.human(&self.gait),
            &Walk {
                gait: &self.gait,
                body: &self.body,
                duration: self.params.cycle_duration,
            },
            t0,
        )
    }

    /// The loop state on its periodic orbit at t0 (the gait reference repeats every t_f;
    /// an external reference is held at its current value).
    fn periodic_state(&self, t0: f64) -> Result<LoopState, String> {
        let d = self.inputs.voltage_disturbance;
        if self.params.use_external_reference {
            let r = Reference::Held(self.inputs.knee_angle_ref_in);
            return self
                .knee_loop
                .periodic_state(t0, self.params.cycle_duration, &r, d);
        }
        let gait = Arc::clone(&self.gait.trajectory);
        let duration = self.params.cycle_duration;
        let f = move |t: f64| gait.knee.value(wrap_phase(t / duration));
        self.knee_loop
            .periodic_state(t0, duration, &Reference::Function(&f), d)
    }

    /// Hip and ankle (q, q̇, q̈) from the gait reference at time t.
    fn hip_ankle(&self, t: f64) -> (CoordinateSample, CoordinateSample) {
        hip_ankle(&self.gait, self.params.cycle_duration, t)
    }

    pub fn validate(&self) -> Result<(), String> {
        self.params.validate()
    }

    /// Advances the model by h from its current time. Between communication points the
    /// step is cut at the human grid t0 + k·[`HUMAN_STEP`]; on each piece the loop is
    /// integrated, the muscles follow the hip/ankle reference and the knee's cubic Hermite
    /// path, and the frame at its end is shared.
    pub fn step(&mut self, h: f64) -> Result<StepReport, String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("step size must be finite and > 0, got {h}"));
        }
        let t_end = self.time + h;
        let mut report = StepReport::default();
        let mut a = self.time;
        let snap = 1e-9 * HUMAN_STEP;
        while t_end - a > snap {
            let k = ((a - self.start_time) / HUMAN_STEP + 1e-9).floor() + 1.0;
            let mut b = self.start_time + k * HUMAN_STEP;
            if b > t_end - snap {
                b = t_end;
            }
            self.piece(a, b, &mut report)?;
            a = b;
        }
        self.time = t_end;
        self.refresh_outputs();
        Ok(report)
    }

    /// One piece [a, b] of a step.
    fn piece(&mut self, a: f64, b: f64, report: &mut StepReport) -> Result<(), String> {
        let before = self.knee_loop.state;
        let duration = self.params.cycle_duration;
        if self.params.use_external_reference {
            self.knee_loop.step(
                a,
                b - a,
                &Reference::Held(self.inputs.knee_angle_ref_in),
                self.inputs.voltage_disturbance,
            )?;
        } else {
            let gait = Arc::clone(&self.gait.trajectory);
            let r = move |t: f64| gait.knee.value(wrap_phase(t / duration));
            self.knee_loop.step(
                a,
                b - a,
                &Reference::Function(&r),
                self.inputs.voltage_disturbance,
            )?;
        }
        let Some(human) = self.human.as_mut() else {
            return Ok(());
        };
        let after = self.knee_loop.state;
        let gait = &self.gait;
        let knee = Hermite::new(
            a,
            b,
            before.angle,
            before.velocity,
            after.angle,
            after.velocity,
        );
        let reference = if self.params.use_external_reference {
            self.inputs.knee_angle_ref_in
        } else {
            gait.knee.value(wrap_phase(b / duration))
        };
        let knee_b = CoordinateSample {
            q: after.angle,
            dq: after.velocity,
            ddq: self
                .knee_loop
                .acceleration(reference, self.inputs.voltage_disturbance),
        };
        let walk = Walk {
            gait,
            body: &self.body,
            duration,
        };
        let message = human_piece(
            human,
            &walk,
            (a, b),
            &|t| knee.at(t),
            knee_b,
            &mut self.squared_power_integral,
            Some(&mut self.squared_power_sum_integral),
            &mut self.infeasible,
        )?;
        if report.infeasible.is_none() {
            report.infeasible = message;
        }
        Ok(())
    }

    /// Sets the time without integrating (the FMI layer snaps to the master's clock
    /// within its tolerance).
    pub fn set_time(&mut self, t: f64) {
        // Usually the master's clock is exactly ours, and the outputs are current (every
        // change of state, inputs or parameters refreshes them): nothing to recompute.
        if t.to_bits() != self.time.to_bits() {
            self.time = t;
            self.refresh_outputs();
        }
    }

    pub fn outputs(&self) -> &KafoOutputs {
        &self.outputs
    }

    /// Recomputes the outputs from state, inputs and parameters (after a step or a set).
    pub fn refresh_outputs(&mut self) {
        let t = self.time;
        let s = self.phase(t);
        let duration = self.params.cycle_duration;
        let (knee_series, knee_series_rate) = self.knee_reference(t);
        let knee_ref = if self.params.use_external_reference {
            self.inputs.knee_angle_ref_in
        } else {
            knee_series
        };
        let d = self.inputs.voltage_disturbance;
        let state = self.knee_loop.state;
        let sq = self.knee_loop.squared_error_integral;
        let e_ref = self.e_ref();
        let weights = CostWeights {
            beta: self.params.beta,
            e_ref,
        };
        let cost_tracking = weights.tracking(sq);
        let cost_muscle =
            self.params.beta * self.squared_power_integral / (self.p_ref * self.p_ref);
        self.outputs = KafoOutputs {
            phase: s,
            hip_angle_ref: self.gait.hip.value(s),
            knee_angle_ref: knee_ref,
            ankle_angle_ref: self.gait.ankle.value(s),
            knee_velocity_ref: if self.params.use_external_reference {
                0.0
            } else {
                knee_series_rate
            },
            knee_angle: state.angle,
            knee_velocity: state.velocity,
            knee_acceleration: self.knee_loop.acceleration(knee_ref, d),
            knee_error: knee_ref - state.angle,
            motor_voltage: self.knee_loop.voltage(knee_ref, d),
            squared_error_integral: sq,
            mise: metrics::mise(sq, duration),
            cost: cost_tracking + cost_muscle,
            cost_tracking,
            cost_muscle,
            e_ref,
            p_ref: self.p_ref,
            squared_power_integral: self.squared_power_integral,
            squared_power_sum_integral: self.squared_power_sum_integral,
            human: self.human.as_ref().map(|h| *h.frame()).unwrap_or_default(),
        };
    }

    /// The loop state (for FMU state save/restore and tests).
    pub fn loop_state(&self) -> (LoopState, f64) {
        (self.knee_loop.state, self.knee_loop.squared_error_integral)
    }

    /// Frames the structured solver handed to clarabel so far.
    pub fn sharing_fallbacks(&self) -> u64 {
        self.human.as_ref().map_or(0, |h| h.fallbacks())
    }
}

#[inline(always)]
fn sample(series: &super::gait::FourierSeries, duration: f64, t: f64) -> CoordinateSample {
    let (v, d1, d2) = series.eval(wrap_phase(t / duration));
    CoordinateSample {
        q: v,
        dq: d1 / duration,
        ddq: d2 / (duration * duration),
    }
}

/// Hip and ankle (q, q̇, q̈) of the gait reference at time t for a cycle of `duration`.
/// Inlined, so that the two series share one `sin_cos` of the phase (LLVM merges them).
#[inline(always)]
pub fn hip_ankle(
    gait: &GaitTrajectory,
    duration: f64,
    t: f64,
) -> (CoordinateSample, CoordinateSample) {
    (
        sample(&gait.hip, duration, t),
        sample(&gait.ankle, duration, t),
    )
}

/// The knee reference (q, q̇, q̈) at time t.
pub fn knee_sample(gait: &GaitTrajectory, duration: f64, t: f64) -> CoordinateSample {
    sample(&gait.knee, duration, t)
}

/// Inverse dynamics at the actual kinematics (reference hip and ankle, the loop's knee)
/// and the sharing of the result, at time t; `reference` is the knee reference the loop
/// tracks at t (for the knee acceleration).
fn share_at<'h>(
    human: &'h mut HumanModel,
    walk: &Walk,
    t: f64,
    knee_loop: &KneeLoop,
    reference: f64,
    inputs: KafoInputs,
) -> Result<&'h HumanFrame, String> {
    let state = knee_loop.state;
    let knee = CoordinateSample {
        q: state.angle,
        dq: state.velocity,
        ddq: knee_loop.acceleration(reference, inputs.voltage_disturbance),
    };
    walk.share_frame(human, t, knee)
}

/// What the human walks on (KafoOrthosis and PatientGait): the model's gait trajectory at
/// a cycle of `duration` seconds, by a body of these segment parameters.
#[derive(Clone, Copy)]
pub struct Walk<'a> {
    pub gait: &'a ModelGait,
    pub body: &'a BodyParameters,
    pub duration: f64,
}

impl Walk<'_> {
    /// Inverse dynamics at hip and ankle on the gait reference and the knee at `knee`
    /// (q, q̇, q̈), then the sharing of the net torques at time t.
    pub fn share_frame<'h>(
        &self,
        human: &'h mut HumanModel,
        t: f64,
        knee: CoordinateSample,
    ) -> Result<&'h HumanFrame, String> {
        let Walk {
            gait,
            body,
            duration,
        } = *self;
        let (hip, ankle) = hip_ankle(gait, duration, t);
        let tq = joint_torques_at(&gait.geometry, gait, body, t, duration, Some(knee));
        human.share(
            [hip.q, knee.q, ankle.q],
            [hip.dq, knee.dq, ankle.dq],
            tq.torques(),
        )
    }
}

/// The human side of one piece [a, b] of a step (KafoOrthosis and PatientGait): the
/// muscles' contraction dynamics along the hip/ankle reference and `knee_path`, the frame
/// at b with the knee at `knee_b`, the trapezoids of ∫P_m² dt and (if asked) of
/// ∫Σ_j (F_j v_ce,j)² dt, and the infeasible-episode bookkeeping. Returns the message of an episode that starts at b.
#[allow(clippy::too_many_arguments)]
pub fn human_piece(
    human: &mut HumanModel,
    walk: &Walk,
    (a, b): (f64, f64),
    knee_path: &dyn Fn(f64) -> f64,
    knee_b: CoordinateSample,
    squared_power_integral: &mut f64,
    squared_power_sum_integral: Option<&mut f64>,
    infeasible: &mut InfeasibleEpisode,
) -> Result<Option<String>, String> {
    let sum_of_squares = |f: &HumanFrame| {
        f.muscle_force
            .iter()
            .zip(&f.fiber_velocity)
            .map(|(force, v)| (force * v) * (force * v))
            .sum::<f64>()
    };
    let p_before = human.frame().muscle_power;
    let s_before = sum_of_squares(human.frame());
    human.advance(a, b - a, &|t| {
        let (hip, ankle) = hip_ankle(walk.gait, walk.duration, t);
        [hip.q, knee_path(t), ankle.q]
    });
    let frame = walk.share_frame(human, b, knee_b)?;
    let p = frame.muscle_power;
    *squared_power_integral += 0.5 * (b - a) * (p_before * p_before + p * p);
    if let Some(i) = squared_power_sum_integral {
        *i += 0.5 * (b - a) * (s_before + sum_of_squares(frame));
    }
    Ok(infeasible.update(frame.residual).then(|| {
        format!(
            "at t = {b:.6} s the torque demand exceeds muscles and orthosis: reserve torques (hip, knee, ankle) = ({:.3}, {:.3}, {:.3}) N·m; reported as sharing.residual until it is feasible again",
            frame.reserve_torque[0], frame.reserve_torque[1], frame.reserve_torque[2]
        )
    }))
}

/// RMS muscle power over one cycle from t0 with the knee exactly on the gait reference
/// (SPEC §8's P_ref; KafoOrthosis and PatientGait).
pub fn reference_muscle_power(
    params: HumanParameters,
    walk: &Walk,
    t0: f64,
) -> Result<f64, String> {
    let Walk {
        gait,
        body,
        duration,
    } = *walk;
    let at = |t: f64| {
        let (hip, ankle) = hip_ankle(gait, duration, t);
        [hip, knee_sample(gait, duration, t), ankle]
    };
    let q0 = at(t0);
    let mut human = HumanModel::new(params, [q0[0].q, q0[1].q, q0[2].q])?;
    let frame = |human: &mut HumanModel, t: f64| -> Result<f64, String> {
        let q = at(t);
        let tq = joint_torques_at(&gait.geometry, gait, body, t, duration, None);
        let f = human.share(
            [q[0].q, q[1].q, q[2].q],
            [q[0].dq, q[1].dq, q[2].dq],
            tq.torques(),
        )?;
        Ok(f.muscle_power)
    };
    let n = (duration / HUMAN_STEP).ceil() as usize;
    let mut p_prev = frame(&mut human, t0)?;
    let mut integral = 0.0;
    for k in 0..n {
        let a = t0 + k as f64 * HUMAN_STEP;
        let b = (t0 + (k + 1) as f64 * HUMAN_STEP).min(t0 + duration);
        human.advance(a, b - a, &|t| {
            let q = at(t);
            [q[0].q, q[1].q, q[2].q]
        });
        let p = frame(&mut human, b)?;
        integral += 0.5 * (b - a) * (p_prev * p_prev + p * p);
        p_prev = p;
    }
    Ok((integral / duration).sqrt())
}

/// The knee loop's state on its periodic orbit at t0 for these parameters (what
/// KafoOrthosis starts from with `controller.periodic_start`, the default): the start
/// values of a composed KneeController + KneeMotor system that should match it.
pub fn periodic_start(params: &KafoParameters, t0: f64) -> Result<LoopState, String> {
    periodic_signals(params, t0).map(|s| s.state)
}

/// The loop's signals at t0 on its periodic orbit: what a composed KneeController +
/// KneeMotor + PatientGait system exchanges at the start (the start values of its connected
/// inputs, so that a master that sets no input before the first step starts consistent).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicSignals {
    /// θ_ref(t0) [rad].
    pub angle_ref: f64,
    /// θ_k, θ̇_k [rad, rad/s] and the loop state.
    pub state: LoopState,
    /// θ̈_k(t0) [rad/s²] (the motor at the voltage below).
    pub acceleration: f64,
    /// V(t0) [V] (no disturbance).
    pub voltage: f64,
}

/// [`periodic_start`] with the signals of the loop at t0.
pub fn periodic_signals(params: &KafoParameters, t0: f64) -> Result<PeriodicSignals, String> {
    let mut m = KafoModel {
        params: KafoParameters {
            periodic_start: true,
            human_enabled: false,
            ..params.clone()
        },
        ..KafoModel::default()
    };
    m.validate()?;
    m.restart(t0);
    if let Some(e) = m.start_error {
        return Err(e);
    }
    let (r, _) = m.knee_reference(t0);
    Ok(PeriodicSignals {
        angle_ref: r,
        state: m.knee_loop.state,
        acceleration: m.knee_loop.acceleration(r, 0.0),
        voltage: m.knee_loop.voltage(r, 0.0),
    })
}

/// The cubic Hermite through (θ, θ̇) at both ends of [a, b]: the knee path between two
/// loop states (here and in the PatientGait model).
pub(crate) struct Hermite {
    a: f64,
    h: f64,
    q0: f64,
    m0: f64,
    q1: f64,
    m1: f64,
}

impl Hermite {
    pub(crate) fn new(a: f64, b: f64, q0: f64, v0: f64, q1: f64, v1: f64) -> Self {
        let h = b - a;
        Hermite {
            a,
            h,
            q0,
            m0: v0 * h,
            q1,
            m1: v1 * h,
        }
    }

    /// u = (t − a)/h, clamped to [0, 1].
    fn unit(&self, t: f64) -> f64 {
        ((t - self.a) / self.h).clamp(0.0, 1.0)
    }

    fn angle_at_unit(&self, u: f64) -> f64 {
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * self.q0
            + (u3 - 2.0 * u2 + u) * self.m0
            + (-2.0 * u3 + 3.0 * u2) * self.q1
            + (u3 - u2) * self.m1
    }

    /// θ(t).
    pub(crate) fn at(&self, t: f64) -> f64 {
        self.angle_at_unit(self.unit(t))
    }

    /// θ, θ̇ and θ̈ at t.
    pub(crate) fn sample(&self, t: f64) -> CoordinateSample {
        let u = self.unit(t);
        let u2 = u * u;
        let (q0, m0, q1, m1) = (self.q0, self.m0, self.q1, self.m1);
        CoordinateSample {
            q: self.angle_at_unit(u),
            dq: ((6.0 * u2 - 6.0 * u) * (q0 - q1)
                + (3.0 * u2 - 4.0 * u + 1.0) * m0
                + (3.0 * u2 - 2.0 * u) * m1)
                / self.h,
            ddq: ((12.0 * u - 6.0) * (q0 - q1) + (6.0 * u - 4.0) * m0 + (6.0 * u - 2.0) * m1)
                / (self.h * self.h),
        }
    }
}

// ---------------------------------------------------------------- FMU state

/// Everything of a [`KafoModel`] a saved FMU state carries: all but the gait trajectory,
/// which is the embedded Winter stride in every instance (kept from the model restored
/// into) and the body segments (derived from the mass). The outputs are saved as they
/// are, not recomputed, so that a state taken after a failed step reads back the same.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KafoState {
    params: KafoParameters,
    inputs: KafoInputs,
    time: f64,
    start_time: f64,
    knee_loop: KneeLoop,
    human: Option<HumanModel>,
    body_mass: f64,
    squared_power_integral: f64,
    squared_power_sum_integral: f64,
    p_ref: f64,
    infeasible: InfeasibleEpisode,
    human_error: Option<String>,
    start_error: Option<String>,
    outputs: KafoOutputs,
}

impl KafoModel {
    /// The state to save; fields listed exhaustively so a new one must be saved too.
    pub fn save(&self) -> KafoState {
        let KafoModel {
            params,
            inputs,
            gait: _,
            trial: _,
            gait_body: _,
            time,
            start_time,
            knee_loop,
            human,
            body,
            squared_power_integral,
            squared_power_sum_integral,
            p_ref,
            infeasible,
            human_error,
            start_error,
            periodic_memo: _,
            outputs,
        } = self;
        KafoState {
            params: params.clone(),
            inputs: *inputs,
            time: *time,
            start_time: *start_time,
            knee_loop: knee_loop.clone(),
            human: human.clone(),
            body_mass: body.mass,
            squared_power_integral: *squared_power_integral,
            squared_power_sum_integral: *squared_power_sum_integral,
            p_ref: *p_ref,
            infeasible: *infeasible,
            human_error: human_error.clone(),
            start_error: start_error.clone(),
            outputs: *outputs,
        }
    }

    /// Back to a saved state; the gait trajectory stays this model's.
    pub fn restore(&mut self, s: KafoState) {
        *self = KafoModel {
            params: s.params,
            inputs: s.inputs,
            gait: self.gait.clone(),
            trial: Arc::clone(&self.trial),
            gait_body: self.gait_body,
            time: s.time,
            start_time: s.start_time,
            knee_loop: s.knee_loop,
            human: s.human,
            body: BodyParameters::new(s.body_mass),
            squared_power_integral: s.squared_power_integral,
            squared_power_sum_integral: s.squared_power_sum_integral,
            p_ref: s.p_ref,
            infeasible: s.infeasible,
            human_error: s.human_error,
            start_error: s.start_error,
            periodic_memo: self.periodic_memo.take(),
            outputs: s.outputs,
        };
        // The saved parameters may describe another body than the trajectory in use.
        if self.gait_body != self.params.body {
            self.gait = ModelGait::new(self.params.body.apply(&self.trial));
            self.gait_body = self.params.body;
        }
    }
}
