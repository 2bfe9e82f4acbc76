//! The paper's studies (SPEC §8) on the built KafoOrthosis FMU, through the Rust FMI
//! master: user-defined patients ([`patient_file`]), tuning of the PI gains ([`tune`]) and
//! the shortest cycle duration that keeps MISE under a threshold ([`final_time`]), and the
//! main job's reproduction report ([`report`], plots by [`svg_plot`]).
//!
//! Every simulation here is one gait cycle on a fresh FMU instance (instantiate, set the
//! parameters in initialization mode, fmi2DoStep at ≈ 1 ms up to t_f, read the metrics,
//! free), so independent simulations run in parallel with rayon, one instance per task.

pub mod final_time;
pub mod heat_map;
pub mod patient_file;
pub mod report;
pub mod sensitivity;
pub mod svg_plot;
pub mod sweep;
pub mod tune;

use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use kafo_fmu::model::kafo::AIS_C_WEAKNESS;
use kafo_fmu::model::patient::Patient;
use kafo_master::{Fmu, MasterError};

pub use final_time::{
    final_time, final_time_with_cache, FinalTime, FinalTimeOptions, FinalTimeResult,
};
pub use patient_file::{
    load_patient_file, load_patient_file_with_mass, parse_patient_json,
    parse_patient_json_with_mass,
};
pub use tune::{tune, tune_with_cache, TuneOptions, TuneResult};

/// The nominal cycle duration: Winter's stride, toe-off to toe-off [s].
pub const NOMINAL_DURATION: f64 = 0.987;
/// The FMU's default maximal orthosis torque at hip, knee and ankle [N·m].
pub const DEFAULT_MAX_TORQUE: [f64; 3] = [100.0; 3];
/// Body mass of the paper's patient [kg].
pub const DEFAULT_BODY_MASS: f64 = 57.75;
/// Target communication step of the study simulations [s]; the actual step is
/// t_f / round(t_f / 1 ms), so that every cycle is a whole number of steps.
pub const TARGET_STEP: f64 = 1e-3;

/// What can go wrong in a study.
#[derive(Debug)]
pub enum StudyError {
    /// The FMU failed (or was given a value it rejects).
    Master(MasterError),
    /// Bad options, patient or search outcome, with a message.
    Invalid(String),
}

impl fmt::Display for StudyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StudyError::Master(e) => write!(f, "{e}"),
            StudyError::Invalid(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for StudyError {}

/// Ok if `value` is finite and > 0, else the error "`what` must be positive, got …".
pub(crate) fn require_positive(what: &str, value: f64) -> StudyResult<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(StudyError::Invalid(format!(
            "{what} must be positive, got {value}"
        )))
    }
}

impl From<MasterError> for StudyError {
    fn from(e: MasterError) -> Self {
        StudyError::Master(e)
    }
}

pub type StudyResult<T> = Result<T, StudyError>;

/// A patient as the studies use it: a preset of [`kafo_fmu::model::patient`] or a file.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyPatient {
    pub name: String,
    /// Weight β of the muscle-power term of J.
    pub beta: f64,
    /// Weakness factors p_j ∈ [0, 1], in the FMU's muscle order.
    pub weakness: [f64; 8],
    /// Body mass [kg].
    pub body_mass: f64,
    /// T*_o at hip, knee, ankle [N·m].
    pub orthosis_max_torque: [f64; 3],
    /// Body height [m] (`patient.height`); `None`: the FMU's default (the trial's, else
    /// Winter's subject), and the parameter is not set.
    pub height: Option<f64>,
    /// Segment lengths [m] in [`SEGMENTS`] order (`patient.<name>_length`,
    /// `patient.ankle_height`); `None`: not set (from the trial, else scaled with height).
    pub segments: [Option<f64>; 6],
}

/// The segments a study may set: (name in `--segment NAME=M` and the patient JSON's
/// "segments", FMU parameter).
pub const SEGMENTS: [(&str, &str); 6] = [
    ("thigh", "patient.thigh_length"),
    ("leg", "patient.leg_length"),
    ("hat", "patient.hat_length"),
    ("heel", "patient.heel_length"),
    ("toe", "patient.toe_length"),
    ("ankle_height", "patient.ankle_height"),
];

