//! Structured exact solver: dual semismooth Newton with exact line search.
//!
//! For the scaled problem (see [`super::problem`]) the Lagrangian separates, so
//! for equality multipliers `λ ∈ R^3` the primal minimizer is explicit:
//!
//! ```text
//! x_i(λ) = clamp(C_iᵀλ / h_i, lo_i, hi_i)
//! r_k(λ) = sign(λ_k) (|λ_k| − w1)₊ / (2 w2)
//! ```
//!
//! and the dual `g(λ) = λᵀb + Σ_i min_box(½h_i x² − C_iᵀλ x) − Σ_k (|λ_k| − w1)₊²/(4w2)`
//! is concave, C¹ and piecewise quadratic with gradient `∇g = b − C x(λ) − r(λ)`.
//! It is maximized by generalized Newton steps `M d = ∇g`,
//! `M = Σ_{free i} C_i C_iᵀ/h_i + diag(1[|λ_k| > w1]/(2w2))` (a tiny proximal
//! term keeps `M` invertible when the free set does not span R^3), each followed
//! by an *exact* line search along `d` (the directional derivative is piecewise
//! linear with at most 28 breakpoints). Once the active set is right the full
//! Newton step is exact, so the method terminates finitely up to rounding.
//! Every answer is then certified by the independent checker in
//! [`super::kkt`]; if that fails the caller gets
//! [`SharingError::CannotCertify`] and falls back to clarabel.

use serde::{Deserialize, Serialize};

use super::kkt::{self, KktCertificate};
use super::problem::{ScaledProblem, SharingError, N_JOINTS, N_VARS};

/// Settings of the structured solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StructuredSolver {
    /// Newton iteration limit.
    pub max_iter: u32,
    /// Largest KKT violation accepted as certified (scaled units).
    pub certify_tol: f64,
}

impl Default for StructuredSolver {
    fn default() -> Self {
        Self {
            max_iter: 50,
            certify_tol: 1e-9,
        }
    }
}

/// Raw (scaled) answer of the structured solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StructuredOutput {
    /// Bounded variables `(a, o)`.
    pub x: [f64; N_VARS],
    /// Reserves (scaled).
    pub r: [f64; N_JOINTS],
    /// Dual iterate at termination.
    pub lambda: [f64; N_JOINTS],
    /// Newton iterations.
    pub iterations: u32,
    /// Independent KKT certificate.
    pub certificate: KktCertificate,
}

struct DualPoint {
    x: [f64; N_VARS],
    free: [bool; N_VARS],
    r: [f64; N_JOINTS],
    active: [bool; N_JOINTS],
    grad: [f64; N_JOINTS],
}

fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm_inf(a: &[f64; 3]) -> f64 {
    a[0].abs().max(a[1].abs()).max(a[2].abs())
}

fn soft(l: f64, w1: f64, w2: f64) -> f64 {
    let m = l.abs() - w1;
    if m > 0.0 {
        l.signum() * m / (2.0 * w2)
    } else {
        0.0
    }
}

fn evaluate(p: &ScaledProblem, lam: &[f64; N_JOINTS]) -> DualPoint {
    let mut x = [0.0; N_VARS];
    let mut free = [false; N_VARS];
    let mut grad = p.b;
    for i in 0..N_VARS {
        let c = &p.cols[i];
        let z = dot3(c, lam) / p.h[i];
        let xi = if z <= p.lo[i] {
            p.lo[i]
        } else if z >= p.hi[i] {
            p.hi[i]
        } else {
            free[i] = true;
            z
        };
        x[i] = xi;
        for k in 0..N_JOINTS {
            grad[k] -= c[k] * xi;
        }
    }
    let mut r = [0.0; N_JOINTS];
    let mut active = [false; N_JOINTS];
    for k in 0..N_JOINTS {
        r[k] = soft(lam[k], p.w1, p.w2);
        active[k] = lam[k].abs() > p.w1;
        grad[k] -= r[k];
    }
    DualPoint {
        x,
        free,
        r,
        active,
        grad,
    }
}

