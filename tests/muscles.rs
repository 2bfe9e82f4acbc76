//! Integration tests of the SPEC §5 muscle model and the SPEC §6 step 1 max-force tracker.

use kafo_fmu::model::muscle::force_velocity::ForceVelocity;
use kafo_fmu::model::muscle::max_force::MaxForceTracker;
use kafo_fmu::model::muscle::params::{
    HillParams, MuscleSet, AIS_C_WEAKNESS, B_R_PAPER, MUSCLE_COUNT,
};
use std::f64::consts::PI;

/// Gait-like sinusoids at 1 Hz: hip 20° ± 15°, knee 30° ± 30°, ankle 0 ± 15° (rad).
fn gait_like(t: f64) -> [f64; 3] {
    let w = 2.0 * PI * t;
    [
        (20.0 + 15.0 * w.sin()).to_radians(),
        (30.0 - 30.0 * w.cos()).to_radians(),
        (15.0 * (w + PI / 3.0).sin()).to_radians(),
    ]
}

type History = Vec<[f64; MUSCLE_COUNT]>;

/// f* and v_ce sampled every `sample` seconds, stepping the tracker with `dt`.
fn histories(
    tracker: &mut MaxForceTracker,
    dt: f64,
    sample: f64,
    t_final: f64,
) -> (History, History) {
    let steps = (t_final / dt).round() as usize;
    let per_sample = (sample / dt).round() as usize;
    let mut forces = vec![tracker.max_force()];
    let mut velocities = vec![tracker.fiber_velocity()];
    for n in 0..steps {
        tracker.advance(n as f64 * dt, dt, &gait_like);
        if (n + 1) % per_sample == 0 {
            forces.push(tracker.max_force());
            velocities.push(tracker.fiber_velocity());
        }
    }
    (forces, velocities)
}

/// f* history (see [`histories`]).
fn history(tracker: &mut MaxForceTracker, dt: f64, sample: f64, t_final: f64) -> History {
    histories(tracker, dt, sample, t_final).0
}

/// Per muscle: max |a − b| over the history divided by the peak |b|.
fn peak_relative_difference(a: &[[f64; MUSCLE_COUNT]], b: &[[f64; MUSCLE_COUNT]]) -> [f64; 8] {
    let mut out = [0.0; MUSCLE_COUNT];
    for (j, o) in out.iter_mut().enumerate() {
        let peak = b.iter().map(|f| f[j].abs()).fold(0.0, f64::max);
        let diff = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x[j] - y[j]).abs())
            .fold(0.0, f64::max);
        *o = if peak > 0.0 { diff / peak } else { diff };
    }
    out
}

fn max_of(x: [f64; 8]) -> f64 {
    x.into_iter().fold(0.0, f64::max)
}

fn tracker(weakness: [f64; 8]) -> MaxForceTracker {
    MaxForceTracker::new(&MuscleSet::gait2d(), weakness, gait_like(0.0))
}

/// With the paper's B_r = 0.52 the muscles cannot follow the motion and tendons go slack:
/// a harder case for the integrator.
fn paper_b_r_tracker(weakness: [f64; 8]) -> MaxForceTracker {
    let mut set = MuscleSet::gait2d();
    set.hill.b_r = B_R_PAPER;
    MaxForceTracker::new(&set, weakness, gait_like(0.0))
}

#[test]
fn isometric_equilibrium_stays_put() {
    for weakness in [[1.0; 8], AIS_C_WEAKNESS] {
        let mut t = tracker(weakness);
        let f0 = t.max_force();
        let still = |_: f64| gait_like(0.0);
        for n in 0..500 {
            t.advance(n as f64 * 2e-3, 2e-3, &still);
        }
        for (j, (f, v)) in t.max_force().iter().zip(t.fiber_velocity()).enumerate() {
            assert!(v.abs() < 1e-9, "v_ce {j}");
            assert!((f - f0[j]).abs() < 1e-9 * (1.0 + f0[j]), "F {j}");
        }
        assert!(f0.iter().all(|f| *f > 0.0));
    }
}

