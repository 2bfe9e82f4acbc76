//! The paper's studies (SPEC §8) on the built KafoOrthosis FMU, through the Rust FMI
//! master: user-defined patients ([`patient_file`]), tuning of the PI gains ([`tune`]) and
//! the shortest cycle duration that keeps MISE under a threshold ([`final_time`]), and the
//! main job's reproduction report ([`report`], plots by [`svg_plot`]).
//!
//! Every simulation here is one gait cycle on a fresh FMU instance (instantiate, set the
//! parameters in initialization mode, fmi2DoStep at ≈ 1 ms up to t_f, read the metrics,
//! free), so independent simulations run in parallel with rayon, one instance per task.

pub mod final_time;
pub mod patient_file;
pub mod report;
pub mod svg_plot;
pub mod tune;

use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};

use kafo_fmu::model::kafo::AIS_C_WEAKNESS;
use kafo_fmu::model::patient::Patient;
use kafo_master::{Fmu, MasterError};

pub use final_time::{final_time, FinalTimeOptions, FinalTimeResult};
pub use patient_file::{load_patient_file, parse_patient_json};
pub use tune::{tune, TuneOptions, TuneResult};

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

    /// The FMU parameter assignments of the patient (β, mass, weakness, T*_o).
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
        p
    }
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

/// Runs single cycles of one patient on one FMU and counts them (thread-safe).
pub struct CycleRunner<'a> {
    fmu: &'a Fmu,
    parameters: Vec<(u32, f64)>,
    vr_kp: u32,
    vr_ki: u32,
    vr_duration: u32,
    vr_periodic: u32,
    periodic_start: bool,
    vr_metrics: [u32; 4],
    simulations: AtomicUsize,
}

impl<'a> CycleRunner<'a> {
    /// Resolves the variables once; fails if the FMU is not a KafoOrthosis FMU.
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
            parameters,
            vr_kp: vr("controller.kp")?,
            vr_ki: vr("controller.ki")?,
            vr_duration: vr("gait.duration")?,
            vr_periodic: vr("controller.periodic_start")?,
            periodic_start,
            vr_metrics: [
                vr("metrics.cost")?,
                vr("metrics.cost_muscle")?,
                vr("metrics.cost_tracking")?,
                vr("metrics.mise")?,
            ],
            simulations: AtomicUsize::new(0),
        })
    }

    /// Simulations run so far.
    pub fn simulations(&self) -> usize {
        self.simulations.load(Ordering::Relaxed)
    }

    /// One cycle of duration `duration` (= stop time) with gains (kp, ki), from t = 0 in
    /// steps of duration / round(duration / 1 ms).
    pub fn run(&self, kp: f64, ki: f64, duration: f64) -> StudyResult<CycleMetrics> {
        if !(kp.is_finite() && kp >= 0.0 && ki.is_finite() && ki >= 0.0) {
            return Err(StudyError::Invalid(format!(
                "gains must be finite and ≥ 0, got kp = {kp}, ki = {ki}"
            )));
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(StudyError::Invalid(format!(
                "cycle duration must be positive, got {duration}"
            )));
        }
        self.simulations.fetch_add(1, Ordering::Relaxed);
        let n = (duration / TARGET_STEP).round().max(1.0);
        let h = duration / n;
        let md = self.fmu.model_description();
        let mut inst = self.fmu.instantiate(&md.model_name, false, false)?;
        let tolerance = md.default_experiment.and_then(|d| d.tolerance);
        inst.setup_experiment(tolerance, 0.0, Some(duration))?;
        inst.enter_initialization_mode()?;
        let (vrs, values): (Vec<u32>, Vec<f64>) = self.parameters.iter().copied().unzip();
        inst.set_real(&vrs, &values)?;
        inst.set_real(
            &[self.vr_kp, self.vr_ki, self.vr_duration],
            &[kp, ki, duration],
        )?;
        inst.set_boolean(&[self.vr_periodic], &[self.periodic_start])?;
        inst.exit_initialization_mode()?;
        for k in 0..n as u64 {
            inst.do_step(k as f64 * h, h, true)?;
        }
        let mut m = [0.0; 4];
        inst.get_real(&self.vr_metrics, &mut m)?;
        inst.terminate()?;
        inst.free();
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
}
