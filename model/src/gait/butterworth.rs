//! Zero-lag low-pass Butterworth filter (Winter's practice).
//!
//! A 2nd-order Butterworth section (bilinear transform with pre-warping) is run forward and
//! then backward over the record. The two passes cancel the phase lag and square the
//! magnitude response, giving a 4th-order zero-lag filter.
//!
//! **Cutoff correction.** Squaring the magnitude moves the −3 dB point of the combined filter
//! below the cutoff of the single section. Following Winter (Biomechanics and Motor Control
//! of Human Movement, §3.4.4) and Robertson & Dowling (2003), the single section is designed
//! with its warped cutoff divided by `C = (2^(1/2) − 1)^(1/4) ≈ 0.802`, so that the *combined*
//! forward–backward response is exactly −3 dB (|H|² = 1/√2 in amplitude) at the requested
//! cutoff. [`Butterworth2::lowpass`] applies the correction; [`Butterworth2::lowpass_single_pass`]
//! does not.
//!
//! **Edges.** Before each pass the record is extended at both ends by an odd reflection about
//! the end sample (`2·x₀ − x_k`), which continues the value and slope through the edge (as
//! in MATLAB/SciPy `filtfilt`), and the filter starts in its steady state for the first padded
//! value, so no start-up transient from an implicit zero reaches the data. The pad is three
//! cutoff periods long (or the record length − 1 if shorter).

use std::f64::consts::{PI, SQRT_2};

/// Winter's correction factor for a 2nd-order section applied twice.
pub fn double_pass_correction() -> f64 {
    (SQRT_2 - 1.0).powf(0.25)
}

/// Coefficients of one 2nd-order low-pass section,
/// `y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] − a1 y[n-1] − a2 y[n-2]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Butterworth2 {
    pub b: [f64; 3],
    pub a: [f64; 2],
    /// Requested cutoff (Hz) and sample rate (Hz), kept to size the edge padding.
    pub cutoff_hz: f64,
    pub sample_rate_hz: f64,
}

impl Butterworth2 {
    /// Section whose forward–backward application has its −3 dB point at `cutoff_hz`
    /// (Winter's correction applied).
    pub fn lowpass(cutoff_hz: f64, sample_rate_hz: f64) -> Result<Self, String> {
        Self::design(cutoff_hz, sample_rate_hz, double_pass_correction())
    }

    /// Section whose own (single-pass) −3 dB point is at `cutoff_hz`.
    pub fn lowpass_single_pass(cutoff_hz: f64, sample_rate_hz: f64) -> Result<Self, String> {
        Self::design(cutoff_hz, sample_rate_hz, 1.0)
    }

    fn design(cutoff_hz: f64, sample_rate_hz: f64, correction: f64) -> Result<Self, String> {
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(format!(
                "sample rate must be positive, got {sample_rate_hz}"
            ));
        }
        if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz) {
            return Err(format!(
                "cutoff {cutoff_hz} Hz must lie in (0, Nyquist = {} Hz)",
                0.5 * sample_rate_hz
            ));
        }
        // Pre-warped analogue cutoff; the correction is applied in the warped domain, where
        // the digital Butterworth magnitude is exactly 1 / sqrt(1 + (Ω/Ωc)^4).
        let k = (PI * cutoff_hz / sample_rate_hz).tan() / correction;
        let k2 = k * k;
        let norm = 1.0 + SQRT_2 * k + k2;
        let b0 = k2 / norm;
        Ok(Self {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k2 - 1.0) / norm, (1.0 - SQRT_2 * k + k2) / norm],
            cutoff_hz,
            sample_rate_hz,
        })
    }

    /// Single-pass amplitude response at frequency `f_hz`.
    pub fn gain(&self, f_hz: f64) -> f64 {
        let w = 2.0 * PI * f_hz / self.sample_rate_hz;
        // H(z) at z = e^{jw}: evaluate numerator and denominator as complex numbers.
        let (c1, s1) = (w.cos(), -w.sin());
        let (c2, s2) = ((2.0 * w).cos(), -(2.0 * w).sin());
        let nr = self.b[0] + self.b[1] * c1 + self.b[2] * c2;
        let ni = self.b[1] * s1 + self.b[2] * s2;
        let dr = 1.0 + self.a[0] * c1 + self.a[1] * c2;
        let di = self.a[0] * s1 + self.a[1] * s2;
        ((nr * nr + ni * ni) / (dr * dr + di * di)).sqrt()
    }

    /// One causal pass, starting in the DC steady state of the first sample (DC gain is 1,
    /// so all past inputs and outputs equal `x[0]`).
    fn pass(&self, x: &[f64]) -> Vec<f64> {
        let Some(&x0) = x.first() else {
            return Vec::new();
        };
        let (mut x1, mut x2, mut y1, mut y2) = (x0, x0, x0, x0);
        x.iter()
            .map(|&xn| {
                let yn = self.b[0] * xn + self.b[1] * x1 + self.b[2] * x2
                    - self.a[0] * y1
                    - self.a[1] * y2;
                x2 = x1;
                x1 = xn;
                y2 = y1;
                y1 = yn;
                yn
            })
            .collect()
    }

    /// Zero-lag (forward–backward) filtering with odd-reflection edge padding.
    pub fn filtfilt(&self, x: &[f64]) -> Result<Vec<f64>, String> {
        let n = x.len();
        if n < 2 {
            return Err(format!("need at least 2 samples to filter, got {n}"));
        }
        if let Some(bad) = x.iter().find(|v| !v.is_finite()) {
            return Err(format!("cannot filter non-finite sample {bad}"));
        }
        let periods = (self.sample_rate_hz / self.cutoff_hz).ceil() as usize;
        let pad = (3 * periods).min(n - 1);
        let (first, last) = (x[0], x[n - 1]);
        let mut ext = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|k| 2.0 * first - x[k]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|k| 2.0 * last - x[n - 1 - k]));

        let mut y = self.pass(&ext);
        y.reverse();
        let mut y = self.pass(&y);
        y.reverse();
        Ok(y[pad..pad + n].to_vec())
    }
}

