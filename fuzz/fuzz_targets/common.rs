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

/// Serializes an FMU state (when its size is below 1 MiB), corrupts one byte of the bytes
/// now and then (an odd byte `corrupt` picks which) and deserializes them again, through
/// one FMI version's `size`, `serialize` and `deserialize` calls; the worse status of the
/// last two, or the size call's when it fails. `corrupt` is asked only when the bytes are.
pub fn serialize_corrupt_deserialize<S: Ord>(
    ok: S,
    size: impl FnOnce(&mut usize) -> S,
    serialize: impl FnOnce(&mut [u8]) -> S,
    corrupt: impl FnOnce() -> Option<u8>,
    deserialize: impl FnOnce(&[u8]) -> S,
) -> S {
    let mut n = 0usize;
    let st = size(&mut n);
    if st != ok || n > 1 << 20 {
        return st;
    }
    let mut buf = vec![0u8; n];
    let st = serialize(&mut buf);
    if let Some(i) = corrupt() {
        if i & 1 == 1 && n > 0 {
            let k = usize::from(i) % n;
            buf[k] = buf[k].wrapping_add(1);
        }
    }
    st.max(deserialize(&buf))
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
    /// A step size (bounded: 0 … 25.5 ms, to keep a run short) and a clock skew, read when
    /// bit 0x40 of `op` asks for a clock that is off on purpose.
    pub fn step(&mut self, op: u8) -> (f64, f64) {
        let h = f64::from(self.u8().unwrap_or(1)) * 1e-4;
        let skew = if op & 0x40 != 0 {
            self.f64().unwrap_or(0.0)
        } else {
            0.0
        };
        (h, skew)
    }
}
