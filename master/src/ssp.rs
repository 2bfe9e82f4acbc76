//! SSP 1.0 packages (System Structure and Parameterization, Modelica Association): the
//! subset this project writes and reads — one flat system of FMU components with typed
//! connectors, connections, units, a default experiment, and parameter sets (.ssv files
//! referenced through ssd:ParameterBindings). Written and read with quick-xml.

use std::collections::HashMap;
use std::fs::File;
use std::io::{Read, Write};
use std::path::Path;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::{Reader, Writer, XmlVersion};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

use crate::{MasterError, Result};

pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
pub const NS_OMS: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConnectorKind {
    Input,
    Output,
}

impl ConnectorKind {
    fn as_str(self) -> &'static str {
        match self {
            ConnectorKind::Input => "input",
            ConnectorKind::Output => "output",
        }
    }
}

/// A Real connector of a component (the only type the system uses).
#[derive(Clone, Debug, PartialEq)]
pub struct Connector {
    pub name: String,
    pub kind: ConnectorKind,
    pub unit: Option<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub name: String,
    /// Path of the .fmu inside the package, e.g. resources/KneeMotor.fmu.
    pub source: String,
    pub connectors: Vec<Connector>,
    /// Sources of the .ssv files bound to this component (bare variable names), in order.
    pub parameter_bindings: Vec<String>,
}

/// startElement.startConnector → endElement.endConnector.
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

/// An SI unit: name and exponents of kg, m, s, A, rad.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub name: String,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub rad: i32,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ParameterValue {
    Real { value: f64, unit: Option<String> },
    Integer(i32),
    Boolean(bool),
}

/// One .ssv file: parameter names are `<Component>.<variable>`.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterSet {
    pub name: String,
    pub description: Option<String>,
    pub parameters: Vec<(String, ParameterValue)>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: f64,
}

/// The OMSimulator fixed-step master annotation on the system.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedStep {
    pub step_size: f64,
    pub tolerance: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SystemStructure {
    pub name: String,
    pub description: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub units: Vec<Unit>,
    pub experiment: Option<Experiment>,
    pub fixed_step: Option<FixedStep>,
    /// Sources (package paths) of the .ssv files bound to the system, in order.
    pub parameter_bindings: Vec<String>,
}

struct Xml {
    w: Writer<Vec<u8>>,
}

impl Xml {
    fn new() -> Self {
        let mut x = Xml {
            w: Writer::new_with_indent(Vec::new(), b' ', 2),
        };
        x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
        x
    }
    fn element(name: &str, attrs: &[(&str, String)]) -> BytesStart<'static> {
        let mut e = BytesStart::new(name.to_string());
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        e
    }
    fn start(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.event(Event::Start(Self::element(name, attrs)));
    }
    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.event(Event::Empty(Self::element(name, attrs)));
    }
    fn end(&mut self, name: &str) {
        self.event(Event::End(BytesEnd::new(name.to_string())));
    }
    fn event(&mut self, e: Event) {
        // Writing into a Vec<u8> cannot fail.
        self.w.write_event(e).expect("in-memory XML write");
    }
    fn finish(self) -> String {
        let mut s = String::from_utf8(self.w.into_inner()).expect("quick-xml writes UTF-8");
        s.push('\n');
        s
    }
}

/// Shortest round-trip representation (a valid xs:double).
fn real_text(v: f64) -> String {
    format!("{v:?}")
}

