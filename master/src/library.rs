//! Loading an FMU's shared library and resolving the FMI 2.0 functions.

use std::ffi::CStr;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use kafo_fmi2_types::*;

use super::archive::{resource_uri, ExtractedFmu};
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
    pub type fmi2EnterInitializationModeTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
    pub type fmi2ExitInitializationModeTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
    pub type fmi2TerminateTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
    pub type fmi2ResetTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
    pub type fmi2GetRealTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Real,
    ) -> fmi2Status;
    pub type fmi2GetIntegerTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Integer,
    ) -> fmi2Status;
    pub type fmi2GetBooleanTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Boolean,
    ) -> fmi2Status;
    pub type fmi2GetStringTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2String,
    ) -> fmi2Status;
    pub type fmi2SetRealTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
    ) -> fmi2Status;
    pub type fmi2SetIntegerTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
    ) -> fmi2Status;
    pub type fmi2SetBooleanTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Boolean,
    ) -> fmi2Status;
    pub type fmi2SetStringTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2String,
    ) -> fmi2Status;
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
    pub type fmi2SetRealInputDerivativesTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> fmi2Status;
    pub type fmi2GetRealOutputDerivativesTYPE = unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *mut fmi2Real,
    ) -> fmi2Status;
    pub type fmi2DoStepTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
    pub type fmi2CancelStepTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
    pub type fmi2GetStatusTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
    pub type fmi2GetRealStatusTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
    pub type fmi2GetIntegerStatusTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
    pub type fmi2GetBooleanStatusTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
    pub type fmi2GetStringStatusTYPE =
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status;
}
pub use fn_types::*;

/// Names of every FMI 2.0 common and co-simulation function, as resolved by [`Fmu`].
pub const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The resolved FMI 2.0 functions of one loaded library. The library stays loaded as
/// long as this table lives, so the pointers in it stay valid.
#[allow(non_snake_case)]
pub struct Fmi2Functions {
    pub fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
    pub fmi2GetVersion: fmi2GetVersionTYPE,
    pub fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
    pub fmi2Instantiate: fmi2InstantiateTYPE,
    pub fmi2FreeInstance: fmi2FreeInstanceTYPE,
    pub fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    pub fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    pub fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    pub fmi2Terminate: fmi2TerminateTYPE,
    pub fmi2Reset: fmi2ResetTYPE,
    pub fmi2GetReal: fmi2GetRealTYPE,
    pub fmi2GetInteger: fmi2GetIntegerTYPE,
    pub fmi2GetBoolean: fmi2GetBooleanTYPE,
    pub fmi2GetString: fmi2GetStringTYPE,
    pub fmi2SetReal: fmi2SetRealTYPE,
    pub fmi2SetInteger: fmi2SetIntegerTYPE,
    pub fmi2SetBoolean: fmi2SetBooleanTYPE,
    pub fmi2SetString: fmi2SetStringTYPE,
    pub fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    pub fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    pub fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    pub fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    pub fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    pub fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    pub fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    pub fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    pub fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    pub fmi2DoStep: fmi2DoStepTYPE,
    pub fmi2CancelStep: fmi2CancelStepTYPE,
    pub fmi2GetStatus: fmi2GetStatusTYPE,
    pub fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    pub fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
    pub fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    pub fmi2GetStringStatus: fmi2GetStringStatusTYPE,
    // Last field: dropped (unloaded) after nothing else here can be called.
    _library: libloading::Library,
}

pub(crate) fn sym<T: Copy>(
    lib: &libloading::Library,
    name: &'static str,
    path: &Path,
) -> Result<T> {
    // SAFETY: T is the standard's signature for `name`; the symbol's lifetime is tied to
    // `lib`, which the function table keeps alive alongside the copied pointer.
    unsafe { lib.get::<T>(name) }
        .map(|s| *s)
        .map_err(|_| MasterError::MissingSymbol {
            symbol: name,
            library: path.display().to_string(),
        })
}

