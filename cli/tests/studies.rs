//! The studies of SPEC §8 (src/study/) on the built KafoOrthosis FMU: tuning, final time,
//! and their command lines.

#[path = "../../tests/common/mod.rs"]
mod common;
mod shared;

use std::process::{Command, Output};

use kafo::study::{
    self, CycleRunner, EvaluationCache, FinalTimeOptions, FinalTimeResult, StudyPatient,
    TuneOptions, NOMINAL_DURATION,
};
use kafo_fmu::model::patient::PRESETS;
use kafo_master::Fmu;

fn fmu() -> Fmu {
    Fmu::open(common::kafo_fmu()).expect("open KafoOrthosis.fmu")
}

/// J over one nominal cycle with the tuning's start (periodic).
fn cost(fmu: &Fmu, patient: &StudyPatient, kp: f64, ki: f64) -> f64 {
    CycleRunner::new(fmu, patient, true)
        .unwrap()
        .run(kp, ki, NOMINAL_DURATION)
        .unwrap()
        .cost
}

/// J from one cached, β-free evaluation equals J of a direct simulation with that β to
/// round-off (measured: at most 0.89 ε relative, ε = f64::EPSILON; the bound is 4 ε), and the cache is
/// keyed by what changes the trajectory (not β, but body mass).
#[test]
fn cached_cost_equals_direct_simulation_for_every_beta() {
    let fmu = fmu();
    let cache = EvaluationCache::new();
    let mut worst = 0.0f64;
    for (kp, ki) in [(15.0, 20.0), (1.0, 6.0), (100.0, 0.0)] {
        for beta in [0.0, 0.1, 0.5, 0.9, 1.0] {
            let patient = StudyPatient::ais_c(beta);
            let runner = CycleRunner::new(&fmu, &patient, true).unwrap();
            let direct = runner.run(kp, ki, NOMINAL_DURATION).unwrap();
            let (e, _) = runner.evaluate(kp, ki, NOMINAL_DURATION, &cache).unwrap();
            let cached = e.metrics(beta);
            assert_eq!(cached.mise, direct.mise);
            for (a, b) in [
                (cached.cost, direct.cost),
                (cached.cost_muscle, direct.cost_muscle),
                (cached.cost_tracking, direct.cost_tracking),
            ] {
                let rel = (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE));
                worst = worst.max(rel);
                assert!(rel <= 4.0, "kp {kp} ki {ki} beta {beta}: {a} vs {b}");
            }
        }
    }
    eprintln!("cached vs direct J: at most {worst} ulp (relative to f64::EPSILON)");
    // One simulation per gain pair, whatever β.
    assert_eq!((cache.misses(), cache.hits()), (3, 12));
    // Body mass changes the trajectory's muscle term: a new entry.
    let heavier = StudyPatient {
        body_mass: 80.0,
        ..StudyPatient::ais_c(0.5)
    };
    let (e, simulated) = CycleRunner::new(&fmu, &heavier, true)
        .unwrap()
        .evaluate(15.0, 20.0, NOMINAL_DURATION, &cache)
        .unwrap();
    assert!(simulated);
    let (light, _) = CycleRunner::new(&fmu, &StudyPatient::ais_c(0.5), true)
        .unwrap()
        .evaluate(15.0, 20.0, NOMINAL_DURATION, &cache)
        .unwrap();
    assert_ne!(e.muscle, light.muscle);
}

