//! Helpers shared by the integration tests: the project's Python (with fmpy), the official
//! FMI headers fmpy installs, and the FMUs built from this crate's cdylib.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

pub mod in_process;
pub mod load_sharing_inputs;
mod python;
pub mod sharing_frames;
pub mod trial_text;
#[allow(unused_imports)]
pub use python::*;

/// One `#[test]` per model, each calling the generic check `$check::<Model>()`, so that a
/// failure names its model: `test_each_model!(check: test_name => Model, ...)`.
#[allow(unused_macros)]
macro_rules! test_each_model {
    ($check:ident: $($test:ident => $model:ty),+ $(,)?) => {
        $(
            #[test]
            fn $test() {
                $check::<$model>();
            }
        )+
    };
}

/// The FMU binary of this test's cargo profile: target/<profile>/libkafo_fmu.so, beside
/// the test executables' deps/ folder. Cargo builds a package's cdylib only for that
/// package's own tests, so once per test binary it is brought up to date with the cargo
/// that runs the tests (`cargo build -p kafo-fmu --lib --profile <this profile>`, a no-op
/// when fresh): the tests of every member load a current library, in debug as in release.
pub fn host_library() -> PathBuf {
    static LIB: OnceLock<PathBuf> = OnceLock::new();
    LIB.get_or_init(|| {
        let exe = std::env::current_exe().expect("test executable");
        let profile_dir = exe
            .parent()
            .and_then(Path::parent)
            .expect("target/<profile>/deps/<test>");
        let profile = match profile_dir.file_name().and_then(|n| n.to_str()) {
            Some("debug") => "dev",
            Some(p) => p,
            None => panic!("no profile folder above {}", exe.display()),
        };
        let lib = profile_dir.join("libkafo_fmu.so");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let target_dir = profile_dir.parent().expect("target/");
        let status = std::process::Command::new(&cargo)
            .args(["build", "-p", "kafo-fmu", "--lib", "--profile", profile])
            .arg("--manifest-path")
            .arg(workspace_root().join("Cargo.toml"))
            .arg("--target-dir")
            .arg(target_dir)
            .status()
            .unwrap_or_else(|e| panic!("cannot run {cargo} to build the FMU binary: {e}"));
        assert!(
            status.success(),
            "building the FMU binary failed ({status})"
        );
        assert!(lib.is_file(), "{} not built", lib.display());
        lib
    })
    .clone()
}

/// Packages every FMU of the registry around `library` into `dir` (FMI 2.0) and
/// `dir/fmi3` (FMI 3.0), as `kafo build` does.
pub fn package_fmus(library: &Path, dir: &Path) {
    let binaries = [(
        kafo_master::package::Platform::Linux64,
        library.to_path_buf(),
    )];
    for entry in kafo_fmu::fmu::registry() {
        let documentation = (entry.documentation)();
        for (fmi3, description, out) in [
            (false, (entry.model_description)(), dir.to_path_buf()),
            (true, (entry.model_description3)(), dir.join("fmi3")),
        ] {
            let contents = kafo_master::package::FmuContents {
                fmi3,
                model_identifier: entry.model_identifier,
                model_description: description,
                documentation: &documentation,
                binaries: &binaries,
                resources: &[],
            };
            kafo_master::package::write_fmu(&contents, &out).expect("write FMU");
        }
    }
}

/// Builds every FMU of the crate once per test binary into a private folder and returns it.
pub fn fmu_dir() -> PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let exe = std::env::current_exe().expect("test executable");
        let name = exe.file_stem().unwrap().to_string_lossy().into_owned();
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fmus-{name}"));
        package_fmus(&host_library(), &dir);
        dir
    })
    .clone()
}

/// The FMI 3.0 archives [`fmu_dir`] holds (its `fmi3/`, the same binary).
pub fn fmi3_fmu_dir() -> PathBuf {
    fmu_dir().join("fmi3")
}

pub fn kafo_fmu() -> PathBuf {
    fmu_dir().join("KafoOrthosis.fmu")
}

pub fn load_sharing_fmu() -> PathBuf {
    fmu_dir().join("LoadSharing.fmu")
}

/// The messages of an instance's (or a refused instantiation's) log, one a line.
pub fn log_messages(records: &[kafo_master::LogRecord]) -> String {
    records
        .iter()
        .map(|r| r.message.as_str())
        .collect::<Vec<_>>()
        .join("\n")
}

/// The names of model `M`'s Real (Float64) outputs, in table order.
pub fn real_output_names<M: kafo_fmu::fmu::slave::FmuModel>() -> Vec<String> {
    use kafo_fmu::fmu::variables::{Access, Causality};
    M::table()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && matches!(v.access, Access::Float64 { .. }))
        .map(|v| v.name.clone())
        .collect()
}
