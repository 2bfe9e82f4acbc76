//! Maximum-force histories f*_j(t) (SPEC §6 step 1, paper eq. 9).
//!
//! Definition used here: f*_j(t) is the tendon force F_j that muscle j develops when its
//! contraction dynamics are integrated along the actual joint motion with the full
//! activation available to the patient, a = p_j (weakness factor). The load-sharing
//! activation a_j ∈ [0, 1] is then the fraction of that available force, F_j = a_j f*_j, so
//! p enters exactly once (here), not again as a bound a_j ≤ p_j. a_j = 1 means "everything
//! this weak muscle can give at this instant of this motion". v_ce,j(t) is the CE velocity
//! of the same trajectory. (As in the paper, F_j = a_j f*_j treats force as proportional to
//! the fraction; the contraction dynamics are not re-run at a_j.)
//!
//! Integration: TR-BDF2 ([`super::contraction`]) on internal substeps no longer than
//! `max_substep` (default 1 ms) whose boundaries lie on the global grid k·max_substep of
//! absolute time, plus the caller's step ends. Any caller steps that are multiples of the
//! grid therefore give the same substeps, hence the same results to rounding; other steps
//! differ only by the local error of the few split substeps.
//!
//! Measured (tests/muscles.rs, hip 20° ± 15°, knee 30° ± 30°, ankle 0 ± 15° at 1 Hz, 2 s,
//! p = 1 and AIS C, B_r = 5.2 and 0.52), as max |difference| / peak of each history:
//! caller steps 1 vs 4 ms and 5 vs 20 ms ≤ 4·10⁻¹⁰; off-grid 1.3 vs 5.2 ms ≤ 5·10⁻⁵;
//! default 1 ms substeps against 10 µs substeps: f* ≤ 7·10⁻⁵, v_ce ≤ 1.3·10⁻³.

use serde::{Deserialize, Serialize};

use super::contraction::{MuscleDynamics, StageLengths, TR_BDF2_GAMMA};
use super::params::{MuscleSet, MUSCLE_COUNT};
use super::path::MusclePath;

/// Default longest internal substep, s.
pub const DEFAULT_MAX_SUBSTEP: f64 = 1e-3;
/// Accepted range of the internal substep, s.
pub const SUBSTEP_RANGE: (f64, f64) = (1e-6, 1e-2);
/// Grid points closer than this fraction of a substep to a step end are merged into it.
const GRID_SNAP: f64 = 1e-6;

/// Integrates the eight muscles' contraction dynamics at a = p_j along a joint motion.
#[derive(Debug, Clone, PartialEq)]
pub struct MaxForceTracker {
    dynamics: [MuscleDynamics; MUSCLE_COUNT],
    paths: [MusclePath; MUSCLE_COUNT],
    activation: [f64; MUSCLE_COUNT],
    max_substep: f64,
    l_ce: [f64; MUSCLE_COUNT],
    force: [f64; MUSCLE_COUNT],
    v_ce: [f64; MUSCLE_COUNT],
}

/// What [`MaxForceTracker::full_state`] saves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FullState {
    pub l_ce: [f64; MUSCLE_COUNT],
    pub force: [f64; MUSCLE_COUNT],
    pub v_ce: [f64; MUSCLE_COUNT],
}

/// p sanitised to [0, 1]; NaN counts as fully denervated.
fn sanitize_activation(p: f64) -> f64 {
    if p.is_nan() {
        0.0
    } else {
        p.clamp(0.0, 1.0)
    }
}

impl MaxForceTracker {
    /// Copies into `other` the state a step changes (l_ce, F, v_ce); the muscles,
    /// paths, activations and substep are left as they are (see
    /// `KafoModel::copy_step_state_into`).
    pub fn copy_step_state_into(&self, other: &mut Self) {
        other.l_ce = self.l_ce;
        other.force = self.force;
        other.v_ce = self.v_ce;
    }

    /// Starts in static equilibrium (v_ce = 0) at joint angles `angles0` (rad).
    pub fn new(params: &MuscleSet, weakness: [f64; MUSCLE_COUNT], angles0: [f64; 3]) -> Self {
        let mut tracker = Self {
            dynamics: params
                .muscles
                .map(|m| MuscleDynamics::new(&m, &params.hill)),
            paths: params.muscles.map(|m| m.path()),
            activation: weakness.map(sanitize_activation),
            max_substep: DEFAULT_MAX_SUBSTEP,
            l_ce: [0.0; MUSCLE_COUNT],
            force: [0.0; MUSCLE_COUNT],
            v_ce: [0.0; MUSCLE_COUNT],
        };
        tracker.reset_to_equilibrium(angles0);
        tracker
    }

    /// Sets the longest internal substep (s), clamped to [`SUBSTEP_RANGE`]; a non-finite
    /// value keeps the current one.
    pub fn with_max_substep(mut self, max_substep: f64) -> Self {
        if max_substep.is_finite() {
            self.max_substep = max_substep.clamp(SUBSTEP_RANGE.0, SUBSTEP_RANGE.1);
        }
        self
    }

    /// Re-initialises every muscle to static equilibrium at `angles` (rad).
    pub fn reset_to_equilibrium(&mut self, angles: [f64; 3]) {
        for j in 0..MUSCLE_COUNT {
            let l_mt = self.paths[j].length(angles);
            let l_ce = self.dynamics[j].static_equilibrium(self.activation[j], l_mt);
            self.l_ce[j] = if l_ce.is_finite() { l_ce } else { 0.0 };
            self.force[j] = self.dynamics[j].tendon_force(l_mt, self.l_ce[j]);
            self.v_ce[j] = 0.0;
        }
    }

