//! `kafo cross-check`: writes the FMI cross-check tree for the FMUs of this build and
//! validates it with fmpy's checker of vendor repositories
//! (`python -m fmpy.cross_check.validate_vendor_repo DIR`: FMU, modelDescription, _ref.opt,
//! _in.csv / _ref.csv against the model's variables, and the results' _out.csv against
//! the reference inside fmpy's epsilon band).

#[path = "../../tests/common/mod.rs"]
mod common;
mod shared;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use kafo::cross_check::{fmu_dir, result_dir, MODELS};

/// `kafo cross-check` into a fresh `<target tmp>/<name>-<pid>` with this build's FMI 2.0
/// FMUs, and its FMI 3.0 ones too with `fmi3`; returns the tree's root.
fn write_tree(name: &str, fmi3: bool) -> PathBuf {
    let root =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_kafo"));
    cmd.args(["cross-check", "--out"])
        .arg(&root)
        .arg("--fmu-dir")
        .arg(common::fmu_dir());
    if fmi3 {
        cmd.arg("--fmi3-fmu-dir").arg(common::fmi3_fmu_dir());
    }
    shared::run_ok("kafo cross-check", &mut cmd);
    root
}

/// `python -W ignore <args> <root>`: one of fmpy's checkers on the tree.
fn validate(args: &[&str], root: &Path) -> Output {
    Command::new(common::python())
        .args(["-W", "ignore"])
        .args(args)
        .arg(root)
        .output()
        .expect("python runs")
}

/// Moves the first output column of a result's _out.csv off the reference (1.5 x + 1).
fn tamper(out_csv: &Path) {
    let text = std::fs::read_to_string(out_csv).unwrap();
    let mut lines = text.lines();
    let mut tampered = format!("{}\n", lines.next().unwrap());
    for l in lines {
        let mut v: Vec<String> = l.split(',').map(str::to_string).collect();
        let x: f64 = v[1].parse().unwrap();
        v[1] = format!("{:?}", 1.5 * x + 1.0);
        tampered.push_str(&v.join(","));
        tampered.push('\n');
    }
    std::fs::write(out_csv, tampered).unwrap();
}

const VALIDATE_VENDOR_REPO: [&str; 2] = ["-m", "fmpy.cross_check.validate_vendor_repo"];

#[test]
#[ignore = "needs fmpy in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn cross_check_tree_passes_fmpy_validation() {
    let root = write_tree("cross-check", false);

    for model in MODELS {
        let d = fmu_dir(&root, model);
        assert!(
            d.ends_with(format!(
                "fmus/2.0/cs/linux64/kafo/{}/{model}",
                env!("CARGO_PKG_VERSION")
            )),
            "{}",
            d.display()
        );
        for f in [
            format!("{model}.fmu"),
            format!("{model}_ref.csv"),
            format!("{model}_ref.opt"),
            format!("{model}_in.csv"),
            "ReadMe.txt".to_string(),
        ] {
            assert!(d.join(&f).is_file(), "missing {}", d.join(f).display());
        }
        let csv = std::fs::read_to_string(d.join(format!("{model}_ref.csv"))).unwrap();
        let header = csv.lines().next().unwrap();
        assert!(header.starts_with("\"time\",\""), "{header}");
        assert!(csv.len() < 1_000_000);
        let opt = std::fs::read_to_string(d.join(format!("{model}_ref.opt"))).unwrap();
        for key in ["StartTime", "StopTime", "StepSize", "RelTol"] {
            assert!(opt.contains(&format!("{key}, ")), "{opt}");
        }

        let r = result_dir(&root, model);
        assert!(r.ends_with(format!(
            "results/2.0/cs/linux64/kafo/{v}/kafo/{v}/{model}",
            v = env!("CARGO_PKG_VERSION")
        )));
        for f in [
            format!("{model}_out.csv"),
            "passed".to_string(),
            "ReadMe.txt".to_string(),
        ] {
            assert!(r.join(&f).is_file(), "missing {}", r.join(f).display());
        }
        assert!(!r.join("failed").exists());
    }

    // LoadSharing's inputs: Winter's posture and inverse-dynamics torques, not zeros.
    let input =
        std::fs::read_to_string(fmu_dir(&root, "LoadSharing").join("LoadSharing_in.csv")).unwrap();
    let row: Vec<f64> = input
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(row.len(), 10, "{input}");
    assert!(row[1..].iter().all(|x| *x != 0.0), "{input}");

    let o = validate(&VALIDATE_VENDOR_REPO, &root);
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "fmpy validation failed:\n{out}\n{err}");
    assert!(out.contains("0 problems found"), "{out}\n{err}");
    // fmu_dir() holds fmi3/ too, so the 3.0 tree is written beside the 2.0 one: fmpy's walk
    // counts both trees' directories but checks the 2.0 ones only (the 3.0 ones: below).
    assert!(
        out.contains(&format!(
            "Validated {} FMUs and {} results",
            2 * MODELS.len(),
            2 * MODELS.len()
        )),
        "{out}"
    );

    // The check has teeth: a result off the reference fails it.
    let out_csv = result_dir(&root, "LoadSharing").join("LoadSharing_out.csv");
    tamper(&out_csv);
    let o = validate(&VALIDATE_VENDOR_REPO, &root);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(!o.status.success(), "{out}");
    assert!(out.contains("1 problems found"), "{out}");
}

