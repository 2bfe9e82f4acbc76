//! Tuning of the PI gains (SPEC §8): for a patient and β, the (k_p, k_i) minimizing
//! J = `metrics.cost` over one cycle at the nominal duration (0.987 s).
//!
//! Search box: k_p ∈ [0.1, 100] V/rad, k_i ∈ [0, 100] V/(rad·s) (options). The search
//! works in unit coordinates u ∈ [0, 1]²:
//!
//! - k_p = kp_min · (kp_max / kp_min)^u₁ (logarithmic);
//! - k_i = ki_min + c · ((1 + (ki_max − ki_min)/c)^u₂ − 1) with c = 1 V/(rad·s): linear
//!   near k_i = 0 (so k_i = 0 is reachable), logarithmic above c.
//!
//! Global: a uniform grid in u (default 13 × 13, corners included), all points simulated
//! in parallel with rayon, each simulation on its own FMU instance. With `bounded_grid`
//! (what `kafo tune` does) the grid is searched branch-and-bound instead, with the same
//! result: the tracking term (1 − β)·∫(e/e_ref)² depends on the knee loop only, so a
//! loop-only simulation (human model off, ≈ 14× cheaper per step) gives it bit for bit,
//! and J = tracking + muscle ≥ tracking since the muscle term is ≥ 0. Every grid point
//! gets its loop-only bound; the full simulations then run in the order of increasing
//! bound (batches of the rayon pool's size) until the next bound is larger than the
//! `starts`-th best J found, so the `starts` best grid points (ties by index) — the
//! exhaustive grid's — are known and the local search is the same. The points skipped keep
//! their exact tracking term and MISE, with J and the muscle term NaN. A full simulation
//! whose tracking term differs from its bound in any bit makes the search fall back to the
//! exhaustive grid. Local: Nelder–Mead in u
//! from the best `starts` grid points (default 3; the starts run in parallel), initial
//! simplex half a grid cell, trial points projected onto the box (bound handling by
//! clamping), stopping when every vertex is within `x_tolerance` (default 1e-4 in u,
//! ≈ 0.07 % in k_p) of the best vertex or after `max_local_simulations` per start. The result
//! is the best point found overall (grid or local), ties broken by evaluation order, so the
//! result is deterministic.
//!
//! Evaluations are β-free ([`super::CycleEvaluation`]: the trajectory does not depend on β,
//! J(β) = β·∫(P_m/P_ref)² + (1 − β)·∫(e/e_ref)²) and go through an [`EvaluationCache`]
//! keyed by everything else the trajectory depends on, so a point the search visits twice
//! (Nelder–Mead trial points clamped onto the box) is simulated once, and
//! [`tune_with_cache`] shares the simulations between tunings that differ only in β (the
//! main job's three presets; a β sweep). P_ref is computed by the FMU at the first
//! simulation and then passed as `cost.p_ref` (it does not depend on the gains).
//!
//! `model` (voltage limit, B_r) and `cost_form` (which J) are the sensitivity study's
//! changes ([`super::sensitivity`]); the defaults are the FMU's model and SPEC §8's J. The
//! result keeps each local search's path (the best vertex after every iteration) for the
//! report's cost maps ([`super::heat_map`]).
//!
//! `periodic_start` (default true) sets `controller.periodic_start`: the loop starts on its
//! periodic orbit, as a patient already walking. The default start (on the reference with the
//! integrator at 0) has a transient whose tracking error would dominate J and favour gains
//! that damp the start-up rather than gains for walking.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use super::{
    require_positive, CostForm, CycleMetrics, CycleRunner, EvaluationCache, Fmu, ModelSettings,
    StudyError, StudyPatient, StudyResult,
};

/// Regularization c of the k_i axis [V/(rad·s)].
const KI_SCALE: f64 = 1.0;