impl Fmi2Functions {
    /// dlopen `path` and resolve all 34 functions; a missing one is an error naming it.
    pub fn load(path: &Path) -> Result<Fmi2Functions> {
        // SAFETY: loading runs the library's initialisers; an FMU binary is trusted
        // to be a shared library for this platform (that is what importing means).
        let library = unsafe { libloading::Library::new(path) }
            .map_err(|e| MasterError::Library(format!("{}: {e}", path.display())))?;
        let lib = &library;
        Ok(Fmi2Functions {
            fmi2GetTypesPlatform: sym(lib, "fmi2GetTypesPlatform", path)?,
            fmi2GetVersion: sym(lib, "fmi2GetVersion", path)?,
            fmi2SetDebugLogging: sym(lib, "fmi2SetDebugLogging", path)?,
            fmi2Instantiate: sym(lib, "fmi2Instantiate", path)?,
            fmi2FreeInstance: sym(lib, "fmi2FreeInstance", path)?,
            fmi2SetupExperiment: sym(lib, "fmi2SetupExperiment", path)?,
            fmi2EnterInitializationMode: sym(lib, "fmi2EnterInitializationMode", path)?,
            fmi2ExitInitializationMode: sym(lib, "fmi2ExitInitializationMode", path)?,
            fmi2Terminate: sym(lib, "fmi2Terminate", path)?,
            fmi2Reset: sym(lib, "fmi2Reset", path)?,
            fmi2GetReal: sym(lib, "fmi2GetReal", path)?,
            fmi2GetInteger: sym(lib, "fmi2GetInteger", path)?,
            fmi2GetBoolean: sym(lib, "fmi2GetBoolean", path)?,
            fmi2GetString: sym(lib, "fmi2GetString", path)?,
            fmi2SetReal: sym(lib, "fmi2SetReal", path)?,
            fmi2SetInteger: sym(lib, "fmi2SetInteger", path)?,
            fmi2SetBoolean: sym(lib, "fmi2SetBoolean", path)?,
            fmi2SetString: sym(lib, "fmi2SetString", path)?,
            fmi2GetFMUstate: sym(lib, "fmi2GetFMUstate", path)?,
            fmi2SetFMUstate: sym(lib, "fmi2SetFMUstate", path)?,
            fmi2FreeFMUstate: sym(lib, "fmi2FreeFMUstate", path)?,
            fmi2SerializedFMUstateSize: sym(lib, "fmi2SerializedFMUstateSize", path)?,
            fmi2SerializeFMUstate: sym(lib, "fmi2SerializeFMUstate", path)?,
            fmi2DeSerializeFMUstate: sym(lib, "fmi2DeSerializeFMUstate", path)?,
            fmi2GetDirectionalDerivative: sym(lib, "fmi2GetDirectionalDerivative", path)?,
            fmi2SetRealInputDerivatives: sym(lib, "fmi2SetRealInputDerivatives", path)?,
            fmi2GetRealOutputDerivatives: sym(lib, "fmi2GetRealOutputDerivatives", path)?,
            fmi2DoStep: sym(lib, "fmi2DoStep", path)?,
            fmi2CancelStep: sym(lib, "fmi2CancelStep", path)?,
            fmi2GetStatus: sym(lib, "fmi2GetStatus", path)?,
            fmi2GetRealStatus: sym(lib, "fmi2GetRealStatus", path)?,
            fmi2GetIntegerStatus: sym(lib, "fmi2GetIntegerStatus", path)?,
            fmi2GetBooleanStatus: sym(lib, "fmi2GetBooleanStatus", path)?,
            fmi2GetStringStatus: sym(lib, "fmi2GetStringStatus", path)?,
            _library: library,
        })
    }
}

/// The loaded part of an FMU, shared (via Arc) by the `Fmu` handle and its instances.
pub(crate) struct Loaded {
    pub(crate) functions: Fmi2Functions,
    pub(crate) model_description: ModelDescription,
    pub(crate) resource_uri: String,
    pub(crate) library_path: PathBuf,
    // Dropped after `functions`, so the library is unloaded before its file goes.
    pub(crate) extracted: Option<ExtractedFmu>,
}

/// An imported FMU: parsed description plus loaded binary. Cheap to share between
/// threads; each [`super::Instance`] keeps the library loaded while it lives.
#[derive(Clone)]
pub struct Fmu {
    pub(crate) inner: Arc<Loaded>,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("model_name", &self.inner.model_description.model_name)
            .field("library", &self.inner.library_path)
            .finish_non_exhaustive()
    }
}

