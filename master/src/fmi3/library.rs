//! Loading an FMI 3.0 Co-Simulation binary and resolving the functions a CS importer
//! calls (the ME/SE-only and array/clock functions are not resolved).

use std::ffi::CStr;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use kafo_fmi3_types::*;

use crate::archive::{resource_path, ExtractedFmu};
use crate::library::sym;
use crate::model_description::{FmiVersion, ModelDescription};
use crate::{MasterError, Result};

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

/// The FMI 3.0 functions of one loaded library that a Co-Simulation importer calls. The
/// library stays loaded as long as this table lives, so the pointers stay valid.
#[allow(non_snake_case)]
pub struct Fmi3Functions {
    pub fmi3GetVersion: fmi3GetVersionTYPE,
    pub fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE,
    pub fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE,
    pub fmi3FreeInstance: fmi3FreeInstanceTYPE,
    pub fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE,
    pub fmi3ExitInitializationMode: fmi3NoArgTYPE,
    pub fmi3Terminate: fmi3NoArgTYPE,
    pub fmi3Reset: fmi3NoArgTYPE,
    pub fmi3GetFloat64: fmi3GetTYPE<fmi3Float64>,
    pub fmi3GetInt32: fmi3GetTYPE<fmi3Int32>,
    pub fmi3GetBoolean: fmi3GetTYPE<u8>,
    pub fmi3GetString: fmi3GetTYPE<fmi3String>,
    pub fmi3SetFloat64: fmi3SetTYPE<fmi3Float64>,
    pub fmi3SetInt32: fmi3SetTYPE<fmi3Int32>,
    pub fmi3SetBoolean: fmi3SetTYPE<fmi3Boolean>,
    pub fmi3SetString: fmi3SetTYPE<fmi3String>,
    pub fmi3GetFMUState: fmi3GetFMUStateTYPE,
    pub fmi3SetFMUState: fmi3SetFMUStateTYPE,
    pub fmi3FreeFMUState: fmi3FreeFMUStateTYPE,
    pub fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE,
    pub fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE,
    pub fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE,
    pub fmi3DoStep: fmi3DoStepTYPE,
    // Last field: dropped (unloaded) after nothing else here can be called.
    _library: libloading::Library,
}

/// Names of the functions [`Fmi3Functions`] resolves.
pub const FMI3_CS_FUNCTIONS: [&str; 23] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateCoSimulation",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat64",
    "fmi3GetInt32",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3SetFloat64",
    "fmi3SetInt32",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3DoStep",
];

impl Fmi3Functions {
    /// dlopen `path` and resolve every function of [`FMI3_CS_FUNCTIONS`]; a missing one
    /// is an error naming it.
    pub fn load(path: &Path) -> Result<Fmi3Functions> {
        // SAFETY: loading runs the library's initialisers; an FMU binary is trusted
        // to be a shared library for this platform (that is what importing means).
        let library = unsafe { libloading::Library::new(path) }
            .map_err(|e| MasterError::Library(format!("{}: {e}", path.display())))?;
        let lib = &library;
        Ok(Fmi3Functions {
            fmi3GetVersion: sym(lib, "fmi3GetVersion", path)?,
            fmi3SetDebugLogging: sym(lib, "fmi3SetDebugLogging", path)?,
            fmi3InstantiateCoSimulation: sym(lib, "fmi3InstantiateCoSimulation", path)?,
            fmi3FreeInstance: sym(lib, "fmi3FreeInstance", path)?,
            fmi3EnterInitializationMode: sym(lib, "fmi3EnterInitializationMode", path)?,
            fmi3ExitInitializationMode: sym(lib, "fmi3ExitInitializationMode", path)?,
            fmi3Terminate: sym(lib, "fmi3Terminate", path)?,
            fmi3Reset: sym(lib, "fmi3Reset", path)?,
            fmi3GetFloat64: sym(lib, "fmi3GetFloat64", path)?,
            fmi3GetInt32: sym(lib, "fmi3GetInt32", path)?,
            fmi3GetBoolean: sym(lib, "fmi3GetBoolean", path)?,
            fmi3GetString: sym(lib, "fmi3GetString", path)?,
            fmi3SetFloat64: sym(lib, "fmi3SetFloat64", path)?,
            fmi3SetInt32: sym(lib, "fmi3SetInt32", path)?,
            fmi3SetBoolean: sym(lib, "fmi3SetBoolean", path)?,
            fmi3SetString: sym(lib, "fmi3SetString", path)?,
            fmi3GetFMUState: sym(lib, "fmi3GetFMUState", path)?,
            fmi3SetFMUState: sym(lib, "fmi3SetFMUState", path)?,
            fmi3FreeFMUState: sym(lib, "fmi3FreeFMUState", path)?,
            fmi3SerializedFMUStateSize: sym(lib, "fmi3SerializedFMUStateSize", path)?,
            fmi3SerializeFMUState: sym(lib, "fmi3SerializeFMUState", path)?,
            fmi3DeserializeFMUState: sym(lib, "fmi3DeserializeFMUState", path)?,
            fmi3DoStep: sym(lib, "fmi3DoStep", path)?,
            _library: library,
        })
    }
}