#[derive(Clone, Debug, PartialEq)]
pub struct TuneOptions {
    /// Search box of k_p [V/rad]; both bounds > 0 (logarithmic axis).
    pub kp_range: (f64, f64),
    /// Search box of k_i [V/(rad·s)]; lower bound ≥ 0.
    pub ki_range: (f64, f64),
    /// Grid points along k_p and k_i (each ≥ 2).
    pub grid: (usize, usize),
    /// Number of best grid points the local search starts from (≥ 1).
    pub starts: usize,
    /// Nelder–Mead stops when the simplex is this small in unit coordinates.
    pub x_tolerance: f64,
    /// Cap on the simulations of one local search.
    pub max_local_simulations: usize,
    /// Cycle duration t_f [s].
    pub duration: f64,
    /// A user gait trial (`gait.trial_file`) instead of Winter's stride.
    pub trial: Option<std::path::PathBuf>,
    /// `controller.periodic_start` of the tuning simulations.
    pub periodic_start: bool,
    /// Model settings of the simulations (voltage limit, B_r).
    pub model: ModelSettings,
    /// The form of J minimized.
    pub cost_form: CostForm,
    /// Search the grid branch-and-bound with the loop-only tracking term as the lower bound
    /// of J (module documentation): the same result with fewer full simulations, but the
    /// skipped grid points have no J (NaN) for a cost map.
    pub bounded_grid: bool,
}

