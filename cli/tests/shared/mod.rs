//! Tunings of the three presets shared by cli/tests/studies.rs and cli/tests/report.rs.
//!
//! Tuning the three presets is the slowest part of both test binaries; it is done once with
//! [`options`] and cached as JSON in `$CARGO_TARGET_TMPDIR/preset-tunings-<key>.json`, the key
//! a hash of everything that determines the result: the FMU binary (libkafo_fmu.so), the
//! sources of the tuning (cli/src/study/**) and of the master that runs it (master/src/**),
//! and the options and presets; a change to any makes a new entry. The file is written to a temporary name and
//! renamed into place, so a concurrent reader sees either no file or a whole one. Reals are
//! stored as their bit patterns (exact, and J = +∞ / MISE = NaN of infeasible grid points
//! survive, which JSON numbers cannot hold).
#![allow(dead_code)]

use std::hash::Hasher;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use kafo::study::report::ReportOptions;
use kafo::study::{CycleMetrics, FinalTimeOptions, StudyPatient, TuneOptions, TuneResult};
use kafo_fmu::model::patient::PRESETS;
use kafo_master::Fmu;
use serde_json::{json, Value};

use super::common;

/// Smaller searches than the main job's (7×7 grid, one local start, final time to 1 ms);
/// the ordering in report.rs also holds with the main job's defaults (docs/reproduction.md).
pub fn options() -> ReportOptions {
    ReportOptions {
        tune: TuneOptions {
            grid: (7, 7),
            starts: 1,
            max_local_simulations: 60,
            x_tolerance: 1e-3,
            ..TuneOptions::default()
        },
        final_time: FinalTimeOptions {
            grid_points: 40,
            tolerance: 1e-3,
            ..FinalTimeOptions::default()
        },
        // The β sweep and the sensitivity study have tests of their own (landscape.rs).
        sweep_betas: Vec::new(),
        sensitivity: Vec::new(),
    }
}

/// FNV-1a, 64 bit: a hash that is the same in every build (unlike `DefaultHasher`'s).
struct Fnv(u64);

impl Hasher for Fnv {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = (self.0 ^ u64::from(*b)).wrapping_mul(0x100_0000_01b3);
        }
    }
}

/// Every file under `dir`, sorted by path.
fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for e in entries {
        let path = e.expect("directory entry").path();
        if path.is_dir() {
            files_under(&path, out);
        } else {
            out.push(path);
        }
    }
    out.sort();
}

fn cache_file() -> PathBuf {
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    h.write(&std::fs::read(common::host_library()).expect("read the FMU binary"));
    let root = common::workspace_root();
    for dir in ["cli/src/study", "master/src"] {
        let mut files = Vec::new();
        files_under(&root.join(dir), &mut files);
        assert!(!files.is_empty(), "no sources under {dir}");
        for f in files {
            h.write(
                f.strip_prefix(&root)
                    .expect("under the root")
                    .to_string_lossy()
                    .as_bytes(),
            );
            h.write(&std::fs::read(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display())));
        }
    }
    h.write(format!("{:?}{:?}", options().tune, PRESETS).as_bytes());
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("preset-tunings-{:016x}.json", h.finish()))
}

fn metrics_to_json(m: &CycleMetrics) -> Value {
    let r = [
        m.kp,
        m.ki,
        m.duration,
        m.cost,
        m.cost_muscle,
        m.cost_tracking,
        m.mise,
    ];
    json!(r.map(f64::to_bits))
}

fn metrics_from_json(v: &Value) -> Option<CycleMetrics> {
    let r: Vec<f64> = v
        .as_array()?
        .iter()
        .map(|x| x.as_u64().map(f64::from_bits))
        .collect::<Option<_>>()?;
    let [kp, ki, duration, cost, cost_muscle, cost_tracking, mise] = r[..] else {
        return None;
    };
    Some(CycleMetrics {
        kp,
        ki,
        duration,
        cost,
        cost_muscle,
        cost_tracking,
        mise,
    })
}