/// SystemStructure.ssd.
pub fn write_ssd(s: &SystemStructure) -> String {
    let mut x = Xml::new();
    x.start(
        "ssd:SystemStructureDescription",
        &[
            ("xmlns:ssc", NS_SSC.into()),
            ("xmlns:ssd", NS_SSD.into()),
            ("xmlns:ssv", NS_SSV.into()),
            ("xmlns:oms", NS_OMS.into()),
            ("name", s.name.clone()),
            ("version", "1.0".into()),
        ],
    );
    x.start(
        "ssd:System",
        &[
            ("name", s.name.clone()),
            ("description", s.description.clone()),
        ],
    );
    if !s.parameter_bindings.is_empty() {
        x.start("ssd:ParameterBindings", &[]);
        for src in &s.parameter_bindings {
            x.empty("ssd:ParameterBinding", &[("source", src.clone())]);
        }
        x.end("ssd:ParameterBindings");
    }
    x.start("ssd:Elements", &[]);
    for c in &s.components {
        x.start(
            "ssd:Component",
            &[
                ("name", c.name.clone()),
                ("type", "application/x-fmu-sharedlibrary".into()),
                ("source", c.source.clone()),
            ],
        );
        x.start("ssd:Connectors", &[]);
        for k in &c.connectors {
            x.start(
                "ssd:Connector",
                &[("name", k.name.clone()), ("kind", k.kind.as_str().into())],
            );
            match &k.unit {
                Some(u) => x.empty("ssc:Real", &[("unit", u.clone())]),
                None => x.empty("ssc:Real", &[]),
            }
            x.end("ssd:Connector");
        }
        x.end("ssd:Connectors");
        if !c.parameter_bindings.is_empty() {
            x.start("ssd:ParameterBindings", &[]);
            for src in &c.parameter_bindings {
                x.empty("ssd:ParameterBinding", &[("source", src.clone())]);
            }
            x.end("ssd:ParameterBindings");
        }
        x.end("ssd:Component");
    }
    x.end("ssd:Elements");
    if !s.connections.is_empty() {
        x.start("ssd:Connections", &[]);
        for c in &s.connections {
            x.empty(
                "ssd:Connection",
                &[
                    ("startElement", c.start_element.clone()),
                    ("startConnector", c.start_connector.clone()),
                    ("endElement", c.end_element.clone()),
                    ("endConnector", c.end_connector.clone()),
                ],
            );
        }
        x.end("ssd:Connections");
    }
    if let Some(f) = s.fixed_step {
        x.start("ssd:Annotations", &[]);
        x.start("ssc:Annotation", &[("type", "org.openmodelica".into())]);
        x.start("oms:Annotations", &[]);
        x.start("oms:SimulationInformation", &[]);
        x.empty(
            "oms:FixedStepMaster",
            &[
                ("description", "oms-ma".into()),
                ("stepSize", real_text(f.step_size)),
                ("absoluteTolerance", real_text(f.tolerance)),
                ("relativeTolerance", real_text(f.tolerance)),
            ],
        );
        x.end("oms:SimulationInformation");
        x.end("oms:Annotations");
        x.end("ssc:Annotation");
        x.end("ssd:Annotations");
    }
    x.end("ssd:System");
    if !s.units.is_empty() {
        x.start("ssd:Units", &[]);
        for u in &s.units {
            x.start("ssc:Unit", &[("name", u.name.clone())]);
            let mut a = Vec::new();
            for (k, v) in [
                ("kg", u.kg),
                ("m", u.m),
                ("s", u.s),
                ("A", u.a),
                ("rad", u.rad),
            ] {
                if v != 0 {
                    a.push((k, v.to_string()));
                }
            }
            x.empty("ssc:BaseUnit", &a);
            x.end("ssc:Unit");
        }
        x.end("ssd:Units");
    }
    if let Some(e) = s.experiment {
        x.empty(
            "ssd:DefaultExperiment",
            &[
                ("startTime", real_text(e.start_time)),
                ("stopTime", real_text(e.stop_time)),
            ],
        );
    }
    x.end("ssd:SystemStructureDescription");
    x.finish()
}

/// One .ssv file.
pub fn write_ssv(p: &ParameterSet) -> String {
    let mut x = Xml::new();
    let mut attrs = vec![
        ("xmlns:ssc", NS_SSC.to_string()),
        ("xmlns:ssv", NS_SSV.to_string()),
        ("version", "1.0".into()),
        ("name", p.name.clone()),
    ];
    if let Some(d) = &p.description {
        attrs.push(("description", d.clone()));
    }
    x.start("ssv:ParameterSet", &attrs);
    x.start("ssv:Parameters", &[]);
    for (name, value) in &p.parameters {
        x.start("ssv:Parameter", &[("name", name.clone())]);
        match value {
            ParameterValue::Real { value, unit } => {
                let mut a = vec![("value", real_text(*value))];
                if let Some(u) = unit {
                    a.push(("unit", u.clone()));
                }
                x.empty("ssv:Real", &a);
            }
            ParameterValue::Integer(v) => x.empty("ssv:Integer", &[("value", v.to_string())]),
            ParameterValue::Boolean(v) => x.empty("ssv:Boolean", &[("value", v.to_string())]),
        }
        x.end("ssv:Parameter");
    }
    x.end("ssv:Parameters");
    x.end("ssv:ParameterSet");
    x.finish()
}

