//! Support shared by the tests of cli/tests: running a command that must succeed, reading
//! the CSV files the masters write, and the tunings of the three presets (studies.rs,
//! report.rs, landscape.rs), computed once per test binary with [`options`]. (A cache on
//! disk across test binaries was removed: the three tunings take 1.1 s in the dev profile,
//! and a cache must be keyed on every source that shapes its content.)
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};
use std::sync::OnceLock;

use kafo::study::report::ReportOptions;
use kafo::study::{FinalTimeOptions, StudyPatient, TuneOptions, TuneResult};
use kafo_fmu::model::patient::PRESETS;
use kafo_master::Fmu;

/// Runs `cmd` and asserts that it exits 0; the failure message starts with `what` and holds
/// the command's stdout and stderr.
pub fn run_ok(what: &str, cmd: &mut Command) -> Output {
    let o = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run: {e}"));
    assert!(
        o.status.success(),
        "{what}: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// The stdout of `cmd`, which must exit 0 ([`run_ok`]).
pub fn stdout_ok(what: &str, cmd: &mut Command) -> String {
    String::from_utf8_lossy(&run_ok(what, cmd).stdout).into_owned()
}

/// A CSV of numbers with one header line: (column names, rows).
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.trim().parse::<f64>().expect("number"))
                .collect()
        })
        .collect();
    (header, rows)
}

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