/// The knee loop does not depend on the human model: MISE is the same bit for bit with
/// `human.enabled` on and off (what lets the final-time search run without it).
#[test]
fn mise_is_bit_identical_without_the_human_model() {
    let fmu = fmu();
    let patient = StudyPatient::ais_c(0.5);
    let on = CycleRunner::new(&fmu, &patient, true).unwrap();
    let off = CycleRunner::new(&fmu, &patient, true)
        .unwrap()
        .with_human(false);
    let off_ref_start = CycleRunner::new(&fmu, &patient, false)
        .unwrap()
        .with_human(false);
    let on_ref_start = CycleRunner::new(&fmu, &patient, false).unwrap();
    for (kp, ki, t) in [
        (15.0, 20.0, NOMINAL_DURATION),
        (40.0, 45.0, 0.2974),
        (1.0, 6.0, 2.5),
        (100.0, 0.0, 0.1562),
    ] {
        let a = on.run(kp, ki, t).unwrap();
        let b = off.run(kp, ki, t).unwrap();
        assert_eq!(a.mise.to_bits(), b.mise.to_bits(), "kp {kp} ki {ki} t {t}");
        assert_eq!(a.cost_tracking.to_bits(), b.cost_tracking.to_bits());
        assert_eq!(b.cost_muscle, 0.0);
        let a = on_ref_start.run(kp, ki, t).unwrap();
        let b = off_ref_start.run(kp, ki, t).unwrap();
        assert_eq!(
            a.mise.to_bits(),
            b.mise.to_bits(),
            "reference start, kp {kp} ki {ki} t {t}"
        );
    }
}

/// One cycle of a master that sets everything one value at a time in initialization mode
/// (each set restarts the model): metrics.cost, .cost_tracking, .mise.
fn textbook_cycle(
    fmu: &Fmu,
    patient: &StudyPatient,
    kp: f64,
    ki: f64,
    t: f64,
    human: bool,
) -> [f64; 3] {
    let md = fmu.model_description();
    let mut inst = fmu.instantiate(&md.model_name, false, false).unwrap();
    let tolerance = md.default_experiment.and_then(|d| d.tolerance);
    inst.setup_experiment(tolerance, 0.0, Some(t)).unwrap();
    inst.enter_initialization_mode().unwrap();
    for (name, v) in patient.fmu_parameters() {
        inst.set_real_by_name(&name, v).unwrap();
    }
    for (name, v) in [
        ("controller.kp", kp),
        ("controller.ki", ki),
        ("gait.duration", t),
    ] {
        inst.set_real_by_name(name, v).unwrap();
    }
    inst.set_boolean_by_name("controller.periodic_start", true)
        .unwrap();
    inst.set_boolean_by_name("human.enabled", human).unwrap();
    inst.exit_initialization_mode().unwrap();
    let n = (t / 1e-3).round();
    for k in 0..n as u64 {
        inst.do_step(k as f64 * (t / n), t / n, true).unwrap();
    }
    let vr = |n: &str| md.require(n).unwrap().value_reference;
    let mut m = [0.0; 3];
    let vrs = [
        vr("metrics.cost"),
        vr("metrics.cost_tracking"),
        vr("metrics.mise"),
    ];
    inst.get_real(&vrs, &mut m).unwrap();
    inst.terminate().unwrap();
    inst.free();
    m
}

/// The runner sets its values in three batches before fmi2SetupExperiment, the periodic
/// start and human model last (fewer restarts of the model: the orbit once): the cycle is
/// bit for bit that of a master setting each value on its own in initialization mode.
#[test]
fn batched_runner_equals_one_value_per_set_call() {
    let fmu = fmu();
    for (patient, kp, ki, t) in [
        (StudyPatient::ais_c(0.5), 15.0, 20.0, NOMINAL_DURATION),
        (StudyPatient::from_preset(&PRESETS[0]), 100.0, 0.0, 0.1562),
        (StudyPatient::from_preset(&PRESETS[2]), 1.0, 6.0, 1.3),
    ] {
        for human in [true, false] {
            let r = CycleRunner::new(&fmu, &patient, true)
                .unwrap()
                .with_human(human)
                .run(kp, ki, t)
                .unwrap();
            let m = textbook_cycle(&fmu, &patient, kp, ki, t, human);
            assert_eq!(
                [r.cost, r.cost_tracking, r.mise].map(f64::to_bits),
                m.map(f64::to_bits),
                "{} kp {kp} ki {ki} t {t} human {human}",
                patient.name
            );
        }
    }
}