/// A `--segment NAME=M` value: the index in [`SEGMENTS`] and the length (finite, > 0 m).
pub fn parse_segment(s: &str) -> Result<(usize, f64), String> {
    let names: Vec<&str> = SEGMENTS.iter().map(|(n, _)| *n).collect();
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("needs NAME=M (NAME one of {}), got '{s}'", names.join(", ")))?;
    let name = name.trim();
    let k = names
        .iter()
        .position(|n| *n == name)
        .ok_or_else(|| format!("unknown segment '{name}' (known: {})", names.join(", ")))?;
    let v: f64 = value
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite() && *v > 0.0)
        .ok_or_else(|| {
            format!(
                "segment {name}: needs a length > 0 in m, got '{}'",
                value.trim()
            )
        })?;
    Ok((k, v))
}

/// The body a study's command line gives (`--body-mass`, `--height`, `--segment`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyOptions {
    pub body_mass: Option<f64>,
    pub height: Option<f64>,
    pub segments: [Option<f64>; 6],
}

/// Where the study's body mass came from, for the printout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MassSource {
    CommandLine,
    PatientFile,
    Trial,
    Default,
}

impl MassSource {
    pub fn label(self) -> &'static str {
        match self {
            MassSource::CommandLine => "--body-mass",
            MassSource::PatientFile => "the patient file",
            MassSource::Trial => "the trial's body_mass",
            MassSource::Default => "default",
        }
    }
}

/// The study's body: the command line's values over the patient's (from its file); the
/// mass, when neither gives it (`file_mass` is the file's `body_mass` if it has one), is the
/// trial's `body_mass` setting, else the default 57.75 kg. The trial's height and segment
/// lengths are not copied: the FMU reads them from the trial itself (`patient.height` and
/// the segment parameters stay unset unless the command line or the file gives them).
pub fn apply_body(
    patient: &mut StudyPatient,
    options: &BodyOptions,
    file_mass: Option<f64>,
    trial: Option<&kafo_fmu::model::gait::TrialBody>,
) -> MassSource {
    let trial_mass = trial.and_then(|t| t.body_mass);
    let (mass, source) = match (options.body_mass, file_mass, trial_mass) {
        (Some(m), _, _) => (m, MassSource::CommandLine),
        (None, Some(m), _) => (m, MassSource::PatientFile),
        (None, None, Some(m)) => (m, MassSource::Trial),
        (None, None, None) => (DEFAULT_BODY_MASS, MassSource::Default),
    };
    patient.body_mass = mass;
    if options.height.is_some() {
        patient.height = options.height;
    }
    for (slot, v) in patient.segments.iter_mut().zip(options.segments) {
        if v.is_some() {
            *slot = v;
        }
    }
    source
}

impl StudyPatient {
    /// The paper's AIS C patient with the given β.
    pub fn ais_c(beta: f64) -> Self {
        StudyPatient {
            name: "AIS C".to_string(),
            beta,
            weakness: AIS_C_WEAKNESS,
            body_mass: DEFAULT_BODY_MASS,
            orthosis_max_torque: DEFAULT_MAX_TORQUE,
            height: None,
            segments: [None; 6],
        }
    }

    /// A Table 1 preset (its gains are not part of the patient).
    pub fn from_preset(p: &Patient) -> Self {
        StudyPatient {
            name: p.name.to_string(),
            beta: p.beta,
            weakness: p.weakness,
            body_mass: p.body_mass,
            orthosis_max_torque: DEFAULT_MAX_TORQUE,
            height: None,
            segments: [None; 6],
        }
    }

