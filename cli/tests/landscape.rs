//! The cost landscape, the β sweep and the sensitivity study of the report (issue 12):
//! cost-map facts, the sweep's reuse of the β-free simulations, the literal J as a
//! recombination of the FMU's raw integrals, and the sensitivity table's rows.

#[path = "../../tests/common/mod.rs"]
mod common;
mod shared;

use kafo::study::heat_map::{cost_map_svg, grid_optimum};
use kafo::study::report::{sensitivity_markdown, sensitivity_rows};
use kafo::study::sensitivity::{sensitivity, Change, CHANGES};
use kafo::study::sweep::beta_sweep;
use kafo::study::{
    tune_with_cache, CostForm, CycleRunner, EvaluationCache, StudyPatient, TuneOptions,
    NOMINAL_DURATION,
};
use kafo_fmu::model::patient::PRESETS;
use kafo_master::{self as master, Fmu, SimulationOptions, Value};

fn fmu() -> Fmu {
    Fmu::open(common::kafo_fmu()).expect("open KafoOrthosis.fmu")
}

/// The cost map's marked grid optimum is the grid's smallest J and the start of the first
/// local search; the map has one cell per grid point and marks the Table 1 gains.
#[test]
fn cost_map_marks_the_grid_minimum_where_the_search_starts() {
    let fmu = fmu();
    let opts = shared::options().tune;
    for (p, t) in PRESETS.iter().zip(shared::preset_tunings(&fmu)) {
        let g = grid_optimum(t).expect("a finite grid point");
        let min = t
            .grid
            .iter()
            .map(|m| m.cost)
            .filter(|c| c.is_finite())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(g.cost, min, "{}", p.name);
        assert_eq!(t.paths[0][0], (g.kp, g.ki), "{}", p.name);
        // The tuned point is the end of one of the paths or the grid optimum itself.
        assert!(
            t.paths.iter().any(|q| q.last() == Some(&(t.kp, t.ki))) || (g.kp, g.ki) == (t.kp, t.ki)
        );
        assert!(t.cost <= g.cost);
        let svg = cost_map_svg("map", &opts, t, (p.kp, p.ki));
        assert_eq!(svg.matches("<title>").count(), opts.grid.0 * opts.grid.1);
        assert!(svg.contains("Table 1") && svg.contains("grid optimum"));
        // Unit coordinates invert the gains exactly enough to place the markers.
        let u = opts.unit(p.kp, p.ki);
        let (kp, ki) = opts.gains(u);
        assert!((kp - p.kp).abs() < 1e-9 * p.kp && (ki - p.ki).abs() < 1e-9 * p.ki.max(1.0));
    }
}

/// The sweep at the presets' β values gives their tunings bit for bit without a tuning
/// simulation of its own, runs one final-time search per distinct gain pair, records only
/// cycles not recorded before, and a second sweep on the same cache simulates nothing.
#[test]
fn beta_sweep_reuses_the_beta_free_simulations() {
    let fmu = fmu();
    let opts = shared::options();
    let cache = EvaluationCache::new();
    let presets: Vec<_> = PRESETS
        .iter()
        .map(|p| {
            let patient = StudyPatient::from_preset(p);
            tune_with_cache(&fmu, &patient, &opts.tune, &cache).unwrap()
        })
        .collect();
    let misses = cache.misses();
    let base = StudyPatient::from_preset(&PRESETS[0]);
    let betas = [0.1, 0.5, 0.9];
    let mut shares = std::collections::HashMap::new();
    let sw = beta_sweep(&fmu, &base, &betas, &opts, &cache, &mut shares).unwrap();
    assert_eq!(sw.tuning_simulations, 0);
    for (row, t) in sw.rows.iter().zip(&presets) {
        assert_eq!(
            (row.tuned.kp, row.tuned.ki, row.tuned.cost),
            (t.kp, t.ki, t.cost)
        );
        assert_eq!(
            (
                row.tuned.cost_muscle.to_bits(),
                row.tuned.cost_tracking.to_bits()
            ),
            (t.cost_muscle.to_bits(), t.cost_tracking.to_bits())
        );
    }
    let mut distinct: Vec<(f64, f64)> = presets.iter().map(|t| (t.kp, t.ki)).collect();
    distinct.dedup();
    assert_eq!(sw.recorded_cycles, distinct.len());
    assert_eq!(shares.len(), distinct.len());
    // Every new cycle of the sweep is a final-time one (human model off).
    assert_eq!(cache.misses() - misses, sw.final_time_simulations);
    let again = beta_sweep(&fmu, &base, &[0.5, 0.1], &opts, &cache, &mut shares).unwrap();
    assert_eq!(
        (
            again.tuning_simulations,
            again.final_time_simulations,
            again.recorded_cycles
        ),
        (0, 0, 0)
    );
    let key = |t: &kafo::study::TuneResult| [t.kp, t.ki, t.cost, t.cost_muscle].map(f64::to_bits);
    assert_eq!(key(&again.rows[1].tuned), key(&sw.rows[0].tuned));
    let tf = |r: &kafo::study::sweep::SweepRow| r.final_time.found().map(|f| f.final_time);
    assert_eq!(tf(&again.rows[1]), tf(&sw.rows[0]));
    assert_eq!(again.rows[1].orthosis_share, sw.rows[0].orthosis_share);
}

