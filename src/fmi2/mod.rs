#![allow(non_upper_case_globals)]
//! The FMI 2.0 Co-Simulation C ABI: argument checks and the FMI 2.0 state table, in front
//! of the instance core shared with FMI 3.0 ([`crate::instance`]). No physics here.
pub mod exports;
pub mod state_machine;
pub use kafo_fmi2_types as types;