/// Writes the package: SystemStructure.ssd plus `files` (package path, bytes), replacing
/// an existing file atomically.
pub fn write_ssp(path: &Path, ssd: &SystemStructure, files: &[(String, Vec<u8>)]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let io =
        |what: &str, e: std::io::Error| MasterError::io(format!("{what} {}", path.display()), e);
    // A private temporary file beside the target, renamed over it when complete.
    let tmp =
        tempfile::NamedTempFile::new_in(dir).map_err(|e| io("cannot create a file beside", e))?;
    let file = tmp.reopen().map_err(|e| io("cannot write", e))?;
    let mut z = ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let zerr = |e: zip::result::ZipError| MasterError::Archive(format!("{}: {e}", path.display()));
    z.start_file("SystemStructure.ssd", opts).map_err(zerr)?;
    z.write_all(write_ssd(ssd).as_bytes())
        .map_err(|e| io("cannot write", e))?;
    for (name, bytes) in files {
        // The FMUs are zip archives already: store them.
        let o = if name.ends_with(".fmu") {
            opts.compression_method(CompressionMethod::Stored)
        } else {
            opts
        };
        z.start_file(name.as_str(), o).map_err(zerr)?;
        z.write_all(bytes).map_err(|e| io("cannot write", e))?;
    }
    z.finish().map_err(zerr)?;
    // The temporary file is private (0600); the package is as readable as the FMUs.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o644))
            .map_err(|e| io("cannot set the permissions of", e))?;
    }
    tmp.persist(path)
        .map_err(|e| io("cannot replace", e.error))?;
    Ok(())
}

fn ssp_err(m: impl Into<String>) -> MasterError {
    MasterError::Archive(m.into())
}

/// Largest file [`read_entry`] reads (bytes). The .ssd and .ssv files are a few KB; the
/// bound keeps an entry that inflates to gigabytes (a zip bomb: 200 MB from 200 KB) out of
/// memory, whatever size the archive declares for it.
pub const MAX_ENTRY_BYTES: u64 = 16 << 20;

/// Reads a file of the package (a system description or parameter set: at most
/// [`MAX_ENTRY_BYTES`]).
pub fn read_entry(ssp: &Path, name: &str) -> Result<Vec<u8>> {
    let f = File::open(ssp)
        .map_err(|e| MasterError::io(format!("cannot open {}", ssp.display()), e))?;
    let mut z = ZipArchive::new(f).map_err(|e| ssp_err(format!("{}: {e}", ssp.display())))?;
    let entry = z
        .by_name(name)
        .map_err(|e| ssp_err(format!("{}: no {name}: {e}", ssp.display())))?;
    let too_large = || {
        ssp_err(format!(
            "{}: {name} is larger than {} MiB (a system description or parameter set is a \
             few KB)",
            ssp.display(),
            MAX_ENTRY_BYTES >> 20
        ))
    };
    if entry.size() > MAX_ENTRY_BYTES {
        return Err(too_large());
    }
    let mut out = Vec::new();
    entry
        .take(MAX_ENTRY_BYTES + 1)
        .read_to_end(&mut out)
        .map_err(|e| MasterError::io(format!("cannot read {name} in {}", ssp.display()), e))?;
    if out.len() as u64 > MAX_ENTRY_BYTES {
        return Err(too_large());
    }
    Ok(out)
}

type Attrs = HashMap<String, String>;

fn attributes(e: &BytesStart<'_>) -> Result<Attrs> {
    let mut map = HashMap::new();
    for a in e.attributes() {
        let a = a.map_err(|err| ssp_err(format!("bad attribute: {err}")))?;
        let key = a.key.local_name().as_ref().to_string();
        let value = a
            .normalized_value(XmlVersion::Implicit1_0)
            .map_err(|err| ssp_err(format!("bad value of {key}: {err}")))?
            .into_owned();
        map.insert(key, value);
    }
    Ok(map)
}

/// Deepest element nesting [`read_ssd`] and [`read_ssv`] accept. The files nest 7 deep;
/// the bound leaves room for annotations and keeps the per-element path copy from making a
/// deeply nested document quadratic (16 MiB of `<a>` would take hours).
pub const MAX_XML_DEPTH: usize = 100;

