//! The β sweep of the report (paper Fig. 5, "final time vs β"): for β = 0, 0.1, …, 1 the
//! tuned gains, the two terms of J, the final time and the orthosis share of the knee torque.
//!
//! Nothing β-independent is simulated twice: the tunings draw on the run's
//! [`EvaluationCache`] (the trajectory of a cycle does not depend on β, so the presets' grid
//! and local-search points are reused, and a β whose search visits only known points
//! simulates nothing), the final-time searches run once per distinct tuned gain pair (with
//! the human model off, through the same cache), and the cycle recorded for the orthosis
//! share is recorded once per distinct gain pair, reusing the report's recorded cycles.

use std::collections::HashMap;

use rayon::prelude::*;

use super::report::{record_cycle, summarize, ReportOptions};
use super::{
    final_time_with_cache, tune_with_cache, EvaluationCache, FinalTime, Fmu, StudyPatient,
    StudyResult, TuneResult,
};

/// β = 0, 0.1, …, 1 (k/10, so 0.1, 0.5 and 0.9 are the presets' values bit for bit).
pub fn default_betas() -> Vec<f64> {
    (0..=10).map(|k| k as f64 / 10.0).collect()
}

/// One β of the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRow {
    pub beta: f64,
    pub tuned: TuneResult,
    pub final_time: FinalTime,
    /// ∫|T_o,knee| / (∫|T_o,knee| + ∫|Σ d_knee,j F_j|) at the tuned gains, nominal cycle.
    pub orthosis_share: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct BetaSweep {
    pub rows: Vec<SweepRow>,
    /// Simulations the sweep's tunings ran (points no earlier study had visited).
    pub tuning_simulations: usize,
    /// Simulations of the final-time searches (human model off).
    pub final_time_simulations: usize,
    /// Cycles recorded for the orthosis share (one per new distinct gain pair).
    pub recorded_cycles: usize,
}

/// Gains as a map key (bit patterns).
pub type GainKey = (u64, u64);

pub fn gain_key(kp: f64, ki: f64) -> GainKey {
    (kp.to_bits(), ki.to_bits())
}

/// The sweep for `patient` (its β replaced by each of `betas`). `shares` holds orthosis
/// shares of cycles already recorded (by gains) and receives the new ones.
pub fn beta_sweep(
    fmu: &Fmu,
    patient: &StudyPatient,
    betas: &[f64],
    opts: &ReportOptions,
    cache: &EvaluationCache,
    shares: &mut HashMap<GainKey, f64>,
) -> StudyResult<BetaSweep> {
    let with_beta = |beta: f64| StudyPatient {
        beta,
        ..patient.clone()
    };
    let tunings: Vec<TuneResult> = betas
        .par_iter()
        .map(|&b| tune_with_cache(fmu, &with_beta(b), &opts.tune, cache))
        .collect::<StudyResult<_>>()?;
    let tuning_simulations = tunings.iter().map(|t| t.simulations).sum();

    // Distinct gain pairs, in order of first appearance.
    let mut distinct: Vec<(f64, f64)> = Vec::new();
    for t in &tunings {
        if !distinct.contains(&(t.kp, t.ki)) {
            distinct.push((t.kp, t.ki));
        }
    }
    // MISE does not depend on β either: one final-time search per gain pair.
    let mut final_times: HashMap<GainKey, FinalTime> = HashMap::new();
    let mut final_time_simulations = 0;
    for &(kp, ki) in &distinct {
        let search = final_time_with_cache(fmu, patient, kp, ki, &opts.final_time, cache);
        let r = FinalTime::from_search(search)?;
        final_time_simulations += r.found().map_or(0, |f| f.simulations);
        final_times.insert(gain_key(kp, ki), r);
    }
    let missing: Vec<(f64, f64)> = distinct
        .iter()
        .copied()
        .filter(|&(kp, ki)| !shares.contains_key(&gain_key(kp, ki)))
        .collect();
    let recorded: Vec<(GainKey, f64)> = missing
        .par_iter()
        .map(|&(kp, ki)| {
            let r = record_cycle(fmu, patient, kp, ki, opts.tune.duration)?;
            Ok((gain_key(kp, ki), summarize(&r, kp, ki)?.orthosis_share()))
        })
        .collect::<StudyResult<_>>()?;
    let recorded_cycles = recorded.len();
    shares.extend(recorded);

    let rows = betas
        .iter()
        .zip(tunings)
        .map(|(&beta, tuned)| {
            let key = gain_key(tuned.kp, tuned.ki);
            SweepRow {
                beta,
                orthosis_share: shares[&key],
                tuned,
                final_time: final_times[&key].clone(),
            }
        })
        .collect();
    Ok(BetaSweep {
        rows,
        tuning_simulations,
        final_time_simulations,
        recorded_cycles,
    })
}
