//! modelDescription.xml written with quick-xml from an FMU's variable table.
//!
//! The GUID is derived from the content: SHA-256 of the document rendered with an empty
//! guid attribute, formatted as a UUID. Any change to a variable, default or capability
//! therefore changes the GUID, and an FMU binary refuses a mismatching description.

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use sha2::{Digest, Sha256};

use super::units;
use super::variables::{Access, Causality, Variability, VariableTable};

/// Log categories every FMU of this crate declares (name, description).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Life-cycle events: instantiation, initialization, steps that need attention",
    ),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    ("logStatusDiscard", "Calls that returned fmi2Discard"),
    ("logStatusError", "Calls that returned fmi2Error"),
    ("logStatusFatal", "Calls that returned fmi2Fatal"),
    ("logAll", "Everything, including every call"),
];

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: f64,
}

/// The fixed facts of one FMU besides its variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FmuInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub default_experiment: DefaultExperiment,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
}

impl FmuInfo {
    /// An FMU of this crate: model name = identifier, one gait cycle at 1 ms by default,
    /// FMU states supported and serializable.
    pub const fn new(model_identifier: &'static str, description: &'static str) -> Self {
        FmuInfo {
            model_name: model_identifier,
            model_identifier,
            description,
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 0.987,
                step_size: 1e-3,
                tolerance: 1e-6,
            },
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
        }
    }
}

struct Xml {
    w: Writer<Vec<u8>>,
}

type Attributes<'a> = Vec<(&'a str, String)>;

impl Xml {
    /// A document with its XML declaration, indented by two spaces.
    fn new() -> Self {
        let mut x = Xml {
            w: Writer::new_with_indent(Vec::new(), b' ', 2),
        };
        x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
        x
    }
    /// The document's text, ending in a newline.
    fn finish(self) -> String {
        let mut text = String::from_utf8(self.w.into_inner()).expect("quick-xml writes UTF-8");
        text.push('\n');
        text
    }
    fn tag<'a>(name: &'a str, attrs: &[(&str, String)]) -> BytesStart<'a> {
        let mut e = BytesStart::new(name);
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        e
    }
    fn start(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.event(Event::Start(Self::tag(name, attrs)));
    }
    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.event(Event::Empty(Self::tag(name, attrs)));
    }
    fn end(&mut self, name: &str) {
        self.event(Event::End(BytesEnd::new(name)));
    }
    fn event(&mut self, e: Event) {
        // Writing into a Vec<u8> cannot fail.
        self.w.write_event(e).expect("in-memory XML write");
    }
}

fn real_text(v: f64) -> String {
    // Shortest representation that round-trips; valid xs:double.
    format!("{v:?}")
}

/// One variable as the document states it: the table entry with its start value already
/// read from the defaults. `render` is generic over the model only up to this point, so
/// the XML writer below exists once in the binary, not once per FMU (≈ 24 kB each).
struct Described<'a> {
    name: &'a str,
    value_reference: u32,
    description: &'a str,
    causality: Causality,
    variability: Variability,
    kind: Kind,
    start: Option<String>,
    depends_on: Option<&'a [&'static str]>,
}

enum Kind {
    Real {
        unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean,
    String,
}

/// The FMI version of a model description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

/// The value reference of `time`, the independent variable FMI 3.0 model descriptions
/// declare (FMI 2.0 ones do not): outside every FMU's own references.
pub const TIME_VALUE_REFERENCE: u32 = 1_000_000;

/// Renders the FMI 2.0 document with the given guid.
pub fn render<M>(info: &FmuInfo, table: &VariableTable<M>, defaults: &M, guid: &str) -> String {
    render_described(info, &describe(table, defaults), guid)
}

/// Renders the FMI 3.0 document with the given instantiation token.
pub fn render3<M>(info: &FmuInfo, table: &VariableTable<M>, defaults: &M, token: &str) -> String {
    render_described3(info, &describe(table, defaults), token)
}

/// The table's variables with their start values read from `defaults`.
fn describe<'a, M>(table: &'a VariableTable<M>, defaults: &M) -> Vec<Described<'a>> {
    table
        .variables
        .iter()
        .map(|v| {
            let start = v.has_start();
            let (kind, start) = match &v.access {
                Access::Float64 {
                    get,
                    unit,
                    min,
                    max,
                    ..
                } => (
                    Kind::Real {
                        unit: *unit,
                        min: *min,
                        max: *max,
                    },
                    start.then(|| real_text(get(defaults, v.index))),
                ),
                Access::Int32 { get, min, max, .. } => (
                    Kind::Integer {
                        min: *min,
                        max: *max,
                    },
                    start.then(|| get(defaults, v.index).to_string()),
                ),
                Access::Boolean { get, .. } => (
                    Kind::Boolean,
                    start.then(|| get(defaults, v.index).to_string()),
                ),
                Access::String { get, .. } => (Kind::String, start.then(|| get(defaults, v.index))),
            };
            Described {
                name: &v.name,
                value_reference: v.value_reference,
                description: &v.description,
                causality: v.causality,
                variability: v.variability,
                kind,
                start,
                depends_on: v.depends_on,
            }
        })
        .collect()
}