/// Walks the document: `visit(path of local names, attributes)` for every element.
fn walk(xml: &str, mut visit: impl FnMut(&[String], &Attrs) -> Result<()>) -> Result<()> {
    let mut reader = Reader::from_str(xml);
    let mut path: Vec<String> = Vec::new();
    loop {
        let event = reader.read_event().map_err(|e| {
            ssp_err(format!(
                "XML error at byte {}: {e}",
                reader.error_position()
            ))
        })?;
        let mut enter = |path: &mut Vec<String>, e: &BytesStart<'_>| {
            if path.len() == MAX_XML_DEPTH {
                return Err(ssp_err(format!(
                    "XML error at byte {}: elements nested deeper than {MAX_XML_DEPTH}",
                    reader.buffer_position()
                )));
            }
            path.push(e.local_name().as_ref().to_string());
            visit(path, &attributes(e)?)
        };
        match event {
            Event::Start(e) => enter(&mut path, &e)?,
            Event::Empty(e) => {
                enter(&mut path, &e)?;
                path.pop();
            }
            Event::End(_) => {
                path.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(())
}

fn need<'a>(a: &'a Attrs, key: &str, what: &str) -> Result<&'a str> {
    a.get(key)
        .map(String::as_str)
        .ok_or_else(|| ssp_err(format!("<{what}> without {key}")))
}

fn number(s: &str, what: &str) -> Result<f64> {
    s.trim()
        .parse()
        .map_err(|_| ssp_err(format!("{what}: '{s}' is not a number")))
}

/// Parses SystemStructure.ssd (one flat system of components).
pub fn read_ssd(xml: &str) -> Result<SystemStructure> {
    let mut s = SystemStructure {
        name: String::new(),
        description: String::new(),
        components: Vec::new(),
        connections: Vec::new(),
        units: Vec::new(),
        experiment: None,
        fixed_step: None,
        parameter_bindings: Vec::new(),
    };
    walk(xml, |path, a| {
        let p: Vec<&str> = path.iter().map(String::as_str).collect();
        match p.as_slice() {
            ["SystemStructureDescription"] => {
                s.name = need(a, "name", "SystemStructureDescription")?.to_string();
                if a.get("version").map(String::as_str) != Some("1.0") {
                    return Err(ssp_err("only SSP version 1.0 is supported"));
                }
            }
            ["SystemStructureDescription", "System"] => {
                s.description = a.get("description").cloned().unwrap_or_default();
            }
            [.., "System", "Elements", "System"] => {
                return Err(ssp_err("nested systems are not supported"));
            }
            [_, "System", "ParameterBindings", "ParameterBinding"] => {
                let src = a
                    .get("source")
                    .ok_or_else(|| ssp_err("inline parameter values are not supported"))?;
                if a.get("prefix").is_some_and(|x| !x.is_empty()) {
                    return Err(ssp_err("parameter binding prefixes are not supported"));
                }
                s.parameter_bindings.push(src.clone());
            }
            [_, "System", "Elements", "Component"] => {
                if let Some(t) = a.get("type") {
                    if t != "application/x-fmu-sharedlibrary" {
                        return Err(ssp_err(format!("component type {t} is not supported")));
                    }
                }
                s.components.push(Component {
                    name: need(a, "name", "Component")?.to_string(),
                    source: need(a, "source", "Component")?.to_string(),
                    connectors: Vec::new(),
                    parameter_bindings: Vec::new(),
                });
            }
            [_, "System", "Elements", "Component", "ParameterBindings", "ParameterBinding"] => {
                let src = a
                    .get("source")
                    .ok_or_else(|| ssp_err("inline parameter values are not supported"))?;
                if a.get("prefix").is_some_and(|x| !x.is_empty()) {
                    return Err(ssp_err("parameter binding prefixes are not supported"));
                }
                let c = s.components.last_mut().expect("inside a component");
                c.parameter_bindings.push(src.clone());
            }
            [_, "System", "Elements", "Component", "Connectors", "Connector"] => {
                let kind = match need(a, "kind", "Connector")? {
                    "input" => ConnectorKind::Input,
                    "output" => ConnectorKind::Output,
                    other => {
                        return Err(ssp_err(format!("connector kind {other} is not supported")))
                    }
                };
                let c = s.components.last_mut().expect("inside a component");
                c.connectors.push(Connector {
                    name: need(a, "name", "Connector")?.to_string(),
                    kind,
                    unit: None,
                });
            }
            [_, "System", "Elements", "Component", "Connectors", "Connector", ty] => {
                if *ty != "Real" {
                    return Err(ssp_err(format!("connector type {ty} is not supported")));
                }
                let c = s.components.last_mut().expect("inside a component");
                c.connectors.last_mut().expect("inside a connector").unit = a.get("unit").cloned();
            }
            [_, "System", "Connections", "Connection"] => {
                let el = |k: &str| -> Result<String> {
                    a.get(k).cloned().filter(|v| !v.is_empty()).ok_or_else(|| {
                        ssp_err("connections to system connectors are not supported")
                    })
                };
                s.connections.push(Connection {
                    start_element: el("startElement")?,
                    start_connector: need(a, "startConnector", "Connection")?.to_string(),
                    end_element: el("endElement")?,
                    end_connector: need(a, "endConnector", "Connection")?.to_string(),
                });
            }
            [.., "FixedStepMaster"] => {
                s.fixed_step = Some(FixedStep {
                    step_size: number(need(a, "stepSize", "FixedStepMaster")?, "stepSize")?,
                    tolerance: a
                        .get("relativeTolerance")
                        .map(|t| number(t, "relativeTolerance"))
                        .transpose()?
                        .unwrap_or(1e-4),
                });
            }
            ["SystemStructureDescription", "Units", "Unit"] => s.units.push(Unit {
                name: need(a, "name", "Unit")?.to_string(),
                kg: 0,
                m: 0,
                s: 0,
                a: 0,
                rad: 0,
            }),
            ["SystemStructureDescription", "Units", "Unit", "BaseUnit"] => {
                let u = s.units.last_mut().expect("inside a unit");
                let exp = |k: &str| a.get(k).and_then(|v| v.parse().ok()).unwrap_or(0);
                (u.kg, u.m, u.s, u.a, u.rad) =
                    (exp("kg"), exp("m"), exp("s"), exp("A"), exp("rad"));
            }
            ["SystemStructureDescription", "DefaultExperiment"] => {
                let t = |k: &str| a.get(k).map(|v| number(v, k)).transpose();
                s.experiment = Some(Experiment {
                    start_time: t("startTime")?.unwrap_or(0.0),
                    stop_time: t("stopTime")?.unwrap_or(1.0),
                });
            }
            _ => {}
        }
        Ok(())
    })?;
    if s.name.is_empty() {
        return Err(ssp_err("no <ssd:SystemStructureDescription> root"));
    }
    Ok(s)
}

