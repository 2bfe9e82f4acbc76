//! Memory per KafoOrthosis instance and over 10⁶ steps, through the exported C functions.
//! Run: cargo run --release --example memory

#[path = "../tests/common/in_process.rs"]
mod in_process;

use in_process::rss_kib;
use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;

fn main() {
    let guid = in_process::guid::<KafoOrthosis>();
    let new = || in_process::initialized(c"m", &guid, |_| {});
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
