//! The FMI 2.0 Co-Simulation state machine (standard §4.2.4): which functions each state
//! allows.

use crate::instance::state::without;
pub use crate::instance::state::{names, State};

use State::*;

/// All states but fatal (reset, debug logging, FMU state functions).
pub const ANY_BUT_FATAL: &[State] = &without::<8>(State::ALL, &[Fatal]);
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
