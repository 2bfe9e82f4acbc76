//! One FMU instance behind an `fmi2Component`: the state machine, logging and the
//! dispatch of checked calls to the model's [`Slave`].

use std::ffi::{c_char, CStr, CString};
use std::path::PathBuf;

use super::snapshot::Snapshot;
use super::state_machine::{self as state, State};
use super::types::*;
use crate::fmu::model_description::LOG_CATEGORIES;
use crate::fmu::slave::{SavedModel, Slave, StepOutcome};
use crate::fmu::variables::SetContext;

/// Marks a live instance; checked on every call to catch foreign or freed pointers early.
pub const MAGIC: u64 = 0x4b41_464f_464d_5532; // "KAFOFMU2"

/// Relative tolerance on `currentCommunicationPoint` against the instance's own time.
pub const TIME_TOLERANCE: f64 = 1e-9;

pub struct Instance {
    pub magic: u64,
    pub name: CString,
    callbacks: fmi2CallbackFunctions,
    logging_on: bool,
    categories: [bool; LOG_CATEGORIES.len()],
    pub state: State,
    pub slave: Box<dyn Slave>,
    pub resource_dir: Option<PathBuf>,
    /// Set when a step was refused because the simulation must end (past the stop time).
    pub(super) terminate_requested: bool,
    /// The FMU states this instance handed out (fmi2GetFMUstate, fmi2DeSerializeFMUstate),
    /// freed by fmi2FreeFMUstate or with the instance. Boxed: the box's address is the
    /// fmi2FMUstate handed out, so it must not move when the list grows.
    #[allow(clippy::vec_box)]
    pub(super) fmu_states: Vec<Box<Snapshot>>,
    /// Backing store of the strings handed out by fmi2GetString / fmi2GetStringStatus.
    strings: Vec<CString>,
    /// The model before the current step (reused buffer), restored when a step fails.
    pre_step: Option<SavedModel>,
}

fn sanitize(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).unwrap_or_default()
}

impl Instance {
    pub fn new(
        name: CString,
        callbacks: fmi2CallbackFunctions,
        logging_on: bool,
        slave: Box<dyn Slave>,
        resource_dir: Option<PathBuf>,
    ) -> Self {
        Instance {
            magic: MAGIC,
            name,
            callbacks,
            logging_on,
            categories: [true; LOG_CATEGORIES.len()],
            state: State::Instantiated,
            slave,
            resource_dir,
            terminate_requested: false,
            fmu_states: Vec::new(),
            strings: Vec::new(),
            pre_step: None,
        }
    }

