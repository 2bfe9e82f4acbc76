//! Hill-type muscles of the eight groups (SPEC §5) and the maximum-force histories of the
//! load sharing (SPEC §6 step 1). One file per relation:
//!
//! | SPEC item | file |
//! |---|---|
//! | parameter table, ε0, A_r, B_r | [`params`] |
//! | tendon f_se | [`tendon`] |
//! | force–length f_iso | [`force_length`] |
//! | force–velocity and its inverse | [`force_velocity`] |
//! | path l_mt = L0 − Σ d_k φ_k, moment arms d | [`path`] |
//! | contraction dynamics dl_ce/dt = v_ce | [`contraction`] |
//! | f*_j(t), v_ce,j(t) (§6 step 1) | [`max_force`] |

/// The muscle model as the shipped documentation states it.
pub const EQUATIONS: &str = "\
muscle path      l_mt,j = L0_j - sum_k d_kj theta_k      (moment of F_j at joint k: d_kj F_j)
tendon           f_se = k_t (l_se - l_ts)^2 for l_se > l_ts, else 0;  k_t = F_max / (eps0 l_ts)^2
force-length     f_iso = exp(-((l_ce/l_opt - 1)/width)^2)
force-velocity   van Soest & Bobbert (1993), A_r = 0.41, B_r = muscle.b_r (5.2 /s),
                 f_ac = min(1, 3.33 a); eccentric: hyperbola with twice the slope at v = 0,
                 asymptote 1.5 a f_iso
contraction      dl_ce/dt = v_ce(a = p_j, l_mt, l_ce),  f*_j = f_se(l_mt - l_ce)
                 (TR-BDF2 on a 1 ms grid aligned to absolute time; p_j = patient.weakness[j])
";

pub mod contraction;
pub mod force_length;
pub mod force_velocity;
pub mod max_force;
pub mod params;
pub mod path;
pub mod tendon;
