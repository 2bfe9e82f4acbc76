//! The human side of one time frame (SPEC §5–§6): passive joint moments, the maximum
//! muscle force histories f* (contraction dynamics at a = p), and the load sharing of
//! the remaining active torque between the muscles and the orthosis.
//!
//! Used by both FMUs: `LoadSharing` (kinematics and torques from outside) and
//! `KafoOrthosis` (torques from inverse dynamics at the closed-loop knee).

use serde::{Deserialize, Serialize};

use super::muscle::max_force::{FullState, MaxForceTracker};
use super::muscle::params::{MuscleSet, MUSCLE_COUNT};
use super::muscle::path::{moment_arm_matrix, MomentArmMatrix};
use super::passive::PassiveMoments;
use super::sharing::{
    LoadSharer, SharingProblem, SharingWeights, SolverChoice, SolverKind, StructuredSolver,
};

/// Everything that defines a patient's muscles and the orthosis for the sharing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HumanParameters {
    pub muscles: MuscleSet,
    /// p_j ∈ [0, 1] (1 innervated, 0 denervated), SPEC §2 muscle order.
    pub weakness: [f64; MUSCLE_COUNT],
    pub passive: PassiveMoments,
    /// T*_o per joint (hip, knee, ankle) [N·m].
    pub orthosis_max_torque: [f64; 3],
    pub weights: SharingWeights,
    pub solver: SolverChoice,
}

impl Default for HumanParameters {
    fn default() -> Self {
        HumanParameters {
            muscles: MuscleSet::gait2d(),
            weakness: super::kafo::AIS_C_WEAKNESS,
            passive: PassiveMoments::default(),
            orthosis_max_torque: [100.0; 3],
            weights: SharingWeights::default(),
            solver: SolverChoice::Structured,
        }
    }
}

/// The result of one frame (SI units, SPEC §2 signs; positive power = concentric/motor).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HumanFrame {
    /// Net joint torque T_net [N·m].
    pub net_torque: [f64; 3],
    /// Passive joint moment M_passive [N·m].
    pub passive_torque: [f64; 3],
    /// T = T_net − M_passive, shared between muscles and orthosis [N·m].
    pub active_torque: [f64; 3],
    pub max_force: [f64; MUSCLE_COUNT],
    pub fiber_velocity: [f64; MUSCLE_COUNT],
    pub activation: [f64; MUSCLE_COUNT],
    /// F_j = a_j f*_j [N].
    pub muscle_force: [f64; MUSCLE_COUNT],
    pub orthosis_torque: [f64; 3],
    /// Reserve torques r_k for the part neither muscles nor orthosis can give [N·m].
    pub reserve_torque: [f64; 3],
    /// |r| [N·m].
    pub residual: f64,
    /// P_m = Σ −F_j v_ce,j [W].
    pub muscle_power: f64,
    /// Σ T_o,k θ̇_k [W].
    pub orthosis_power: f64,
    pub iterations: u32,
    pub solver: Option<SolverKind>,
}

/// Reserve torque above which a frame counts as infeasible [N·m] (both FMUs).
pub const RESIDUAL_THRESHOLD: f64 = 1e-6;

/// A run of consecutive infeasible frames, so that the FMUs report each episode once
/// (SPEC §9) and `sharing.residual` reports it throughout.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct InfeasibleEpisode {
    active: bool,
}

impl InfeasibleEpisode {
    /// Takes the next frame's residual; true when that frame starts a new episode.
    pub fn update(&mut self, residual: f64) -> bool {
        let infeasible = residual > RESIDUAL_THRESHOLD;
        let starts = infeasible && !self.active;
        self.active = infeasible;
        starts
    }
}

/// Contraction-dynamics state plus the sharing solver of one patient.
#[derive(Debug, Serialize, Deserialize)]
#[serde(try_from = "SavedHuman", into = "SavedHuman")]
pub struct HumanModel {
    params: HumanParameters,
    moment_arms: MomentArmMatrix,
    tracker: MaxForceTracker,
    sharer: LoadSharer,
    frame: HumanFrame,
}

impl Clone for HumanModel {
    fn clone(&self) -> Self {
        // The clarabel workspace is rebuilt; its data are refreshed on every solve.
        HumanModel {
            params: self.params.clone(),
            moment_arms: self.moment_arms,
            tracker: self.tracker.clone(),
            sharer: self.sharer.clone(),
            frame: self.frame,
        }
    }
}

impl HumanModel {
    /// Copies into `other` (a model with the same parameters) what advancing and sharing
    /// change: the muscle state, the sharing's warm start and counters, the last frame.
    pub fn copy_step_state_into(&self, other: &mut Self) {
        self.tracker.copy_step_state_into(&mut other.tracker);
        self.sharer.copy_step_state_into(&mut other.sharer);
        other.frame = self.frame;
    }

    /// Muscles in static equilibrium at `angles0` (rad).
    pub fn new(params: HumanParameters, angles0: [f64; 3]) -> Result<Self, String> {
        let sharer = LoadSharer::with_moment_arms(
            params.weights,
            params.solver,
            moment_arm_rows(&params.muscles),
        )
        .map_err(|e| format!("load sharing: {e}"))?;
        Ok(HumanModel {
            moment_arms: moment_arm_matrix(&params.muscles),
            tracker: MaxForceTracker::new(&params.muscles, params.weakness, angles0),
            sharer,
            frame: HumanFrame::default(),
            params,
        })
    }

