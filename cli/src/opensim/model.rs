//! An OpenSim 4 model (`.osim`): bodies (mass, centre of mass), joints with their offset
//! frames and coordinates, and markers; and the model's own forward kinematics (the pose
//! of every body in ground for given coordinate values), in general 3-D.
//!
//! Joints: `PinJoint` (rotation about the joint frame's z), `SliderJoint` (translation along
//! x), `WeldJoint`, `PlanarJoint` (rotation z, translations x, y), `UniversalJoint`
//! (rotations x, y), `GimbalJoint` (body-fixed x-y-z), and `CustomJoint`, whose
//! `SpatialTransform` has three rotations applied in order about body-fixed axes, then
//! three translations along axes of the parent frame, each axis a function of one
//! coordinate ([`super::function`]). A joint's pose: X_G,child = X_G,parent · X_PF · X_FM(q) ·
//! X_BM⁻¹, with F and M its parent and child offset frames (`translation`, `orientation` as
//! body-fixed x-y-z angles). `BallJoint`, `FreeJoint`, `EllipsoidJoint`, `ScapulothoracicJoint`
//! and constraints are not supported (an error names the joint).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use quick_xml::events::Event;
use quick_xml::Reader;

use super::function::{CubicSpline, Function, SplineEnds};

/// A rigid transform: p_parent = r · p_child + p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub r: Matrix3<f64>,
    pub p: Vector3<f64>,
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        r: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        p: Vector3::new(0.0, 0.0, 0.0),
    };
    pub fn then(&self, other: &Transform) -> Transform {
        Transform {
            r: self.r * other.r,
            p: self.p + self.r * other.p,
        }
    }
    pub fn inverse(&self) -> Transform {
        let rt = self.r.transpose();
        Transform {
            r: rt,
            p: -(rt * self.p),
        }
    }
    pub fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.r * v + self.p
    }
    /// OpenSim's offset frame: `translation`, and `orientation` as body-fixed x-y-z angles.
    pub fn offset(translation: Vector3<f64>, xyz: Vector3<f64>) -> Transform {
        let r = Rotation3::from_axis_angle(&Vector3::x_axis(), xyz.x)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), xyz.y)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), xyz.z);
        Transform {
            r: *r.matrix(),
            p: translation,
        }
    }
}

/// An XML element with its 1-based line.
#[derive(Debug, Clone)]
struct Node {
    name: String,
    attr_name: Option<String>,
    text: String,
    line: usize,
    children: Vec<Node>,
}

impl Node {
    fn child(&self, name: &str) -> Option<&Node> {
        self.children.iter().find(|c| c.name == name)
    }
    fn elements(&self) -> impl Iterator<Item = &Node> {
        self.children.iter()
    }
    fn label(&self) -> String {
        match &self.attr_name {
            Some(n) => format!("<{} name=\"{n}\">", self.name),
            None => format!("<{}>", self.name),
        }
    }
}

fn parse_xml(text: &str, path: &Path) -> Result<Node, String> {
    let line_of = |pos: u64| super::line_at(text, pos);
    let mut reader = Reader::from_str(text);
    let mut stack: Vec<Node> = vec![Node {
        name: String::new(),
        attr_name: None,
        text: String::new(),
        line: 0,
        children: vec![],
    }];
    loop {
        let pos = reader.buffer_position();
        let ev = reader.read_event().map_err(|e| {
            format!(
                "{}: line {}: XML error: {e}",
                path.display(),
                line_of(reader.error_position())
            )
        })?;
        let start = |e: &quick_xml::events::BytesStart<'_>| -> Result<Node, String> {
            let name = e.name().as_ref().to_string();
            let mut attr_name = None;
            for a in e.attributes() {
                let a = a.map_err(|err| {
                    format!(
                        "{}: line {}: bad attribute in <{name}>: {err}",
                        path.display(),
                        line_of(pos)
                    )
                })?;
                if a.key.as_ref() == "name" {
                    attr_name = Some(a.value.to_string());
                }
            }
            Ok(Node {
                name,
                attr_name,
                text: String::new(),
                line: line_of(pos),
                children: vec![],
            })
        };
        match ev {
            Event::Start(e) => {
                let n = start(&e)?;
                stack.push(n);
            }
            Event::Empty(e) => {
                let n = start(&e)?;
                stack.last_mut().expect("root").children.push(n);
            }
            Event::End(_) => {
                let n = stack.pop().expect("balanced by quick-xml");
                match stack.last_mut() {
                    Some(parent) => parent.children.push(n),
                    None => return Err(format!("{}: unbalanced XML", path.display())),
                }
            }
            Event::Text(t) => stack
                .last_mut()
                .expect("root")
                .text
                .push_str(&t.xml10_content()),
            Event::Eof => break,
            _ => {}
        }
    }
    if stack.len() != 1 {
        return Err(format!(
            "{}: unclosed element <{}> at end of file",
            path.display(),
            stack.last().map_or("", |n| n.name.as_str())
        ));
    }
    Ok(stack.pop().expect("root"))
}