#[test]
fn tuning_beats_table1_and_every_grid_point() {
    let fmu = fmu();
    // The tunings report.rs uses too (computed once, cached: shared/mod.rs).
    let (nx, ny) = shared::options().tune.grid;
    for (preset, r) in PRESETS.iter().zip(shared::preset_tunings(&fmu)) {
        let patient = StudyPatient::from_preset(preset);
        let table1 = cost(&fmu, &patient, preset.kp, preset.ki);
        assert!(
            r.cost <= table1,
            "beta {}: tuned J {} at ({}, {}) > Table 1 J {table1}",
            preset.beta,
            r.cost,
            r.kp,
            r.ki
        );
        assert_eq!(r.grid.len(), nx * ny);
        assert_eq!(r.grid_simulations, nx * ny);
        assert!(r.simulations > r.grid_simulations);
        for g in &r.grid {
            assert!(
                !g.cost.is_finite() || r.cost <= g.cost,
                "grid point ({}, {}) has J {} < {}",
                g.kp,
                g.ki,
                g.cost,
                r.cost
            );
        }
        assert!((r.cost - (r.cost_muscle + r.cost_tracking)).abs() < 1e-9);
        assert!((0.1..=100.0).contains(&r.kp) && (0.0..=100.0).contains(&r.ki));
    }
}

#[test]
fn tuning_is_reproducible_and_locally_optimal() {
    let fmu = fmu();
    let patient = StudyPatient::ais_c(0.9);
    let opts = TuneOptions {
        grid: (7, 7),
        ..TuneOptions::default()
    };
    let a = study::tune(&fmu, &patient, &opts).unwrap();
    let b = study::tune(&fmu, &patient, &opts).unwrap();
    assert_eq!((a.kp, a.ki, a.cost), (b.kp, b.ki, b.cost));
    assert_eq!(a.simulations, b.simulations);
    // ±5 % on each gain, alone and together, inside the box.
    for (fp, fi) in [
        (1.05, 1.0),
        (0.95, 1.0),
        (1.0, 1.05),
        (1.0, 0.95),
        (1.05, 1.05),
        (0.95, 0.95),
        (1.05, 0.95),
        (0.95, 1.05),
    ] {
        // On the k_i = 0 edge the upward neighbour is k_i = 0.05 (5 % does not move 0).
        let ki = if a.ki == 0.0 && fi > 1.0 {
            0.05
        } else {
            a.ki * fi
        };
        let kp = a.kp * fp;
        // A scaled k_i = 0 is the optimum itself again.
        if !(0.1..=100.0).contains(&kp) || !(0.0..=100.0).contains(&ki) || (kp, ki) == (a.kp, a.ki)
        {
            continue;
        }
        let j = cost(&fmu, &patient, kp, ki);
        // The tuning recombines β-free integrals (J = β·muscle + (1 − β)·tracking), `cost`
        // evaluates J directly: equal to round-off (4 ε, see above), not to the bit.
        assert!(
            a.cost <= j * (1.0 + 4.0 * f64::EPSILON),
            "J({kp}, {ki}) = {j} < J at the tuned gains ({}, {}) = {}",
            a.kp,
            a.ki,
            a.cost
        );
    }
}

fn check_final_time(fmu: &Fmu, kp: f64, ki: f64) -> FinalTimeResult {
    let opts = FinalTimeOptions::default();
    let patient = StudyPatient::ais_c(0.5);
    let r = study::final_time(fmu, &patient, kp, ki, &opts).unwrap();
    assert!(!r.at_range_start, "kp {kp} ki {ki}: {r:?}");
    let runner = CycleRunner::new(fmu, &patient, opts.periodic_start).unwrap();
    let mise = |t: f64| runner.run(kp, ki, t).unwrap().mise;
    assert!(r.mise < opts.threshold);
    assert_eq!(mise(r.final_time), r.mise);
    let lower = r.lower.unwrap();
    // The bracket [lower, t_f] is ordered and no wider than the tolerance.
    assert!(
        lower < r.final_time && r.final_time - lower <= opts.tolerance * (1.0 + 1e-9),
        "bracket [{lower}, {}]",
        r.final_time
    );
    assert!(r.lower_mise.unwrap() >= opts.threshold);
    assert!(
        mise(r.final_time - 1e-3) >= opts.threshold,
        "kp {kp} ki {ki}: MISE at t_f − 1 ms is below the threshold"
    );
    // The whole scanned tail (longest grid durations) passes.
    let (_, failing) = r.scan.split_last().unwrap();
    assert!(failing.iter().all(|&(_, m)| m < opts.threshold));
    r
}