/// Parses one .ssv file.
pub fn read_ssv(xml: &str) -> Result<ParameterSet> {
    let mut set = ParameterSet {
        name: String::new(),
        description: None,
        parameters: Vec::new(),
    };
    let mut current: Option<String> = None;
    walk(xml, |path, a| {
        let p: Vec<&str> = path.iter().map(String::as_str).collect();
        match p.as_slice() {
            ["ParameterSet"] => {
                set.name = need(a, "name", "ParameterSet")?.to_string();
                set.description = a.get("description").cloned();
            }
            ["ParameterSet", "Parameters", "Parameter"] => {
                current = Some(need(a, "name", "Parameter")?.to_string());
            }
            ["ParameterSet", "Parameters", "Parameter", ty] => {
                let name = current
                    .take()
                    .ok_or_else(|| ssp_err("a value outside <Parameter>"))?;
                let v = need(a, "value", ty)?;
                let value = match *ty {
                    "Real" => ParameterValue::Real {
                        value: number(v, &name)?,
                        unit: a.get("unit").cloned(),
                    },
                    "Integer" => ParameterValue::Integer(
                        v.trim()
                            .parse()
                            .map_err(|_| ssp_err(format!("{name}: '{v}' is not an integer")))?,
                    ),
                    "Boolean" => ParameterValue::Boolean(match v.trim() {
                        "true" | "1" => true,
                        "false" | "0" => false,
                        _ => return Err(ssp_err(format!("{name}: '{v}' is not a boolean"))),
                    }),
                    other => return Err(ssp_err(format!("{name}: type {other} is not supported"))),
                };
                set.parameters.push((name, value));
            }
            _ => {}
        }
        Ok(())
    })?;
    if set.name.is_empty() {
        return Err(ssp_err("no <ssv:ParameterSet> root"));
    }
    Ok(set)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An archive of `files` (name, bytes), deflated.
    fn archive(files: &[(&str, Vec<u8>)]) -> tempfile::NamedTempFile {
        let tmp = tempfile::NamedTempFile::new().unwrap();
        let mut z = ZipWriter::new(tmp.reopen().unwrap());
        let opts = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
        for (name, bytes) in files {
            z.start_file(*name, opts).unwrap();
            z.write_all(bytes).unwrap();
        }
        z.finish().unwrap();
        tmp
    }

    #[test]
    fn an_entry_that_inflates_beyond_the_bound_is_refused() {
        // 16 MiB + 1 of spaces after an XML declaration: about 16 KB deflated.
        let mut bomb = b"<?xml version=\"1.0\"?>".to_vec();
        bomb.resize(MAX_ENTRY_BYTES as usize + 1, b' ');
        let small = b"<?xml version=\"1.0\"?>\n".to_vec();
        let tmp = archive(&[("SystemStructure.ssd", bomb), ("small.ssv", small.clone())]);
        assert!(std::fs::metadata(tmp.path()).unwrap().len() < 100_000);
        let e = read_entry(tmp.path(), "SystemStructure.ssd").unwrap_err();
        assert!(e.to_string().contains("larger than 16 MiB"), "{e}");
        assert_eq!(read_entry(tmp.path(), "small.ssv").unwrap(), small);
        let e = crate::system::SspPackage::variants(tmp.path()).unwrap_err();
        assert!(e.to_string().contains("larger than 16 MiB"), "{e}");
    }

    #[test]
    fn an_entry_that_inflates_beyond_its_declared_size_is_refused() {
        // The bomb with both headers declaring 1 KB: refused (zip stops at the declared
        // size; read_entry's own bound is the second line of defence).
        let mut bomb = vec![b' '; MAX_ENTRY_BYTES as usize + 1];
        bomb[0] = b'<';
        let tmp = archive(&[("SystemStructure.ssd", bomb)]);
        let mut bytes = std::fs::read(tmp.path()).unwrap();
        let lie = 1024u32.to_le_bytes();
        bytes[22..26].copy_from_slice(&lie);
        let cd = bytes.windows(4).position(|w| w == b"PK\x01\x02").unwrap();
        bytes[cd + 24..cd + 28].copy_from_slice(&lie);
        std::fs::write(tmp.path(), &bytes).unwrap();
        let e = read_entry(tmp.path(), "SystemStructure.ssd").unwrap_err();
        assert!(e.to_string().contains("larger than"), "{e}");
    }

    #[test]
    fn xml_nested_deeper_than_the_bound_is_refused() {
        let ssd = |depth: usize| {
            format!(
                "<ssd:SystemStructureDescription name=\"S\" version=\"1.0\"><ssd:Annotations>{}{}\
                 </ssd:Annotations></ssd:SystemStructureDescription>",
                "<a>".repeat(depth - 2),
                "</a>".repeat(depth - 2)
            )
        };
        assert_eq!(read_ssd(&ssd(MAX_XML_DEPTH)).unwrap().name, "S");
        let e = read_ssd(&ssd(MAX_XML_DEPTH + 1)).unwrap_err();
        assert!(e.to_string().contains("nested deeper than 100"), "{e}");
        let ssv = format!("<ssv:ParameterSet name=\"P\">{}", "<a>".repeat(200_000));
        let e = read_ssv(&ssv).unwrap_err();
        assert!(e.to_string().contains("nested deeper than 100"), "{e}");
    }

    #[test]
    fn a_package_entry_outside_the_archive_or_a_link_is_refused() {
        // SspPackage unpacks the whole archive (the FMUs it runs) as the FMU importer
        // does: an entry that would land outside its directory is refused, not written.
        let ssd = b"<ssd:SystemStructureDescription name=\"S\" version=\"1.0\">\
                    </ssd:SystemStructureDescription>"
            .to_vec();
        let tmp = archive(&[
            ("SystemStructure.ssd", ssd.clone()),
            ("../escaped.txt", b"x".to_vec()),
        ]);
        let Err(e) = crate::system::SspPackage::open(tmp.path()) else {
            panic!("an entry outside the archive was accepted");
        };
        assert!(e.to_string().contains("unsafe path"), "{e}");
        let outside = tmp.path().parent().unwrap().join("escaped.txt");
        assert!(!outside.exists());
        let tmp = archive(&[("SystemStructure.ssd", ssd)]);
        let package = crate::system::SspPackage::open(tmp.path());
        assert_eq!(
            package.ok().map(|p| p.structure.name),
            Some("S".to_string())
        );
    }

    #[test]
    fn an_entry_of_exactly_the_bound_is_read() {
        let text = vec![b' '; MAX_ENTRY_BYTES as usize];
        let tmp = archive(&[("a.ssv", text.clone())]);
        assert_eq!(read_entry(tmp.path(), "a.ssv").unwrap(), text);
    }
}
