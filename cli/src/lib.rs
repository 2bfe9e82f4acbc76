//! The `kafo` command line's library: the paper's studies on the built FMUs through the
//! Rust FMI master (`study`), locating/building the host FMU binary (`fmu_binary`), the
//! portable binaries of `kafo dist` (`dist`), and the FMI
//! cross-check tree (`cross_check`).

pub mod cross_check;
pub mod dist;
pub mod fmu_binary;
pub mod opensim;
pub mod ssp;
pub mod study;
