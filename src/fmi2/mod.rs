#![allow(non_upper_case_globals)]
//! The FMI 2.0 Co-Simulation C ABI: argument checks, the state machine, logging and status
//! escalation. No physics here: calls go to a [`crate::fmu::slave::Slave`].
pub mod exports;
pub mod instance;
pub mod snapshot;
pub mod state_machine;
pub use kafo_fmi2_types as types;
pub mod uri;