#[test]
fn force_velocity_shape() {
    let fv = ForceVelocity::new(&HillParams::default());
    for (a, f_iso) in [(1.0, 1.0), (0.2, 0.7), (0.05, 0.4)] {
        // Continuity and slope ratio at v = 0.
        let h = 1e-7;
        let f0 = fv.force(a, f_iso, 0.0);
        assert!((f0 - a * f_iso).abs() < 1e-15);
        assert!((fv.force(a, f_iso, -1e-14) - f0).abs() < 1e-12);
        assert!((fv.force(a, f_iso, 1e-14) - f0).abs() < 1e-12);
        let concentric = (f0 - fv.force(a, f_iso, -h)) / h;
        let eccentric = (fv.force(a, f_iso, h) - f0) / h;
        let ratio = eccentric / concentric;
        assert!((ratio - 2.0).abs() < 1e-4, "slope ratio {ratio}");
        // Eccentric asymptote.
        let far = fv.force(a, f_iso, 1e9);
        assert!((far - 1.5 * a * f_iso).abs() < 1e-6, "asymptote {far}");
        // Inverse on both branches.
        let v_max = fv.max_shortening_velocity(a, f_iso);
        for i in 0..=200 {
            let v = -v_max + (i as f64) * (v_max + 20.0) / 200.0;
            let f = fv.force(a, f_iso, v);
            let back = fv.velocity(a, f_iso, f);
            assert!((back - v).abs() < 1e-8 * (1.0 + v.abs()), "v {v} -> {back}");
        }
    }
}

#[test]
fn max_force_is_step_size_independent() {
    let t_final = 2.0;
    let makers: [fn([f64; 8]) -> MaxForceTracker; 2] = [tracker, paper_b_r_tracker];
    for make in makers {
        for weakness in [[1.0; 8], AIS_C_WEAKNESS] {
            for (fine, coarse) in [(1e-3, 4e-3), (5e-3, 20e-3)] {
                let a = history(&mut make(weakness), fine, 0.02, t_final);
                let b = history(&mut make(weakness), coarse, 0.02, t_final);
                let d = max_of(peak_relative_difference(&b, &a));
                eprintln!("aligned {fine} vs {coarse}: {d:.2e}");
                // Same substeps, so equal to rounding: measured ≤ 2.5e-12 (module docs:
                // ≤ 4e-10).
                assert!(d < 1e-11, "{fine} vs {coarse}: {d}");
            }
            // Steps that do not fall on the internal grid.
            let a = history(&mut make(weakness), 1.3e-3, 5.2e-3, 2.08);
            let b = history(&mut make(weakness), 5.2e-3, 5.2e-3, 2.08);
            let d = max_of(peak_relative_difference(&b, &a));
            eprintln!("non-aligned 1.3 ms vs 5.2 ms: {d:.2e}");
            // The local error of the split substeps: measured ≤ 4.7e-5 (module docs: 5e-5).
            assert!(d < 1e-4, "non-aligned: {d}");
        }
    }
}

#[test]
fn max_force_accuracy_against_fine_reference() {
    let makers: [fn([f64; 8]) -> MaxForceTracker; 2] = [tracker, paper_b_r_tracker];
    for (make, weakness) in makers
        .into_iter()
        .flat_map(|m| [(m, [1.0; 8]), (m, AIS_C_WEAKNESS)])
    {
        let mut fine = make(weakness).with_max_substep(1e-5);
        let reference = histories(&mut fine, 1e-3, 0.02, 2.0);
        let default = histories(&mut make(weakness), 20e-3, 0.02, 2.0);
        let force_err = max_of(peak_relative_difference(&default.0, &reference.0));
        let velocity_err = max_of(peak_relative_difference(&default.1, &reference.1));
        eprintln!("error vs 10 µs reference: f* {force_err:.1e}, v_ce {velocity_err:.1e}");
        // Measured: f* ≤ 6.6e-5, v_ce ≤ 1.3e-3 (module docs: 7e-5, 1.3e-3).
        assert!(force_err < 2e-4, "f* error {force_err:e}");
        assert!(velocity_err < 3e-3, "v_ce error {velocity_err:e}");
    }
}

#[test]
fn denervated_muscle_gives_zero_force_without_nan() {
    let mut weakness = AIS_C_WEAKNESS;
    weakness[4] = 0.0;
    weakness[1] = f64::NAN;
    let mut t = tracker(weakness);
    for n in 0..1000 {
        t.advance(n as f64 * 2e-3, 2e-3, &gait_like);
        let finite = |x: [f64; MUSCLE_COUNT]| x.iter().all(|v| v.is_finite());
        assert!(finite(t.max_force()) && finite(t.fiber_velocity()));
        assert_eq!(t.max_force()[4], 0.0);
        assert_eq!(t.max_force()[1], 0.0);
    }
    // Continuity: a tiny activation behaves like the a → 0 limit.
    let mut tiny = AIS_C_WEAKNESS;
    tiny[4] = 1e-7;
    let mut t2 = tracker(tiny);
    for n in 0..1000 {
        t2.advance(n as f64 * 2e-3, 2e-3, &gait_like);
    }
    assert!(t2.max_force()[4] < 1e-6 * 7000.0);
    assert!((t2.state()[4] - t.state()[4]).abs() < 1e-4);
}

