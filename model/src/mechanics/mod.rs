//! Human mechanics (SPEC §4): Winter's segment parameters, forward kinematics of the
//! 7-segment planar model (the paper's 12-body model reduced to HAT plus thigh, leg and
//! foot per side), ground-reaction estimation from whole-body kinematics, and net joint
//! torques of the right leg by planar Newton–Euler, distal to proximal.
//!
//! Conventions (SPEC §2): X forward, Y up, viewed from the right, moments CCW (+Z)
//! positive; joint angles hip flexion +, knee flexion +, ankle dorsiflexion +; joint
//! torques positive in the positive-angle direction; order (hip, knee, ankle).
//!
//! | SPEC §4 equation | file |
//! |---|---|
//! | segment masses, CoM, radii of gyration (Table 4.1) | [`segments`] |
//! | the patient's height and segment lengths → geometry, hip path, muscle scale | [`body_dimensions`] |
//! | segment angles, joint and CoM positions, velocities, accelerations | [`kinematics`] |
//! | vertical force Σ mᵢ(aᵢ,y + g), double-support split, CoP, horizontal force toward an impulse-balanced point by the CoM (inverted pendulum) | [`ground_reaction`] |
//! | Newton–Euler foot → leg → thigh, net joint torques | [`inverse_dynamics`] |
//! | Winter's published moments (Table A.5) and the comparison with them (feature `diagnostics`) | `winter_reference` |

/// The inverse dynamics as the shipped documentation states them.
pub const EQUATIONS: &str = "\
segments         7-segment planar model (HAT; thigh, leg, foot per side), Winter Table 4.1,
                 body mass patient.body_mass; the left leg is the right one half a stride later
body             each length = patient.<length> if > 0, else the trial's setting, else
                 Winter's x H/H_W; H = patient.height, else the trial's, else H_W = 1.4875 m
                 ((thigh + leg)/(0.245 + 0.246), Winter Fig. 4.1); Winter's hip path and stride
                 scale with the hip height above the sole; muscles: L0, l_ts, l_ce,opt and d
                 x (thigh + leg)/(thigh_W + leg_W), F_max kept
kinematics       q = (hip x - v t, hip y, HAT, hip, knee, ankle) from the Fourier series;
                 the right knee is the actual (orthosis) knee theta_k, theta_k', theta_k''
ground reaction  F_y = sum_i m_i (a_i,y + g), split between the feet by a quintic smoothstep
                 in double support; CoP by foot roll (heel -> toe markers over stance);
                 F_x from the CoP towards the whole-body centre of mass shifted by
                 -2.64 cm (inverted pendulum; zero net horizontal impulse per stride);
                 a user trial's measured grf_x, grf_y, cop_x replace the right foot's in stance
net torques      planar Newton-Euler foot -> leg -> thigh: T_hip = M_hip, T_knee = -M_knee,
                 T_ankle = M_ankle (SPEC 2 signs: flexor / dorsiflexor positive)
";

pub mod body_dimensions;
pub mod ground_reaction;
pub mod inverse_dynamics;
pub mod kinematics;
pub mod measured_grf;
pub mod segments;
#[cfg(any(test, feature = "diagnostics"))]
pub mod winter_reference;

pub use body_dimensions::{effective_geometry, BodyDimensions, EffectiveBody};
pub use ground_reaction::{GroundReaction, GroundReactionEstimate, HorizontalModel};
pub use inverse_dynamics::{inverse_dynamics_csv, joint_torques, JointTorques};
pub use kinematics::{BodyKinematics, BodyState, Geometry, JointKinematics};
pub use segments::{BodyParameters, DEFAULT_BODY_MASS, GRAVITY, WINTER_BODY_MASS};