    /// Ranges: β ∈ [0, 1], p_j ∈ [0, 1], mass > 0, T*_o ≥ 0, all finite.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.beta.is_finite() && (0.0..=1.0).contains(&self.beta)) {
            return Err(format!("beta must be in [0, 1], got {}", self.beta));
        }
        for (j, w) in self.weakness.iter().enumerate() {
            if !(w.is_finite() && (0.0..=1.0).contains(w)) {
                return Err(format!("weakness[{}] must be in [0, 1], got {w}", j + 1));
            }
        }
        if !(self.body_mass.is_finite() && self.body_mass > 0.0) {
            return Err(format!(
                "body_mass must be positive and finite, got {}",
                self.body_mass
            ));
        }
        let lengths = std::iter::once(("height", self.height))
            .chain(SEGMENTS.iter().map(|(n, _)| *n).zip(self.segments));
        for (name, v) in lengths {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(format!("{name} must be a length > 0 m, got {v}"));
                }
            }
        }
        for (j, t) in self.orthosis_max_torque.iter().enumerate() {
            if !(t.is_finite() && *t >= 0.0) {
                return Err(format!(
                    "orthosis_max_torque[{}] must be finite and ≥ 0, got {t}",
                    j + 1
                ));
            }
        }
        Ok(())
    }

    /// The FMU parameter assignments of the patient (β, mass, weakness, T*_o, and height and
    /// segment lengths where given).
    pub fn fmu_parameters(&self) -> Vec<(String, f64)> {
        let mut p = vec![
            ("cost.beta".to_string(), self.beta),
            ("patient.body_mass".to_string(), self.body_mass),
        ];
        for (j, w) in self.weakness.iter().enumerate() {
            p.push((format!("patient.weakness[{}]", j + 1), *w));
        }
        for (j, t) in self.orthosis_max_torque.iter().enumerate() {
            p.push((format!("orthosis.max_torque[{}]", j + 1), *t));
        }
        // The body's lengths only when given (an FMU without them keeps working otherwise).
        if let Some(h) = self.height {
            p.push(("patient.height".to_string(), h));
        }
        for ((_, name), v) in SEGMENTS.iter().zip(self.segments) {
            if let Some(v) = v {
                p.push((name.to_string(), v));
            }
        }
        p
    }
}

/// Model settings of a study besides the patient: the sensitivity study's changes that alter
/// the trajectory (none by default: the FMU's defaults).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ModelSettings {
    /// `motor.use_voltage_limit` = true with `motor.voltage_max` = this [V] (clamping
    /// anti-windup of the controller, model/src/controller.rs).
    pub voltage_limit: Option<f64>,
    /// `muscle.b_r` [1/s] (default 5.2; the paper prints 0.52).
    pub muscle_b_r: Option<f64>,
}

/// Which form of J a study minimizes; every form is a recombination of the integrals one
/// simulation reports ([`CycleEvaluation`]), so changing it needs no other trajectories.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum CostForm {
    /// SPEC §8: J = β ∫(P_m/P_ref)² dt + (1 − β) ∫(e/e_ref)² dt (`metrics.cost`).
    #[default]
    Normalized,
    /// The paper's eq. 13 as printed: P_ref = e_ref = 1, J = β ∫P_m² dt + (1 − β) ∫e² dt
    /// (W²·s and rad²·s added unnormalized).
    Literal,
    /// Muscle power as Σ_j (F_j v_j)² instead of (Σ_j F_j v_j)², same P_ref:
    /// J = β ∫Σ_j (F_j v_j)² dt / P_ref² + (1 − β) ∫(e/e_ref)² dt.
    PowerSumOfSquares,
}

/// The metrics of one simulated cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleMetrics {
    pub kp: f64,
    pub ki: f64,
    /// Cycle duration t_f = simulated time [s].
    pub duration: f64,
    /// J = cost_muscle + cost_tracking at t_f.
    pub cost: f64,
    pub cost_muscle: f64,
    pub cost_tracking: f64,
    /// MISE over the cycle [rad²].
    pub mise: f64,
}

/// The β-free result of one simulated cycle: what J, its two terms and MISE are made of.
///
/// The trajectory of a cycle does not depend on β (β only weighs the two integrals the FMU
/// accumulates: model/src/kafo.rs, `refresh_outputs`), so one evaluation serves every β:
/// J(β) = β·`muscle` + (1 − β)·`tracking` ([`CycleEvaluation::metrics`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleEvaluation {
    pub kp: f64,
    pub ki: f64,
    pub duration: f64,
    /// ∫ (P_m/P_ref)² dt [s] (unweighted; 0 with the human model off).
    pub muscle: f64,
    /// ∫ (e/e_ref)² dt [s] (unweighted).
    pub tracking: f64,
    /// MISE over the cycle [rad²].
    pub mise: f64,
    /// ∫ e² dt [rad²·s] (`metrics.squared_error_integral`).
    pub squared_error: f64,
    /// ∫ P_m² dt [W²·s] (`metrics.squared_power_integral`).
    pub squared_power: f64,
    /// ∫ Σ_j (F_j v_ce,j)² dt [W²·s] (`metrics.squared_power_sum_integral`).
    pub squared_power_sum: f64,
    /// P_ref the FMU used [W] (`cost.p_ref_used`).
    pub p_ref: f64,
    /// The FMU discarded a step (load sharing infeasible), or (`no_orbit`) found no periodic
    /// orbit to start from: J = +∞ for every β.
    pub discarded: bool,
    /// With the voltage limit the periodic start failed (fmi2ExitInitializationMode: "no
    /// periodic orbit found"; the limited loop oscillates off the reference's period).
    pub no_orbit: bool,
}

