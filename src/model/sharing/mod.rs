//! Muscle/orthosis load sharing (SPEC §6, step 2): a small QP per frame.
//!
//! * [`problem`] — frame data, weights, the formulation (regularization,
//!   exact reserve penalty, scaling) and the solution type;
//! * [`structured`] — the default exact dual semismooth-Newton solver;
//! * [`clarabel_solver`] — the clarabel reference, built once, data-updated;
//! * [`kkt`] — the independent KKT checker that certifies answers.
//!
//! [`LoadSharer`] owns both solvers, solves with the chosen one, falls back to
//! clarabel when the structured solver cannot certify its answer, counts the
//! fallbacks, and warm-starts the structured solver from the previous frame.

// Small dense index arithmetic over fixed-size arrays reads best with indices.
#![allow(clippy::needless_range_loop)]

/// The per-frame QP as the shipped documentation states it.
pub const EQUATIONS: &str = "\
QP per frame (a in [0,1]^8, o in [-1,1]^3, reserves r in R^3; N.m, W):
  min  w_mt sum_j (a_j f*_j v_ce,j)^2 + w_o sum_k (o_k T*_o,k theta'_k)^2
     + w_max [ sum_j (a_j f*_j v_eps)^2 + sum_k (o_k T*_o,k thd_eps)^2 + eta^2 (sum a_j^2 + sum o_k^2) ]
     + w_max P^2 [ w1 sum_k |r_k|/T_s + w2 sum_k (r_k/T_s)^2 ]
  s.t. sum_j d_kj a_j f*_j + o_k T*_o,k + r_k = T_k
  w_max = max(w_mt, w_o), v_eps = 0.005 m/s, thd_eps = 0.1 rad/s, eta = 0.01 W,
  P = 1000 W, T_s = 100 N.m, w1 = w2 = 1e4
outputs          F_j = a_j f*_j,  T_o,k = o_k T*_o,k,  residual = |r| (Euclidean)
                 P_m = sum_j -F_j v_ce,j (positive = concentric),  P_o = sum_k T_o,k theta'_k
infeasible       a frame with residual > 1e-6 N.m; fmi2DoStep returns fmi2OK and logs each
                 episode once (logStatusWarning) unless fmi.warning_status = true (fmi2Warning)
";

use serde::{Deserialize, Serialize};

pub mod clarabel_solver;
pub mod kkt;
pub mod problem;
pub mod structured;

pub use clarabel_solver::ClarabelSolver;
pub use kkt::KktCertificate;
pub use problem::{
    ScaledProblem, SharingError, SharingProblem, SharingSolution, SharingStatus, SharingWeights,
    SolverKind, MOMENT_ARMS, N_JOINTS, N_MUSCLES, N_VARS,
};
pub use structured::StructuredSolver;

/// Which solver [`LoadSharer`] uses first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum SolverChoice {
    /// Structured solver, clarabel as certified fallback (the default).
    #[default]
    Structured,
    /// Clarabel only (the reference).
    Clarabel,
}

/// Representative frame used to set clarabel's equilibration once.
fn representative_frame() -> SharingProblem {
    SharingProblem {
        max_force: [
            1500.0, 1200.0, 3000.0, 3000.0, 7000.0, 3000.0, 2500.0, 4000.0,
        ],
        fibre_velocity: [0.3; N_MUSCLES],
        joint_velocity: [2.0; N_JOINTS],
        torque: [20.0, -20.0, -50.0],
        orthosis_max_torque: [100.0; N_JOINTS],
    }
}

/// Load-sharing block: both solvers, fallback logic and warm start.
#[derive(Debug)]
pub struct LoadSharer {
    weights: SharingWeights,
    moment_arms: [[f64; N_MUSCLES]; N_JOINTS],
    choice: SolverChoice,
    structured: StructuredSolver,
    /// Set up on first use: the structured solver rarely needs it.
    clarabel: Option<ClarabelSolver>,
    fallbacks: u64,
    warm: Option<[f64; N_JOINTS]>,
}

impl Clone for LoadSharer {
    /// No clarabel workspace (set up again on first use; its data are replaced on every solve), the same
    /// weights, moment arms, warm start and counters.
    fn clone(&self) -> Self {
        Self {
            weights: self.weights,
            moment_arms: self.moment_arms,
            choice: self.choice,
            structured: self.structured,
            clarabel: None,
            fallbacks: self.fallbacks,
            warm: self.warm,
        }
    }
}

