//! Tunings of the three presets shared by the tests of cli/tests/studies.rs, report.rs and
//! landscape.rs, computed once per test binary with [`options`]. (A cache on disk across
//! test binaries was removed: the three tunings take 1.1 s in the dev profile, and a cache
//! must be keyed on every source that shapes its content.)
#![allow(dead_code)]

use std::sync::OnceLock;

use kafo::study::report::ReportOptions;
use kafo::study::{FinalTimeOptions, StudyPatient, TuneOptions, TuneResult};
use kafo_fmu::model::patient::PRESETS;
use kafo_master::Fmu;

/// Smaller searches than the main job's (7×7 grid, one local start, final time to 1 ms);
/// the ordering in report.rs also holds with the main job's defaults (docs/reproduction.md).
pub fn options() -> ReportOptions {
    ReportOptions {
        tune: TuneOptions {
            grid: (7, 7),
            starts: 1,
            max_local_simulations: 60,
            x_tolerance: 1e-3,
            ..TuneOptions::default()
        },
        final_time: FinalTimeOptions {
            grid_points: 40,
            tolerance: 1e-3,
            ..FinalTimeOptions::default()
        },
        // The β sweep and the sensitivity study have tests of their own (landscape.rs).
        sweep_betas: Vec::new(),
        sensitivity: Vec::new(),
    }
}

/// `tune(fmu, preset, &options().tune)` for every preset of [`PRESETS`], in order, computed
/// once per test binary.
pub fn preset_tunings(fmu: &Fmu) -> &'static [TuneResult] {
    static T: OnceLock<Vec<TuneResult>> = OnceLock::new();
    T.get_or_init(|| {
        let opts = options();
        PRESETS
            .iter()
            .map(|p| kafo::study::tune(fmu, &StudyPatient::from_preset(p), &opts.tune).unwrap())
            .collect()
    })
}

/// The tuning of `patient` (one of [`PRESETS`]).
pub fn preset_tuning(fmu: &Fmu, patient: &StudyPatient) -> TuneResult {
    let k = PRESETS
        .iter()
        .position(|p| StudyPatient::from_preset(p) == *patient)
        .expect("a preset");
    preset_tunings(fmu)[k].clone()
}