impl CycleEvaluation {
    /// The metrics with weight β; a discarded cycle gives J = +∞ and NaN terms.
    pub fn metrics(&self, beta: f64) -> CycleMetrics {
        self.metrics_for(beta, CostForm::Normalized)
    }

    /// The metrics with weight β and J of the given form.
    pub fn metrics_for(&self, beta: f64, form: CostForm) -> CycleMetrics {
        if self.discarded {
            return CycleMetrics {
                kp: self.kp,
                ki: self.ki,
                duration: self.duration,
                cost: f64::INFINITY,
                cost_muscle: f64::NAN,
                cost_tracking: f64::NAN,
                mise: f64::NAN,
            };
        }
        let (cost_muscle, cost_tracking) = match form {
            CostForm::Normalized => (beta * self.muscle, (1.0 - beta) * self.tracking),
            CostForm::Literal => (beta * self.squared_power, (1.0 - beta) * self.squared_error),
            // As the FMU forms its muscle term: β · integral / (P_ref · P_ref).
            CostForm::PowerSumOfSquares => (
                beta * self.squared_power_sum / (self.p_ref * self.p_ref),
                (1.0 - beta) * self.tracking,
            ),
        };
        CycleMetrics {
            kp: self.kp,
            ki: self.ki,
            duration: self.duration,
            cost: cost_tracking + cost_muscle,
            cost_muscle,
            cost_tracking,
            mise: self.mise,
        }
    }
}

/// Everything a cycle's trajectory depends on: the FMU (GUID and the loaded library), the
/// patient without β, the start, whether the human model is coupled in, duration and gains
/// (reals by their bit patterns).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct TrajectoryKey {
    guid: String,
    library: std::path::PathBuf,
    weakness: [u64; 8],
    body_mass: u64,
    orthosis_max_torque: [u64; 3],
    height: Option<u64>,
    segments: [Option<u64>; 6],
    periodic_start: bool,
    human: bool,
    voltage_limit: Option<u64>,
    muscle_b_r: Option<u64>,
    duration: u64,
    kp: u64,
    ki: u64,
    /// `gait.trial_file` and the FNV-1a of its text when the runner was made.
    trial: Option<(String, u64)>,
}

/// Evaluations of cycles shared between studies of one run (the three presets' tunings,
/// which differ only in β; the final-time searches; a β sweep), keyed by everything the
/// trajectory depends on. Thread-safe and single-flight: a thread asking for a cycle
/// another thread is simulating waits for that result, so every cycle is simulated once
/// and the simulation counts do not depend on thread timing.
#[derive(Debug, Default)]
pub struct EvaluationCache {
    map: std::sync::Mutex<
        std::collections::HashMap<TrajectoryKey, Arc<Mutex<Option<CycleEvaluation>>>>,
    >,
    hits: AtomicUsize,
    misses: AtomicUsize,
}

impl EvaluationCache {
    pub fn new() -> Self {
        Self::default()
    }

    /// Evaluations answered from the cache so far.
    pub fn hits(&self) -> usize {
        self.hits.load(Ordering::Relaxed)
    }

    /// Evaluations simulated so far.
    pub fn misses(&self) -> usize {
        self.misses.load(Ordering::Relaxed)
    }

