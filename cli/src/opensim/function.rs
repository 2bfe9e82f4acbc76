//! The OpenSim functions a joint's transform axes use: `Constant`, `LinearFunction`,
//! `SimmSpline`, `NaturalCubicSpline`, `PolynomialFunction` and `MultiplierFunction`.

/// A function of one coordinate value.
#[derive(Debug, Clone, PartialEq)]
pub enum Function {
    Constant(f64),
    /// slope · x + intercept (OpenSim's `<coefficients> slope intercept`).
    Linear {
        slope: f64,
        intercept: f64,
    },
    Spline(CubicSpline),
    /// Coefficients from the highest power down (OpenSim's order).
    Polynomial(Vec<f64>),
    Multiplier(Box<Function>, f64),
}

impl Function {
    pub fn eval(&self, x: f64) -> f64 {
        match self {
            Function::Constant(c) => *c,
            Function::Linear { slope, intercept } => slope * x + intercept,
            Function::Spline(s) => s.eval(x),
            Function::Polynomial(c) => c.iter().fold(0.0, |acc, a| acc * x + a),
            Function::Multiplier(f, scale) => scale * f.eval(x),
        }
    }
}

/// End conditions of a [`CubicSpline`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SplineEnds {
    /// SIMM's (OpenSim `SimmSpline`): the third derivative at each end equals that of the
    /// cubic through the four end points (Forsythe, Malcolm & Moler's `spline`), so a cubic
    /// is reproduced exactly; two points: a line; three: zero end curvature terms.
    Simm,
    /// Zero second derivative at both ends (OpenSim `NaturalCubicSpline`).
    Natural,
}