#[test]
fn state_round_trip_reproduces_the_future() {
    let mut t = tracker(AIS_C_WEAKNESS);
    for n in 0..100 {
        t.advance(n as f64 * 5e-3, 5e-3, &gait_like);
    }
    let saved = t.state();
    let mut copy = tracker(AIS_C_WEAKNESS);
    copy.set_state(saved, gait_like(0.5));
    assert_eq!(copy.max_force(), t.max_force());
    for n in 100..200 {
        t.advance(n as f64 * 5e-3, 5e-3, &gait_like);
        copy.advance(n as f64 * 5e-3, 5e-3, &gait_like);
    }
    assert_eq!(copy.state(), t.state());
}

// ---- Passive joint moments (SPEC §5) ----

use kafo_fmu::model::passive::PassiveMoments;

fn passive_deg(hip: f64, knee: f64, ankle: f64) -> [f64; 3] {
    PassiveMoments::default().moments([hip, knee, ankle].map(f64::to_radians), [0.0; 3])
}

#[test]
fn passive_moments_are_small_near_rest() {
    // Around the formula's rest posture (hip ≈ 37°, knee ≈ 16°, ankle ≈ −15°) and a relaxed
    // standing-to-sitting neighbourhood: a few N·m.
    for hip in [20.0, 30.0, 40.0] {
        for knee in [10.0, 20.0, 30.0] {
            for ankle in [-15.0, -10.0, -5.0] {
                let m = passive_deg(hip, knee, ankle);
                assert!(
                    m.iter().all(|x| x.abs() < 6.0),
                    "{hip} {knee} {ankle}: {m:?}"
                );
            }
        }
    }
}

/// |M| grows steeply toward a limit and has the sign that pushes back.
fn assert_stop(joint: usize, at: impl Fn(f64) -> [f64; 3], towards: [f64; 3], sign: f64) {
    let m: Vec<f64> = towards.iter().map(|x| at(*x)[joint]).collect();
    assert!(
        m.iter().all(|x| x * sign > 0.0),
        "joint {joint} sign: {m:?}"
    );
    let (m0, m1, m2) = (m[0].abs(), m[1].abs(), m[2].abs());
    assert!(
        m2 - m1 > m1 - m0 && m2 > 15.0,
        "joint {joint} not steep: {m:?}"
    );
}

#[test]
fn passive_moments_push_back_at_range_limits() {
    // Hip extension (knee 10°): flexor moment; hip flexion (knee 10°): extensor moment.
    assert_stop(0, |h| passive_deg(h, 10.0, 0.0), [-10.0, -20.0, -30.0], 1.0);
    assert_stop(0, |h| passive_deg(h, 10.0, 0.0), [70.0, 85.0, 100.0], -1.0);
    // Knee hyperextension: flexor moment; deep flexion (hip 20°): extensor moment.
    assert_stop(1, |k| passive_deg(20.0, k, 0.0), [0.0, -5.0, -10.0], 1.0);
    assert_stop(
        1,
        |k| passive_deg(20.0, k, 0.0),
        [110.0, 125.0, 140.0],
        -1.0,
    );
    // Ankle dorsiflexion: plantarflexor moment; plantarflexion: dorsiflexor moment.
    assert_stop(2, |a| passive_deg(20.0, 20.0, a), [10.0, 20.0, 30.0], -1.0);
    assert_stop(
        2,
        |a| passive_deg(20.0, 20.0, a),
        [-45.0, -52.0, -60.0],
        1.0,
    );
}

#[test]
fn passive_damping_opposes_velocity_and_scale_multiplies() {
    let angles = [0.3, 0.4, -0.1];
    let p = PassiveMoments::default();
    let still = p.moments(angles, [0.0; 3]);
    let moving = p.moments(angles, [2.0, -3.0, 1.0]);
    for (k, v) in [2.0, -3.0, 1.0].iter().enumerate() {
        assert!((moving[k] - still[k]) * v < 0.0, "joint {k}");
        assert!((moving[k] - still[k] + p.damping[k] * v).abs() < 1e-12);
    }
    let doubled = PassiveMoments { scale: 2.0, ..p };
    let m2 = doubled.moments(angles, [2.0, -3.0, 1.0]);
    for k in 0..3 {
        assert!((m2[k] - 2.0 * moving[k]).abs() < 1e-12);
    }
}
