//! Shared by the fuzz targets: the model a fuzz input picks, and reading arguments from the
//! fuzzer's bytes. (Instantiating it is tests/common/in_process.rs, which the targets
//! include.)

#![allow(dead_code)]

use std::ffi::CString;

use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::{registry, Entry};

/// Model `which` of the registry (modulo the number of models).
fn entry(which: u8) -> Entry {
    let models = registry();
    let n = models.len();
    models.into_iter().nth(usize::from(which) % n).unwrap()
}

/// The FMI 2.0 GUID of model `which`.
pub fn guid(which: u8) -> CString {
    CString::new((entry(which).guid)()).expect("GUIDs have no NUL")
}

/// The FMI 3.0 instantiation token of model `which`.
pub fn token(which: u8) -> CString {
    CString::new((entry(which).token)()).expect("tokens have no NUL")
}

pub fn valid(status: fmi2Status) -> bool {
    (fmi2OK..=fmi2Pending).contains(&status)
}

/// The fuzzer's bytes, read as call arguments.
pub struct Bytes<'a>(pub &'a [u8]);

impl Bytes<'_> {
    pub fn u8(&mut self) -> Option<u8> {
        let (&b, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(b)
    }
    pub fn f64(&mut self) -> Option<f64> {
        if self.0.len() < 8 {
            return None;
        }
        let (head, rest) = self.0.split_at(8);
        self.0 = rest;
        Some(f64::from_le_bytes(head.try_into().ok()?))
    }
}
