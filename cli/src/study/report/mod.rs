//! The reproduction report of the main job (`fmu-out/report/`): per patient the tuned
//! gains, the final times, time series as CSV and the paper's figures as SVG (and PNG where
//! a rasterizer is compiled in, see [`png`]), and `report.md` with the summary table.
//!
//! [`run`] does the studies (tuning, final times, the recorded simulations); [`write`]
//! writes the files of a finished [`Report`] into a directory. Every study run starts the
//! loop on its periodic orbit (`controller.periodic_start = true`, see docs/model.md, "Knee loop").
//!
//! Files written by [`write`] (`<p>` = low, fair, high):
//!
//! | file | content |
//! |---|---|
//! | `<p>_tuned.csv`, `<p>_table1.csv` | every output of one nominal cycle (0.987 s, 1 ms) at the tuned / Table 1 gains |
//! | `<p>_tuned_final_time.csv`, `<p>_table1_final_time.csv` | the same at the final time of those gains |
//! | `<p>_knee_angle.svg` | knee angle and reference at the nominal duration and at the final time (tuned and Table 1 gains) |
//! | `<p>_knee_torques.svg` | orthosis, muscle (Σ d_knee,j F_j) and their sum at the knee, and the net knee torque (paper Fig. 4), tuned gains |
//! | `<p>_cost_map.svg` | J over the tuning grid with the grid optimum, the Nelder–Mead paths, the tuned and the Table 1 gains ([`super::heat_map`]) |
//! | `final_time_vs_beta.svg` | final time against β for Table 1 and tuned gains and the β sweep (paper Fig. 5, [`super::sweep`]) |
//! | `report.md` | the table of [`Report::table_markdown`], the β sweep's and the sensitivity study's tables ([`super::sensitivity`]) and links to the plots |

use std::path::{Path, PathBuf};

use kafo_fmu::model::human::moment_arm_rows;
use kafo_fmu::model::muscle::params::{MuscleSet, MUSCLE_COUNT};
use kafo_fmu::model::patient::Patient;
use kafo_master::{self as master, CoSimFmu, Fmu, SimulationOptions, SimulationResult, Value};

use super::heat_map::cost_map_svg;
use super::sensitivity::{sensitivity, Change, Sensitivity, CHANGES};
use super::svg_plot::{Plot, Series, PALETTE};
use super::sweep::{beta_sweep, default_betas, gain_key, BetaSweep};
use super::{
    final_time_with_cache, tune_with_cache, EvaluationCache, FinalTime, FinalTimeOptions,
    StudyError, StudyPatient, StudyResult, TuneOptions, TuneResult, NOMINAL_DURATION, TARGET_STEP,
};

pub mod png;

/// What the report runs.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportOptions {
    pub tune: TuneOptions,
    pub final_time: FinalTimeOptions,
    /// β values of the sweep (none: no sweep), patient the first preset's otherwise.
    pub sweep_betas: Vec<f64>,
    /// Changes of the sensitivity study (none: no study).
    pub sensitivity: Vec<Change>,
}

impl Default for ReportOptions {
    /// The main job's: the default searches, β = 0, 0.1, …, 1 and every change.
    fn default() -> Self {
        ReportOptions {
            tune: TuneOptions::default(),
            final_time: FinalTimeOptions::default(),
            sweep_betas: default_betas(),
            sensitivity: CHANGES.to_vec(),
        }
    }
}

/// Summary numbers of one recorded cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleSummary {
    pub kp: f64,
    pub ki: f64,
    pub duration: f64,
    pub cost: f64,
    pub mise: f64,
    /// max |orthosis.torque[2]| [N·m].
    pub peak_orthosis_knee_torque: f64,
    /// max |muscle.power| [W].
    pub peak_muscle_power: f64,
    /// max sharing.residual [N·m] (0: every frame feasible).
    pub max_residual: f64,
    /// ∫|T_o,knee| dt and ∫|Σ d_knee,j F_j| dt over the cycle [N·m·s].
    pub orthosis_knee_impulse: f64,
    pub muscle_knee_impulse: f64,
}

impl CycleSummary {
    /// Orthosis share of the knee torque: ∫|T_o| / (∫|T_o| + ∫|T_m|).
    pub fn orthosis_share(&self) -> f64 {
        let s = self.orthosis_knee_impulse + self.muscle_knee_impulse;
        if s > 0.0 {
            self.orthosis_knee_impulse / s
        } else {
            0.0
        }
    }
}

