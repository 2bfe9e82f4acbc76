//! Loading an FMU's shared library and resolving the FMI 2.0 functions.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use kafo_fmi2_types::*;

use super::archive::{resource_uri, ExtractedFmu};
use super::binding::{fmu_handle_common, function_table, static_string, FmiApi, Loaded};
use super::model_description::{FmiVersion, ModelDescription};
use super::{MasterError, Result};

// Function pointer types with the exact signatures of fmi2FunctionTypes.h.
#[allow(non_camel_case_types)]
mod fn_types {
    use super::*;
    pub type fmi2GetTypesPlatformTYPE = unsafe extern "C" fn() -> *const fmi2Char;
    pub type fmi2GetVersionTYPE = unsafe extern "C" fn() -> *const fmi2Char;
    pub type fmi2SetDebugLoggingTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
    pub type fmi2InstantiateTYPE = unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component;
    pub type fmi2FreeInstanceTYPE = unsafe extern "C" fn(fmi2Component);
    pub type fmi2SetupExperimentTYPE = unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status;
    /// A function of the instance alone.
    pub type fmi2NoArgTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
    pub type fmi2EnterInitializationModeTYPE = fmi2NoArgTYPE;
    pub type fmi2ExitInitializationModeTYPE = fmi2NoArgTYPE;
    pub type fmi2TerminateTYPE = fmi2NoArgTYPE;
    pub type fmi2ResetTYPE = fmi2NoArgTYPE;
    /// fmi2Get{Real,Integer,Boolean,String}: values of type T.
    pub type fmi2GetTYPE<T> =
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut T) -> fmi2Status;
    /// fmi2Set{Real,Integer,Boolean,String}: values of type T.
    pub type fmi2SetTYPE<T> = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const T,
    ) -> fmi2Status;
    pub type fmi2GetRealTYPE = fmi2GetTYPE<fmi2Real>;
    pub type fmi2GetIntegerTYPE = fmi2GetTYPE<fmi2Integer>;
    pub type fmi2GetBooleanTYPE = fmi2GetTYPE<fmi2Boolean>;
    pub type fmi2GetStringTYPE = fmi2GetTYPE<fmi2String>;
    pub type fmi2SetRealTYPE = fmi2SetTYPE<fmi2Real>;
    pub type fmi2SetIntegerTYPE = fmi2SetTYPE<fmi2Integer>;
    pub type fmi2SetBooleanTYPE = fmi2SetTYPE<fmi2Boolean>;
    pub type fmi2SetStringTYPE = fmi2SetTYPE<fmi2String>;
    pub type fmi2GetFMUstateTYPE =
        unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    pub type fmi2SetFMUstateTYPE = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
    pub type fmi2FreeFMUstateTYPE =
        unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    pub type fmi2SerializedFMUstateSizeTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
    pub type fmi2SerializeFMUstateTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
    pub type fmi2DeSerializeFMUstateTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2Byte,
        usize,
        *mut fmi2FMUstate,
    ) -> fmi2Status;
    pub type fmi2GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> fmi2Status;
    /// fmi2{Set,Get}Real{Input,Output}Derivatives: one order per value reference, and
    /// the derivatives through `P` (`*const` to set, `*mut` to get).
    pub type fmi2RealDerivativesTYPE<P> = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        P,
    ) -> fmi2Status;
    pub type fmi2SetRealInputDerivativesTYPE = fmi2RealDerivativesTYPE<*const fmi2Real>;
    pub type fmi2GetRealOutputDerivativesTYPE = fmi2RealDerivativesTYPE<*mut fmi2Real>;
    pub type fmi2DoStepTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
    pub type fmi2CancelStepTYPE = fmi2NoArgTYPE;
    /// fmi2Get{,Real,Integer,Boolean,String}Status: one value of type T.
    pub type fmi2GetStatusOfTYPE<T> =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut T) -> fmi2Status;
    pub type fmi2GetStatusTYPE = fmi2GetStatusOfTYPE<fmi2Status>;
    pub type fmi2GetRealStatusTYPE = fmi2GetStatusOfTYPE<fmi2Real>;
    pub type fmi2GetIntegerStatusTYPE = fmi2GetStatusOfTYPE<fmi2Integer>;
    pub type fmi2GetBooleanStatusTYPE = fmi2GetStatusOfTYPE<fmi2Boolean>;
    pub type fmi2GetStringStatusTYPE = fmi2GetStatusOfTYPE<fmi2String>;
}
pub use fn_types::*;

