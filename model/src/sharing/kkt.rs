//! Independent KKT checker for the scaled load-sharing QP.
//!
//! Given only a primal point `(x, r)` (and optionally a multiplier guess used
//! solely for directions the primal point leaves undetermined), it recovers
//! the equality multipliers `λ` from the stationarity conditions of the free
//! variables and of the non-zero reserves, the bound multipliers from the
//! stationarity residuals of the variables at their bounds, and reports the
//! violation of every KKT condition (scaled units, see [`super::problem`]):
//!
//! * primal feasibility: `C x + r = b` and `lo ≤ x ≤ hi`;
//! * stationarity: `h_i x_i = C_iᵀλ` for free `x_i`, `λ_k = φ'(r_k)` for `r_k ≠ 0`;
//! * dual feasibility: `g_i = h_i x_i − C_iᵀλ ≥ 0` at a lower bound, `≤ 0` at an
//!   upper bound, `|λ_k| ≤ w1` for `r_k = 0`;
//! * complementarity: `|g_i| · dist(x_i, bound)` for variables taken as active.
//!
//! Stationarity and sign residuals `g_i` are reported relative to
//! `1 + ‖C_i‖₁‖λ‖∞` (multipliers reach the reserve penalty `w1` when reserves
//! are active), reserve residuals relative to `max(w1, 1)`.