    /// Distinct cycles stored.
    pub fn len(&self) -> usize {
        self.map
            .lock()
            .map(|m| {
                m.values()
                    .filter(|slot| slot.lock().is_ok_and(|e| e.is_some()))
                    .count()
            })
            .unwrap_or(0)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Whether the FMU refused to start because the voltage-limited loop has no periodic orbit
/// (its documented fmi2ExitInitializationMode error).
fn no_orbit(e: &MasterError) -> bool {
    matches!(
        e,
        MasterError::Status {
            function: "fmi2ExitInitializationMode",
            ..
        }
    ) && e
        .log()
        .iter()
        .any(|r| r.message.contains("no periodic orbit found"))
}

/// The β used when simulating for the cache: 0.5, so that the unweighted integrals are
/// exactly twice the FMU's two terms (scaling by 2 is exact in binary floating point).
const EVALUATION_BETA: f64 = 0.5;

/// Runs single cycles of one patient on one FMU and counts them (thread-safe).
pub struct CycleRunner<'a> {
    fmu: &'a Fmu,
    patient: StudyPatient,
    parameters: Vec<(u32, f64)>,
    vr_beta: u32,
    vr_kp: u32,
    vr_ki: u32,
    vr_duration: u32,
    vr_periodic: u32,
    vr_human: u32,
    vr_p_ref: u32,
    vr_voltage_limit: u32,
    vr_voltage_max: u32,
    vr_b_r: u32,
    periodic_start: bool,
    human: bool,
    model: ModelSettings,
    vr_metrics: [u32; 8],
    /// `gait.trial_file` (absolute) and the FNV-1a of its text.
    trial: Option<(String, u64)>,
    simulations: AtomicUsize,
    /// P_ref the FMU computed at initialization, per cycle duration (bits): it depends on
    /// the patient and t_f only, not on the gains, so [`CycleRunner::evaluate`] passes it as
    /// `cost.p_ref` after the first simulation instead of letting every initialization run
    /// the reference cycle again (the same value, so the same results bit for bit).
    p_ref: std::sync::Mutex<std::collections::HashMap<u64, f64>>,
}

impl<'a> CycleRunner<'a> {
    /// Resolves the variables once; fails if the FMU is not a KafoOrthosis FMU. The human
    /// model is on (see [`CycleRunner::with_human`]).
    pub fn new(fmu: &'a Fmu, patient: &StudyPatient, periodic_start: bool) -> StudyResult<Self> {
        patient.validate().map_err(StudyError::Invalid)?;
        let md = fmu.model_description();
        let vr = |n: &str| md.require(n).map(|v| v.value_reference);
        let parameters = patient
            .fmu_parameters()
            .into_iter()
            .map(|(n, v)| Ok((vr(&n)?, v)))
            .collect::<Result<Vec<_>, MasterError>>()?;
        Ok(CycleRunner {
            fmu,
            patient: patient.clone(),
            parameters,
            vr_beta: vr("cost.beta")?,
            vr_kp: vr("controller.kp")?,
            vr_ki: vr("controller.ki")?,
            vr_duration: vr("gait.duration")?,
            vr_periodic: vr("controller.periodic_start")?,
            vr_human: vr("human.enabled")?,
            vr_p_ref: vr("cost.p_ref")?,
            vr_voltage_limit: vr("motor.use_voltage_limit")?,
            vr_voltage_max: vr("motor.voltage_max")?,
            vr_b_r: vr("muscle.b_r")?,
            periodic_start,
            human: true,
            model: ModelSettings::default(),
            vr_metrics: [
                vr("metrics.cost")?,
                vr("metrics.cost_muscle")?,
                vr("metrics.cost_tracking")?,
                vr("metrics.mise")?,
                vr("cost.p_ref_used")?,
                vr("metrics.squared_error_integral")?,
                vr("metrics.squared_power_integral")?,
                vr("metrics.squared_power_sum_integral")?,
            ],
            trial: None,
            simulations: AtomicUsize::new(0),
            p_ref: Default::default(),
        })
    }

    /// Runs the cycles on a user gait trial (`gait.trial_file`, docs/gait-trials.md)
    /// instead of Winter's stride. The file is read and fitted here, so that a bad trial is
    /// reported (line and column) before any simulation; the FMU gets its absolute path.
    pub fn with_trial(mut self, file: &std::path::Path) -> StudyResult<Self> {
        let (name, fnv) = check_trial(file).map_err(StudyError::Invalid)?;
        if self
            .fmu
            .model_description()
            .require("gait.trial_file")
            .is_err()
        {
            return Err(StudyError::Invalid(
                "this FMU has no gait.trial_file parameter".to_string(),
            ));
        }
        self.trial = Some((name, fnv));
        Ok(self)
    }

