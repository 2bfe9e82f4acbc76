//! Clarabel reference solver for the scaled load-sharing QP.
//!
//! The exact L1 + quadratic reserve penalty is written with a split
//! `r = r⁺ − r⁻`, `r± ≥ 0`: variables `z = [a (8), o (3), r⁺ (3), r⁻ (3)]`,
//!
//! ```text
//! min ½ zᵀ diag(h, 2w2·1₆) z + w1·1₆ᵀ(r⁺, r⁻)
//! s.t. C x + r⁺ − r⁻ = b        (zero cone, 3 rows)
//!      x ≤ hi, −x ≤ −lo, −r± ≤ 0 (nonnegative cone, 28 rows)
//! ```
//!
//! (at the optimum `r⁺ r⁻ = 0`, so `2w2(r⁺² + r⁻²)/2 = w2 r²`). The sparsity
//! pattern depends only on the moment-arm table, so the solver is built once
//! and each frame only overwrites `P`, `A` and `b` (presolve off, structural
//! zeros kept, so data updating is always allowed).

use super::kkt;
use super::problem::{ScaledProblem, SharingError, N_JOINTS, N_MUSCLES, N_VARS, TORQUE_SCALE};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

const N: usize = N_VARS + 2 * N_JOINTS;
const M: usize = N_JOINTS + 2 * N_VARS + 2 * N_JOINTS;

/// Scaled reserve magnitude below which clarabel's reserve is reported as 0.
pub const RESERVE_SNAP: f64 = 1e-10;
/// KKT tolerance a polished point must meet to replace the raw one.
pub const POLISH_TOL: f64 = 1e-9;
/// Active-set correction rounds of the polish.
pub const POLISH_ROUNDS: usize = 24;
/// Rounds in which every violated bound or reserve is corrected at once.
pub const FULL_ROUNDS: usize = 3;
/// Iterative-refinement steps of the multipliers on a fixed active set.
pub const REFINE_ROUNDS: usize = 2;

/// Raw (scaled) answer of the clarabel solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClarabelOutput {
    /// Bounded variables `(a, o)` (clipped to their boxes).
    pub x: [f64; N_VARS],
    /// Reserves (scaled; snapped to zero below [`RESERVE_SNAP`]).
    pub r: [f64; N_JOINTS],
    /// Equality multipliers in the sign convention of [`super::kkt`].
    pub lambda: [f64; N_JOINTS],
    /// Interior-point iterations.
    pub iterations: u32,
    /// Whether the active-set polish was applied (and certified).
    pub polished: bool,
}

/// A clarabel instance with the fixed load-sharing sparsity pattern.
pub struct ClarabelSolver {
    solver: DefaultSolver<f64>,
    p_val: Vec<f64>,
    a_val: Vec<f64>,
    b_val: Vec<f64>,
    /// Positions in `a_val` of the equality entries: (variable, joint, index).
    eq_index: Vec<(usize, usize, usize)>,
    /// Polish each answer on clarabel's active set (default on).
    pub polish: bool,
}

impl std::fmt::Debug for ClarabelSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClarabelSolver").finish_non_exhaustive()
    }
}

/// The settings chosen by measurement (see the module tests and the bench).
pub fn settings() -> DefaultSettings<f64> {
    DefaultSettings::<f64> {
        verbose: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        max_iter: 100,
        tol_gap_abs: 1e-11,
        tol_gap_rel: 1e-11,
        tol_feas: 1e-11,
        tol_ktratio: 1e-9,
        equilibrate_enable: true,
        // P is diagonal positive definite (h_i > 0, 2 w2 > 0), so the KKT
        // matrix is quasi-definite without the static regularization; with
        // it on, every factorization also runs iterative refinement steps
        // (measured: ~25 % of the per-frame time, same iteration counts).
        static_regularization_enable: false,
        // The polish makes the answer exact; clarabel only needs the active
        // set, which iterative refinement does not change (measured).
        iterative_refinement_enable: false,
        direct_solve_method: "qdldl".to_string(),
        ..DefaultSettings::default()
    }
}