#[test]
fn final_time_ordering_follows_disability() {
    let fmu = fmu();
    let t: Vec<f64> = PRESETS
        .iter()
        .map(|p| check_final_time(&fmu, p.kp, p.ki).final_time)
        .collect();
    // PRESETS: low (40/45), fair (15/20), high (1/6).
    assert!(
        t[2] > t[1] && t[1] > t[0],
        "final times low/fair/high: {t:?}"
    );
    // Higher gains: not longer.
    let doubled = check_final_time(&fmu, 30.0, 40.0).final_time;
    assert!(doubled <= t[1], "{doubled} > {}", t[1]);
}

#[test]
fn final_time_rejects_gains_that_never_track() {
    let fmu = fmu();
    let e = study::final_time(
        &fmu,
        &StudyPatient::ais_c(0.5),
        0.1,
        0.0,
        &FinalTimeOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("no final time"), "{e}");
}

fn kafo(args: &[&str]) -> Output {
    let path = common::kafo_fmu();
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--fmu", path.to_str().expect("utf-8 path")]);
    Command::new(env!("CARGO_BIN_EXE_kafo"))
        .args(&all)
        .output()
        .expect("the kafo binary runs")
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("one JSON object")
}

#[test]
fn cli_json_outputs() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let file = dir.join(format!("patient-{}.json", std::process::id()));
    std::fs::write(
        &file,
        r#"{"name": "test patient", "weakness": [1, 0.2, 1, 0.2, 0.2, 0.2, 0.2, 0.2],
            "body_mass": 70, "beta": 0.9, "orthosis_max_torque": [100, 80, 100]}"#,
    )
    .unwrap();
    let t = json(&kafo(&[
        "tune",
        "--patient",
        file.to_str().unwrap(),
        "--grid",
        "3",
        "--json",
    ]));
    for key in ["kp", "ki", "cost", "cost_muscle", "cost_tracking", "mise"] {
        assert!(t[key].is_f64(), "{key}: {t}");
    }
    assert!(t["simulations"].as_u64().unwrap() > 9);
    // The recorded cycle at the tuned gains: a share in [0, 1] made of the two impulses,
    // muscles that do work, and a knee orthosis torque within its limit T*_o,knee = 80 N·m.
    let share = t["orthosis_share"].as_f64().unwrap();
    let (io, im) = (
        t["orthosis_knee_impulse"].as_f64().unwrap(),
        t["muscle_knee_impulse"].as_f64().unwrap(),
    );
    assert!((0.0..=1.0).contains(&share), "{t}");
    assert!((share - io / (io + im)).abs() < 1e-12, "{t}");
    assert!(t["peak_muscle_power"].as_f64().unwrap() > 0.0, "{t}");
    let to = t["peak_orthosis_knee_torque"].as_f64().unwrap();
    assert!(to > 0.0 && to <= 80.0 + 1e-9, "{t}");
    assert!(t["max_residual"].as_f64().unwrap() >= 0.0, "{t}");
    assert_eq!(t["grid"], 3);
    assert_eq!(t["summary_simulations"], 1);
    assert_eq!(t["patient"], "test patient");
    assert_eq!(t["beta"], 0.9);

    let f = json(&kafo(&["final-time", "--kp", "15", "--ki", "20", "--json"]));
    assert!(f["final_time"].as_f64().unwrap() > 0.3);
    assert!(f["mise"].as_f64().unwrap() < 0.01);
}

