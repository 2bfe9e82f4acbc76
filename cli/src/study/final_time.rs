//! Final time (SPEC §8): for given gains, the shortest cycle duration t_f with
//! MISE(t_f) < threshold (default 0.01 rad²).
//!
//! MISE(t_f) is not monotonic in t_f (with the Table 1 gains of the high-disability patient
//! it rises from 0.18 rad² at 0.5 s to 0.26 rad² at 0.987 s before falling), so "the
//! shortest t_f with MISE < threshold" could pick an isolated dip that a slightly slower
//! gait would leave again. This module defines the final time as
//!
//! > t_f* = the shortest t in [t_min, t_max] such that MISE(t') < threshold for every
//! > t' ∈ [t, t_max]
//!
//! (every slower cycle in the range also tracks well enough), resolved on a grid and then
//! to `tolerance`:
//!
//! 1. Scan a logarithmic grid of `grid_points` durations over [t_min, t_max] (default
//!    [0.1, 10] s, 60 points, ≈ 8 % apart) from long to short, in parallel batches of the
//!    rayon pool's size, and stop at the first duration with MISE ≥ threshold. If the longest
//!    duration already fails there is no final time in the range (error); if none fails the
//!    result is t_min, flagged `at_range_start`.
//! 2. Refine the bracket (failing grid point, next longer passing one), keeping the same rule
//!    inside the bracket, until it is at most `tolerance` (default 1e-4 s) wide. Rounds
//!    alternate between two points 0.9·tolerance apart around the linear interpolation of
//!    MISE to the threshold (MISE is smooth near the crossing, so one round usually closes
//!    the bracket) and a k-section (k = threads + 1; bisection with one thread), which bounds
//!    the number of rounds as before. The result is the bracket's upper end, so
//!    MISE(final_time) < threshold and MISE(lower) ≥ threshold with final_time − lower ≤
//!    tolerance.
//!
//! The default range is wider than the paper's gaits need: with the Table 1 gains the
//! low-disability patient (40/45) crosses 0.01 rad² near 0.3 s and the high-disability one
//! (1/6) near 5.1 s. Each simulation is one cycle from t = 0 to t_f, communication step
//! t_f / round(t_f / 1 ms). `periodic_start` (default true, as for tuning) starts the loop on
//! its periodic orbit, so MISE is that of steady walking at that cadence.
//!
//! MISE depends on the knee loop only, which does not depend on the human model (it reads the
//! loop's state and never feeds back: model/src/kafo.rs, `piece`), so the simulations run
//! with `human.enabled = false`: the same MISE bit for bit (cli/tests/studies.rs), about 14×
//! cheaper per step, and no step is discarded for an infeasible load sharing.

use rayon::prelude::*;

use super::{
    require_positive, CycleRunner, EvaluationCache, Fmu, StudyError, StudyPatient, StudyResult,
};

#[derive(Clone, Debug, PartialEq)]
pub struct FinalTimeOptions {
    /// MISE threshold [rad²].
    pub threshold: f64,
    /// Search range [t_min, t_max] of the cycle duration [s].
    pub range: (f64, f64),
    /// Points of the logarithmic scan grid (≥ 2, ends included).
    pub grid_points: usize,
    /// Width of the final bracket [s].
    pub tolerance: f64,
    /// A user gait trial (`gait.trial_file`) instead of Winter's stride.
    pub trial: Option<std::path::PathBuf>,
    /// `controller.periodic_start` of the simulations.
    pub periodic_start: bool,
}

