//! The FMU binaries `kafo build` packages: the `kafo-fmu` cdylib per platform.
//!
//! `cargo run` builds the `kafo` binary and, of its dependency `kafo-fmu`, only the rlib
//! (cargo never builds a dependency's cdylib). So when this program runs under cargo
//! (release profile) it builds the libraries itself, every time (a no-op when fresh, so a
//! stale library is never packaged):
//! - linux64: `tools/cross-build.sh --only linux` (cargo-zigbuild against glibc 2.17;
//!   installs ziglang and cargo-zigbuild from PyPI into .venv when missing; std rebuilt by
//!   Debian's rustc-web where the test command installed it). Where that is
//!   not possible (no network, no Python) the host build of the library is used, and the
//!   main job says so.
//! - win64: `tools/cross-build.sh --only win`, where Debian's rustc-web and mingw-w64 are
//!   installed (the test command installs them).
//!
//! Outside cargo the host library is looked up next to the executable.

use std::path::{Path, PathBuf};
use std::process::Command;

/// File name of the host FMU binary.
pub const LIBRARY_FILE: &str = if cfg!(windows) {
    "kafo_fmu.dll"
} else {
    "libkafo_fmu.so"
};

/// The workspace this binary was built from.
fn workspace_manifest() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../Cargo.toml")
}

/// `target/<profile-dir>/` of the running executable, and the cargo profile of that folder.
fn profile_dir() -> Result<(PathBuf, String), String> {
    let exe = std::env::current_exe()
        .map_err(|e| format!("cannot locate the running executable: {e}"))?;
    let dir = exe
        .parent()
        .ok_or_else(|| format!("{} has no parent folder", exe.display()))?;
    // Test executables live in target/<profile>/deps.
    let dir = if dir.file_name().is_some_and(|n| n == "deps") {
        dir.parent().unwrap_or(dir)
    } else {
        dir
    };
    let profile = match dir.file_name().and_then(|n| n.to_str()) {
        Some("debug") => "dev".to_string(),
        Some(other) => other.to_string(),
        None => {
            return Err(format!(
                "cannot tell the cargo profile of {}",
                dir.display()
            ))
        }
    };
    Ok((dir.to_path_buf(), profile))
}

/// Runs `cargo build --lib` (which builds the kafo-fmu cdylib) for the profile and target directory of the
/// running executable.
fn cargo_build_library(cargo: &str, dir: &Path, profile: &str) -> Result<(), String> {
    let target_dir = dir
        .parent()
        .ok_or_else(|| format!("{} has no parent folder", dir.display()))?;
    let status = Command::new(cargo)
        .arg("build")
        .arg("--manifest-path")
        .arg(workspace_manifest())
        // No -p: the default members, as `cargo run` at the root selects them, so that
        // the dependencies' features unify the same way and nothing is compiled twice.
        .args(["--lib", "--profile", profile])
        .arg("--target-dir")
        .arg(target_dir)
        .status()
        .map_err(|e| format!("cannot run {cargo} to build the FMU binary: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!(
            "building the FMU binary with {cargo} failed ({status})"
        ))
    }
}

/// The platform binaries of one build, and what the caller should tell the user.
pub struct PlatformBinaries {
    pub linux64: PathBuf,
    pub win64: Option<PathBuf>,
    pub notes: Vec<String>,
}

fn cross_build(root: &Path, target_dir: &Path, platform: &str) -> Result<(), String> {
    let status = Command::new("bash")
        .arg(root.join("tools/cross-build.sh"))
        // The main job installs no Debian packages: linux64 uses Debian's rustc-web (std
        // without the backtrace symbolizer) only where the test command installed it.
        .args(["--only", platform, "--no-wine", "--no-std-apt"])
        .args(["--package", "kafo-fmu", "--lib-name", "kafo_fmu"])
        .arg("--target-dir")
        .arg(target_dir)
        .current_dir(root)
        .status()
        .map_err(|e| format!("cannot run tools/cross-build.sh: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!(
            "tools/cross-build.sh --only {platform} failed ({status})"
        ))
    }
}

/// Debian's rustc-web and the mingw-w64 linker, which the win64 build needs.
fn windows_tools_installed() -> bool {
    let debian_rustc = Command::new("/usr/bin/rustc")
        .arg("-V")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).contains("source tarball"));
    debian_rustc
        && Command::new("x86_64-w64-mingw32-gcc")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
}

/// The binaries to package (see the module docs).
pub fn platform_binaries() -> Result<PlatformBinaries, String> {
    let (dir, profile) = profile_dir()?;
    let under_cargo = std::env::var_os("CARGO").is_some()
        && workspace_manifest().is_file()
        && std::env::var_os("KAFO_NO_CARGO_BUILD").is_none();
    if !(under_cargo && profile == "release") {
        return Ok(PlatformBinaries {
            linux64: host_library()?,
            win64: None,
            notes: Vec::new(),
        });
    }
    let root = workspace_manifest()
        .parent()
        .map(Path::to_path_buf)
        .ok_or("no workspace folder")?;
    let target_dir = dir.parent().ok_or("no target folder")?.to_path_buf();
    let mut notes = Vec::new();
    let portable = target_dir
        .join("x86_64-unknown-linux-gnu/dist")
        .join(LIBRARY_FILE);
    let linux64 = match cross_build(&root, &target_dir, "linux") {
        Ok(()) if portable.is_file() => portable,
        outcome => {
            let why = outcome
                .err()
                .unwrap_or_else(|| format!("{} missing", portable.display()));
            notes.push(format!(
                "linux64 binary built against this machine's glibc, not 2.17 ({why})"
            ));
            host_library()?
        }
    };
    let win64 = if windows_tools_installed() {
        cross_build(&root, &target_dir, "win")?;
        let dll = target_dir.join("win/x86_64-win7-windows-gnu/dist/kafo_fmu.dll");
        dll.is_file().then_some(dll)
    } else {
        notes.push(
            "no win64 binary: Debian's rustc-web and gcc-mingw-w64-x86-64 are not installed \
             (bash tools/cross-build.sh installs them)"
                .into(),
        );
        None
    };
    Ok(PlatformBinaries {
        linux64,
        win64,
        notes,
    })
}

/// The host FMU binary, built first when running under cargo (see the module docs).
pub fn host_library() -> Result<PathBuf, String> {
    let (dir, profile) = profile_dir()?;
    let under_cargo = std::env::var("CARGO").ok().filter(|_| {
        workspace_manifest().is_file() && std::env::var_os("KAFO_NO_CARGO_BUILD").is_none()
    });
    if let Some(cargo) = under_cargo {
        cargo_build_library(&cargo, &dir, &profile)?;
    }
    let path = dir.join(LIBRARY_FILE);
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!(
            "{LIBRARY_FILE} not found in {} (build it with `cargo build --release -p kafo-fmu`, \
             or pass --library PATH)",
            dir.display()
        ))
    }
}