/// Solves the symmetric positive-definite 3×3 system `(m + μI) y = rhs` by LDLᵀ.
fn solve3(m: &[[f64; 3]; 3], mu: f64, rhs: &[f64; 3]) -> Option<[f64; 3]> {
    let a00 = m[0][0] + mu;
    if a00 <= 0.0 {
        return None;
    }
    let l10 = m[1][0] / a00;
    let l20 = m[2][0] / a00;
    let d1 = m[1][1] + mu - l10 * m[1][0];
    if d1 <= 0.0 {
        return None;
    }
    let l21 = (m[2][1] - l20 * m[1][0]) / d1;
    let d2 = m[2][2] + mu - l20 * m[2][0] - l21 * l21 * d1;
    if d2 <= 0.0 {
        return None;
    }
    let y0 = rhs[0];
    let y1 = rhs[1] - l10 * y0;
    let y2 = rhs[2] - l20 * y0 - l21 * y1;
    let x2 = y2 / d2;
    let x1 = y1 / d1 - l21 * x2;
    let x0 = y0 / a00 - l10 * x1 - l20 * x2;
    let out = [x0, x1, x2];
    if out.iter().all(|v| v.is_finite()) {
        Some(out)
    } else {
        None
    }
}

fn newton_matrix(
    p: &ScaledProblem,
    free: &[bool; N_VARS],
    active: &[bool; N_JOINTS],
) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for i in 0..N_VARS {
        if !free[i] {
            continue;
        }
        let c = &p.cols[i];
        let w = 1.0 / p.h[i];
        for a in 0..3 {
            let ca = c[a] * w;
            for b in 0..=a {
                m[a][b] += ca * c[b];
            }
        }
    }
    for k in 0..3 {
        if active[k] {
            m[k][k] += 1.0 / (2.0 * p.w2);
        }
    }
    m[0][1] = m[1][0];
    m[0][2] = m[2][0];
    m[1][2] = m[2][1];
    m
}

/// Newton direction `(M + μI)⁻¹ ∇g` with a tiny proximal `μ`, relative to
/// `tr M` and to the reserve curvature `1/(2 w2)` (so that an all-clamped
/// frame, `M = 0`, still gets the finite ascent direction `∇g/μ`).
fn newton_direction(m: &[[f64; 3]; 3], grad: &[f64; 3], w2: f64) -> Option<[f64; 3]> {
    let tr = m[0][0] + m[1][1] + m[2][2];
    let base = tr + 1.0 / (2.0 * w2);
    let mut mu = 1e-13 * base;
    for _ in 0..8 {
        if let Some(d) = solve3(m, mu, grad) {
            return Some(d);
        }
        mu *= 1e3;
    }
    None
}

/// Directional derivative of the dual along `d` at step `t`.
fn dir_deriv(p: &ScaledProblem, lam: &[f64; 3], d: &[f64; 3], t: f64, cd: &[f64; N_VARS]) -> f64 {
    let mut f = dot3(d, &p.b);
    for i in 0..N_VARS {
        if cd[i] == 0.0 {
            continue;
        }
        let c = &p.cols[i];
        let z = (dot3(c, lam) + t * cd[i]) / p.h[i];
        f -= cd[i] * z.clamp(p.lo[i], p.hi[i]);
    }
    for k in 0..N_JOINTS {
        if d[k] != 0.0 {
            f -= d[k] * soft(lam[k] + t * d[k], p.w1, p.w2);
        }
    }
    f
}

