//! The closed knee loop of SPEC §7: PI controller → motor → knee angle, integrated so that
//! results do not depend on the communication step size.
//!
//! State x = [z, θ, ω] with z = ∫e dt, e = θ_ref − θ. On the linear branch
//!
//! ```text
//! ż = θ_ref − θ
//! θ̇ = ω
//! ω̇ = (K (k_p (θ_ref − θ) + k_i z + d) − ω) / τ
//! ```
//!
//! i.e. ẋ = A x + b_r θ_ref(t) + b_c d. When a voltage limit is set and reached, V = ±V_max,
//! the integrator is frozen (clamping anti-windup) and the loop is again linear
//! (ż = 0, ω̇ = (K V_max − ω)/τ). Each branch is integrated with 3-stage Gauss–Legendre
//! collocation (order 6, A-stable) on substeps of at most [`MAX_SUBSTEP`]; because the
//! system is linear the collocation equations are solved once per substep length and reduce
//! to fixed matrices (a [`Discretization`]). With a smooth reference the global error is
//! below 1e-10 rad (see the tests), so communication steps of 1 ms and 20 ms give the same
//! trajectory to that tolerance. The squared tracking error is integrated by the same
//! collocation (as an appended state that does not feed back), so ∫e² dt has order 6 too.
//! Branch switches are located by bisection inside the substep.

#![allow(clippy::needless_range_loop)] // index loops read like the collocation formulas

/// The loop's equations as the shipped documentation states them.
pub const EQUATIONS: &str = "\
phase            s = frac(t / t_f),  t_f = gait.duration
reference        theta_ref(t) = q_knee(s),  d/dt = q'(s)/t_f,  d2/dt2 = q''(s)/t_f^2
                 q(s) = a0 + sum_n [a_n cos(2 pi n s) + b_n sin(2 pi n s)]  (Winter's stride)
error            e = theta_ref - theta_k
controller       u = k_p e + k_i z + d,  z' = e      (d = motor.voltage_disturbance)
voltage limit    V = clamp(u, -V_max, V_max); while saturated z' = 0 (clamping anti-windup)
motor            P(s) = theta/V = K / (s (tau s + 1)):  theta' = omega,  tau omega' + omega = K V
start (default)  on the loop's periodic orbit: x(t0) = (I - Phi_T)^-1 psi for the linear loop
                 (x = (z, theta, omega), Phi_T, psi from one period of the reference); with
                 the voltage limit, x <- x(t0 + t_f) iterated from there until it repeats
start (option)   controller.periodic_start = false: theta_k(t0) = theta_ref(t0) + angle offset,
                 omega(t0) = theta_ref'(t0) + velocity offset, z(t0) = 0
integration      3-stage Gauss-Legendre collocation (order 6) per linear branch on substeps
                 <= 1 ms, branch switches located by bisection; integral e^2 carried alongside
";

use serde::{Deserialize, Serialize};

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::controller::{PiController, Saturation};
use super::motor::Motor;

/// Longest internal substep [s]. Collocation error scales as (λ δ)⁶ with λ ≈ 1/τ = 100 s⁻¹.
pub const MAX_SUBSTEP: f64 = 1e-3;

const SQRT15: f64 = 3.872_983_346_207_417;
/// Gauss–Legendre nodes, Runge–Kutta matrix and weights (s = 3, order 6).
const GL_C: [f64; 3] = [0.5 - SQRT15 / 10.0, 0.5, 0.5 + SQRT15 / 10.0];
const GL_A: [[f64; 3]; 3] = [
    [
        5.0 / 36.0,
        2.0 / 9.0 - SQRT15 / 15.0,
        5.0 / 36.0 - SQRT15 / 30.0,
    ],
    [
        5.0 / 36.0 + SQRT15 / 24.0,
        2.0 / 9.0,
        5.0 / 36.0 - SQRT15 / 24.0,
    ],
    [
        5.0 / 36.0 + SQRT15 / 30.0,
        2.0 / 9.0 + SQRT15 / 15.0,
        5.0 / 36.0,
    ],
];
const GL_B: [f64; 3] = [5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0];

/// State of the loop: integral of the error, knee angle, knee angular velocity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoopState {
    /// z = ∫ e dt [rad·s].
    pub integral: f64,
    /// θ_k [rad].
    pub angle: f64,
    /// θ̇_k [rad/s].
    pub velocity: f64,
}

impl LoopState {
    /// At rest at angle 0.
    pub fn default_zero() -> Self {
        LoopState {
            integral: 0.0,
            angle: 0.0,
            velocity: 0.0,
        }
    }

    fn to_vector(self) -> Vector3<f64> {
        Vector3::new(self.integral, self.angle, self.velocity)
    }
    fn from_vector(x: &Vector3<f64>) -> Self {
        LoopState {
            integral: x[0],
            angle: x[1],
            velocity: x[2],
        }
    }
}

/// ẋ = A x + b_r r(t) + b_c c on one branch of the loop (c is the constant input).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Branch {
    a: Matrix3<f64>,
    b_r: Vector3<f64>,
    b_c: Vector3<f64>,
}

impl Branch {
    fn linear(pi: &PiController, motor: &Motor) -> Self {
        let (k, tau) = (motor.gain, motor.time_constant);
        Branch {
            a: Matrix3::new(
                0.0,
                -1.0,
                0.0, //
                0.0,
                0.0,
                1.0, //
                k * pi.ki / tau,
                -k * pi.kp / tau,
                -1.0 / tau,
            ),
            b_r: Vector3::new(1.0, 0.0, k * pi.kp / tau),
            b_c: Vector3::new(0.0, 0.0, k / tau),
        }
    }

