//! Writes `.fmu` archives: modelDescription.xml, one shared library per platform under
//! binaries/<platform>/<modelIdentifier>.<ext>, documentation/index.html and resources/.
//! The importer reads the same layout (crate::archive).

use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

/// A platform this project builds for, named by its binaries/ folder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
    /// 64-bit ARM Linux. FMI 2.0 defines no folder for it (only win32/win64, linux32/
    /// linux64, darwin32/darwin64); FMI 3.0 names it `aarch64-linux`, and the FMI 2.0
    /// archives use that non-standard folder too, only for this project's own master.
    Aarch64Linux,
}

impl Platform {
    /// The folder name under binaries/ in an FMI 2.0 archive.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    /// The platform tuple (folder under binaries/) in an FMI 3.0 archive.
    pub fn fmi3_folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-linux",
            Platform::Win64 => "x86_64-windows",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    /// The shared-library file extension of the platform.
    pub fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 | Platform::Aarch64Linux => "so",
            Platform::Win64 => "dll",
        }
    }

    /// Whether FMI 2.0 itself names the folder (the FMI 2.0 archives `kafo dist` ships
    /// hold only these).
    pub fn fmi2_standard(self) -> bool {
        !matches!(self, Platform::Aarch64Linux)
    }

    /// The platform of the running master, if it is one of these.
    pub fn host() -> Option<Platform> {
        if cfg!(all(windows, target_arch = "x86_64")) {
            Some(Platform::Win64)
        } else if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
            Some(Platform::Linux64)
        } else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
            Some(Platform::Aarch64Linux)
        } else {
            None
        }
    }
}

/// Everything one archive holds.
pub struct FmuContents<'a> {
    /// FMI 3.0 (platform tuples as folders) or 2.0.
    pub fmi3: bool,
    pub model_identifier: &'a str,
    pub model_description: &'a str,
    pub documentation: &'a str,
    /// The compiled FMU binary per platform (one cdylib may serve several models).
    pub binaries: &'a [(Platform, PathBuf)],
    /// Files under resources/: (name inside resources/, bytes).
    pub resources: &'a [(String, Vec<u8>)],
}

/// Builds `<out_dir>/<modelIdentifier>.fmu`, replacing an existing one atomically.
pub fn write_fmu(contents: &FmuContents, out_dir: &Path) -> Result<PathBuf, String> {
    if contents.binaries.is_empty() {
        return Err(format!(
            "no binary for {}: an FMU needs at least one platform",
            contents.model_identifier
        ));
    }
    let mut binaries = Vec::with_capacity(contents.binaries.len());
    for (platform, path) in contents.binaries {
        let bytes = fs::read(path)
            .map_err(|e| format!("cannot read the FMU binary {}: {e}", path.display()))?;
        binaries.push((*platform, bytes));
    }
    fs::create_dir_all(out_dir).map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let id = contents.model_identifier;
    let path = out_dir.join(format!("{id}.fmu"));
    let tmp = out_dir.join(format!(".{id}.fmu.partial"));
    let file = File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .compression_level(Some(9))
        .unix_permissions(0o644);
    let mut files: Vec<(String, &[u8], u32)> = vec![
        (
            "modelDescription.xml".into(),
            contents.model_description.as_bytes(),
            0o644,
        ),
        (
            "documentation/index.html".into(),
            contents.documentation.as_bytes(),
            0o644,
        ),
    ];
    for (platform, bytes) in &binaries {
        let folder = if contents.fmi3 {
            platform.fmi3_folder()
        } else {
            platform.folder()
        };
        let name = format!("binaries/{folder}/{id}.{}", platform.extension());
        files.push((name, bytes, 0o755));
    }
    for (name, bytes) in contents.resources {
        files.push((format!("resources/{name}"), bytes, 0o644));
    }
    let zerr = |e: zip::result::ZipError| format!("cannot write {}: {e}", tmp.display());
    for (name, data, mode) in files {
        zip.start_file(name, options.unix_permissions(mode))
            .map_err(zerr)?;
        zip.write_all(data)
            .map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
    }
    zip.finish().map_err(zerr)?;
    // Atomic replace, so a master never sees a half-written archive.
    fs::rename(&tmp, &path)
        .map_err(|e| format!("cannot move {} to {}: {e}", tmp.display(), path.display()))?;
    Ok(path)
}
