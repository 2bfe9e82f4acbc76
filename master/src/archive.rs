//! Unpacking an .fmu (a zip archive) into a private temporary directory.

use std::fs;
use std::io::{self, Read};
use std::path::{Path, PathBuf};

use tempfile::TempDir;

use super::{MasterError, Result};
use crate::package::Platform;

/// Refuse archives that would unpack to more than this (zip-bomb guard).
const MAX_UNPACKED_BYTES: u64 = 4 << 30;

/// An .fmu unpacked into a temporary directory that is deleted on drop.
#[derive(Debug)]
pub struct ExtractedFmu {
    dir: TempDir,
}

/// Unzips `archive` into a new temporary directory (name starting with `prefix`), refusing
/// entries that would land outside it (absolute paths, `..`), symbolic links (which could
/// point anywhere) and more than [`MAX_UNPACKED_BYTES`] in all (a zip bomb): the .fmu
/// importer and the .ssp reader both unpack through it.
pub(crate) fn unpack(archive: &Path, prefix: &str) -> Result<TempDir> {
    unpack_within(archive, prefix, MAX_UNPACKED_BYTES)
}

/// [`unpack`] with `max_bytes` in place of [`MAX_UNPACKED_BYTES`].
fn unpack_within(archive: &Path, prefix: &str, max_bytes: u64) -> Result<TempDir> {
    let file = fs::File::open(archive)
        .map_err(|e| MasterError::io(format!("opening {}", archive.display()), e))?;
    let mut zip = zip::ZipArchive::new(io::BufReader::new(file)).map_err(|e| {
        MasterError::Archive(format!("{} is not a zip archive: {e}", archive.display()))
    })?;
    let dir = tempfile::Builder::new()
        .prefix(prefix)
        .tempdir()
        .map_err(|e| MasterError::io("creating a temporary directory", e))?;
    let mut budget = max_bytes;
    for i in 0..zip.len() {
        let mut entry = zip
            .by_index(i)
            .map_err(|e| MasterError::Archive(format!("entry #{i}: {e}")))?;
        let raw_name = String::from_utf8_lossy(entry.name_raw()).into_owned();
        // enclosed_name() would quietly make "/x" relative; an FMU with absolute
        // entries is broken or hostile, so refuse it instead.
        let absolute = raw_name.starts_with(['/', '\\']) || raw_name.get(1..2) == Some(":");
        let rel = (!absolute)
            .then(|| entry.enclosed_name())
            .flatten()
            .ok_or_else(|| {
                MasterError::Archive(format!(
                    "entry '{raw_name}' has an unsafe path (absolute or leaving the archive)"
                ))
            })?;
        if entry.is_symlink() {
            return Err(MasterError::Archive(format!(
                "entry '{raw_name}' is a symbolic link, which an FMU or SSP must not contain"
            )));
        }
        let target = dir.path().join(&rel);
        if entry.is_dir() {
            fs::create_dir_all(&target)
                .map_err(|e| MasterError::io(format!("creating {}", target.display()), e))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent)
                .map_err(|e| MasterError::io(format!("creating {}", parent.display()), e))?;
        }
        let mut out = fs::File::create(&target)
            .map_err(|e| MasterError::io(format!("creating {}", target.display()), e))?;
        // Read one byte past the budget so that exceeding it is detectable.
        let written = io::copy(&mut (&mut entry).take(budget + 1), &mut out)
            .map_err(|e| MasterError::Archive(format!("cannot unpack entry '{raw_name}': {e}")))?;
        if written > budget {
            return Err(MasterError::Archive(format!(
                "{} unpacks to more than {max_bytes} bytes",
                archive.display()
            )));
        }
        budget -= written;
    }
    Ok(dir)
}

impl ExtractedFmu {
    /// Unzips `fmu_path` ([`unpack`]).
    pub fn extract(fmu_path: &Path) -> Result<ExtractedFmu> {
        Ok(ExtractedFmu {
            dir: unpack(fmu_path, "kafo-fmu-")?,
        })
    }

