//! Helpers shared by the integration tests: the project's Python (with fmpy), the official
//! FMI headers fmpy installs, and the FMUs built from this crate's cdylib.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

mod python;
#[allow(unused_imports)]
pub use python::*;

/// The FMU binary of this build: target/<profile>/libkafo_fmu.so, beside the test
/// executables' deps/ folder (the test command builds it first).
pub fn host_library() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    let profile_dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>/deps/<test>");
    let lib = profile_dir.join("libkafo_fmu.so");
    assert!(
        lib.is_file(),
        "{} not built (run `cargo build --release --workspace` first, as tests/run-all.sh does)",
        lib.display()
    );
    lib
}

/// Packages every FMU of the registry around `library` into `dir`, as `kafo build` does.
pub fn package_fmus(library: &Path, dir: &Path) {
    let binaries = [(
        kafo_master::package::Platform::Linux64,
        library.to_path_buf(),
    )];
    for entry in kafo_fmu::fmu::registry() {
        let documentation = (entry.documentation)();
        let contents = kafo_master::package::FmuContents {
            model_identifier: entry.model_identifier,
            model_description: (entry.model_description)(),
            documentation: &documentation,
            binaries: &binaries,
            resources: &[],
        };
        kafo_master::package::write_fmu(&contents, dir).expect("write FMU");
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

pub fn kafo_fmu() -> PathBuf {
    fmu_dir().join("KafoOrthosis.fmu")
}

pub fn load_sharing_fmu() -> PathBuf {
    fmu_dir().join("LoadSharing.fmu")
}
