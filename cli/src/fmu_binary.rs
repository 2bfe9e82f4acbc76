//! The FMU binary `kafo build` packages: the `kafo-fmu` cdylib of the host platform.
//!
//! `cargo run` builds the `kafo` binary and, of its dependency `kafo-fmu`, only the rlib
//! (cargo never builds a dependency's cdylib). So when this program runs under cargo it
//! asks the same cargo to build the library in the same profile and target directory
//! first: on a fresh clone that is the one extra compile of the kafo-fmu crate (its
//! dependencies are already built), and afterwards a no-op, so a stale library is never
//! packaged. Outside cargo the library is looked up next to the executable.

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
