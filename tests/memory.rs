//! Memory of a KafoOrthosis instance stays flat over 10⁶ communication steps (no growth
//! per step: nothing is allocated on the step path that is not freed again).

mod common;

use common::in_process::{self, rss_kib};
use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;

#[test]
fn memory_is_flat_over_a_million_steps() {
    let guid = in_process::guid::<KafoOrthosis>();
    let c = in_process::initialized(c"m", &guid, |_| {});
    unsafe {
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