    fn saturated(motor: &Motor) -> Self {
        let (k, tau) = (motor.gain, motor.time_constant);
        Branch {
            a: Matrix3::new(
                0.0,
                0.0,
                0.0, //
                0.0,
                0.0,
                1.0, //
                0.0,
                0.0,
                -1.0 / tau,
            ),
            b_r: Vector3::zeros(),
            b_c: Vector3::new(0.0, 0.0, k / tau),
        }
    }
}

/// The Gauss–Legendre collocation of one branch over a substep δ, reduced to matrices:
/// x(t+δ) = Φ x + Σ_j γ_j r_j + γ_c c and stage states X_i = S_i x + Σ_j R_ij r_j + C_i c,
/// with r_j = r(t + c_j δ).
#[derive(Clone, Debug, PartialEq)]
pub struct Discretization {
    delta: f64,
    phi: Matrix3<f64>,
    gamma_r: [Vector3<f64>; 3],
    gamma_c: Vector3<f64>,
    stage_x: [Matrix3<f64>; 3],
    stage_r: [[Vector3<f64>; 3]; 3],
    stage_c: [Vector3<f64>; 3],
}

impl Discretization {
    fn new(branch: &Branch, delta: f64) -> Option<Self> {
        // M K = (1 ⊗ A) x + (I ⊗ b_r) r + (1 ⊗ b_c) c with M = I − δ (A_GL ⊗ A): one LU
        // factorization of M solved for those seven columns gives the stage slopes'
        // dependence on x (P_i = Σ_j N_ij A, 3 columns), on each r_j (R_ij = N_ij b_r, 3) and
        // on c (Σ_j N_ij b_c, 1), N = M⁻¹ — instead of forming N (nine solves) and 27 block
        // products. Pieces of a new length (communication points off the 1 ms grid) build
        // one of these each.
        let m = collocation_matrix(branch, delta);
        let mut rhs = SMatrix::<f64, 9, 7>::zeros();
        for i in 0..3 {
            for r in 0..3 {
                for c in 0..3 {
                    rhs[(3 * i + r, c)] = branch.a[(r, c)];
                }
                rhs[(3 * i + r, 3 + i)] = branch.b_r[r];
                rhs[(3 * i + r, 6)] = branch.b_c[r];
            }
        }
        let slopes = m.lu().solve(&rhs)?;
        let p: [Matrix3<f64>; 3] =
            std::array::from_fn(|i| slopes.fixed_view::<3, 3>(3 * i, 0).into_owned());
        let kr: [[Vector3<f64>; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| slopes.fixed_view::<3, 1>(3 * i, 3 + j).into_owned())
        });
        let kc: [Vector3<f64>; 3] =
            std::array::from_fn(|i| slopes.fixed_view::<3, 1>(3 * i, 6).into_owned());
        Some(Self::from_slopes(delta, &StageSlopes { p, kr, kc }))
    }

    /// Φ, γ and the stage matrices from the stage slopes.
    fn from_slopes(delta: f64, slopes: &StageSlopes) -> Self {
        let StageSlopes { p, kr, kc } = slopes;
        let mut phi = Matrix3::identity();
        let mut gamma_r = [Vector3::zeros(); 3];
        let mut gamma_c = Vector3::zeros();
        let mut stage_x = [Matrix3::identity(); 3];
        let mut stage_r = [[Vector3::zeros(); 3]; 3];
        let mut stage_c = [Vector3::zeros(); 3];
        for k in 0..3 {
            phi += p[k] * (delta * GL_B[k]);
            gamma_c += kc[k] * (delta * GL_B[k]);
            for j in 0..3 {
                gamma_r[j] += kr[k][j] * (delta * GL_B[k]);
            }
            for i in 0..3 {
                let w = delta * GL_A[i][k];
                stage_x[i] += p[k] * w;
                stage_c[i] += kc[k] * w;
                for j in 0..3 {
                    stage_r[i][j] += kr[k][j] * w;
                }
            }
        }
        Discretization {
            delta,
            phi,
            gamma_r,
            gamma_c,
            stage_x,
            stage_r,
            stage_c,
        }
    }

    /// One substep from x with stage references r and constant input c: returns the new
    /// state and ∫ (r − θ)² dt over the substep.
    fn advance(&self, x: &Vector3<f64>, r: &[f64; 3], c: f64) -> (Vector3<f64>, f64) {
        let mut next = self.phi * x + self.gamma_c * c;
        let mut e2 = 0.0;
        for j in 0..3 {
            next += self.gamma_r[j] * r[j];
        }
        for i in 0..3 {
            // θ at stage i: row 1 of S_i x + Σ_j R_ij r_j + C_i c.
            let mut theta = self.stage_x[i].row(1).dot(&x.transpose()) + self.stage_c[i][1] * c;
            for j in 0..3 {
                theta += self.stage_r[i][j][1] * r[j];
            }
            let e = r[i] - theta;
            e2 += GL_B[i] * e * e;
        }
        (next, e2 * self.delta)
    }
}

/// M = I − δ (A_GL ⊗ A), the matrix of the collocation equations for the stage slopes.
fn collocation_matrix(branch: &Branch, delta: f64) -> SMatrix<f64, 9, 9> {
    let mut m = SMatrix::<f64, 9, 9>::identity();
    for i in 0..3 {
        for j in 0..3 {
            let block = branch.a * (delta * GL_A[i][j]);
            for r in 0..3 {
                for c in 0..3 {
                    m[(3 * i + r, 3 * j + c)] -= block[(r, c)];
                }
            }
        }
    }
    m
}