    pub fn params(&self) -> &HumanParameters {
        &self.params
    }

    pub fn frame(&self) -> &HumanFrame {
        &self.frame
    }

    pub fn moment_arms(&self) -> &MomentArmMatrix {
        &self.moment_arms
    }

    /// Structured-solver frames that clarabel had to answer.
    pub fn fallbacks(&self) -> u64 {
        self.sharer.fallbacks()
    }

    /// Integrates the contraction dynamics from `t0` by `h` along `angles_at(t)` (rad).
    pub fn advance(&mut self, t0: f64, h: f64, angles_at: &dyn Fn(f64) -> [f64; 3]) {
        self.tracker.advance(t0, h, angles_at);
    }

    /// Shares the net torque at the current kinematics; the result is also kept as
    /// [`HumanModel::frame`].
    pub fn share(
        &mut self,
        angles: [f64; 3],
        velocities: [f64; 3],
        net_torque: [f64; 3],
    ) -> Result<&HumanFrame, String> {
        let passive = self.params.passive.moments(angles, velocities);
        let active: [f64; 3] = std::array::from_fn(|k| net_torque[k] - passive[k]);
        let max_force = self.tracker.max_force();
        let fiber_velocity = self.tracker.fiber_velocity();
        let problem = SharingProblem {
            max_force,
            fibre_velocity: fiber_velocity,
            joint_velocity: velocities,
            torque: active,
            orthosis_max_torque: self.params.orthosis_max_torque,
        };
        let s = self
            .sharer
            .solve(&problem)
            .map_err(|e| format!("load sharing: {e}"))?;
        let muscle_force = s.muscle_force(&problem);
        let muscle_power = -(0..MUSCLE_COUNT)
            .map(|j| muscle_force[j] * fiber_velocity[j])
            .sum::<f64>();
        let orthosis_power = (0..3)
            .map(|k| s.orthosis_torque[k] * velocities[k])
            .sum::<f64>();
        self.frame = HumanFrame {
            net_torque,
            passive_torque: passive,
            active_torque: active,
            max_force,
            fiber_velocity,
            activation: s.activation,
            muscle_force,
            orthosis_torque: s.orthosis_torque,
            reserve_torque: s.reserve,
            residual: s.residual,
            muscle_power,
            orthosis_power,
            iterations: s.iterations,
            solver: Some(s.solver),
        };
        Ok(&self.frame)
    }

    /// Every muscle back to static equilibrium at `angles` (rad).
    pub fn reset_to_equilibrium(&mut self, angles: [f64; 3]) {
        self.tracker.reset_to_equilibrium(angles);
    }

    /// Contraction-dynamics state (l_ce per muscle) for FMU state save/restore.
    pub fn muscle_state(&self) -> [f64; MUSCLE_COUNT] {
        self.tracker.state()
    }

    pub fn set_muscle_state(&mut self, l_ce: [f64; MUSCLE_COUNT], angles: [f64; 3]) {
        self.tracker.set_state(l_ce, angles);
    }
}

/// Rows hip, knee, ankle of the moment-arm matrix as plain arrays.
pub fn moment_arm_rows(muscles: &MuscleSet) -> [[f64; MUSCLE_COUNT]; 3] {
    let d = moment_arm_matrix(muscles);
    std::array::from_fn(|k| std::array::from_fn(|j| d[(k, j)]))
}

/// What a saved human model carries (FMU state): parameters, contraction state (l_ce, f*,
/// v_ce), the sharer's carried state and the last frame. The rest (moment arms, muscle
/// dynamics, paths, clarabel workspace) is derived from the parameters again.
#[derive(Clone, Serialize, Deserialize)]
struct SavedHuman {
    params: HumanParameters,
    max_substep: f64,
    contraction: FullState,
    choice: SolverChoice,
    structured: StructuredSolver,
    warm: Option<[f64; 3]>,
    fallbacks: u64,
    frame: HumanFrame,
}

impl From<HumanModel> for SavedHuman {
    fn from(h: HumanModel) -> Self {
        let HumanModel {
            params,
            moment_arms: _,
            tracker,
            sharer,
            frame,
        } = h;
        let (warm, fallbacks) = sharer.carried_state();
        SavedHuman {
            params,
            max_substep: tracker.max_substep(),
            contraction: tracker.full_state(),
            choice: sharer.choice(),
            structured: sharer.structured(),
            warm,
            fallbacks,
            frame,
        }
    }
}

impl TryFrom<SavedHuman> for HumanModel {
    type Error = String;

    fn try_from(s: SavedHuman) -> Result<Self, String> {
        let mut h = HumanModel::new(s.params, [0.0; 3])
            .map_err(|e| format!("invalid state: human model: {e}"))?;
        if s.max_substep.to_bits() != h.tracker.max_substep().to_bits() {
            h.tracker = h.tracker.clone().with_max_substep(s.max_substep);
        }
        h.tracker.set_full_state(s.contraction);
        h.sharer.set_choice(s.choice);
        h.sharer
            .set_carried_state(s.structured, s.warm, s.fallbacks);
        h.frame = s.frame;
        Ok(h)
    }
}
