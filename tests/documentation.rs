//! The documentation shipped in each FMU (documentation/index.html) is generated from the
//! variable table and the physics modules' own EQUATIONS texts. This test holds it to the
//! code: every variable's row (name, value reference, type, causality, unit, description),
//! every equation block, and — numerically, over one cycle — the MISE and J definitions
//! that the documentation states against the FMU's outputs.

use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;
use kafo_fmu::fmu::knee_controller::KneeController;
use kafo_fmu::fmu::knee_motor::KneeMotor;
use kafo_fmu::fmu::load_sharing::LoadSharing;
use kafo_fmu::fmu::patient_gait::PatientGait;
use kafo_fmu::fmu::registry;
use kafo_fmu::fmu::slave::FmuModel;
use kafo_fmu::fmu::variables::Access;
use kafo_fmu::model::metrics;
use kafo_master::Fmu;

#[macro_use]
mod common;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn documentation(id: &str) -> String {
    let entry = registry()
        .into_iter()
        .find(|e| e.model_identifier == id)
        .expect("registered");
    (entry.documentation)()
}

fn every_variable_and_block_is_documented<M: FmuModel>() {
    let id = M::info().model_identifier;
    let doc = documentation(id);
    for v in &M::table().variables {
        let (ty, unit) = match &v.access {
            Access::Float64 { unit, .. } => ("Real", unit.unwrap_or("")),
            Access::Int32 { .. } => ("Integer", ""),
            Access::Boolean { .. } => ("Boolean", ""),
            Access::String { .. } => ("String", ""),
        };
        let row = format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td>",
            escape(&v.name),
            v.value_reference,
            v.causality.as_str(),
            v.variability.as_str(),
            escape(unit)
        );
        assert!(doc.contains(&row), "{id}: no row {row}");
        assert!(doc.contains(&escape(&v.description)), "{id}: {}", v.name);
    }
    for (heading, block) in M::text().equations {
        assert!(doc.contains(&escape(block)), "{id}: block '{heading}'");
    }
    assert_eq!(
        doc.matches("<tr><td><code>").count(),
        M::table().variables.len()
    );
}

test_each_model! { every_variable_and_block_is_documented:
    kafo_orthosis_documentation_lists_the_table_and_the_model_equations => KafoOrthosis,
    load_sharing_documentation_lists_the_table_and_the_model_equations => LoadSharing,
    knee_controller_documentation_lists_the_table_and_the_model_equations => KneeController,
    knee_motor_documentation_lists_the_table_and_the_model_equations => KneeMotor,
    patient_gait_documentation_lists_the_table_and_the_model_equations => PatientGait,
}

#[test]
fn kafo_orthosis_documentation_has_the_metrics_and_the_human_model() {
    let doc = documentation("KafoOrthosis");
    // The definitions of J and MISE are the metrics module's, and the human model is in.
    assert!(doc.contains(&escape(metrics::EQUATIONS)));
    assert!(doc.contains("Load sharing") && doc.contains("Inverse dynamics"));
}

#[test]
fn patient_gait_documentation_has_the_metrics() {
    assert!(documentation("PatientGait").contains(&escape(metrics::EQUATIONS)));
}

fn trapezoid(values: &[f64], h: f64) -> f64 {
    values.windows(2).map(|w| 0.5 * h * (w[0] + w[1])).sum()
}

/// metrics::EQUATIONS against one default cycle of the FMU, sampled at 1 ms.
#[test]
fn the_documented_mise_and_cost_are_what_the_fmu_computes() {
    const T_F: f64 = 0.987;
    const H: f64 = 1e-3;
    let fmu = Fmu::open(common::kafo_fmu()).unwrap();
    let mut i = fmu.instantiate("doc", false, false).unwrap();
    i.setup_experiment(None, 0.0, Some(T_F)).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    let names = [
        "knee.error",
        "knee.angle_ref",
        "muscle.power",
        "metrics.mise",
        "metrics.cost",
        "metrics.cost_muscle",
        "metrics.cost_tracking",
        "cost.e_ref_used",
        "cost.p_ref_used",
        "cost.beta",
    ];
    let vrs: Vec<u32> = names
        .iter()
        .map(|n| i.value_reference(n).unwrap())
        .collect();
    let mut rows = Vec::new();
    let mut v = vec![0.0; vrs.len()];
    i.get_real(&vrs, &mut v).unwrap();
    rows.push(v.clone());
    for k in 0..987 {
        i.do_step(k as f64 * H, H, true).unwrap();
        i.get_real(&vrs, &mut v).unwrap();
        rows.push(v.clone());
    }
    let col = |j: usize| rows.iter().map(|r| r[j]).collect::<Vec<f64>>();
    let (e, r, p) = (col(0), col(1), col(2));
    let last = rows.last().unwrap();
    let (mise, cost, muscle, tracking, e_ref, p_ref, beta) = (
        last[3], last[4], last[5], last[6], last[7], last[8], last[9],
    );

    // MISE = (1/t_f) ∫ e² dt: the FMU integrates e² along the loop (order-6 collocation);
    // on the periodic orbit the trapezoid over one full period of samples is spectrally
    // accurate, so the two agree to round-off (measured 1.8e-15 relative).
    let e2: Vec<f64> = e.iter().map(|x| x * x).collect();
    let mise_trapz = trapezoid(&e2, H) / T_F;
    assert!(
        (mise - mise_trapz).abs() <= 1e-12 * mise,
        "{mise} vs {mise_trapz}"
    );
    // Tracking term (1 − β) ∫ (e/e_ref)² dt, with the same integral.
    let tracking_expected = (1.0 - beta) * mise * T_F / (e_ref * e_ref);
    assert!(
        (tracking - tracking_expected).abs() <= 1e-12 * tracking,
        "{tracking}"
    );
    // e_ref: RMS of the reference knee angle about its mean. The reference is a
    // trigonometric polynomial, so 987 equally spaced samples of one period give its RMS
    // exactly (no aliasing below 493 harmonics).
    let period = &r[..987];
    let mean = period.iter().sum::<f64>() / 987.0;
    let rms = (period.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 987.0).sqrt();
    assert!((e_ref - rms).abs() <= 1e-12 * rms, "e_ref {e_ref} vs {rms}");
    // Muscle term β ∫ (P_m/P_ref)² dt by the trapezoid on the 1 ms grid: the same sum.
    let p2: Vec<f64> = p.iter().map(|x| (x / p_ref).powi(2)).collect();
    let muscle_expected = beta * trapezoid(&p2, H);
    assert!(
        (muscle - muscle_expected).abs() <= 1e-9 * muscle,
        "{muscle} vs {muscle_expected}"
    );
    assert_eq!(cost, muscle + tracking);
}