/// The stage slopes of a substep as functions of its inputs:
/// K_i = P_i x + Σ_j R_ij r_j + k_i c (`p`, `kr`, `kc`).
struct StageSlopes {
    p: [Matrix3<f64>; 3],
    kr: [[Vector3<f64>; 3]; 3],
    kc: [Vector3<f64>; 3],
}

/// The knee reference the loop tracks over one communication step.
pub enum Reference<'a> {
    /// θ_ref(t), smooth (the gait series).
    Function(&'a dyn Fn(f64) -> f64),
    /// A value held constant over the step (an external input of the FMU).
    Held(f64),
}

impl Reference<'_> {
    fn at(&self, t: f64) -> f64 {
        match self {
            Reference::Function(f) => f(t),
            Reference::Held(v) => *v,
        }
    }
}

/// The closed loop with its integrator caches.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(from = "SavedKneeLoop", into = "SavedKneeLoop")]
pub struct KneeLoop {
    pub controller: PiController,
    pub motor: Motor,
    pub state: LoopState,
    /// ∫ e² dt since the start [rad²·s].
    pub squared_error_integral: f64,
    max_substep: f64,
    linear: Branch,
    saturated: Branch,
    cache: [DiscretizationCache; 2],
}

/// The last few discretizations of one branch, by exact substep length. Pieces cut at the
/// human model's 1 ms grid from communication points off that grid have lengths that differ
/// in their last bits (b − a of rounded times), so a single entry would solve the 9 × 9
/// collocation system again on almost every piece (3× the instructions per simulated second at
/// h = 10 ms); a handful holds them all, and every result stays bit-identical to a fresh
/// build. Entries are allocated as lengths appear (a loop stepped at one length holds one).
#[derive(Clone, Debug, Default)]
struct DiscretizationCache {
    entries: Vec<Discretization>,
    /// The entry the next new length replaces once the cache is full (round robin).
    next: usize,
    /// Discretizations built (tests: the cache's hit rate).
    #[cfg(test)]
    builds: usize,
}

const DISCRETIZATION_ENTRIES: usize = 6;

impl DiscretizationCache {
    fn get(&mut self, branch: &Branch, delta: f64) -> Option<&Discretization> {
        let i = match self.entries.iter().position(|d| d.delta == delta) {
            Some(i) => i,
            None => {
                let d = Discretization::new(branch, delta)?;
                #[cfg(test)]
                {
                    self.builds += 1;
                }
                if self.entries.len() < DISCRETIZATION_ENTRIES {
                    self.entries.push(d);
                    self.entries.len() - 1
                } else {
                    let i = self.next;
                    self.entries[i] = d;
                    self.next = (i + 1) % DISCRETIZATION_ENTRIES;
                    i
                }
            }
        };
        self.entries.get(i)
    }
}

/// What a saved loop carries (FMU state); the branch matrices and discretization caches
/// are derived from it again.
#[derive(Clone, Serialize, Deserialize)]
struct SavedKneeLoop {
    controller: PiController,
    motor: Motor,
    state: LoopState,
    squared_error_integral: f64,
    max_substep: f64,
}

impl From<KneeLoop> for SavedKneeLoop {
    fn from(l: KneeLoop) -> Self {
        let KneeLoop {
            controller,
            motor,
            state,
            squared_error_integral,
            max_substep,
            linear: _,
            saturated: _,
            cache: _,
        } = l;
        SavedKneeLoop {
            controller,
            motor,
            state,
            squared_error_integral,
            max_substep,
        }
    }
}

impl From<SavedKneeLoop> for KneeLoop {
    fn from(s: SavedKneeLoop) -> Self {
        let mut l = KneeLoop::with_max_substep(s.controller, s.motor, s.state, s.max_substep);
        l.squared_error_integral = s.squared_error_integral;
        l
    }
}

/// What one communication step did, for logging.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepStats {
    pub substeps: u32,
    pub branch_switches: u32,
}

impl KneeLoop {
    /// Copies into `other` (a loop with the same parameters) what a step changes: the
    /// state and ∫e². The branch matrices and discretization caches are derived from the
    /// parameters (and keyed by step size), so they need no copy.
    pub fn copy_step_state_into(&self, other: &mut Self) {
        other.state = self.state;
        other.squared_error_integral = self.squared_error_integral;
    }

    pub fn new(controller: PiController, motor: Motor, state: LoopState) -> Self {
        Self::with_max_substep(controller, motor, state, MAX_SUBSTEP)
    }

    /// As [`KneeLoop::new`] with another substep bound (for convergence tests).
    pub fn with_max_substep(
        controller: PiController,
        motor: Motor,
        state: LoopState,
        max_substep: f64,
    ) -> Self {
        KneeLoop {
            linear: Branch::linear(&controller, &motor),
            saturated: Branch::saturated(&motor),
            controller,
            motor,
            state,
            squared_error_integral: 0.0,
            max_substep,
            cache: Default::default(),
        }
    }

    /// The longest internal substep [s].
    pub fn max_substep(&self) -> f64 {
        self.max_substep
    }

    /// Controller command u (before the limit) for a reference value r and disturbance d.
    pub fn command(&self, reference: f64, disturbance: f64) -> f64 {
        self.controller.command(
            reference - self.state.angle,
            self.state.integral,
            disturbance,
        )
    }

    /// Motor voltage V applied at the current state.
    pub fn voltage(&self, reference: f64, disturbance: f64) -> f64 {
        self.controller
            .voltage(self.command(reference, disturbance))
    }