/// Exact maximization of the concave piecewise-quadratic dual along `d`.
fn line_search(p: &ScaledProblem, lam: &[f64; 3], d: &[f64; 3], f0: f64) -> Option<f64> {
    let mut cd = [0.0; N_VARS];
    let mut bp = [0.0f64; 2 * N_VARS + 2 * N_JOINTS];
    let mut n = 0;
    for i in 0..N_VARS {
        cd[i] = dot3(&p.cols[i], d);
        if cd[i] != 0.0 {
            let z = dot3(&p.cols[i], lam) / p.h[i];
            let s = cd[i] / p.h[i];
            for bound in [p.lo[i], p.hi[i]] {
                let t = (bound - z) / s;
                if t > 0.0 && t.is_finite() {
                    bp[n] = t;
                    n += 1;
                }
            }
        }
    }
    for k in 0..N_JOINTS {
        if d[k] != 0.0 {
            for w in [p.w1, -p.w1] {
                let t = (w - lam[k]) / d[k];
                if t > 0.0 && t.is_finite() {
                    bp[n] = t;
                    n += 1;
                }
            }
        }
    }
    let bp = &mut bp[..n];
    let (mut t_prev, mut f_prev) = (0.0, f0);
    // The breakpoints in increasing order, taken one at a time: the root usually lies
    // within the first few, so a full sort of up to 28 would be mostly wasted.
    for k in 0..n {
        let mut m = k;
        for j in k + 1..n {
            if bp[j] < bp[m] {
                m = j;
            }
        }
        bp.swap(k, m);
        let t = bp[k];
        if t <= t_prev {
            continue;
        }
        let f = dir_deriv(p, lam, d, t, &cd);
        if f <= 0.0 {
            let denom = f_prev - f;
            return Some(if denom > 0.0 {
                t_prev + f_prev * (t - t_prev) / denom
            } else {
                t
            });
        }
        t_prev = t;
        f_prev = f;
    }
    // Last (unbounded) piece is linear in t.
    let delta = t_prev.max(1.0);
    let f = dir_deriv(p, lam, d, t_prev + delta, &cd);
    let slope = (f - f_prev) / delta;
    if slope < 0.0 && slope.is_finite() {
        Some(t_prev - f_prev / slope)
    } else {
        None
    }
}

/// Relative rounding floor 1e-13 (1 + |b_k| + Σ_i |C_ik x_i| + |r_k|) of the dual
/// gradient's component `k` at `pt`.
fn row_tolerance(p: &ScaledProblem, pt: &DualPoint, k: usize) -> f64 {
    let terms = (0..N_VARS)
        .map(|i| (p.cols[i][k] * pt.x[i]).abs())
        .sum::<f64>();
    1e-13 * (1.0 + p.b[k].abs() + terms + pt.r[k].abs())
}

/// Unconstrained-dual starting point: all variables free, no reserves.
pub fn cold_start(p: &ScaledProblem) -> [f64; N_JOINTS] {
    let m = newton_matrix(p, &[true; N_VARS], &[false; N_JOINTS]);
    newton_direction(&m, &p.b, p.w2).unwrap_or([0.0; N_JOINTS])
}