    /// The directory the archive was unpacked into.
    pub fn root(&self) -> &Path {
        self.dir.path()
    }

    pub fn model_description_path(&self) -> Result<PathBuf> {
        let p = self.root().join("modelDescription.xml");
        if p.is_file() {
            Ok(p)
        } else {
            Err(MasterError::Archive(
                "no modelDescription.xml at the archive root".into(),
            ))
        }
    }

    /// The binary for the platform this master runs on, which must exist:
    /// `binaries/linux64/<modelIdentifier>.so`, `binaries/win64/<modelIdentifier>.dll` or,
    /// on 64-bit ARM Linux, `binaries/aarch64-linux/<modelIdentifier>.so` — a folder FMI
    /// 2.0 does not define (FMI 3.0's platform tuple), see [`Platform::Aarch64Linux`].
    pub fn binary_path(&self, model_identifier: &str) -> Result<PathBuf> {
        let platform = Platform::host().ok_or_else(|| {
            MasterError::Archive(format!(
                "no FMI binaries/ folder for this master's platform ({} {})",
                std::env::consts::OS,
                std::env::consts::ARCH
            ))
        })?;
        let rel = format!(
            "binaries/{}/{model_identifier}.{}",
            platform.folder(),
            platform.extension()
        );
        self.existing(rel)
    }

    /// The FMI 3.0 binary for the platform this master runs on, which must exist:
    /// `binaries/<platform tuple>/<modelIdentifier>.<so|dll|dylib>` ([`fmi3_platform`]).
    pub fn fmi3_binary_path(&self, model_identifier: &str) -> Result<PathBuf> {
        let (tuple, ext) = fmi3_platform().ok_or_else(|| {
            MasterError::Archive("this host has no FMI 3.0 platform tuple".into())
        })?;
        let rel = format!("binaries/{tuple}/{model_identifier}.{ext}");
        self.existing(rel)
    }

    /// The file `rel` of the archive, which must exist.
    fn existing(&self, rel: String) -> Result<PathBuf> {
        let p = self.root().join(&rel);
        if p.is_file() {
            Ok(p)
        } else {
            Err(MasterError::Archive(format!("no {rel} in the archive")))
        }
    }

    /// `resources/` (created empty if the archive has none, so that the FMU always
    /// gets a valid resource location).
    pub fn resources_dir(&self) -> Result<PathBuf> {
        let p = self.root().join("resources");
        fs::create_dir_all(&p)
            .map_err(|e| MasterError::io(format!("creating {}", p.display()), e))?;
        Ok(p)
    }
}

/// The FMI 3.0 platform tuple of this host and its shared-library extension
/// (`x86_64-linux`/`so`, `x86_64-windows`/`dll`, `aarch64-linux`/`so`, ...).
pub fn fmi3_platform() -> Option<(&'static str, &'static str)> {
    let arch = if cfg!(target_arch = "x86_64") {
        "x86_64"
    } else if cfg!(target_arch = "aarch64") {
        "aarch64"
    } else {
        return None;
    };
    let (os, ext) = if cfg!(target_os = "linux") {
        ("linux", "so")
    } else if cfg!(windows) {
        ("windows", "dll")
    } else if cfg!(target_os = "macos") {
        ("darwin", "dylib")
    } else {
        return None;
    };
    Some(match (arch, os) {
        ("x86_64", "linux") => ("x86_64-linux", ext),
        ("x86_64", "windows") => ("x86_64-windows", ext),
        ("x86_64", _) => ("x86_64-darwin", ext),
        ("aarch64", "linux") => ("aarch64-linux", ext),
        ("aarch64", "windows") => ("aarch64-windows", ext),
        _ => ("aarch64-darwin", ext),
    })
}

