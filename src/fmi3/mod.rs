#![allow(non_upper_case_globals)]
//! The FMI 3.0 Co-Simulation C ABI: argument checks and the FMI 3.0 state table, in front
//! of the instance core shared with FMI 2.0 ([`crate::instance`]). No event mode, no
//! intermediate update, no clocks; Model Exchange and Scheduled Execution refused.
pub mod exports;
pub mod state_machine;
pub use kafo_fmi3_types as types;
