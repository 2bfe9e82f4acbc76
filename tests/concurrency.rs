//! No global state: 8 threads, each driving 2 KafoOrthosis instances (different gains per
//! instance) through a full gait cycle with the human model on, interleaved step by step,
//! give bit-identical results to the same 16 runs one after another. One loaded library
//! is shared by all threads; FMU state get/set runs concurrently too.

mod common;

use std::sync::Barrier;
use std::thread;

use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;
use kafo_master::{Fmu, Instance};

const H: f64 = 1e-3;
const CYCLE: f64 = 0.987;
const STEPS: usize = 987;
const THREADS: usize = 8;

/// Gains of run n (16 distinct pairs).
fn gains(n: usize) -> (f64, f64) {
    (8.0 + 3.0 * n as f64, 12.0 + 4.5 * n as f64)
}

struct Run {
    inst: Instance,
    vrs: Vec<u32>,
    rows: Vec<u64>,
}

impl Run {
    fn start(fmu: &Fmu, n: usize) -> Run {
        let mut inst = fmu.instantiate(&format!("run{n}"), false, false).unwrap();
        let vrs = common::real_output_names::<KafoOrthosis>()
            .iter()
            .map(|name| inst.value_reference(name).unwrap())
            .collect();
        let (kp, ki) = gains(n);
        inst.setup_experiment(None, 0.0, Some(CYCLE)).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.set_real_by_name("controller.kp", kp).unwrap();
        inst.set_real_by_name("controller.ki", ki).unwrap();
        inst.exit_initialization_mode().unwrap();
        let mut r = Run {
            inst,
            vrs,
            rows: Vec::new(),
        };
        r.read();
        r
    }

    fn read(&mut self) {
        let mut v = vec![0.0; self.vrs.len()];
        self.inst.get_real(&self.vrs, &mut v).unwrap();
        self.rows.extend(v.iter().map(|x| x.to_bits()));
    }

    fn step(&mut self, k: usize) {
        self.inst.do_step(k as f64 * H, H, false).unwrap();
        self.read();
        if k % 100 == 50 {
            // A state round trip in the middle of the run must not change it.
            let s = self.inst.get_fmu_state().unwrap();
            let bytes = self.inst.serialize_fmu_state(&s).unwrap();
            self.inst.free_fmu_state(s).unwrap();
            let s = self.inst.deserialize_fmu_state(&bytes).unwrap();
            self.inst.set_fmu_state(&s).unwrap();
            self.inst.free_fmu_state(s).unwrap();
        }
    }

    fn finish(mut self) -> Vec<u64> {
        self.inst.terminate().unwrap();
        self.inst.free();
        self.rows
    }
}

#[test]
fn eight_threads_with_two_instances_each_equal_the_sequential_runs() {
    let fmu = Fmu::open(common::kafo_fmu()).unwrap();
    let sequential: Vec<Vec<u64>> = (0..2 * THREADS)
        .map(|n| {
            let mut r = Run::start(&fmu, n);
            for k in 0..STEPS {
                r.step(k);
            }
            r.finish()
        })
        .collect();
    // Different gains really give different runs.
    assert_ne!(sequential[0], sequential[1]);

    let barrier = Barrier::new(THREADS);
    let parallel: Vec<(usize, Vec<u64>)> = thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|t| {
                let fmu = fmu.clone();
                let barrier = &barrier;
                scope.spawn(move || {
                    let mut a = Run::start(&fmu, 2 * t);
                    let mut b = Run::start(&fmu, 2 * t + 1);
                    barrier.wait();
                    for k in 0..STEPS {
                        a.step(k);
                        b.step(k);
                    }
                    vec![(2 * t, a.finish()), (2 * t + 1, b.finish())]
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert_eq!(parallel.len(), 2 * THREADS);
    for (n, rows) in parallel {
        assert!(
            rows == sequential[n],
            "run {n} (gains {:?}) differs between threads and sequential",
            gains(n)
        );
    }
}