#[derive(Debug, Clone)]
pub struct Body {
    pub name: String,
    pub mass: f64,
    pub mass_center: Vector3<f64>,
}

#[derive(Debug, Clone)]
pub struct Marker {
    pub name: String,
    pub body: usize,
    pub location: Vector3<f64>,
}

#[derive(Debug, Clone)]
struct Axis {
    rotation: bool,
    axis: Vector3<f64>,
    coordinate: Option<usize>,
    function: Function,
}

#[derive(Debug, Clone)]
pub struct Joint {
    pub name: String,
    pub kind: String,
    /// Parent and child bodies (index into [`Model::bodies`]; `None` = ground).
    pub parent: Option<usize>,
    pub child: usize,
    /// X_PF and X_BM: the joint frames on the parent and child bodies.
    pub parent_frame: Transform,
    pub child_frame: Transform,
    /// The joint's own coordinates (indices into [`Model::coordinates`]).
    pub coordinates: Vec<usize>,
    axes: Vec<Axis>,
}

#[derive(Debug, Clone)]
pub struct Coordinate {
    pub name: String,
    pub joint: usize,
    /// Rotational (rad) or translational (m).
    pub rotational: bool,
}

#[derive(Debug, Clone)]
pub struct Model {
    pub path: PathBuf,
    pub bodies: Vec<Body>,
    pub joints: Vec<Joint>,
    pub coordinates: Vec<Coordinate>,
    pub markers: Vec<Marker>,
    pub gravity: Vector3<f64>,
    /// Joints in an order where each parent body is placed before its children.
    order: Vec<usize>,
}

fn vec3(node: &Node, path: &Path) -> Result<Vector3<f64>, String> {
    let v: Vec<f64> = numbers(node, path)?;
    if v.len() != 3 {
        return Err(format!(
            "{}: line {}: {} needs 3 numbers, got {}",
            path.display(),
            node.line,
            node.label(),
            v.len()
        ));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

fn numbers(node: &Node, path: &Path) -> Result<Vec<f64>, String> {
    node.text
        .split_whitespace()
        .map(|s| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    format!(
                        "{}: line {}: {}: '{s}' is not a finite number",
                        path.display(),
                        node.line,
                        node.label()
                    )
                })
        })
        .collect()
}

fn need<'a>(node: &'a Node, name: &str, path: &Path) -> Result<&'a Node, String> {
    node.child(name).ok_or_else(|| {
        format!(
            "{}: line {}: {} has no <{name}>",
            path.display(),
            node.line,
            node.label()
        )
    })
}

fn parse_function(node: &Node, path: &Path) -> Result<Function, String> {
    let err = |msg: String| {
        format!(
            "{}: line {}: {}: {msg}",
            path.display(),
            node.line,
            node.label()
        )
    };
    Ok(match node.name.as_str() {
        "Constant" => {
            let v = numbers(need(node, "value", path)?, path)?;
            Function::Constant(*v.first().ok_or_else(|| err("empty <value>".into()))?)
        }
        "LinearFunction" => {
            let c = numbers(need(node, "coefficients", path)?, path)?;
            if c.len() != 2 {
                return Err(err(format!(
                    "needs 2 coefficients (slope, intercept), got {}",
                    c.len()
                )));
            }
            Function::Linear {
                slope: c[0],
                intercept: c[1],
            }
        }
        "SimmSpline" | "NaturalCubicSpline" => {
            let x = numbers(need(node, "x", path)?, path)?;
            let y = numbers(need(node, "y", path)?, path)?;
            let ends = if node.name == "SimmSpline" {
                SplineEnds::Simm
            } else {
                SplineEnds::Natural
            };
            Function::Spline(CubicSpline::new(x, y, ends).map_err(err)?)
        }
        "PolynomialFunction" => {
            Function::Polynomial(numbers(need(node, "coefficients", path)?, path)?)
        }
        "MultiplierFunction" => {
            let inner = need(node, "function", path)?;
            let f = inner
                .elements()
                .next()
                .ok_or_else(|| err("empty <function>".into()))?;
            let scale = match node.child("scale") {
                Some(s) => *numbers(s, path)?.first().unwrap_or(&1.0),
                None => 1.0,
            };
            Function::Multiplier(Box::new(parse_function(f, path)?), scale)
        }
        other => {
            return Err(err(format!(
                "unsupported function '{other}' (supported: Constant, LinearFunction, SimmSpline, \
                 NaturalCubicSpline, PolynomialFunction, MultiplierFunction)"
            )))
        }
    })
}