    /// Advances from absolute time `t_start` by `dt` (s); `angles_at(t)` gives the joint
    /// angles (rad) at any absolute time t in [t_start, t_start + dt]. Steps with dt ≤ 0 or
    /// non-finite times are ignored; substeps at which the angles are not finite hold the
    /// state.
    pub fn advance(&mut self, t_start: f64, dt: f64, angles_at: &dyn Fn(f64) -> [f64; 3]) {
        if !(dt > 0.0 && t_start.is_finite() && dt.is_finite()) {
            return;
        }
        let h = self.max_substep;
        let t_end = t_start + dt;
        let mut k = (t_start / h + GRID_SNAP).floor() + 1.0;
        let mut t_a = t_start;
        let mut angles_a = angles_at(t_a);
        loop {
            let grid = k * h;
            let last = grid >= t_end - GRID_SNAP * h;
            let t_b = if last { t_end } else { grid };
            let angles_b = angles_at(t_b);
            let angles_gamma = angles_at(t_a + TR_BDF2_GAMMA * (t_b - t_a));
            self.substep(angles_a, angles_gamma, angles_b, t_b - t_a);
            if last {
                break;
            }
            t_a = t_b;
            angles_a = angles_b;
            k += 1.0;
        }
    }

    fn substep(&mut self, start: [f64; 3], gamma: [f64; 3], end: [f64; 3], h: f64) {
        for j in 0..MUSCLE_COUNT {
            let path = &self.paths[j];
            let l_mt = StageLengths {
                start: path.length(start),
                gamma: path.length(gamma),
                end: path.length(end),
            };
            if !(l_mt.start.is_finite() && l_mt.gamma.is_finite() && l_mt.end.is_finite()) {
                continue;
            }
            let dynamics = &self.dynamics[j];
            let step = dynamics.step(self.activation[j], self.l_ce[j], l_mt, h);
            if step.l_ce.is_finite() && step.v_ce.is_finite() {
                self.l_ce[j] = step.l_ce;
                self.v_ce[j] = step.v_ce;
                self.force[j] = dynamics.tendon_force(l_mt.end, step.l_ce);
            }
        }
    }

    /// f*_j at the current time, N (see the module docs for the definition).
    pub fn max_force(&self) -> [f64; MUSCLE_COUNT] {
        self.force
    }

    /// v_ce,j at the current time, m/s (lengthening positive).
    pub fn fiber_velocity(&self) -> [f64; MUSCLE_COUNT] {
        self.v_ce
    }

    /// The activations a = p_j actually used (sanitised weakness factors).
    pub fn activation(&self) -> [f64; MUSCLE_COUNT] {
        self.activation
    }

    /// The state: CE lengths l_ce,j in m.
    pub fn state(&self) -> [f64; MUSCLE_COUNT] {
        self.l_ce
    }

    /// The longest internal substep, s.
    pub fn max_substep(&self) -> f64 {
        self.max_substep
    }

    /// The complete integration state (l_ce, f*, v_ce), for FMU state serialization. f*
    /// and v_ce are those of the last TR-BDF2 substep, which [`Self::set_state`] (from the
    /// ODE right-hand side at the end point) does not reproduce bit for bit, so they are
    /// saved too.
    pub fn full_state(&self) -> FullState {
        FullState {
            l_ce: self.l_ce,
            force: self.force,
            v_ce: self.v_ce,
        }
    }

    /// Restores [`Self::full_state`] exactly (no recomputation).
    pub fn set_full_state(&mut self, s: FullState) {
        self.l_ce = s.l_ce;
        self.force = s.force;
        self.v_ce = s.v_ce;
    }

    /// Restores a state saved by [`Self::state`] together with the joint angles (rad) of that
    /// time, recomputing f* and v_ce (from the ODE right-hand side). Non-finite entries are
    /// replaced by static equilibrium.
    pub fn set_state(&mut self, l_ce: [f64; MUSCLE_COUNT], angles: [f64; 3]) {
        for (j, saved) in l_ce.into_iter().enumerate() {
            let dynamics = &self.dynamics[j];
            let a = self.activation[j];
            let l_mt = self.paths[j].length(angles);
            let l = if saved.is_finite() {
                saved
            } else {
                dynamics.static_equilibrium(a, l_mt)
            };
            self.l_ce[j] = l;
            self.force[j] = dynamics.tendon_force(l_mt, l);
            let v = dynamics.fiber_velocity(a, l_mt, l);
            self.v_ce[j] = if v.is_finite() { v } else { 0.0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Why FMU state serialization saves f* and v_ce, not only l_ce: `set_state` recomputes
    /// v_ce from the ODE right-hand side at the end point, which is not the TR-BDF2 step's
    /// value, so the restored frame (and the sharing that uses v_ce) would differ.
    #[test]
    fn full_state_restores_bit_for_bit_where_set_state_does_not() {
        let set = MuscleSet::gait2d();
        let weakness = [1.0, 0.2, 1.0, 0.2, 0.2, 0.2, 0.2, 0.2];
        let path = |t: f64| [0.3 * (6.0 * t).sin(), 0.5 + 0.5 * (6.0 * t).cos(), 0.1 * t];
        let mut a = MaxForceTracker::new(&set, weakness, path(0.0));
        a.advance(0.0, 0.2, &path);
        let mut b = MaxForceTracker::new(&set, weakness, path(0.0));
        b.set_full_state(a.full_state());
        assert_eq!(a, b);
        let mut c = MaxForceTracker::new(&set, weakness, path(0.0));
        c.set_state(a.state(), path(0.2));
        assert_eq!(a.state(), c.state());
        assert_ne!(a.fiber_velocity(), c.fiber_velocity());
        for t in [&mut a, &mut b] {
            t.advance(0.2, 0.1, &path);
        }
        assert_eq!(a, b);
    }
}
