//! The reproduction report (kafo::study::report): SPEC §8's qualitative result on the tuned
//! gains of the three presets, every file of the report written with its table rows, and
//! examples/fmpy_three_patients.py (fmpy + matplotlib) agreeing with the Rust master.

#[path = "../../tests/common/mod.rs"]
mod common;
mod shared;

use std::process::Command;
use std::sync::OnceLock;

use kafo::study::report::{self, Report};
use kafo::study::StudyPatient;
use kafo_fmu::model::patient::PRESETS;
use kafo_master::Fmu;

fn report() -> &'static Report {
    static R: OnceLock<Report> = OnceLock::new();
    R.get_or_init(|| {
        let fmu = Fmu::open(common::kafo_fmu()).expect("open KafoOrthosis.fmu");
        // The tunings (the slow part) are shared with studies.rs, see shared/mod.rs.
        let tuning = &mut |p: &StudyPatient| Ok(shared::preset_tuning(&fmu, p));
        report::run_with_tunings(
            &fmu,
            &PRESETS,
            &shared::options(),
            &mut |_, _, _| {},
            tuning,
        )
        .expect("report")
    })
}

#[test]
fn tuned_gains_follow_the_papers_ordering_in_beta() {
    let r = report();
    let betas: Vec<f64> = r.patients.iter().map(|p| p.patient.beta).collect();
    assert_eq!(betas, [0.1, 0.5, 0.9]);
    for w in r.patients.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let ctx = format!(
            "β {} → {}: kp {} → {}, ki {} → {}",
            a.patient.beta, b.patient.beta, a.tuned.kp, a.tuned.ki, b.tuned.kp, b.tuned.ki
        );
        // Higher β → lower gains: k_p and the gain norm |(k_p, k_i)| do not increase.
        assert!(b.tuned.kp <= a.tuned.kp * (1.0 + 1e-9), "{ctx}");
        assert!(
            b.tuned.kp.hypot(b.tuned.ki) <= a.tuned.kp.hypot(a.tuned.ki) * (1.0 + 1e-9),
            "{ctx}"
        );
        // → larger tracking error at the nominal duration.
        let (ma, mb) = (
            a.tuned_run.nominal_summary.mise,
            b.tuned_run.nominal_summary.mise,
        );
        assert!(mb >= ma * (1.0 - 1e-9), "{ctx}: MISE {ma} → {mb}");
        // → longer final time.
        let tf = |g: &report::GainRun| g.final_time.found().map(|f| f.final_time);
        let (ta, tb) = (tf(&a.tuned_run), tf(&b.tuned_run));
        let (Some(ta), Some(tb)) = (ta, tb) else {
            panic!("{ctx}: final times {ta:?}, {tb:?}");
        };
        assert!(tb >= ta - 1e-3, "{ctx}: final time {ta} → {tb}");
    }
    // The tuned runs' MISE is the tuning's own.
    for p in &r.patients {
        assert!(
            (p.tuned_run.nominal_summary.mise - p.tuned.mise).abs() <= 1e-12 * (1.0 + p.tuned.mise)
        );
    }
}