#[test]
fn cross_check_reports_a_missing_fmu_dir() {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("cross-check-missing-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_kafo"))
        .args(["cross-check", "--out"])
        .arg(&root)
        .args(["--fmu-dir", "/no/such/dir"])
        .output()
        .expect("kafo runs");
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("/no/such/dir"));

    let o = Command::new(env!("CARGO_BIN_EXE_kafo"))
        .arg("cross-check")
        .output()
        .expect("kafo runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--out"));
}

/// fmpy's checker of vendor repositories validates FMI 1.0/2.0 directories only, so its
/// two per-directory checks run here on the 3.0 tree: `validate_test_fmu` (the archive
/// against fmpy's FMI 3.0 schema, its fmiVersion against the directory, _ref.opt, the CSVs'
/// variables) and `validate_cross_check_result` (the _out.csv against _ref.csv).
const VALIDATE_FMI3: &str = r#"
import glob, sys
from fmpy.cross_check.validate_vendor_repo import validate_test_fmu, validate_cross_check_result
root = sys.argv[1]
fmus = sorted(glob.glob(root + '/fmus/3.0/cs/linux64/kafo/*/*'))
results = sorted(glob.glob(root + '/results/3.0/cs/linux64/kafo/*/kafo/*/*'))
problems = [p for d in fmus for p in validate_test_fmu(d)]
problems += [p for d in results for p in validate_cross_check_result(d)]
print('\n'.join(problems))
print('%d problems in %d FMUs and %d results' % (len(problems), len(fmus), len(results)))
"#;

#[test]
#[ignore = "needs fmpy in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmi3_cross_check_tree_passes_fmpy_validation() {
    use kafo::cross_check::{tree_fmu_dir, tree_result_dir, Tree};
    let root = write_tree("cross-check-fmi3", true);
    for model in MODELS {
        let d = tree_fmu_dir(&root, Tree::Fmi3, model);
        assert!(
            d.ends_with(format!(
                "fmus/3.0/cs/linux64/kafo/{}/{model}",
                env!("CARGO_PKG_VERSION")
            )),
            "{}",
            d.display()
        );
        let r = tree_result_dir(&root, Tree::Fmi3, model);
        assert!(r.join("passed").is_file() && !r.join("failed").exists());
        // FMI 3.0 computes the FMI 2.0 reference to the last bit.
        let reference = format!("{model}_ref.csv");
        let ref3 = std::fs::read(d.join(&reference)).unwrap();
        let ref2 = std::fs::read(tree_fmu_dir(&root, Tree::Fmi2, model).join(&reference)).unwrap();
        assert!(ref3 == ref2, "{model}: the 3.0 and 2.0 references differ");
        let readme = std::fs::read_to_string(d.join("ReadMe.txt")).unwrap();
        assert!(readme.contains("FMI 3.0 co-simulation FMU"), "{readme}");
    }
    let o = validate(&["-c", VALIDATE_FMI3], &root);
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "fmpy validation failed:\n{out}\n{err}");
    let summary = format!("0 problems in {n} FMUs and {n} results", n = MODELS.len());
    assert!(out.contains(&summary), "{out}\n{err}");

    // The check has teeth: a 3.0 result off the reference fails it.
    let out_csv = tree_result_dir(&root, Tree::Fmi3, "LoadSharing").join("LoadSharing_out.csv");
    tamper(&out_csv);
    let o = validate(&["-c", VALIDATE_FMI3], &root);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("1 problems in"), "{out}");
}