/// FMI 3.0's resourcePath: the directory's absolute native path with a trailing separator.
pub fn resource_path(dir: &Path) -> Result<std::ffi::CString> {
    let abs = std::path::absolute(dir)
        .map_err(|e| MasterError::io(format!("making {} absolute", dir.display()), e))?;
    #[cfg(unix)]
    let mut bytes = {
        use std::os::unix::ffi::OsStrExt;
        abs.as_os_str().as_bytes().to_vec()
    };
    #[cfg(not(unix))]
    let mut bytes = abs.to_string_lossy().into_owned().into_bytes();
    if !bytes.ends_with(std::path::MAIN_SEPARATOR_STR.as_bytes()) {
        bytes.extend_from_slice(std::path::MAIN_SEPARATOR_STR.as_bytes());
    }
    std::ffi::CString::new(bytes)
        .map_err(|_| MasterError::InvalidArgument(format!("{} contains a NUL byte", abs.display())))
}

/// The `file:///abs/path/` URI of a directory, with a trailing slash, every byte
/// outside the URI "unreserved" set and '/' percent-encoded (spaces, non-ASCII, '%').
pub fn resource_uri(dir: &Path) -> Result<String> {
    let abs = std::path::absolute(dir)
        .map_err(|e| MasterError::io(format!("making {} absolute", dir.display()), e))?;
    #[cfg(unix)]
    let bytes = {
        use std::os::unix::ffi::OsStrExt;
        abs.as_os_str().as_bytes().to_vec()
    };
    #[cfg(not(unix))]
    let bytes = abs.to_string_lossy().replace('\\', "/").into_bytes();
    let mut uri = String::from("file://");
    if bytes.first() != Some(&b'/') {
        uri.push('/');
    }
    for &b in &bytes {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'.' | b'_' | b'~' | b'/') {
            uri.push(char::from(b));
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    if !uri.ends_with('/') {
        uri.push('/');
    }
    Ok(uri)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;
    use zip::write::SimpleFileOptions;

    fn write_zip(path: &Path, entries: &[(&str, &[u8])]) {
        let mut zw = zip::ZipWriter::new(fs::File::create(path).unwrap());
        let opts =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        for (name, data) in entries {
            zw.start_file(*name, opts).unwrap();
            zw.write_all(data).unwrap();
        }
        zw.finish().unwrap();
    }

    #[test]
    fn extracts_layout() {
        let tmp = tempfile::tempdir().unwrap();
        let fmu = tmp.path().join("m.fmu");
        write_zip(
            &fmu,
            &[
                ("modelDescription.xml", b"<x/>"),
                ("binaries/linux64/m.so", b"not really"),
                ("resources/table.csv", b"1,2\n"),
            ],
        );
        let x = ExtractedFmu::extract(&fmu).unwrap();
        assert_eq!(
            fs::read(x.model_description_path().unwrap()).unwrap(),
            b"<x/>"
        );
        assert!(x
            .binary_path("m")
            .unwrap()
            .ends_with("binaries/linux64/m.so"));
        assert!(x
            .binary_path("other")
            .unwrap_err()
            .to_string()
            .contains("other.so"));
        let res = x.resources_dir().unwrap();
        assert_eq!(fs::read(res.join("table.csv")).unwrap(), b"1,2\n");
        let root = x.root().to_path_buf();
        drop(x);
        assert!(
            !root.exists(),
            "temporary directory must be removed on drop"
        );
    }

    #[test]
    fn rejects_path_traversal() {
        let tmp = tempfile::tempdir().unwrap();
        let outside = tmp.path().join("escaped.txt");
        for evil in [
            "../escaped.txt",
            "resources/../../escaped.txt",
            "/tmp/abs.txt",
        ] {
            let fmu = tmp.path().join("evil.fmu");
            write_zip(&fmu, &[("modelDescription.xml", b"<x/>"), (evil, b"pwned")]);
            let err = ExtractedFmu::extract(&fmu).unwrap_err().to_string();
            assert!(err.contains("unsafe path"), "{evil}: {err}");
            assert!(!outside.exists());
        }
    }

    #[test]
    fn rejects_symlinks() {
        let tmp = tempfile::tempdir().unwrap();
        let fmu = tmp.path().join("link.fmu");
        let mut zw = zip::ZipWriter::new(fs::File::create(&fmu).unwrap());
        zw.add_symlink(
            "resources/passwd",
            "/etc/passwd",
            SimpleFileOptions::default(),
        )
        .unwrap();
        zw.finish().unwrap();
        let err = ExtractedFmu::extract(&fmu).unwrap_err().to_string();
        assert!(err.contains("symbolic link"), "{err}");
    }

    #[test]
    fn rejects_an_archive_that_unpacks_beyond_the_budget() {
        let tmp = tempfile::tempdir().unwrap();
        let zip = tmp.path().join("bomb.ssp");
        let zeros = vec![0u8; 2 << 20];
        write_zip(&zip, &[("a.bin", &zeros[..1 << 20]), ("b.bin", &zeros)]);
        assert!(fs::metadata(&zip).unwrap().len() < 20_000);
        // 3 MiB in all: one byte less is refused, exactly that is unpacked.
        let err = unpack_within(&zip, "t", (3 << 20) - 1)
            .unwrap_err()
            .to_string();
        assert!(err.contains("unpacks to more than 3145727 bytes"), "{err}");
        let dir = unpack_within(&zip, "t", 3 << 20).unwrap();
        assert_eq!(
            fs::metadata(dir.path().join("b.bin")).unwrap().len(),
            2 << 20
        );
    }

    #[test]
    fn rejects_non_zip() {
        let tmp = tempfile::tempdir().unwrap();
        let fmu = tmp.path().join("junk.fmu");
        fs::write(&fmu, b"definitely not a zip").unwrap();
        let err = ExtractedFmu::extract(&fmu).unwrap_err().to_string();
        assert!(err.contains("not a zip archive"), "{err}");
        let missing = ExtractedFmu::extract(&tmp.path().join("missing.fmu")).unwrap_err();
        assert!(matches!(missing, MasterError::Io { .. }));
    }

    #[test]
    fn missing_model_description() {
        let tmp = tempfile::tempdir().unwrap();
        let fmu = tmp.path().join("m.fmu");
        write_zip(&fmu, &[("resources/a", b"")]);
        let x = ExtractedFmu::extract(&fmu).unwrap();
        assert!(x
            .model_description_path()
            .unwrap_err()
            .to_string()
            .contains("modelDescription.xml"));
    }

    #[test]
    fn resource_uri_is_percent_encoded() {
        assert_eq!(
            resource_uri(Path::new("/tmp/my fmu/Knie-Orthese ä%/resources")).unwrap(),
            "file:///tmp/my%20fmu/Knie-Orthese%20%C3%A4%25/resources/"
        );
        assert_eq!(resource_uri(Path::new("/a/b/")).unwrap(), "file:///a/b/");
        // Relative paths are made absolute.
        let rel = resource_uri(Path::new("rel dir")).unwrap();
        assert!(
            rel.starts_with("file:///") && rel.ends_with("/rel%20dir/"),
            "{rel}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn fmi3_resource_path_is_native_with_a_trailing_separator() {
        let p = resource_path(Path::new("/tmp/my fmu/ä/resources")).unwrap();
        assert_eq!(p.to_str().unwrap(), "/tmp/my fmu/ä/resources/");
        let p = resource_path(Path::new("/a/b/")).unwrap();
        assert_eq!(p.to_str().unwrap(), "/a/b/");
        #[cfg(all(target_arch = "x86_64", target_os = "linux"))]
        assert_eq!(fmi3_platform(), Some(("x86_64-linux", "so")));
        #[cfg(all(target_arch = "aarch64", target_os = "linux"))]
        assert_eq!(fmi3_platform(), Some(("aarch64-linux", "so")));
    }
}
