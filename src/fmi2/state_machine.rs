//! The FMI 2.0 Co-Simulation state machine (standard §4.2.4): states and which functions
//! each state allows.

use serde::{Deserialize, Serialize};

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepInProgress => "stepInProgress",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        })
    }
}

use State::*;

/// All states but fatal (reset, debug logging, FMU state functions).
pub const ANY_BUT_FATAL: &[State] = &[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
];
pub const SETUP: &[State] = &[Instantiated];
pub const EXIT_INIT: &[State] = &[InitializationMode];
pub const DO_STEP: &[State] = &[StepComplete];
pub const CANCEL_STEP: &[State] = &[StepInProgress];
pub const TERMINATE: &[State] = &[StepComplete, StepFailed, StepCanceled];
pub const GET: &[State] = &[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
];
pub const SET: &[State] = &[Instantiated, InitializationMode, StepComplete];
pub const SET_INPUT_DERIVATIVES: &[State] = &[Instantiated, InitializationMode, StepComplete];
pub const GET_OUTPUT_DERIVATIVES: &[State] =
    &[StepComplete, StepFailed, StepCanceled, Terminated, Error];
pub const GET_STATUS: &[State] = &[StepComplete, StepInProgress, StepFailed, Terminated];

pub fn names(states: &[State]) -> String {
    states
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