/// One gain set of one patient: the nominal and final-time cycles.
#[derive(Clone, Debug, PartialEq)]
pub struct GainRun {
    pub nominal: SimulationResult,
    pub nominal_summary: CycleSummary,
    pub final_time: FinalTime,
    pub at_final_time: Option<SimulationResult>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct PatientReport {
    /// File stem (preset name: low, fair, high).
    pub id: String,
    pub label: String,
    pub patient: StudyPatient,
    pub table1_kp: f64,
    pub table1_ki: f64,
    pub tuned: TuneResult,
    pub table1_run: GainRun,
    pub tuned_run: GainRun,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    pub patients: Vec<PatientReport>,
    pub options: ReportOptions,
    pub sweep: Option<BetaSweep>,
    pub sensitivity: Option<Sensitivity>,
    /// Wall time of each part of the run [s]: presets, β sweep, sensitivity.
    pub timings: Vec<(String, f64)>,
}

/// One cycle of duration `duration` through [`master::simulate`] (an FMU of either FMI
/// version) recording every output,
/// communication step duration / round(duration / 1 ms), periodic start.
pub fn record_cycle<F: CoSimFmu + ?Sized>(
    fmu: &F,
    patient: &StudyPatient,
    kp: f64,
    ki: f64,
    duration: f64,
) -> StudyResult<SimulationResult> {
    record_cycle_on(fmu, patient, kp, ki, duration, true, None)
}

/// The master assignments of one gait cycle: `parameters` (Reals, in their order), then
/// `gait.duration` and `controller.periodic_start`.
pub fn cycle_assignments(
    parameters: Vec<(String, f64)>,
    duration: f64,
    periodic_start: bool,
) -> Vec<(String, Value)> {
    let mut out: Vec<(String, Value)> = parameters
        .into_iter()
        .map(|(n, v)| (n, Value::Real(v)))
        .collect();
    out.push(("gait.duration".into(), Value::Real(duration)));
    out.push((
        "controller.periodic_start".into(),
        Value::Boolean(periodic_start),
    ));
    out
}

/// [`record_cycle`] with `controller.periodic_start` = `periodic_start` (`kafo tune` records
/// its tuned cycle from the same start as the tuning) on a gait trial: `trial` is passed as
/// `gait.trial_file` (an absolute path, e.g. [`super::LoadedTrial::path`]); `None` is
/// Winter's stride.
pub fn record_cycle_on<F: CoSimFmu + ?Sized>(
    fmu: &F,
    patient: &StudyPatient,
    kp: f64,
    ki: f64,
    duration: f64,
    periodic_start: bool,
    trial: Option<&str>,
) -> StudyResult<SimulationResult> {
    patient.validate().map_err(StudyError::Invalid)?;
    super::require_positive("cycle duration", duration)?;
    let n = (duration / TARGET_STEP).round().max(1.0);
    let mut gains = patient.fmu_parameters();
    gains.push(("controller.kp".into(), kp));
    gains.push(("controller.ki".into(), ki));
    let mut parameters = cycle_assignments(gains, duration, periodic_start);
    if let Some(t) = trial {
        parameters.push(("gait.trial_file".into(), Value::String(t.to_string())));
    }
    let opts = SimulationOptions {
        start_time: 0.0,
        stop_time: duration,
        step_size: duration / n,
        parameters,
        outputs: Vec::new(),
        logging_on: false,
    };
    Ok(master::simulate(fmu, &opts)?)
}

fn column<'a>(r: &'a SimulationResult, name: &str) -> StudyResult<&'a [f64]> {
    r.column(name)
        .ok_or_else(|| StudyError::Invalid(format!("the FMU has no output {name}")))
}

/// The muscles' knee torque Σ_j d_knee,j F_j per sample (gait2d moment arms, as the FMU).
pub fn muscle_knee_torque(r: &SimulationResult) -> StudyResult<Vec<f64>> {
    let d = moment_arm_rows(&MuscleSet::gait2d())[1];
    let forces = (1..=MUSCLE_COUNT)
        .map(|j| column(r, &format!("muscle.force[{j}]")))
        .collect::<StudyResult<Vec<_>>>()?;
    Ok((0..r.time.len())
        .map(|k| {
            forces
                .iter()
                .zip(d)
                .map(|(f, dj)| dj * f.get(k).copied().unwrap_or(0.0))
                .sum()
        })
        .collect())
}

/// ∫|y| dt by the trapezoid rule.
fn abs_integral(t: &[f64], y: &[f64]) -> f64 {
    t.windows(2)
        .zip(y.windows(2))
        .map(|(t, y)| 0.5 * (t[1] - t[0]) * (y[0].abs() + y[1].abs()))
        .sum()
}