/// Convenience: zero-lag 4th-order low-pass at `cutoff_hz` (Winter-corrected).
pub fn zero_lag_lowpass(
    x: &[f64],
    cutoff_hz: f64,
    sample_rate_hz: f64,
) -> Result<Vec<f64>, String> {
    Butterworth2::lowpass(cutoff_hz, sample_rate_hz)?.filtfilt(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FS: f64 = 69.9;

    fn sine(f: f64, n: usize, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|k| (2.0 * PI * f * k as f64 / FS + phase).sin())
            .collect()
    }

    #[test]
    fn dc_gain_is_one() {
        let f = Butterworth2::lowpass(6.0, FS).unwrap();
        assert!((f.gain(0.0) - 1.0).abs() < 1e-12);
        let y = f.filtfilt(&[3.25; 50]).unwrap();
        assert!(y.iter().all(|v| (v - 3.25).abs() < 1e-12));
        // A ramp passes unchanged too (odd reflection continues it); what is left is the
        // decayed start-up transient of the DC-initialised state at the far end of the pad.
        let ramp: Vec<f64> = (0..80).map(|k| 0.1 * k as f64 - 2.0).collect();
        let y = f.filtfilt(&ramp).unwrap();
        for (a, b) in y.iter().zip(&ramp) {
            assert!((a - b).abs() < 1e-7, "{a} vs {b}");
        }
    }

    #[test]
    fn combined_cutoff_is_minus_3db() {
        let f = Butterworth2::lowpass(6.0, FS).unwrap();
        assert!((f.gain(6.0).powi(2) - 0.5f64.sqrt()).abs() < 1e-12);
        let single = Butterworth2::lowpass_single_pass(6.0, FS).unwrap();
        assert!((single.gain(6.0) - 0.5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn attenuates_high_frequency() {
        let f = Butterworth2::lowpass(6.0, FS).unwrap();
        let y = f.filtfilt(&sine(20.0, 300, 0.3)).unwrap();
        let peak = y[50..250].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(peak < 0.05, "20 Hz amplitude after filtering: {peak}");
        assert!(f.gain(20.0).powi(2) < 0.05);
    }

    #[test]
    fn zero_phase_on_sinusoid() {
        let f = Butterworth2::lowpass(6.0, FS).unwrap();
        // 9 whole periods in the 200-sample window, so sin and cos are orthogonal there.
        let freq = 9.0 * FS / 200.0;
        let x = sine(freq, 400, 0.7);
        let y = f.filtfilt(&x).unwrap();
        let g = f.gain(freq).powi(2);
        // Project the interior of the output on sin/cos of the input phase: a lag would show
        // up as a quadrature component.
        let (mut s, mut c) = (0.0, 0.0);
        let range = 100..300;
        let m = range.len() as f64;
        for k in range {
            let ph = 2.0 * PI * freq * k as f64 / FS + 0.7;
            s += y[k] * ph.sin();
            c += y[k] * ph.cos();
        }
        let (s, c) = (2.0 * s / m, 2.0 * c / m);
        assert!(c.abs() < 1e-3, "quadrature component {c}");
        assert!((s - g).abs() < 2e-3, "in-phase amplitude {s} vs {g}");
        for k in 100..300 {
            assert!((y[k] - g * x[k]).abs() < 2e-3);
        }
    }

    #[test]
    fn rejects_bad_input() {
        assert!(Butterworth2::lowpass(40.0, FS).is_err());
        assert!(Butterworth2::lowpass(6.0, 0.0).is_err());
        let f = Butterworth2::lowpass(6.0, FS).unwrap();
        assert!(f.filtfilt(&[1.0]).is_err());
        assert!(f.filtfilt(&[1.0, f64::NAN, 2.0]).is_err());
    }
}
