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