/// Sparsity of the equality rows. Every muscle column is kept dense so that any
/// moment-arm matrix (a parameter) fits the pattern set up once.
fn structural(var: usize, joint: usize) -> bool {
    if var < N_MUSCLES {
        true
    } else {
        var - N_MUSCLES == joint
    }
}

impl ClarabelSolver {
    /// Builds the solver on a representative frame `p0` (its data set the
    /// equilibration scaling, which clarabel keeps across updates).
    pub fn new(p0: &ScaledProblem) -> Result<Self, SharingError> {
        Self::with_settings(p0, settings())
    }

    /// As [`ClarabelSolver::new`] with explicit settings (presolve is forced off).
    pub fn with_settings(
        p0: &ScaledProblem,
        mut settings: DefaultSettings<f64>,
    ) -> Result<Self, SharingError> {
        settings.presolve_enable = false;
        settings.input_sparse_dropzeros = false;
        // P: diagonal.
        let p_colptr: Vec<usize> = (0..=N).collect();
        let p_rowval: Vec<usize> = (0..N).collect();
        // A: column by column.
        let mut colptr = vec![0usize];
        let mut rowval = Vec::new();
        let mut eq_index = Vec::new();
        for i in 0..N_VARS {
            for k in 0..N_JOINTS {
                if structural(i, k) {
                    eq_index.push((i, k, rowval.len()));
                    rowval.push(k);
                }
            }
            rowval.push(N_JOINTS + i);
            rowval.push(N_JOINTS + N_VARS + i);
            colptr.push(rowval.len());
        }
        for m in 0..2 * N_JOINTS {
            rowval.push(m % N_JOINTS);
            rowval.push(N_JOINTS + 2 * N_VARS + m);
            colptr.push(rowval.len());
        }
        let nnz = rowval.len();
        let mut p_val = vec![0.0; N];
        let mut a_val = vec![0.0; nnz];
        let mut b_val = vec![0.0; M];
        fill(p0, &eq_index, &mut p_val, &mut a_val, &mut b_val);
        let pm = CscMatrix::new(N, N, p_colptr, p_rowval, p_val.clone());
        let am = CscMatrix::new(M, N, colptr, rowval, a_val.clone());
        let cones = [
            SupportedConeT::ZeroConeT(N_JOINTS),
            SupportedConeT::NonnegativeConeT(M - N_JOINTS),
        ];
        let solver = DefaultSolver::new(&pm, &q_of(p0), &am, &b_val, &cones, settings)
            .map_err(|e| SharingError::Clarabel(e.to_string()))?;
        let me = Self {
            solver,
            p_val,
            a_val,
            b_val,
            eq_index,
            polish: true,
        };
        if !me.solver.is_data_update_allowed() {
            return Err(SharingError::Clarabel("data updating not allowed".into()));
        }
        Ok(me)
    }

