//! Per-frame load-sharing problem data, weights, solutions and the scaled
//! internal form shared by the solvers and the KKT checker.
//!
//! # Formulation (SPEC §6, with the choices this module makes)
//!
//! Decision variables: activations `a ∈ [0,1]^8` (relative to the maximum
//! force history `f*`), relative orthosis torques `o ∈ [−1,1]^3` (relative to
//! `T*_o`) and reserve torques `r ∈ R^3` (N·m, free):
//!
//! ```text
//! min  ω_mt Σ_j (a_j f*_j v_j)² + ω_o Σ_k (o_k T*_k θ̇_k)²                (physiological cost)
//!    + ω_max [ Σ_j (a_j f*_j v_ε)² + Σ_k (o_k T*_k θ̇_ε)² + η² (Σ_j a_j² + Σ_k o_k²) ]   (regularization)
//!    + ω_max P² [ w1 Σ_k |r_k|/T_s + w2 Σ_k (r_k/T_s)² ]                   (reserve penalty)
//! s.t. Σ_j d_kj f*_j a_j + T*_k o_k + r_k = T_k                             (k = hip, knee, ankle)
//! ```
//!
//! * **Regularization** (dimension W², like the cost): the power cost is
//!   evaluated with a velocity floor (`v_ε` for fibres, `θ̇_ε` for joints), so a
//!   muscle or orthosis axis at zero velocity is cheap but not free, and a
//!   power floor `η` per unit of activation makes variables that do not enter
//!   the constraints (`f* = 0`, `T* = 0`) exactly zero. The Hessian is then
//!   diagonal positive definite, the solution unique and Lipschitz in the data.
//! * **Reserve penalty**: an *exact* penalty `w1 |r|` plus a quadratic `w2 r²`.
//!   Its convex conjugate is `(|λ| − w1)₊² / (4 w2)`, so reserves are exactly
//!   zero whenever the marginal cost `|λ_k|` of meeting the demand at joint `k`
//!   is below `w1` — i.e. for every feasible frame whose multipliers are below
//!   `w1` the answer is exactly the equality-constrained optimum, with no leak
//!   of the penalty into `a` or `o` (which a pure quadratic penalty would cause:
//!   with `f* = 0` it gives `r = T·h/(h + w T*²) ≠ 0` even for `|T| < T*`). Beyond
//!   the box the reserve takes exactly what the muscles and orthosis cannot: with
//!   `f* = 0`, `r = T − clamp(T, ±T*)` exactly. The quadratic part spreads an
//!   infeasible excess over the joints instead of concentrating it.
//! * **Scaling**: costs are divided by `ω_max P²` (`P` = 1000 W, `ω_max` =
//!   max(ω_mt, ω_o)), torques by `T_s` = 100 N·m, so all numbers the solvers see
//!   are O(1). `w1`, `w2` are given in these scaled units.
//! * **Multipliers** `λ_k` are in scaled units (cost/(ω_max P²) per `T_s`).

use serde::{Deserialize, Serialize};

/// Number of muscle groups (SPEC §2 order).
pub const N_MUSCLES: usize = 8;
/// Number of joints (hip, knee, ankle).
pub const N_JOINTS: usize = 3;
/// Number of bounded decision variables (8 activations + 3 orthosis).
pub const N_VARS: usize = N_MUSCLES + N_JOINTS;

/// Power scale used to normalize the cost, W.
pub const POWER_SCALE: f64 = 1000.0;
/// Torque scale used to normalize the equality rows, N·m.
pub const TORQUE_SCALE: f64 = 100.0;

/// Moment arms `d_kj` in m (SPEC §5; rows hip, knee (flexion +), ankle;
/// columns in the SPEC §2 muscle order).
pub const MOMENT_ARMS: [[f64; N_MUSCLES]; N_JOINTS] = [
    [0.050, 0.034, -0.062, -0.072, 0.0, 0.0, 0.0, 0.0],
    [0.0, -0.050, 0.0, 0.034, -0.042, 0.020, 0.0, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, -0.053, 0.037, -0.053],
];

