//! The converted trial's net joint moments against OpenSim's published inverse dynamics
//! (`subject01_walk_ID.sto`), over the right stride: the trial is fitted as the FMU fits it
//! ([`kafo_fmu::model::gait::trial::load_trial`]) and put through the project's inverse
//! dynamics ([`kafo_fmu::model::mechanics::inverse_dynamics::joint_torques_for_state`]) at
//! OpenSim's time stamps. OpenSim's moments in SPEC §2 signs: hip = hip_flexion_r_moment
//! (+ flexor), knee = −knee_angle_r_moment (OpenSim + = extensor), ankle =
//! ankle_angle_r_moment (+ dorsiflexor).

use std::path::Path;

use kafo_fmu::model::gait::{trial::load_trial, GaitTrajectory};
use kafo_fmu::model::mechanics::ground_reaction::CopModel;
use kafo_fmu::model::mechanics::inverse_dynamics::joint_torques_for_state;
use kafo_fmu::model::mechanics::{BodyParameters, BodyState};

use super::storage::Storage;
use crate::study::svg_plot::{Plot, Series, PALETTE};

/// kafo vs OpenSim over one stride.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Stride phase (0 = toe-off) of each compared sample.
    pub phase: Vec<f64>,
    /// (hip, knee, ankle) moments, N·m, SPEC signs.
    pub kafo: [Vec<f64>; 3],
    pub opensim: [Vec<f64>; 3],
    /// RMS error in % of OpenSim's range over the stride.
    pub rms_percent: [f64; 3],
    /// OpenSim's range (max − min) over the stride, N·m.
    pub range: [f64; 3],
    /// RMS error in % of the range over swing (before heel contact) and over stance.
    pub swing_percent: [f64; 3],
    pub stance_percent: [f64; 3],
    /// Knee-extensor peak in early stance (minimum knee moment from heel contact to
    /// mid-stance) and plantarflexor peak (minimum ankle moment), N·m: (kafo, OpenSim).
    pub knee_extensor_peak: (f64, f64),
    pub plantarflexor_peak: (f64, f64),
}

impl Comparison {
    pub fn peak_error_percent(p: (f64, f64)) -> f64 {
        100.0 * (p.0 - p.1) / p.1.abs()
    }
}

/// Compares the trial CSV `trial` (text) with OpenSim's ID file for a body of `mass` kg.
pub fn compare(trial: &str, id_sto: &Path, mass: f64) -> Result<Comparison, String> {
    compare_with(trial, id_sto, mass, |gait, body, state| {
        let tq = joint_torques_for_state(gait, body, state, CopModel::FootRoll);
        [tq.hip, tq.knee, tq.ankle]
    })
}

/// Which parts of the right foot's estimated ground reaction [`hybrid_torques`] replaces
/// by the trial's measured ones (where the model has the right foot in contact).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    pub fx: bool,
    pub fy: bool,
    pub cop: bool,
}

/// Net joint torques with the estimated ground reaction, parts of it replaced by the
/// measured samples of a trial that has them: which part of the estimate bounds the
/// estimated mode.
pub fn hybrid_torques(
    gait: &GaitTrajectory,
    body: &BodyParameters,
    state: &BodyState,
    swap: Measured,
) -> [f64; 3] {
    use kafo_fmu::model::mechanics::ground_reaction::estimate;
    use kafo_fmu::model::mechanics::inverse_dynamics::{clinical_torques, leg_joint_loads};
    use kafo_fmu::model::mechanics::kinematics::body_kinematics;
    let geometry = geometry_of(gait);
    let kin = body_kinematics(state, &geometry);
    let grf = estimate(
        &kin,
        body,
        &geometry,
        state.phase,
        gait.heel_contact_phase,
        CopModel::FootRoll,
    );
    let mut right = grf.right;
    if let (Some(m), true) = (&gait.measured_grf, grf.right_share > 0.0) {
        let m = m.at(state.phase);
        if swap.fx {
            right.force.x = m.force[0];
        }
        if swap.fy {
            right.force.y = m.force[1];
        }
        if swap.cop {
            right.cop.x = state.hip_x.q + m.cop_from_hip;
        }
    }
    let ground = (grf.right_share > 0.0).then_some(&right);
    clinical_torques(&leg_joint_loads(&kin.right, body, &geometry, ground))
}

