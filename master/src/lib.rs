//! A small FMI 2.0 and FMI 3.0 Co-Simulation importer ("master"): unpack an .fmu, parse
//! its modelDescription.xml, load the binary, and drive instances through the standard
//! call sequence. It exists to test the exported FMUs from Rust (including as a
//! hostile caller) and to back the CLI's `simulate` command.
//!
//! [`Fmu`]/[`Instance`] speak FMI 2.0, [`Fmu3`]/[`Instance3`] FMI 3.0; [`AnyFmu`] opens
//! either by the description's fmiVersion, and [`simulate`] runs any of them through the
//! [`CoSimFmu`]/[`CoSimInstance`] traits (cosim.rs), which also hold the by-name helpers.

pub mod archive;
mod binding;
pub mod cosim;
pub mod fmi3;
pub mod instance;
pub mod library;
pub mod model_description;
pub mod package;
pub mod simulate;
pub mod ssp;
pub mod system;
pub mod value;

use std::fmt;

pub use kafo_fmi2_types as types;
use kafo_fmi2_types::{fmi2Status, status_name};

pub use archive::{resource_uri, ExtractedFmu};
pub use cosim::{AnyFmu, AnyInstance, CoSimFmu, CoSimInstance};
pub use fmi3::{Fmi3Functions, Fmu3, Instance3, StepResult};
pub use instance::{FmuState, Instance, LogRecord, Status};
pub use library::{Fmi2Functions, Fmu};
pub use model_description::{
    Causality, CoSimulation, DefaultExperiment, FmiVersion, Initial, LogCategory, ModelDescription,
    ScalarVariable, VarType, Variability,
};
pub use simulate::{simulate, simulate_file, FileRun, SimulationOptions, SimulationResult};
pub use value::{parse_assignment, Value};

/// Everything that can go wrong while importing or running an FMU.
#[derive(Debug)]
pub enum MasterError {
    /// A file system operation failed; `context` says which and on what path.
    Io {
        context: String,
        source: std::io::Error,
    },
    /// The .fmu is not a usable zip archive or contains an unsafe entry.
    Archive(String),
    /// modelDescription.xml is malformed or violates FMI 2.0 / 3.0.
    ModelDescription(String),
    /// The shared library could not be loaded.
    Library(String),
    /// The shared library lacks a required FMI function.
    MissingSymbol {
        symbol: &'static str,
        library: String,
    },
    /// An FMI function returned something other than OK / Warning.
    Status {
        function: &'static str,
        status: fmi2Status,
        /// What the FMU logged during the failing call.
        log: Vec<LogRecord>,
    },
    /// fmi2Instantiate or fmi3InstantiateCoSimulation (`function`) returned NULL.
    Instantiate {
        function: &'static str,
        log: Vec<LogRecord>,
    },
    /// The FMU answered against the protocol the master asked for (FMI 3.0: an early
    /// return, event or termination request from fmi3DoStep that was not allowed).
    Protocol(String),
    /// A variable name that the model description does not declare.
    UnknownVariable(String),
    /// A value that does not fit the variable it is meant for, or a bad argument.
    InvalidArgument(String),
}

impl MasterError {
    /// The FMI status behind a `Status` error, if this is one.
    pub fn status(&self) -> Option<fmi2Status> {
        match self {
            MasterError::Status { status, .. } => Some(*status),
            _ => None,
        }
    }

    /// The log records attached to the error (empty for non-FMU errors).
    pub fn log(&self) -> &[LogRecord] {
        match self {
            MasterError::Status { log, .. } | MasterError::Instantiate { log, .. } => log,
            _ => &[],
        }
    }

    pub(crate) fn io(context: impl Into<String>, source: std::io::Error) -> Self {
        MasterError::Io {
            context: context.into(),
            source,
        }
    }
}

/// The status's name in the standard of `function` (fmi2… or fmi3…).
fn status_name_of(function: &str, status: fmi2Status) -> &'static str {
    if function.starts_with("fmi3") {
        kafo_fmi3_types::status_name(status)
    } else {
        status_name(status)
    }
}

fn write_log(f: &mut fmt::Formatter<'_>, function: &str, log: &[LogRecord]) -> fmt::Result {
    for r in log {
        write!(
            f,
            "\n  [{}] [{}] {}",
            status_name_of(function, r.status),
            r.category,
            r.message
        )?;
    }
    Ok(())
}

impl fmt::Display for MasterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MasterError::Io { context, source } => write!(f, "{context}: {source}"),
            MasterError::Archive(m) => write!(f, "invalid FMU archive: {m}"),
            MasterError::ModelDescription(m) => write!(f, "invalid modelDescription.xml: {m}"),
            MasterError::Library(m) => write!(f, "cannot load FMU binary: {m}"),
            MasterError::MissingSymbol { symbol, library } => {
                write!(f, "FMU binary {library} does not export {symbol}")
            }
            MasterError::Status {
                function,
                status,
                log,
            } => {
                write!(
                    f,
                    "{function} returned {}",
                    status_name_of(function, *status)
                )?;
                write_log(f, function, log)
            }
            MasterError::Instantiate { function, log } => {
                write!(f, "{function} returned NULL")?;
                write_log(f, function, log)
            }
            MasterError::Protocol(m) => write!(f, "FMI protocol violation: {m}"),
            MasterError::UnknownVariable(n) => {
                write!(f, "the model description declares no variable named '{n}'")
            }
            MasterError::InvalidArgument(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for MasterError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            MasterError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

pub type Result<T> = std::result::Result<T, MasterError>;