function_table! {
    /// The resolved FMI 2.0 common and co-simulation functions of one loaded library. The
    /// library stays loaded as long as this table lives, so the pointers in it stay valid.
    Fmi2Functions, FMI2_CS_FUNCTIONS {
        fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
        fmi2GetVersion: fmi2GetVersionTYPE,
        fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
        fmi2Instantiate: fmi2InstantiateTYPE,
        fmi2FreeInstance: fmi2FreeInstanceTYPE,
        fmi2SetupExperiment: fmi2SetupExperimentTYPE,
        fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
        fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
        fmi2Terminate: fmi2TerminateTYPE,
        fmi2Reset: fmi2ResetTYPE,
        fmi2GetReal: fmi2GetRealTYPE,
        fmi2GetInteger: fmi2GetIntegerTYPE,
        fmi2GetBoolean: fmi2GetBooleanTYPE,
        fmi2GetString: fmi2GetStringTYPE,
        fmi2SetReal: fmi2SetRealTYPE,
        fmi2SetInteger: fmi2SetIntegerTYPE,
        fmi2SetBoolean: fmi2SetBooleanTYPE,
        fmi2SetString: fmi2SetStringTYPE,
        fmi2GetFMUstate: fmi2GetFMUstateTYPE,
        fmi2SetFMUstate: fmi2SetFMUstateTYPE,
        fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
        fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
        fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
        fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
        fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
        fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
        fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
        fmi2DoStep: fmi2DoStepTYPE,
        fmi2CancelStep: fmi2CancelStepTYPE,
        fmi2GetStatus: fmi2GetStatusTYPE,
        fmi2GetRealStatus: fmi2GetRealStatusTYPE,
        fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
        fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
        fmi2GetStringStatus: fmi2GetStringStatusTYPE,
    }
}

/// FMI 2.0 as [`Loaded`] needs it: a resource URI, GetTypesPlatform "default", 2.x.
pub(crate) struct Fmi2;

impl FmiApi for Fmi2 {
    type Functions = Fmi2Functions;
    type Resource = String;
    const VERSION: FmiVersion = FmiVersion::Fmi2;
    const SERIES: &'static str = "2.";
    const GET_VERSION: &'static str = "fmi2GetVersion";
    const OTHER: &'static str = "an FMI 3.0 FMU (Fmu3, or AnyFmu)";
    fn binary_path(extracted: &ExtractedFmu, model_identifier: &str) -> Result<PathBuf> {
        extracted.binary_path(model_identifier)
    }
    fn resource(dir: &Path) -> Result<String> {
        resource_uri(dir)
    }
    fn check(loaded: &Loaded<Fmi2>) -> Result<()> {
        let platform = types_platform(&loaded.functions)?;
        if platform != "default" {
            return Err(MasterError::Library(format!(
                "fmi2GetTypesPlatform returned '{platform}', expected 'default'"
            )));
        }
        Ok(())
    }
    fn version(functions: &Fmi2Functions) -> Result<String> {
        // SAFETY: takes no arguments; allowed in every state.
        static_string(unsafe { (functions.fmi2GetVersion)() }, Self::GET_VERSION)
    }
}

fn types_platform(functions: &Fmi2Functions) -> Result<String> {
    // SAFETY: takes no arguments; allowed in every state.
    static_string(
        unsafe { (functions.fmi2GetTypesPlatform)() },
        "fmi2GetTypesPlatform",
    )
}

/// An imported FMU: parsed description plus loaded binary. Cheap to share between
/// threads; each [`super::Instance`] keeps the library loaded while it lives.
#[derive(Clone)]
pub struct Fmu {
    pub(crate) inner: Arc<Loaded<Fmi2>>,
}

fmu_handle_common! {
    Fmu,
    Fmi2,
    Fmi2Functions,
    "fmi2GetVersion",
    /// Unpack the .fmu at `path`, parse its modelDescription.xml, and load
    /// `binaries/linux64/<modelIdentifier>.so` with every FMI 2.0 CS function.
    /// An FMI 3.0 archive is refused with a pointer to [`crate::AnyFmu`].
}

impl Fmu {
    /// The resource location passed to fmi2Instantiate (`file:///.../resources/`).
    pub fn resource_uri(&self) -> &str {
        &self.inner.resource
    }

    /// fmi2GetTypesPlatform.
    pub fn types_platform(&self) -> Result<String> {
        types_platform(&self.inner.functions)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn function_list_is_complete_and_unique() {
        let mut names = FMI2_CS_FUNCTIONS.to_vec();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 34);
    }

    #[test]
    fn loading_a_non_library_fails_cleanly() {
        let tmp = tempfile::tempdir().unwrap();
        let bogus = tmp.path().join("bogus.so");
        std::fs::write(&bogus, b"not an ELF file").unwrap();
        let err = Fmi2Functions::load(&bogus).err().unwrap().to_string();
        assert!(err.contains("cannot load FMU binary"), "{err}");
    }
}