fn geometry_of(gait: &GaitTrajectory) -> kafo_fmu::model::mechanics::Geometry {
    kafo_fmu::model::mechanics::Geometry::of(gait)
}

/// [`compare`] with any torque function of the fitted trial's state.
pub fn compare_with(
    trial: &str,
    id_sto: &Path,
    mass: f64,
    torques: impl Fn(&GaitTrajectory, &BodyParameters, &BodyState) -> [f64; 3],
) -> Result<Comparison, String> {
    let fit = load_trial(trial, &GaitTrajectory::winter()).map_err(|e| e.to_string())?;
    let gait = &fit.trajectory;
    let (t0, duration) = (fit.stride_start, fit.stride_duration);
    let id = Storage::read(id_sto)?;
    let cols = [
        (id.column("hip_flexion_r_moment")?, 1.0),
        (id.column("knee_angle_r_moment")?, -1.0),
        (id.column("ankle_angle_r_moment")?, 1.0),
    ];
    let body = BodyParameters::new(mass);
    let mut c = Comparison {
        phase: vec![],
        kafo: Default::default(),
        opensim: Default::default(),
        rms_percent: [0.0; 3],
        range: [0.0; 3],
        swing_percent: [0.0; 3],
        stance_percent: [0.0; 3],
        knee_extensor_peak: (f64::INFINITY, f64::INFINITY),
        plantarflexor_peak: (f64::INFINITY, f64::INFINITY),
    };
    let hc = gait.heel_contact_phase;
    let mid_stance = hc + 0.5 * (1.0 - hc);
    for (i, &t) in id.time().iter().enumerate() {
        // OpenSim's stamps are the IK times minus 5e-7 s: compare the samples of the stride.
        let s = (t - t0) / duration;
        if !(-1e-5..1.0 - 1e-5).contains(&s) {
            continue;
        }
        let s = s.max(0.0);
        let state = BodyState::from_gait(gait, s * duration, duration);
        let k = torques(gait, &body, &state);
        c.phase.push(s);
        for j in 0..3 {
            c.kafo[j].push(k[j]);
            c.opensim[j].push(cols[j].1 * cols[j].0[i]);
        }
        if s >= hc && s <= mid_stance {
            c.knee_extensor_peak.0 = c.knee_extensor_peak.0.min(k[1]);
            c.knee_extensor_peak.1 = c.knee_extensor_peak.1.min(-cols[1].0[i]);
        }
        c.plantarflexor_peak.0 = c.plantarflexor_peak.0.min(k[2]);
        c.plantarflexor_peak.1 = c.plantarflexor_peak.1.min(cols[2].0[i]);
    }
    if c.phase.len() < 10 {
        return Err(format!(
            "{}: only {} samples inside the stride",
            id_sto.display(),
            c.phase.len()
        ));
    }
    let n = c.phase.len() as f64;
    for j in 0..3 {
        let os = &c.opensim[j];
        let range = os.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - os.iter().cloned().fold(f64::INFINITY, f64::min);
        let rms = (c.kafo[j]
            .iter()
            .zip(os)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            / n)
            .sqrt();
        c.range[j] = range;
        c.rms_percent[j] = 100.0 * rms / range;
        for (stance, out) in [
            (false, &mut c.swing_percent[j]),
            (true, &mut c.stance_percent[j]),
        ] {
            let e: Vec<f64> = (0..c.phase.len())
                .filter(|&i| (c.phase[i] >= hc) == stance)
                .map(|i| (c.kafo[j][i] - os[i]).powi(2))
                .collect();
            *out = 100.0 * (e.iter().sum::<f64>() / e.len().max(1) as f64).sqrt() / range;
        }
    }
    Ok(c)
}