/// One simulation gives every form of J: the FMU's metrics.cost with P_ref = e_ref = 1 is
/// β·∫P_m² + (1 − β)·∫e² of the default run's raw integrals (the trajectory does not depend
/// on the normalizers), and the evaluation's literal and power-sum forms are those sums.
#[test]
fn literal_cost_is_the_recombination_of_the_raw_integrals() {
    let fmu = fmu();
    let beta = 0.1;
    let patient = StudyPatient::ais_c(beta);
    let (kp, ki) = (15.0, 20.0);
    let runner = CycleRunner::new(&fmu, &patient, true).unwrap();
    let (e, _) = runner
        .evaluate(kp, ki, NOMINAL_DURATION, &EvaluationCache::new())
        .unwrap();
    assert!(e.squared_power > 0.0 && e.squared_error > 0.0 && e.squared_power_sum > 0.0);
    // Normalized terms are the raw integrals over the normalizers².
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(e.muscle, e.squared_power / (e.p_ref * e.p_ref)) < 1e-14);

    let mut parameters: Vec<(String, Value)> = patient
        .fmu_parameters()
        .into_iter()
        .map(|(n, v)| (n, Value::Real(v)))
        .collect();
    for (n, v) in [
        ("controller.kp", kp),
        ("controller.ki", ki),
        ("gait.duration", NOMINAL_DURATION),
        ("cost.p_ref", 1.0),
        ("cost.e_ref", 1.0),
    ] {
        parameters.push((n.into(), Value::Real(v)));
    }
    parameters.push(("controller.periodic_start".into(), Value::Boolean(true)));
    let n = (NOMINAL_DURATION / 1e-3).round();
    let r = master::simulate(
        &fmu,
        &SimulationOptions {
            start_time: 0.0,
            stop_time: NOMINAL_DURATION,
            step_size: NOMINAL_DURATION / n,
            parameters,
            outputs: vec![
                "metrics.cost".into(),
                "metrics.squared_power_integral".into(),
                "metrics.squared_error_integral".into(),
            ],
            logging_on: false,
        },
    )
    .unwrap();
    let last = |c: &str| *r.column(c).unwrap().last().unwrap();
    // Same trajectory: the raw integrals are the same bit for bit.
    assert_eq!(last("metrics.squared_power_integral"), e.squared_power);
    assert_eq!(last("metrics.squared_error_integral"), e.squared_error);
    let literal = e.metrics_for(beta, CostForm::Literal);
    assert_eq!(last("metrics.cost"), literal.cost);
    assert_eq!(
        literal.cost,
        beta * e.squared_power + (1.0 - beta) * e.squared_error
    );
    let sum = e.metrics_for(beta, CostForm::PowerSumOfSquares);
    assert_eq!(
        sum.cost_muscle,
        beta * e.squared_power_sum / (e.p_ref * e.p_ref)
    );
    assert_eq!(sum.cost_tracking, e.metrics(beta).cost_tracking);
}

/// The sensitivity table has a row per change and preset; the literal J of a tuning is the
/// recombination of the cached integrals at its gains; the wide box reaches 1000. A coarse search keeps it cheap (the facts do not depend on the grid).
#[test]
fn sensitivity_table_has_every_row() {
    let fmu = fmu();
    let tune = TuneOptions {
        grid: (3, 3),
        starts: 1,
        max_local_simulations: 8,
        x_tolerance: 1e-2,
        ..TuneOptions::default()
    };
    let patients: Vec<StudyPatient> = PRESETS.iter().map(StudyPatient::from_preset).collect();
    let cache = EvaluationCache::new();
    let se = sensitivity(&fmu, &patients, &tune, &CHANGES, &cache).unwrap();
    assert_eq!(se.rows.len(), CHANGES.len());
    let rows = sensitivity_rows(&se);
    assert_eq!(rows.len(), CHANGES.len() * PRESETS.len());
    let md = sensitivity_markdown(&se);
    for c in CHANGES {
        assert_eq!(rows.iter().filter(|r| r[0] == c.label()).count(), 3);
        assert!(md.contains(c.label()));
    }
    for r in &se.rows {
        assert_eq!(r.tunings.len(), 3);
        for (t, p) in r.tunings.iter().zip(&patients) {
            assert!(t.cost.is_finite(), "{:?}", r.change);
            assert!(t.kp <= r.options.kp_range.1 && t.ki <= r.options.ki_range.1);
            if r.change == Change::LiteralCost {
                let runner = CycleRunner::new(&fmu, p, true).unwrap();
                let (e, simulated) = runner
                    .evaluate(t.kp, t.ki, NOMINAL_DURATION, &cache)
                    .unwrap();
                assert!(!simulated);
                assert_eq!(
                    t.cost,
                    p.beta * e.squared_power + (1.0 - p.beta) * e.squared_error
                );
            }
        }
    }
    let wide = se
        .rows
        .iter()
        .find(|r| r.change == Change::WideBox)
        .unwrap();
    assert_eq!(wide.options.kp_range.1, 1000.0);
}
