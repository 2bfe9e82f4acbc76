//! Integration tests of the reference gait (SPEC §3).
//!
//! The data-dependent part needs Winter's raw table, which is not in the repository: it is
//! looked for in `$KAFO_DATA_DIR`, then `$CARGO_MANIFEST_DIR/../shared/data` ([`data_dir`]).
//! Those tests are `#[ignore]`d with the reason (plain `cargo test` counts them as
//! ignored); the test command runs them with `--include-ignored`, and they fail when the
//! table is missing. Set `KAFO_REGENERATE_GAIT=1` to rewrite the committed
//! `coefficients.rs` from a fresh fit before comparing (same as `kafo fit-gait`), then run the tests again.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use kafo_fmu::model::gait::fit::{fit_gait_from_dir, generate_rust_source, GaitFit};
use kafo_fmu::model::gait::winter::RAW_MARKERS_FILE;
use kafo_fmu::model::gait::{FourierSeries, GaitTrajectory, COORDINATE_NAMES};

const DEG: f64 = 180.0 / PI;

fn data_dir() -> Option<PathBuf> {
    let candidates = std::env::var_os("KAFO_DATA_DIR")
        .map(PathBuf::from)
        .into_iter()
        .chain([Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data")]);
    candidates
        .into_iter()
        .find(|d| d.join(RAW_MARKERS_FILE).is_file())
}

fn committed_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("model/src/gait/coefficients.rs")
}

fn assert_series_close(name: &str, a: &FourierSeries, b: &FourierSeries, tol: f64) {
    assert_eq!(a.cos.len(), b.cos.len(), "{name}: harmonic count");
    assert_eq!(a.sin.len(), b.sin.len(), "{name}: harmonic count");
    assert!((a.mean - b.mean).abs() <= tol, "{name}: mean");
    for (x, y) in a
        .cos
        .iter()
        .zip(b.cos.iter())
        .chain(a.sin.iter().zip(b.sin.iter()))
    {
        assert!((x - y).abs() <= tol, "{name}: {x} vs {y}");
    }
}

/// The folder of Winter's raw table; fails the test when it is missing.
fn required_data_dir(test: &str) -> PathBuf {
    data_dir().unwrap_or_else(|| {
        panic!(
            "{test}: {RAW_MARKERS_FILE} not found in $KAFO_DATA_DIR or {}/../shared/data",
            env!("CARGO_MANIFEST_DIR")
        )
    })
}

/// The fit of the raw table; fails the test when the table is missing.
fn fresh_fit(test: &str) -> GaitFit {
    fit_gait_from_dir(&required_data_dir(test)).expect("fit of the raw table")
}

#[test]
#[ignore = "needs ../shared/data (Winter's raw markers) or KAFO_DATA_DIR"]
fn committed_coefficients_equal_a_fresh_fit() {
    let fit = fresh_fit("committed_coefficients_equal_a_fresh_fit");
    let src = generate_rust_source(&fit);
    if std::env::var_os("KAFO_REGENERATE_GAIT").is_some() {
        std::fs::write(committed_path(), &src).expect("write coefficients.rs");
        // The compiled constant is the old one until the next build.
        println!("regenerated coefficients.rs; rerun the tests to verify it");
        return;
    }
    let committed = std::fs::read_to_string(committed_path()).expect("read coefficients.rs");
    assert!(
        committed == src,
        "model/src/gait/coefficients.rs differs from a fresh `kafo fit-gait`; regenerate it"
    );

    let w = GaitTrajectory::winter();
    let f = &fit.trajectory;
    for ((name, a), b) in COORDINATE_NAMES.iter().zip(w.series()).zip(f.series()) {
        assert_series_close(name, a, b, 1e-12);
    }
    assert!((w.stride_duration - f.stride_duration).abs() < 1e-12);
    assert!((w.forward_speed - f.forward_speed).abs() < 1e-12);
    assert!((w.heel_contact_phase - f.heel_contact_phase).abs() < 1e-12);
    assert_eq!(w.segments, f.segments);

    // The generated file is what rustfmt would write.
    let mut child = std::process::Command::new("rustfmt")
        .args(["--edition", "2021", "--check"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .spawn()
        .expect("rustfmt runs (rustup component add rustfmt)");
    {
        use std::io::Write;
        let mut stdin = child.stdin.take().expect("rustfmt's stdin");
        stdin.write_all(src.as_bytes()).expect("pipe to rustfmt");
    }
    let status = child.wait().expect("rustfmt ran");
    assert!(status.success(), "generated source is not rustfmt-clean");
}

#[test]
#[ignore = "needs ../shared/data (Winter's raw markers) or KAFO_DATA_DIR"]
fn series_reproduce_filtered_data() {
    let fit = fresh_fit("series_reproduce_filtered_data");
    let w = GaitTrajectory::winter();
    let phase = &fit.samples.phase;
    assert_eq!(phase.len(), 69);
    for (c, series) in w.series().iter().enumerate() {
        let values = &fit.samples.values[c];
        let rms = (phase
            .iter()
            .zip(values)
            .map(|(&s, &v)| (series.value(s) - v).powi(2))
            .sum::<f64>()
            / phase.len() as f64)
            .sqrt();
        let name = COORDINATE_NAMES[c];
        if c < 2 {
            println!("{name}: RMS {:.3} mm", rms * 1e3);
            assert!(rms <= 0.5e-3, "{name}: RMS {rms} m");
        } else {
            println!("{name}: RMS {:.3} deg", rms * DEG);
            assert!(rms * DEG <= 0.5, "{name}: RMS {} deg", rms * DEG);
        }
    }
}

/// The four angles share one number of harmonics, the largest the 0.5° rule picks for any of
/// them, so that the segment angles built from them are truncations of the segment angles'
/// own data: the thigh θ_HAT + φ_hip equals the N-harmonic fit of the thigh samples, and
/// the leg θ_thigh − φ_knee that of the leg samples (the fit is linear at a common N).
#[test]
#[ignore = "needs ../shared/data (Winter's raw markers) or KAFO_DATA_DIR"]
fn angles_share_one_number_of_harmonics_so_segment_angles_are_truncations() {
    use kafo_fmu::model::gait::fit::ANGLE_TOLERANCE;
    let fit = fresh_fit("angles_share_one_number_of_harmonics");
    let n = fit.harmonics[2];
    assert_eq!(&fit.harmonics[2..], &[n; 4], "{:?}", fit.harmonics);
    // n is the largest of the angles' own N (the smallest meeting 0.5° for each).
    let own: Vec<usize> = fit.rms_by_harmonics[2..]
        .iter()
        .map(|rms| {
            rms.iter()
                .position(|&r| r <= ANGLE_TOLERANCE)
                .expect("each angle meets the tolerance")
        })
        .collect();
    assert_eq!(own.iter().max(), Some(&n), "own N {own:?}");
    // Harmonics 6, 5 for the hip-marker position; 7 for the angles (the ankle's own).
    assert_eq!(fit.harmonics, [6, 5, 7, 7, 7, 7]);

    let v = &fit.samples.values;
    let phase = &fit.samples.phase;
    let thigh: Vec<f64> = v[2].iter().zip(&v[3]).map(|(h, p)| h + p).collect();
    let leg: Vec<f64> = thigh.iter().zip(&v[4]).map(|(t, k)| t - k).collect();
    let w = GaitTrajectory::winter();
    let sum = |a: &FourierSeries, b: &FourierSeries, sign: f64| {
        FourierSeries::new(
            a.mean + sign * b.mean,
            a.cos
                .iter()
                .zip(b.cos.iter())
                .map(|(x, y)| x + sign * y)
                .collect(),
            a.sin
                .iter()
                .zip(b.sin.iter())
                .map(|(x, y)| x + sign * y)
                .collect(),
        )
        .expect("series")
    };
    let thigh_series = sum(&w.hat, &w.hip, 1.0);
    let leg_series = sum(&thigh_series, &w.knee, -1.0);
    for (name, series, samples) in [("thigh", &thigh_series, &thigh), ("leg", &leg_series, &leg)] {
        let direct = FourierSeries::fit(phase, samples, n).expect("fit");
        assert_series_close(name, series, &direct, 1e-12);
    }
}

/// Phase measured from heel contact, in [0, 1).
fn from_hc(s: f64, hc: f64) -> f64 {
    (s - hc).rem_euclid(1.0)
}

#[test]
fn spec_landmarks_on_embedded_series() {
    let w = GaitTrajectory::winter();
    let hc = w.heel_contact_phase;
    assert!((hc - 27.0 / 69.0).abs() < 1e-12);
    assert!((w.stride_duration - 69.0 / 69.9).abs() < 1e-12);

    // Independent scan on a 1e-4 phase grid.
    let grid: Vec<f64> = (0..10_000).map(|k| k as f64 / 10_000.0).collect();
    let knee = |s: f64| w.knee.value(s) * DEG;

    let knee_hc = knee(hc);
    println!("knee at heel contact {knee_hc:.2} deg");
    assert!(knee_hc.abs() < 5.0);

    // Early stance: first quarter of the stride after heel contact.
    let (load_r, load) = grid
        .iter()
        .map(|&r| (r, knee(hc + r)))
        .filter(|&(r, _)| r <= 0.25)
        .fold((0.0, f64::MIN), |b, x| if x.1 > b.1 { x } else { b });
    println!("knee loading peak {load:.2} deg at {load_r:.3} after heel contact");
    assert!((12.0..=20.0).contains(&load), "loading peak {load}");
    assert!(load_r > 0.05 && load_r < 0.25);

    let (swing_s, swing) = grid
        .iter()
        .map(|&s| (s, knee(s)))
        .fold((0.0, f64::MIN), |b, x| if x.1 > b.1 { x } else { b });
    let swing_r = from_hc(swing_s, hc);
    println!("knee swing peak {swing:.2} deg at phase {swing_s:.3} = {swing_r:.3} after HC");
    assert!((55.0..=70.0).contains(&swing), "swing peak {swing}");
    // Swing peak ≈ 70 % of the stride after heel contact (SPEC: swing ≈ 0–0.4 from toe-off).
    assert!((0.65..=0.78).contains(&swing_r), "swing peak at {swing_r}");
    assert!(
        swing_s < 0.4,
        "swing peak must lie in swing, phase {swing_s}"
    );

    let ankle_min = grid
        .iter()
        .filter(|&&s| s <= 0.1)
        .map(|&s| w.ankle.value(s) * DEG)
        .fold(f64::MAX, f64::min);
    println!("ankle minimum just after toe-off {ankle_min:.2} deg");
    assert!(ankle_min <= -15.0);

    let hip: Vec<f64> = grid.iter().map(|&s| w.hip.value(s) * DEG).collect();
    let hip_max = hip.iter().cloned().fold(f64::MIN, f64::max);
    let hip_min = hip.iter().cloned().fold(f64::MAX, f64::min);
    println!("hip flexion peak {hip_max:.2} deg, extension peak {hip_min:.2} deg");
    assert!((hip_max - 23.0).abs() <= 5.0);
    assert!((hip_min + 6.0).abs() <= 5.0);

    println!("forward speed {:.4} m/s", w.forward_speed);
    assert!((1.3..=1.55).contains(&w.forward_speed));

    // The helper in the library agrees with the independent scan.
    let l = w.landmarks();
    assert!((l.knee_swing_peak * DEG - swing).abs() < 0.01);
    assert!((l.knee_loading_peak * DEG - load).abs() < 0.01);
    assert!((l.hip_max * DEG - hip_max).abs() < 0.01);

    // Segment lengths are anatomically plausible for this subject (m).
    let sg = w.segments;
    assert!((0.25..0.5).contains(&sg.thigh) && (0.3..0.5).contains(&sg.leg));
    assert!(sg.foot.heel[0] < 0.0 && sg.foot.mt5[0] > 0.0 && sg.foot.toe[0] > sg.foot.mt5[0]);
}

#[test]
fn derivatives_match_finite_differences() {
    let w = GaitTrajectory::winter();
    let tf = w.stride_duration;
    let h = 1e-5;
    for k in 0..40 {
        let t = 0.013 + k as f64 * tf / 40.0;
        let (m, c, p) = (w.sample(t - h, tf), w.sample(t, tf), w.sample(t + h, tf));
        let (qm, qc, qp) = (m.coordinates(), c.coordinates(), p.coordinates());
        for i in 0..6 {
            let fd_v = (qp[i].q - qm[i].q) / (2.0 * h);
            let fd_a = (qp[i].dq - qm[i].dq) / (2.0 * h);
            let fd_a2 = (qp[i].q - 2.0 * qc[i].q + qm[i].q) / (h * h);
            let name = COORDINATE_NAMES[i];
            assert!(
                (fd_v - qc[i].dq).abs() < 1e-6 * (1.0 + qc[i].dq.abs()),
                "{name} velocity at t={t}: {fd_v} vs {}",
                qc[i].dq
            );
            assert!(
                (fd_a - qc[i].ddq).abs() < 1e-5 * (1.0 + qc[i].ddq.abs()),
                "{name} acceleration at t={t}: {fd_a} vs {}",
                qc[i].ddq
            );
            assert!((fd_a2 - qc[i].ddq).abs() < 1e-2 * (1.0 + qc[i].ddq.abs()));
        }
    }
}

#[test]
fn duration_scaling_and_periodicity() {
    let w = GaitTrajectory::winter();
    let tf = w.stride_duration;
    let stride = w.stride_length();
    for k in 0..25 {
        let s = k as f64 / 25.0 + 0.01;
        let a = w.sample(s * tf, tf);
        let b = w.sample(s * 2.0 * tf, 2.0 * tf);
        assert!((a.phase - b.phase).abs() < 1e-12);
        for (i, (x, y)) in a.coordinates().iter().zip(b.coordinates()).enumerate() {
            // Same phase: positions agree; ×2 duration halves velocity, quarters acceleration
            // (exact up to rounding; hip_x position also includes the progression).
            assert!((x.q - y.q).abs() < 1e-12, "{}", COORDINATE_NAMES[i]);
            assert!((x.dq - 2.0 * y.dq).abs() < 1e-12 * (1.0 + x.dq.abs()));
            assert!((x.ddq - 4.0 * y.ddq).abs() < 1e-12 * (1.0 + x.ddq.abs()));
        }
        // Mean forward velocity over a cycle is stride/duration; one cycle later everything
        // repeats except the hip x, which advances by a stride.
        let c = w.sample(s * tf + tf, tf);
        assert!((c.hip_x.q - a.hip_x.q - stride).abs() < 1e-12);
        assert!((c.knee.q - a.knee.q).abs() < 1e-12);
        assert!((c.hip_x.dq - a.hip_x.dq).abs() < 1e-9);
    }
    // Average hip x velocity over a cycle is the forward speed.
    let n = 1000;
    let mean_v = (0..n)
        .map(|k| w.sample(k as f64 * tf / n as f64, tf).hip_x.dq)
        .sum::<f64>()
        / n as f64;
    assert!((mean_v - w.forward_speed).abs() < 1e-9);
    // Negative times wrap into [0, 1).
    let neg = w.sample(-0.25 * tf, tf);
    assert!((neg.phase - 0.75).abs() < 1e-12);
    assert!(GaitTrajectory::check_duration(0.0).is_err());
    assert!(GaitTrajectory::check_duration(1.0).is_ok());
}

/// The knee marker (lateral femoral epicondyle) is a point of the thigh, so in the leg frame
/// (ankle → fibula-head line) it moves with knee flexion — not marker noise: over the
/// stride the ankle → knee-marker distance spans 0.3915–0.4252 m and its angle from the leg
/// line −2.1° … +6.9°, correlated 0.987 with the knee angle. The leg chain's rigid vector
/// (its mean) therefore puts the ankle 2.1 cm RMS off its marker in x, up to 2.2 cm ahead
/// of it in mid-to-late stance (frames 49–61), where the knee and hip moments carry the
/// error (tests/inverse_dynamics.rs `joint_moments_with_winters_forces_and_his_ankle_moment`);
/// a planar hinge fixed in both segments, fitted by linear least squares, reproduces the
/// ankle to 3.5 mm RMS per coordinate. (A diagnostic: the model keeps the rigid vector, see
/// `model/src/gait/knee_marker.rs`.)
#[test]
#[ignore = "needs ../shared/data (Winter's raw markers) or KAFO_DATA_DIR"]
fn knee_marker_moves_in_the_leg_frame_with_knee_flexion() {
    use kafo_fmu::model::gait::knee_marker::knee_marker_check;
    let test = "knee_marker_moves_in_the_leg_frame_with_knee_flexion";
    let dir = required_data_dir(test);
    let text = std::fs::read_to_string(dir.join(RAW_MARKERS_FILE)).expect("read markers");
    let c = knee_marker_check(&text).expect("check");
    let (deg_lo, deg_hi) = (c.offset_range.0.to_degrees(), c.offset_range.1.to_degrees());
    println!(
        "ankle → knee marker: {:.4} … {:.4} m, {deg_lo:.2}° … {deg_hi:.2}° from the leg line \
         (correlation with the knee angle {:.4}); rigid-vector ankle error RMS x {:.4} m, \
         y {:.4} m; hinge residual {:.4} m RMS at c_T {:?}, c_L {:?}",
        c.length_range.0,
        c.length_range.1,
        c.offset_knee_correlation,
        c.rigid_rms[0],
        c.rigid_rms[1],
        c.hinge_rms,
        c.hinge_in_thigh,
        c.hinge_in_leg
    );
    assert!((c.length_range.0 - 0.3915).abs() < 5e-4 && (c.length_range.1 - 0.4252).abs() < 5e-4);
    assert!((deg_lo + 2.10).abs() < 0.05 && (deg_hi - 6.89).abs() < 0.05);
    assert!((c.offset_knee_correlation - 0.987).abs() < 0.001);
    assert!((c.rigid_rms[0] - 0.0209).abs() < 2e-4, "{:?}", c.rigid_rms);
    let mid_late = c.rigid_error[48..=60]
        .iter()
        .map(|e| e[0])
        .fold(f64::INFINITY, f64::min);
    assert!(
        mid_late > 0.016,
        "frames 49–61: the chain's ankle at least 1.6 cm ahead"
    );
    let worst = c.rigid_error[48..=60]
        .iter()
        .map(|e| e[0])
        .fold(0.0, f64::max);
    assert!((worst - 0.0216).abs() < 2e-4, "{worst}");
    assert!((c.hinge_rms - 0.0035).abs() < 2e-4, "{}", c.hinge_rms);
    // The hinge lies on the leg line between the fibula-head marker (0.33 m from the ankle)
    // and the knee marker (0.39–0.43 m).
    assert!(
        c.hinge_in_leg[0] > 0.33 && c.hinge_in_leg[0] < 0.39,
        "{:?}",
        c.hinge_in_leg
    );
}