    /// Knee angular acceleration θ̈ at the current state.
    pub fn acceleration(&self, reference: f64, disturbance: f64) -> f64 {
        self.motor
            .acceleration(self.state.velocity, self.voltage(reference, disturbance))
    }

    fn branch_at(&self, x: &Vector3<f64>, reference: f64, disturbance: f64) -> Saturation {
        self.controller
            .saturation(self.controller.command(reference - x[1], x[0], disturbance))
    }

    fn discretization(&mut self, saturated: bool, delta: f64) -> Option<&Discretization> {
        if saturated {
            self.cache[1].get(&self.saturated, delta)
        } else {
            self.cache[0].get(&self.linear, delta)
        }
    }

    /// One substep of length δ from (t, x) on `branch`: new state and ∫e².
    fn substep(
        &mut self,
        branch: Saturation,
        t: f64,
        delta: f64,
        x: &Vector3<f64>,
        reference: &Reference,
        disturbance: f64,
    ) -> Result<(Vector3<f64>, f64), String> {
        let r = [
            reference.at(t + GL_C[0] * delta),
            reference.at(t + GL_C[1] * delta),
            reference.at(t + GL_C[2] * delta),
        ];
        let (saturated, c) = match (branch, self.controller.voltage_limit) {
            (Saturation::High, Some(limit)) => (true, limit),
            (Saturation::Low, Some(limit)) => (true, -limit),
            _ => (false, disturbance),
        };
        let d = self.discretization(saturated, delta).ok_or_else(|| {
            format!("knee loop: singular collocation system for substep {delta} s")
        })?;
        Ok(d.advance(x, &r, c))
    }

    /// The substeps a step of h takes: their number n and common length h/n (≤ the
    /// longest substep).
    fn substeps_of(&self, h: f64) -> Result<(f64, f64), String> {
        let n = (h / self.max_substep * (1.0 - 1e-12)).ceil().max(1.0);
        if n > 1e9 {
            return Err(format!("knee loop: step size {h} s is too large"));
        }
        Ok((n, h / n))
    }

    /// Advances the loop from time t by h (> 0). `disturbance` is held over the step.
    pub fn step(
        &mut self,
        t: f64,
        h: f64,
        reference: &Reference,
        disturbance: f64,
    ) -> Result<StepStats, String> {
        self.step_with_switch_limit(t, h, reference, disturbance, u64::MAX)
    }

    /// [`KneeLoop::step`], failing once more than `max_switches` branch switches of the
    /// voltage limit were located (chattering: a search over such periods would take
    /// seconds each).
    pub fn step_with_switch_limit(
        &mut self,
        t: f64,
        h: f64,
        reference: &Reference,
        disturbance: f64,
        max_switches: u64,
    ) -> Result<StepStats, String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "knee loop: step size must be finite and > 0, got {h}"
            ));
        }
        let (n, delta) = self.substeps_of(h)?;
        let mut stats = StepStats::default();
        let mut x = self.state.to_vector();
        let mut e2 = self.squared_error_integral;
        for k in 0..n as u64 {
            let t0 = t + k as f64 * delta;
            let mut done = 0.0; // fraction of this substep already integrated
                                // A few switches per substep at most; more means chattering on the limit.
            for _ in 0..8 {
                let rest = delta * (1.0 - done);
                let ts = t0 + delta * done;
                // Without a voltage limit the loop is always linear: no reference sample
                // needed to tell the branch.
                let branch = if self.controller.voltage_limit.is_some() {
                    self.branch_at(&x, reference.at(ts), disturbance)
                } else {
                    Saturation::Linear
                };
                let (x_end, e2_end) = self.substep(branch, ts, rest, &x, reference, disturbance)?;
                stats.substeps += 1;
                if self.controller.voltage_limit.is_none()
                    || self.branch_at(&x_end, reference.at(ts + rest), disturbance) == branch
                {
                    x = x_end;
                    e2 += e2_end;
                    done = 1.0;
                    break;
                }
                // Bisect for the branch switch: lo stays on the branch, hi has left it.
                let (mut lo, mut hi) = (0.0, 1.0);
                let mut hi_result = (x_end, e2_end);
                for _ in 0..40 {
                    let mid = 0.5 * (lo + hi);
                    let r = self.substep(branch, ts, rest * mid, &x, reference, disturbance)?;
                    if self.branch_at(&r.0, reference.at(ts + rest * mid), disturbance) == branch {
                        lo = mid;
                    } else {
                        hi = mid;
                        hi_result = r;
                    }
                }
                x = hi_result.0;
                e2 += hi_result.1;
                done += (1.0 - done) * hi;
                stats.branch_switches += 1;
                if u64::from(stats.branch_switches) > max_switches {
                    return Err(format!(
                        "knee loop: more than {max_switches} switches of the voltage limit in one step (chattering)"
                    ));
                }
                if done >= 1.0 {
                    break;
                }
            }
            if done < 1.0 {
                // Chattering on the limit: finish the substep on the branch at hand.
                let ts = t0 + delta * done;
                let rest = delta * (1.0 - done);
                let branch = self.branch_at(&x, reference.at(ts), disturbance);
                let (x_end, e2_end) = self.substep(branch, ts, rest, &x, reference, disturbance)?;
                x = x_end;
                e2 += e2_end;
            }
        }
        if !(x.iter().all(|v| v.is_finite()) && e2.is_finite()) {
            return Err("knee loop: non-finite state (unstable gains for this step?)".into());
        }
        self.state = LoopState::from_vector(&x);
        self.squared_error_integral = e2;
        Ok(stats)
    }
}