/// The attributes of the root element: FMI 2.0 names the content token `guid`, FMI 3.0
/// `instantiationToken` and has no event indicators to count.
fn root_attributes<'a>(info: &FmuInfo, version: FmiVersion, token: &str) -> Attributes<'a> {
    let (fmi_version, token_name) = match version {
        FmiVersion::V2 => ("2.0", "guid"),
        FmiVersion::V3 => ("3.0", "instantiationToken"),
    };
    let mut a = vec![
        ("fmiVersion", fmi_version.into()),
        ("modelName", info.model_name.into()),
        (token_name, token.into()),
        ("description", info.description.into()),
        (
            "generationTool",
            format!("kafo {}", env!("CARGO_PKG_VERSION")),
        ),
        ("variableNamingConvention", "structured".into()),
    ];
    if version == FmiVersion::V2 {
        a.push(("numberOfEventIndicators", "0".into()));
    }
    a
}

fn flag(b: bool) -> String {
    if b { "true" } else { "false" }.to_string()
}

/// The attributes every variable has in both versions, `initial` included.
fn variable_attributes<'a>(v: &Described) -> Attributes<'a> {
    let mut a = vec![
        ("name", v.name.to_string()),
        ("valueReference", v.value_reference.to_string()),
        ("description", v.description.to_string()),
        ("causality", v.causality.as_str().into()),
        ("variability", v.variability.as_str().into()),
    ];
    if matches!(v.causality, Causality::CalculatedParameter) {
        a.push(("initial", "calculated".into()));
    }
    a
}

/// The element of a variable's type in `version` (`Real` / `Float64`, ...), with its unit,
/// display unit and bounds appended to `a`; the start value is left to the caller.
fn type_element(kind: &Kind, version: FmiVersion, a: &mut Attributes) -> &'static str {
    let v2 = version == FmiVersion::V2;
    match kind {
        Kind::Real { unit, min, max } => {
            if let Some(u) = unit {
                a.push(("unit", (*u).to_string()));
                if let Some((dname, _)) = units::find(u).and_then(|d| d.display) {
                    a.push(("displayUnit", dname.to_string()));
                }
            }
            push_bounds(a, min.map(real_text), max.map(real_text));
            if v2 {
                "Real"
            } else {
                "Float64"
            }
        }
        Kind::Integer { min, max } => {
            push_bounds(a, min.map(|m| m.to_string()), max.map(|m| m.to_string()));
            if v2 {
                "Integer"
            } else {
                "Int32"
            }
        }
        Kind::Boolean => "Boolean",
        Kind::String => "String",
    }
}

fn push_bounds(a: &mut Attributes, min: Option<String>, max: Option<String>) {
    a.extend(min.map(|m| ("min", m)));
    a.extend(max.map(|m| ("max", m)));
}

/// Outputs and calculated parameters: the initial unknowns.
fn is_initial_unknown(v: &Described) -> bool {
    matches!(
        v.causality,
        Causality::Output | Causality::CalculatedParameter
    )
}