impl Default for FinalTimeOptions {
    fn default() -> Self {
        FinalTimeOptions {
            threshold: 0.01,
            range: (0.1, 10.0),
            grid_points: 60,
            tolerance: 1e-4,
            periodic_start: true,
            trial: None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct FinalTimeResult {
    /// t_f* [s]; MISE there is below the threshold.
    pub final_time: f64,
    /// MISE at `final_time` [rad²].
    pub mise: f64,
    /// The failing end of the final bracket (MISE ≥ threshold), None if `at_range_start`.
    pub lower: Option<f64>,
    pub lower_mise: Option<f64>,
    /// Every duration of the range's grid passes: t_f* is the range start (or shorter).
    pub at_range_start: bool,
    /// The scanned grid points (duration, MISE), longest first.
    pub scan: Vec<(f64, f64)>,
    pub simulations: usize,
}

/// What a study keeps of a final-time search: its result, or why it found none.
#[derive(Clone, Debug, PartialEq)]
pub enum FinalTime {
    Found(FinalTimeResult),
    /// No duration in the range reaches the MISE threshold: the search's message.
    NotFound(String),
}

impl FinalTime {
    /// What a study keeps of [`final_time_with_cache`]'s answer: no final time in the range
    /// is a result of the study ([`FinalTime::NotFound`]), not a failure; every other error
    /// is returned.
    pub fn from_search(search: StudyResult<FinalTimeResult>) -> StudyResult<FinalTime> {
        match search {
            Ok(r) => Ok(FinalTime::Found(r)),
            Err(StudyError::Invalid(m)) => Ok(FinalTime::NotFound(m)),
            Err(e) => Err(e),
        }
    }

    /// The result, if the search found one.
    pub fn found(&self) -> Option<&FinalTimeResult> {
        match self {
            FinalTime::Found(r) => Some(r),
            FinalTime::NotFound(_) => None,
        }
    }

    /// Why the search found no final time.
    pub fn not_found(&self) -> Option<&str> {
        match self {
            FinalTime::Found(_) => None,
            FinalTime::NotFound(m) => Some(m),
        }
    }

    /// The table cell: t_f [s], "≤ t_f" when the whole range passes, "none".
    pub fn cell(&self) -> String {
        match self.found() {
            Some(f) if f.at_range_start => format!("≤ {:.4}", f.final_time),
            Some(f) => format!("{:.4}", f.final_time),
            None => "none".to_string(),
        }
    }
}

impl FinalTimeOptions {
    fn validate(&self) -> StudyResult<()> {
        let bad = |m: String| Err(StudyError::Invalid(m));
        let (t0, t1) = self.range;
        require_positive("MISE threshold", self.threshold)?;
        if !(t0.is_finite() && t1.is_finite() && t0 > 0.0 && t1 > t0 && t1 <= 100.0) {
            return bad(format!(
                "duration range must satisfy 0 < min < max ≤ 100 s, got [{t0}, {t1}]"
            ));
        }
        if !(2..=10_000).contains(&self.grid_points) {
            return bad(format!(
                "grid needs 2..=10000 points, got {}",
                self.grid_points
            ));
        }
        require_positive("tolerance", self.tolerance)
    }
}

/// Points strictly inside (lo, hi), ascending: t ± 0.45·tolerance around the duration t where
/// the line through (lo, MISE(lo)) and (hi, MISE(hi)) crosses the threshold. None if the
/// values do not bracket it.
fn interpolate(
    lo: f64,
    lo_m: f64,
    hi: f64,
    hi_m: f64,
    opts: &FinalTimeOptions,
) -> Option<Vec<f64>> {
    if !(lo_m.is_finite() && hi_m.is_finite() && lo_m > hi_m) {
        return None;
    }
    let w = ((lo_m - opts.threshold) / (lo_m - hi_m)).clamp(0.0, 1.0);
    let t = lo + w * (hi - lo);
    let half = 0.45 * opts.tolerance;
    let ts: Vec<f64> = [t - half, t + half]
        .into_iter()
        .filter(|&x| x > lo && x < hi)
        .collect();
    (!ts.is_empty()).then_some(ts)
}

/// The final time of gains (kp, ki) for `patient`, as the module documentation defines it.
pub fn final_time(
    fmu: &Fmu,
    patient: &StudyPatient,
    kp: f64,
    ki: f64,
    opts: &FinalTimeOptions,
) -> StudyResult<FinalTimeResult> {
    final_time_with_cache(fmu, patient, kp, ki, opts, &EvaluationCache::new())
}

/// [`final_time`] with the MISE evaluations taken from and added to `cache` (searches of the
/// same gains for patients that differ only in β share them).
pub fn final_time_with_cache(
    fmu: &Fmu,
    patient: &StudyPatient,
    kp: f64,
    ki: f64,
    opts: &FinalTimeOptions,
    cache: &EvaluationCache,
) -> StudyResult<FinalTimeResult> {
    opts.validate()?;
    // Only MISE is needed, and the knee loop does not depend on the human model.
    let runner = CycleRunner::new(fmu, patient, opts.periodic_start)?.with_human(false);
    let runner = match &opts.trial {
        Some(f) => runner.with_trial(f)?,
        None => runner,
    };
    let mise = |t: f64| runner.evaluate(kp, ki, t, cache).map(|(e, _)| e.mise);
    let passes = |m: f64| m < opts.threshold; // NaN fails
    let (t0, t1) = opts.range;
    let n = opts.grid_points;
    // Longest first; the ends exactly.
    let grid: Vec<f64> = (0..n)
        .map(|i| match i {
            0 => t1,
            _ if i == n - 1 => t0,
            _ => t1 * (t0 / t1).powf(i as f64 / (n - 1) as f64),
        })
        .collect();
    let batch = rayon::current_num_threads().max(1);

    let mut scan: Vec<(f64, f64)> = Vec::new();
    let mut first_fail = None;
    'scan: for chunk in grid.chunks(batch) {
        let values: Vec<f64> = chunk
            .par_iter()
            .map(|&t| mise(t))
            .collect::<StudyResult<_>>()?;
        for (&t, m) in chunk.iter().zip(values) {
            scan.push((t, m));
            if !passes(m) {
                first_fail = Some(scan.len() - 1);
                break 'scan;
            }
        }
    }
    let Some(fail) = first_fail else {
        let (t, m) = *scan.last().expect("grid has ≥ 2 points");
        return Ok(FinalTimeResult {
            final_time: t,
            mise: m,
            lower: None,
            lower_mise: None,
            at_range_start: true,
            scan,
            simulations: runner.simulations(),
        });
    };
    if fail == 0 {
        return Err(StudyError::Invalid(format!(
            "MISE at the longest duration of the range, {t1} s, is {:.6} rad² ≥ threshold {} rad²: \
             no final time in [{t0}, {t1}] s for kp = {kp}, ki = {ki}",
            scan[0].1, opts.threshold
        )));
    }
    // Bracket: (lo fails, hi passes, and everything scanned above hi passes).
    let (mut lo, mut lo_m) = scan[fail];
    let (mut hi, mut hi_m) = scan[fail - 1];
    let mut guided = true;
    while hi - lo > opts.tolerance {
        // Alternately: two points a tolerance apart around the linear interpolation of MISE
        // to the threshold (MISE is smooth there, so this usually closes the bracket in one
        // round), and a k-section (which bounds the number of rounds).
        let ts: Vec<f64> = match guided.then(|| interpolate(lo, lo_m, hi, hi_m, opts)) {
            Some(Some(ts)) => ts,
            _ => {
                let k = batch + 1;
                (1..k)
                    .map(|i| lo + (hi - lo) * i as f64 / k as f64)
                    .collect()
            }
        };
        guided = !guided;
        let ms: Vec<f64> = ts
            .par_iter()
            .map(|&t| mise(t))
            .collect::<StudyResult<_>>()?;
        // Walk down from hi: the new hi is the shortest point of an unbroken passing tail.
        let mut new_lo = (lo, lo_m);
        let mut new_hi = (hi, hi_m);
        for (&t, &m) in ts.iter().zip(&ms).rev() {
            if passes(m) {
                new_hi = (t, m);
            } else {
                new_lo = (t, m);
                break;
            }
        }
        (lo, lo_m) = new_lo;
        (hi, hi_m) = new_hi;
    }
    Ok(FinalTimeResult {
        final_time: hi,
        mise: hi_m,
        lower: Some(lo),
        lower_mise: Some(lo_m),
        at_range_start: false,
        scan,
        simulations: runner.simulations(),
    })
}
