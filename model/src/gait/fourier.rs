//! Periodic Fourier series in the stride phase `s ∈ [0, 1)`.
//!
//! `q(s) = mean + Σ_{n=1..N} (cos[n-1]·cos(2πns) + sin[n-1]·sin(2πns))`.
//!
//! The coefficient slices are `Cow<'static, [f64]>` so that generated code can build `const`
//! values (`Cow::Borrowed`) while fitted series own their data.

use std::borrow::Cow;
use std::f64::consts::TAU;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::CoordinateSample;

/// x mod 1 in [0, 1] — the phase of x cycles — as x − ⌊x⌋: the same value as
/// `x.rem_euclid(1.0)` for every finite x (both round the exact x − ⌊x⌋ once; only at
/// non-positive integers the zero's sign differs), without its software `fmod` (a few percent
/// of a co-simulation step, where the reference is sampled about ten times).
#[inline]
pub fn wrap_phase(x: f64) -> f64 {
    x - x.floor()
}

/// A periodic series in the phase (period 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FourierSeries {
    pub mean: f64,
    pub cos: Cow<'static, [f64]>,
    pub sin: Cow<'static, [f64]>,
}

impl FourierSeries {
    /// Builds a series from owned coefficients; both slices must have the same length.
    pub fn new(mean: f64, cos: Vec<f64>, sin: Vec<f64>) -> Result<Self, String> {
        if cos.len() != sin.len() {
            return Err(format!(
                "cosine and sine coefficient counts differ ({} vs {})",
                cos.len(),
                sin.len()
            ));
        }
        if !mean.is_finite() || cos.iter().chain(&sin).any(|c| !c.is_finite()) {
            return Err("Fourier coefficients must be finite".to_string());
        }
        Ok(Self {
            mean,
            cos: Cow::Owned(cos),
            sin: Cow::Owned(sin),
        })
    }

    /// Number of harmonics N.
    pub fn harmonics(&self) -> usize {
        self.cos.len().min(self.sin.len())
    }

    /// Value, first and second derivative with respect to the phase `s`.
    ///
    /// One `sin_cos` call; the higher harmonics come from the angle-addition recurrence
    /// (this runs in the co-simulation hot loop). The rounding drift of the recurrence is a
    /// few ulp per harmonic, negligible for the ≤ 10 harmonics used here.
    #[inline]
    pub fn eval(&self, s: f64) -> (f64, f64, f64) {
        let (s1, c1) = (TAU * s).sin_cos();
        let (mut sn, mut cn) = (s1, c1);
        let (mut q, mut dq, mut ddq) = (self.mean, 0.0, 0.0);
        for (n, (a, b)) in self.cos.iter().zip(self.sin.iter()).enumerate() {
            let w = TAU * (n + 1) as f64;
            let in_phase = a * cn + b * sn;
            q += in_phase;
            dq += w * (b * cn - a * sn);
            ddq -= w * w * in_phase;
            // cos((n+1)θ + θ), sin((n+1)θ + θ)
            let c_next = cn * c1 - sn * s1;
            sn = sn * c1 + cn * s1;
            cn = c_next;
        }
        (q, dq, ddq)
    }

    /// θ, θ̇ and θ̈ in time at phase `s` of a cycle of 1/`inv_duration` seconds.
    #[inline]
    pub fn sample(&self, s: f64, inv_duration: f64) -> CoordinateSample {
        let (q, d, dd) = self.eval(s);
        CoordinateSample {
            q,
            dq: d * inv_duration,
            ddq: dd * inv_duration * inv_duration,
        }
    }

    /// Value only.
    #[inline]
    pub fn value(&self, s: f64) -> f64 {
        self.eval(s).0
    }

    /// RMS of the series about its mean over one period: sqrt(Σ(aₙ² + bₙ²)/2).
    pub fn rms_about_mean(&self) -> f64 {
        let sum: f64 = self
            .cos
            .iter()
            .zip(self.sin.iter())
            .map(|(a, b)| a * a + b * b)
            .sum();
        (0.5 * sum).sqrt()
    }

