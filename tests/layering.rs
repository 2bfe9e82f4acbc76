//! ARCHITECTURE.md's layering: the physics is its own crate, kafo-model (model/), so the
//! compiler keeps the FMI layer out of it (it cannot name `kafo_fmu` or the raw FMI types
//! without depending on them). This test holds the other half: its dependency list is
//! std plus the four crates ARCHITECTURE.md names, and nothing of the FMI side.

use std::collections::BTreeSet;
use std::path::Path;

/// Names of the packages listed in one `[section]` of a Cargo.toml (`name = …` or
/// `name.workspace = true` lines).
fn section_names(manifest: &str, section: &str) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    let mut inside = false;
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            inside = line == format!("[{section}]");
            continue;
        }
        if inside && !line.is_empty() && !line.starts_with('#') {
            let key = line.split('=').next().unwrap_or("").trim();
            names.insert(key.trim_end_matches(".workspace").to_string());
        }
    }
    names
}

#[test]
fn the_physics_crate_depends_only_on_nalgebra_clarabel_serde_and_csv() {
    let manifest =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("model/Cargo.toml"))
            .expect("model/Cargo.toml");
    let deps = section_names(&manifest, "dependencies");
    let allowed: BTreeSet<String> = ["nalgebra", "clarabel", "serde", "csv"]
        .map(String::from)
        .into();
    assert_eq!(deps, allowed, "kafo-model's [dependencies]");
    for section in ["build-dependencies", "target", "dev-dependencies"] {
        let extra = section_names(&manifest, section);
        assert!(
            extra.iter().all(|d| !d.starts_with("kafo")),
            "[{section}] of kafo-model names a kafo crate: {extra:?}"
        );
    }
}

/// Features of kafo-model that cargo resolves for `args` (`cargo tree -i kafo-model`).
fn model_features(args: &[&str]) -> String {
    let out = std::process::Command::new(env!("CARGO"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["tree", "--offline", "--prefix", "none", "-i", "kafo-model"])
        .args(args)
        .output()
        .expect("run cargo tree");
    assert!(
        out.status.success(),
        "cargo tree {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// The test-only diagnostics (`CopModel::MomentBalance`, `winter_reference`,
/// `knee_marker`) are behind kafo-model's feature `diagnostics`, which only kafo-fmu's
/// dev-dependencies enable: what builds the shipped binary (`cargo build -p kafo-fmu`, and
/// `cargo build --lib` over the default members, cli/src/fmu_binary.rs) resolves kafo-model
/// without it, while the tests do get it.
#[test]
fn the_shipped_binary_is_built_without_the_diagnostics() {
    let feature = "kafo-model feature \"diagnostics\"";
    let shipped: [&[&str]; 2] = [
        &["-p", "kafo-fmu", "-e", "normal,build,features"],
        &["--workspace", "-e", "normal,build,features"],
    ];
    for args in shipped {
        let tree = model_features(args);
        assert!(tree.contains("kafo-model feature \"default\""), "{tree}");
        assert!(!tree.contains(feature), "{args:?}:\n{tree}");
    }
    let with_tests = model_features(&["-p", "kafo-fmu", "-e", "features"]);
    assert!(with_tests.contains(feature), "{with_tests}");
}
