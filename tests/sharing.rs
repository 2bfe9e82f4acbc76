//! Load-sharing QP: feasibility, agreement of the two solvers, KKT
//! certificates, exactness of the reserve formulation, continuity.
#![allow(clippy::needless_range_loop)]

use kafo_fmu::model::sharing::{
    clarabel_solver::ClarabelSolver, kkt, structured::StructuredSolver, LoadSharer, ScaledProblem,
    SharingProblem, SharingSolution, SharingStatus, SharingWeights, SolverChoice, SolverKind,
    MOMENT_ARMS,
};

mod common;

use common::sharing_frames::{empty_frame, smooth_frame, F_MAX, P_AIS_C};

/// SplitMix64: small deterministic PRNG.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Feasible,
    Mixed,
    Infeasible,
}

fn random_frame(rng: &mut Rng, kind: Kind) -> SharingProblem {
    let mut f = empty_frame();
    let weak = rng.chance(0.5);
    for j in 0..8 {
        let p = if weak { P_AIS_C[j] } else { 1.0 };
        f.max_force[j] = if rng.chance(0.15) {
            0.0
        } else {
            F_MAX[j] * p * rng.range(0.05, 1.0)
        };
        f.fibre_velocity[j] = if rng.chance(0.15) {
            0.0
        } else {
            rng.range(-1.0, 1.0)
        };
    }
    for k in 0..3 {
        f.joint_velocity[k] = if rng.chance(0.15) {
            0.0
        } else {
            rng.range(-7.0, 7.0)
        };
        if rng.chance(0.1) {
            f.orthosis_max_torque[k] = 0.0;
        }
    }
    match kind {
        Kind::Feasible => {
            // T inside the zonotope: generated from a point of the box.
            let mut a = [0.0; 8];
            for aj in a.iter_mut() {
                *aj = if rng.chance(0.3) { 0.0 } else { rng.unit() };
            }
            for k in 0..3 {
                let o = rng.range(-1.0, 1.0);
                let mut t = o * f.orthosis_max_torque[k];
                for j in 0..8 {
                    t += MOMENT_ARMS[k][j] * f.max_force[j] * a[j];
                }
                f.torque[k] = t;
            }
        }
        Kind::Mixed => {
            for k in 0..3 {
                f.torque[k] = rng.range(-150.0, 150.0);
            }
        }
        Kind::Infeasible => {
            for k in 0..3 {
                f.torque[k] = rng.range(-600.0, 600.0);
            }
        }
    }
    f
}

fn equality_error(f: &SharingProblem, s: &SharingSolution) -> f64 {
    let mut e = 0.0f64;
    for k in 0..3 {
        let mut t = s.orthosis_torque[k] + s.reserve[k];
        for j in 0..8 {
            t += MOMENT_ARMS[k][j] * f.max_force[j] * s.activation[j];
        }
        e = e.max((t - f.torque[k]).abs());
    }
    e
}

fn bound_error(s: &SharingSolution) -> f64 {
    let mut e = 0.0f64;
    for &a in &s.activation {
        e = e.max(-a).max(a - 1.0);
    }
    for &o in &s.orthosis {
        e = e.max(-1.0 - o).max(o - 1.0);
    }
    e
}

fn sharer(choice: SolverChoice) -> LoadSharer {
    LoadSharer::new(SharingWeights::default(), choice).unwrap_or_else(|e| panic!("{e}"))
}

fn solve(sh: &mut LoadSharer, f: &SharingProblem) -> SharingSolution {
    sh.solve(f).unwrap_or_else(|e| panic!("{e}"))
}

/// 500 random frames of `kind` from seed `seed`, each changed by `adjust` (which may draw
/// from the same generator), solved with `choice`; `check` gets each frame and solution.
fn solve_500_random_frames(
    choice: SolverChoice,
    seed: u64,
    kind: Kind,
    mut adjust: impl FnMut(&mut SharingProblem, &mut Rng),
    mut check: impl FnMut(&SharingProblem, &SharingSolution),
) {
    let mut sh = sharer(choice);
    let mut rng = Rng(seed);
    for _ in 0..500 {
        let mut f = random_frame(&mut rng, kind);
        adjust(&mut f, &mut rng);
        check(&f, &solve(&mut sh, &f));
    }
}