    /// Sets `human.enabled` of the simulations. The knee loop does not depend on the human
    /// model (it only reads the loop's state), so MISE is the same bit for bit without it
    /// (cli/tests/studies.rs), the muscle term is 0, and no step is discarded.
    pub fn with_human(mut self, human: bool) -> Self {
        self.human = human;
        self
    }

    /// Sets the model settings of the simulations (voltage limit, B_r).
    pub fn with_model(mut self, model: ModelSettings) -> Self {
        self.model = model;
        self
    }

    /// Simulations run so far.
    pub fn simulations(&self) -> usize {
        self.simulations.load(Ordering::Relaxed)
    }

    /// One cycle of duration `duration` (= stop time) with gains (kp, ki) and the patient's
    /// β, from t = 0 in steps of duration / round(duration / 1 ms).
    pub fn run(&self, kp: f64, ki: f64, duration: f64) -> StudyResult<CycleMetrics> {
        let m = self.simulate(kp, ki, duration, self.patient.beta, None)?;
        Ok(CycleMetrics {
            kp,
            ki,
            duration,
            cost: m[0],
            cost_muscle: m[1],
            cost_tracking: m[2],
            mise: m[3],
        })
    }

    /// The β-free evaluation of one cycle, from `cache` if it holds it, else simulated (with
    /// β = 0.5, the integrals recovered exactly) and stored. A discarded step gives a
    /// discarded evaluation (cached too). Returns whether it was simulated.
    pub fn evaluate(
        &self,
        kp: f64,
        ki: f64,
        duration: f64,
        cache: &EvaluationCache,
    ) -> StudyResult<(CycleEvaluation, bool)> {
        let p = &self.patient;
        let key = TrajectoryKey {
            guid: self.fmu.model_description().guid.clone(),
            library: self.fmu.library_path().to_path_buf(),
            weakness: p.weakness.map(f64::to_bits),
            body_mass: p.body_mass.to_bits(),
            orthosis_max_torque: p.orthosis_max_torque.map(f64::to_bits),
            height: p.height.map(f64::to_bits),
            segments: p.segments.map(|v| v.map(f64::to_bits)),
            periodic_start: self.periodic_start,
            human: self.human,
            voltage_limit: self.model.voltage_limit.map(f64::to_bits),
            muscle_b_r: self.model.muscle_b_r.map(f64::to_bits),
            duration: duration.to_bits(),
            kp: kp.to_bits(),
            ki: ki.to_bits(),
            trial: self.trial.clone(),
        };
        // The key's slot; held locked while simulating, so a second thread asking for the
        // same cycle waits and then reads it (a failed simulation leaves it empty).
        let slot = {
            let mut map = cache.map.lock().map_err(|_| {
                StudyError::Invalid("evaluation cache poisoned (a thread panicked)".into())
            })?;
            Arc::clone(map.entry(key).or_default())
        };
        let mut slot = slot.lock().map_err(|_| {
            StudyError::Invalid("evaluation cache poisoned (a thread panicked)".into())
        })?;
        if let Some(e) = *slot {
            cache.hits.fetch_add(1, Ordering::Relaxed);
            return Ok((e, false));
        }
        cache.misses.fetch_add(1, Ordering::Relaxed);
        let known_p_ref = self
            .p_ref
            .lock()
            .ok()
            .and_then(|m| m.get(&duration.to_bits()).copied());
        let e = match self.simulate(kp, ki, duration, EVALUATION_BETA, known_p_ref) {
            Ok(m) => CycleEvaluation {
                kp,
                ki,
                duration,
                muscle: 2.0 * m[1],
                tracking: 2.0 * m[2],
                mise: m[3],
                squared_error: m[5],
                squared_power: m[6],
                squared_power_sum: m[7],
                p_ref: m[4],
                discarded: false,
                no_orbit: false,
            },
            // The FMU discards a step when the load sharing has no solution (the QP is
            // infeasible at these kinematics).
            Err(StudyError::Master(e))
                if e.status() == Some(kafo_master::types::fmi2Discard) || no_orbit(&e) =>
            {
                CycleEvaluation {
                    kp,
                    ki,
                    duration,
                    muscle: f64::NAN,
                    tracking: f64::NAN,
                    mise: f64::NAN,
                    squared_error: f64::NAN,
                    squared_power: f64::NAN,
                    squared_power_sum: f64::NAN,
                    p_ref: f64::NAN,
                    discarded: true,
                    no_orbit: no_orbit(&e),
                }
            }
            Err(e) => return Err(e),
        };
        *slot = Some(e);
        Ok((e, true))
    }