    /// Least-squares fit of `n_harmonics` harmonics (plus the mean) to samples at the given
    /// phases, solved by SVD of the design matrix (robust if the phases are clustered).
    pub fn fit(phase: &[f64], value: &[f64], n_harmonics: usize) -> Result<Self, String> {
        let m = phase.len();
        if value.len() != m {
            return Err(format!("fit: {} phases but {} values", m, value.len()));
        }
        let cols = 2 * n_harmonics + 1;
        if m < cols {
            return Err(format!(
                "fit: {n_harmonics} harmonics need at least {cols} samples, got {m}"
            ));
        }
        if phase.iter().chain(value).any(|v| !v.is_finite()) {
            return Err("fit: samples must be finite".to_string());
        }
        let a = DMatrix::from_fn(m, cols, |i, j| {
            if j == 0 {
                1.0
            } else {
                let n = j.div_ceil(2);
                let x = TAU * n as f64 * phase[i];
                if j % 2 == 1 {
                    x.cos()
                } else {
                    x.sin()
                }
            }
        });
        let b = DVector::from_column_slice(value);
        let svd = a.svd(true, true);
        let smax = svd.singular_values.max();
        let smin = svd.singular_values.min();
        // Also rejects NaN (the comparison is then false).
        if smin.is_nan() || smin <= 1e-10 * smax {
            return Err(format!(
                "fit: design matrix is rank deficient (singular values {smin:e}..{smax:e}); \
                 the phases do not resolve {n_harmonics} harmonics"
            ));
        }
        let x = svd
            .solve(&b, 0.0)
            .map_err(|e| format!("fit: least-squares solve failed: {e}"))?;
        let cos = (0..n_harmonics).map(|n| x[2 * n + 1]).collect();
        let sin = (0..n_harmonics).map(|n| x[2 * n + 2]).collect();
        Self::new(x[0], cos, sin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_phase_is_rem_euclid() {
        // Bit for bit, except the sign of zero at non-positive integers (-0 vs +0).
        let same = |v: f64| {
            let (a, b) = (wrap_phase(v), v.rem_euclid(1.0));
            a.to_bits() == b.to_bits() || (v <= 0.0 && v.fract() == 0.0 && a == b)
        };
        let mut checked = 0;
        let mut x = -7.3_f64;
        while x < 7.3 {
            assert!(same(x) && same(x.next_up()) && same(x.next_down()), "{x}");
            checked += 3;
            x += 0.000_731;
        }
        for v in [
            -3.0,
            -1e-20,
            -0.0,
            0.0,
            1e-300,
            0.987 * 3.0,
            1.0 - 1e-17,
            1e17 + 0.5,
        ] {
            assert!(same(v), "{v}");
        }
        assert!(checked > 50_000);
    }

    fn example() -> FourierSeries {
        FourierSeries::new(
            0.4,
            vec![0.3, -0.2, 0.05, 0.01, -0.004, 0.002],
            vec![-0.1, 0.15, -0.03, 0.02, 0.003, -0.001],
        )
        .unwrap()
    }

    fn direct(f: &FourierSeries, s: f64) -> (f64, f64, f64) {
        let mut out = (f.mean, 0.0, 0.0);
        for n in 0..f.harmonics() {
            let w = TAU * (n + 1) as f64;
            let (sn, cn) = (w * s).sin_cos();
            out.0 += f.cos[n] * cn + f.sin[n] * sn;
            out.1 += w * (f.sin[n] * cn - f.cos[n] * sn);
            out.2 -= w * w * (f.cos[n] * cn + f.sin[n] * sn);
        }
        out
    }

    #[test]
    fn recurrence_matches_direct_evaluation() {
        let f = example();
        for k in 0..=200 {
            let s = k as f64 / 200.0 - 0.3;
            let (a, b) = (f.eval(s), direct(&f, s));
            assert!((a.0 - b.0).abs() < 1e-13);
            assert!((a.1 - b.1).abs() < 1e-11);
            assert!((a.2 - b.2).abs() < 1e-9);
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let f = example();
        let h = 1e-5;
        for k in 0..50 {
            let s = k as f64 / 50.0;
            let (_, d, dd) = f.eval(s);
            let fd = (f.value(s + h) - f.value(s - h)) / (2.0 * h);
            let fdd = (f.value(s + h) - 2.0 * f.value(s) + f.value(s - h)) / (h * h);
            assert!((d - fd).abs() < 1e-6 * (1.0 + d.abs()));
            assert!((dd - fdd).abs() < 1e-3 * (1.0 + dd.abs()));
        }
    }

    #[test]
    fn fit_recovers_coefficients_and_rms() {
        let f = example();
        let phase: Vec<f64> = (0..69).map(|k| k as f64 / 69.0).collect();
        let value: Vec<f64> = phase.iter().map(|&s| f.value(s)).collect();
        let g = FourierSeries::fit(&phase, &value, 6).unwrap();
        assert!((g.mean - f.mean).abs() < 1e-12);
        for n in 0..6 {
            assert!((g.cos[n] - f.cos[n]).abs() < 1e-12);
            assert!((g.sin[n] - f.sin[n]).abs() < 1e-12);
        }
        // RMS about the mean from the samples equals the closed form.
        let rms = (value.iter().map(|v| (v - f.mean).powi(2)).sum::<f64>() / 69.0).sqrt();
        assert!((rms - f.rms_about_mean()).abs() < 1e-12);
    }

    #[test]
    fn fit_rejects_bad_input() {
        assert!(FourierSeries::fit(&[0.0, 0.5], &[1.0], 0).is_err());
        assert!(FourierSeries::fit(&[0.0, 0.5], &[1.0, 2.0], 3).is_err());
        // Repeated phase: cannot resolve any harmonic.
        assert!(FourierSeries::fit(&[0.2; 5], &[1.0; 5], 1).is_err());
        assert!(FourierSeries::new(0.0, vec![1.0], vec![]).is_err());
    }
}
