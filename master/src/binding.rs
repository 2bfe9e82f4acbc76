//! What the FMI 2.0 and FMI 3.0 importers share at the C boundary: one macro that turns
//! a list of functions into a resolved function table, the generic loading of an FMU's
//! parts ([`Loaded`] over an [`FmiApi`]), and the status, string and length checks every
//! FMI call needs. Each version keeps only its signatures and what its standard differs in.

use std::ffi::{c_char, c_int, CStr, CString};
use std::path::{Path, PathBuf};

use crate::archive::ExtractedFmu;
use crate::instance::{LogCollector, Status};
use crate::model_description::{FmiVersion, ModelDescription};
use crate::{MasterError, Result};

/// dlopen an FMU binary.
pub(crate) fn open_library(path: &Path) -> Result<libloading::Library> {
    // SAFETY: loading runs the library's initialisers; an FMU binary is trusted to be a
    // shared library for this platform (that is what importing means).
    unsafe { libloading::Library::new(path) }
        .map_err(|e| MasterError::Library(format!("{}: {e}", path.display())))
}

/// The function `name` of `lib`, as the pointer type `T`.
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

/// A function table `$table` with one field per FMI function (named as the function),
/// the list `$names` of those names, and `$table::load`, which resolves each by name.
macro_rules! function_table {
    ($(#[$doc:meta])* $table:ident, $names:ident { $($function:ident: $t:ty,)* }) => {
        $(#[$doc])*
        #[allow(non_snake_case)]
        pub struct $table {
            $(pub $function: $t,)*
            // Last field: dropped (unloaded) after nothing else here can be called.
            _library: libloading::Library,
        }

        #[doc = concat!("Names of the functions [`", stringify!($table), "`] resolves.")]
        pub const $names: [&str; [$(stringify!($function)),*].len()] =
            [$(stringify!($function)),*];

        impl $table {
            #[doc = concat!("dlopen `path` and resolve every function of [`", stringify!($names), "`]; a missing one is an error naming it.")]
            pub fn load(path: &std::path::Path) -> $crate::Result<$table> {
                let library = $crate::binding::open_library(path)?;
                Ok($table {
                    $($function: $crate::binding::sym(&library, stringify!($function), path)?,)*
                    _library: library,
                })
            }
        }

        impl $crate::binding::FunctionTable for $table {
            fn load(path: &std::path::Path) -> $crate::Result<$table> {
                $table::load(path)
            }
        }
    };
}
pub(crate) use function_table;

/// A table of resolved FMI functions (made by `function_table!`).
pub(crate) trait FunctionTable: Sized {
    fn load(library_path: &Path) -> Result<Self>;
}

/// What loading differs in between the FMI versions.
pub(crate) trait FmiApi: Sized {
    type Functions: FunctionTable;
    /// How the resources directory is handed to the FMU (FMI 2.0 a URI, 3.0 a path).
    type Resource;
    const VERSION: FmiVersion;
    /// How the version's fmiVersion and GetVersion strings start ("2." or "3.").
    const SERIES: &'static str;
    /// Where to open an FMU of the other version, for the error on a version mismatch.
    const OTHER: &'static str;
    fn binary_path(extracted: &ExtractedFmu, model_identifier: &str) -> Result<PathBuf>;
    fn resource(dir: &Path) -> Result<Self::Resource>;
    /// The name of the version's GetVersion, whose answer must start with `SERIES`.
    const GET_VERSION: &'static str;
    /// What else the loaded binary must answer before it is used (FMI 2.0: its platform).
    fn check(_loaded: &Loaded<Self>) -> Result<()> {
        Ok(())
    }
    /// The answer of GetVersion.
    fn version(functions: &Self::Functions) -> Result<String>;
}

/// The loaded part of an FMU, shared (via Arc) by its handle and its instances.
pub(crate) struct Loaded<A: FmiApi> {
    pub(crate) functions: A::Functions,
    pub(crate) model_description: ModelDescription,
    pub(crate) resource: A::Resource,
    pub(crate) library_path: PathBuf,
    // Dropped after `functions`, so the library is unloaded before its file goes.
    pub(crate) extracted: Option<ExtractedFmu>,
}

/// Unpack the .fmu at `path` and parse its modelDescription.xml.
pub(crate) fn extract(path: &Path) -> Result<(ExtractedFmu, ModelDescription)> {
    let extracted = ExtractedFmu::extract(path)?;
    let md = ModelDescription::from_file(&extracted.model_description_path()?)?;
    Ok((extracted, md))
}

impl<A: FmiApi> Loaded<A> {
    /// Load an unpacked archive whose description is already parsed.
    pub(crate) fn from_extracted(extracted: ExtractedFmu, md: ModelDescription) -> Result<Self> {
        Self::require_version(&md)?;
        let binary = A::binary_path(&extracted, &md.co_simulation()?.model_identifier)?;
        let resources = extracted.resources_dir()?;
        Self::assemble(&binary, md, &resources, Some(extracted))
    }

    /// Load an unpackaged FMU: a shared library, the text of its modelDescription.xml
    /// and the directory to pass as its resources.
    pub(crate) fn from_parts(library: &Path, xml: &str, resource_dir: &Path) -> Result<Self> {
        let md = ModelDescription::parse(xml)?;
        Self::require_version(&md)?;
        md.co_simulation()?;
        Self::assemble(library, md, resource_dir, None)
    }

    fn assemble(
        library_path: &Path,
        model_description: ModelDescription,
        resource_dir: &Path,
        extracted: Option<ExtractedFmu>,
    ) -> Result<Self> {
        let loaded = Loaded {
            functions: A::Functions::load(library_path)?,
            model_description,
            resource: A::resource(resource_dir)?,
            library_path: library_path.to_path_buf(),
            extracted,
        };
        A::check(&loaded)?;
        require_prefix(A::version(&loaded.functions)?, A::SERIES, A::GET_VERSION)?;
        Ok(loaded)
    }

    fn require_version(md: &ModelDescription) -> Result<()> {
        if md.version == A::VERSION {
            Ok(())
        } else {
            Err(MasterError::ModelDescription(format!(
                "fmiVersion is '{}', not {}x: open it as {}",
                md.fmi_version,
                A::SERIES,
                A::OTHER
            )))
        }
    }
}

/// The static string a no-argument query such as fmi2GetVersion returned.
pub(crate) fn static_string(p: *const c_char, function: &'static str) -> Result<String> {
    if p.is_null() {
        return Err(MasterError::Library(format!("{function} returned NULL")));
    }
    // SAFETY: non-null; the standard says it is a static NUL-terminated string.
    Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// A version string that must start with `prefix` (e.g. "2.").
pub(crate) fn require_prefix(value: String, prefix: &str, function: &str) -> Result<()> {
    if value.starts_with(prefix) {
        Ok(())
    } else {
        Err(MasterError::Library(format!(
            "{function} returned '{value}', expected {prefix}x"
        )))
    }
}

/// An FMI status (both versions: 0 OK, 1 Warning) as a Result that carries what the
/// FMU logged since `mark` when the call failed.
pub(crate) fn check_status(
    status: c_int,
    function: &'static str,
    log: &LogCollector,
    mark: usize,
) -> Result<Status> {
    match status {
        0 => Ok(Status::Ok),
        1 => Ok(Status::Warning),
        _ => Err(MasterError::Status {
            function,
            status,
            log: log.since(mark),
        }),
    }
}

pub(crate) fn c_string(s: &str, what: &str) -> Result<CString> {
    CString::new(s).map_err(|_| MasterError::InvalidArgument(format!("{what} contains a NUL byte")))
}

/// Owned C copies of `items`; keep them alive while the FMU reads [`pointers`] to them.
pub(crate) fn c_strings(items: &[&str], what: &str) -> Result<Vec<CString>> {
    items.iter().map(|s| c_string(s, what)).collect()
}

pub(crate) fn pointers(owned: &[CString]) -> Vec<*const c_char> {
    owned.iter().map(|c| c.as_ptr()).collect()
}

/// Run `f` with SetDebugLogging's (count, array) for `categories` (NULL for none) while
/// their C copies live.
pub(crate) fn with_categories<R>(
    categories: &[&str],
    f: impl FnOnce(usize, *const *const c_char) -> R,
) -> Result<R> {
    let owned = c_strings(categories, "log category")?;
    let ptrs = pointers(&owned);
    let p = if ptrs.is_empty() {
        std::ptr::null()
    } else {
        ptrs.as_ptr()
    };
    Ok(f(ptrs.len(), p))
}

pub(crate) fn lossy(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: non-null; the FMU passes NUL-terminated strings (standard).
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Copy the strings a Get{String} call returned; a NULL one is an error.
pub(crate) fn copy_strings(
    raw: &[*const c_char],
    vrs: &[u32],
    values: &mut [String],
    function: &str,
) -> Result<()> {
    for ((v, r), vr) in values.iter_mut().zip(raw).zip(vrs) {
        if r.is_null() {
            return Err(MasterError::Library(format!(
                "{function} returned a NULL string for value reference {vr}"
            )));
        }
        *v = lossy(*r);
    }
    Ok(())
}

pub(crate) fn same_len(a: usize, b: usize, what: &str) -> Result<()> {
    if a == b {
        Ok(())
    } else {
        Err(MasterError::InvalidArgument(format!(
            "{what}: {a} value references but {b} values"
        )))
    }
}

/// The parts of an instance type that the versions share but for names: the accessors
/// of its name and log, freeing (once, by `free` or drop), Debug, and `call`, which runs
/// one FMI function and turns its status into a Result carrying what it logged.
/// `$handle` is the field holding the FMU's instance pointer of type `$handle_ty`. Also
/// get_boolean and get_string, converted from the FMU's types: `$get_array` calls one
/// Get function (of type `$get_ty`) on a buffer, `$false` is the version's false.
macro_rules! instance_common {
    (
        $instance:ident,
        $handle:ident: $handle_ty:ty,
        $functions:ty,
        $free:ident,
        $get_array:path,
        $get_ty:ident,
        $get_boolean:ident = $false:expr,
        $get_string:ident $(,)?
    ) => {
        impl $instance {
            #[doc = concat!(stringify!($get_boolean), "; non-zero is true.")]
            pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<Status> {
                let to_bool = |raw: &[_], values: &mut [bool]| {
                    for (v, r) in values.iter_mut().zip(raw) {
                        *v = *r != $false;
                    }
                    Ok(())
                };
                let function = stringify!($get_boolean);
                self.get_converted(function, vrs, values, $false, |f| f.$get_boolean, to_bool)
            }

            #[doc = concat!(stringify!($get_string), "; the strings are copied at once.")]
            pub fn get_string(&mut self, vrs: &[u32], values: &mut [String]) -> Result<Status> {
                let function = stringify!($get_string);
                let copy = |raw: &[_], values: &mut [String]| {
                    $crate::binding::copy_strings(raw, vrs, values, function)
                };
                let null = std::ptr::null();
                self.get_converted(function, vrs, values, null, |f| f.$get_string, copy)
            }

            pub fn name(&self) -> &str {
                &self.name
            }

            pub fn functions(&self) -> &$functions {
                &self.fmu.functions
            }

            /// Remove and return everything logged so far.
            pub fn take_log(&self) -> Vec<LogRecord> {
                self.log.take()
            }

            /// A copy of everything logged and not yet taken.
            pub fn log_records(&self) -> Vec<LogRecord> {
                self.log.since(0)
            }

            /// Echo log records to stderr as they arrive.
            pub fn set_log_echo(&self, on: bool) {
                self.log.set_echo(on);
            }

            #[doc = concat!(stringify!($free), " now (dropping does the same).")]
            pub fn free(mut self) {
                self.free_now();
            }

            fn free_now(&mut self) {
                let c = std::mem::replace(&mut self.$handle, std::ptr::null_mut());
                if !c.is_null() {
                    // SAFETY: `c` came from instantiating and is freed only here, once.
                    unsafe { (self.fmu.functions.$free)(c) }
                }
            }

            fn call(
                &mut self,
                function: &'static str,
                f: impl FnOnce(&$functions, $handle_ty) -> std::ffi::c_int,
            ) -> Result<Status> {
                let mark = self.log.len();
                let status = f(&self.fmu.functions, self.$handle);
                $crate::binding::check_status(status, function, &self.log, mark)
            }

            /// A get by the table's function that `get` picks, through `raw`, a buffer of
            /// the FMU's representation (one `fill` per value reference), whose values
            /// `convert` turns into `values`.
            fn get_converted<R: Clone, T>(
                &mut self,
                function: &'static str,
                vrs: &[u32],
                values: &mut [T],
                fill: R,
                get: impl FnOnce(&$functions) -> $get_ty<R>,
                convert: impl FnOnce(&[R], &mut [T]) -> Result<()>,
            ) -> Result<Status> {
                $crate::binding::same_len(vrs.len(), values.len(), function)?;
                let mut raw = vec![fill; vrs.len()];
                let status = self.call(function, |f, c| unsafe {
                    // SAFETY: `raw` holds vrs.len() elements; `c` is this live instance.
                    $get_array(get(f), c, vrs, &mut raw)
                })?;
                convert(&raw, values)?;
                Ok(status)
            }
        }

        impl Drop for $instance {
            fn drop(&mut self) {
                self.free_now();
            }
        }

        impl std::fmt::Debug for $instance {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct(stringify!($instance))
                    .field("name", &self.name)
                    .field(stringify!($handle), &self.$handle)
                    .finish_non_exhaustive()
            }
        }
    };
}
pub(crate) use instance_common;

/// The FMU-state methods of an instance type, alike in both versions but for the
/// functions' names (FMI 2.0 fmi2GetFMUstate ..., FMI 3.0 fmi3GetFMUState ...).
macro_rules! fmu_state_methods {
    ($get:ident, $set:ident, $free:ident, $size:ident, $serialize:ident, $deserialize:ident) => {
        pub fn get_fmu_state(&mut self) -> Result<FmuState> {
            let mut state = std::ptr::null_mut();
            self.call(stringify!($get), |f, c| unsafe {
                // SAFETY: `state` is a valid out-pointer (NULL asks for a new state).
                (f.$get)(c, &mut state)
            })?;
            Ok(FmuState(state))
        }

        pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<Status> {
            self.call(stringify!($set), |f, c| unsafe {
                // SAFETY: the handle came from this FMU (FmuState::from_raw is unsafe).
                (f.$set)(c, state.0)
            })
        }

        pub fn free_fmu_state(&mut self, state: FmuState) -> Result<Status> {
            let mut raw = state.0;
            self.call(stringify!($free), |f, c| unsafe {
                // SAFETY: a handle from this FMU, passed by pointer as the standard wants.
                (f.$free)(c, &mut raw)
            })
        }

        pub fn serialized_fmu_state_size(&mut self, state: &FmuState) -> Result<usize> {
            let mut size = 0usize;
            self.call(stringify!($size), |f, c| unsafe {
                // SAFETY: valid handle and out-pointer.
                (f.$size)(c, state.0, &mut size)
            })?;
            Ok(size)
        }

        #[doc = concat!(stringify!($size), " followed by ", stringify!($serialize), ".")]
        pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
            let size = self.serialized_fmu_state_size(state)?;
            let mut bytes = vec![0u8; size];
            self.call(stringify!($serialize), |f, c| unsafe {
                // SAFETY: `bytes` holds exactly `size` bytes.
                (f.$serialize)(c, state.0, bytes.as_mut_ptr().cast(), size)
            })?;
            Ok(bytes)
        }

        #[doc = concat!(stringify!($deserialize), " into a new state.")]
        pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
            let mut state = std::ptr::null_mut();
            self.call(stringify!($deserialize), |f, c| unsafe {
                // SAFETY: `bytes` is valid for its length; `state` is a valid out-pointer.
                (f.$deserialize)(c, bytes.as_ptr().cast(), bytes.len(), &mut state)
            })?;
            Ok(FmuState(state))
        }
    };
}
pub(crate) use fmu_state_methods;

/// Methods that call an FMI function taking nothing but the instance.
macro_rules! no_argument_calls {
    ($($name:ident: $function:ident),* $(,)?) => {
        $(pub fn $name(&mut self) -> Result<Status> {
            // SAFETY: a live instance is all the function takes.
            self.call(stringify!($function), |f, c| unsafe { (f.$function)(c) })
        })*
    };
}
pub(crate) use no_argument_calls;

/// The methods of an FMU handle (`Fmu`, `Fmu3`: an `inner: Arc<Loaded<$api>>`) that do
/// not depend on the FMI version.
macro_rules! fmu_handle_common {
    ($fmu:ident, $api:ty, $functions:ty, $get_version:literal, $(#[$open_doc:meta])*) => {
        impl $fmu {
            $(#[$open_doc])*
            pub fn open(path: impl AsRef<Path>) -> Result<$fmu> {
                let (extracted, md) = $crate::binding::extract(path.as_ref())?;
                Self::from_extracted(extracted, md)
            }

            #[doc = concat!($get_version, ".")]
            pub fn version(&self) -> Result<String> {
                <$api as FmiApi>::version(&self.inner.functions)
            }

            /// Load an unpacked archive whose description is already parsed.
            pub(crate) fn from_extracted(
                extracted: ExtractedFmu,
                md: ModelDescription,
            ) -> Result<$fmu> {
                let inner = Arc::new(Loaded::<$api>::from_extracted(extracted, md)?);
                Ok($fmu { inner })
            }

            /// Load an unpackaged FMU: a shared library, the text of its
            /// modelDescription.xml and the directory to pass as its resources (for tests
            /// of a fresh build).
            pub fn from_parts(
                library_path: impl AsRef<Path>,
                model_description_xml: &str,
                resource_dir: impl AsRef<Path>,
            ) -> Result<$fmu> {
                let (library, dir) = (library_path.as_ref(), resource_dir.as_ref());
                let md = model_description_xml;
                let inner = Arc::new(Loaded::<$api>::from_parts(library, md, dir)?);
                Ok($fmu { inner })
            }

            pub fn model_description(&self) -> &ModelDescription {
                &self.inner.model_description
            }

            pub fn library_path(&self) -> &Path {
                &self.inner.library_path
            }

            #[doc = concat!("Where the archive was unpacked (None for [`", stringify!($fmu), "::from_parts`]).")]
            pub fn unpacked_dir(&self) -> Option<&Path> {
                self.inner.extracted.as_ref().map(ExtractedFmu::root)
            }

            /// The raw function table, for tests that must make deliberately wrong calls.
            pub fn functions(&self) -> &$functions {
                &self.inner.functions
            }
        }

        impl std::fmt::Debug for $fmu {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct(stringify!($fmu))
                    .field("model_name", &self.inner.model_description.model_name)
                    .field("library", &self.inner.library_path)
                    .finish_non_exhaustive()
            }
        }
    };
}
pub(crate) use fmu_handle_common;
