//! Memory per KafoOrthosis instance and over 10⁶ steps, through the exported C functions.
//! Run: cargo run --release --example memory

use std::ffi::CString;
use std::ptr;

use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;
use kafo_fmu::fmu::slave::FmuModel;

/// Resident set size in KiB (Linux /proc/self/statm).
fn rss_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|p| p.parse().ok())
        .unwrap_or(0);
    pages * 4
}

fn main() {
    let guid = CString::new(KafoOrthosis::model_description().1.as_str()).unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    let new = || unsafe {
        let c = fmi2Instantiate(
            c"m".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &callbacks,
            fmi2False,
            fmi2False,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert!(fmi2ExitInitializationMode(c) <= fmi2Warning);
        c
    };
    let first = new();
    let base = rss_kib();
    let n = 1000;
    let many: Vec<fmi2Component> = (0..n).map(|_| new()).collect();
    let per_instance = (rss_kib() - base) as f64 / n as f64;
    for c in many {
        unsafe { fmi2FreeInstance(c) };
    }
    println!(
        "memory per initialized instance: {per_instance:.1} KiB (RSS growth over {n} instances)"
    );
    let h = 1e-3;
    let mut samples = Vec::new();
    for k in 0..1_000_000u64 {
        let status = unsafe { fmi2DoStep(first, k as f64 * h, h, fmi2True) };
        assert!(status <= fmi2Warning, "step {k}");
        if k % 200_000 == 0 || k == 999_999 {
            samples.push((k + 1, rss_kib()));
        }
    }
    for (k, rss) in samples {
        println!("after {k:>7} steps: RSS {rss} KiB");
    }
    unsafe { fmi2FreeInstance(first) };
}
