//! How the cost of KafoOrthosis grows: time of one simulated second against the
//! communication step and against the number of instances stepped in one process (one
//! thread, round robin), plus the memory per instance. Through the exported C functions,
//! full human model unless `--human-off`, default parameters (periodic start, 0.987 s cycle).
//! Run: cargo run --release --example cost_growth [-- --human-off]

#[path = "../tests/common/in_process.rs"]
mod in_process;

use std::ffi::CString;
use std::time::Instant;

use in_process::rss_kib;
use kafo_fmu::fmi2::exports::*;
use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;
use kafo_fmu::fmu::slave::FmuModel;

struct Factory {
    guid: CString,
    human: bool,
}

impl Factory {
    /// An initialized instance at t = 0.
    fn new_instance(&self) -> fmi2Component {
        in_process::initialized(c"m", &self.guid, |c| {
            if !self.human {
                let (vr, _) = KafoOrthosis::table()
                    .by_name("human.enabled")
                    .expect("human.enabled");
                assert_eq!(unsafe { fmi2SetBoolean(c, &vr, 1, &fmi2False) }, fmi2OK);
            }
        })
    }
}

/// Steps every instance from t0 over `seconds` with step h, round robin; returns the wall
/// time per instance and simulated second [s].
fn step_all(instances: &[fmi2Component], t0: f64, seconds: f64, h: f64) -> f64 {
    let n = (seconds / h).round() as u64;
    let start = Instant::now();
    for k in 0..n {
        for &c in instances {
            let s = unsafe { fmi2DoStep(c, t0 + k as f64 * h, h, fmi2True) };
            assert!(s <= fmi2Warning, "fmi2DoStep returned {s}");
        }
    }
    start.elapsed().as_secs_f64() / (instances.len() as f64 * seconds)
}

fn main() {
    let human = !std::env::args().any(|a| a == "--human-off");
    let f = Factory {
        guid: in_process::guid::<KafoOrthosis>(),
        human,
    };
    println!(
        "KafoOrthosis, human model {}; one thread",
        if human { "on" } else { "off" }
    );

    let start = Instant::now();
    let reps = 20;
    for _ in 0..reps {
        let c = f.new_instance();
        unsafe { fmi2FreeInstance(c) };
    }
    println!(
        "fmi2Instantiate + initialization + fmi2FreeInstance: {:.2} ms",
        start.elapsed().as_secs_f64() * 1e3 / reps as f64
    );

    println!("\ncommunication step h | time per simulated second | per fmi2DoStep");
    for h in [1e-4, 1e-3, 1e-2, 1e-1] {
        let c = f.new_instance();
        // Warm up over 0.1 s, then time 2 simulated seconds.
        step_all(&[c], 0.0, 0.1, h);
        let per_second = step_all(&[c], 0.1, 2.0, h);
        println!(
            "{h:>20e} | {:>22.2} ms | {:>10.2} µs",
            per_second * 1e3,
            per_second * h * 1e6
        );
        unsafe { fmi2FreeInstance(c) };
    }

    println!("\ninstances (round robin, h = 1 ms) | time per instance and simulated second");
    for n in [1usize, 2, 8, 64] {
        let cs: Vec<fmi2Component> = (0..n).map(|_| f.new_instance()).collect();
        step_all(&cs, 0.0, 0.1, 1e-3);
        let seconds = if n >= 64 { 0.5 } else { 2.0 };
        let per = step_all(&cs, 0.1, seconds, 1e-3);
        println!("{n:>33} | {:>10.2} ms", per * 1e3);
        for c in cs {
            unsafe { fmi2FreeInstance(c) };
        }
    }

    // Memory: RSS growth over 1000 initialized instances that have each taken one step
    // (so the rollback snapshot exists).
    let first = f.new_instance();
    let base = rss_kib();
    let n = 1000;
    let many: Vec<fmi2Component> = (0..n)
        .map(|_| {
            let c = f.new_instance();
            assert!(unsafe { fmi2DoStep(c, 0.0, 1e-3, fmi2True) } <= fmi2Warning);
            c
        })
        .collect();
    let per_instance = (rss_kib() - base) as f64 / n as f64;
    println!(
        "\nmemory per initialized instance after one step: {per_instance:.1} KiB (RSS growth over {n})"
    );
    for c in many {
        unsafe { fmi2FreeInstance(c) };
    }
    unsafe { fmi2FreeInstance(first) };
}
