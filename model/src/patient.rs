//! The paper's three patients (SPEC §8, Table 1): β and the tuned PI gains.

use super::kafo::AIS_C_WEAKNESS;

#[derive(Clone, Debug, PartialEq)]
pub struct Patient {
    pub name: &'static str,
    /// Disability level as the paper names it.
    pub disability: &'static str,
    pub beta: f64,
    /// Table 1 gains (k_p, k_i).
    pub kp: f64,
    pub ki: f64,
    pub weakness: [f64; 8],
    pub body_mass: f64,
}

/// β = 0.1 low disability, β = 0.5 fair, β = 0.9 high (paper Table 1).
pub const PRESETS: [Patient; 3] = [
    Patient {
        name: "low",
        disability: "low disability",
        beta: 0.1,
        kp: 40.0,
        ki: 45.0,
        weakness: AIS_C_WEAKNESS,
        body_mass: 57.75,
    },
    Patient {
        name: "fair",
        disability: "fair disability",
        beta: 0.5,
        kp: 15.0,
        ki: 20.0,
        weakness: AIS_C_WEAKNESS,
        body_mass: 57.75,
    },
    Patient {
        name: "high",
        disability: "high disability",
        beta: 0.9,
        kp: 1.0,
        ki: 6.0,
        weakness: AIS_C_WEAKNESS,
        body_mass: 57.75,
    },
];

impl Patient {
    /// The FMU parameter assignments that select this patient.
    pub fn fmu_parameters(&self) -> Vec<(String, f64)> {
        let mut p = vec![
            ("controller.kp".to_string(), self.kp),
            ("controller.ki".to_string(), self.ki),
            ("cost.beta".to_string(), self.beta),
            ("patient.body_mass".to_string(), self.body_mass),
        ];
        for (j, w) in self.weakness.iter().enumerate() {
            p.push((format!("patient.weakness[{}]", j + 1), *w));
        }
        p
    }
}