/// An output's `dependencies` attribute: each input it depends on as `key` finds it
/// (index in FMI 2.0, value reference in FMI 3.0).
fn push_dependencies(a: &mut Attributes, v: &Described, key: impl Fn(&str) -> Option<String>) {
    if let Some(deps) = &v.depends_on {
        let list: Vec<String> = deps.iter().filter_map(|n| key(n)).collect();
        a.push(("dependencies", list.join(" ")));
    }
}

fn render_described(info: &FmuInfo, variables: &[Described], guid: &str) -> String {
    let mut x = Xml::new();
    let nvars = variables.len();
    x.start(
        "fmiModelDescription",
        &root_attributes(info, FmiVersion::V2, guid),
    );
    x.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", info.model_identifier.into()),
            ("needsExecutionTool", "false".into()),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            ("canInterpolateInputs", "false".into()),
            ("maxOutputDerivativeOrder", "0".into()),
            ("canRunAsynchronuously", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", flag(info.can_get_and_set_fmu_state)),
            ("canSerializeFMUstate", flag(info.can_serialize_fmu_state)),
            ("providesDirectionalDerivative", "false".into()),
        ],
    );

    write_units_categories_experiment(&mut x, info, variables, FmiVersion::V2);

    x.start("ModelVariables", &[]);
    for (i, v) in variables.iter().enumerate() {
        x.event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " index {} ",
            i + 1
        ))));
        x.start("ScalarVariable", &variable_attributes(v));
        let mut a = Vec::new();
        let element = type_element(&v.kind, FmiVersion::V2, &mut a);
        if let Some(s) = &v.start {
            a.push(("start", s.clone()));
        }
        x.empty(element, &a);
        x.end("ScalarVariable");
    }
    x.end("ModelVariables");

    // ModelStructure: indices are 1-based positions in ModelVariables.
    let index_of = |name: &str| variables.iter().position(|v| v.name == name).map(|i| i + 1);
    x.start("ModelStructure", &[]);
    let outputs: Vec<usize> = (0..nvars)
        .filter(|&i| variables[i].causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        x.start("Outputs", &[]);
        for &i in &outputs {
            let mut a = vec![("index", (i + 1).to_string())];
            push_dependencies(&mut a, &variables[i], |n| {
                index_of(n).map(|k| k.to_string())
            });
            x.empty("Unknown", &a);
        }
        x.end("Outputs");
    }
    let initial: Vec<usize> = (0..nvars)
        .filter(|&i| is_initial_unknown(&variables[i]))
        .collect();
    if !initial.is_empty() {
        x.start("InitialUnknowns", &[]);
        for i in initial {
            x.empty("Unknown", &[("index", (i + 1).to_string())]);
        }
        x.end("InitialUnknowns");
    }
    x.end("ModelStructure");
    x.end("fmiModelDescription");
    x.finish()
}

/// UnitDefinitions, LogCategories and DefaultExperiment: the same in both versions but for
/// the status names in the categories' descriptions.
fn write_units_categories_experiment(
    x: &mut Xml,
    info: &FmuInfo,
    variables: &[Described],
    version: FmiVersion,
) {
    // Units actually used, in the order of the unit list.
    let used: Vec<&units::UnitDefinition> = units::UNITS
        .iter()
        .filter(|u| {
            variables
                .iter()
                .any(|v| matches!(&v.kind, Kind::Real { unit: Some(n), .. } if *n == u.name))
        })
        .collect();
    if !used.is_empty() {
        x.start("UnitDefinitions", &[]);
        for u in used {
            x.start("Unit", &[("name", u.name.into())]);
            x.empty("BaseUnit", &u.base_exponents());
            if let Some((name, factor)) = u.display {
                x.empty(
                    "DisplayUnit",
                    &[("name", name.into()), ("factor", real_text(factor))],
                );
            }
            x.end("Unit");
        }
        x.end("UnitDefinitions");
    }

    x.start("LogCategories", &[]);
    for (name, description) in LOG_CATEGORIES {
        x.empty(
            "Category",
            &[
                ("name", (*name).into()),
                (
                    "description",
                    match version {
                        FmiVersion::V2 => (*description).into(),
                        FmiVersion::V3 => description.replace("fmi2", "fmi3"),
                    },
                ),
            ],
        );
    }
    x.end("LogCategories");

    let d = info.default_experiment;
    x.empty(
        "DefaultExperiment",
        &[
            ("startTime", real_text(d.start_time)),
            ("stopTime", real_text(d.stop_time)),
            ("tolerance", real_text(d.tolerance)),
            ("stepSize", real_text(d.step_size)),
        ],
    );
}

