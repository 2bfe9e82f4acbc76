//! The `kafo` command line's library: the paper's studies on the built FMUs through the
//! Rust FMI master (`study`), and locating/building the FMU binary (`fmu_binary`).

pub mod fmu_binary;
pub mod ssp;
pub mod study;