impl StructuredSolver {
    /// Solves and certifies one scaled frame, starting from `warm` (or a cold
    /// start). Returns [`SharingError::CannotCertify`] when the KKT check fails.
    pub fn solve(
        &self,
        p: &ScaledProblem,
        warm: Option<[f64; N_JOINTS]>,
    ) -> Result<StructuredOutput, SharingError> {
        let mut lam = match warm {
            Some(l) if l.iter().all(|v| v.is_finite()) => l,
            _ => cold_start(p),
        };
        let mut pt = evaluate(p, &lam);
        let mut iterations = 0;
        while iterations < self.max_iter {
            let gnorm = norm_inf(&pt.grad);
            let m = newton_matrix(p, &pt.free, &pt.active);
            // Rounding floor of each gradient component, row by row: the terms
            // of b_k − (C x)_k − r_k, and free variables amplifying the
            // rounding of λ by ‖C_i‖²/h_i, i.e. by |M| |λ|. Per row, not
            // relative to ‖b‖∞: a huge demand at one joint (a knee driven far
            // past its range, 10¹² N·m) must not hide a real residual at another.
            let converged = (0..N_JOINTS).all(|k| {
                let ml = (0..N_JOINTS).map(|j| (m[k][j] * lam[j]).abs()).sum::<f64>();
                pt.grad[k].abs() <= row_tolerance(p, &pt, k) + 16.0 * f64::EPSILON * ml
            });
            if converged {
                break;
            }
            let Some(d) = newton_direction(&m, &pt.grad, p.w2) else {
                break;
            };
            let f0 = dot3(&d, &pt.grad);
            if f0 <= 0.0 || !f0.is_finite() {
                break;
            }
            let Some(t) = line_search(p, &lam, &d, f0) else {
                break;
            };
            let mut next = lam;
            for k in 0..N_JOINTS {
                next[k] += t * d[k];
            }
            iterations += 1;
            if next == lam {
                break;
            }
            lam = next;
            let new = evaluate(p, &lam);
            // Finite termination: a full Newton step that kept the active
            // set is exact up to rounding; once such steps stop reducing the
            // gradient (iterative refinement has reached the rounding floor)
            // there is nothing left to gain.
            let same = new.free == pt.free && new.active == pt.active;
            let stalled = norm_inf(&new.grad) > 0.25 * gnorm;
            pt = new;
            if same && stalled && (t - 1.0).abs() <= 1e-6 {
                break;
            }
        }
        // Primal refinement on the final active set. Representing the free
        // variables through λ amplifies λ's rounding by ‖C_i‖/h_i (a free
        // muscle at zero velocity has tiny h); correcting them directly,
        // δx_F = H_F⁻¹ C_Fᵀ M⁻¹ (b − C x − r), restores the equalities to
        // rounding while stationarity stays satisfied relative to |λ|.
        let mut x = pt.x;
        let mut res = pt.r;
        let m = newton_matrix(p, &pt.free, &pt.active);
        for _ in 0..2 {
            let t = p.torque_of(&x);
            let mut g = [0.0; N_JOINTS];
            for k in 0..N_JOINTS {
                g[k] = p.b[k] - t[k] - res[k];
            }
            let Some(dl) = newton_direction(&m, &g, p.w2) else {
                break;
            };
            for i in 0..N_VARS {
                if pt.free[i] {
                    x[i] = (x[i] + dot3(&p.cols[i], &dl) / p.h[i]).clamp(p.lo[i], p.hi[i]);
                }
            }
            for k in 0..N_JOINTS {
                if pt.active[k] {
                    res[k] += dl[k] / (2.0 * p.w2);
                }
            }
        }
        // Reserves: exactly zero unless active; when active they take exactly
        // what the bounded variables leave.
        let t = p.torque_of(&x);
        let mut r = [0.0; N_JOINTS];
        for k in 0..N_JOINTS {
            if pt.active[k] {
                r[k] = p.b[k] - t[k];
            }
        }
        let certificate = kkt::check(p, &x, &r, Some(lam), 1e-12);
        if certificate.holds(self.certify_tol) {
            Ok(StructuredOutput {
                x,
                r,
                lambda: lam,
                iterations,
                certificate,
            })
        } else {
            Err(SharingError::CannotCertify {
                max_violation: certificate.max_violation,
                iterations,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sharing::problem::{SharingProblem, SharingWeights};

    #[test]
    fn orthosis_only_is_exact() {
        let frame = SharingProblem {
            max_force: [0.0; 8],
            fibre_velocity: [0.0; 8],
            joint_velocity: [1.0, 0.0, -3.0],
            torque: [50.0, -150.0, 100.0],
            orthosis_max_torque: [100.0; 3],
        };
        let p = ScaledProblem::new(&frame, &SharingWeights::default())
            .unwrap_or_else(|e| panic!("{e}"));
        let out = StructuredSolver::default()
            .solve(&p, None)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(out.r[0], 0.0);
        assert!((out.x[8] - 0.5).abs() < 1e-14);
        assert_eq!(out.x[9], -1.0);
        assert!((out.r[1] + 0.5).abs() < 1e-15);
        assert_eq!(out.x[10], 1.0);
        assert_eq!(out.r[2], 0.0);
    }
}
