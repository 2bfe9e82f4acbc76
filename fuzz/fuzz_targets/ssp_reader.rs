//! Bytes → the Rust master's SSP reader. A zip archive (bytes starting with `PK`) is
//! written to a file and opened as an .ssp (`SspPackage::variants`, then `open`: unzip
//! into a temporary folder, read every root .ssd and the .ssv files it binds); any other
//! bytes are read as the text of a system description (`read_ssd`) and of a parameter set
//! (`read_ssv`). Anything must give a value or an error, never a panic, a hang or a huge
//! allocation.
#![no_main]

use std::io::Write;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

use kafo_master::ssp::{read_ssd, read_ssv};
use kafo_master::system::SspPackage;

fuzz_target!(|data: &[u8]| {
    if data.starts_with(b"PK") {
        static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
        let dir = DIR.get_or_init(|| tempfile::tempdir().expect("temp dir"));
        let path = dir.path().join("fuzz.ssp");
        let mut f = std::fs::File::create(&path).expect("create the archive");
        f.write_all(data).expect("write the archive");
        drop(f);
        if let Ok(variants) = SspPackage::variants(&path) {
            assert!(!variants.is_empty());
            if let Ok(package) = SspPackage::open(&path) {
                let _ = package.bound_parameters();
            }
        }
        return;
    }
    let text = String::from_utf8_lossy(data);
    let _ = read_ssd(&text);
    let _ = read_ssv(&text);
});
