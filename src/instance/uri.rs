//! `fmuResourceLocation` decoding: `file:///abs/path`, `file:/abs/path`,
//! `file://localhost/abs/path`, with percent-encoding (RFC 3986).

use std::path::PathBuf;

pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| format!("resource location '{uri}' is not a file: URI"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // Authority: empty or localhost.
        let slash = after
            .find('/')
            .ok_or_else(|| format!("resource location '{uri}' has no path"))?;
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "resource location '{uri}' names a remote host '{host}'"
            ));
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("resource location '{uri}' is not an absolute path"));
    }
    Ok(PathBuf::from(percent_decode(path)?))
}

fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent-encoding in '{s}'"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    if out.contains(&0) {
        return Err(format!(
            "resource location '{s}' decodes to a path with a NUL byte"
        ));
    }
    String::from_utf8(out).map_err(|_| format!("resource location '{s}' does not decode to UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_the_forms_masters_send() {
        let want = PathBuf::from("/tmp/my fmu/resources/");
        for uri in [
            "file:///tmp/my%20fmu/resources/",
            "file:/tmp/my%20fmu/resources/",
            "file://localhost/tmp/my%20fmu/resources/",
        ] {
            assert_eq!(file_uri_to_path(uri).unwrap(), want, "{uri}");
        }
        assert_eq!(
            file_uri_to_path("file:///d/%C3%A9").unwrap(),
            PathBuf::from("/d/é")
        );
    }

    #[test]
    fn rejects_malformed() {
        for uri in [
            "",
            "http://x/y",
            "file://server/share",
            "file:relative",
            "file:///a%2",
            "file:///a%zz",
            "file:///%ff",
        ] {
            assert!(file_uri_to_path(uri).is_err(), "{uri}");
        }
    }
}