#[test]
fn feasible_frames_meet_the_torques_within_bounds() {
    for choice in [SolverChoice::Structured, SolverChoice::Clarabel] {
        let mut sh = sharer(choice);
        let mut rng = Rng(1);
        for _ in 0..2000 {
            let f = random_frame(&mut rng, Kind::Feasible);
            let s = solve(&mut sh, &f);
            assert!(equality_error(&f, &s) <= 1e-6, "{choice:?}");
            assert!(bound_error(&s) <= 1e-9, "{choice:?}");
            assert!(s.residual <= 1e-6, "{choice:?}: residual {}", s.residual);
            if choice == SolverChoice::Structured {
                assert_eq!(s.status, SharingStatus::Solved);
            }
        }
        if choice == SolverChoice::Structured {
            assert_eq!(sh.fallbacks(), 0);
        }
    }
}

#[test]
fn solvers_agree_on_random_frames() {
    // Through the public block: feasible frames, strict 1e-7 agreement.
    let mut st = sharer(SolverChoice::Structured);
    let mut cl = sharer(SolverChoice::Clarabel);
    let mut rng = Rng(2);
    for n in 0..3000 {
        let f = random_frame(&mut rng, Kind::Feasible);
        let a = solve(&mut st, &f);
        let b = solve(&mut cl, &f);
        assert_eq!(
            (a.solver, b.solver),
            (SolverKind::Structured, SolverKind::Clarabel)
        );
        let d = max_diff(&a, &b);
        assert!(d <= 1e-7, "feasible frame {n}: difference {d:e}");
    }
    assert_eq!(st.fallbacks(), 0, "structured solver fell back");
}

fn max_diff(a: &SharingSolution, b: &SharingSolution) -> f64 {
    let mut worst = 0.0f64;
    for j in 0..8 {
        worst = worst.max((a.activation[j] - b.activation[j]).abs());
    }
    for k in 0..3 {
        worst = worst.max((a.orthosis[k] - b.orthosis[k]).abs());
    }
    worst
}

/// Largest difference in a, o (relative) and reserves (N·m).
fn max_diff_with_reserves(a: &SharingSolution, b: &SharingSolution) -> f64 {
    let mut worst = max_diff(a, b);
    for k in 0..3 {
        worst = worst.max((a.reserve[k] - b.reserve[k]).abs());
    }
    worst
}

/// Every frame, strictly: both solvers within 1e-7 in a, o and reserves.
fn assert_agreement(frames: impl Iterator<Item = SharingProblem>, what: &str) -> (usize, f64) {
    let mut st = sharer(SolverChoice::Structured);
    let mut cl = sharer(SolverChoice::Clarabel);
    let (mut n, mut worst) = (0, 0.0f64);
    for f in frames {
        let a = solve(&mut st, &f);
        let b = solve(&mut cl, &f);
        assert_eq!(
            (a.solver, b.solver),
            (SolverKind::Structured, SolverKind::Clarabel)
        );
        assert!(bound_error(&a) <= 1e-9 && bound_error(&b) <= 1e-9);
        assert!(equality_error(&f, &a) <= 1e-6 && equality_error(&f, &b) <= 1e-6);
        assert_eq!(a.status, b.status, "{what} frame {n}");
        let d = max_diff_with_reserves(&a, &b);
        assert!(d <= 1e-7, "{what} frame {n}: difference {d:e}");
        worst = worst.max(d);
        n += 1;
    }
    assert_eq!(st.fallbacks(), 0, "structured solver fell back");
    println!("{what}: {n} frames, largest difference {worst:e}");
    (n, worst)
}

