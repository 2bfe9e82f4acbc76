//! The host FMU binary `kafo build` and the main job package: the `kafo-fmu` cdylib of the
//! running executable's cargo profile, target/<profile>/libkafo_fmu.so.
//!
//! Cargo never builds a dependency's cdylib, so `cargo run` alone leaves only the rlib of
//! `kafo-fmu`. When cargo started this program (it sets `CARGO`) and the workspace it was
//! built from is there, the library is brought up to date first with that same cargo and
//! profile (`cargo build --lib`, a no-op when fresh, so a stale library is never
//! packaged). Nothing else is run or installed: the portable binaries of other platforms
//! come from `kafo dist` (dist.rs, docs/platforms.md).

use std::path::{Path, PathBuf};
use std::process::Command;

/// File name of the host FMU binary.
pub const LIBRARY_FILE: &str = if cfg!(windows) {
    "kafo_fmu.dll"
} else {
    "libkafo_fmu.so"
};

/// The workspace this binary was built from.
pub fn workspace_manifest() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../Cargo.toml")
}

/// The workspace root this binary was built from, if it is still there.
pub fn workspace_root() -> Option<PathBuf> {
    let manifest = workspace_manifest();
    manifest
        .is_file()
        .then(|| manifest.parent().map(Path::to_path_buf))
        .flatten()
}

/// `target/<profile-dir>/` of the running executable, and the cargo profile of that folder.
pub fn profile_dir() -> Result<(PathBuf, String), String> {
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

/// Runs `cargo build --lib` (which builds the kafo-fmu cdylib) for the profile and target
/// directory of the running executable.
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
    if let (Ok(cargo), Some(_)) = (std::env::var("CARGO"), workspace_root()) {
        cargo_build_library(&cargo, &dir, &profile)?;
    }
    let path = dir.join(LIBRARY_FILE);
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!(
            "{LIBRARY_FILE} not found in {} (build it with `cargo build --release --lib`, \
             or pass --library PATH)",
            dir.display()
        ))
    }
}