fn require_fmi2(md: &ModelDescription) -> Result<()> {
    if md.version == FmiVersion::Fmi2 {
        Ok(())
    } else {
        Err(MasterError::ModelDescription(format!(
            "fmiVersion is '{}', not 2.x: open it as an FMI 3.0 FMU (Fmu3, or AnyFmu)",
            md.fmi_version
        )))
    }
}

fn c_string_result(p: *const fmi2Char, function: &'static str) -> Result<String> {
    if p.is_null() {
        return Err(MasterError::Library(format!("{function} returned NULL")));
    }
    // SAFETY: non-null; the standard says it is a static NUL-terminated string.
    Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

impl Fmu {
    /// Unpack the .fmu at `path`, parse its modelDescription.xml, and load
    /// `binaries/linux64/<modelIdentifier>.so` with every FMI 2.0 CS function.
    /// An FMI 3.0 archive is refused with a pointer to [`crate::AnyFmu`].
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu> {
        let extracted = ExtractedFmu::extract(path.as_ref())?;
        let md = ModelDescription::from_file(&extracted.model_description_path()?)?;
        Self::from_extracted(extracted, md)
    }

    /// Load an unpacked archive whose description is already parsed.
    pub(crate) fn from_extracted(extracted: ExtractedFmu, md: ModelDescription) -> Result<Fmu> {
        require_fmi2(&md)?;
        let binary = extracted.binary_path(&md.co_simulation()?.model_identifier)?;
        let resources = extracted.resources_dir()?;
        Self::assemble(&binary, md, &resources, Some(extracted))
    }

    /// Load an unpackaged FMU: a shared library, the text of its modelDescription.xml
    /// and the directory to announce as its resources (for tests of a fresh build).
    pub fn from_parts(
        library_path: impl AsRef<Path>,
        model_description_xml: &str,
        resource_dir: impl AsRef<Path>,
    ) -> Result<Fmu> {
        let md = ModelDescription::parse(model_description_xml)?;
        require_fmi2(&md)?;
        md.co_simulation()?;
        Self::assemble(library_path.as_ref(), md, resource_dir.as_ref(), None)
    }

    fn assemble(
        library_path: &Path,
        model_description: ModelDescription,
        resource_dir: &Path,
        extracted: Option<ExtractedFmu>,
    ) -> Result<Fmu> {
        let functions = Fmi2Functions::load(library_path)?;
        let fmu = Fmu {
            inner: Arc::new(Loaded {
                functions,
                model_description,
                resource_uri: resource_uri(resource_dir)?,
                library_path: library_path.to_path_buf(),
                extracted,
            }),
        };
        let platform = fmu.types_platform()?;
        if platform != "default" {
            return Err(MasterError::Library(format!(
                "fmi2GetTypesPlatform returned '{platform}', expected 'default'"
            )));
        }
        let version = fmu.version()?;
        if !version.starts_with("2.") {
            return Err(MasterError::Library(format!(
                "fmi2GetVersion returned '{version}', expected 2.x"
            )));
        }
        Ok(fmu)
    }

    pub fn model_description(&self) -> &ModelDescription {
        &self.inner.model_description
    }

    /// The resource location passed to fmi2Instantiate (`file:///.../resources/`).
    pub fn resource_uri(&self) -> &str {
        &self.inner.resource_uri
    }

    pub fn library_path(&self) -> &Path {
        &self.inner.library_path
    }

    /// Where the archive was unpacked (None for [`Fmu::from_parts`]).
    pub fn unpacked_dir(&self) -> Option<&Path> {
        self.inner.extracted.as_ref().map(ExtractedFmu::root)
    }

    /// The raw function table, for tests that must make deliberately wrong calls.
    pub fn functions(&self) -> &Fmi2Functions {
        &self.inner.functions
    }

    /// fmi2GetTypesPlatform.
    pub fn types_platform(&self) -> Result<String> {
        // SAFETY: takes no arguments; allowed in every state.
        let p = unsafe { (self.inner.functions.fmi2GetTypesPlatform)() };
        c_string_result(p, "fmi2GetTypesPlatform")
    }

    /// fmi2GetVersion.
    pub fn version(&self) -> Result<String> {
        // SAFETY: takes no arguments; allowed in every state.
        let p = unsafe { (self.inner.functions.fmi2GetVersion)() };
        c_string_result(p, "fmi2GetVersion")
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