#[test]
fn solvers_agree_with_reserves_active() {
    // Mixed and infeasible demand: reserves carry up to hundreds of N·m and
    // the multipliers reach the reserve penalty w1. Strict: every frame.
    let mut rng = Rng(12);
    let frames =
        (0..6000).map(move |n| random_frame(&mut rng, [Kind::Mixed, Kind::Infeasible][n % 2]));
    assert_agreement(frames, "reserve-active");
}

#[test]
fn solvers_agree_on_degenerate_frames() {
    // Zero maximum forces, zero joint and fibre velocities (the Hessian is
    // then only the regularization), over feasible, mixed and infeasible demand.
    let mut rng = Rng(13);
    let frames = (0..6000).map(move |n| {
        let mut f = random_frame(
            &mut rng,
            [Kind::Feasible, Kind::Mixed, Kind::Infeasible][n % 3],
        );
        f.joint_velocity = [0.0; 3];
        for j in 0..8 {
            if rng.chance(0.3) {
                f.max_force[j] = 0.0;
            }
            if rng.chance(0.5) {
                f.fibre_velocity[j] = 0.0;
            }
        }
        f
    });
    assert_agreement(frames, "degenerate");
}

#[test]
fn kkt_checker_certifies_both_solvers() {
    let w = SharingWeights::default();
    let s = StructuredSolver::default();
    let p0 = ScaledProblem::new(&random_frame(&mut Rng(9), Kind::Mixed), &w)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut c = ClarabelSolver::new(&p0).unwrap_or_else(|e| panic!("{e}"));
    let mut rng = Rng(3);
    let (mut worst_s, mut worst_c) = (0.0f64, 0.0f64);
    for n in 0..3000 {
        let kind = [Kind::Feasible, Kind::Mixed, Kind::Infeasible][n % 3];
        let f = random_frame(&mut rng, kind);
        let p = ScaledProblem::new(&f, &w).unwrap_or_else(|e| panic!("{e}"));
        let a = s.solve(&p, None).unwrap_or_else(|e| panic!("{e}"));
        // The solver's multipliers are used only in directions of λ that the
        // primal point leaves undetermined (rank < 3: e.g. a joint whose
        // variables are all at bounds); elsewhere λ is recovered afresh.
        let cert = kkt::check(&p, &a.x, &a.r, Some(a.lambda), 1e-12);
        worst_s = worst_s.max(cert.max_violation);
        let b = c.solve(&p).unwrap_or_else(|e| panic!("{e}"));
        let cert = kkt::check(&p, &b.x, &b.r, Some(b.lambda), 1e-7);
        worst_c = worst_c.max(cert.max_violation);
    }
    assert!(worst_s <= 1e-9, "structured {worst_s:e}");
    assert!(worst_c <= 1e-5, "clarabel {worst_c:e}");
}

#[test]
fn no_orthosis_torque_without_orthosis() {
    solve_500_random_frames(
        SolverChoice::Structured,
        4,
        Kind::Mixed,
        |f, _| {
            f.max_force = F_MAX; // p = 1
            f.orthosis_max_torque = [0.0; 3];
        },
        |f, s| {
            assert_eq!(s.orthosis_torque, [0.0; 3]);
            assert!(equality_error(f, s) <= 1e-6);
        },
    );
}

#[test]
fn denervated_muscles_leave_everything_to_orthosis_and_reserve() {
    for choice in [SolverChoice::Structured, SolverChoice::Clarabel] {
        let tol = if choice == SolverChoice::Structured {
            1e-12
        } else {
            1e-6
        };
        let denervate = |f: &mut SharingProblem, rng: &mut Rng| {
            f.max_force = [0.0; 8];
            f.orthosis_max_torque = [rng.range(0.0, 150.0), 100.0, rng.range(50.0, 100.0)];
            if rng.chance(0.2) {
                f.torque[1] = rng.range(-99.0, 99.0);
            }
        };
        solve_500_random_frames(choice, 5, Kind::Infeasible, denervate, |f, s| {
            assert_eq!(s.activation, [0.0; 8]);
            for k in 0..3 {
                let tk = f.torque[k];
                let tmax = f.orthosis_max_torque[k];
                let carried = tk.clamp(-tmax, tmax);
                assert!((s.orthosis_torque[k] - carried).abs() <= tol * 100.0);
                assert!(
                    (s.reserve[k] - (tk - carried)).abs() <= tol * 100.0,
                    "{choice:?}"
                );
            }
            let expect = (0..3)
                .map(|k| {
                    let t = f.torque[k];
                    let m = f.orthosis_max_torque[k];
                    (t - t.clamp(-m, m)).powi(2)
                })
                .sum::<f64>()
                .sqrt();
            assert!((s.residual - expect).abs() <= tol * 100.0);
        });
    }
}

