//! The FMI 3.0 Co-Simulation backend: the function table and [`Fmu3`] (library.rs), and
//! [`Instance3`] with its non-variadic logger (instance.rs). It shares the model
//! description, archive, log records, errors and by-name helpers with FMI 2.0.

pub mod instance;
pub mod library;

pub use instance::{Instance3, StepResult};
pub use library::{Fmi3Functions, Fmu3, FMI3_CS_FUNCTIONS};