fn to_json(t: &TuneResult) -> Value {
    let m = CycleMetrics {
        kp: t.kp,
        ki: t.ki,
        duration: f64::NAN,
        cost: t.cost,
        cost_muscle: t.cost_muscle,
        cost_tracking: t.cost_tracking,
        mise: t.mise,
    };
    json!({
        "tuned": metrics_to_json(&m),
        "counts": [t.simulations, t.grid_simulations, t.infeasible, t.evaluations],
        "grid": t.grid.iter().map(metrics_to_json).collect::<Vec<_>>(),
        "paths": t
            .paths
            .iter()
            .map(|p| p.iter().map(|&(a, b)| [a.to_bits(), b.to_bits()]).collect::<Vec<_>>())
            .collect::<Vec<_>>(),
    })
}

fn from_json(v: &Value) -> Option<TuneResult> {
    let m = metrics_from_json(&v["tuned"])?;
    let counts: Vec<usize> = v["counts"]
        .as_array()?
        .iter()
        .map(|c| c.as_u64().map(|c| c as usize))
        .collect::<Option<_>>()?;
    let [simulations, grid_simulations, infeasible, evaluations] = counts[..] else {
        return None;
    };
    Some(TuneResult {
        kp: m.kp,
        ki: m.ki,
        cost: m.cost,
        cost_muscle: m.cost_muscle,
        cost_tracking: m.cost_tracking,
        mise: m.mise,
        simulations,
        grid_simulations,
        evaluations,
        infeasible,
        grid: v["grid"]
            .as_array()?
            .iter()
            .map(metrics_from_json)
            .collect::<Option<_>>()?,
        paths: v["paths"]
            .as_array()?
            .iter()
            .map(|p| {
                p.as_array()?
                    .iter()
                    .map(|x| {
                        let a = x.get(0)?.as_u64()?;
                        let b = x.get(1)?.as_u64()?;
                        Some((f64::from_bits(a), f64::from_bits(b)))
                    })
                    .collect::<Option<Vec<_>>>()
            })
            .collect::<Option<_>>()?,
    })
}

/// `tune(fmu, preset, &options().tune)` for every preset of [`PRESETS`], in order: from the
/// cache when there, else computed and cached.
pub fn preset_tunings(fmu: &Fmu) -> &'static [TuneResult] {
    static T: OnceLock<Vec<TuneResult>> = OnceLock::new();
    T.get_or_init(|| {
        let file = cache_file();
        if let Some(t) = std::fs::read(&file)
            .ok()
            .and_then(|b| serde_json::from_slice::<Vec<Value>>(&b).ok())
            .and_then(|v| v.iter().map(from_json).collect::<Option<Vec<_>>>())
            .filter(|t| t.len() == PRESETS.len())
        {
            eprintln!("preset tunings from {}", file.display());
            return t;
        }
        let opts = options();
        let started = std::time::Instant::now();
        let t: Vec<TuneResult> = PRESETS
            .iter()
            .map(|p| kafo::study::tune(fmu, &StudyPatient::from_preset(p), &opts.tune).unwrap())
            .collect();
        let tmp = file.with_extension(format!("{}.tmp", std::process::id()));
        std::fs::write(
            &tmp,
            serde_json::to_vec(&t.iter().map(to_json).collect::<Vec<_>>()).unwrap(),
        )
        .expect("write the tuning cache");
        std::fs::rename(&tmp, &file).expect("rename the tuning cache");
        eprintln!(
            "preset tunings computed in {:.1} s, cached in {}",
            started.elapsed().as_secs_f64(),
            file.display()
        );
        t
    })
}

/// The cached tuning of `patient` (one of [`PRESETS`]).
pub fn preset_tuning(fmu: &Fmu, patient: &StudyPatient) -> TuneResult {
    let k = PRESETS
        .iter()
        .position(|p| StudyPatient::from_preset(p) == *patient)
        .expect("a preset");
    preset_tunings(fmu)[k].clone()
}
