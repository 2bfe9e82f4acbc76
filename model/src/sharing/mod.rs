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

#[cfg(test)]
mod tests {
    use super::*;

    /// The frame PatientGait shared at t = 0.978 s of a single step 0 → 1 s (hostile test
    /// `stepping_past_the_stop_time_is_discarded_and_terminates`): the knee inputs
    /// extrapolated over the whole step reach −3.04 rad at −14 rad/s, and the passive knee
    /// moment makes the knee demand −2.06·10¹² N·m. Exact data, and the warm start the
    /// previous frame left.
    fn huge_knee_demand() -> (SharingProblem, [f64; N_JOINTS]) {
        let frame = SharingProblem {
            max_force: [
                1221.836500596483,
                0.0,
                2035.8740198433807,
                798.0281556635516,
                0.0,
                295.08386643440275,
                577.302537226302,
                197.8491264893252,
            ],
            fibre_velocity: [
                -0.08023939559040966,
                -0.25390514398534186,
                0.10597885849395251,
                0.6216774821310779,
                -0.07087121000988528,
                0.2094336417149218,
                0.07214671556250807,
                -0.1279733425745668,
            ],
            joint_velocity: [1.8643268212882884, -14.054729209218845, -1.7418096853121638],
            torque: [161.14713305264007, -2056116613442.6077, 40.24534528886407],
            orthosis_max_torque: [100.0; N_JOINTS],
        };
        let warm = [
            0.06337640862421096,
            -364466134801227.94,
            0.014969211642484973,
        ];
        (frame, warm)
    }

    /// The structured solver certifies the frame from that warm start (it stopped after one
    /// Newton step when its convergence test was relative to ‖b‖∞, leaving 0.055 N·m of
    /// hip demand unaccounted, and clarabel, the fallback, reported `PrimalInfeasible`),
    /// and the answer is the physical one: every axis the knee demand reaches is saturated,
    /// the reserves carry exactly what muscles and orthosis cannot.
    #[test]
    fn huge_knee_demand_frame() {
        let (frame, warm) = huge_knee_demand();
        let mut sharer = LoadSharer::new(SharingWeights::default(), SolverChoice::Structured)
            .unwrap_or_else(|e| panic!("{e}"));
        sharer.set_carried_state(StructuredSolver::default(), Some(warm), 0);
        let s = sharer.solve(&frame).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.solver, SolverKind::Structured);
        assert_eq!(sharer.fallbacks(), 0);
        assert_eq!(s.status, SharingStatus::ReserveActive);
        // Knee: orthosis at its extension limit, the reserve takes the rest.
        assert_eq!(s.orthosis_torque[1], -100.0);
        let f = s.muscle_force(&frame);
        let mut torque = s.orthosis_torque;
        for k in 0..N_JOINTS {
            for j in 0..N_MUSCLES {
                torque[k] += MOMENT_ARMS[k][j] * f[j];
            }
            let err = (torque[k] + s.reserve[k] - frame.torque[k]).abs();
            assert!(
                err <= 1e-13 * frame.torque[k].abs().max(100.0),
                "{k}: {err}"
            );
        }
        // Hip: 161.147 N·m of flexion demand against a capacity of 0.05 m · 1221.8 N
        // (the one hip flexor with force) + 100 N·m (orthosis) = 161.092 N·m.
        let hip_capacity = 0.05 * frame.max_force[0] + 100.0;
        assert!((s.reserve[0] - (frame.torque[0] - hip_capacity)).abs() < 1e-9);
        assert_eq!(s.activation[0], 1.0);
        // Ankle: within capacity, no reserve.
        assert_eq!(s.reserve[2], 0.0);
        // Cold, the same answer.
        let cold = LoadSharer::new(SharingWeights::default(), SolverChoice::Structured)
            .and_then(|mut l| l.solve(&frame))
            .unwrap_or_else(|e| panic!("{e}"));
        for k in 0..N_JOINTS {
            assert!((cold.reserve[k] - s.reserve[k]).abs() <= 1e-12 * s.reserve[k].abs());
        }
        // Clarabel alone either agrees or names the failure as numerical (measured:
        // PrimalInfeasible for every knee demand above ≈ 10⁸ N·m).
        let mut reference = LoadSharer::new(SharingWeights::default(), SolverChoice::Clarabel)
            .unwrap_or_else(|e| panic!("{e}"));
        match reference.solve(&frame) {
            Ok(c) => {
                for k in 0..N_JOINTS {
                    assert!(
                        (c.reserve[k] - s.reserve[k]).abs() <= 1e-9 * s.reserve[k].abs().max(1.0)
                    );
                }
            }
            Err(e) => assert!(e.to_string().contains("numerical failure"), "{e}"),
        }
    }
}
