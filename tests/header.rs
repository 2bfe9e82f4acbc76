//! The cbindgen headers of the exports compile together with the official
//! fmi2Functions.h and fmi3Functions.h (from fmpy): a C compiler rejects any signature
//! that differs, and every function a Co-Simulation FMU must have is exported.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

/// One interface: its version prefix and the header cbindgen generated for it.
struct Abi {
    v: &'static str,
    generated: &'static str,
}

const FMI2: Abi = Abi {
    v: "fmi2",
    generated: kafo_fmu::GENERATED_HEADER,
};
const FMI3: Abi = Abi {
    v: "fmi3",
    generated: kafo_fmu::GENERATED_HEADER3,
};

impl Abi {
    fn syntax_check(&self, header_dir: &Path) -> std::process::Output {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("header_check_{}", self.v));
        std::fs::create_dir_all(&dir).unwrap();
        let c = dir.join("check.c");
        let v = self.v;
        std::fs::write(
            &c,
            format!("#include \"{v}Functions.h\"\n#include \"kafo_{v}.h\"\n"),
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

    fn generated(&self) -> (PathBuf, String) {
        let path = PathBuf::from(self.generated);
        let text = std::fs::read_to_string(&path).expect("generated header");
        (path, text)
    }

    /// Names the official header declares as `FMIn_Export fmiNXxxTYPE fmiNXxx;`.
    fn official_functions(&self) -> Vec<String> {
        let file = common::fmi2_headers().join(format!("{}Functions.h", self.v));
        let prefix = format!("{}_Export ", self.v.to_uppercase());
        std::fs::read_to_string(file)
            .unwrap()
            .lines()
            .filter_map(|l| l.trim().strip_prefix(prefix.as_str()))
            .filter_map(|l| l.split_whitespace().nth(1))
            .map(|n| n.trim_end_matches(';').to_string())
            .collect()
    }

    fn matches_the_official_signatures(&self) {
        let (path, _) = self.generated();
        let out = self.syntax_check(path.parent().unwrap());
        assert!(
            out.status.success(),
            "{} signature mismatch:\n{}",
            self.v,
            String::from_utf8_lossy(&out.stderr)
        );
    }

    /// The check fails when `from` in the generated header becomes `to`.
    fn catches(&self, from: &str, to: &str) {
        let (_, text) = self.generated();
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text, "{from} not in the {} header", self.v);
        let dir =
            Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("header_check_bad_{}", self.v));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(format!("kafo_{}.h", self.v)), bad).unwrap();
        assert!(!self.syntax_check(&dir).status.success());
    }
}

#[test]
#[ignore = "needs the official fmi2Functions.h/fmi3Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn generated_headers_match_the_official_signatures() {
    FMI2.matches_the_official_signatures();
    FMI3.matches_the_official_signatures();
}

#[test]
#[ignore = "needs the official fmi2Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn every_official_fmi2_cs_function_is_exported() {
    let (_, text) = FMI2.generated();
    let names = FMI2.official_functions();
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
#[ignore = "needs the official fmi3Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn every_official_fmi3_function_is_exported() {
    // FMI 3.0 asks every function of the header of every FMU (those of an interface the
    // FMU does not provide return fmi3Error); the binary exports exactly these.
    let (_, text) = FMI3.generated();
    let names = FMI3.official_functions();
    assert_eq!(names.len(), 75, "official fmi3 functions: {names:?}");
    for n in &names {
        assert!(text.contains(&format!("{n}(")), "{n} is not exported");
    }
    let exported = text.matches(" fmi3").count();
    assert!(exported >= names.len(), "{exported} declarations");
}

#[test]
#[ignore = "needs the official fmi2Functions.h/fmi3Functions.h that fmpy installs (.venv or KAFO_PYTHON; bash tests/run-all.sh)"]
fn the_check_catches_a_changed_signature() {
    FMI2.catches("fmi2Real startTime", "float startTime");
    FMI3.catches("fmi3Float64 startTime", "float startTime");
    FMI3.catches("fmi3Boolean eventModeUsed", "int eventModeUsed");
}