/// The FMI 3.0 document: the same variables, names, value references, units and start
/// values as [`render_described`], in FMI 3.0's elements (`Float64`, `Int32`, ...), with
/// `time` as the independent variable and ModelStructure by value reference.
fn render_described3(info: &FmuInfo, variables: &[Described], token: &str) -> String {
    let mut x = Xml::new();
    x.start(
        "fmiModelDescription",
        &root_attributes(info, FmiVersion::V3, token),
    );
    x.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", info.model_identifier.into()),
            ("needsExecutionTool", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canGetAndSetFMUState", flag(info.can_get_and_set_fmu_state)),
            ("canSerializeFMUState", flag(info.can_serialize_fmu_state)),
            ("providesDirectionalDerivatives", "false".into()),
            ("providesAdjointDerivatives", "false".into()),
            ("providesPerElementDependencies", "false".into()),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            ("maxOutputDerivativeOrder", "0".into()),
            ("providesIntermediateUpdate", "false".into()),
            ("mightReturnEarlyFromDoStep", "false".into()),
            ("canReturnEarlyAfterIntermediateUpdate", "false".into()),
            ("hasEventMode", "false".into()),
            ("providesEvaluateDiscreteStates", "false".into()),
        ],
    );
    write_units_categories_experiment(&mut x, info, variables, FmiVersion::V3);

    x.start("ModelVariables", &[]);
    x.empty(
        "Float64",
        &[
            ("name", "time".into()),
            ("valueReference", TIME_VALUE_REFERENCE.to_string()),
            ("description", "Simulation time".into()),
            ("causality", "independent".into()),
            ("variability", "continuous".into()),
        ],
    );
    for v in variables {
        let mut a = variable_attributes(v);
        let element = type_element(&v.kind, FmiVersion::V3, &mut a);
        match (&v.kind, &v.start) {
            // A String's start value is a child element in FMI 3.0.
            (Kind::String, Some(start)) => {
                x.start(element, &a);
                x.empty("Start", &[("value", start.clone())]);
                x.end(element);
            }
            (_, start) => {
                if let Some(s) = start {
                    a.push(("start", s.clone()));
                }
                x.empty(element, &a);
            }
        }
    }
    x.end("ModelVariables");

    // ModelStructure by value reference; dependencies are the inputs' references.
    let reference_of = |name: &str| {
        variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.value_reference)
    };
    x.start("ModelStructure", &[]);
    for v in variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let mut a = vec![("valueReference", v.value_reference.to_string())];
        push_dependencies(&mut a, v, |n| reference_of(n).map(|r| r.to_string()));
        x.empty("Output", &a);
    }
    for v in variables.iter().filter(|v| is_initial_unknown(v)) {
        x.empty(
            "InitialUnknown",
            &[("valueReference", v.value_reference.to_string())],
        );
    }
    x.end("ModelStructure");
    x.end("fmiModelDescription");
    x.finish()
}

/// The GUID / instantiation token of a document: SHA-256 of it rendered with an empty
/// one, the first 16 bytes formatted as a UUID.
fn content_token(empty: &str) -> String {
    let digest = Sha256::digest(empty.as_bytes());
    let h: String = digest.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// GUID of the FMI 2.0 document.
pub fn content_guid<M>(info: &FmuInfo, table: &VariableTable<M>, defaults: &M) -> String {
    content_token(&render(info, table, defaults, ""))
}

/// The complete document of `version` and its GUID (FMI 2.0) or instantiation token
/// (FMI 3.0).
pub fn model_description<M>(
    version: FmiVersion,
    info: &FmuInfo,
    table: &VariableTable<M>,
    defaults: &M,
) -> (String, String) {
    let variables = describe(table, defaults);
    let render = |token: &str| match version {
        FmiVersion::V2 => render_described(info, &variables, token),
        FmiVersion::V3 => render_described3(info, &variables, token),
    };
    let token = content_token(&render(""));
    (render(&token), token)
}