#[test]
fn cli_rejects_bad_arguments() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let bad_file = dir.join(format!("bad-patient-{}.json", std::process::id()));
    std::fs::write(&bad_file, r#"{"name": "x", "weakness": [1, 1, 1]}"#).unwrap();
    let bad = bad_file.to_str().unwrap();
    let cases: [(&[&str], &str); 10] = [
        (&["tune"], "--beta"),
        (&["tune", "--beta", "2"], "beta"),
        (&["tune", "--beta", "x"], "--beta"),
        (&["tune", "--beta", "0.5", "--grid", "1"], "--grid"),
        (
            &["tune", "--beta", "0.5", "--patient", "/no/such.json"],
            "cannot read",
        ),
        (&["tune", "--beta", "0.5", "--patient", bad], "8 factors"),
        (&["tune", "--beta", "0.5", "--bogus", "1"], "'--bogus'"),
        (&["final-time", "--kp", "1"], "--ki"),
        (&["final-time", "--kp", "-1", "--ki", "1"], "≥ 0"),
        (
            &["final-time", "--kp", "1", "--ki", "1", "--threshold", "0"],
            "threshold",
        ),
    ];
    for (args, needle) in cases {
        let o = kafo(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let o = Command::new(env!("CARGO_BIN_EXE_kafo"))
        .args(["tune", "--beta", "0.5", "--fmu", "/no/such.fmu"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("/no/such.fmu"));
}

/// Winter's stride as a trial 10 % slower (times × 1.1) recorded on a 65 kg body, so that
/// its cycle and body differ from the defaults: (path, stride duration).
fn slower_trial(name: &str) -> (std::path::PathBuf, f64) {
    use kafo_fmu::model::gait::{trial::export_csv, GaitTrajectory};
    let w = GaitTrajectory::winter();
    let text = export_csv(&w, 200, None, "Winter, 10 % slower").expect("export");
    let mut out = String::from("# body_mass = 65\n");
    for l in text.lines() {
        if l.starts_with('#') || l.starts_with("time") {
            if let Some(v) = l.strip_prefix("# heel_contact = ") {
                let t: f64 = v.parse().expect("heel contact");
                out.push_str(&format!("# heel_contact = {}\n", 1.1 * t));
                continue;
            }
            out.push_str(l);
        } else {
            let (t, rest) = l.split_once(',').expect("row");
            let t: f64 = t.parse().expect("time");
            out.push_str(&format!("{},{rest}", 1.1 * t));
        }
        out.push('\n');
    }
    let path = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("{name}-{}.csv", std::process::id()));
    std::fs::write(&path, out).expect("write trial");
    (path, 1.1 * w.stride_duration)
}

/// `kafo tune --trial F` tunes on the trial's own cycle (its stride duration) and body mass,
/// and its "at the tuned gains" summary is a simulation of the trial at those gains: equal
/// to a direct recording on the trial, and different from Winter's stride at the same gains
/// (the summary used to be Winter's whatever the trial).
#[test]
fn tune_on_a_trial_uses_its_duration_body_and_reference_in_the_summary() {
    let (trial, stride) = slower_trial("tune-trial");
    // `kafo tune --beta 0.5 --grid 2 --trial <trial> <extra>`
    let tune_on_trial = |extra: &[&str]| {
        let mut args = vec![
            "tune",
            "--beta",
            "0.5",
            "--grid",
            "2",
            "--trial",
            trial.to_str().expect("utf-8"),
        ];
        args.extend_from_slice(extra);
        kafo(&args)
    };
    let t = json(&tune_on_trial(&["--json"]));
    let duration = t["duration"].as_f64().expect("duration");
    assert!((duration - stride).abs() < 1e-9, "{t}");
    assert_eq!(t["body_mass"], 65.0, "{t}");
    let (kp, ki) = (t["kp"].as_f64().unwrap(), t["ki"].as_f64().unwrap());
    let fmu = fmu();
    let patient = StudyPatient {
        body_mass: 65.0,
        ..StudyPatient::ais_c(0.5)
    };
    let path = std::path::absolute(&trial).expect("absolute");
    let on_trial = study::report::record_cycle_on(
        &fmu,
        &patient,
        kp,
        ki,
        duration,
        true,
        Some(path.to_str().expect("utf-8")),
    )
    .and_then(|c| study::report::summarize(&c, kp, ki))
    .expect("trial cycle");
    let winter = study::report::record_cycle(&fmu, &patient, kp, ki, duration)
        .and_then(|c| study::report::summarize(&c, kp, ki))
        .expect("Winter cycle");
    let printed = |k: &str| t[k].as_f64().expect(k);
    println!(
        "summary: peak muscle power {} W, orthosis knee torque {} N·m; trial {} / {}; Winter {} / {}",
        printed("peak_muscle_power"),
        printed("peak_orthosis_knee_torque"),
        on_trial.peak_muscle_power,
        on_trial.peak_orthosis_knee_torque,
        winter.peak_muscle_power,
        winter.peak_orthosis_knee_torque
    );
    assert_eq!(printed("peak_muscle_power"), on_trial.peak_muscle_power);
    assert_eq!(
        printed("peak_orthosis_knee_torque"),
        on_trial.peak_orthosis_knee_torque
    );
    assert_eq!(
        printed("orthosis_knee_impulse"),
        on_trial.orthosis_knee_impulse
    );
    assert_eq!(printed("muscle_knee_impulse"), on_trial.muscle_knee_impulse);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(
            winter.peak_orthosis_knee_torque,
            on_trial.peak_orthosis_knee_torque
        ) > 1e-3
            || rel(winter.peak_muscle_power, on_trial.peak_muscle_power) > 1e-3,
        "the trial's summary equals Winter's: {on_trial:?}"
    );
    // The text says where the cycle and the mass came from; --duration and --body-mass
    // win over the trial's.
    let o = tune_on_trial(&["--duration", "0.9"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        text.contains("65 kg (the trial's body_mass)), one cycle of 0.9 s (--duration)"),
        "{text}"
    );
    let t = json(&kafo(&[
        "final-time",
        "--kp",
        "15",
        "--ki",
        "20",
        "--body-mass",
        "70",
        "--trial",
        trial.to_str().expect("utf-8"),
        "--json",
    ]));
    assert_eq!(t["body_mass"], 70.0, "{t}");
}

/// `--height` and `--segment` become patient.height and patient.<name>_length. An FMU
/// without these parameters (before the patient geometry of issue 20 part 1) refuses them
/// by name; one with them simulates a different cycle for a taller body.
#[test]
fn height_and_segments_reach_the_fmu_parameters() {
    let fmu = fmu();
    let tall = StudyPatient {
        height: Some(1.9),
        segments: [Some(0.46), None, None, None, None, None],
        ..StudyPatient::ais_c(0.5)
    };
    let has = fmu.model_description().require("patient.height").is_ok()
        && fmu
            .model_description()
            .require("patient.thigh_length")
            .is_ok();
    let runner = CycleRunner::new(&fmu, &tall, true);
    if !has {
        let e = runner
            .err()
            .expect("refused without patient.height")
            .to_string();
        assert!(e.contains("patient.height"), "{e}");
        eprintln!("this FMU has no patient.height: the parameters are refused by name");
        return;
    }
    let tall_cost = runner
        .unwrap()
        .run(15.0, 20.0, NOMINAL_DURATION)
        .unwrap()
        .cost;
    let base = cost(&fmu, &StudyPatient::ais_c(0.5), 15.0, 20.0);
    assert!(
        (tall_cost - base).abs() > 1e-6 * base.abs(),
        "{tall_cost} vs {base}"
    );
}

/// `kafo tune`'s branch-and-bound grid (`bounded_grid`) gives the exhaustive 13 × 13 grid's
/// tuning: the same gains and J bit for bit, the same `starts` best grid points, for the
/// paper's three patients and five cohort patients (kafo_population seeds 11 and 1: AIS B,
/// C and D, other body sizes and knee limits). A skipped point's bound is its exact tracking
/// term and MISE, and it is worse than the best `starts` points.
#[test]
fn bounded_grid_gives_the_exhaustive_grids_tuning() {
    let fmu = fmu();
    let cohort = |name: &str, beta, weakness, body_mass, height, knee| StudyPatient {
        name: name.to_string(),
        beta,
        weakness,
        body_mass,
        orthosis_max_torque: [100.0, knee, 100.0],
        height: Some(height),
        segments: [None; 6],
    };
    let mut patients: Vec<StudyPatient> = PRESETS.iter().map(StudyPatient::from_preset).collect();
    patients.extend([
        cohort(
            "s11-p3",
            0.665,
            [0.6616, 0.0774, 1.0, 0.0458, 0.0593, 0.04, 0.0532, 0.0557],
            76.2,
            1.823,
            100.0,
        ),
        cohort(
            "s11-p4",
            0.555,
            [1.0, 0.2583, 0.6304, 0.1862, 0.3556, 0.184, 0.2455, 0.2172],
            63.0,
            1.787,
            80.0,
        ),
        cohort(
            "s11-p5",
            0.12,
            [
                0.9693, 0.6782, 0.9861, 0.8447, 0.3759, 0.772, 0.4535, 0.4715,
            ],
            62.4,
            1.768,
            100.0,
        ),
        cohort(
            "s1-p7",
            0.48,
            [
                0.7083, 0.1276, 0.9237, 0.1575, 0.2185, 0.1478, 0.1221, 0.1889,
            ],
            62.4,
            1.634,
            80.0,
        ),
        cohort(
            "s1-p12",
            0.382,
            [0.9227, 0.3345, 1.0, 0.2508, 0.2435, 0.3162, 0.2005, 0.2209],
            80.7,
            1.773,
            100.0,
        ),
    ]);
    let exhaustive = TuneOptions::default();
    assert_eq!(exhaustive.grid, (13, 13));
    let bounded = TuneOptions {
        bounded_grid: true,
        ..TuneOptions::default()
    };
    let (mut full_e, mut full_b) = (0, 0);
    for p in &patients {
        let e = study::tune(&fmu, p, &exhaustive).unwrap();
        let b = study::tune(&fmu, p, &bounded).unwrap();
        let bits = |r: &study::TuneResult| {
            [r.kp, r.ki, r.cost, r.cost_muscle, r.cost_tracking, r.mise].map(f64::to_bits)
        };
        assert_eq!(bits(&e), bits(&b), "{}: {e:?}\n{b:?}", p.name);
        assert_eq!(e.paths, b.paths, "{}", p.name);
        assert_eq!((e.grid_skipped, e.bound_simulations), (0, 0));
        // The `starts` best grid points (ties by index), the local search's starts.
        let best = |r: &study::TuneResult| {
            let score = |k: usize| {
                let c = r.grid[k].cost;
                if c.is_finite() {
                    c
                } else {
                    f64::INFINITY
                }
            };
            let mut order: Vec<usize> = (0..r.grid.len()).collect();
            order.sort_by(|&x, &y| score(x).total_cmp(&score(y)).then(x.cmp(&y)));
            order.truncate(exhaustive.starts);
            order
        };
        assert_eq!(best(&e), best(&b), "{}", p.name);
        let kth = e.grid[*best(&e).last().unwrap()].cost;
        for (g, h) in e.grid.iter().zip(&b.grid) {
            // (A discarded cycle has NaN terms; its loop-only bound does not.)
            assert!(
                g.cost.is_finite() || h.cost.is_nan() || h.cost == g.cost,
                "{}",
                p.name
            );
            if !g.cost.is_finite() {
                continue;
            }
            assert_eq!(
                (g.cost_tracking.to_bits(), g.mise.to_bits()),
                (h.cost_tracking.to_bits(), h.mise.to_bits()),
                "{}: ({}, {})",
                p.name,
                g.kp,
                g.ki
            );
            if h.cost.is_nan() {
                assert!(h.cost_tracking > kth && g.cost > kth, "{}", p.name);
            } else {
                assert_eq!(g.cost.to_bits(), h.cost.to_bits(), "{}", p.name);
            }
        }
        full_e += e.simulations;
        full_b += b.simulations - b.bound_simulations;
        eprintln!(
            "{}: exhaustive {} simulations; bounded {} full + {} loop-only, {} of 169 grid points skipped",
            p.name,
            e.simulations,
            b.simulations - b.bound_simulations,
            b.bound_simulations,
            b.grid_skipped
        );
    }
    assert!(full_b < full_e, "the bound skipped no full simulation");
}