/// One frame of the load-sharing problem (SI units, SPEC §2 signs and order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SharingProblem {
    /// Maximum muscle forces `f*_j ≥ 0`, N.
    pub max_force: [f64; N_MUSCLES],
    /// Fibre velocities `v_j`, m/s.
    pub fibre_velocity: [f64; N_MUSCLES],
    /// Joint velocities `θ̇_k`, rad/s.
    pub joint_velocity: [f64; N_JOINTS],
    /// Net active torque demand `T_k`, N·m.
    pub torque: [f64; N_JOINTS],
    /// Orthosis maximal torques `T*_o,k ≥ 0`, N·m (0 = no actuator).
    pub orthosis_max_torque: [f64; N_JOINTS],
}

/// Weights of the load-sharing cost (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SharingWeights {
    /// ω_mt, weight of the muscle power term.
    pub muscle: f64,
    /// ω_o, weight of the orthosis power term.
    pub orthosis: f64,
    /// v_ε, fibre-velocity floor of the regularization, m/s.
    pub fibre_velocity_floor: f64,
    /// θ̇_ε, joint-velocity floor of the regularization, rad/s.
    pub joint_velocity_floor: f64,
    /// η, power floor per unit activation / relative orthosis torque, W (> 0).
    pub power_floor: f64,
    /// w1, exact (L1) reserve penalty in scaled units (> 0).
    pub reserve_linear: f64,
    /// w2, quadratic reserve penalty in scaled units (> 0).
    pub reserve_quadratic: f64,
}

impl Default for SharingWeights {
    fn default() -> Self {
        Self {
            muscle: 1.0,
            orthosis: 1.0,
            fibre_velocity_floor: 0.005,
            joint_velocity_floor: 0.1,
            power_floor: 1.0e-2,
            reserve_linear: 1.0e4,
            reserve_quadratic: 1.0e4,
        }
    }
}

/// Which solver produced a solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SolverKind {
    /// The structured dual semismooth-Newton solver.
    Structured,
    /// The clarabel interior-point reference.
    Clarabel,
}

/// Outcome of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SharingStatus {
    /// The demand is met by muscles and orthosis (reserves exactly zero).
    Solved,
    /// Part of the demand is carried by the reserve torques (a warning).
    ReserveActive,
}

/// Solution of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SharingSolution {
    /// Activations `a_j ∈ [0,1]`.
    pub activation: [f64; N_MUSCLES],
    /// Relative orthosis torques `o_k ∈ [−1,1]`.
    pub orthosis: [f64; N_JOINTS],
    /// Orthosis torques `o_k T*_k`, N·m.
    pub orthosis_torque: [f64; N_JOINTS],
    /// Reserve torques `r_k`, N·m.
    pub reserve: [f64; N_JOINTS],
    /// Euclidean norm of the reserve torques, N·m.
    pub residual: f64,
    /// Equality multipliers `λ_k` (scaled units, see module docs).
    pub multipliers: [f64; N_JOINTS],
    /// Solver iterations (Newton steps or interior-point iterations).
    pub iterations: u32,
    /// Which solver produced the answer.
    pub solver: SolverKind,
    /// Whether reserves were needed.
    pub status: SharingStatus,
}

impl SharingSolution {
    /// Muscle forces `F_j = a_j f*_j`, N.
    pub fn muscle_force(&self, problem: &SharingProblem) -> [f64; N_MUSCLES] {
        let mut f = [0.0; N_MUSCLES];
        for (j, fj) in f.iter_mut().enumerate() {
            *fj = self.activation[j] * problem.max_force[j];
        }
        f
    }
}