/// A piecewise cubic y_i + b_i dx + c_i dx² + d_i dx³ on [x_i, x_{i+1}], extrapolated
/// linearly with the end slopes (as OpenSim's SimmSpline does).
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl CubicSpline {
    /// Needs ≥ 2 knots with strictly increasing x and as many y.
    pub fn new(x: Vec<f64>, y: Vec<f64>, ends: SplineEnds) -> Result<Self, String> {
        let n = x.len();
        if n < 2 || y.len() != n {
            return Err(format!(
                "a spline needs at least 2 points and as many y as x (got {} x, {} y)",
                n,
                y.len()
            ));
        }
        if x.windows(2).any(|w| w[1] <= w[0]) || x.iter().chain(&y).any(|v| !v.is_finite()) {
            return Err("spline x values must be finite and strictly increasing".into());
        }
        let (mut b, mut c, mut d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        if n == 2 {
            let s = (y[1] - y[0]) / (x[1] - x[0]);
            b = vec![s, s];
            return Ok(CubicSpline { x, y, b, c, d });
        }
        let nm1 = n - 1;
        match ends {
            SplineEnds::Simm => {
                // Forsythe, Malcolm & Moler (1977), `spline`: tridiagonal system in the
                // σ_i (b diagonal, d off-diagonal, c right-hand side).
                d[0] = x[1] - x[0];
                c[1] = (y[1] - y[0]) / d[0];
                for i in 1..nm1 {
                    d[i] = x[i + 1] - x[i];
                    b[i] = 2.0 * (d[i - 1] + d[i]);
                    c[i + 1] = (y[i + 1] - y[i]) / d[i];
                    c[i] = c[i + 1] - c[i];
                }
                b[0] = -d[0];
                b[nm1] = -d[n - 2];
                c[0] = 0.0;
                c[nm1] = 0.0;
                if n > 3 {
                    c[0] = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
                    c[nm1] = c[n - 2] / (x[nm1] - x[n - 3]) - c[n - 3] / (x[n - 2] - x[n - 4]);
                    c[0] = c[0] * d[0] * d[0] / (x[3] - x[0]);
                    c[nm1] = -c[nm1] * d[n - 2] * d[n - 2] / (x[nm1] - x[n - 4]);
                }
                for i in 1..n {
                    let t = d[i - 1] / b[i - 1];
                    b[i] -= t * d[i - 1];
                    c[i] -= t * c[i - 1];
                }
                c[nm1] /= b[nm1];
                for i in (0..nm1).rev() {
                    c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
                }
                b[nm1] = (y[nm1] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[nm1]);
                for i in 0..nm1 {
                    b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
                    d[i] = (c[i + 1] - c[i]) / d[i];
                    c[i] *= 3.0;
                }
                c[nm1] *= 3.0;
                d[nm1] = d[n - 2];
            }
            SplineEnds::Natural => {
                // Second derivatives m_i with m_0 = m_{n-1} = 0 (Thomas algorithm).
                let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
                let mut m = vec![0.0; n];
                let (mut diag, mut rhs) = (vec![0.0; n], vec![0.0; n]);
                for i in 1..nm1 {
                    diag[i] = 2.0 * (h[i - 1] + h[i]);
                    rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
                }
                for i in 2..nm1 {
                    let w = h[i - 1] / diag[i - 1];
                    diag[i] -= w * h[i - 1];
                    rhs[i] -= w * rhs[i - 1];
                }
                for i in (1..nm1).rev() {
                    m[i] = (rhs[i] - if i + 1 < nm1 { h[i] * m[i + 1] } else { 0.0 }) / diag[i];
                }
                for i in 0..nm1 {
                    b[i] = (y[i + 1] - y[i]) / h[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0;
                    c[i] = m[i] / 2.0;
                    d[i] = (m[i + 1] - m[i]) / (6.0 * h[i]);
                }
                let hl = h[n - 2];
                b[nm1] = b[n - 2] + 2.0 * c[n - 2] * hl + 3.0 * d[n - 2] * hl * hl;
            }
        }
        Ok(CubicSpline { x, y, b, c, d })
    }

    pub fn eval(&self, t: f64) -> f64 {
        let n = self.x.len();
        if t <= self.x[0] {
            return self.y[0] + self.b[0] * (t - self.x[0]);
        }
        if t >= self.x[n - 1] {
            return self.y[n - 1] + self.b[n - 1] * (t - self.x[n - 1]);
        }
        let i = self.x.partition_point(|&v| v <= t) - 1;
        let dx = t - self.x[i];
        self.y[i] + dx * (self.b[i] + dx * (self.c[i] + dx * self.d[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cubic(x: f64) -> f64 {
        0.3 * x * x * x - x * x + 2.0 * x - 0.5
    }

    /// SIMM's end conditions make the spline exact on a cubic; it interpolates every knot
    /// and is C¹ and C² at the interior knots.
    #[test]
    // The knots are the .osim's printed values, not π/6.
    #[allow(clippy::approx_constant)]
    fn simm_spline_reproduces_a_cubic_and_is_smooth() {
        let x = vec![-2.0, -1.2, -0.3, 0.1, 0.9, 2.0, 2.4];
        let y: Vec<f64> = x.iter().map(|&v| cubic(v)).collect();
        let s = CubicSpline::new(x.clone(), y.clone(), SplineEnds::Simm).unwrap();
        for k in 0..=200 {
            let t = -2.0 + 4.4 * k as f64 / 200.0;
            assert!(
                (s.eval(t) - cubic(t)).abs() < 1e-12,
                "at {t}: {} vs {}",
                s.eval(t),
                cubic(t)
            );
        }
        // Linear extrapolation with the end slope 0.9 t² − 2 t + 2 at t = 2.4.
        let slope = 0.9 * 2.4 * 2.4 - 2.0 * 2.4 + 2.0;
        assert!((s.eval(3.4) - (cubic(2.4) + slope)).abs() < 1e-12);
        // Knots of OpenSim's knee spline: through each knot, continuous first and second
        // derivatives (finite differences across each interior knot).
        let kx = vec![
            -2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944,
        ];
        let ky = vec![
            -0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396,
        ];
        let s = CubicSpline::new(kx.clone(), ky.clone(), SplineEnds::Simm).unwrap();
        let h = 1e-5;
        for (i, (&a, &b)) in kx.iter().zip(&ky).enumerate() {
            assert!((s.eval(a) - b).abs() < 1e-15);
            if i == 0 || i == kx.len() - 1 {
                continue;
            }
            let d_l = (s.eval(a) - s.eval(a - h)) / h;
            let d_r = (s.eval(a + h) - s.eval(a)) / h;
            assert!((d_l - d_r).abs() < 1e-4, "slope jump at knot {i}");
            let dd_l = (s.eval(a) - 2.0 * s.eval(a - h) + s.eval(a - 2.0 * h)) / (h * h);
            let dd_r = (s.eval(a + 2.0 * h) - 2.0 * s.eval(a + h) + s.eval(a)) / (h * h);
            assert!(
                (dd_l - dd_r).abs() < 1e-2 * (1.0 + dd_l.abs()),
                "curvature jump at knot {i}: {dd_l} {dd_r}"
            );
        }
    }

    /// The natural spline has zero curvature at the ends and is exact on a line.
    #[test]
    fn natural_spline_has_free_ends() {
        let x = vec![0.0, 1.0, 2.5, 3.0];
        let y = vec![1.0, 0.0, 2.0, 1.5];
        let s = CubicSpline::new(x.clone(), y.clone(), SplineEnds::Natural).unwrap();
        for (a, b) in x.iter().zip(&y) {
            assert!((s.eval(*a) - b).abs() < 1e-14);
        }
        let h = 1e-4;
        let dd0 = (s.eval(2.0 * h) - 2.0 * s.eval(h) + s.eval(0.0)) / (h * h);
        let dd1 = (s.eval(3.0) - 2.0 * s.eval(3.0 - h) + s.eval(3.0 - 2.0 * h)) / (h * h);
        assert!(dd0.abs() < 1e-2 && dd1.abs() < 1e-2, "{dd0} {dd1}");
        let line = CubicSpline::new(
            x.clone(),
            x.iter().map(|v| 2.0 * v - 1.0).collect(),
            SplineEnds::Natural,
        )
        .unwrap();
        assert!((line.eval(1.7) - 2.4).abs() < 1e-14 && (line.eval(4.0) - 7.0).abs() < 1e-12);
        assert!(CubicSpline::new(vec![0.0, 0.0], vec![1.0, 2.0], SplineEnds::Simm).is_err());
    }

    #[test]
    fn polynomial_linear_and_multiplier() {
        assert_eq!(Function::Polynomial(vec![2.0, -1.0, 3.0]).eval(2.0), 9.0);
        assert_eq!(
            Function::Linear {
                slope: 2.0,
                intercept: 1.0
            }
            .eval(3.0),
            7.0
        );
        let m = Function::Multiplier(Box::new(Function::Constant(0.5)), 1.14724);
        assert_eq!(m.eval(7.0), 0.5 * 1.14724);
    }
}
