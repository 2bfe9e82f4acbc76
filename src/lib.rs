//! Reference FMI 2.0 and 3.0 Co-Simulation FMUs of a stance-control knee-ankle-foot
//! orthosis: the FMU binary (`fmi2`, `fmi3`: the C ABIs; `instance`: the instance core
//! both share; `fmu`: the FMU definitions; `model`: the physics).
//! See ARCHITECTURE.md for the call flow from the C ABI down to the physics.

pub mod fmi2;
pub mod fmi3;
pub mod fmu;
pub mod instance;
/// The physics, its own crate (model/); re-exported so that `kafo_fmu::model::…` and
/// `crate::model::…` name it as before.
pub use kafo_model as model;

/// The C headers cbindgen generated from the exports at build time (FMI 2.0, FMI 3.0).
pub const GENERATED_HEADER: &str = concat!(env!("OUT_DIR"), "/kafo_fmi2.h");
pub const GENERATED_HEADER3: &str = concat!(env!("OUT_DIR"), "/kafo_fmi3.h");