    /// Overwrites the data with frame `p` and solves.
    pub fn solve(&mut self, p: &ScaledProblem) -> Result<ClarabelOutput, SharingError> {
        fill(
            p,
            &self.eq_index,
            &mut self.p_val,
            &mut self.a_val,
            &mut self.b_val,
        );
        let q = q_of(p);
        let err = |e: clarabel::solver::DataUpdateError| SharingError::Clarabel(e.to_string());
        self.solver.update_q(&q).map_err(err)?;
        self.solver.update_P(&self.p_val).map_err(err)?;
        self.solver.update_A(&self.a_val).map_err(err)?;
        self.solver.update_b(&self.b_val).map_err(err)?;
        self.solver.solve();
        let sol = &self.solver.solution;
        let status = sol.status;
        if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
            // The reserves make every finite frame feasible and the cost is bounded
            // below, so an infeasibility status is numerical: measured for demands
            // above ≈ 10⁸ N·m at one joint (test `huge_knee_demand_frame`), where
            // the multipliers reach 10¹⁰ and more.
            let demand = p.b.iter().fold(0.0f64, |m, v| m.max(v.abs())) * TORQUE_SCALE;
            return Err(SharingError::Clarabel(match status {
                SolverStatus::PrimalInfeasible | SolverStatus::DualInfeasible => format!(
                    "status {status:?}, a numerical failure (the QP is feasible and bounded for every finite frame; largest joint demand {demand:.3e} N·m)"
                ),
                _ => format!("status {status:?} (largest joint demand {demand:.3e} N·m)"),
            }));
        }
        if sol.x.len() != N || sol.z.len() != M {
            return Err(SharingError::Clarabel("unexpected solution size".into()));
        }
        let mut x = [0.0; N_VARS];
        for i in 0..N_VARS {
            x[i] = sol.x[i].clamp(p.lo[i], p.hi[i]);
        }
        let mut r = [0.0; N_JOINTS];
        let mut lambda = [0.0; N_JOINTS];
        for k in 0..N_JOINTS {
            let rk = sol.x[N_VARS + k] - sol.x[N_VARS + N_JOINTS + k];
            r[k] = if rk.abs() > RESERVE_SNAP { rk } else { 0.0 };
            lambda[k] = -sol.z[k];
        }
        if !x
            .iter()
            .chain(r.iter())
            .chain(lambda.iter())
            .all(|v| v.is_finite())
        {
            return Err(SharingError::Clarabel("non-finite solution".into()));
        }
        let raw = ClarabelOutput {
            x,
            r,
            lambda,
            iterations: sol.iterations,
            polished: false,
        };
        if !self.polish {
            return Ok(raw);
        }
        // Active set from strict complementarity of the interior point:
        // a bound is active where its multiplier exceeds its slack.
        let (s, z) = (&sol.s, &sol.z);
        let mut state = [0i8; N_VARS];
        for i in 0..N_VARS {
            let (up, lo) = (N_JOINTS + i, N_JOINTS + N_VARS + i);
            if z[up] > s[up] {
                state[i] = 1;
            } else if z[lo] > s[lo] {
                state[i] = -1;
            }
        }
        let mut sign = [0.0; N_JOINTS];
        for (k, sk) in sign.iter_mut().enumerate() {
            let (rp, rm) = (
                N_JOINTS + 2 * N_VARS + k,
                N_JOINTS + 2 * N_VARS + N_JOINTS + k,
            );
            if s[rp] > z[rp] {
                *sk = 1.0;
            } else if s[rm] > z[rm] {
                *sk = -1.0;
            }
        }
        match polish(p, &mut state, &mut sign, &raw) {
            Some(polished) => Ok(polished),
            // A reduced-accuracy answer is only used once certified.
            None if status == SolverStatus::AlmostSolved => Err(SharingError::Clarabel(
                "status AlmostSolved and the polish could not certify".into(),
            )),
            None => Ok(raw),
        }
    }
}

