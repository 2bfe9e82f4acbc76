//! Shared by the fuzz targets: instantiate an FMU of this binary through the C ABI, and
//! read arguments from the fuzzer's bytes.

use std::ffi::CString;
use std::ptr;

use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::registry;

pub fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    }
}

/// A fresh instance of model `which` (modulo the number of models).
pub fn instantiate(which: u8, cb: &fmi2CallbackFunctions) -> fmi2Component {
    let models = registry();
    let entry = &models[usize::from(which) % models.len()];
    let guid = CString::new((entry.guid)()).expect("GUIDs have no NUL");
    unsafe {
        fmi2Instantiate(
            c"fuzz".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            cb,
            fmi2False,
            fmi2False,
        )
    }
}

pub fn valid(status: fmi2Status) -> bool {
    (fmi2OK..=fmi2Pending).contains(&status)
}

/// The fuzzer's bytes, read as call arguments.
#[allow(dead_code)]
pub struct Bytes<'a>(pub &'a [u8]);

#[allow(dead_code)]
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
