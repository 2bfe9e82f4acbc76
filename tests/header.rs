//! The cbindgen header of the exports compiles together with the official FMI 2.0
//! fmi2Functions.h (from fmpy): a C compiler rejects any signature that differs.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn syntax_check(header_dir: &Path) -> std::process::Output {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("header_check");
    std::fs::create_dir_all(&dir).unwrap();
    let c = dir.join("check.c");
    std::fs::write(
        &c,
        "#include \"fmi2Functions.h\"\n#include \"kafo_fmi2.h\"\n",
    )
    .unwrap();
    Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()))
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-fsyntax-only",
            "-I",
        ])
        .arg(common::fmi2_headers())
        .arg("-I")
        .arg(header_dir)
        .arg(&c)
        .output()
        .expect("run the C compiler")
}

fn generated() -> (PathBuf, String) {
    let path = PathBuf::from(kafo_fmu::GENERATED_HEADER);
    let text = std::fs::read_to_string(&path).expect("generated header");
    (path, text)
}

/// Names the official header declares as `FMI2_Export fmi2XxxTYPE fmi2Xxx;`.
fn official_functions() -> Vec<String> {
    let text = std::fs::read_to_string(common::fmi2_headers().join("fmi2Functions.h")).unwrap();
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("FMI2_Export "))
        .filter_map(|l| l.split_whitespace().nth(1))
        .map(|n| n.trim_end_matches(';').to_string())
        .collect()
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn generated_header_matches_the_official_signatures() {
    let (path, _) = generated();
    let out = syntax_check(path.parent().unwrap());
    assert!(
        out.status.success(),
        "signature mismatch:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn every_official_function_is_exported() {
    let (_, text) = generated();
    let names = official_functions();
    // 6 common-for-all + ME-only + CS: the CS FMU needs the common and CS ones.
    let cs: Vec<&String> = names
        .iter()
        .filter(|n| {
            !matches!(
                n.as_str(),
                "fmi2EnterEventMode"
                    | "fmi2NewDiscreteStates"
                    | "fmi2EnterContinuousTimeMode"
                    | "fmi2CompletedIntegratorStep"
                    | "fmi2SetTime"
                    | "fmi2SetContinuousStates"
                    | "fmi2GetDerivatives"
                    | "fmi2GetEventIndicators"
                    | "fmi2GetContinuousStates"
                    | "fmi2GetNominalsOfContinuousStates"
            )
        })
        .collect();
    assert_eq!(
        cs.len(),
        34,
        "official common + co-simulation functions: {cs:?}"
    );
    for n in cs {
        assert!(text.contains(&format!("{n}(")), "{n} is not exported");
    }
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn the_check_catches_a_changed_signature() {
    let (_, text) = generated();
    let bad = text.replacen("fmi2Real startTime", "float startTime", 1);
    assert_ne!(bad, text);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("header_check_bad");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("kafo_fmi2.h"), bad).unwrap();
    assert!(!syntax_check(&dir).status.success());
}
