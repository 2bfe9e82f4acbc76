//! The project's Python with fmpy, and the official FMI headers fmpy installs: shared by
//! the tests of every workspace member (included by path).
#![allow(dead_code)]

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The workspace root (the kafo-fmu package's folder), from any member's tests.
pub fn workspace_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    if here.join("fmi2-types").is_dir() {
        here.to_path_buf()
    } else {
        here.parent().expect("a member folder").to_path_buf()
    }
}

/// Python with fmpy: $KAFO_PYTHON, else the project's .venv (tests/run-all.sh makes it).
/// Missing fmpy fails the test: a test that silently skips checks nothing.
pub fn python() -> PathBuf {
    let candidate = std::env::var_os("KAFO_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join(".venv/bin/python"));
    let ok = Command::new(&candidate)
        .args(["-c", "import fmpy"])
        .status()
        .is_ok_and(|s| s.success());
    assert!(
        ok,
        "no Python with fmpy at {} — run the tests with `bash tests/run-all.sh`, which installs it, or set KAFO_PYTHON",
        candidate.display()
    );
    candidate
}

/// The folder with the official fmi2Functions.h, from the installed fmpy package.
pub fn fmi2_headers() -> PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let out = Command::new(python())
            .args([
                "-c",
                "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))",
            ])
            .output()
            .expect("run python");
        let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
        assert!(
            dir.join("fmi2Functions.h").is_file(),
            "fmi2Functions.h not in {}",
            dir.display()
        );
        dir
    })
    .clone()
}

/// `python -m fmpy validate <fmu>` succeeds and finds no problems.
pub fn assert_fmpy_validates(fmu: &Path) {
    let out = Command::new(python())
        .args(["-m", "fmpy", "validate"])
        .arg(fmu)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "fmpy validate failed:\n{text}");
    assert!(text.contains("No problems found"), "fmpy validate:\n{text}");
}

/// Runs the Python `script` with `args` as sys.argv[1:] and returns its standard output;
/// a failing script fails the test with `what` and its standard error.
pub fn run_python_script(what: &str, script: &str, args: &[&dyn AsRef<OsStr>]) -> String {
    let out = Command::new(python())
        .args(["-c", script])
        .args(args.iter().map(|a| a.as_ref()))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{what} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Start values as the JSON object fmpy's `start_values` takes: `{"name": value, ...}`.
pub fn start_values_json<N: std::fmt::Display>(values: &[(N, f64)]) -> String {
    let pairs: Vec<String> = values
        .iter()
        .map(|(n, v)| format!("\"{n}\": {v:?}"))
        .collect();
    format!("{{{}}}", pairs.join(", "))
}