/// One SVG of three panels (hip, knee, ankle): OpenSim's moments and kafo's with the
/// measured and the estimated ground reaction, over the stride.
pub fn plot_svg(measured: &Comparison, estimated: &Comparison) -> String {
    let names = ["hip", "knee", "ankle"];
    let mut panels = Vec::new();
    for (j, name) in names.iter().enumerate() {
        let pts = |c: &Comparison, v: &[f64]| {
            c.phase
                .iter()
                .zip(v)
                .map(|(p, m)| (100.0 * p, *m))
                .collect::<Vec<_>>()
        };
        let mut p = Plot::new(
            format!("OpenSim subject01, right {}: net moment (SPEC signs)", name),
            "stride from right toe-off [%]",
            format!("{} moment [N·m]", name),
        );
        p.height = 300.0;
        p.x_range = Some((0.0, 100.0));
        p.legend_left = j < 2;
        p.add(Series::line(
            "OpenSim ID (published)",
            pts(measured, &measured.opensim[j]),
            PALETTE[5],
        ));
        p.add(Series::line(
            format!("kafo, measured GRF ({:.1} %)", measured.rms_percent[j]),
            pts(measured, &measured.kafo[j]),
            PALETTE[0],
        ));
        p.add(
            Series::line(
                format!("kafo, estimated GRF ({:.1} %)", estimated.rms_percent[j]),
                pts(estimated, &estimated.kafo[j]),
                PALETTE[1],
            )
            .dashed(),
        );
        panels.push(p.to_svg());
    }
    let (w, h) = (720.0, 300.0);
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{}\" viewBox=\"0 0 {w} {}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        3.0 * h,
        3.0 * h
    );
    for (k, svg) in panels.iter().enumerate() {
        // Each panel is a complete <svg>: nest it at its offset.
        let body = svg.trim_start_matches(|c| c != '<');
        let body = body
            .strip_prefix("<?xml version=\"1.0\" encoding=\"UTF-8\"?>")
            .unwrap_or(body)
            .trim_start();
        let nested = body.replacen("<svg ", &format!("<svg x=\"0\" y=\"{}\" ", k as f64 * h), 1);
        out.push_str(&nested);
        out.push('\n');
    }
    out.push_str("</svg>\n");
    out
}

/// RMS differences (N, N, m) of the estimated right-foot ground reaction (trial without
/// GRF columns) from the measured one (the same trial with them), in three parts of right
/// stance by the model's contact schedule: first double support (right share < 1 before
/// mid-stance), single support (share 1), second double support; with sample counts.
pub fn ground_reaction_gap(
    measured_trial: &str,
    estimated_trial: &str,
    mass: f64,
) -> Result<[([f64; 3], usize); 3], String> {
    let winter = GaitTrajectory::winter();
    let gm = load_trial(measured_trial, &winter)
        .map_err(|e| e.to_string())?
        .trajectory;
    let ge = load_trial(estimated_trial, &winter)
        .map_err(|e| e.to_string())?
        .trajectory;
    let body = BodyParameters::new(mass);
    let d = gm.stride_duration;
    let mut acc = [([0.0f64; 3], 0usize); 3];
    for k in 0..1000 {
        let s = k as f64 / 1000.0;
        let (sm, se) = (
            BodyState::from_gait(&gm, s * d, d),
            BodyState::from_gait(&ge, s * d, d),
        );
        let m = joint_torques_for_state(&gm, &body, &sm, CopModel::FootRoll);
        let e = joint_torques_for_state(&ge, &body, &se, CopModel::FootRoll);
        if e.right_share <= 0.0 {
            continue;
        }
        let part = if e.right_share >= 1.0 {
            1
        } else if s < 0.5 * (1.0 + ge.heel_contact_phase) {
            0
        } else {
            2
        };
        let a = &mut acc[part];
        a.0[0] += (e.grf[0] - m.grf[0]).powi(2);
        a.0[1] += (e.grf[1] - m.grf[1]).powi(2);
        a.0[2] += ((e.cop_x - se.hip_x.q) - (m.cop_x - sm.hip_x.q)).powi(2);
        a.1 += 1;
    }
    Ok(acc.map(|(v, n)| (v.map(|x| (x / n.max(1) as f64).sqrt()), n)))
}