#[test]
fn report_writes_every_file_with_the_table_rows() {
    let r = report();
    let dir = tempfile::tempdir().unwrap();
    let written = report::write(r, dir.path()).unwrap();
    let expected = report::file_names(r);
    // 3 patients × (2 nominal + 2 final-time CSV + 3 SVG) + Fig. 5 + report.md, plus PNGs.
    let svgs = 3 * 3 + 1;
    let png = if report::png::AVAILABLE { svgs } else { 0 };
    assert_eq!(expected.len(), 3 * 4 + svgs + png + 1, "{expected:?}");
    assert_eq!(written.len(), expected.len());
    for f in &expected {
        let path = dir.path().join(f);
        let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        assert!(len > 100, "{} missing or empty", path.display());
        if f.ends_with(".png") {
            let bytes = std::fs::read(&path).unwrap();
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{f}");
        }
        if f.ends_with(".svg") {
            let s = std::fs::read_to_string(&path).unwrap();
            assert!(
                s.starts_with("<svg") && s.trim_end().ends_with("</svg>"),
                "{f}"
            );
            assert!(s.contains("<path"), "{f} has no curve");
        }
    }
    // CSV: every output, one row per ms plus t = 0.
    let csv = std::fs::read_to_string(dir.path().join("fair_tuned.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "time",
        "knee.angle",
        "knee.angle_ref",
        "orthosis.torque[2]",
        "muscle.force[8]",
        "metrics.mise",
    ] {
        assert!(header.split(',').any(|c| c == col), "no {col} in {header}");
    }
    assert_eq!(csv.lines().count(), 1 + 988);
    // report.md: one table row per patient, links to the plots.
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    let rows = r.table_rows();
    assert_eq!(rows.len(), 3);
    for (p, row) in r.patients.iter().zip(&rows) {
        let line = format!("| {} |", row.join(" | "));
        assert!(md.contains(&line), "report.md lacks row {line}");
        assert!(md.contains(&format!("{}_knee_angle.", p.id)));
        assert!(md.contains(&format!("{}_knee_torques.", p.id)));
        assert!(row[3].contains(&format!("{:.3}", p.tuned.kp)));
    }
    assert!(md.contains("final_time_vs_beta."));
    let text = r.table_text();
    for row in &rows {
        assert!(text.contains(&row[0]) && text.contains(&row[3]));
    }
}

#[test]
fn muscle_knee_torque_and_orthosis_torque_balance_the_net_torque() {
    // Where the sharing is feasible, orthosis + muscles + passive = net knee torque.
    let fmu = Fmu::open(common::kafo_fmu()).unwrap();
    let p = &PRESETS[1];
    let r = report::record_cycle(&fmu, &StudyPatient::from_preset(p), p.kp, p.ki, 0.987).unwrap();
    let tm = report::muscle_knee_torque(&r).unwrap();
    let col = |n: &str| r.column(n).unwrap();
    let (to, tp, net, res) = (
        col("orthosis.torque[2]"),
        col("passive.torque[2]"),
        col("joint.torque[2]"),
        col("sharing.residual"),
    );
    let mut checked = 0;
    for k in 1..r.time.len() {
        if res[k] == 0.0 {
            let sum = to[k] + tm[k] + tp[k];
            assert!(
                (sum - net[k]).abs() < 1e-6 * (1.0 + net[k].abs()),
                "t = {}: {sum} vs {}",
                r.time[k],
                net[k]
            );
            checked += 1;
        }
    }
    assert!(checked > 900, "{checked} feasible frames");
}

#[test]
#[ignore = "needs fmpy and matplotlib in .venv or KAFO_PYTHON (bash tests/run-all.sh installs python/requirements-test.txt)"]
fn fmpy_example_matches_the_rust_master() {
    let out_dir = tempfile::tempdir().unwrap();
    let script = common::workspace_root().join("examples/fmpy_three_patients.py");
    let out = Command::new(common::python())
        .arg(&script)
        .arg("--fmu")
        .arg(common::kafo_fmu())
        .arg("--out-dir")
        .arg(out_dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{} failed:\n{}{}",
        script.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let png = std::fs::read(out_dir.path().join("fmpy_three_patients.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out_dir.path().join("fmpy_three_patients.json")).unwrap(),
    )
    .unwrap();
    let fmu = Fmu::open(common::kafo_fmu()).unwrap();
    for p in &PRESETS {
        let rust =
            report::record_cycle(&fmu, &StudyPatient::from_preset(p), p.kp, p.ki, 0.987).unwrap();
        let rust_mise = *rust.column("metrics.mise").unwrap().last().unwrap();
        let py = json[p.name]["mise"]
            .as_f64()
            .unwrap_or_else(|| panic!("no {} in {json}", p.name));
        assert!(
            (py - rust_mise).abs() <= 1e-9,
            "{}: fmpy {py} vs Rust {rust_mise}",
            p.name
        );
    }
}