impl KneeLoop {
    /// The state on the periodic orbit: the x(t0) for which one period of the reference
    /// (and a constant disturbance) brings the loop back to x(t0), i.e. a loop that has been
    /// walking for a while. The loop is linear without a voltage limit, so x(t0 + T) =
    /// Φ x(t0) + ψ and x(t0) = (I − Φ)⁻¹ ψ, with ψ from one forced period and Φ from
    /// the substep's transition matrix.
    /// Without integral action (k_i = 0) z does not feed back and is set to 0.
    pub fn periodic_state(
        &self,
        t0: f64,
        period: f64,
        reference: &Reference,
        disturbance: f64,
    ) -> Result<LoopState, String> {
        if self.controller.voltage_limit.is_some() {
            return self.periodic_state_limited(t0, period, reference, disturbance);
        }
        // ψ: one forced period from x = 0.
        let mut forced = KneeLoop::with_max_substep(
            self.controller,
            self.motor,
            LoopState::default_zero(),
            self.max_substep,
        );
        forced.step(t0, period, reference, disturbance)?;
        let psi = forced.state.to_vector();
        // Unforced (r = 0, no disturbance) every substep is x ← φ x, and the n substeps of
        // the period all have the length period/n: Φ = φⁿ, accumulated here substep by
        // substep as the three unit-start runs would (one pass of 3×3 products instead of
        // three periods of the integrator).
        let (n, delta) = self.substeps_of(period)?;
        let step = Discretization::new(&self.linear, delta).ok_or_else(|| {
            format!("knee loop: singular collocation system for substep {delta} s")
        })?;
        let mut phi = Matrix3::identity();
        for _ in 0..n as u64 {
            phi = step.phi * phi;
        }
        let m = Matrix3::identity() - phi;
        let x = if self.controller.ki > 0.0 {
            m.lu().solve(&psi)
        } else {
            // Rows/columns (θ, ω) only; z is a pure integral of e.
            let sub = m.fixed_view::<2, 2>(1, 1).into_owned();
            let rhs = nalgebra::Vector2::new(psi[1], psi[2]);
            sub.lu().solve(&rhs).map(|y| Vector3::new(0.0, y[0], y[1]))
        };
        let x = x
            .filter(|x| x.iter().all(|v| v.is_finite()))
            .ok_or("the loop has no periodic steady state for these gains (k_p = 0?)")?;
        Ok(LoopState::from_vector(&x))
    }