#[test]
fn reserve_is_exactly_zero_inside_the_orthosis_range() {
    let within_orthosis = |f: &mut SharingProblem, rng: &mut Rng| {
        f.max_force = [0.0; 8];
        f.orthosis_max_torque = [100.0; 3];
        for k in 0..3 {
            f.torque[k] = rng.range(-100.0, 100.0);
        }
    };
    solve_500_random_frames(
        SolverChoice::Structured,
        6,
        Kind::Mixed,
        within_orthosis,
        |f, s| {
            assert_eq!(s.reserve, [0.0; 3]);
            assert_eq!(s.status, SharingStatus::Solved);
            for k in 0..3 {
                assert!((s.orthosis_torque[k] - f.torque[k]).abs() <= 1e-12);
            }
        },
    );
}

fn max_step(n: usize) -> (f64, usize) {
    let mut sh = sharer(SolverChoice::Structured);
    let mut prev: Option<SharingSolution> = None;
    let mut worst = 0.0f64;
    let mut with_reserve = 0;
    for i in 0..=n {
        let s = solve(
            &mut sh,
            &smooth_frame(i as f64 / n as f64, &P_AIS_C, [160.0, 30.0]),
        );
        if s.status == SharingStatus::ReserveActive {
            with_reserve += 1;
        }
        if let Some(p) = prev {
            for j in 0..8 {
                worst = worst.max((s.activation[j] - p.activation[j]).abs());
            }
            for k in 0..3 {
                worst = worst.max((s.orthosis[k] - p.orthosis[k]).abs());
                worst = worst.max((s.reserve[k] - p.reserve[k]).abs() / 100.0);
            }
        }
        prev = Some(s);
    }
    (worst, with_reserve)
}

#[test]
fn slowly_varying_inputs_give_slowly_varying_solutions() {
    let (coarse, reserve_frames) = max_step(4000);
    let (fine, _) = max_step(8000);
    let (finer, _) = max_step(16000);
    println!(
        "largest change per step: {coarse:e} (4000 steps), {fine:e} (8000), {finer:e} (16000)"
    );
    assert!(
        reserve_frames > 0,
        "test cycle should visit infeasible demand"
    );
    // Lipschitz: no jumps, and halving the step halves the largest change.
    // (The velocity floors make a muscle passing through v = 0 steep but
    // Lipschitz: about 0.045 per 1/4000 of the cycle here.)
    assert!(coarse < 0.1, "largest step change {coarse}");
    assert!(fine < 0.6 * coarse, "coarse {coarse}, fine {fine}");
    assert!(finer < 0.6 * fine, "fine {fine}, finer {finer}");
}

#[test]
fn invalid_input_is_an_error_not_a_panic() {
    let mut sh = sharer(SolverChoice::Structured);
    let mut f = random_frame(&mut Rng(7), Kind::Mixed);
    f.torque[0] = f64::NAN;
    assert!(sh.solve(&f).is_err());
    let mut f = random_frame(&mut Rng(7), Kind::Mixed);
    f.max_force[2] = -1.0;
    assert!(sh.solve(&f).is_err());
    let w = SharingWeights {
        muscle: 0.0,
        orthosis: 0.0,
        ..SharingWeights::default()
    };
    assert!(LoadSharer::new(w, SolverChoice::Structured).is_err());
}