impl LoadSharer {
    /// Copies into `other` what solving a frame changes: the warm start and the fallback
    /// count (the clarabel workspace is scratch, refreshed on every solve).
    pub fn copy_step_state_into(&self, other: &mut Self) {
        other.warm = self.warm;
        other.fallbacks = self.fallbacks;
    }

    /// Creates the block with the SPEC §5 moment arms (sets up clarabel once).
    pub fn new(weights: SharingWeights, choice: SolverChoice) -> Result<Self, SharingError> {
        Self::with_moment_arms(weights, choice, MOMENT_ARMS)
    }

    /// Creates the block with moment arms `d` [m] (rows hip, knee, ankle).
    pub fn with_moment_arms(
        weights: SharingWeights,
        choice: SolverChoice,
        moment_arms: [[f64; N_MUSCLES]; N_JOINTS],
    ) -> Result<Self, SharingError> {
        // Validates the weights and moment arms now rather than at the first frame.
        ScaledProblem::with_moment_arms(&representative_frame(), &weights, &moment_arms)?;
        Ok(Self {
            weights,
            moment_arms,
            choice,
            structured: StructuredSolver::default(),
            clarabel: None,
            fallbacks: 0,
            warm: None,
        })
    }

    /// The weights.
    pub fn weights(&self) -> &SharingWeights {
        &self.weights
    }

    /// The solver tried first.
    pub fn choice(&self) -> SolverChoice {
        self.choice
    }

    /// Changes the solver tried first.
    pub fn set_choice(&mut self, choice: SolverChoice) {
        self.choice = choice;
    }

    /// Number of frames where the structured solver could not certify and
    /// clarabel answered instead.
    pub fn fallbacks(&self) -> u64 {
        self.fallbacks
    }

    /// The structured solver's settings.
    pub fn structured(&self) -> StructuredSolver {
        self.structured
    }

    /// The carried-over state (warm start and fallback count), for FMU state save/restore.
    /// With the weights, moment arms, choice and structured settings it is everything that
    /// affects the next solve: the clarabel workspace is rebuilt from the fixed
    /// representative frame and its data replaced on every solve.
    pub fn carried_state(&self) -> (Option<[f64; N_JOINTS]>, u64) {
        (self.warm, self.fallbacks)
    }

    /// Restores [`Self::carried_state`] and the structured solver's settings.
    pub fn set_carried_state(
        &mut self,
        structured: StructuredSolver,
        warm: Option<[f64; N_JOINTS]>,
        fallbacks: u64,
    ) {
        self.structured = structured;
        self.warm = warm;
        self.fallbacks = fallbacks;
    }

    /// Forgets the warm start (e.g. after a discontinuity in time).
    pub fn reset(&mut self) {
        self.warm = None;
    }

    /// Solves one frame.
    pub fn solve(&mut self, frame: &SharingProblem) -> Result<SharingSolution, SharingError> {
        let p = ScaledProblem::with_moment_arms(frame, &self.weights, &self.moment_arms)?;
        if self.choice == SolverChoice::Structured {
            match self.structured.solve(&p, self.warm) {
                Ok(out) => {
                    self.warm = Some(out.lambda);
                    return Ok(p.solution(
                        frame,
                        &out.x,
                        &out.r,
                        out.certificate.multipliers,
                        out.iterations,
                        SolverKind::Structured,
                    ));
                }
                Err(SharingError::CannotCertify { .. }) => {
                    self.fallbacks += 1;
                }
                Err(e) => return Err(e),
            }
        }
        if self.clarabel.is_none() {
            let p0 = ScaledProblem::with_moment_arms(
                &representative_frame(),
                &self.weights,
                &self.moment_arms,
            )?;
            self.clarabel = Some(ClarabelSolver::new(&p0)?);
        }
        let clarabel = self
            .clarabel
            .as_mut()
            .ok_or(SharingError::Clarabel("not set up".into()))?;
        let out = clarabel.solve(&p)?;
        self.warm = Some(out.lambda);
        Ok(p.solution(
            frame,
            &out.x,
            &out.r,
            out.lambda,
            out.iterations,
            SolverKind::Clarabel,
        ))
    }
}
