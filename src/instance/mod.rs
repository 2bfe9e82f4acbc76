//! One FMU instance behind an `fmi2Component` or an `fmi3Instance`: the state machine,
//! logging, status escalation and the dispatch of checked calls to the model's [`Slave`].
//! Both C interfaces (`crate::fmi2`, `crate::fmi3`) share it; what differs between them
//! (the logger's signature, the status type's name) is in [`Logger`] and [`Status`].

pub(crate) mod calls;
pub mod snapshot;
pub mod state;
pub mod uri;

use std::ffi::{c_char, CStr, CString};
use std::path::PathBuf;

use kafo_fmi2_types::fmi2CallbackFunctions;
use kafo_fmi3_types::{fmi3InstanceEnvironment, fmi3LogMessageCallback};
use snapshot::Snapshot;
use state::State;

use crate::fmu::model_description::LOG_CATEGORIES;
use crate::fmu::slave::{SavedModel, Slave, StepOutcome};
use crate::fmu::variables::SetContext;

/// A function's status, as both interfaces number it (fmi2Status and fmi3Status share
/// the values 0–4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    /// The C value (fmi2Status or fmi3Status).
    pub fn code(self) -> i32 {
        self as i32
    }
}

/// The master's logger, as each interface passes it.
#[derive(Clone, Copy)]
pub enum Logger {
    Fmi2(fmi2CallbackFunctions),
    Fmi3 {
        environment: fmi3InstanceEnvironment,
        log_message: fmi3LogMessageCallback,
    },
}

impl Logger {
    /// Sends `text` under `category` (the FMI 2.0 logger with a "%s" format, so that '%'
    /// in the text is never interpreted).
    pub fn send(&self, name: &CStr, status: Status, category: &str, text: &str) {
        let category = sanitize(category);
        let text = sanitize(text);
        // SAFETY: the master promised a valid logger for the instance's lifetime; every
        // pointer passed is a NUL-terminated string that lives across the call.
        unsafe {
            match *self {
                Logger::Fmi2(f) => {
                    if let Some(logger) = f.logger {
                        logger(
                            f.componentEnvironment,
                            name.as_ptr(),
                            status.code(),
                            category.as_ptr(),
                            c"%s".as_ptr(),
                            text.as_ptr(),
                        );
                    }
                }
                Logger::Fmi3 {
                    environment,
                    log_message: Some(log),
                } => log(environment, status.code(), category.as_ptr(), text.as_ptr()),
                Logger::Fmi3 { .. } => {}
            }
        }
    }
}

/// The log category of a problem status.
pub fn status_category(status: Status) -> &'static str {
    match status {
        Status::Warning => "logStatusWarning",
        Status::Discard => "logStatusDiscard",
        Status::Error => "logStatusError",
        Status::Fatal => "logStatusFatal",
        Status::Ok => "logEvents",
    }
}

/// Marks a live instance; checked on every call to catch foreign or freed pointers early.
pub const MAGIC: u64 = 0x4b41_464f_464d_5532; // "KAFOFMU2"

/// Relative tolerance on `currentCommunicationPoint` against the instance's own time.
pub const TIME_TOLERANCE: f64 = 1e-9;

