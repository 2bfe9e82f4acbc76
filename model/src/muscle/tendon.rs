//! Series elastic element (tendon), SPEC §5:
//! f_se = k_t (l_se − l_ts)² for l_se > l_ts, else 0, with k_t = F_max / (ε0 l_ts)².

/// Quadratic tendon. k_t is chosen so that the tendon carries F_max at strain ε0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tendon {
    /// Slack length l_ts in m.
    pub slack_length: f64,
    /// k_t in N/m².
    pub k_t: f64,
}

impl Tendon {
    pub fn new(f_max: f64, slack_length: f64, eps0: f64) -> Self {
        let strain_at_f_max = eps0 * slack_length;
        Self {
            slack_length,
            k_t: f_max / (strain_at_f_max * strain_at_f_max),
        }
    }

    /// f_se(l_se) in N.
    pub fn force(&self, l_se: f64) -> f64 {
        let stretch = (l_se - self.slack_length).max(0.0);
        self.k_t * stretch * stretch
    }

    /// df_se/dl_se in N/m (zero when slack).
    pub fn stiffness(&self, l_se: f64) -> f64 {
        2.0 * self.k_t * (l_se - self.slack_length).max(0.0)
    }

    /// Inverse: the tendon length carrying `force`. For `force ≤ 0` every slack length
    /// qualifies; the slack length itself is returned (the boundary of the slack set).
    pub fn length_at_force(&self, force: f64) -> f64 {
        self.slack_length + (force.max(0.0) / self.k_t).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn carries_f_max_at_eps0() {
        let t = Tendon::new(3000.0, 0.42, 0.04);
        assert!((t.force(0.42 * 1.04) - 3000.0).abs() < 1e-9);
        assert_eq!(t.force(0.41), 0.0);
    }

    #[test]
    fn inverse_round_trips() {
        let t = Tendon::new(1500.0, 0.142, 0.04);
        for f in [0.0, 1.0, 100.0, 1500.0, 4000.0] {
            assert!((t.force(t.length_at_force(f)) - f).abs() < 1e-9 * (1.0 + f));
        }
        assert_eq!(t.length_at_force(-5.0), 0.142);
    }

    #[test]
    fn stiffness_is_the_derivative() {
        let t = Tendon::new(1500.0, 0.142, 0.04);
        let l = 0.145;
        let h = 1e-7;
        let numeric = (t.force(l + h) - t.force(l - h)) / (2.0 * h);
        assert!((numeric - t.stiffness(l)).abs() < 1e-6 * t.stiffness(l));
    }
}