fn peak_abs(c: &[f64]) -> f64 {
    c.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn last(c: &[f64], name: &str) -> StudyResult<f64> {
    c.last()
        .copied()
        .ok_or_else(|| StudyError::Invalid(format!("{name} is empty")))
}

/// The summary numbers of a recorded cycle.
pub fn summarize(r: &SimulationResult, kp: f64, ki: f64) -> StudyResult<CycleSummary> {
    let to = column(r, "orthosis.torque[2]")?;
    let tm = muscle_knee_torque(r)?;
    Ok(CycleSummary {
        kp,
        ki,
        duration: last(&r.time, "time")?,
        cost: last(column(r, "metrics.cost")?, "metrics.cost")?,
        mise: last(column(r, "metrics.mise")?, "metrics.mise")?,
        peak_orthosis_knee_torque: peak_abs(to),
        peak_muscle_power: peak_abs(column(r, "muscle.power")?),
        max_residual: column(r, "sharing.residual")?
            .iter()
            .fold(0.0f64, |m, v| m.max(*v)),
        orthosis_knee_impulse: abs_integral(&r.time, to),
        muscle_knee_impulse: abs_integral(&r.time, &tm),
    })
}

fn gain_run(
    fmu: &Fmu,
    patient: &StudyPatient,
    kp: f64,
    ki: f64,
    opts: &ReportOptions,
    cache: &EvaluationCache,
) -> StudyResult<GainRun> {
    let nominal = record_cycle(fmu, patient, kp, ki, opts.tune.duration)?;
    let nominal_summary = summarize(&nominal, kp, ki)?;
    let search = final_time_with_cache(fmu, patient, kp, ki, &opts.final_time, cache);
    let final_time = FinalTime::from_search(search)?;
    let at_final_time = match final_time.found() {
        Some(f) => Some(record_cycle(fmu, patient, kp, ki, f.final_time)?),
        None => None,
    };
    Ok(GainRun {
        nominal,
        nominal_summary,
        final_time,
        at_final_time,
    })
}

/// Runs the studies for `presets` (their Table 1 gains and the tuned ones), reporting
/// progress through `progress(done, total, message)`. One [`EvaluationCache`] serves every
/// tuning and final-time search of the run (the presets differ only in β).
pub fn run(
    fmu: &Fmu,
    presets: &[Patient],
    opts: &ReportOptions,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> StudyResult<Report> {
    let cache = EvaluationCache::new();
    run_with_cache(fmu, presets, opts, progress, &cache, &mut |p| {
        tune_with_cache(fmu, p, &opts.tune, &cache)
    })
}

/// [`run`] with the tuning of each patient done by `tuning` (e.g. a cached
/// `tune(fmu, patient, &opts.tune)`, as the tests do).
pub fn run_with_tunings(
    fmu: &Fmu,
    presets: &[Patient],
    opts: &ReportOptions,
    progress: &mut dyn FnMut(usize, usize, &str),
    tuning: &mut dyn FnMut(&StudyPatient) -> StudyResult<TuneResult>,
) -> StudyResult<Report> {
    run_with_cache(
        fmu,
        presets,
        opts,
        progress,
        &EvaluationCache::new(),
        tuning,
    )
}

/// [`run_with_tunings`] with the final-time searches' evaluations in `cache`.
fn run_with_cache(
    fmu: &Fmu,
    presets: &[Patient],
    opts: &ReportOptions,
    progress: &mut dyn FnMut(usize, usize, &str),
    cache: &EvaluationCache,
    tuning: &mut dyn FnMut(&StudyPatient) -> StudyResult<TuneResult>,
) -> StudyResult<Report> {
    let started = std::time::Instant::now();
    let total = 3 * presets.len()
        + usize::from(!opts.sweep_betas.is_empty())
        + usize::from(!opts.sensitivity.is_empty());
    let mut done = 0;
    let mut patients = Vec::new();
    for p in presets {
        let patient = StudyPatient::from_preset(p);
        progress(done, total, &format!("{}: tuning k_p, k_i", p.disability));
        let tuned = tuning(&patient)?;
        done += 1;
        progress(
            done,
            total,
            &format!(
                "{}: tuned k_p = {:.3}, k_i = {:.3} ({} evaluations, {} simulated); final time at Table 1 gains",
                p.disability, tuned.kp, tuned.ki, tuned.evaluations, tuned.simulations
            ),
        );
        let table1_run = gain_run(fmu, &patient, p.kp, p.ki, opts, cache)?;
        done += 1;
        progress(
            done,
            total,
            &format!(
                "{}: final time at Table 1 gains ({}); final time at tuned gains",
                p.disability,
                final_time_count(&table1_run)
            ),
        );
        let tuned_run = gain_run(fmu, &patient, tuned.kp, tuned.ki, opts, cache)?;
        done += 1;
        if done < total {
            progress(
                done,
                total,
                &format!(
                    "{}: final time at tuned gains ({})",
                    p.disability,
                    final_time_count(&tuned_run)
                ),
            );
        }
        patients.push(PatientReport {
            id: p.name.to_string(),
            label: p.disability.to_string(),
            patient,
            table1_kp: p.kp,
            table1_ki: p.ki,
            tuned,
            table1_run,
            tuned_run,
        });
    }
    let mut timings = vec![("presets".to_string(), started.elapsed().as_secs_f64())];
    let sweep = match (opts.sweep_betas.is_empty(), patients.first()) {
        (false, Some(first)) => {
            let started = std::time::Instant::now();
            progress(done, total, "β sweep");
            // Cycles the report recorded already (the orthosis share does not depend on β).
            let mut shares = std::collections::HashMap::new();
            for p in &patients {
                for g in [&p.table1_run, &p.tuned_run] {
                    let c = &g.nominal_summary;
                    shares.insert(gain_key(c.kp, c.ki), c.orthosis_share());
                }
            }
            let s = beta_sweep(
                fmu,
                &first.patient,
                &opts.sweep_betas,
                opts,
                cache,
                &mut shares,
            )?;
            done += 1;
            timings.push(("β sweep".to_string(), started.elapsed().as_secs_f64()));
            progress(
                done,
                total,
                &format!(
                    "β sweep: {} tuning, {} final-time simulations, {} recorded cycles",
                    s.tuning_simulations, s.final_time_simulations, s.recorded_cycles
                ),
            );
            Some(s)
        }
        _ => None,
    };
    let sensitivity = if opts.sensitivity.is_empty() {
        None
    } else {
        let started = std::time::Instant::now();
        progress(done, total, "sensitivity study");
        let ps: Vec<StudyPatient> = patients.iter().map(|p| p.patient.clone()).collect();
        let s = sensitivity(fmu, &ps, &opts.tune, &opts.sensitivity, cache)?;
        done += 1;
        timings.push(("sensitivity".to_string(), started.elapsed().as_secs_f64()));
        progress(
            done,
            total,
            &format!(
                "sensitivity: {} simulations",
                s.rows.iter().map(|r| r.simulations).sum::<usize>()
            ),
        );
        Some(s)
    };
    progress(done, total, "studies done");
    Ok(Report {
        patients,
        options: opts.clone(),
        sweep,
        sensitivity,
        timings,
    })
}

/// "N simulations" of a gain run's final-time search (for the progress messages).
fn final_time_count(g: &GainRun) -> String {
    match g.final_time.found() {
        Some(f) => format!("{} simulations", f.simulations),
        None => "no final time".to_string(),
    }
}

/// The columns of the summary table, one row per patient.
pub const TABLE_HEADER: [&str; 11] = [
    "patient",
    "β",
    "Table 1 k_p/k_i",
    "tuned k_p/k_i",
    "J (T1 / tuned)",
    "MISE nominal [rad²] (T1 / tuned)",
    "final time [s] (T1 / tuned)",
    "peak |T_o,knee| [N·m] (T1 / tuned)",
    "peak |P_m| [W] (T1 / tuned)",
    "max QP residual [N·m] (T1 / tuned)",
    "orthosis share of knee torque (T1 / tuned)",
];

impl Report {
    /// The table's cells, one row per patient, in [`TABLE_HEADER`] order.
    pub fn table_rows(&self) -> Vec<Vec<String>> {
        self.patients
            .iter()
            .map(|p| {
                let a = &p.table1_run.nominal_summary;
                let b = &p.tuned_run.nominal_summary;
                vec![
                    p.label.clone(),
                    format!("{}", p.patient.beta),
                    format!("{}/{}", p.table1_kp, p.table1_ki),
                    format!("{:.3}/{:.3}", p.tuned.kp, p.tuned.ki),
                    format!("{:.4} / {:.4}", a.cost, b.cost),
                    format!("{:.3e} / {:.3e}", a.mise, b.mise),
                    format!(
                        "{} / {}",
                        p.table1_run.final_time.cell(),
                        p.tuned_run.final_time.cell()
                    ),
                    format!(
                        "{:.1} / {:.1}",
                        a.peak_orthosis_knee_torque, b.peak_orthosis_knee_torque
                    ),
                    format!("{:.1} / {:.1}", a.peak_muscle_power, b.peak_muscle_power),
                    format!("{:.2e} / {:.2e}", a.max_residual, b.max_residual),
                    format!(
                        "{:.0} % / {:.0} %",
                        100.0 * a.orthosis_share(),
                        100.0 * b.orthosis_share()
                    ),
                ]
            })
            .collect()
    }

    /// The summary table as Markdown.
    pub fn table_markdown(&self) -> String {
        // A `|` inside a cell (|T_o|) would end the cell in Markdown.
        let header: Vec<String> = TABLE_HEADER.iter().map(|h| h.replace('|', "\\|")).collect();
        let mut s = format!("| {} |\n", header.join(" | "));
        s.push_str(&format!("|{}\n", "---|".repeat(TABLE_HEADER.len())));
        for r in self.table_rows() {
            s.push_str(&format!("| {} |\n", r.join(" | ")));
        }
        s
    }

    /// The summary table for a terminal: one block per patient, one line per column.
    pub fn table_text(&self) -> String {
        let rows = self.table_rows();
        let w = TABLE_HEADER
            .iter()
            .map(|h| h.chars().count())
            .max()
            .unwrap_or(0);
        let mut s = String::new();
        for r in rows {
            for (h, c) in TABLE_HEADER.iter().zip(&r) {
                let pad = w.saturating_sub(h.chars().count());
                s.push_str(&format!("  {h}{} {c}\n", " ".repeat(pad)));
            }
            s.push('\n');
        }
        s
    }
}

fn io_err(path: &Path, e: std::io::Error) -> StudyError {
    StudyError::Invalid(format!("cannot write {}: {e}", path.display()))
}

fn points(t: &[f64], y: &[f64], scale: f64) -> Vec<(f64, f64)> {
    t.iter().zip(y).map(|(t, y)| (*t, y * scale)).collect()
}

/// Time normalized to % of the cycle.
fn cycle_points(r: &SimulationResult, y: &[f64], scale: f64) -> Vec<(f64, f64)> {
    let tf = r.time.last().copied().unwrap_or(1.0).max(1e-12);
    r.time
        .iter()
        .zip(y)
        .map(|(t, y)| (100.0 * t / tf, y * scale))
        .collect()
}

fn knee_angle_plot(p: &PatientReport) -> StudyResult<Plot> {
    let deg = 180.0 / std::f64::consts::PI;
    let mut plot = Plot::new(
        format!(
            "{} (β = {}): knee angle vs reference",
            p.label, p.patient.beta
        ),
        "gait cycle [%]",
        "knee flexion [°]",
    );
    let r = &p.tuned_run.nominal;
    plot.add(
        Series::line(
            format!("reference ({NOMINAL_DURATION} s)"),
            cycle_points(r, column(r, "knee.angle_ref")?, deg),
            PALETTE[5],
        )
        .dotted(),
    );
    let runs = [
        (&p.tuned_run, "tuned", PALETTE[0], PALETTE[2]),
        (&p.table1_run, "Table 1", PALETTE[1], PALETTE[3]),
    ];
    for (g, name, c_nom, c_ft) in runs {
        let r = &g.nominal;
        plot.add(Series::line(
            format!(
                "{name} {}/{}, t_f = {:.3} s",
                fmt_gain(g.nominal_summary.kp),
                fmt_gain(g.nominal_summary.ki),
                NOMINAL_DURATION
            ),
            cycle_points(r, column(r, "knee.angle")?, deg),
            c_nom,
        ));
        if let (Some(f), Some(r)) = (g.final_time.found(), &g.at_final_time) {
            plot.add(
                Series::line(
                    format!("{name}, final time t_f = {:.3} s", f.final_time),
                    cycle_points(r, column(r, "knee.angle")?, deg),
                    c_ft,
                )
                .dashed(),
            );
        }
    }
    plot.x_range = Some((0.0, 100.0));
    Ok(plot)
}

fn fmt_gain(g: f64) -> String {
    if (g - g.round()).abs() < 1e-12 {
        format!("{g:.0}")
    } else {
        format!("{g:.2}")
    }
}

fn knee_torque_plot(p: &PatientReport) -> StudyResult<Plot> {
    let r = &p.tuned_run.nominal;
    let to = column(r, "orthosis.torque[2]")?;
    let tm = muscle_knee_torque(r)?;
    let total: Vec<f64> = to.iter().zip(&tm).map(|(a, b)| a + b).collect();
    let mut plot = Plot::new(
        format!(
            "{} (β = {}): knee torques, tuned gains {:.2}/{:.2}",
            p.label, p.patient.beta, p.tuned.kp, p.tuned.ki
        ),
        "time [s]",
        "knee torque [N·m] (flexion +)",
    );
    plot.add(Series::line(
        "orthosis T_o,knee",
        points(&r.time, to, 1.0),
        PALETTE[0],
    ));
    plot.add(Series::line(
        "muscles Σ d_knee,j F_j",
        points(&r.time, &tm, 1.0),
        PALETTE[1],
    ));
    plot.add(Series::line(
        "total (orthosis + muscles)",
        points(&r.time, &total, 1.0),
        PALETTE[5],
    ));
    plot.add(
        Series::line(
            "net (inverse dynamics)",
            points(&r.time, column(r, "joint.torque[2]")?, 1.0),
            PALETTE[2],
        )
        .dashed(),
    );
    Ok(plot)
}

fn final_time_plot(report: &Report) -> Plot {
    let mut plot = Plot::new(
        format!(
            "Final time (MISE < {} rad²) vs β",
            report.options.final_time.threshold
        ),
        "β (weight of the muscle-power term of J)",
        "final time [s]",
    );
    let pts = |f: fn(&PatientReport) -> &GainRun| -> Vec<(f64, f64)> {
        report
            .patients
            .iter()
            .map(|p| {
                (
                    p.patient.beta,
                    f(p).final_time.found().map_or(f64::NAN, |r| r.final_time),
                )
            })
            .collect()
    };
    plot.add(Series::line("Table 1 gains", pts(|p| &p.table1_run), PALETTE[1]).with_markers());
    plot.add(Series::line("tuned gains", pts(|p| &p.tuned_run), PALETTE[0]).with_markers());
    if let Some(sw) = &report.sweep {
        plot.add(
            Series::line(
                "tuned gains, β sweep",
                sw.rows
                    .iter()
                    .map(|r| {
                        (
                            r.beta,
                            r.final_time.found().map_or(f64::NAN, |f| f.final_time),
                        )
                    })
                    .collect(),
                PALETTE[2],
            )
            .dashed()
            .with_markers(),
        );
    }
    plot.x_range = Some((0.0, 1.0));
    plot.zero_line = false;
    plot.legend_left = true;
    plot
}

/// The files [`write`] produces for `report` (relative to its directory).
pub fn file_names(report: &Report) -> Vec<String> {
    let mut v = Vec::new();
    for p in &report.patients {
        for g in ["tuned", "table1"] {
            v.push(format!("{}_{g}.csv", p.id));
        }
        if p.tuned_run.at_final_time.is_some() {
            v.push(format!("{}_tuned_final_time.csv", p.id));
        }
        if p.table1_run.at_final_time.is_some() {
            v.push(format!("{}_table1_final_time.csv", p.id));
        }
        v.push(format!("{}_knee_angle.svg", p.id));
        v.push(format!("{}_knee_torques.svg", p.id));
        v.push(format!("{}_cost_map.svg", p.id));
    }
    v.push("final_time_vs_beta.svg".to_string());
    if png::AVAILABLE {
        let svgs: Vec<String> = v.iter().filter(|f| f.ends_with(".svg")).cloned().collect();
        v.extend(svgs.iter().map(|f| f.replace(".svg", ".png")));
    }
    v.push("report.md".to_string());
    v
}

/// Writes every file of the report into `dir` (created) and returns their paths.
pub fn write(report: &Report, dir: &Path) -> StudyResult<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let mut written = Vec::new();
    let mut svgs: Vec<(String, String)> = Vec::new();
    for p in &report.patients {
        let csvs = [
            (format!("{}_tuned.csv", p.id), Some(&p.tuned_run.nominal)),
            (format!("{}_table1.csv", p.id), Some(&p.table1_run.nominal)),
            (
                format!("{}_tuned_final_time.csv", p.id),
                p.tuned_run.at_final_time.as_ref(),
            ),
            (
                format!("{}_table1_final_time.csv", p.id),
                p.table1_run.at_final_time.as_ref(),
            ),
        ];
        for (name, r) in csvs {
            if let Some(r) = r {
                let path = dir.join(&name);
                r.write_csv(&path)?;
                written.push(path);
            }
        }
        svgs.push((
            format!("{}_knee_angle.svg", p.id),
            knee_angle_plot(p)?.to_svg(),
        ));
        svgs.push((
            format!("{}_knee_torques.svg", p.id),
            knee_torque_plot(p)?.to_svg(),
        ));
        svgs.push((
            format!("{}_cost_map.svg", p.id),
            cost_map_svg(
                &format!(
                    "{} (β = {}): J over the tuning grid",
                    p.label, p.patient.beta
                ),
                &report.options.tune,
                &p.tuned,
                (p.table1_kp, p.table1_ki),
            ),
        ));
    }
    svgs.push((
        "final_time_vs_beta.svg".to_string(),
        final_time_plot(report).to_svg(),
    ));
    for (name, svg) in &svgs {
        let path = dir.join(name);
        std::fs::write(&path, svg).map_err(|e| io_err(&path, e))?;
        written.push(path);
    }
    if png::AVAILABLE {
        for (name, svg) in &svgs {
            let path = dir.join(name.replace(".svg", ".png"));
            png::svg_to_png(svg, &path).map_err(StudyError::Invalid)?;
            written.push(path);
        }
    }
    let path = dir.join("report.md");
    std::fs::write(&path, markdown(report)).map_err(|e| io_err(&path, e))?;
    written.push(path);
    Ok(written)
}

fn markdown(report: &Report) -> String {
    let ext = if png::AVAILABLE { "png" } else { "svg" };
    let o = &report.options;
    let mut s = String::from("# kafo reproduction report\n\n");
    s.push_str(&format!(
        "Written by the main job (`cargo run --release`). Every run starts the loop on its \
         periodic orbit (`controller.periodic_start = true`), AIS C weakness, 1 ms communication \
         step. Tuning: J at t_f = {} s over k_p ∈ [{}, {}], k_i ∈ [{}, {}], {}×{} grid then \
         Nelder–Mead from the best {}. Final time: shortest t_f in [{}, {}] s from which on \
         every longer cycle has MISE < {} rad², to {} s. See docs/reproduction.md for the \
         comparison with the paper.\n\n",
        o.tune.duration,
        o.tune.kp_range.0,
        o.tune.kp_range.1,
        o.tune.ki_range.0,
        o.tune.ki_range.1,
        o.tune.grid.0,
        o.tune.grid.1,
        o.tune.starts,
        o.final_time.range.0,
        o.final_time.range.1,
        o.final_time.threshold,
        o.final_time.tolerance
    ));
    s.push_str(&report.table_markdown());
    s.push_str(
        "\nT1: paper Table 1 gains; tuned: this project's tuning. J, MISE, peaks, residual and \
         orthosis share at the nominal duration. Peak |P_m|: muscle power. QP residual: the \
         reserve torque muscles and orthosis could not supply (0 = feasible). Orthosis share: \
         ∫|T_o,knee|dt / (∫|T_o,knee|dt + ∫|Σ d_knee,j F_j|dt).\n\n## Plots\n\n",
    );
    for p in &report.patients {
        s.push_str(&format!(
            "- {}: [knee angle]({id}_knee_angle.{ext}), [knee torques]({id}_knee_torques.{ext}), \
             [cost map J(k_p, k_i)]({id}_cost_map.{ext}) (SVG: [angle]({id}_knee_angle.svg), \
             [torques]({id}_knee_torques.svg), [cost map]({id}_cost_map.svg)); CSV: \
             [tuned]({id}_tuned.csv), [Table 1]({id}_table1.csv)\n",
            p.label,
            id = p.id
        ));
    }
    s.push_str(&format!(
        "- [final time vs β](final_time_vs_beta.{ext}) ([SVG](final_time_vs_beta.svg))\n"
    ));
    if !png::AVAILABLE {
        s.push_str("\nPNG: not written (built without a rasterizer).\n");
    }
    s.push_str(
        "\nCost maps: J at every grid point of the tuning (log colour scale, grey = load sharing \
         infeasible), the grid optimum (square) where the local searches start, each \
         Nelder–Mead path (white; its start and every new best vertex), the tuned gains \
         (circle) and the paper's Table 1 gains (diamond).\n",
    );
    if let Some(sw) = &report.sweep {
        s.push_str(&sweep_markdown(sw));
    }
    if let Some(se) = &report.sensitivity {
        s.push_str(&sensitivity_markdown(se));
    }
    if !report.timings.is_empty() {
        let t: Vec<String> = report
            .timings
            .iter()
            .map(|(n, t)| format!("{n} {t:.1} s"))
            .collect();
        s.push_str(&format!("\nWall time of the studies: {}.\n", t.join(", ")));
    }
    for p in &report.patients {
        for (g, name) in [(&p.table1_run, "Table 1"), (&p.tuned_run, "tuned")] {
            if let Some(e) = g.final_time.not_found() {
                s.push_str(&format!("\n{} {name} gains: no final time: {e}\n", p.label));
            }
        }
    }
    s
}

/// The β sweep's table (Markdown).
pub fn sweep_markdown(sw: &BetaSweep) -> String {
    let mut s = String::from(
        "\n## β sweep\n\nTuned gains, the two terms of J at them, the final time (MISE < \
         threshold) and the orthosis share of the knee torque for β = 0, 0.1, …, 1 (the first \
         preset's patient); plotted in [final time vs β](final_time_vs_beta.svg). ",
    );
    s.push_str(&format!(
        "Simulations of the sweep: {} for the tunings (points no earlier tuning visited), {} \
         for the final-time searches (one per distinct gain pair), {} recorded cycles.\n\n",
        sw.tuning_simulations, sw.final_time_simulations, sw.recorded_cycles
    ));
    s.push_str(
        "| β | tuned k_p | tuned k_i | J | β-term (muscle) | (1−β)-term (tracking) | MISE [rad²] | final time [s] | orthosis share |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in &sw.rows {
        let tf = r.final_time.cell();
        s.push_str(&format!(
            "| {} | {:.3} | {:.3} | {:.5} | {:.5} | {:.5} | {:.3e} | {tf} | {:.0} % |\n",
            r.beta,
            r.tuned.kp,
            r.tuned.ki,
            r.tuned.cost,
            r.tuned.cost_muscle,
            r.tuned.cost_tracking,
            r.tuned.mise,
            100.0 * r.orthosis_share
        ));
    }
    s
}

/// The columns of the sensitivity table.
pub const SENSITIVITY_HEADER: [&str; 7] = [
    "change",
    "β",
    "tuned k_p/k_i",
    "J",
    "on the box corner",
    "simulations",
    "change's wall time [s]",
];

/// The sensitivity table's cells: one row per change and patient.
pub fn sensitivity_rows(se: &Sensitivity) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for r in &se.rows {
        for (k, (p, t)) in se.patients.iter().zip(&r.tunings).enumerate() {
            rows.push(vec![
                r.change.label().to_string(),
                format!("{}", p.beta),
                format!("{:.3}/{:.3}", t.kp, t.ki),
                format!("{:.5}", t.cost),
                if r.at_corner(k) { "yes" } else { "no" }.to_string(),
                format!("{}", t.simulations),
                format!("{:.1}", r.seconds),
            ]);
        }
    }
    rows
}

