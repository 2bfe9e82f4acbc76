//! `kafo import-opensim`: an OpenSim trial (scaled model `.osim`, IK `.mot`, force-plate
//! `.mot`) converted into the project's gait-trial CSV (docs/gait-trials.md, "From
//! OpenSim"), in Rust so that users get it with the kafo binary (no Python, no OpenSim
//! install).
//!
//! The joint centres come from the model's own kinematics ([`model`]): per output row the
//! IK coordinates (natural cubic spline in time) are put through the model's joints and the
//! right hip, knee and ankle joint centres (each joint's child-frame origin), the right
//! foot's heel and toe points and the HAT's centre of mass (every body that is not a leg)
//! are projected on the sagittal plane (x forward, y up). The angles are then the
//! project's segment-line angles, so that the model's chain hip → knee → ankle
//! (θ_thigh = θ_HAT + hip, θ_leg = θ_thigh − knee, θ_foot = θ_leg + ankle − 90°, with
//! `leg_line_offset = 0`) reproduces OpenSim's joint centres:
//! - θ_thigh: knee → hip centre, θ_leg: ankle → knee centre, θ_foot: the x axis of the body
//!   the foot force acts on (calcn), θ_HAT: hip centre → HAT centre of mass;
//! - hip = θ_thigh − θ_HAT, knee = θ_thigh − θ_leg, ankle = θ_foot − θ_leg + 90°.
//!
//! Time base: the force plate's (600 Hz for subject01), within the IK's time range; the
//! force is used as sampled (the model interpolates it linearly, never fits it), so its
//! heel-strike edge keeps the plate's resolution, and the smooth kinematics are
//! interpolated onto it.

pub mod function;
pub mod model;
pub mod storage;
pub mod validation;

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use kafo_fmu::model::gait::trial;
use kafo_fmu::model::mechanics::segments::HAT;
use nalgebra::{Vector2, Vector3};

use function::{CubicSpline, SplineEnds};
use model::Model;
use storage::Storage;

