//! Memory of a KafoOrthosis instance stays flat over 10⁶ communication steps (no growth
//! per step: nothing is allocated on the step path that is not freed again).

use std::ffi::CString;
use std::ptr;

use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;
use kafo_fmu::fmu::slave::FmuModel;

/// Resident set size in KiB (Linux /proc/self/statm).
fn rss_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("Linux /proc");
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|p| p.parse().ok())
        .expect("statm");
    pages * 4
}

#[test]
fn memory_is_flat_over_a_million_steps() {
    let guid = CString::new(KafoOrthosis::model_description().1.as_str()).unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    unsafe {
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
        let h = 1e-3;
        let run = |from: u64, to: u64| {
            for k in from..to {
                assert!(
                    fmi2DoStep(c, k as f64 * h, h, fmi2True) <= fmi2Warning,
                    "step {k}"
                );
            }
        };
        run(0, 100_000);
        let before = rss_kib();
        run(100_000, 1_000_000);
        let after = rss_kib();
        fmi2FreeInstance(c);
        assert!(
            after <= before + 64,
            "RSS grew from {before} KiB to {after} KiB over 900 000 steps"
        );
    }
}