    /// Simulates one cycle with weight `beta` (and `cost.p_ref` = `p_ref` if given, else
    /// automatic); returns metrics.cost, .cost_muscle, .cost_tracking, .mise at the end,
    /// cost.p_ref_used, and metrics.squared_error_integral, .squared_power_integral,
    /// .squared_power_sum_integral.
    fn simulate(
        &self,
        kp: f64,
        ki: f64,
        duration: f64,
        beta: f64,
        p_ref: Option<f64>,
    ) -> StudyResult<[f64; 8]> {
        if !(kp.is_finite() && kp >= 0.0 && ki.is_finite() && ki >= 0.0) {
            return Err(StudyError::Invalid(format!(
                "gains must be finite and ≥ 0, got kp = {kp}, ki = {ki}"
            )));
        }
        require_positive("cycle duration", duration)?;
        self.simulations.fetch_add(1, Ordering::Relaxed);
        let n = (duration / TARGET_STEP).round().max(1.0);
        let h = duration / n;
        let md = self.fmu.model_description();
        let mut inst = self.fmu.instantiate(&md.model_name, false, false)?;
        // Every batch of set calls before initialization restarts the model (periodic
        // orbit, human model at t = 0), so the values go in few batches and before
        // fmi2SetupExperiment (FMI 2.0 allows setting them once instantiated): periodic
        // start and human model off while the reals and the trial go in (no orbit for the default gains,
        // no human model for the default patient), then the booleans, so the orbit is
        // computed once and the later restarts reuse it (the same values, bit for bit).
        inst.set_boolean(&[self.vr_periodic, self.vr_human], &[false, false])?;
        let (mut vrs, mut values): (Vec<u32>, Vec<f64>) = self.parameters.iter().copied().unzip();
        vrs.extend([self.vr_beta, self.vr_kp, self.vr_ki, self.vr_duration]);
        values.extend([beta, kp, ki, duration]);
        if let Some(p) = p_ref {
            vrs.push(self.vr_p_ref);
            values.push(p);
        }
        if let Some(v) = self.model.voltage_limit {
            vrs.push(self.vr_voltage_max);
            values.push(v);
        }
        if let Some(b) = self.model.muscle_b_r {
            vrs.push(self.vr_b_r);
            values.push(b);
        }
        inst.set_real(&vrs, &values)?;
        if let Some((file, _)) = &self.trial {
            inst.set_string_by_name("gait.trial_file", file)?;
        }
        let mut bools = vec![
            (self.vr_periodic, self.periodic_start),
            (self.vr_human, self.human),
        ];
        if self.model.voltage_limit.is_some() {
            bools.push((self.vr_voltage_limit, true));
        }
        let (bvrs, bvalues): (Vec<u32>, Vec<bool>) = bools.into_iter().unzip();
        inst.set_boolean(&bvrs, &bvalues)?;
        let tolerance = md.default_experiment.and_then(|d| d.tolerance);
        inst.setup_experiment(tolerance, 0.0, Some(duration))?;
        inst.enter_initialization_mode()?;
        inst.exit_initialization_mode()?;
        if p_ref.is_none() && self.human {
            let mut p = [0.0];
            inst.get_real(&[self.vr_metrics[4]], &mut p)?;
            if let Ok(mut m) = self.p_ref.lock() {
                m.entry(duration.to_bits()).or_insert(p[0]);
            }
        }
        for k in 0..n as u64 {
            inst.do_step(k as f64 * h, h, true)?;
        }
        let mut m = [0.0; 8];
        inst.get_real(&self.vr_metrics, &mut m)?;
        inst.terminate()?;
        inst.free();
        Ok(m)
    }
}

/// Reads and fits a gait trial as the FMU will (errors name the file, line and column);
/// returns its absolute path (the FMU resolves relative names against its resources, not
/// the working directory) and the FNV-1a of its text.
pub fn check_trial(file: &std::path::Path) -> Result<(String, u64), String> {
    let t = load_trial_file(file)?;
    Ok((t.path, t.fnv))
}

/// A trial file read and fitted as the FMU will.
#[derive(Clone, Debug)]
pub struct LoadedTrial {
    /// The absolute path (UTF-8), as `gait.trial_file` gets it.
    pub path: String,
    /// FNV-1a of the text.
    pub fnv: u64,
    pub fit: kafo_fmu::model::gait::trial::TrialFit,
}

impl LoadedTrial {
    /// The plausibility warnings, one line each, as the CLI prints them on stderr:
    /// `warning: trial FILE: line …`.
    pub fn warning_lines(&self) -> Vec<String> {
        self.fit
            .warnings
            .iter()
            .map(|w| format!("warning: trial {}: {w}", self.path))
            .collect()
    }
}

/// Reads and fits a gait trial as the FMU will (errors name the file, line and column),
/// with its plausibility warnings.
pub fn load_trial_file(file: &std::path::Path) -> Result<LoadedTrial, String> {
    let abs = std::path::absolute(file).map_err(|e| format!("trial {}: {e}", file.display()))?;
    let text = std::fs::read_to_string(&abs)
        .map_err(|e| format!("cannot read trial {}: {e}", abs.display()))?;
    let fit = kafo_fmu::model::gait::trial::load_trial(
        &text,
        &kafo_fmu::model::gait::GaitTrajectory::winter(),
    )
    .map_err(|e| format!("trial {}: {e}", abs.display()))?;
    let path = abs
        .to_str()
        .ok_or_else(|| format!("trial path {} is not UTF-8", abs.display()))?
        .to_string();
    Ok(LoadedTrial {
        path,
        fnv: kafo_fmu::model::gait::fit::fnv1a64(text.as_bytes()),
        fit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_options_parse_and_name_the_mistake() {
        assert_eq!(parse_segment("thigh=0.43"), Ok((0, 0.43)));
        assert_eq!(parse_segment("ankle_height = 0.07"), Ok((5, 0.07)));
        for (bad, says) in [
            (
                "shank=0.4",
                "unknown segment 'shank' (known: thigh, leg, hat, heel, toe, ankle_height)",
            ),
            ("leg", "needs NAME=M"),
            ("leg=-1", "needs a length > 0 in m, got '-1'"),
            ("leg=x", "got 'x'"),
        ] {
            let e = parse_segment(bad).unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    /// Command line over file over trial over default, for the mass; height and segments
    /// only from the command line or the file (the FMU reads the trial's itself).
    #[test]
    fn body_precedence() {
        let trial = kafo_fmu::model::gait::TrialBody {
            body_mass: Some(72.6),
            height: Some(1.8),
            ..Default::default()
        };
        let mut p = StudyPatient::ais_c(0.5);
        let src = apply_body(&mut p, &BodyOptions::default(), None, Some(&trial));
        assert_eq!(
            (p.body_mass, src, p.height),
            (72.6, MassSource::Trial, None)
        );
        let src = apply_body(&mut p, &BodyOptions::default(), Some(70.0), Some(&trial));
        assert_eq!((p.body_mass, src), (70.0, MassSource::PatientFile));
        let opts = BodyOptions {
            body_mass: Some(80.0),
            height: Some(1.7),
            segments: [None, Some(0.45), None, None, None, None],
        };
        let src = apply_body(&mut p, &opts, Some(70.0), Some(&trial));
        assert_eq!((p.body_mass, src), (80.0, MassSource::CommandLine));
        assert_eq!((p.height, p.segments[1]), (Some(1.7), Some(0.45)));
        let mut q = StudyPatient::ais_c(0.5);
        let src = apply_body(&mut q, &BodyOptions::default(), None, None);
        assert_eq!((q.body_mass, src), (DEFAULT_BODY_MASS, MassSource::Default));
        assert_eq!(q, StudyPatient::ais_c(0.5));
    }
}