pub struct Instance {
    pub magic: u64,
    pub name: CString,
    logger: Logger,
    logging_on: bool,
    categories: [bool; LOG_CATEGORIES.len()],
    pub state: State,
    pub slave: Box<dyn Slave>,
    pub resource_dir: Option<PathBuf>,
    /// Set when a step was refused because the simulation must end (past the stop time).
    pub(crate) terminate_requested: bool,
    /// The FMU states this instance handed out (fmi2GetFMUstate, fmi2DeSerializeFMUstate),
    /// freed by fmi2FreeFMUstate or with the instance. Boxed: the box's address is the
    /// fmi2FMUstate handed out, so it must not move when the list grows.
    #[allow(clippy::vec_box)]
    pub(crate) fmu_states: Vec<Box<Snapshot>>,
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
        logger: Logger,
        logging_on: bool,
        slave: Box<dyn Slave>,
        resource_dir: Option<PathBuf>,
    ) -> Self {
        Instance {
            magic: MAGIC,
            name,
            logger,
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

    /// Sends a message to the master's logger. Problems are always reported; events only
    /// with debug logging on.
    pub fn log(&self, status: Status, category: &str, text: &str) {
        let enabled = LOG_CATEGORIES
            .iter()
            .position(|(n, _)| *n == category)
            .is_some_and(|i| self.categories[i]);
        if status != Status::Ok || self.logging_on && enabled {
            self.logger.send(&self.name, status, category, text);
        }
    }

    /// A life-cycle event, under logEvents.
    pub fn log_event(&self, text: &str) {
        self.log(Status::Ok, "logEvents", text);
    }

    pub fn log_status(&self, status: Status, text: &str) {
        self.log(status, status_category(status), text);
    }

    /// Logs `text` as an error of `function` and returns Error.
    pub fn error(&self, function: &str, text: &str) -> Status {
        self.log_status(Status::Error, &format!("{function}: {text}"));
        Status::Error
    }

    /// The state check every function starts with.
    pub fn require(&self, function: &str, allowed: &[State]) -> Result<(), Status> {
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

    /// Escalation: Error puts the instance in the error state, Fatal in fatal.
    pub fn escalate(&mut self, status: Status) -> Status {
        match status {
            Status::Error if self.state != State::Fatal => self.state = State::Error,
            Status::Fatal => self.state = State::Fatal,
            _ => {}
        }
        status
    }

    pub fn set_debug_logging(
        &mut self,
        function: &str,
        logging_on: bool,
        categories: &[&str],
    ) -> Status {
        let mut indices = Vec::with_capacity(categories.len());
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) => indices.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    self.log_status(
                        Status::Warning,
                        &format!(
                            "{function}: unknown log category '{c}' (known: {}); nothing changed",
                            known.join(", ")
                        ),
                    );
                    return Status::Warning;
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
        Status::Ok
    }

    /// fmi2SetupExperiment, and the experiment part of fmi3EnterInitializationMode.
    pub fn setup_experiment(
        &mut self,
        function: &str,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        if !start_time.is_finite() {
            return self.error(
                function,
                &format!("startTime must be finite, got {start_time}"),
            );
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return self.error(
                    function,
                    &format!("stopTime {stop} must be finite and >= startTime {start_time}"),
                );
            }
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return self.error(
                    function,
                    &format!("tolerance must be finite and > 0, got {tol}"),
                );
            }
            // The knee loop is integrated to ~1e-10 rad regardless; nothing to tighten.
        }
        self.slave.setup_experiment(start_time, stop_time);
        Status::Ok
    }

    pub fn exit_initialization(&mut self, function: &str) -> Status {
        match self.slave.exit_initialization() {
            Ok(warnings) => {
                self.state = State::StepComplete;
                for w in &warnings {
                    self.log_status(Status::Warning, &format!("{function}: {w}"));
                }
                for c in self.slave.init_conditions() {
                    self.log(
                        Status::Warning,
                        "logStatusWarning",
                        &format!("{function}: {c}"),
                    );
                }
                for n in self.slave.init_notes() {
                    self.log_event(&format!("{function}: {n}"));
                }
                self.log_event("initialization done");
                if warnings.is_empty() {
                    Status::Ok
                } else {
                    Status::Warning
                }
            }
            Err(msg) => self.error(function, &msg),
        }
    }

    pub fn do_step(&mut self, function: &str, t: f64, h: f64) -> Status {
        let now = self.slave.time();
        if !(h.is_finite() && h > 0.0) {
            return self.error(
                function,
                &format!("communicationStepSize must be finite and > 0, got {h}"),
            );
        }
        if !t.is_finite() || (t - now).abs() > TIME_TOLERANCE * now.abs().max(1.0) {
            return self.error(
                function,
                &format!("currentCommunicationPoint {t} does not match the instance time {now} (tolerance {TIME_TOLERANCE} relative)"),
            );
        }
        if let Some(stop) = self.slave.experiment().stop_time {
            if t + h > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                self.terminate_requested = true;
                self.state = State::StepFailed;
                self.log_status(
                    Status::Discard,
                    &format!(
                        "{function}: step to {} goes past the stop time {stop}; simulation must end",
                        t + h
                    ),
                );
                return Status::Discard;
            }
        }
        // The model before the step, so that a failed step leaves the last good values.
        if let Err(e) = self.slave.checkpoint(&mut self.pre_step) {
            return self.error(function, &format!("internal error: {e}"));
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
            StepOutcome::Ok => Status::Ok,
            StepOutcome::Condition(msg) => {
                self.log(
                    Status::Warning,
                    "logStatusWarning",
                    &format!("{function}: {msg}"),
                );
                Status::Ok
            }
            StepOutcome::Warning(msg) => {
                self.log_status(Status::Warning, &format!("{function}: {msg}"));
                Status::Warning
            }
            StepOutcome::Discard(msg) => {
                self.restore_pre_step();
                self.state = State::StepFailed;
                self.log_status(
                    Status::Discard,
                    &format!("{function}: {msg}; the instance stays at time {now} with the outputs of before the step"),
                );
                Status::Discard
            }
            StepOutcome::Error(msg) => self.error(function, &msg),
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

fn panic_text(payload: Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// Runs `f` on the instance behind `c` (an fmi2Component or fmi3Instance), with panics
/// caught and status escalation. A pointer that is not a live instance gets Error (there
/// is no logger to report through).
///
/// # Safety
/// `c` is NULL or a pointer the master got from an instantiate function of this binary.
pub(crate) unsafe fn guard(
    c: *mut std::ffi::c_void,
    function: &str,
    f: impl FnOnce(&mut Instance) -> Status,
) -> Status {
    let p = c as *mut Instance;
    if p.is_null() || (*p).magic != MAGIC {
        return Status::Error;
    }
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(&mut *p))) {
        Ok(status) => (*p).escalate(status),
        Err(payload) => {
            let inst = &mut *p;
            inst.error(
                function,
                &format!("internal error: {}", panic_text(payload)),
            );
            inst.escalate(Status::Error)
        }
    }
}