use super::problem::{ScaledProblem, N_JOINTS, N_VARS};
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Result of a KKT check (all values in scaled units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KktCertificate {
    /// `max_k |b_k − (C x)_k − r_k|`.
    pub equality: f64,
    /// Largest bound violation.
    pub bounds: f64,
    /// Largest stationarity residual.
    pub stationarity: f64,
    /// Largest dual-feasibility (multiplier sign) violation.
    pub dual_feasibility: f64,
    /// Largest complementarity product.
    pub complementarity: f64,
    /// Maximum of all of the above.
    pub max_violation: f64,
    /// Recovered equality multipliers.
    pub multipliers: [f64; N_JOINTS],
    /// Rank of the stationarity system that determined `λ` (3 = unique).
    pub rank: usize,
}

impl KktCertificate {
    /// `true` when every violation is at most `tol`.
    pub fn holds(&self, tol: f64) -> bool {
        self.max_violation <= tol
    }
}

/// Checks the KKT conditions of `p` at `(x, r)`.
///
/// `active_tol` is the distance to a bound (and the reserve magnitude) below
/// which a variable is taken as active (zero reserve). `hint` fills only the
/// directions of `λ` that the free variables do not determine.
pub fn check(
    p: &ScaledProblem,
    x: &[f64; N_VARS],
    r: &[f64; N_JOINTS],
    hint: Option<[f64; N_JOINTS]>,
    active_tol: f64,
) -> KktCertificate {
    // Classification.
    let mut state = [0i8; N_VARS]; // -1 lower, 0 free, 1 upper
    for i in 0..N_VARS {
        if x[i] - p.lo[i] <= active_tol {
            state[i] = -1;
        } else if p.hi[i] - x[i] <= active_tol {
            state[i] = 1;
        }
    }
    let mut known = [false; N_JOINTS];
    let mut known_val = [0.0; N_JOINTS];
    for k in 0..N_JOINTS {
        if r[k].abs() > active_tol {
            known[k] = true;
            known_val[k] = r[k].signum() * (p.w1 + 2.0 * p.w2 * r[k].abs());
        }
    }

    // Least-squares recovery of the unknown components of λ.
    let mut n = Matrix3::<f64>::zeros();
    let mut rhs = Vector3::<f64>::zeros();
    for i in 0..N_VARS {
        if state[i] != 0 {
            continue;
        }
        let c = &p.cols[i];
        let mut target = p.h[i] * x[i];
        for k in 0..N_JOINTS {
            if known[k] {
                target -= c[k] * known_val[k];
            }
        }
        for a in 0..N_JOINTS {
            if known[a] {
                continue;
            }
            rhs[a] += c[a] * target;
            for b in 0..N_JOINTS {
                if !known[b] {
                    n[(a, b)] += c[a] * c[b];
                }
            }
        }
    }
    for k in 0..N_JOINTS {
        if known[k] {
            n[(k, k)] = 1.0;
            rhs[k] = known_val[k];
        }
    }
    let scale = n.trace().max(f64::MIN_POSITIVE);
    let guess = Vector3::from(hint.unwrap_or([0.0; N_JOINTS]));
    let (lam, rank) = match n.cholesky() {
        Some(ch) if min_pivot_ok(&ch.l(), scale) => (ch.solve(&rhs), 3),
        _ => {
            let thr = 1e-12 * scale;
            let mut l = Vector3::zeros();
            let mut rank = 0;
            // Bounded iterations: on non-finite data the decomposition would not end (the
            // multipliers are then NaN, and the certificate fails).
            match SymmetricEigen::try_new(n, f64::EPSILON, 1000) {
                Some(eig) => {
                    for m in 0..N_JOINTS {
                        let v = eig.eigenvectors.column(m).into_owned();
                        let e = eig.eigenvalues[m];
                        if e > thr {
                            rank += 1;
                            l += v * (v.dot(&rhs) / e);
                        } else {
                            l += v * v.dot(&guess);
                        }
                    }
                }
                None => l = Vector3::repeat(f64::NAN),
            }
            (l, rank)
        }
    };
    let lam = [lam[0], lam[1], lam[2]];

    // Violations.
    let t = p.torque_of(x);
    let mut equality = 0.0f64;
    for k in 0..N_JOINTS {
        equality = equality.max((p.b[k] - t[k] - r[k]).abs());
    }
    let lnorm = lam[0].abs().max(lam[1].abs()).max(lam[2].abs());
    let mut bounds = 0.0f64;
    let mut stationarity = 0.0f64;
    let mut dual = 0.0f64;
    let mut compl = 0.0f64;
    for i in 0..N_VARS {
        bounds = bounds.max(p.lo[i] - x[i]).max(x[i] - p.hi[i]);
        let c = &p.cols[i];
        // Residuals relative to the size of the terms (multipliers can be
        // as large as the reserve penalty).
        let scale = 1.0 + (c[0].abs() + c[1].abs() + c[2].abs()) * lnorm;
        let g = (p.h[i] * x[i] - (c[0] * lam[0] + c[1] * lam[1] + c[2] * lam[2])) / scale;
        match state[i] {
            0 => stationarity = stationarity.max(g.abs()),
            -1 => {
                dual = dual.max(-g);
                compl = compl.max(g.abs() * (x[i] - p.lo[i]).abs());
            }
            _ => {
                dual = dual.max(g);
                compl = compl.max(g.abs() * (p.hi[i] - x[i]).abs());
            }
        }
    }
    for k in 0..N_JOINTS {
        if known[k] {
            stationarity = stationarity.max((lam[k] - known_val[k]).abs() / p.w1.max(1.0));
        } else {
            dual = dual.max((lam[k].abs() - p.w1) / p.w1.max(1.0));
            compl = compl.max(r[k].abs() * (p.w1 - lam[k].abs()).abs());
        }
    }
    let max_violation = equality
        .max(bounds)
        .max(stationarity)
        .max(dual)
        .max(compl)
        .max(0.0);
    let max_violation = if max_violation.is_finite() {
        max_violation
    } else {
        f64::INFINITY
    };
    KktCertificate {
        equality,
        bounds: bounds.max(0.0),
        stationarity,
        dual_feasibility: dual.max(0.0),
        complementarity: compl,
        max_violation,
        multipliers: lam,
        rank,
    }
}

fn min_pivot_ok(l: &Matrix3<f64>, scale: f64) -> bool {
    (0..N_JOINTS).all(|m| {
        let d = l[(m, m)];
        d * d > 1e-12 * scale
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sharing::problem::{SharingProblem, SharingWeights};

    fn frame() -> SharingProblem {
        SharingProblem {
            max_force: [1500.0, 240.0, 3000.0, 600.0, 1400.0, 600.0, 500.0, 800.0],
            fibre_velocity: [0.2, -0.1, 0.3, 0.0, -0.4, 0.1, 0.2, -0.3],
            joint_velocity: [1.0, -2.0, 0.5],
            torque: [10.0, -5.0, -20.0],
            orthosis_max_torque: [100.0; 3],
        }
    }

    #[test]
    fn rejects_infeasible_point() {
        let p = ScaledProblem::new(&frame(), &SharingWeights::default()).unwrap_or_else(|e| {
            panic!("{e}");
        });
        let x = [0.0; N_VARS];
        let cert = check(&p, &x, &[0.0; 3], None, 1e-12);
        assert!(cert.equality > 0.01);
        assert!(!cert.holds(1e-6));
    }

    #[test]
    fn rejects_non_stationary_point() {
        let p = ScaledProblem::new(&frame(), &SharingWeights::default()).unwrap_or_else(|e| {
            panic!("{e}");
        });
        // Orthosis alone meets the demand: feasible, but not optimal.
        let mut x = [0.0; N_VARS];
        for k in 0..3 {
            x[8 + k] = p.b[k] / p.cols[8 + k][k];
        }
        let cert = check(&p, &x, &[0.0; 3], None, 1e-12);
        assert!(cert.equality < 1e-14);
        assert!(cert.max_violation > 1e-6, "{cert:?}");
    }
}