    /// Sends a message to the master's logger with a "%s" format, so that '%' in the text is
    /// never interpreted. Problems are always reported; events only with debug logging on.
    pub fn log(&self, status: fmi2Status, category: &str, text: &str) {
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        let is_problem = status != fmi2OK;
        let enabled = LOG_CATEGORIES
            .iter()
            .position(|(n, _)| *n == category)
            .is_some_and(|i| self.categories[i]);
        if !(is_problem || self.logging_on && enabled) {
            return;
        }
        let category = sanitize(category);
        let text = sanitize(text);
        // SAFETY: the master promised a valid logger for the instance's lifetime; every
        // pointer passed is a NUL-terminated string that lives across the call.
        unsafe {
            logger(
                self.callbacks.componentEnvironment,
                self.name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }

    pub fn log_status(&self, status: fmi2Status, text: &str) {
        let category = match status {
            fmi2Warning => "logStatusWarning",
            fmi2Discard => "logStatusDiscard",
            fmi2Error => "logStatusError",
            fmi2Fatal => "logStatusFatal",
            _ => "logEvents",
        };
        self.log(status, category, text);
    }

    /// Logs `text` as an error of `function` and returns fmi2Error.
    pub fn error(&self, function: &str, text: &str) -> fmi2Status {
        self.log_status(fmi2Error, &format!("{function}: {text}"));
        fmi2Error
    }

    /// The state check every function starts with.
    pub fn require(&self, function: &str, allowed: &[State]) -> Result<(), fmi2Status> {
        if allowed.contains(&self.state) {
            Ok(())
        } else {
            Err(self.error(
                function,
                &format!(
                    "illegal call in state {} (allowed in: {})",
                    self.state,
                    state::names(allowed)
                ),
            ))
        }
    }

    /// Escalation: fmi2Error puts the instance in the error state, fmi2Fatal in fatal.
    pub fn escalate(&mut self, status: fmi2Status) -> fmi2Status {
        match status {
            fmi2Error if self.state != State::Fatal => self.state = State::Error,
            fmi2Fatal => self.state = State::Fatal,
            _ => {}
        }
        status
    }

    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> fmi2Status {
        let mut indices = Vec::with_capacity(categories.len());
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) => indices.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    self.log_status(
                        fmi2Warning,
                        &format!("fmi2SetDebugLogging: unknown log category '{c}' (known: {}); nothing changed", known.join(", ")),
                    );
                    return fmi2Warning;
                }
            }
        }
        self.logging_on = logging_on;
        if indices.is_empty() {
            self.categories = [logging_on; LOG_CATEGORIES.len()];
        } else {
            for i in indices {
                self.categories[i] = logging_on;
            }
        }
        fmi2OK
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> fmi2Status {
        const F: &str = "fmi2SetupExperiment";
        if !start_time.is_finite() {
            return self.error(F, &format!("startTime must be finite, got {start_time}"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return self.error(
                    F,
                    &format!("stopTime {stop} must be finite and >= startTime {start_time}"),
                );
            }
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return self.error(F, &format!("tolerance must be finite and > 0, got {tol}"));
            }
            // The knee loop is integrated to ~1e-10 rad regardless; nothing to tighten.
        }
        self.slave.setup_experiment(start_time, stop_time);
        fmi2OK
    }

    pub fn exit_initialization(&mut self) -> fmi2Status {
        match self.slave.exit_initialization() {
            Ok(warnings) => {
                self.state = State::StepComplete;
                for w in &warnings {
                    self.log_status(fmi2Warning, &format!("fmi2ExitInitializationMode: {w}"));
                }
                for c in self.slave.init_conditions() {
                    self.log(
                        fmi2Warning,
                        "logStatusWarning",
                        &format!("fmi2ExitInitializationMode: {c}"),
                    );
                }
                for n in self.slave.init_notes() {
                    self.log(
                        fmi2OK,
                        "logEvents",
                        &format!("fmi2ExitInitializationMode: {n}"),
                    );
                }
                self.log(fmi2OK, "logEvents", "initialization done");
                if warnings.is_empty() {
                    fmi2OK
                } else {
                    fmi2Warning
                }
            }
            Err(msg) => self.error("fmi2ExitInitializationMode", &msg),
        }
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        const F: &str = "fmi2DoStep";
        let now = self.slave.time();
        if !(h.is_finite() && h > 0.0) {
            return self.error(
                F,
                &format!("communicationStepSize must be finite and > 0, got {h}"),
            );
        }
        if !t.is_finite() || (t - now).abs() > TIME_TOLERANCE * now.abs().max(1.0) {
            return self.error(
                F,
                &format!("currentCommunicationPoint {t} does not match the instance time {now} (tolerance {TIME_TOLERANCE} relative)"),
            );
        }
        if let Some(stop) = self.slave.experiment().stop_time {
            if t + h > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                self.terminate_requested = true;
                self.state = State::StepFailed;
                self.log_status(
                    fmi2Discard,
                    &format!(
                        "{F}: step to {} goes past the stop time {stop}; simulation must end",
                        t + h
                    ),
                );
                return fmi2Discard;
            }
        }
        // The model before the step, so that a failed step leaves the last good values.
        if let Err(e) = self.slave.checkpoint(&mut self.pre_step) {
            return self.error(F, &format!("internal error: {e}"));
        }
        let mut outcome = self.slave.do_step(t, h);
        if matches!(
            outcome,
            StepOutcome::Ok | StepOutcome::Condition(_) | StepOutcome::Warning(_)
        ) {
            if let Some((name, value)) = self.slave.non_finite_output() {
                outcome = StepOutcome::Discard(format!(
                    "numerical fault: output '{name}' would be {value} after the step from {t} to {}",
                    t + h
                ));
            }
        }
        match outcome {
            StepOutcome::Ok => fmi2OK,
            StepOutcome::Condition(msg) => {
                self.log(fmi2Warning, "logStatusWarning", &format!("{F}: {msg}"));
                fmi2OK
            }
            StepOutcome::Warning(msg) => {
                self.log_status(fmi2Warning, &format!("{F}: {msg}"));
                fmi2Warning
            }
            StepOutcome::Discard(msg) => {
                self.restore_pre_step();
                self.state = State::StepFailed;
                self.log_status(
                    fmi2Discard,
                    &format!("{F}: {msg}; the instance stays at time {now} with the outputs of before the step"),
                );
                fmi2Discard
            }
            StepOutcome::Error(msg) => self.error(F, &msg),
        }
    }

    /// Back to the model as it was before the step that failed.
    fn restore_pre_step(&mut self) {
        if let Some(saved) = self.pre_step.as_ref() {
            // Cannot fail: the checkpoint was made by this slave.
            let _ = self.slave.rollback(saved);
        }
    }

    pub fn reset(&mut self) {
        self.slave.reset();
        self.state = State::Instantiated;
        self.terminate_requested = false;
        self.strings.clear();
    }

    pub fn set_context(&self) -> SetContext {
        match self.state {
            State::Instantiated => SetContext::Instantiated,
            State::InitializationMode => SetContext::InitializationMode,
            _ => SetContext::StepComplete,
        }
    }

    /// Keeps `s` alive until the next string call and returns its pointer.
    pub fn hand_out_strings(&mut self, values: Vec<String>) -> Vec<*const c_char> {
        self.strings = values.iter().map(|s| sanitize(s)).collect();
        self.strings.iter().map(|s| s.as_ptr()).collect()
    }

    pub fn terminate_requested(&self) -> bool {
        self.terminate_requested
    }

    pub fn name_str(&self) -> String {
        self.name.to_string_lossy().into_owned()
    }
}

/// Reads a C string argument; `None` for NULL.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string.
pub unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    if p.is_null() {
        None
    } else {
        Some(CStr::from_ptr(p))
    }
}