/// Exact solution of the KKT system on clarabel's active set (as OSQP's
/// "polishing"), with up to [`POLISH_ROUNDS`] primal-dual active-set
/// corrections where the interior point left a near-degenerate bound
/// ambiguous; accepted only if the independent KKT checker certifies it.
fn polish(
    p: &ScaledProblem,
    state: &mut [i8; N_VARS],
    sign: &mut [f64; N_JOINTS],
    raw: &ClarabelOutput,
) -> Option<ClarabelOutput> {
    let mut l0 = raw.lambda;
    for round in 0..POLISH_ROUNDS {
        let (x, r, lam) = solve_on_active_set(p, state, sign, &l0)?;
        // Primal-dual active-set correction: a bound is released when its
        // multiplier has the wrong sign, a free variable is fixed when it
        // leaves its box, a reserve follows |λ_k| ≷ w1. Only violations above
        // the rounding of the terms count (hysteresis: a degenerate bound whose
        // multiplier is zero up to rounding keeps its state), so the answer
        // is accepted only once the active set is consistent in exact sign,
        // not merely within the (relative) certificate tolerance.
        // After FULL_ROUNDS simultaneous corrections (fast when clarabel's
        // guess is nearly right), only the largest violation is corrected
        // per round: simultaneous flips of near-degenerate muscles (tiny
        // h_i) can cycle.
        let eps = 8.0 * f64::EPSILON;
        let mut new_state = *state;
        let mut new_sign = *sign;
        let mut score = [0.0f64; N_VARS + N_JOINTS];
        let mut released = false;
        for i in 0..N_VARS {
            let c = &p.cols[i];
            let cl = c[0] * lam[0] + c[1] * lam[1] + c[2] * lam[2];
            let g = p.h[i] * x[i] - cl;
            let tol = eps
                * ((p.h[i] * x[i]).abs()
                    + c[0].abs() * lam[0].abs()
                    + c[1].abs() * lam[1].abs()
                    + c[2].abs() * lam[2].abs());
            let xtol = eps * (1.0 + x[i].abs());
            let (new, sc) = match state[i] {
                0 if x[i] > p.hi[i] + xtol => (1, x[i] - p.hi[i]),
                0 if x[i] < p.lo[i] - xtol => (-1, p.lo[i] - x[i]),
                -1 if g < -tol => (0, -g / p.h[i]),
                1 if g > tol => (0, g / p.h[i]),
                s => (s, 0.0),
            };
            released |= state[i] != 0 && new == 0;
            new_state[i] = new;
            score[i] = sc;
        }
        for k in 0..N_JOINTS {
            let (m, tol) = (lam[k].abs(), eps * p.w1);
            // Muscles and orthosis first: while bounds are being released a
            // reserve is not switched on (a row that only fixed variables
            // touch has its multiplier set by the proximal term, large and of
            // the right sign for releasing a bound, but not a reason to
            // carry the torque by the reserve — cycling otherwise).
            new_sign[k] = if m > p.w1 + tol && (sign[k] != 0.0 || !released) {
                lam[k].signum()
            } else if m < p.w1 - tol {
                0.0
            } else {
                sign[k]
            };
            if new_sign[k] != sign[k] {
                score[N_VARS + k] = (m - p.w1).abs() / (2.0 * p.w2);
            }
        }
        let changed = new_state != *state || new_sign != *sign;
        if round < FULL_ROUNDS {
            *state = new_state;
            *sign = new_sign;
        } else if changed {
            let mut best = 0;
            for m in 1..score.len() {
                if score[m] > score[best] {
                    best = m;
                }
            }
            if best < N_VARS {
                state[best] = new_state[best];
            } else {
                sign[best - N_VARS] = new_sign[best - N_VARS];
            }
        }
        if changed {
            l0 = lam;
            continue;
        }
        let mut x = x;
        for i in 0..N_VARS {
            x[i] = x[i].clamp(p.lo[i], p.hi[i]);
        }
        let cert = kkt::check(p, &x, &r, Some(lam), 1e-12);
        return if cert.holds(POLISH_TOL) {
            Some(ClarabelOutput {
                x,
                r,
                lambda: cert.multipliers,
                iterations: raw.iterations,
                polished: true,
            })
        } else {
            None
        };
    }
    None
}

type Reduced = ([f64; N_VARS], [f64; N_JOINTS], [f64; N_JOINTS]);