/// The conclusion the numbers give: which changes move optima off the corner, by how much,
/// and which give Table 1's ordering.
pub fn sensitivity_conclusion(se: &Sensitivity) -> String {
    let base = se.rows.iter().find(|r| r.change == Change::None);
    let mut lines = Vec::new();
    for r in se.rows.iter().filter(|r| r.change != Change::None) {
        let moved: Vec<String> = (0..r.tunings.len())
            .filter(|&k| !r.at_corner(k) && base.is_some_and(|b| b.at_corner(k)))
            .map(|k| {
                let t = &r.tunings[k];
                let b = base.map(|b| &b.tunings[k]);
                format!(
                    "β = {}: {:.3}/{:.3} (base {})",
                    se.patients[k].beta,
                    t.kp,
                    t.ki,
                    b.map_or("—".to_string(), |b| format!("{:.3}/{:.3}", b.kp, b.ki))
                )
            })
            .collect();
        let order = if r.ordered_like_table1() {
            "k_p and k_i both fall with β as in Table 1"
        } else {
            "not Table 1's ordering (k_p and k_i not both strictly falling with β)"
        };
        lines.push(format!(
            "- {}: {}; {order}.",
            r.change.label(),
            if moved.is_empty() {
                "moves no base corner optimum off its box corner".to_string()
            } else {
                format!("off the corner at {}", moved.join(", "))
            }
        ));
    }
    lines.join("\n") + "\n"
}