/// The last component of a frame path ("/bodyset/pelvis", "../pelvis", "pelvis_offset").
fn last_component(s: &str) -> &str {
    s.trim().rsplit('/').next().unwrap_or("")
}

impl Model {
    pub fn read(path: &Path) -> Result<Self, String> {
        Self::parse(&super::read_text(path)?, path)
    }

    pub fn parse(text: &str, path: &Path) -> Result<Self, String> {
        let root = parse_xml(text, path)?;
        let doc = root.child("OpenSimDocument").ok_or_else(|| {
            format!(
                "{}: no <OpenSimDocument>: not an .osim file",
                path.display()
            )
        })?;
        let model = need(doc, "Model", path)?;
        let objects = |set: &str| -> Vec<&Node> {
            model
                .child(set)
                .and_then(|s| s.child("objects"))
                .map(|o| o.elements().collect())
                .unwrap_or_default()
        };
        let gravity = match model
            .child("Ground")
            .or(Some(model))
            .and_then(|_| model.child("gravity"))
        {
            Some(g) => vec3(g, path)?,
            None => Vector3::new(0.0, -9.80665, 0.0),
        };
        let mut bodies = Vec::new();
        for b in objects("BodySet") {
            if b.child("Joint").is_some() {
                return Err(format!(
                    "{}: line {}: {} holds its joint: an OpenSim 3 model; open and save it in OpenSim 4",
                    path.display(), b.line, b.label()
                ));
            }
            let mass = numbers(need(b, "mass", path)?, path)?;
            bodies.push(Body {
                name: b.attr_name.clone().unwrap_or_default(),
                mass: *mass.first().unwrap_or(&0.0),
                mass_center: match b.child("mass_center") {
                    Some(c) => vec3(c, path)?,
                    None => Vector3::zeros(),
                },
            });
        }
        let body_index = |name: &str, node: &Node| -> Result<Option<usize>, String> {
            if name == "ground" {
                return Ok(None);
            }
            bodies
                .iter()
                .position(|b| b.name == name)
                .map(Some)
                .ok_or_else(|| {
                    format!(
                        "{}: line {}: {}: unknown body or frame '{name}'",
                        path.display(),
                        node.line,
                        node.label()
                    )
                })
        };
        let mut joints = Vec::new();
        let mut coordinates: Vec<Coordinate> = Vec::new();
        for j in objects("JointSet") {
            let jname = j.attr_name.clone().unwrap_or_default();
            let jerr = |line: usize, msg: String| {
                format!("{}: line {line}: {}: {msg}", path.display(), j.label())
            };
            // The joint's own offset frames.
            let mut frames: HashMap<String, (Option<usize>, Transform)> = HashMap::new();
            if let Some(fs) = j.child("frames") {
                for f in fs.elements() {
                    let parent = last_component(&need(f, "socket_parent", path)?.text).to_string();
                    let t = match f.child("translation") {
                        Some(n) => vec3(n, path)?,
                        None => Vector3::zeros(),
                    };
                    let o = match f.child("orientation") {
                        Some(n) => vec3(n, path)?,
                        None => Vector3::zeros(),
                    };
                    frames.insert(
                        f.attr_name.clone().unwrap_or_default(),
                        (body_index(&parent, f)?, Transform::offset(t, o)),
                    );
                }
            }
            let socket = |s: &str| -> Result<(Option<usize>, Transform), String> {
                let node = need(j, s, path)?;
                let name = last_component(&node.text);
                match frames.get(name) {
                    Some(f) => Ok(*f),
                    None => Ok((body_index(name, node)?, Transform::IDENTITY)),
                }
            };
            let (parent, parent_frame) = socket("socket_parent_frame")?;
            let (child, child_frame) = socket("socket_child_frame")?;
            let child = child.ok_or_else(|| jerr(j.line, "the child frame is ground".into()))?;
            let joint_index = joints.len();
            let mut own = Vec::new();
            if let Some(cs) = j.child("coordinates") {
                for c in cs.elements().filter(|c| c.name == "Coordinate") {
                    let name = c.attr_name.clone().unwrap_or_default();
                    if coordinates.iter().any(|x| x.name == name) {
                        return Err(jerr(
                            c.line,
                            format!("coordinate '{name}' is defined twice"),
                        ));
                    }
                    own.push(coordinates.len());
                    coordinates.push(Coordinate {
                        name,
                        joint: joint_index,
                        rotational: true,
                    });
                }
            }
            let kind = j.name.clone();
            let fixed = |rot: bool, a: [f64; 3], k: usize| -> Result<Axis, String> {
                let c = *own
                    .get(k)
                    .ok_or_else(|| jerr(j.line, format!("a {kind} needs {} coordinates", k + 1)))?;
                Ok(Axis {
                    rotation: rot,
                    axis: Vector3::from(a),
                    coordinate: Some(c),
                    function: Function::Linear {
                        slope: 1.0,
                        intercept: 0.0,
                    },
                })
            };
            let (x, y, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
            let axes = match kind.as_str() {
                "WeldJoint" => vec![],
                "PinJoint" => vec![fixed(true, z, 0)?],
                "SliderJoint" => vec![fixed(false, x, 0)?],
                "PlanarJoint" => vec![fixed(true, z, 0)?, fixed(false, x, 1)?, fixed(false, y, 2)?],
                "UniversalJoint" => vec![fixed(true, x, 0)?, fixed(true, y, 1)?],
                "GimbalJoint" => vec![fixed(true, x, 0)?, fixed(true, y, 1)?, fixed(true, z, 2)?],
                "CustomJoint" => {
                    let st = need(j, "SpatialTransform", path)?;
                    let mut axes = Vec::new();
                    for ta in st.elements().filter(|t| t.name == "TransformAxis") {
                        let label = ta.attr_name.clone().unwrap_or_default();
                        let rotation = label.starts_with("rotation");
                        if !rotation && !label.starts_with("translation") {
                            return Err(jerr(ta.line, format!("TransformAxis '{label}' is neither rotationN nor translationN")));
                        }
                        let names: Vec<&str> = ta.child("coordinates").map(|c| c.text.split_whitespace().collect()).unwrap_or_default();
                        if names.len() > 1 {
                            return Err(jerr(ta.line, format!("TransformAxis '{label}' depends on {} coordinates (supported: one)", names.len())));
                        }
                        let coordinate = match names.first() {
                            Some(n) => Some(own.iter().copied().find(|&k| coordinates[k].name == *n).ok_or_else(|| {
                                jerr(ta.line, format!("TransformAxis '{label}': unknown coordinate '{n}' (not one of this joint's)"))
                            })?),
                            None => None,
                        };
                        let axis = vec3(need(ta, "axis", path)?, path)?;
                        let fnode = ta.elements().find(|c| !matches!(c.name.as_str(), "coordinates" | "axis")).ok_or_else(|| {
                            jerr(ta.line, format!("TransformAxis '{label}' has no function"))
                        })?;
                        let function = parse_function(fnode, path)?;
                        axes.push(Axis { rotation, axis, coordinate, function });
                    }
                    // A coordinate that drives only translations is in metres.
                    for &c in &own {
                        let rotates = axes.iter().any(|a| a.rotation && a.coordinate == Some(c));
                        let translates = axes.iter().any(|a| !a.rotation && a.coordinate == Some(c));
                        coordinates[c].rotational = rotates || !translates;
                    }
                    axes
                }
                other => return Err(jerr(j.line, format!("unsupported joint type '{other}' (supported: WeldJoint, PinJoint, SliderJoint, PlanarJoint, UniversalJoint, GimbalJoint, CustomJoint)"))),
            };
            if matches!(kind.as_str(), "SliderJoint") {
                coordinates[own[0]].rotational = false;
            }
            if kind == "PlanarJoint" {
                coordinates[own[1]].rotational = false;
                coordinates[own[2]].rotational = false;
            }
            joints.push(Joint {
                name: jname,
                kind,
                parent,
                child,
                parent_frame,
                child_frame,
                coordinates: own,
                axes,
            });
        }
        // Order: a joint after the joint that places its parent body.
        let mut placed = vec![false; bodies.len()];
        let mut order = Vec::new();
        let mut progress = true;
        while progress {
            progress = false;
            for (k, j) in joints.iter().enumerate() {
                if !order.contains(&k) && j.parent.is_none_or(|p| placed[p]) {
                    placed[j.child] = true;
                    order.push(k);
                    progress = true;
                }
            }
        }
        if order.len() != joints.len() {
            let j = joints
                .iter()
                .enumerate()
                .find(|(k, _)| !order.contains(k))
                .map(|(_, j)| j.name.clone())
                .unwrap_or_default();
            return Err(format!(
                "{}: joint '{j}' is not connected to ground (a loop or a missing parent)",
                path.display()
            ));
        }
        let mut markers = Vec::new();
        for m in objects("MarkerSet") {
            let parent = last_component(&need(m, "socket_parent_frame", path)?.text).to_string();
            if let Some(body) = body_index(&parent, m)? {
                markers.push(Marker {
                    name: m.attr_name.clone().unwrap_or_default(),
                    body,
                    location: vec3(need(m, "location", path)?, path)?,
                });
            }
        }
        Ok(Model {
            path: path.to_owned(),
            bodies,
            joints,
            coordinates,
            markers,
            gravity,
            order,
        })
    }

    pub fn coordinate(&self, name: &str) -> Result<usize, String> {
        self.coordinates
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| {
                format!(
                    "{}: unknown coordinate '{name}' (the model has: {})",
                    self.path.display(),
                    self.coordinates
                        .iter()
                        .map(|c| c.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
    }

    pub fn body(&self, name: &str) -> Result<usize, String> {
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .ok_or_else(|| format!("{}: unknown body '{name}'", self.path.display()))
    }

    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// X_FM of joint `k` at coordinate values `q` (rad, m; indexed like `coordinates`).
    pub fn joint_transform(&self, k: usize, q: &[f64]) -> Transform {
        let j = &self.joints[k];
        let mut r = Matrix3::identity();
        let mut p = Vector3::zeros();
        for a in &j.axes {
            let v = a.function.eval(a.coordinate.map_or(0.0, |c| q[c]));
            if a.rotation {
                if let Some(axis) = Unit::try_new(a.axis, 1e-12) {
                    r *= Rotation3::from_axis_angle(&axis, v).matrix();
                }
            } else {
                p += v * a.axis;
            }
        }
        Transform { r, p }
    }

    /// The pose of every body in ground at coordinate values `q`.
    pub fn body_poses(&self, q: &[f64]) -> Vec<Transform> {
        let mut pose = vec![Transform::IDENTITY; self.bodies.len()];
        for &k in &self.order {
            let j = &self.joints[k];
            let parent = j.parent.map_or(Transform::IDENTITY, |p| pose[p]);
            pose[j.child] = parent
                .then(&j.parent_frame)
                .then(&self.joint_transform(k, q))
                .then(&j.child_frame.inverse());
        }
        pose
    }

    /// The joint centre (the child frame's origin) of joint `k` in ground.
    pub fn joint_centre(&self, poses: &[Transform], k: usize) -> Vector3<f64> {
        let j = &self.joints[k];
        poses[j.child].then(&j.child_frame).p
    }

    /// Bodies in the subtree of `body` (itself included).
    pub fn subtree(&self, body: usize) -> Vec<usize> {
        let mut out = vec![body];
        let mut i = 0;
        while i < out.len() {
            let b = out[i];
            out.extend(
                self.joints
                    .iter()
                    .filter(|j| j.parent == Some(b))
                    .map(|j| j.child),
            );
            i += 1;
        }
        out
    }

    /// The joint whose child is `body`.
    pub fn joint_of_child(&self, body: usize) -> Option<usize> {
        self.joints.iter().position(|j| j.child == body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ground → a (CustomJoint: rotation about z by q, then 0.5 m along the parent's y)
    /// → b (PinJoint about the z of a frame 1 m along a's x, turned 90° about a's x, so the
    /// pin axis is a's −y in 3-D).
    const OSIM: &str = r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="t">
<gravity>0 -9.80665 0</gravity>
<BodySet><objects>
<Body name="a"><mass>2</mass><mass_center>0.5 0 0</mass_center></Body>
<Body name="b"><mass>1.5</mass><mass_center>0 0 0</mass_center></Body>
</objects></BodySet>
<JointSet><objects>
<CustomJoint name="j1">
  <socket_parent_frame>/ground</socket_parent_frame>
  <socket_child_frame>a_offset</socket_child_frame>
  <coordinates><Coordinate name="q1"></Coordinate></coordinates>
  <frames><PhysicalOffsetFrame name="a_offset"><socket_parent>/bodyset/a</socket_parent>
    <translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames>
  <SpatialTransform>
    <TransformAxis name="rotation1"><coordinates>q1</coordinates><axis>0 0 1</axis>
      <LinearFunction name="function"><coefficients> 1 0</coefficients></LinearFunction></TransformAxis>
    <TransformAxis name="rotation2"><coordinates></coordinates><axis>1 0 0</axis>
      <Constant name="function"><value>0</value></Constant></TransformAxis>
    <TransformAxis name="translation2"><coordinates></coordinates><axis>0 1 0</axis>
      <MultiplierFunction name="function"><function><Constant><value>0.25</value></Constant></function><scale>2</scale></MultiplierFunction></TransformAxis>
  </SpatialTransform>
</CustomJoint>
<PinJoint name="j2">
  <socket_parent_frame>a_pin</socket_parent_frame>
  <socket_child_frame>/bodyset/b</socket_child_frame>
  <coordinates><Coordinate name="q2"></Coordinate></coordinates>
  <frames><PhysicalOffsetFrame name="a_pin"><socket_parent>/bodyset/a</socket_parent>
    <translation>1 0 0</translation><orientation>1.5707963267948966 0 0</orientation></PhysicalOffsetFrame></frames>
</PinJoint>
</objects></JointSet>
<MarkerSet><objects><Marker name="m"><socket_parent_frame>/bodyset/b</socket_parent_frame><location>0.2 0 0</location></Marker></objects></MarkerSet>
</Model></OpenSimDocument>"#;

    #[test]
    fn custom_and_pin_joints_place_the_bodies() {
        let m = Model::parse(OSIM, Path::new("t.osim")).unwrap();
        assert_eq!(m.total_mass(), 3.5);
        assert_eq!(m.gravity, Vector3::new(0.0, -9.80665, 0.0));
        let (q1, q2) = (m.coordinate("q1").unwrap(), m.coordinate("q2").unwrap());
        let mut q = vec![0.0; 2];
        q[q1] = std::f64::consts::FRAC_PI_2;
        q[q2] = std::f64::consts::FRAC_PI_2;
        let poses = m.body_poses(&q);
        // a: origin 0.5 m up, its x axis along ground y.
        assert!((poses[0].p - Vector3::new(0.0, 0.5, 0.0)).norm() < 1e-12);
        // b's origin: 1 m along a's x = ground (0, 1.5, 0).
        let j2 = m.joints.iter().position(|j| j.name == "j2").unwrap();
        assert!((m.joint_centre(&poses, j2) - Vector3::new(0.0, 1.5, 0.0)).norm() < 1e-12);
        // The pin axis is a's −y = ground +x; b's x (= the pin frame's x = a's x = ground y)
        // turned 90° about ground +x → ground +z. The marker 0.2 m along it:
        let mk = &m.markers[0];
        let p = poses[mk.body].apply(&mk.location);
        assert!((p - Vector3::new(0.0, 1.5, 0.2)).norm() < 1e-12, "{p}");
    }

    #[test]
    fn bad_models_name_the_line_and_cause() {
        let e = Model::parse(
            &OSIM.replace("<axis>0 0 1</axis>", "<axis>0 0</axis>"),
            Path::new("t.osim"),
        )
        .unwrap_err();
        assert_eq!(e, "t.osim: line 16: <axis> needs 3 numbers, got 2");
        let e =
            Model::parse(&OSIM.replace("PinJoint", "BallJoint"), Path::new("t.osim")).unwrap_err();
        assert!(e.contains("unsupported joint type 'BallJoint'"), "{e}");
        let e = Model::parse(
            &OSIM.replace(
                "<coordinates>q1</coordinates>",
                "<coordinates>q9</coordinates>",
            ),
            Path::new("t.osim"),
        )
        .unwrap_err();
        assert!(e.starts_with("t.osim: line 16: <CustomJoint name=\"j1\">: TransformAxis 'rotation1': unknown coordinate 'q9'"), "{e}");
        let e = Model::parse(
            &OSIM.replace("/bodyset/b</socket_child", "/bodyset/c</socket_child"),
            Path::new("t.osim"),
        )
        .unwrap_err();
        assert!(e.contains("unknown body or frame 'c'"), "{e}");
    }
}