/// `guard` with the state check first.
///
/// # Safety
/// As [`guard`].
pub(crate) unsafe fn checked(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    f: impl FnOnce(&mut Instance) -> Status,
) -> Status {
    guard(c, function, |inst| match inst.require(function, allowed) {
        Ok(()) => f(inst),
        Err(status) => status,
    })
}

/// The instance of the model whose key (`token.2`: GUID or instantiation token) is
/// `token.1`, as the pointer the master gets; NULL, with the reason logged, if no model
/// of this binary has that key or the model cannot be made.
pub(crate) fn instantiate(
    function: &str,
    name: CString,
    logger: Logger,
    logging_on: bool,
    token: (&str, &str, fn(&crate::fmu::Entry) -> &'static str),
    resource_dir: Option<PathBuf>,
) -> *mut std::ffi::c_void {
    let (what, key, key_of) = token;
    let fail = |text: String| {
        logger.send(
            &name,
            Status::Error,
            "logStatusError",
            &format!("{function}: {text}"),
        );
        std::ptr::null_mut()
    };
    let registry = crate::fmu::registry();
    let Some(entry) = registry.iter().find(|e| key_of(e) == key) else {
        let known: Vec<String> = registry
            .iter()
            .map(|e| format!("{} {}", e.model_identifier, key_of(e)))
            .collect();
        return fail(format!(
            "{what} '{key}' matches no model of this binary ({})",
            known.join("; ")
        ));
    };
    let slave = match (entry.create)(resource_dir.as_deref()) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let inst = Box::new(Instance::new(name, logger, logging_on, slave, resource_dir));
    inst.log(
        Status::Ok,
        "logEvents",
        &format!("{function}: {} instantiated", entry.model_identifier),
    );
    Box::into_raw(inst) as *mut std::ffi::c_void
}

/// Frees an instance made by an instantiate function; anything else is ignored.
///
/// # Safety
/// As [`guard`].
pub(crate) unsafe fn free(c: *mut std::ffi::c_void) {
    let p = c as *mut Instance;
    if p.is_null() || (*p).magic != MAGIC {
        return;
    }
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        (*p).magic = 0; // a stale pointer is then refused instead of used
        drop(Box::from_raw(p));
    }));
}

/// Borrows a C array of `n` elements; NULL is only legal when n = 0.
///
/// # Safety
/// `p` is NULL or points to `n` valid elements.
pub(crate) unsafe fn array<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(p, n))
    }
}

/// [`array`], mutable.
///
/// # Safety
/// `p` is NULL or points to `n` writable elements.
pub(crate) unsafe fn array_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(p, n))
    }
}