/// The sensitivity study's section (Markdown).
pub fn sensitivity_markdown(se: &Sensitivity) -> String {
    let mut s = String::from(
        "\n## Sensitivity of the tuning\n\nThe tuning of each preset under one change at a time \
         (src: cli/src/study/sensitivity.rs). Gains k_p [V/rad] / k_i [V/(rad·s)]; J in the \
         change's own form (the literal J in W²·s and rad²·s); corner: k_p at the box's upper \
         bound and k_i = 0; simulations: the tuning's own (the J-form changes reuse the base \
         cycles; the trajectory-changing ones search a 7 × 7 grid, then Nelder–Mead). Grid \
         points where the voltage-limited loop has no periodic orbit to start from count as \
         J = +∞.\n\n",
    );
    let header: Vec<String> = SENSITIVITY_HEADER.iter().map(|h| h.to_string()).collect();
    s.push_str(&format!("| {} |\n", header.join(" | ")));
    s.push_str(&format!("|{}\n", "---|".repeat(SENSITIVITY_HEADER.len())));
    for r in sensitivity_rows(se) {
        s.push_str(&format!("| {} |\n", r.join(" | ")));
    }
    s.push_str("\nWhat the numbers say:\n\n");
    s.push_str(&sensitivity_conclusion(se));
    s
}