/// Errors of the load-sharing solvers.
#[derive(Debug, Clone, PartialEq)]
pub enum SharingError {
    /// Non-finite or out-of-range input or weight.
    InvalidInput(&'static str),
    /// The structured solver could not certify its answer (caller falls back).
    CannotCertify {
        /// Largest KKT violation found (scaled units).
        max_violation: f64,
        /// Newton iterations spent.
        iterations: u32,
    },
    /// Clarabel failed (setup, data update, or a non-solved status).
    Clarabel(String),
}

impl std::fmt::Display for SharingError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::InvalidInput(what) => write!(f, "invalid load-sharing input: {what}"),
            Self::CannotCertify {
                max_violation,
                iterations,
            } => write!(
                f,
                "structured solver cannot certify (max KKT violation {max_violation:e} after {iterations} iterations)"
            ),
            Self::Clarabel(msg) => write!(f, "clarabel: {msg}"),
        }
    }
}

impl std::error::Error for SharingError {}

fn all_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

impl SharingWeights {
    /// Checks that all weights are finite and in range.
    pub fn validate(&self) -> Result<(), SharingError> {
        let w = [
            self.muscle,
            self.orthosis,
            self.fibre_velocity_floor,
            self.joint_velocity_floor,
            self.power_floor,
            self.reserve_linear,
            self.reserve_quadratic,
        ];
        if !all_finite(&w) || w.iter().any(|&v| v < 0.0) {
            return Err(SharingError::InvalidInput(
                "weights must be finite and non-negative",
            ));
        }
        if self.muscle.max(self.orthosis) <= 0.0 {
            return Err(SharingError::InvalidInput(
                "at least one of the muscle and orthosis weights must be positive",
            ));
        }
        if self.power_floor <= 0.0 || self.reserve_linear <= 0.0 || self.reserve_quadratic <= 0.0 {
            return Err(SharingError::InvalidInput(
                "power floor and reserve penalties must be positive",
            ));
        }
        Ok(())
    }
}

impl SharingProblem {
    /// Checks that the frame data are finite and in range.
    pub fn validate(&self) -> Result<(), SharingError> {
        if !all_finite(&self.max_force)
            || !all_finite(&self.fibre_velocity)
            || !all_finite(&self.joint_velocity)
            || !all_finite(&self.torque)
            || !all_finite(&self.orthosis_max_torque)
        {
            return Err(SharingError::InvalidInput("frame data must be finite"));
        }
        if self.max_force.iter().any(|&f| f < 0.0) {
            return Err(SharingError::InvalidInput("maximum forces must be >= 0"));
        }
        if self.orthosis_max_torque.iter().any(|&t| t < 0.0) {
            return Err(SharingError::InvalidInput(
                "orthosis maximal torques must be >= 0",
            ));
        }
        Ok(())
    }
}

/// The scaled problem `min Σ ½ h_i x_i² + Σ φ(r_k)  s.t.  C x + r = b, lo ≤ x ≤ hi`
/// with `φ(r) = w1 |r| + w2 r²` (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaledProblem {
    /// Diagonal Hessian `h_i > 0`.
    pub h: [f64; N_VARS],
    /// Columns `C_i ∈ R^3` of the equality matrix.
    pub cols: [[f64; N_JOINTS]; N_VARS],
    /// Right-hand side (scaled torque demand).
    pub b: [f64; N_JOINTS],
    /// Lower bounds.
    pub lo: [f64; N_VARS],
    /// Upper bounds.
    pub hi: [f64; N_VARS],
    /// Exact (L1) reserve penalty.
    pub w1: f64,
    /// Quadratic reserve penalty.
    pub w2: f64,
}

impl ScaledProblem {
    /// Validates and scales a frame with the SPEC §5 moment arms.
    pub fn new(p: &SharingProblem, w: &SharingWeights) -> Result<Self, SharingError> {
        Self::with_moment_arms(p, w, &MOMENT_ARMS)
    }