fn solve_on_active_set(
    p: &ScaledProblem,
    state: &[i8; N_VARS],
    sign: &[f64; N_JOINTS],
    l0: &[f64; N_JOINTS],
) -> Option<Reduced> {
    use nalgebra::{Matrix3, Vector3};
    let mut m = Matrix3::<f64>::zeros();
    let mut rhs = Vector3::from(p.b);
    let mut xf = [0.0; N_VARS];
    for i in 0..N_VARS {
        let c = Vector3::from(p.cols[i]);
        match state[i] {
            0 => m += c * c.transpose() / p.h[i],
            s => {
                xf[i] = if s > 0 { p.hi[i] } else { p.lo[i] };
                rhs -= c * xf[i];
            }
        }
    }
    for k in 0..N_JOINTS {
        if sign[k] != 0.0 {
            m[(k, k)] += 1.0 / (2.0 * p.w2);
            rhs[k] += sign[k] * p.w1 / (2.0 * p.w2);
        }
    }
    // Directions the active set leaves free keep the previous multipliers.
    let delta = 1e-14 * (m.trace() + 1.0 / (2.0 * p.w2));
    let l0 = Vector3::from(*l0);
    let ch = (m + Matrix3::identity() * delta).cholesky()?;
    let lam = ch.solve(&(rhs + l0 * delta));
    let mut lam = [lam[0], lam[1], lam[2]];
    // Iterative refinement of λ on the fixed active set: the residual of the
    // equalities is evaluated from the primal point that λ gives, so the
    // rounding of the (ill-conditioned: tiny h_i) 3×3 solve is corrected
    // until the residual stops decreasing.
    let primal = |lam: &[f64; N_JOINTS]| {
        let mut x = xf;
        for i in 0..N_VARS {
            if state[i] == 0 {
                let c = &p.cols[i];
                x[i] = (c[0] * lam[0] + c[1] * lam[1] + c[2] * lam[2]) / p.h[i];
            }
        }
        let t = p.torque_of(&x);
        let mut g = Vector3::zeros();
        for k in 0..N_JOINTS {
            let rk = if sign[k] != 0.0 {
                sign[k] * (sign[k] * lam[k] - p.w1) / (2.0 * p.w2)
            } else {
                0.0
            };
            g[k] = p.b[k] - t[k] - rk;
        }
        (x, g)
    };
    let (mut x, mut g) = primal(&lam);
    for _ in 0..REFINE_ROUNDS {
        let dl = ch.solve(&g);
        let next = [lam[0] + dl[0], lam[1] + dl[1], lam[2] + dl[2]];
        let (xn, gn) = primal(&next);
        // (A NaN residual also stops the refinement.)
        if gn.amax().partial_cmp(&g.amax()) != Some(std::cmp::Ordering::Less) {
            break;
        }
        (lam, x, g) = (next, xn, gn);
    }
    // One primal refinement of the free variables (see the structured solver).
    let dl = ch.solve(&g);
    for i in 0..N_VARS {
        if state[i] == 0 {
            let c = &p.cols[i];
            x[i] += (c[0] * dl[0] + c[1] * dl[1] + c[2] * dl[2]) / p.h[i];
        }
    }
    let t = p.torque_of(&x);
    let mut r = [0.0; N_JOINTS];
    for k in 0..N_JOINTS {
        if sign[k] != 0.0 {
            r[k] = p.b[k] - t[k];
        }
    }
    Some((x, r, lam))
}

fn q_of(p: &ScaledProblem) -> Vec<f64> {
    let mut q = vec![0.0; N];
    for (i, v) in q.iter_mut().enumerate().take(N_VARS) {
        // A variable that enters no constraint is 0 at the optimum; a unit
        // linear cost pushing it onto its lower bound 0 (muscles) does not
        // change the solution but gives the interior-point method a
        // non-degenerate bound multiplier. (Orthosis axes with T* = 0 sit at
        // o = 0 inside their symmetric box and need nothing.)
        if i < N_MUSCLES && p.cols[i].iter().all(|&c| c == 0.0) {
            *v = 1.0;
        }
    }
    for v in q.iter_mut().skip(N_VARS) {
        *v = p.w1;
    }
    q
}

fn fill(
    p: &ScaledProblem,
    eq_index: &[(usize, usize, usize)],
    p_val: &mut [f64],
    a_val: &mut [f64],
    b_val: &mut [f64],
) {
    p_val[..N_VARS].copy_from_slice(&p.h);
    for v in p_val.iter_mut().skip(N_VARS) {
        *v = 2.0 * p.w2;
    }
    // Bound and reserve entries, then the equality entries.
    let mut idx = 0;
    for i in 0..N_VARS {
        for k in 0..N_JOINTS {
            if structural(i, k) {
                idx += 1;
            }
        }
        a_val[idx] = 1.0;
        a_val[idx + 1] = -1.0;
        idx += 2;
    }
    for m in 0..2 * N_JOINTS {
        idx += 1;
        a_val[idx - 1] = if m < N_JOINTS { 1.0 } else { -1.0 };
        a_val[idx] = -1.0;
        idx += 1;
    }
    for &(i, k, at) in eq_index {
        a_val[at] = p.cols[i][k];
    }
    b_val[..N_JOINTS].copy_from_slice(&p.b);
    for i in 0..N_VARS {
        b_val[N_JOINTS + i] = p.hi[i];
        b_val[N_JOINTS + N_VARS + i] = -p.lo[i];
    }
}
