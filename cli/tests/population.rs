//! Population studies (python/kafo_population, docs/population.md): runs the package's
//! pytest suite against this build's `kafo` binary and a KafoOrthosis.fmu packaged from this
//! build's FMU library. The suite runs small cohorts serially, on a LocalCluster and on a
//! scheduler with two worker processes it starts on 127.0.0.1; it checks determinism,
//! resumption, a killed worker, error rows (crash, hang, bad output, a task that kills its
//! worker) and `--retry-errors`, bad arguments and the Parquet schema (≈ 4 min on a loaded
//! 2-core machine). `cohort_across_network_namespaces` runs python/tests/netns: scheduler,
//! two workers and client in network namespaces of their own, one worker's namespace killed
//! mid-run (≈ 1 min; needs root and iproute2).
//!
//! Needs the project's Python ($KAFO_PYTHON, else .venv) with dask[distributed], pyarrow,
//! tqdm, matplotlib and pytest (tests/run-all.sh installs them), hence ignored by default;
//! run (the test command runs it with `--include-ignored`) without them it fails.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::path::PathBuf;
use std::process::Command;

fn python() -> PathBuf {
    std::env::var_os("KAFO_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| common::workspace_root().join(".venv/bin/python"))
}

#[test]
#[ignore = "needs dask[distributed], pyarrow, tqdm, matplotlib, pytest in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn population_suite() {
    pytest(&["python/tests", "--ignore=python/tests/netns"]);
}

#[test]
#[ignore = "needs root and ip netns, and the Python of population_suite"]
fn cohort_across_network_namespaces() {
    pytest(&["python/tests/netns"]);
}

/// Runs pytest on `args` with the project's Python, this build's kafo and FMU.
fn pytest(args: &[&str]) {
    let root = common::workspace_root();
    let python = python();
    // The package from this checkout even where `pip install -e python/` was not run.
    let pythonpath = match std::env::var_os("PYTHONPATH") {
        Some(p) => {
            let mut paths = vec![root.join("python")];
            paths.extend(std::env::split_paths(&p));
            std::env::join_paths(paths).expect("PYTHONPATH entries")
        }
        None => root.join("python").into_os_string(),
    };
    let deps = Command::new(&python)
        .args([
            "-c",
            "import dask, distributed, pyarrow, tqdm, matplotlib, pytest, kafo_population",
        ])
        .env("PYTHONPATH", &pythonpath)
        .output();
    let missing = match &deps {
        Ok(o) if o.status.success() => None,
        Ok(o) => Some(String::from_utf8_lossy(&o.stderr).trim().to_string()),
        Err(e) => Some(format!("cannot run {}: {e}", python.display())),
    };
    if let Some(why) = missing {
        let msg = format!(
            "population tests need dask[distributed], pyarrow, tqdm, matplotlib and pytest in {} \
             (tests/run-all.sh installs them): {why}",
            python.display()
        );
        panic!("{msg}");
    }
    let out = Command::new(&python)
        .args([
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "--durations=5",
        ])
        .args(args)
        .current_dir(&root)
        .env("PYTHONPATH", &pythonpath)
        .env("KAFO_BIN", env!("CARGO_BIN_EXE_kafo"))
        .env("KAFO_FMU", common::kafo_fmu())
        .output()
        .expect("run pytest");
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}");
    assert!(
        out.status.success(),
        "pytest {args:?} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
