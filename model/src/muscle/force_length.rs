//! Contractile-element force–length relation, SPEC §5 (gait2d's Gaussian):
//! f_iso = exp(−((l_ce/l_ce,opt − 1)/width)²).

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceLength {
    /// l_ce,opt in m.
    pub l_opt: f64,
    /// Gaussian width (dimensionless).
    pub width: f64,
}

impl ForceLength {
    /// f_iso(l_ce) ∈ (0, 1], 1 at the optimal length.
    pub fn f_iso(&self, l_ce: f64) -> f64 {
        self.value_and_derivative(l_ce).0
    }

    /// df_iso/dl_ce in 1/m.
    pub fn derivative(&self, l_ce: f64) -> f64 {
        self.value_and_derivative(l_ce).1
    }

    /// (f_iso, df_iso/dl_ce) with one exponential (the Newton solves need both at every
    /// iterate). x = (l_ce − l_opt)·(1/(l_opt w)): in a solve loop the reciprocal is loop
    /// invariant, so no division remains on the iteration's critical path.
    #[inline]
    pub fn value_and_derivative(&self, l_ce: f64) -> (f64, f64) {
        let inv_scale = 1.0 / (self.l_opt * self.width);
        let x = (l_ce - self.l_opt) * inv_scale;
        let f = (-x * x).exp();
        (f, -2.0 * x * inv_scale * f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_and_width() {
        let fl = ForceLength {
            l_opt: 0.1,
            width: 0.5,
        };
        assert_eq!(fl.f_iso(0.1), 1.0);
        assert!((fl.f_iso(0.15) - (-1.0f64).exp()).abs() < 1e-12);
        let h = 1e-7;
        let numeric = (fl.f_iso(0.12 + h) - fl.f_iso(0.12 - h)) / (2.0 * h);
        assert!((numeric - fl.derivative(0.12)).abs() < 1e-6);
    }
}
