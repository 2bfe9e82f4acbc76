//! Loading an FMI 3.0 Co-Simulation binary and resolving the functions a CS importer
//! calls (the ME/SE-only and array/clock functions are not resolved).

use std::ffi::{CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use kafo_fmi3_types::*;

use crate::archive::{resource_path, ExtractedFmu};
use crate::binding::{fmu_handle_common, function_table, static_string, FmiApi, Loaded};
use crate::model_description::{FmiVersion, ModelDescription};
use crate::Result;

/// Function pointer types with the signatures of fmi3FunctionTypes.h. Booleans the FMU
/// writes (GetBoolean, DoStep's out-arguments) are taken as bytes, so that a value other
/// than 0 or 1 is never a Rust `bool` with an invalid bit pattern.
#[allow(non_camel_case_types)]
mod fn_types {
    use super::*;
    pub type fmi3GetVersionTYPE = unsafe extern "C" fn() -> *const fmi3Char;
    pub type fmi3SetDebugLoggingTYPE =
        unsafe extern "C" fn(fmi3Instance, fmi3Boolean, usize, *const fmi3String) -> fmi3Status;
    pub type fmi3InstantiateCoSimulationTYPE = unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *const fmi3ValueReference,
        usize,
        fmi3InstanceEnvironment,
        fmi3LogMessageCallback,
        fmi3IntermediateUpdateCallback,
    ) -> fmi3Instance;
    pub type fmi3FreeInstanceTYPE = unsafe extern "C" fn(fmi3Instance);
    pub type fmi3EnterInitializationModeTYPE = unsafe extern "C" fn(
        fmi3Instance,
        fmi3Boolean,
        fmi3Float64,
        fmi3Float64,
        fmi3Boolean,
        fmi3Float64,
    ) -> fmi3Status;
    pub type fmi3NoArgTYPE = unsafe extern "C" fn(fmi3Instance) -> fmi3Status;
    pub type fmi3GetTYPE<T> = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *mut T,
        usize,
    ) -> fmi3Status;
    pub type fmi3SetTYPE<T> = unsafe extern "C" fn(
        fmi3Instance,
        *const fmi3ValueReference,
        usize,
        *const T,
        usize,
    ) -> fmi3Status;
    pub type fmi3GetFMUStateTYPE =
        unsafe extern "C" fn(fmi3Instance, *mut fmi3FMUState) -> fmi3Status;
    pub type fmi3SetFMUStateTYPE = unsafe extern "C" fn(fmi3Instance, fmi3FMUState) -> fmi3Status;
    pub type fmi3FreeFMUStateTYPE =
        unsafe extern "C" fn(fmi3Instance, *mut fmi3FMUState) -> fmi3Status;
    pub type fmi3SerializedFMUStateSizeTYPE =
        unsafe extern "C" fn(fmi3Instance, fmi3FMUState, *mut usize) -> fmi3Status;
    pub type fmi3SerializeFMUStateTYPE =
        unsafe extern "C" fn(fmi3Instance, fmi3FMUState, *mut fmi3Byte, usize) -> fmi3Status;
    pub type fmi3DeserializeFMUStateTYPE =
        unsafe extern "C" fn(fmi3Instance, *const fmi3Byte, usize, *mut fmi3FMUState) -> fmi3Status;
    pub type fmi3DoStepTYPE = unsafe extern "C" fn(
        fmi3Instance,
        fmi3Float64,
        fmi3Float64,
        fmi3Boolean,
        *mut u8,
        *mut u8,
        *mut u8,
        *mut fmi3Float64,
    ) -> fmi3Status;
}
pub use fn_types::*;

function_table! {
    /// The FMI 3.0 functions of one loaded library that a Co-Simulation importer calls.
    /// The library stays loaded as long as this table lives, so the pointers stay valid.
    Fmi3Functions, FMI3_CS_FUNCTIONS {
        fmi3GetVersion: fmi3GetVersionTYPE,
        fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE,
        fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE,
        fmi3FreeInstance: fmi3FreeInstanceTYPE,
        fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE,
        fmi3ExitInitializationMode: fmi3NoArgTYPE,
        fmi3Terminate: fmi3NoArgTYPE,
        fmi3Reset: fmi3NoArgTYPE,
        fmi3GetFloat64: fmi3GetTYPE<fmi3Float64>,
        fmi3GetInt32: fmi3GetTYPE<fmi3Int32>,
        fmi3GetBoolean: fmi3GetTYPE<u8>,
        fmi3GetString: fmi3GetTYPE<fmi3String>,
        fmi3SetFloat64: fmi3SetTYPE<fmi3Float64>,
        fmi3SetInt32: fmi3SetTYPE<fmi3Int32>,
        fmi3SetBoolean: fmi3SetTYPE<fmi3Boolean>,
        fmi3SetString: fmi3SetTYPE<fmi3String>,
        fmi3GetFMUState: fmi3GetFMUStateTYPE,
        fmi3SetFMUState: fmi3SetFMUStateTYPE,
        fmi3FreeFMUState: fmi3FreeFMUStateTYPE,
        fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE,
        fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE,
        fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE,
        fmi3DoStep: fmi3DoStepTYPE,
    }
}

/// FMI 3.0 as [`Loaded`] needs it: a native resource path and fmi3GetVersion 3.x.
pub(crate) struct Fmi3;

impl FmiApi for Fmi3 {
    type Functions = Fmi3Functions;
    type Resource = CString;
    const VERSION: FmiVersion = FmiVersion::Fmi3;
    const SERIES: &'static str = "3.";
    const GET_VERSION: &'static str = "fmi3GetVersion";
    const OTHER: &'static str = "an FMI 2.0 FMU (Fmu, or AnyFmu)";
    fn binary_path(extracted: &ExtractedFmu, model_identifier: &str) -> Result<PathBuf> {
        extracted.fmi3_binary_path(model_identifier)
    }
    fn resource(dir: &Path) -> Result<CString> {
        resource_path(dir)
    }
    fn version(functions: &Fmi3Functions) -> Result<String> {
        // SAFETY: takes no arguments; allowed in every state.
        static_string(unsafe { (functions.fmi3GetVersion)() }, Self::GET_VERSION)
    }
}

/// An imported FMI 3.0 Co-Simulation FMU: parsed description plus loaded binary. Cheap
/// to share between threads; each [`super::Instance3`] keeps the library loaded.
#[derive(Clone)]
pub struct Fmu3 {
    pub(crate) inner: Arc<Loaded<Fmi3>>,
}

fmu_handle_common! {
    Fmu3,
    Fmi3,
    Fmi3Functions,
    "fmi3GetVersion",
    /// Unpack the .fmu at `path`, parse its modelDescription.xml (fmiVersion 3.x), and
    /// load `binaries/<this platform>/<modelIdentifier>.<ext>`.
}

impl Fmu3 {
    /// The resourcePath passed to fmi3InstantiateCoSimulation (native, trailing separator).
    pub fn resource_path(&self) -> &CStr {
        &self.inner.resource
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn function_list_is_unique_and_loading_a_non_library_fails_cleanly() {
        let mut names = FMI3_CS_FUNCTIONS.to_vec();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), FMI3_CS_FUNCTIONS.len());
        let tmp = tempfile::tempdir().unwrap();
        let bogus = tmp.path().join("bogus.so");
        std::fs::write(&bogus, b"not an ELF file").unwrap();
        let err = Fmi3Functions::load(&bogus).err().unwrap().to_string();
        assert!(err.contains("cannot load FMU binary"), "{err}");
    }
}
