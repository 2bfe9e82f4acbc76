//! Reference FMI 2.0 Co-Simulation FMUs of a stance-control knee-ankle-foot orthosis: the
//! FMU binary (`fmi2`: the C ABI; `fmu`: the FMU definitions; `model`: the physics).
//! See ARCHITECTURE.md for the call flow from the C ABI down to the physics.

pub mod fmi2;
pub mod fmu;
/// The physics, its own crate (model/); re-exported so that `kafo_fmu::model::…` and
/// `crate::model::…` name it as before.
pub use kafo_model as model;

/// The C header cbindgen generated from the exports at build time.
pub const GENERATED_HEADER: &str = concat!(env!("OUT_DIR"), "/kafo_fmi2.h");