/// The text of an OpenSim file, or the error naming it.
fn read_text(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// The 1-based line of `text` that byte offset `pos` (an XML reader's position) is on.
fn line_at(text: &str, pos: u64) -> usize {
    text.as_bytes()[..(pos as usize).min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// Vertical force threshold of the gait events (N).
pub const EVENT_THRESHOLD: f64 = 20.0;

const DEG: f64 = 180.0 / PI;

/// `kafo import-opensim`.
#[derive(clap::Args, Debug, Clone)]
pub struct ImportOpensimArgs {
    /// The scaled OpenSim 4 model (.osim) the IK was run with.
    #[arg(long, value_name = "M.osim")]
    pub model: PathBuf,
    /// Inverse-kinematics result (.mot): every coordinate of the model, degrees or radians
    /// per its inDegrees header.
    #[arg(long, value_name = "IK.mot")]
    pub ik: PathBuf,
    /// Force-plate file (.mot): force, point and torque columns of each plate, ground frame.
    #[arg(long, value_name = "GRF.mot")]
    pub grf: PathBuf,
    /// ExternalLoads XML: the ExternalForce applied to the right foot picks the columns.
    #[arg(long, value_name = "X.xml", conflicts_with = "right_plate")]
    pub external_loads: Option<PathBuf>,
    /// Column prefix of the right foot's plate (PREFIXvx, PREFIXvy, PREFIXpx, PREFIXpy);
    /// default (and without --external-loads): ground_force_.
    #[arg(long, value_name = "PREFIX")]
    pub right_plate: Option<String>,
    /// Body height [m], written as the trial's `height` (otherwise omitted).
    #[arg(long, value_name = "M")]
    pub height: Option<f64>,
    /// Leave out grf_x, grf_y, cop_x (the model then estimates the ground reaction).
    #[arg(long)]
    pub no_grf: bool,
    /// The trial CSV written.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
}

/// Gait events from the right foot's vertical force (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Events {
    pub toe_off: f64,
    pub heel_contact: f64,
    pub next_toe_off: f64,
}

/// The converted trial and what was found on the way.
#[derive(Debug, Clone)]
pub struct Imported {
    pub csv: String,
    pub events: Events,
    pub body_mass: f64,
    pub thigh_length: f64,
    pub leg_length: f64,
    pub hat_length: f64,
    pub heel_length: f64,
    pub toe_length: f64,
    pub ankle_height: f64,
    /// RMS over the stride of (exported − OpenSim coordinate), deg: hip − hip_flexion_r,
    /// knee − (−knee_angle_r), ankle − ankle_angle_r.
    pub angle_rms_deg: [f64; 3],
    /// Output rows: time and (hip, knee, ankle) [rad], and OpenSim's (hip_flexion_r,
    /// −knee_angle_r, ankle_angle_r) [rad] at the same times.
    pub rows: Vec<Row>,
    /// The heel and toe points used (names).
    pub foot_points: (String, String),
}

#[derive(Debug, Clone, Copy)]
pub struct Row {
    pub time: f64,
    pub hip_x: f64,
    pub hip_y: f64,
    pub hat: f64,
    pub angles: [f64; 3],
    pub opensim: [f64; 3],
    pub grf: [f64; 3],
    pub knee_centre: Vector2<f64>,
    pub ankle_centre: Vector2<f64>,
}

/// Names of the right leg's coordinates (OpenSim's gait models).
pub const HIP: &str = "hip_flexion_r";
pub const KNEE: &str = "knee_angle_r";
pub const ANKLE: &str = "ankle_angle_r";

fn xy(v: &Vector3<f64>) -> Vector2<f64> {
    Vector2::new(v.x, v.y)
}

fn angle(v: Vector2<f64>) -> f64 {
    v.y.atan2(v.x)
}

/// `a` shifted by whole turns to within π of `prev`.
fn unwrap(a: f64, prev: Option<f64>) -> f64 {
    match prev {
        Some(p) => a - (2.0 * PI) * ((a - p) / (2.0 * PI)).round(),
        None => a,
    }
}

/// Columns of the right foot's plate: (fx, fy, px, py).
fn plate_columns(
    a: &ImportOpensimArgs,
    model: &Model,
    foot_bodies: &[usize],
) -> Result<([String; 4], Option<usize>), String> {
    if let Some(xml) = &a.external_loads {
        return external_loads_columns(xml, model, foot_bodies);
    }
    let p = a
        .right_plate
        .clone()
        .unwrap_or_else(|| "ground_force_".into());
    Ok((
        [
            format!("{p}vx"),
            format!("{p}vy"),
            format!("{p}px"),
            format!("{p}py"),
        ],
        None,
    ))
}

/// The ExternalForce applied to a body of the right foot: its force and point columns, and
/// that body.
fn external_loads_columns(
    xml: &Path,
    model: &Model,
    foot_bodies: &[usize],
) -> Result<([String; 4], Option<usize>), String> {
    use quick_xml::events::Event;
    let text = read_text(xml)?;
    let line_of = |pos: u64| line_at(&text, pos);
    let mut reader = quick_xml::Reader::from_str(&text);
    // Per ExternalForce: name, line, and its fields.
    let mut forces: Vec<(String, usize, std::collections::HashMap<String, String>)> = Vec::new();
    let mut path: Vec<String> = Vec::new();
    loop {
        let pos = reader.buffer_position();
        match reader.read_event().map_err(|e| {
            format!(
                "{}: line {}: XML error: {e}",
                xml.display(),
                line_of(reader.error_position())
            )
        })? {
            Event::Start(e) => {
                let name = e.name().as_ref().to_string();
                if name == "ExternalForce" {
                    let n = e
                        .attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == "name")
                        .map(|a| a.value.to_string())
                        .unwrap_or_default();
                    forces.push((n, line_of(pos), Default::default()));
                }
                path.push(name);
            }
            Event::End(_) => {
                path.pop();
            }
            Event::Text(t) if path.len() >= 2 && path[path.len() - 2] == "ExternalForce" => {
                if let Some(f) = forces.last_mut() {
                    f.2.insert(
                        path[path.len() - 1].clone(),
                        t.xml10_content().trim().to_string(),
                    );
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    let foot_names: Vec<&str> = foot_bodies
        .iter()
        .map(|&b| model.bodies[b].name.as_str())
        .collect();
    let (name, line, f) = forces
        .iter()
        .find(|(_, _, f)| {
            f.get("applied_to_body")
                .is_some_and(|b| foot_names.contains(&b.as_str()))
        })
        .ok_or_else(|| {
            format!(
                "{}: no ExternalForce is applied to the right foot ({})",
                xml.display(),
                foot_names.join(", ")
            )
        })?;
    for key in ["force_expressed_in_body", "point_expressed_in_body"] {
        if f.get(key).is_some_and(|b| b != "ground") {
            return Err(format!(
                "{}: line {line}: ExternalForce '{name}': {key} is '{}' (supported: ground)",
                xml.display(),
                f[key]
            ));
        }
    }
    let id = |k: &str| {
        f.get(k).cloned().ok_or_else(|| {
            format!(
                "{}: line {line}: ExternalForce '{name}' has no <{k}>",
                xml.display()
            )
        })
    };
    let (fi, pi) = (id("force_identifier")?, id("point_identifier")?);
    let body = model.body(&f["applied_to_body"]).ok();
    Ok((
        [
            format!("{fi}x"),
            format!("{fi}y"),
            format!("{pi}x"),
            format!("{pi}y"),
        ],
        body,
    ))
}

/// Threshold crossings of `f` (linear interpolation): (time, rising).
fn crossings(t: &[f64], f: &[f64], threshold: f64) -> Vec<(f64, bool)> {
    let mut out = Vec::new();
    for i in 1..t.len() {
        let (a, b) = (f[i - 1] - threshold, f[i] - threshold);
        if (a < 0.0) != (b < 0.0) {
            let w = a / (a - b);
            out.push((t[i - 1] + w * (t[i] - t[i - 1]), b >= 0.0));
        }
    }
    out
}

/// The first complete right stride toe-off → heel contact → toe-off inside [t_min, t_max].
pub fn find_events(t: &[f64], fy: &[f64], t_min: f64, t_max: f64) -> Result<Events, String> {
    let c: Vec<(f64, bool)> = crossings(t, fy, EVENT_THRESHOLD)
        .into_iter()
        .filter(|(x, _)| *x >= t_min && *x <= t_max)
        .collect();
    c.windows(3)
        .find(|w| !w[0].1 && w[1].1 && !w[2].1)
        .map(|w| Events { toe_off: w[0].0, heel_contact: w[1].0, next_toe_off: w[2].0 })
        .ok_or_else(|| format!(
            "no complete right stride (toe-off, heel contact, toe-off at {EVENT_THRESHOLD} N of vertical force) between {t_min} s and {t_max} s"
        ))
}

pub fn run(a: &ImportOpensimArgs) -> Result<(), String> {
    let imported = import(a)?;
    std::fs::write(&a.out, &imported.csv)
        .map_err(|e| format!("cannot write {}: {e}", a.out.display()))?;
    let e = imported.events;
    println!(
        "right stride: toe-off {:.5} s, heel contact {:.5} s, toe-off {:.5} s ({:.5} s)",
        e.toe_off,
        e.heel_contact,
        e.next_toe_off,
        e.next_toe_off - e.toe_off
    );
    println!(
        "body mass {:.3} kg; thigh {:.4} m, leg {:.4} m, hat {:.4} m, heel {:.4} m, toe {:.4} m, ankle height {:.4} m (heel: {}, toe: {})",
        imported.body_mass, imported.thigh_length, imported.leg_length, imported.hat_length,
        imported.heel_length, imported.toe_length, imported.ankle_height, imported.foot_points.0, imported.foot_points.1
    );
    let [h, k, an] = imported.angle_rms_deg;
    println!("joint-centre angles vs OpenSim's coordinates over the stride (RMS): hip {h:.3}°, knee {k:.3}°, ankle {an:.3}°");
    println!(
        "{} rows written to {}",
        imported.rows.len(),
        a.out.display()
    );
    Ok(())
}

/// Converts the trial (no file is written).
pub fn import(a: &ImportOpensimArgs) -> Result<Imported, String> {
    if let Some(h) = a.height {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("--height {h}: must be > 0 m"));
        }
    }
    let model = Model::read(&a.model)?;
    let ik = Storage::read(&a.ik)?;
    let grf = Storage::read(&a.grf)?;
    let joint_of =
        |c: &str| -> Result<usize, String> { Ok(model.coordinates[model.coordinate(c)?].joint) };
    let (hip_j, knee_j, ankle_j) = (joint_of(HIP)?, joint_of(KNEE)?, joint_of(ANKLE)?);
    let femur = model.joints[hip_j].child;
    model.joints[hip_j].parent.ok_or_else(|| {
        format!(
            "{}: joint '{}' hangs from ground, not from a pelvis",
            model.path.display(),
            model.joints[hip_j].name
        )
    })?;
    let foot_bodies = model.subtree(model.joints[ankle_j].child);
    // HAT: every body that is not a leg (the right and, if present, the left hip's subtree).
    let mut legs = model.subtree(femur);
    if let Ok(c) = model.coordinate(&HIP.replace("_r", "_l")) {
        legs.extend(model.subtree(model.joints[model.coordinates[c].joint].child));
    }
    let hat_bodies: Vec<usize> = (0..model.bodies.len())
        .filter(|b| !legs.contains(b))
        .collect();
    let hat_mass: f64 = hat_bodies.iter().map(|&b| model.bodies[b].mass).sum();

    // The plate columns and the foot body the force acts on (its x axis is the foot line).
    let (cols, applied) = plate_columns(a, &model, &foot_bodies)?;
    let (fx, fy, px, py) = (
        grf.column(&cols[0])?,
        grf.column(&cols[1])?,
        grf.column(&cols[2])?,
        grf.column(&cols[3])?,
    );
    // The foot line: the x axis of the body the force acts on (ExternalLoads), else of the
    // heaviest body of the foot (calcn in OpenSim's gait models).
    let foot_frame_body = applied.unwrap_or_else(|| {
        *foot_bodies
            .iter()
            .max_by(|x, y| model.bodies[**x].mass.total_cmp(&model.bodies[**y].mass))
            .expect("the ankle's child")
    });

    // IK: every model coordinate, in rad/m.
    let in_degrees = ik.in_degrees.ok_or_else(|| {
        format!(
            "{}: no 'inDegrees=yes|no' line in the header",
            ik.path.display()
        )
    })?;
    for l in ik.labels.iter().skip(1) {
        model.coordinate(l).map_err(|e| {
            format!(
                "{}: line {}: column '{l}': {e}",
                ik.path.display(),
                ik.label_line
            )
        })?;
    }
    let mut splines = Vec::new();
    for c in &model.coordinates {
        let col = ik.column(&c.name)?;
        let scale = if in_degrees && c.rotational {
            PI / 180.0
        } else {
            1.0
        };
        splines.push(
            CubicSpline::new(
                ik.time().to_vec(),
                col.iter().map(|v| v * scale).collect(),
                SplineEnds::Natural,
            )
            .map_err(|e| format!("{}: column '{}': {e}", ik.path.display(), c.name))?,
        );
    }
    let (t_lo, t_hi) = (ik.time()[0], *ik.time().last().expect("≥ 2 rows"));
    let events = find_events(grf.time(), fy, t_lo, t_hi)
        .map_err(|e| format!("{}: column '{}': {e}", grf.path.display(), cols[1]))?;
    let stance = |t: f64| t >= events.heel_contact && t <= events.next_toe_off;
    // The floor: the plate surface height while loaded.
    let loaded: Vec<f64> = (0..grf.time().len())
        .filter(|&i| fy[i] >= EVENT_THRESHOLD)
        .map(|i| py[i])
        .collect();
    if loaded.is_empty() {
        return Err(format!(
            "{}: column '{}' never reaches {EVENT_THRESHOLD} N",
            grf.path.display(),
            cols[1]
        ));
    }
    let floor = loaded.iter().sum::<f64>() / loaded.len() as f64;

    // Heel and toe points: the model's markers on the foot ("heel"; the most distal "toe"),
    // else the foot-frame body's origin and the origin of the last foot body.
    let poses0 = model.body_poses(&vec![0.0; model.coordinates.len()]);
    let foot_markers: Vec<&model::Marker> = model
        .markers
        .iter()
        .filter(|m| foot_bodies.contains(&m.body))
        .collect();
    let in_foot0 =
        |b: usize, p: &Vector3<f64>| poses0[foot_frame_body].inverse().apply(&poses0[b].apply(p));
    let heel_pt = foot_markers
        .iter()
        .find(|m| m.name.to_ascii_lowercase().contains("heel"))
        .map(|m| (m.name.clone(), m.body, m.location));
    let toe_pt = foot_markers
        .iter()
        .filter(|m| m.name.to_ascii_lowercase().contains("toe"))
        .max_by(|x, y| {
            in_foot0(x.body, &x.location)
                .x
                .total_cmp(&in_foot0(y.body, &y.location).x)
        })
        .map(|m| (m.name.clone(), m.body, m.location));
    let heel_pt = heel_pt.unwrap_or_else(|| {
        (
            format!("{} origin", model.bodies[foot_frame_body].name),
            foot_frame_body,
            Vector3::zeros(),
        )
    });
    let last_foot = *foot_bodies.last().expect("the ankle's child");
    let toe_pt = toe_pt.unwrap_or_else(|| {
        (
            format!("{} origin", model.bodies[last_foot].name),
            last_foot,
            Vector3::zeros(),
        )
    });

    // Rows on the plate's time base within the IK's range.
    let times: Vec<(usize, f64)> = grf
        .time()
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, t)| *t >= t_lo && *t <= t_hi)
        .collect();
    let mut rows = Vec::with_capacity(times.len());
    let (mut thigh_l, mut leg_l, mut hat_d, mut n_stride) = (0.0, 0.0, 0.0, 0usize);
    let (mut heel_f, mut toe_f) = (Vector2::zeros(), Vector2::zeros());
    let mut ankle_min = f64::INFINITY;
    let mut prev: Option<[f64; 4]> = None;
    let (ci_hip, ci_knee, ci_ankle) = (
        model.coordinate(HIP)?,
        model.coordinate(KNEE)?,
        model.coordinate(ANKLE)?,
    );
    for &(i, t) in &times {
        let q: Vec<f64> = splines.iter().map(|s| s.eval(t)).collect();
        let poses = model.body_poses(&q);
        let hip = xy(&model.joint_centre(&poses, hip_j));
        let knee = xy(&model.joint_centre(&poses, knee_j));
        let ankle = xy(&model.joint_centre(&poses, ankle_j));
        let com = hat_bodies
            .iter()
            .map(|&b| model.bodies[b].mass * poses[b].apply(&model.bodies[b].mass_center))
            .sum::<Vector3<f64>>()
            / hat_mass;
        let foot_x = poses[foot_frame_body].r.column(0);
        let p = prev;
        let th = |k: usize, v: f64| unwrap(v, p.map(|a| a[k]));
        let a_thigh = th(0, angle(hip - knee));
        let a_leg = th(1, angle(knee - ankle));
        let a_foot = th(2, foot_x.y.atan2(foot_x.x));
        let a_hat = th(3, angle(xy(&com) - hip));
        prev = Some([a_thigh, a_leg, a_foot, a_hat]);
        let angles = [a_thigh - a_hat, a_thigh - a_leg, a_foot - a_leg + PI / 2.0];
        if t >= events.toe_off && t < events.next_toe_off {
            n_stride += 1;
            thigh_l += (hip - knee).norm();
            leg_l += (knee - ankle).norm();
            hat_d += (xy(&com) - hip).norm();
            let rot = nalgebra::Rotation2::new(-a_foot);
            heel_f += rot * (xy(&poses[heel_pt.1].apply(&heel_pt.2)) - ankle);
            toe_f += rot * (xy(&poses[toe_pt.1].apply(&toe_pt.2)) - ankle);
        }
        if stance(t) {
            ankle_min = ankle_min.min(ankle.y - floor);
        }
        rows.push(Row {
            time: t,
            hip_x: hip.x,
            hip_y: hip.y - floor,
            hat: a_hat,
            angles,
            opensim: [q[ci_hip], -q[ci_knee], q[ci_ankle]],
            grf: [fx[i], fy[i], px[i]],
            knee_centre: knee,
            ankle_centre: ankle,
        });
    }
    if n_stride == 0 {
        return Err("no output row inside the stride".into());
    }
    let n = n_stride as f64;
    let (thigh_length, leg_length) = (thigh_l / n, leg_l / n);
    let hat_length = hat_d / n / HAT.com_from_proximal;
    let (heel_f, toe_f) = (heel_f / n, toe_f / n);
    let (heel_length, toe_length, ankle_height) = (-heel_f.x, toe_f.x, ankle_min);
    let mut rms = [0.0; 3];
    for r in rows
        .iter()
        .filter(|r| r.time >= events.toe_off && r.time < events.next_toe_off)
    {
        for (k, acc) in rms.iter_mut().enumerate() {
            *acc += (r.angles[k] - r.opensim[k]).powi(2);
        }
    }
    let angle_rms_deg = rms.map(|s| (s / n).sqrt() * DEG);
    let body_mass = model.total_mass();

    let mut csv = String::new();
    let name = |p: &Path| {
        p.file_name().map_or_else(
            || p.display().to_string(),
            |f| f.to_string_lossy().into_owned(),
        )
    };
    let _ = writeln!(csv, "# OpenSim trial {} + {} + {} (kafo import-opensim): right hip, knee and ankle joint centres of the model's kinematics", name(&a.model), name(&a.ik), name(&a.grf));
    let _ = writeln!(csv, "# right-foot plate columns {}, {}, {}; floor = mean {} under load = {floor:.5} m; events at {EVENT_THRESHOLD} N of vertical force", cols[0], cols[1], cols[2], cols[3]);
    let _ = writeln!(csv, "# heel point {}, toe point {}; angles vs OpenSim's coordinates (RMS over the stride): hip {:.3}, knee {:.3}, ankle {:.3} deg", heel_pt.0, toe_pt.0, angle_rms_deg[0], angle_rms_deg[1], angle_rms_deg[2]);
    let _ = writeln!(csv, "# toe_off = {:.6}", events.toe_off);
    let _ = writeln!(
        csv,
        "# stride_duration = {:.6}",
        events.next_toe_off - events.toe_off
    );
    let _ = writeln!(csv, "# heel_contact = {:.6}", events.heel_contact);
    let _ = writeln!(csv, "# body_mass = {body_mass:.6}");
    if let Some(h) = a.height {
        let _ = writeln!(csv, "# height = {h}");
    }
    for (k, v) in [
        ("thigh_length", thigh_length),
        ("leg_length", leg_length),
        ("hat_length", hat_length),
        ("heel_length", heel_length),
        ("toe_length", toe_length),
        ("ankle_height", ankle_height),
    ] {
        let _ = writeln!(csv, "# {k} = {v:.6}");
    }
    // The angles are joint-centre angles: the leg-angle line is the ankle → knee line.
    let _ = writeln!(csv, "# leg_line_offset = 0");
    // The comment lines above, then the table through the csv crate.
    let csv_error = |e: csv::Error| format!("writing the trial CSV: {e}");
    let mut table = csv::Writer::from_writer(csv.into_bytes());
    let mut header = trial::EXPORT_COLUMNS.to_vec();
    if !a.no_grf {
        header.extend(trial::EXPORT_GRF_COLUMNS);
    }
    table.write_record(&header).map_err(csv_error)?;
    let f9 = |x: f64| format!("{x:.9}");
    for r in &rows {
        let mut row = vec![
            format!("{:.6}", r.time),
            f9(r.angles[0] * DEG),
            f9(r.angles[1] * DEG),
            f9(r.angles[2] * DEG),
            f9(r.hip_x),
            f9(r.hip_y),
            f9(r.hat * DEG),
        ];
        if !a.no_grf {
            row.extend([
                format!("{:.6}", r.grf[0]),
                format!("{:.6}", r.grf[1]),
                f9(r.grf[2]),
            ]);
        }
        table.write_record(&row).map_err(csv_error)?;
    }
    let csv = String::from_utf8(table.into_inner().map_err(|e| e.to_string())?)
        .map_err(|e| e.to_string())?;
    Ok(Imported {
        csv,
        events,
        body_mass,
        thigh_length,
        leg_length,
        hat_length,
        heel_length,
        toe_length,
        ankle_height,
        angle_rms_deg,
        rows,
        foot_points: (heel_pt.0, toe_pt.0),
    })
}