/// The loaded part of an FMI 3.0 FMU, shared (via Arc) by [`Fmu3`] and its instances.
pub(crate) struct Loaded3 {
    pub(crate) functions: Fmi3Functions,
    pub(crate) model_description: ModelDescription,
    pub(crate) resource_path: std::ffi::CString,
    pub(crate) library_path: PathBuf,
    // Dropped after `functions`, so the library is unloaded before its file goes.
    pub(crate) extracted: Option<ExtractedFmu>,
}

/// An imported FMI 3.0 Co-Simulation FMU: parsed description plus loaded binary. Cheap
/// to share between threads; each [`super::Instance3`] keeps the library loaded.
#[derive(Clone)]
pub struct Fmu3 {
    pub(crate) inner: Arc<Loaded3>,
}

impl std::fmt::Debug for Fmu3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu3")
            .field("model_name", &self.inner.model_description.model_name)
            .field("library", &self.inner.library_path)
            .finish_non_exhaustive()
    }
}

impl Fmu3 {
    /// Unpack the .fmu at `path`, parse its modelDescription.xml (fmiVersion 3.x), and
    /// load `binaries/<this platform>/<modelIdentifier>.<ext>`.
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu3> {
        let extracted = ExtractedFmu::extract(path.as_ref())?;
        let md = ModelDescription::from_file(&extracted.model_description_path()?)?;
        Self::from_extracted(extracted, md)
    }

    /// Load an unpacked archive whose description is already parsed.
    pub(crate) fn from_extracted(extracted: ExtractedFmu, md: ModelDescription) -> Result<Fmu3> {
        require_fmi3(&md)?;
        let binary = extracted.fmi3_binary_path(&md.co_simulation()?.model_identifier)?;
        let resources = extracted.resources_dir()?;
        Self::assemble(&binary, md, &resources, Some(extracted))
    }

    /// Load an unpackaged FMU: a shared library, the text of its modelDescription.xml
    /// and the directory to pass as its resources.
    pub fn from_parts(
        library_path: impl AsRef<Path>,
        model_description_xml: &str,
        resource_dir: impl AsRef<Path>,
    ) -> Result<Fmu3> {
        let md = ModelDescription::parse(model_description_xml)?;
        require_fmi3(&md)?;
        md.co_simulation()?;
        Self::assemble(library_path.as_ref(), md, resource_dir.as_ref(), None)
    }

    fn assemble(
        library_path: &Path,
        model_description: ModelDescription,
        resource_dir: &Path,
        extracted: Option<ExtractedFmu>,
    ) -> Result<Fmu3> {
        let functions = Fmi3Functions::load(library_path)?;
        let fmu = Fmu3 {
            inner: Arc::new(Loaded3 {
                functions,
                model_description,
                resource_path: resource_path(resource_dir)?,
                library_path: library_path.to_path_buf(),
                extracted,
            }),
        };
        let version = fmu.version()?;
        if !version.starts_with("3.") {
            return Err(MasterError::Library(format!(
                "fmi3GetVersion returned '{version}', expected 3.x"
            )));
        }
        Ok(fmu)
    }

    pub fn model_description(&self) -> &ModelDescription {
        &self.inner.model_description
    }

    /// The resourcePath passed to fmi3InstantiateCoSimulation (native, trailing separator).
    pub fn resource_path(&self) -> &CStr {
        &self.inner.resource_path
    }

    pub fn library_path(&self) -> &Path {
        &self.inner.library_path
    }

    /// Where the archive was unpacked (None for [`Fmu3::from_parts`]).
    pub fn unpacked_dir(&self) -> Option<&Path> {
        self.inner.extracted.as_ref().map(ExtractedFmu::root)
    }

    /// The raw function table, for tests that must make deliberately wrong calls.
    pub fn functions(&self) -> &Fmi3Functions {
        &self.inner.functions
    }

    /// fmi3GetVersion.
    pub fn version(&self) -> Result<String> {
        // SAFETY: takes no arguments; allowed in every state.
        let p = unsafe { (self.inner.functions.fmi3GetVersion)() };
        if p.is_null() {
            return Err(MasterError::Library("fmi3GetVersion returned NULL".into()));
        }
        // SAFETY: non-null; the standard says it is a static NUL-terminated string.
        Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }
}

fn require_fmi3(md: &ModelDescription) -> Result<()> {
    if md.version == FmiVersion::Fmi3 {
        Ok(())
    } else {
        Err(MasterError::ModelDescription(format!(
            "fmiVersion is '{}', not 3.x: open it as an FMI 2.0 FMU (Fmu, or AnyFmu)",
            md.fmi_version
        )))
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
