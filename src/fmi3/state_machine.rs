//! The FMI 3.0 Co-Simulation state machine (standard §4.2.4, without Event Mode,
//! Intermediate Update Mode and Configuration Mode): which functions each state allows.
//! Step Mode is [`State::StepComplete`], Step Discarded [`State::StepFailed`].

use crate::instance::state::without;
pub use crate::instance::state::{names, State};

use State::*;

/// All states but fatal (reset, debug logging, FMU state functions, and the functions
/// of capabilities the FMU does not have, which are refused with their reason): FMI 3.0
/// has no StepInProgress and no StepCanceled.
pub const ANY_BUT_FATAL: &[State] =
    &without::<6>(State::ALL, &[StepInProgress, StepCanceled, Fatal]);
pub const ENTER_INIT: &[State] = &[Instantiated];
pub const EXIT_INIT: &[State] = &[InitializationMode];
pub const DO_STEP: &[State] = &[StepComplete];
pub const TERMINATE: &[State] = &[StepComplete, StepFailed];
pub const GET: &[State] = &[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
pub const SET: &[State] = &[Instantiated, InitializationMode, StepComplete];
