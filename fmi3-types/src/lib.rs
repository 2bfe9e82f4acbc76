//! Raw FMI 3.0 C types (fmi3PlatformTypes.h / fmi3FunctionTypes.h), shared by the
//! exporter (`kafo-fmu`) and the importer (`kafo-master`).
//!
//! The names keep the standard's spelling so that the cbindgen header reads like the
//! official one and a C compiler can compare the two (tests/header.rs). Only what a
//! Co-Simulation FMU and its importer use has a Rust definition of its own; the function
//! signatures are in the exporter (`src/fmi3/exports.rs`).
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use std::ffi::{c_char, c_int, c_void};

/// A C enum as a plain `c_int` type and its named values (the enum's), so that any value
/// a C caller passes through is representable.
macro_rules! c_enum {
    ($(#[$doc:meta])* $ty:ident: $($name:ident = $value:literal),+ $(,)?) => {
        $(#[$doc])* pub type $ty = c_int;
        $(pub const $name: $ty = $value;)+
    };
}

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C's `bool`. Arrays of it that a master passes in are read as bytes (any non-zero byte
/// is true), so that a malformed value is never a Rust `bool` with an invalid bit pattern.
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;

pub const fmi3True: fmi3Boolean = true;
pub const fmi3False: fmi3Boolean = false;

c_enum! {
    /// `fmi3Status`.
    fmi3Status: fmi3OK = 0, fmi3Warning = 1, fmi3Discard = 2, fmi3Error = 3, fmi3Fatal = 4,
}
c_enum! {
    /// `fmi3DependencyKind`.
    fmi3DependencyKind:
        fmi3Independent = 0, fmi3Constant = 1, fmi3Fixed = 2, fmi3Tunable = 3, fmi3Discrete = 4,
        fmi3Dependent = 5,
}
c_enum! {
    /// `fmi3IntervalQualifier`.
    fmi3IntervalQualifier:
        fmi3IntervalNotYetKnown = 0, fmi3IntervalUnchanged = 1, fmi3IntervalChanged = 2,
}

/// The logger: unlike FMI 2.0's it is not variadic, the message is final.
pub type fmi3LogMessageCallback = Option<
    unsafe extern "C" fn(
        instanceEnvironment: fmi3InstanceEnvironment,
        status: fmi3Status,
        category: fmi3String,
        message: fmi3String,
    ),
>;

pub type fmi3ClockUpdateCallback =
    Option<unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment)>;

pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        instanceEnvironment: fmi3InstanceEnvironment,
        intermediateUpdateTime: fmi3Float64,
        intermediateVariableSetRequested: fmi3Boolean,
        intermediateVariableGetAllowed: fmi3Boolean,
        intermediateStepFinished: fmi3Boolean,
        canReturnEarly: fmi3Boolean,
        earlyReturnRequested: *mut fmi3Boolean,
        earlyReturnTime: *mut fmi3Float64,
    ),
>;

pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

/// Human-readable name of a status, for logs and error messages.
pub fn status_name(status: fmi3Status) -> &'static str {
    match status {
        fmi3OK => "fmi3OK",
        fmi3Warning => "fmi3Warning",
        fmi3Discard => "fmi3Discard",
        fmi3Error => "fmi3Error",
        fmi3Fatal => "fmi3Fatal",
        _ => "fmi3Status(?)",
    }
}
