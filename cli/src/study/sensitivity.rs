//! Sensitivity of the tuning to the modelling choices (issue 12): the tuned (k_p, k_i) and J
//! of each preset β under one change at a time from the report's tuning.
//!
//! - the 24 V voltage limit with the controller's clamping anti-windup
//!   (`motor.use_voltage_limit`, `motor.voltage_max`);
//! - the paper's literal J (P_ref = e_ref = 1: W²·s and rad²·s unnormalized);
//! - muscle power as Σ_j (F_j v_j)² instead of (Σ_j F_j v_j)² (same P_ref);
//! - B_r = 0.52 s⁻¹ (the paper's printed value) instead of 5.2;
//! - a box up to k_p = k_i = 1000 (same grid size);
//! - the on-reference start (`controller.periodic_start = false`).
//!
//! The two changes of J are recombinations of the integrals every simulation reports
//! ([`super::CycleEvaluation`]), so they run on the report's cache and simulate only the
//! points their own local searches visit. The four others change the trajectories and
//! simulate their own grid, once per change (the cache is shared across β within it), on a
//! coarser grid ([`COARSE_GRID`], 7 × 7 instead of 13 × 13, then the same Nelder–Mead
//! local searches) to keep the main job's cost down; the changes run in parallel.

use rayon::prelude::*;

use super::{
    tune_with_cache, CostForm, EvaluationCache, Fmu, ModelSettings, StudyPatient, StudyResult,
    TuneOptions, TuneResult,
};

/// One change from the base tuning.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Change {
    /// The base tuning itself (the report's).
    None,
    VoltageLimit,
    LiteralCost,
    PowerSumOfSquares,
    PaperBr,
    WideBox,
    ReferenceStart,
}

/// Every change, the base first.
pub const CHANGES: [Change; 7] = [
    Change::None,
    Change::VoltageLimit,
    Change::LiteralCost,
    Change::PowerSumOfSquares,
    Change::PaperBr,
    Change::WideBox,
    Change::ReferenceStart,
];

/// The voltage limit of the change [V].
pub const VOLTAGE_LIMIT: f64 = 24.0;
/// The paper's printed B_r [1/s].
pub const PAPER_B_R: f64 = kafo_fmu::model::muscle::params::B_R_PAPER;
/// Grid of the trajectory-changing changes' tunings.
pub const COARSE_GRID: (usize, usize) = (7, 7);
/// Upper bound of k_p and k_i in the wide box.
pub const WIDE_BOX: f64 = 1000.0;

impl Change {
    pub fn label(&self) -> &'static str {
        match self {
            Change::None => "none (report's tuning)",
            Change::VoltageLimit => "24 V voltage limit, anti-windup",
            Change::LiteralCost => "literal J (P_ref = e_ref = 1)",
            Change::PowerSumOfSquares => "muscle power Σ_j (F_j v_j)²",
            Change::PaperBr => "B_r = 0.52 (printed)",
            Change::WideBox => "box k_p, k_i ≤ 1000",
            Change::ReferenceStart => "on-reference start",
        }
    }

    /// Whether the change alters the simulated trajectories (else only the form of J).
    pub fn changes_trajectories(&self) -> bool {
        !matches!(
            self,
            Change::None | Change::LiteralCost | Change::PowerSumOfSquares
        )
    }

    /// The tuning options of the change applied to `base`.
    pub fn options(&self, base: &TuneOptions) -> TuneOptions {
        let mut o = base.clone();
        match self {
            Change::None => {}
            Change::VoltageLimit => {
                o.model = ModelSettings {
                    voltage_limit: Some(VOLTAGE_LIMIT),
                    ..o.model
                }
            }
            Change::LiteralCost => o.cost_form = CostForm::Literal,
            Change::PowerSumOfSquares => o.cost_form = CostForm::PowerSumOfSquares,
            Change::PaperBr => {
                o.model = ModelSettings {
                    muscle_b_r: Some(PAPER_B_R),
                    ..o.model
                }
            }
            Change::WideBox => {
                o.kp_range.1 = WIDE_BOX;
                o.ki_range.1 = WIDE_BOX;
            }
            Change::ReferenceStart => o.periodic_start = false,
        }
        if self.changes_trajectories() {
            o.grid = (o.grid.0.min(COARSE_GRID.0), o.grid.1.min(COARSE_GRID.1));
        }
        o
    }
}

/// The tunings of one change, one per patient.
#[derive(Clone, Debug, PartialEq)]
pub struct SensitivityRow {
    pub change: Change,
    pub options: TuneOptions,
    pub tunings: Vec<TuneResult>,
    /// Simulations the change ran (its tunings' total).
    pub simulations: usize,
    /// Wall time of the change's tunings [s] (they run concurrently with the others).
    pub seconds: f64,
}

impl SensitivityRow {
    /// Whether the tuning of patient `k` ended on the corner k_p = max, k_i = min of its box.
    pub fn at_corner(&self, k: usize) -> bool {
        let t = &self.tunings[k];
        self.options.at_corner(t.kp, t.ki)
    }

    /// Table 1's ordering: k_p and k_i both strictly decreasing with β.
    pub fn ordered_like_table1(&self) -> bool {
        self.tunings
            .windows(2)
            .all(|w| w[0].kp > w[1].kp && w[0].ki > w[1].ki)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Sensitivity {
    /// The patients (presets), in the order of every row's tunings.
    pub patients: Vec<StudyPatient>,
    pub rows: Vec<SensitivityRow>,
}

/// Tunes every patient under every change. `cache` is the run's (the base tunings and the
/// J-form changes are answered from it); the trajectory-changing changes key their own
/// cycles in it.
pub fn sensitivity(
    fmu: &Fmu,
    patients: &[StudyPatient],
    base: &TuneOptions,
    changes: &[Change],
    cache: &EvaluationCache,
) -> StudyResult<Sensitivity> {
    let rows = changes
        .par_iter()
        .map(|&change| {
            let started = std::time::Instant::now();
            let options = change.options(base);
            // The patients one after the other, so the first simulates the grid and the
            // others find it in the cache.
            let tunings = patients
                .iter()
                .map(|p| tune_with_cache(fmu, p, &options, cache))
                .collect::<StudyResult<Vec<_>>>()?;
            Ok(SensitivityRow {
                change,
                simulations: tunings.iter().map(|t| t.simulations).sum(),
                seconds: started.elapsed().as_secs_f64(),
                options,
                tunings,
            })
        })
        .collect::<StudyResult<_>>()?;
    Ok(Sensitivity {
        patients: patients.to_vec(),
        rows,
    })
}
