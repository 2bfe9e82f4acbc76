//! ARCHITECTURE.md's layering, held by a test: the physics (src/model) imports nothing from
//! the FMI layer (src/fmi2), the FMU definitions (src/fmu) or the raw FMI types.

use std::path::Path;

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("readable source folder") {
        let p = entry.expect("entry").path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn the_physics_imports_nothing_from_the_fmi_or_fmu_layers() {
    let mut files = Vec::new();
    rust_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src/model"),
        &mut files,
    );
    assert!(files.len() > 20, "found {} files", files.len());
    let mut offending = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).expect("UTF-8 source");
        for (k, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if [
                "crate::fmu",
                "crate::fmi2",
                "kafo_fmi2_types",
                "super::super::fmu",
            ]
            .iter()
            .any(|p| code.contains(p))
            {
                offending.push(format!("{}:{}: {}", f.display(), k + 1, line.trim()));
            }
        }
    }
    assert!(offending.is_empty(), "{}", offending.join("\n"));
}