impl Default for TuneOptions {
    fn default() -> Self {
        TuneOptions {
            kp_range: (0.1, 100.0),
            ki_range: (0.0, 100.0),
            grid: (13, 13),
            starts: 3,
            x_tolerance: 1e-4,
            max_local_simulations: 200,
            duration: super::NOMINAL_DURATION,
            periodic_start: true,
            trial: None,
            model: ModelSettings::default(),
            cost_form: CostForm::Normalized,
            bounded_grid: false,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct TuneResult {
    pub kp: f64,
    pub ki: f64,
    /// J at the tuned gains and its two terms.
    pub cost: f64,
    pub cost_muscle: f64,
    pub cost_tracking: f64,
    /// MISE at the tuned gains [rad²].
    pub mise: f64,
    /// FMU simulations this tuning ran, in total and for the grid alone (evaluations the
    /// cache could not answer; the loop-only bounds of `bounded_grid` included).
    pub simulations: usize,
    pub grid_simulations: usize,
    /// Of those, the loop-only simulations of `bounded_grid` (0 without it).
    pub bound_simulations: usize,
    /// Grid points whose full simulation `bounded_grid` skipped (their J is NaN in `grid`).
    pub grid_skipped: usize,
    /// Evaluations of J the search made (grid and local, cache hits included).
    pub evaluations: usize,
    /// Evaluations the FMU discarded (load sharing infeasible); they count as J = +∞.
    pub infeasible: usize,
    /// Every grid point, in row-major order (k_p outer); with `bounded_grid`, a skipped
    /// point has its exact `cost_tracking` and `mise` and NaN `cost` and `cost_muscle`.
    pub grid: Vec<CycleMetrics>,
    /// Each local search's path: its start and the best vertex after every iteration that
    /// changed it, as (k_p, k_i).
    pub paths: Vec<Vec<(f64, f64)>>,
}

impl TuneOptions {
    fn validate(&self) -> StudyResult<()> {
        let bad = |m: String| Err(StudyError::Invalid(m));
        let (kp0, kp1) = self.kp_range;
        let (ki0, ki1) = self.ki_range;
        if !(kp0.is_finite() && kp1.is_finite() && kp0 > 0.0 && kp1 > kp0) {
            return bad(format!(
                "k_p range must satisfy 0 < min < max, got [{kp0}, {kp1}]"
            ));
        }
        if !(ki0.is_finite() && ki1.is_finite() && ki0 >= 0.0 && ki1 > ki0) {
            return bad(format!(
                "k_i range must satisfy 0 ≤ min < max, got [{ki0}, {ki1}]"
            ));
        }
        if self.grid.0 < 2 || self.grid.1 < 2 || self.grid.0 * self.grid.1 > 10_000 {
            return bad(format!(
                "grid needs 2..=10000 points with ≥ 2 per axis, got {} × {}",
                self.grid.0, self.grid.1
            ));
        }
        if self.starts == 0 {
            return bad("at least one local start is needed".to_string());
        }
        require_positive("x tolerance", self.x_tolerance)?;
        require_positive("cycle duration", self.duration)
    }

    /// Gains of unit coordinates u (clamped to the box).
    pub fn gains(&self, u: [f64; 2]) -> (f64, f64) {
        let u0 = u[0].clamp(0.0, 1.0);
        let u1 = u[1].clamp(0.0, 1.0);
        let (kp0, kp1) = self.kp_range;
        let (ki0, ki1) = self.ki_range;
        let kp = if u0 == 1.0 {
            kp1
        } else {
            kp0 * (kp1 / kp0).powf(u0)
        };
        let ki = if u1 == 1.0 {
            ki1
        } else {
            ki0 + KI_SCALE * ((1.0 + (ki1 - ki0) / KI_SCALE).powf(u1) - 1.0)
        };
        (kp, ki)
    }
}

impl TuneOptions {
    /// Unit coordinates of gains (the inverse of [`TuneOptions::gains`]), not clamped.
    pub fn unit(&self, kp: f64, ki: f64) -> [f64; 2] {
        let (kp0, kp1) = self.kp_range;
        let (ki0, ki1) = self.ki_range;
        [
            (kp / kp0).ln() / (kp1 / kp0).ln(),
            (1.0 + (ki - ki0) / KI_SCALE).ln() / (1.0 + (ki1 - ki0) / KI_SCALE).ln(),
        ]
    }

    /// Whether gains lie on the corner k_p = max, k_i = min of the box (within 1e-9 in u).
    pub fn at_corner(&self, kp: f64, ki: f64) -> bool {
        let u = self.unit(kp, ki);
        (u[0] - 1.0).abs() < 1e-9 && u[1].abs() < 1e-9
    }
}

/// J for the search: non-finite costs rank last.
fn score(m: &CycleMetrics) -> f64 {
    if m.cost.is_finite() {
        m.cost
    } else {
        f64::INFINITY
    }
}

/// Minimizes J over the box as the module documentation describes, with a cache of its own.
pub fn tune(fmu: &Fmu, patient: &StudyPatient, opts: &TuneOptions) -> StudyResult<TuneResult> {
    tune_with_cache(fmu, patient, opts, &EvaluationCache::new())
}

/// [`tune`] with the cycle evaluations taken from and added to `cache`: tunings of patients
/// that differ only in β (the three presets; a β sweep) simulate each (k_p, k_i) once.
pub fn tune_with_cache(
    fmu: &Fmu,
    patient: &StudyPatient,
    opts: &TuneOptions,
    cache: &EvaluationCache,
) -> StudyResult<TuneResult> {
    opts.validate()?;
    let runner = CycleRunner::new(fmu, patient, opts.periodic_start)?.with_model(opts.model);
    let runner = match &opts.trial {
        Some(f) => runner.with_trial(f)?,
        None => runner,
    };
    let infeasible = AtomicUsize::new(0);
    let evaluations = AtomicUsize::new(0);
    let eval = |u: [f64; 2]| {
        let (kp, ki) = opts.gains(u);
        evaluations.fetch_add(1, Ordering::Relaxed);
        let (e, _) = runner.evaluate(kp, ki, opts.duration, cache)?;
        if e.discarded {
            infeasible.fetch_add(1, Ordering::Relaxed);
        }
        Ok(e.metrics_for(patient.beta, opts.cost_form))
    };

    // Global: the grid.
    let (nkp, nki) = opts.grid;
    let points: Vec<[f64; 2]> = (0..nkp)
        .flat_map(|i| {
            (0..nki).map(move |j| [i as f64 / (nkp - 1) as f64, j as f64 / (nki - 1) as f64])
        })
        .collect();
    let mut bound_simulations = 0;
    let mut grid_skipped = 0;
    let bounded = if opts.bounded_grid {
        let bound_runner = CycleRunner::new(fmu, patient, opts.periodic_start)?
            .with_model(opts.model)
            .with_human(false);
        let bound_runner = match &opts.trial {
            Some(f) => bound_runner.with_trial(f)?,
            None => bound_runner,
        };
        let r = bounded_grid(&points, &eval, &bound_runner, patient.beta, cache, opts);
        bound_simulations = bound_runner.simulations();
        r?
    } else {
        None
    };
    let grid: Vec<CycleMetrics> = match bounded {
        Some((grid, skipped)) => {
            grid_skipped = skipped;
            grid
        }
        None => points
            .par_iter()
            .map(|&u| eval(u))
            .collect::<StudyResult<_>>()?,
    };
    let grid_simulations = runner.simulations() + bound_simulations;

    let mut order: Vec<usize> = (0..grid.len()).collect();
    order.sort_by(|&a, &b| score(&grid[a]).total_cmp(&score(&grid[b])).then(a.cmp(&b)));
    let step = [1.0 / (nkp - 1) as f64, 1.0 / (nki - 1) as f64];

    // Local: Nelder–Mead from the best grid points.
    let locals: Vec<(CycleMetrics, Vec<[f64; 2]>)> = order
        .iter()
        .take(opts.starts)
        .collect::<Vec<_>>()
        .par_iter()
        .map(|&&i| nelder_mead(&eval, points[i], grid[i], step, opts))
        .collect::<StudyResult<_>>()?;

    let mut best = grid[order[0]];
    if !best.cost.is_finite() {
        return Err(StudyError::Invalid(format!(
            "no grid point of the tuning box gives a finite J ({} of {} simulations discarded)",
            infeasible.load(Ordering::Relaxed),
            grid.len()
        )));
    }
    for (m, _) in &locals {
        if score(m) < score(&best) {
            best = *m;
        }
    }
    Ok(TuneResult {
        kp: best.kp,
        ki: best.ki,
        cost: best.cost,
        cost_muscle: best.cost_muscle,
        cost_tracking: best.cost_tracking,
        mise: best.mise,
        simulations: runner.simulations() + bound_simulations,
        evaluations: evaluations.load(Ordering::Relaxed),
        grid_simulations,
        bound_simulations,
        grid_skipped,
        infeasible: infeasible.load(Ordering::Relaxed),
        grid,
        paths: locals
            .iter()
            .map(|(_, p)| p.iter().map(|&u| opts.gains(u)).collect())
            .collect(),
    })
}

/// The grid by branch and bound (module documentation): `Some((grid, skipped))`, or `None`
/// when a bound turned out not to be the full simulation's tracking term bit for bit (the
/// caller then evaluates the exhaustive grid).
fn bounded_grid(
    points: &[[f64; 2]],
    eval: &(dyn Fn([f64; 2]) -> StudyResult<CycleMetrics> + Sync),
    bound_runner: &CycleRunner,
    beta: f64,
    cache: &EvaluationCache,
    opts: &TuneOptions,
) -> StudyResult<Option<(Vec<CycleMetrics>, usize)>> {
    // The loop-only evaluations: exact tracking term and MISE; a discarded one (no periodic
    // orbit) bounds nothing.
    let bounds: Vec<CycleMetrics> = points
        .par_iter()
        .map(|&u| {
            let (kp, ki) = opts.gains(u);
            let (e, _) = bound_runner.evaluate(kp, ki, opts.duration, cache)?;
            let m = e.metrics_for(beta, opts.cost_form);
            Ok(CycleMetrics {
                cost: f64::NAN,
                cost_muscle: f64::NAN,
                cost_tracking: if e.discarded { 0.0 } else { m.cost_tracking },
                ..m
            })
        })
        .collect::<StudyResult<_>>()?;
    let bound = |k: usize| bounds[k].cost_tracking;
    if (0..points.len()).any(|k| bound(k).is_nan() || bound(k) < 0.0) {
        return Ok(None);
    }
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| bound(a).total_cmp(&bound(b)).then(a.cmp(&b)));
    let mut grid = bounds.clone();
    let mut full: Vec<usize> = Vec::new();
    let batch = rayon::current_num_threads().max(1);
    let mut next = 0;
    while next < order.len() {
        // The `starts`-th best J so far (+∞ while fewer are known).
        let mut scores: Vec<f64> = full.iter().map(|&k| score(&grid[k])).collect();
        scores.sort_by(f64::total_cmp);
        let kth = scores
            .get(opts.starts - 1)
            .copied()
            .unwrap_or(f64::INFINITY);
        if bound(order[next]) > kth {
            break;
        }
        let take: Vec<usize> = order[next..(next + batch).min(order.len())].to_vec();
        let ms: Vec<CycleMetrics> = take
            .par_iter()
            .map(|&k| eval(points[k]))
            .collect::<StudyResult<_>>()?;
        for (&k, m) in take.iter().zip(ms) {
            // Discarded (J = +∞, NaN terms) needs no check; otherwise the bound must be the
            // tracking term itself.
            if m.cost.is_finite() && m.cost_tracking.to_bits() != bound(k).to_bits() {
                return Ok(None);
            }
            grid[k] = m;
            full.push(k);
        }
        next += take.len();
    }
    Ok(Some((grid, points.len() - full.len())))
}

/// Nelder–Mead (reflection 1, expansion 2, contraction ½, shrink ½) in unit coordinates,
/// trial points clamped to [0, 1]². Returns the best vertex and the path of the best vertex
/// (start, then each new best).
fn nelder_mead(
    eval: &(dyn Fn([f64; 2]) -> StudyResult<CycleMetrics> + Sync),
    start: [f64; 2],
    start_value: CycleMetrics,
    grid_step: [f64; 2],
    opts: &TuneOptions,
) -> StudyResult<(CycleMetrics, Vec<[f64; 2]>)> {
    let clamp = |x: [f64; 2]| [x[0].clamp(0.0, 1.0), x[1].clamp(0.0, 1.0)];
    let used = std::cell::Cell::new(0usize);
    let f = |x: [f64; 2]| -> StudyResult<([f64; 2], CycleMetrics)> {
        used.set(used.get() + 1);
        let x = clamp(x);
        Ok((x, eval(x)?))
    };
    // Initial simplex: half a grid cell along each axis, inwards at the bounds.
    let mut simplex: Vec<([f64; 2], CycleMetrics)> = vec![(start, start_value)];
    for d in 0..2 {
        let mut x = start;
        let h = 0.5 * grid_step[d];
        x[d] = if start[d] + h <= 1.0 {
            start[d] + h
        } else {
            start[d] - h
        };
        simplex.push(f(x)?);
    }
    let sort = |s: &mut Vec<([f64; 2], CycleMetrics)>| {
        s.sort_by(|a, b| score(&a.1).total_cmp(&score(&b.1)));
    };
    let mut path = vec![start];
    loop {
        sort(&mut simplex);
        let best = simplex[0].0;
        if path.last() != Some(&best) {
            path.push(best);
        }
        let size = simplex
            .iter()
            .map(|(x, _)| (x[0] - best[0]).abs().max((x[1] - best[1]).abs()))
            .fold(0.0, f64::max);
        if size < opts.x_tolerance || used.get() >= opts.max_local_simulations {
            break;
        }
        let c = [
            0.5 * (simplex[0].0[0] + simplex[1].0[0]),
            0.5 * (simplex[0].0[1] + simplex[1].0[1]),
        ];
        let worst = simplex[2];
        let along = |t: f64| {
            [
                c[0] + t * (worst.0[0] - c[0]),
                c[1] + t * (worst.0[1] - c[1]),
            ]
        };
        let r = f(along(-1.0))?;
        if score(&r.1) < score(&simplex[0].1) {
            let e = f(along(-2.0))?;
            simplex[2] = if score(&e.1) < score(&r.1) { e } else { r };
        } else if score(&r.1) < score(&simplex[1].1) {
            simplex[2] = r;
        } else {
            let k = if score(&r.1) < score(&worst.1) {
                f(along(-0.5))? // outside contraction
            } else {
                f(along(0.5))? // inside contraction
            };
            if score(&k.1) < score(&worst.1).min(score(&r.1)) {
                simplex[2] = k;
            } else {
                for v in simplex.iter_mut().skip(1) {
                    let x = v.0;
                    *v = f([0.5 * (best[0] + x[0]), 0.5 * (best[1] + x[1])])?;
                }
            }
        }
    }
    sort(&mut simplex);
    if path.last() != Some(&simplex[0].0) {
        path.push(simplex[0].0);
    }
    Ok((simplex[0].1, path))
}