    /// With the voltage limit the loop is piecewise linear: start from the linear loop's
    /// orbit (exact when the limit is never reached on it) and solve P(x) = x for the
    /// period map P by Newton's method, with P's Jacobian from finite differences (three
    /// more periods per iteration; P is piecewise affine, so once the saturation pattern
    /// of the orbit is found the step is exact). A Newton step that does not shrink the
    /// residual is replaced by the fixed-point step x ← P(x), which the stable loop
    /// contracts (at worst by e^(−0.36 T) per period at k_p = 0.1). Converged when one
    /// period changes the state by less than 1e-12 (relative). Without integral action z
    /// does not feed back and is reset each period. (Iterating x ← P(x) alone took up to
    /// a few hundred periods near the stability limit.)
    fn periodic_state_limited(
        &self,
        t0: f64,
        period: f64,
        reference: &Reference,
        disturbance: f64,
    ) -> Result<LoopState, String> {
        const MAX_ITERATIONS: usize = 60;
        const MAX_SWITCHES: u64 = 1000;
        // An unstable linear loop (k_p ≤ τ k_i, Routh) saturates into an oscillation of its
        // own, not an orbit of period T: searching for one only costs slow saturated periods.
        // Routh–Hurwitz on τs³ + s² + K k_p s + K k_i in closed form (no eigenvalue
        // iteration, which need not terminate on non-finite parameters; NaN counts as
        // unstable). Without integral action z is a pure integral that does not feed back:
        // only τs² + s + K k_p counts.
        let (k, tau) = (self.motor.gain, self.motor.time_constant);
        let (kp, ki) = (self.controller.kp, self.controller.ki);
        let stable = if ki != 0.0 {
            tau > 0.0 && k * kp > 0.0 && k * ki > 0.0 && k * kp > tau * k * ki
        } else {
            tau > 0.0 && k * kp > 0.0
        };
        let unstable = !stable;
        if unstable {
            return Err(
                "no periodic orbit found with the voltage limit: the loop is unstable for these gains"
                    .to_string(),
            );
        }
        let linear = PiController {
            voltage_limit: None,
            ..self.controller
        };
        let integral = self.controller.ki != 0.0;
        let period_map = |x: &Vector3<f64>| -> Result<Vector3<f64>, String> {
            let mut l = KneeLoop::with_max_substep(
                self.controller,
                self.motor,
                LoopState::from_vector(x),
                self.max_substep,
            );
            // A periodic orbit reaches the limit a few times per period; a loop that
            // chatters on it has none of period T worth the search (gains far too high).
            l.step_with_switch_limit(t0, period, reference, disturbance, MAX_SWITCHES)
                .map_err(|e| format!("no periodic orbit found with the voltage limit: {e}"))?;
            let mut next = l.state.to_vector();
            if !integral {
                next[0] = 0.0;
            }
            Ok(next)
        };
        let mut x = KneeLoop::with_max_substep(linear, self.motor, self.state, self.max_substep)
            .periodic_state(t0, period, reference, disturbance)?
            .to_vector();
        if !integral {
            x[0] = 0.0;
        }
        let mut p = period_map(&x)?;
        for _ in 0..MAX_ITERATIONS {
            let residual = p - x;
            let change = residual.amax();
            if !change.is_finite() {
                break;
            }
            if change <= 1e-12 * (1.0 + p.amax()) {
                return Ok(LoopState::from_vector(&p));
            }
            // Newton on P(x) − x = 0 over the coordinates that feed back.
            let mut jacobian = Matrix3::zeros();
            for i in 0..3 {
                if i == 0 && !integral {
                    continue;
                }
                let delta = 1e-7 * (1.0 + x[i].abs());
                let mut xi = x;
                xi[i] += delta;
                jacobian.set_column(i, &((period_map(&xi)? - p) / delta));
            }
            let m = jacobian - Matrix3::identity();
            let step = if integral {
                m.lu().solve(&(-residual))
            } else {
                let sub = m.fixed_view::<2, 2>(1, 1).into_owned();
                let rhs = nalgebra::Vector2::new(-residual[1], -residual[2]);
                sub.lu().solve(&rhs).map(|y| Vector3::new(0.0, y[0], y[1]))
            };
            let newton = step
                .map(|d| x + d)
                .filter(|n| n.iter().all(|v| v.is_finite()));
            let accepted = match newton {
                Some(n) => {
                    let pn = period_map(&n)?;
                    ((pn - n).amax() < change).then_some((n, pn))
                }
                None => None,
            };
            (x, p) = match accepted {
                Some(pair) => pair,
                None => {
                    let next = period_map(&p)?;
                    (p, next)
                }
            };
        }
        Err(format!(
            "no periodic orbit found with the voltage limit within {MAX_ITERATIONS} iterations"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(
        pi: PiController,
        h: f64,
        t_end: f64,
        max_substep: f64,
        r: &dyn Fn(f64) -> f64,
    ) -> KneeLoop {
        let state = LoopState {
            integral: 0.0,
            angle: r(0.0),
            velocity: 0.0,
        };
        let mut l = KneeLoop::with_max_substep(pi, Motor::default(), state, max_substep);
        let n = (t_end / h).round() as usize;
        for k in 0..n {
            l.step(k as f64 * h, h, &Reference::Function(r), 0.0)
                .unwrap();
        }
        l
    }

    /// Unit step of the reference from rest: θ(t) = 1 − Σ residues e^{p t}, from the
    /// closed-loop transfer function T(s) = K(k_p s + k_i) / (τ s³ + s² + K k_p s + K k_i).
    #[test]
    fn step_response_matches_closed_loop_transfer_function() {
        let pi = PiController::default();
        let m = Motor::default();
        let (k, tau) = (m.gain, m.time_constant);
        // Poles of the characteristic polynomial, from the companion matrix.
        let a = Branch::linear(&pi, &m).a;
        let eig = a.complex_eigenvalues();
        let num = |s: nalgebra::Complex<f64>| (s * pi.kp + pi.ki) * k;
        let dden = |s: nalgebra::Complex<f64>| s * s * (3.0 * tau) + s * 2.0 + k * pi.kp;
        let analytic = |t: f64| {
            // θ(t) = 1 + Σ_p N(p)/(p D'(p)) e^{p t} for a unit step.
            let mut y = nalgebra::Complex::new(1.0, 0.0);
            for p in eig.iter() {
                y += num(*p) / (*p * dden(*p)) * (*p * t).exp();
            }
            y.re
        };
        let step = |_t: f64| 1.0;
        let mut l = KneeLoop::new(
            pi,
            m,
            LoopState {
                integral: 0.0,
                angle: 0.0,
                velocity: 0.0,
            },
        );
        let h = 1e-3;
        let mut worst: f64 = 0.0;
        for n in 0..2000 {
            l.step(n as f64 * h, h, &Reference::Function(&step), 0.0)
                .unwrap();
            let t = (n + 1) as f64 * h;
            worst = worst.max((l.state.angle - analytic(t)).abs());
        }
        assert!(
            worst < 1e-9,
            "max deviation from analytic step response {worst}"
        );
        // Type-2 loop (integrator in plant and controller): zero steady-state step error.
        assert!((l.state.angle - 1.0).abs() < 1e-2);
    }

    #[test]
    fn results_do_not_depend_on_communication_step() {
        let r = |t: f64| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * t / 0.987).cos());
        let fine = run(PiController::default(), 1e-3, 0.98, MAX_SUBSTEP, &r);
        let coarse = run(PiController::default(), 2e-2, 0.98, MAX_SUBSTEP, &r);
        let odd = run(PiController::default(), 0.98 / 73.0, 0.98, MAX_SUBSTEP, &r);
        let reference = run(PiController::default(), 1e-3, 0.98, 1e-4, &r);
        for l in [&fine, &coarse, &odd] {
            assert!((l.state.angle - reference.state.angle).abs() < 1e-10);
            assert!((l.squared_error_integral - reference.squared_error_integral).abs() < 1e-12);
        }
    }

    /// The stage-slope matrices by the explicit inverse N = M⁻¹ and block products (the
    /// formulation before the seven-column solve).
    fn slopes_by_inverse(branch: &Branch, delta: f64) -> StageSlopes {
        let n = collocation_matrix(branch, delta).try_inverse().unwrap();
        let mut p = [Matrix3::zeros(); 3];
        let mut kr = [[Vector3::zeros(); 3]; 3];
        let mut kc = [Vector3::zeros(); 3];
        for i in 0..3 {
            for j in 0..3 {
                let nij = n.fixed_view::<3, 3>(3 * i, 3 * j).into_owned();
                p[i] += nij * branch.a;
                kr[i][j] = nij * branch.b_r;
                kc[i] += nij * branch.b_c;
            }
        }
        StageSlopes { p, kr, kc }
    }

    /// The seven-column solve gives the inverse's discretization to round-off, for both
    /// branches, stiff and soft gains and substeps from 1 µs to the longest.
    #[test]
    fn discretization_equals_the_inverse_formulation() {
        let motor = Motor::default();
        for (kp, ki) in [(0.1, 0.0), (40.0, 45.0), (100.0, 100.0), (1000.0, 1000.0)] {
            let pi = PiController {
                kp,
                ki,
                ..PiController::default()
            };
            for branch in [Branch::linear(&pi, &motor), Branch::saturated(&motor)] {
                for delta in [1e-6, 3.7e-4, MAX_SUBSTEP] {
                    let d = Discretization::new(&branch, delta).unwrap();
                    let e = Discretization::from_slopes(delta, &slopes_by_inverse(&branch, delta));
                    let fields = |d: &Discretization| -> Vec<f64> {
                        let mut v: Vec<f64> = d.phi.iter().copied().collect();
                        for i in 0..3 {
                            v.extend(d.gamma_r[i].iter());
                            v.extend(d.stage_x[i].iter());
                            v.extend(d.stage_c[i].iter());
                            for j in 0..3 {
                                v.extend(d.stage_r[i][j].iter());
                            }
                        }
                        v.extend(d.gamma_c.iter());
                        v
                    };
                    for (a, b) in fields(&d).into_iter().zip(fields(&e)) {
                        assert!(
                            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                            "k_p {kp}, k_i {ki}, δ {delta}: {a} vs {b}"
                        );
                    }
                }
            }
        }
    }

    /// Pieces cut at a 1 ms grid from 10 ms communication points, as KafoModel cuts them:
    /// the cached discretizations give the state a loop rebuilding them for every piece
    /// gives, bit for bit, and each length is built at most about twice (not per piece).
    #[test]
    fn cached_discretizations_equal_fresh_ones_on_grid_pieces() {
        let r = |t: f64| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * t / 0.987).cos());
        let start = LoopState {
            integral: 0.0,
            angle: 0.0,
            velocity: 0.0,
        };
        let mut cached = KneeLoop::new(PiController::default(), Motor::default(), start);
        let mut fresh = cached.clone();
        let mut lengths = Vec::new();
        for k in 0..300 {
            let (t, t_end) = (k as f64 * 1e-2, (k + 1) as f64 * 1e-2);
            let mut a = t;
            for j in 1..=10 {
                let b = if j == 10 { t_end } else { t + j as f64 * 1e-3 };
                cached
                    .step(a, b - a, &Reference::Function(&r), 0.0)
                    .unwrap();
                fresh.cache = Default::default();
                fresh.step(a, b - a, &Reference::Function(&r), 0.0).unwrap();
                if !lengths.contains(&(b - a)) {
                    lengths.push(b - a);
                }
                a = b;
            }
        }
        assert_eq!(cached.state.to_vector(), fresh.state.to_vector());
        assert_eq!(
            cached.squared_error_integral.to_bits(),
            fresh.squared_error_integral.to_bits()
        );
        // The premise: piece lengths differ in their last bits (11 lengths here); each is
        // built about once instead of on most of the 3000 pieces.
        assert!(lengths.len() > 1);
        let builds = cached.cache[0].builds;
        assert!(
            builds <= 2 * lengths.len(),
            "{builds} builds for {} lengths",
            lengths.len()
        );
    }

    #[test]
    fn periodic_state_repeats_after_one_period() {
        let period = 0.987;
        let r = |t: f64| 0.6 + 0.4 * (2.0 * std::f64::consts::PI * t / period).sin();
        for (kp, ki) in [(15.0, 20.0), (1.0, 6.0), (5.0, 0.0)] {
            let pi = PiController {
                kp,
                ki,
                voltage_limit: None,
            };
            let l = KneeLoop::new(pi, Motor::default(), LoopState::default_zero());
            let x0 = l
                .periodic_state(0.0, period, &Reference::Function(&r), 0.0)
                .unwrap();
            let mut l = KneeLoop::new(pi, Motor::default(), x0);
            l.step(0.0, period, &Reference::Function(&r), 0.0).unwrap();
            assert!(
                (l.state.angle - x0.angle).abs() < 1e-9,
                "kp {kp}: {} vs {}",
                l.state.angle,
                x0.angle
            );
            assert!((l.state.velocity - x0.velocity).abs() < 1e-7);
        }
    }

    /// Φ = φⁿ accumulated in one pass equals, bit for bit, Φ from three unforced periods
    /// of the integrator started at the unit vectors (how it was computed before).
    #[test]
    fn transition_matrix_equals_the_three_unforced_periods() {
        let period = 0.987;
        for (kp, ki) in [
            (15.0, 20.0),
            (1.0, 6.0),
            (5.0, 0.0),
            (100.0, 0.0),
            (0.1, 100.0),
        ] {
            let pi = PiController {
                kp,
                ki,
                voltage_limit: None,
            };
            let l = KneeLoop::new(pi, Motor::default(), LoopState::default_zero());
            let (n, delta) = l.substeps_of(period).unwrap();
            let step = Discretization::new(&l.linear, delta).unwrap();
            let mut phi = Matrix3::identity();
            for _ in 0..n as u64 {
                phi = step.phi * phi;
            }
            for i in 0..3 {
                let mut e = Vector3::zeros();
                e[i] = 1.0;
                let mut run = KneeLoop::new(pi, Motor::default(), LoopState::from_vector(&e));
                run.step(0.0, period, &Reference::Held(0.0), 0.0).unwrap();
                let column = run.state.to_vector();
                for r in 0..3 {
                    assert_eq!(
                        phi[(r, i)].to_bits(),
                        column[r].to_bits(),
                        "kp {kp} ki {ki}"
                    );
                }
            }
        }
    }

    #[test]
    fn an_unstable_loop_has_no_limited_orbit() {
        // k_p ≤ τ k_i (Routh): the linear loop is unstable, the limited one oscillates on
        // its own; refused at once instead of after a search of saturated periods.
        let r = |t: f64| 0.6 + 0.4 * (2.0 * std::f64::consts::PI * t / 0.987).sin();
        let tau = Motor::default().time_constant;
        for (kp, ki, refused) in [
            (0.32, 45.8, true),
            (0.9 * tau * 45.8, 45.8, true),
            (1.1 * tau * 45.8, 45.8, false),
        ] {
            let pi = PiController {
                kp,
                ki,
                voltage_limit: Some(24.0),
            };
            let l = KneeLoop::new(pi, Motor::default(), LoopState::default_zero());
            let x = l.periodic_state(0.0, 0.987, &Reference::Function(&r), 0.0);
            assert_eq!(x.is_err(), refused, "k_p {kp}: {x:?}");
        }
        // A gain so high that the loop chatters on the limit: refused after a bounded
        // number of switches (fuzzer: k_p = 3.7e19 took minutes per period search).
        let pi = PiController {
            kp: 3.7e19,
            ki: 0.0,
            voltage_limit: Some(24.0),
        };
        let l = KneeLoop::new(pi, Motor::default(), LoopState::default_zero());
        let x = l.periodic_state(0.0, 0.987, &Reference::Function(&r), 0.0);
        assert!(x.is_err_and(|e| e.contains("chattering")));
        // Degenerate motors (τ = 0, NaN gain) are refused too, at once (an eigenvalue
        // iteration on such a matrix did not terminate: found by the fuzzer).
        for motor in [
            Motor {
                time_constant: 0.0,
                ..Motor::default()
            },
            Motor {
                gain: f64::NAN,
                ..Motor::default()
            },
        ] {
            let pi = PiController {
                kp: 40.0,
                ki: 45.0,
                voltage_limit: Some(24.0),
            };
            let l = KneeLoop::new(pi, motor, LoopState::default_zero());
            assert!(l
                .periodic_state(0.0, 0.987, &Reference::Function(&r), 0.0)
                .is_err());
        }
    }

    #[test]
    fn periodic_state_with_the_voltage_limit_repeats_and_saturates() {
        let period = 0.987;
        let r = |t: f64| 0.6 + 0.4 * (2.0 * std::f64::consts::PI * t / period).sin();
        for (kp, ki, limit) in [(40.0, 45.0, 0.5), (15.0, 20.0, 1e3), (5.0, 0.0, 0.5)] {
            let pi = PiController {
                kp,
                ki,
                voltage_limit: Some(limit),
            };
            let l = KneeLoop::new(pi, Motor::default(), LoopState::default_zero());
            let x0 = l
                .periodic_state(0.0, period, &Reference::Function(&r), 0.0)
                .unwrap();
            let mut l = KneeLoop::new(pi, Motor::default(), x0);
            let mut peak: f64 = 0.0;
            for k in 0..987 {
                let t = k as f64 * 1e-3;
                l.step(t, 1e-3, &Reference::Function(&r), 0.0).unwrap();
                peak = peak.max(l.voltage(r(t + 1e-3), 0.0).abs());
            }
            assert!((l.state.angle - x0.angle).abs() < 1e-9, "kp {kp}");
            assert!((l.state.velocity - x0.velocity).abs() < 1e-8, "kp {kp}");
            if limit < 10.0 {
                // The 0.5 V limit is reached on this orbit (the linear one needs 0.72 V).
                assert!(peak >= limit - 1e-9, "kp {kp}: peak {peak}");
            } else {
                // Never reached: the same orbit as the linear loop.
                let lin = KneeLoop::new(
                    PiController {
                        voltage_limit: None,
                        ..pi
                    },
                    Motor::default(),
                    LoopState::default_zero(),
                )
                .periodic_state(0.0, period, &Reference::Function(&r), 0.0)
                .unwrap();
                assert!((lin.angle - x0.angle).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn voltage_limit_holds_and_switches_are_located() {
        let pi = PiController {
            kp: 40.0,
            ki: 45.0,
            voltage_limit: Some(1.0),
        };
        let r = |t: f64| if t > 0.0 { 1.0 } else { 0.0 };
        let fine = run(pi, 1e-3, 1.0, MAX_SUBSTEP, &r);
        let coarse = run(pi, 2e-2, 1.0, MAX_SUBSTEP, &r);
        assert!((fine.state.angle - coarse.state.angle).abs() < 1e-8);
        // Saturated: |ω| ≤ K·V_max after the lag settles.
        let mut l = KneeLoop::new(
            pi,
            Motor::default(),
            LoopState {
                integral: 0.0,
                angle: 0.0,
                velocity: 0.0,
            },
        );
        for n in 0..1000 {
            l.step(n as f64 * 1e-3, 1e-3, &Reference::Held(1.0), 0.0)
                .unwrap();
            assert!(l.voltage(1.0, 0.0).abs() <= 1.0 + 1e-12);
            assert!(l.state.velocity.abs() <= 3.58 + 1e-9);
        }
        assert!(
            (l.state.angle - 1.0).abs() < 1e-2,
            "anti-windup: no large overshoot, settles"
        );
    }
}