    /// Validates and scales a frame with moment arms `d` [m] (rows hip, knee, ankle).
    pub fn with_moment_arms(
        p: &SharingProblem,
        w: &SharingWeights,
        d: &[[f64; N_MUSCLES]; N_JOINTS],
    ) -> Result<Self, SharingError> {
        if !d.iter().flatten().all(|x| x.is_finite()) {
            return Err(SharingError::InvalidInput("moment arms must be finite"));
        }
        w.validate()?;
        p.validate()?;
        let wmax = w.muscle.max(w.orthosis);
        let wm = w.muscle / wmax;
        let wo = w.orthosis / wmax;
        let p2 = POWER_SCALE * POWER_SCALE;
        let eta2 = w.power_floor * w.power_floor;
        let mut h = [0.0; N_VARS];
        let mut cols = [[0.0; N_JOINTS]; N_VARS];
        let mut lo = [0.0; N_VARS];
        let mut hi = [1.0; N_VARS];
        for j in 0..N_MUSCLES {
            let f = p.max_force[j];
            let fv = f * p.fibre_velocity[j];
            let fe = f * w.fibre_velocity_floor;
            h[j] = 2.0 * (wm * fv * fv + fe * fe + eta2) / p2;
            for k in 0..N_JOINTS {
                cols[j][k] = d[k][j] * f / TORQUE_SCALE;
            }
        }
        for k in 0..N_JOINTS {
            let i = N_MUSCLES + k;
            let t = p.orthosis_max_torque[k];
            let tv = t * p.joint_velocity[k];
            let te = t * w.joint_velocity_floor;
            h[i] = 2.0 * (wo * tv * tv + te * te + eta2) / p2;
            cols[i][k] = t / TORQUE_SCALE;
            lo[i] = -1.0;
            hi[i] = 1.0;
        }
        let mut b = [0.0; N_JOINTS];
        for k in 0..N_JOINTS {
            b[k] = p.torque[k] / TORQUE_SCALE;
        }
        if !all_finite(&h) || !all_finite(&b) || h.iter().any(|&v| v <= 0.0) {
            return Err(SharingError::InvalidInput("frame data out of range"));
        }
        Ok(Self {
            h,
            cols,
            b,
            lo,
            hi,
            w1: w.reserve_linear,
            w2: w.reserve_quadratic,
        })
    }

    /// `C x` for the bounded variables.
    pub fn torque_of(&self, x: &[f64; N_VARS]) -> [f64; N_JOINTS] {
        let mut t = [0.0; N_JOINTS];
        for (c, &xi) in self.cols.iter().zip(x.iter()) {
            for k in 0..N_JOINTS {
                t[k] += c[k] * xi;
            }
        }
        t
    }

    /// Builds the public solution from a scaled primal point and multipliers.
    /// `reserve` is in scaled units.
    pub fn solution(
        &self,
        p: &SharingProblem,
        x: &[f64; N_VARS],
        reserve: &[f64; N_JOINTS],
        multipliers: [f64; N_JOINTS],
        iterations: u32,
        solver: SolverKind,
    ) -> SharingSolution {
        let mut activation = [0.0; N_MUSCLES];
        activation.copy_from_slice(&x[..N_MUSCLES]);
        let mut orthosis = [0.0; N_JOINTS];
        orthosis.copy_from_slice(&x[N_MUSCLES..]);
        let mut orthosis_torque = [0.0; N_JOINTS];
        let mut r = [0.0; N_JOINTS];
        for k in 0..N_JOINTS {
            orthosis_torque[k] = orthosis[k] * p.orthosis_max_torque[k];
            r[k] = reserve[k] * TORQUE_SCALE;
        }
        let residual = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        SharingSolution {
            activation,
            orthosis,
            orthosis_torque,
            reserve: r,
            residual,
            multipliers,
            iterations,
            solver,
            status: if residual > 0.0 {
                SharingStatus::ReserveActive
            } else {
                SharingStatus::Solved
            },
        }
    }
}
