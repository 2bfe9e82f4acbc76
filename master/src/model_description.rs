//! Parser for FMI 2.0 and FMI 3.0 modelDescription.xml (the parts a Co-Simulation master
//! needs), into one [`ModelDescription`]. FMI 3.0 scalars map onto the FMI 2.0 types
//! (Float64 → Real, Int32 → Integer); the other FMI 3.0 types and arrays are refused by
//! name, since this importer cannot drive them.

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

use super::value::Value;
use super::{MasterError, Result};

pub use kafo_fmi2_types::{Causality, Variability};

/// The FMI major version a model description declares.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum FmiVersion {
    #[default]
    Fmi2,
    Fmi3,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub causality: Causality,
    pub variability: Variability,
    /// As written in the XML; `None` means the standard's default for the combination.
    pub initial: Option<Initial>,
    pub var_type: VarType,
    /// Start value, typed (Enumeration starts are `Value::Integer`).
    pub start: Option<Value>,
    pub unit: Option<String>,
    pub declared_type: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct CoSimulation {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
    /// FMI 3.0 only (false for FMI 2.0): the FMU supports the event mode of CS.
    pub has_event_mode: bool,
    /// FMI 3.0 only: the FMU calls back intermediate updates.
    pub provides_intermediate_update: bool,
    /// FMI 3.0 only: the FMU can return early from fmi3DoStep.
    pub can_return_early_after_intermediate_update: bool,
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct LogCategory {
    pub name: String,
    pub description: Option<String>,
}

#[derive(Debug, Clone, Default)]
pub struct ModelDescription {
    /// The fmiVersion attribute as written ("2.0", "3.0").
    pub fmi_version: String,
    pub version: FmiVersion,
    pub model_name: String,
    /// FMI 2.0's guid, or FMI 3.0's instantiationToken: what instantiation passes back.
    pub guid: String,
    pub description: Option<String>,
    pub generation_tool: Option<String>,
    pub co_simulation: Option<CoSimulation>,
    pub default_experiment: Option<DefaultExperiment>,
    pub log_categories: Vec<LogCategory>,
    pub variables: Vec<ScalarVariable>,
    /// ModelStructure/Outputs, as 1-based indices into `variables` (FMI 2.0's form; FMI
    /// 3.0's value references are translated).
    pub structure_outputs: Vec<usize>,
    /// FMI 3.0 ModelStructure/Output value references, translated in `finish`.
    structure_output_vrs: Vec<u32>,
    by_name: HashMap<String, usize>,
}

impl ModelDescription {
    /// Parse the text of a modelDescription.xml.
    pub fn parse(xml: &str) -> Result<ModelDescription> {
        Parser::default().run(xml)
    }

    /// Read and parse a modelDescription.xml file.
    pub fn from_file(path: &std::path::Path) -> Result<ModelDescription> {
        let xml = std::fs::read_to_string(path)
            .map_err(|e| MasterError::io(format!("reading {}", path.display()), e))?;
        Self::parse(&xml)
    }

    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// Like [`Self::variable`] but an unknown name is an error.
    pub fn require(&self, name: &str) -> Result<&ScalarVariable> {
        self.variable(name)
            .ok_or_else(|| MasterError::UnknownVariable(name.to_string()))
    }

    /// Variables with causality="output", in declaration order.
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
    }

    /// The Co-Simulation element, which this importer requires.
    pub fn co_simulation(&self) -> Result<&CoSimulation> {
        self.co_simulation.as_ref().ok_or_else(|| {
            MasterError::ModelDescription("no <CoSimulation> element (not a CS FMU)".into())
        })
    }
}

fn md_err(msg: impl Into<String>) -> MasterError {
    MasterError::ModelDescription(msg.into())
}

/// Attributes of one element, unescaped, so the rest of the parser works on strings.
fn attributes(e: &BytesStart<'_>) -> Result<HashMap<String, String>> {
    let tag = e.name().as_ref().to_string();
    let mut map = HashMap::new();
    for a in e.attributes() {
        let a = a.map_err(|err| md_err(format!("bad attribute in <{tag}>: {err}")))?;
        let key = a.key.as_ref().to_string();
        // FMI model descriptions are XML 1.0.
        let value = a
            .normalized_value(XmlVersion::Implicit1_0)
            .map_err(|err| md_err(format!("bad value of {key} in <{tag}>: {err}")))?
            .into_owned();
        map.insert(key, value);
    }
    Ok(map)
}

fn parse_f64(s: &str, what: &str) -> Result<f64> {
    s.trim()
        .parse::<f64>()
        .map_err(|_| md_err(format!("{what}: '{s}' is not a real number")))
}

fn parse_bool(s: &str, what: &str) -> Result<bool> {
    // xs:boolean
    match s.trim() {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        _ => Err(md_err(format!("{what}: '{s}' is not a boolean"))),
    }
}

fn opt_f64(a: &HashMap<String, String>, key: &str, ctx: &str) -> Result<Option<f64>> {
    a.get(key)
        .map(|s| parse_f64(s, &format!("{ctx} {key}")))
        .transpose()
}

fn flag(a: &HashMap<String, String>, key: &str) -> Result<bool> {
    Ok(a.get(key)
        .map(|s| parse_bool(s, &format!("CoSimulation {key}")))
        .transpose()?
        .unwrap_or(false))
}

#[derive(Default)]
struct Parser {
    md: ModelDescription,
    /// Element names from the root to the current element.
    path: Vec<String>,
    /// The ScalarVariable being read: its attributes, and its type element if seen.
    var_attrs: Option<HashMap<String, String>>,
    var_type: Option<(VarType, HashMap<String, String>)>,
    saw_root: bool,
}

impl Parser {
    fn run(mut self, xml: &str) -> Result<ModelDescription> {
        let mut reader = Reader::from_str(xml);
        loop {
            let event = reader.read_event().map_err(|e| {
                md_err(format!(
                    "XML error at byte {}: {e}",
                    reader.error_position()
                ))
            })?;
            match event {
                Event::Start(e) => {
                    let name = e.name().as_ref().to_string();
                    self.start(&name, &e)?;
                    self.path.push(name);
                }
                Event::Empty(e) => {
                    let name = e.name().as_ref().to_string();
                    self.start(&name, &e)?;
                    self.path.push(name.clone());
                    self.end(&name)?;
                    self.path.pop();
                }
                Event::End(e) => {
                    let name = e.name().as_ref().to_string();
                    self.end(&name)?;
                    self.path.pop();
                }
                Event::Eof => {
                    if let Some(open) = self.path.last() {
                        return Err(md_err(format!("unclosed element <{open}> at end of file")));
                    }
                    break;
                }
                _ => {}
            }
        }
        if !self.saw_root {
            return Err(md_err("no <fmiModelDescription> root element"));
        }
        self.finish()
    }

    fn parent(&self) -> Option<&str> {
        self.path.last().map(String::as_str)
    }

    fn start(&mut self, name: &str, e: &BytesStart<'_>) -> Result<()> {
        match (self.parent(), name) {
            (None, "fmiModelDescription") => {
                let a = attributes(e)?;
                let req = |k: &str| {
                    a.get(k)
                        .cloned()
                        .ok_or_else(|| md_err(format!("<fmiModelDescription> lacks {k}")))
                };
                self.md.fmi_version = req("fmiVersion")?;
                self.md.version = if self.md.fmi_version.starts_with("2.") {
                    FmiVersion::Fmi2
                } else if self.md.fmi_version.starts_with("3.") {
                    FmiVersion::Fmi3
                } else {
                    return Err(md_err(format!(
                        "fmiVersion is '{}', this importer reads FMI 2.0 and 3.0 only",
                        self.md.fmi_version
                    )));
                };
                self.md.model_name = req("modelName")?;
                self.md.guid = match self.md.version {
                    FmiVersion::Fmi2 => req("guid")?,
                    FmiVersion::Fmi3 => req("instantiationToken")?,
                };
                self.md.description = a.get("description").cloned();
                self.md.generation_tool = a.get("generationTool").cloned();
                self.saw_root = true;
            }
            (None, other) => {
                return Err(md_err(format!(
                    "root element is <{other}>, expected <fmiModelDescription>"
                )))
            }
            (Some("fmiModelDescription"), "CoSimulation") => {
                let a = attributes(e)?;
                let model_identifier = a
                    .get("modelIdentifier")
                    .cloned()
                    .ok_or_else(|| md_err("<CoSimulation> lacks modelIdentifier"))?;
                // It becomes a file name: refuse anything that could leave binaries/linux64.
                if model_identifier.is_empty()
                    || model_identifier.contains(['/', '\\', '\0'])
                    || model_identifier.starts_with('.')
                {
                    return Err(md_err(format!(
                        "modelIdentifier '{model_identifier}' is not a valid file name"
                    )));
                }
                let max_order = a
                    .get("maxOutputDerivativeOrder")
                    .map(|s| {
                        s.trim().parse::<u32>().map_err(|_| {
                            md_err(format!("maxOutputDerivativeOrder '{s}' is not an integer"))
                        })
                    })
                    .transpose()?
                    .unwrap_or(0);
                self.md.co_simulation = Some(CoSimulation {
                    model_identifier,
                    needs_execution_tool: flag(&a, "needsExecutionTool")?,
                    can_handle_variable_communication_step_size: flag(
                        &a,
                        "canHandleVariableCommunicationStepSize",
                    )?,
                    can_interpolate_inputs: flag(&a, "canInterpolateInputs")?,
                    max_output_derivative_order: max_order,
                    can_run_asynchronuously: flag(&a, "canRunAsynchronuously")?,
                    can_be_instantiated_only_once_per_process: flag(
                        &a,
                        "canBeInstantiatedOnlyOncePerProcess",
                    )?,
                    can_not_use_memory_management_functions: flag(
                        &a,
                        "canNotUseMemoryManagementFunctions",
                    )?,
                    // FMI 3.0 spells these with a capital S.
                    can_get_and_set_fmu_state: flag(&a, "canGetAndSetFMUstate")?
                        || flag(&a, "canGetAndSetFMUState")?,
                    can_serialize_fmu_state: flag(&a, "canSerializeFMUstate")?
                        || flag(&a, "canSerializeFMUState")?,
                    provides_directional_derivative: flag(&a, "providesDirectionalDerivative")?,
                    has_event_mode: flag(&a, "hasEventMode")?,
                    provides_intermediate_update: flag(&a, "providesIntermediateUpdate")?,
                    can_return_early_after_intermediate_update: flag(
                        &a,
                        "canReturnEarlyAfterIntermediateUpdate",
                    )?,
                });
            }
            (Some("fmiModelDescription"), "DefaultExperiment") => {
                let a = attributes(e)?;
                let c = "DefaultExperiment";
                self.md.default_experiment = Some(DefaultExperiment {
                    start_time: opt_f64(&a, "startTime", c)?,
                    stop_time: opt_f64(&a, "stopTime", c)?,
                    tolerance: opt_f64(&a, "tolerance", c)?,
                    step_size: opt_f64(&a, "stepSize", c)?,
                });
            }
            (Some("LogCategories"), "Category") => {
                let a = attributes(e)?;
                let name = a
                    .get("name")
                    .cloned()
                    .ok_or_else(|| md_err("<Category> lacks name"))?;
                self.md.log_categories.push(LogCategory {
                    name,
                    description: a.get("description").cloned(),
                });
            }
            (Some("ModelVariables"), "ScalarVariable") => {
                self.var_attrs = Some(attributes(e)?);
                self.var_type = None;
            }
            (
                Some("ScalarVariable"),
                t @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration"),
            ) => {
                let vt = match t {
                    "Real" => VarType::Real,
                    "Integer" => VarType::Integer,
                    "Boolean" => VarType::Boolean,
                    "String" => VarType::String,
                    _ => VarType::Enumeration,
                };
                if self.var_type.is_some() {
                    return Err(md_err(format!(
                        "ScalarVariable '{}' has more than one type element",
                        self.current_var_name()
                    )));
                }
                self.var_type = Some((vt, attributes(e)?));
            }
            (Some("ModelVariables"), t) if self.md.version == FmiVersion::Fmi3 => {
                let a = attributes(e)?;
                let name = a.get("name").cloned().unwrap_or_else(|| "?".into());
                let vt = match t {
                    "Float64" => VarType::Real,
                    "Int32" => VarType::Integer,
                    "Boolean" => VarType::Boolean,
                    "String" => VarType::String,
                    other => {
                        return Err(md_err(format!(
                            "variable '{name}' is of type {other}; this importer drives \
                             Float64, Int32, Boolean and String variables only"
                        )))
                    }
                };
                self.var_type = Some((vt, a.clone()));
                self.var_attrs = Some(a);
            }
            (Some("Float64" | "Int32" | "Boolean" | "String"), "Dimension")
                if self.md.version == FmiVersion::Fmi3 && self.var_attrs.is_some() =>
            {
                return Err(md_err(format!(
                    "variable '{}' is an array; this importer drives scalars only",
                    self.current_var_name()
                )));
            }
            (Some("String"), "Start")
                if self.md.version == FmiVersion::Fmi3 && self.var_attrs.is_some() =>
            {
                let a = attributes(e)?;
                let value = a
                    .get("value")
                    .cloned()
                    .ok_or_else(|| md_err("<Start> lacks value"))?;
                if let Some((_, t)) = self.var_type.as_mut() {
                    if t.insert("start".into(), value).is_some() {
                        return Err(md_err(format!(
                            "String variable '{}' has more than one start value",
                            self.current_var_name()
                        )));
                    }
                }
            }
            (Some("ModelStructure"), "Output") if self.md.version == FmiVersion::Fmi3 => {
                let a = attributes(e)?;
                let vr = a
                    .get("valueReference")
                    .and_then(|s| s.trim().parse::<u32>().ok())
                    .ok_or_else(|| md_err("ModelStructure/Output lacks a valid valueReference"))?;
                self.md.structure_output_vrs.push(vr);
            }
            (Some("Outputs"), "Unknown")
                if self.path.len() >= 2 && self.path[self.path.len() - 2] == "ModelStructure" =>
            {
                let a = attributes(e)?;
                let idx = a
                    .get("index")
                    .and_then(|s| s.trim().parse::<usize>().ok())
                    .ok_or_else(|| md_err("ModelStructure/Outputs/Unknown lacks a valid index"))?;
                self.md.structure_outputs.push(idx);
            }
            _ => {}
        }
        Ok(())
    }

    fn current_var_name(&self) -> String {
        self.var_attrs
            .as_ref()
            .and_then(|a| a.get("name").cloned())
            .unwrap_or_else(|| "?".into())
    }

    fn end(&mut self, name: &str) -> Result<()> {
        let n = self.path.len();
        let variable = match self.md.version {
            FmiVersion::Fmi2 => name == "ScalarVariable",
            FmiVersion::Fmi3 => n >= 2 && self.path[n - 2] == "ModelVariables",
        };
        if variable && n >= 2 {
            if self.path[n - 2] != "ModelVariables" {
                return Ok(());
            }
            let attrs = self.var_attrs.take().unwrap_or_default();
            let ty = self.var_type.take();
            let var = build_variable(self.md.version, attrs, ty)?;
            let index = self.md.variables.len();
            if self.md.by_name.insert(var.name.clone(), index).is_some() {
                return Err(md_err(format!(
                    "variable name '{}' is declared twice",
                    var.name
                )));
            }
            self.md.variables.push(var);
        }
        Ok(())
    }

    fn finish(mut self) -> Result<ModelDescription> {
        let n = self.md.variables.len();
        if !self.md.structure_output_vrs.is_empty() {
            let index: HashMap<u32, usize> = self
                .md
                .variables
                .iter()
                .enumerate()
                .map(|(i, v)| (v.value_reference, i + 1))
                .collect();
            if index.len() != n {
                return Err(md_err("two FMI 3.0 variables share a valueReference"));
            }
            for vr in std::mem::take(&mut self.md.structure_output_vrs) {
                let i = index.get(&vr).ok_or_else(|| {
                    md_err(format!(
                        "ModelStructure/Output valueReference {vr} names no variable"
                    ))
                })?;
                self.md.structure_outputs.push(*i);
            }
        }
        if let Some(bad) = self.md.structure_outputs.iter().find(|&&i| i == 0 || i > n) {
            return Err(md_err(format!(
                "ModelStructure/Outputs index {bad} is out of range 1..={n}"
            )));
        }
        Ok(self.md)
    }
}

fn build_variable(
    version: FmiVersion,
    a: HashMap<String, String>,
    ty: Option<(VarType, HashMap<String, String>)>,
) -> Result<ScalarVariable> {
    let name = a
        .get("name")
        .cloned()
        .ok_or_else(|| md_err("a ScalarVariable lacks name"))?;
    let ctx = format!("ScalarVariable '{name}'");
    let value_reference = a
        .get("valueReference")
        .ok_or_else(|| md_err(format!("{ctx} lacks valueReference")))?
        .trim()
        .parse::<u32>()
        .map_err(|_| md_err(format!("{ctx}: valueReference is not an unsigned integer")))?;
    let causality = match a.get("causality").map(String::as_str) {
        None => Causality::Local,
        Some(o) => {
            Causality::parse(o).ok_or_else(|| md_err(format!("{ctx}: unknown causality '{o}'")))?
        }
    };
    let variability = match a.get("variability").map(String::as_str) {
        // FMI 3.0: only floats default to continuous, everything else to discrete.
        None if version == FmiVersion::Fmi3
            && ty.as_ref().is_some_and(|t| t.0 != VarType::Real) =>
        {
            Variability::Discrete
        }
        None => Variability::Continuous,
        Some(o) => Variability::parse(o)
            .ok_or_else(|| md_err(format!("{ctx}: unknown variability '{o}'")))?,
    };
    let initial = match a.get("initial").map(String::as_str) {
        None => None,
        Some("exact") => Some(Initial::Exact),
        Some("approx") => Some(Initial::Approx),
        Some("calculated") => Some(Initial::Calculated),
        Some(o) => return Err(md_err(format!("{ctx}: unknown initial '{o}'"))),
    };
    let (var_type, t) = ty.ok_or_else(|| {
        md_err(format!(
            "{ctx} has no Real/Integer/Boolean/String/Enumeration element"
        ))
    })?;
    let start = match t.get("start") {
        None => None,
        Some(s) => Some(match var_type {
            VarType::Real => Value::Real(parse_f64(s, &format!("{ctx} start"))?),
            VarType::Integer | VarType::Enumeration => Value::Integer(
                s.trim()
                    .parse::<i32>()
                    .map_err(|_| md_err(format!("{ctx}: start '{s}' is not an integer")))?,
            ),
            VarType::Boolean => Value::Boolean(parse_bool(s, &format!("{ctx} start"))?),
            VarType::String => Value::String(s.clone()),
        }),
    };
    let numeric = matches!(
        var_type,
        VarType::Real | VarType::Integer | VarType::Enumeration
    );
    let num = |k: &str| -> Result<Option<f64>> {
        if numeric {
            opt_f64(&t, k, &ctx)
        } else {
            Ok(None)
        }
    };
    Ok(ScalarVariable {
        value_reference,
        description: a.get("description").cloned(),
        causality,
        variability,
        initial,
        var_type,
        start,
        unit: t.get("unit").cloned(),
        declared_type: t.get("declaredType").cloned(),
        min: num("min")?,
        max: num("max")?,
        nominal: num("nominal")?,
        name,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) const SAMPLE: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="kafo.Sample"
  guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}"
  description="Sample &amp; test model"
  generationTool="hand"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="sample"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="1"
    canNotUseMemoryManagementFunctions="true"
    providesDirectionalDerivative="false"
    maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle"><Real quantity="Angle" unit="rad"/></SimpleType>
    <SimpleType name="Mode">
      <Enumeration><Item name="off" value="1"/><Item name="on" value="2"/></Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors"/>
    <Category name="logAll"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1.5" stepSize="1e-3"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="knee.angle" valueReference="1" causality="output" initial="calculated"
        description="Knee flexion angle">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="Kp" valueReference="2" causality="parameter" variability="tunable"
        initial="exact">
      <Real start="12.5" unit="N.m" min="0" max="1e4"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="steps" valueReference="3" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="locked" valueReference="4" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="label" valueReference="5" causality="parameter" variability="fixed">
      <String start="a &lt;b&gt;"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="mode" valueReference="6" causality="parameter" variability="fixed">
      <Enumeration declaredType="Mode" start="2"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="g" valueReference="7" causality="local" variability="constant">
      <Real start="9.81"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="3"/>
      <Unknown index="4" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

    #[test]
    fn parses_realistic_cs_description() {
        let md = ModelDescription::parse(SAMPLE).unwrap();
        assert_eq!(md.fmi_version, "2.0");
        assert_eq!(md.model_name, "kafo.Sample");
        assert_eq!(md.guid, "{8c4e810f-3df3-4a00-8276-176fa3c9f000}");
        assert_eq!(md.description.as_deref(), Some("Sample & test model"));
        let cs = md.co_simulation().unwrap();
        assert_eq!(cs.model_identifier, "sample");
        assert!(cs.can_handle_variable_communication_step_size);
        assert!(cs.can_get_and_set_fmu_state);
        assert!(cs.can_serialize_fmu_state);
        assert!(cs.can_not_use_memory_management_functions);
        assert!(!cs.provides_directional_derivative);
        assert!(!cs.can_run_asynchronuously);
        let de = md.default_experiment.unwrap();
        assert_eq!(de.start_time, Some(0.0));
        assert_eq!(de.stop_time, Some(1.5));
        assert_eq!(de.step_size, Some(1e-3));
        assert_eq!(de.tolerance, None);
        assert_eq!(md.log_categories.len(), 2);
        assert_eq!(md.log_categories[0].name, "logStatusError");

        assert_eq!(md.variables.len(), 8);
        let angle = md.variable("knee.angle").unwrap();
        assert_eq!(angle.value_reference, 1);
        assert_eq!(angle.causality, Causality::Output);
        assert_eq!(angle.variability, Variability::Continuous);
        assert_eq!(angle.initial, Some(Initial::Calculated));
        assert_eq!(angle.var_type, VarType::Real);
        assert_eq!(angle.unit.as_deref(), Some("rad"));
        assert_eq!(angle.declared_type.as_deref(), Some("Angle"));
        assert_eq!(angle.description.as_deref(), Some("Knee flexion angle"));
        assert_eq!(angle.start, None);

        let kp = md.variable("Kp").unwrap();
        assert_eq!(kp.start, Some(Value::Real(12.5)));
        assert_eq!(kp.variability, Variability::Tunable);
        assert_eq!((kp.min, kp.max), (Some(0.0), Some(1e4)));

        let steps = md.variable("steps").unwrap();
        assert_eq!(steps.var_type, VarType::Integer);
        assert_eq!(steps.variability, Variability::Discrete);
        let locked = md.variable("locked").unwrap();
        assert_eq!(locked.start, Some(Value::Boolean(false)));
        assert_eq!(locked.causality, Causality::Input);
        let label = md.variable("label").unwrap();
        assert_eq!(label.start, Some(Value::String("a <b>".into())));
        let mode = md.variable("mode").unwrap();
        assert_eq!(mode.var_type, VarType::Enumeration);
        assert_eq!(mode.start, Some(Value::Integer(2)));
        assert_eq!(
            md.variable("time").unwrap().causality,
            Causality::Independent
        );
        assert_eq!(md.variable("g").unwrap().causality, Causality::Local);
        assert!(md.variable("nope").is_none());
        assert!(matches!(
            md.require("nope"),
            Err(MasterError::UnknownVariable(_))
        ));

        let outs: Vec<_> = md.outputs().map(|v| v.name.as_str()).collect();
        assert_eq!(outs, ["knee.angle", "steps"]);
        assert_eq!(md.structure_outputs, [2, 4]);
    }

    /// An FMI 3.0 description in the form of the project's FMI 3 archives (time at vr
    /// 1000000, the FMI 2 value references, String start as a <Start> element).
    const SAMPLE3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="kafo.Sample3"
  instantiationToken="{0b7c6a5e-1a2b-4c3d-8e9f-000000000003}" generationTool="hand">
  <CoSimulation modelIdentifier="sample3" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"
    providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions><Unit name="rad"><BaseUnit rad="1"/></Unit></UnitDefinitions>
  <LogCategories><Category name="logStatusError"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.987" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000" causality="independent" variability="continuous"/>
    <Float64 name="knee.angle" valueReference="1" causality="output" initial="calculated" unit="rad"/>
    <Float64 name="controller.kp" valueReference="2" causality="parameter" variability="tunable"
      start="40" min="0"/>
    <Int32 name="steps" valueReference="3" causality="output"/>
    <Boolean name="controller.periodic_start" valueReference="4" causality="parameter"
      variability="fixed" start="true"/>
    <String name="gait.trial_file" valueReference="5" causality="parameter" variability="fixed">
      <Start value="a &lt;b&gt;"/>
    </String>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies="2"/>
    <Output valueReference="3"/>
    <InitialUnknown valueReference="1"/>
  </ModelStructure>
</fmiModelDescription>
"#;

    #[test]
    fn parses_fmi3_cs_description_into_the_same_model() {
        let md = ModelDescription::parse(SAMPLE3).unwrap();
        assert_eq!(md.version, FmiVersion::Fmi3);
        assert_eq!(md.fmi_version, "3.0");
        assert_eq!(md.guid, "{0b7c6a5e-1a2b-4c3d-8e9f-000000000003}");
        let cs = md.co_simulation().unwrap();
        assert_eq!(cs.model_identifier, "sample3");
        assert!(cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state);
        assert!(!cs.has_event_mode && !cs.provides_intermediate_update);
        assert_eq!(md.default_experiment.unwrap().stop_time, Some(0.987));
        assert_eq!(md.variables.len(), 6);
        let time = md.variable("time").unwrap();
        assert_eq!(
            (time.value_reference, time.causality, time.var_type),
            (1_000_000, Causality::Independent, VarType::Real)
        );
        let angle = md.variable("knee.angle").unwrap();
        assert_eq!(angle.var_type, VarType::Real);
        assert_eq!(angle.variability, Variability::Continuous);
        assert_eq!(angle.initial, Some(Initial::Calculated));
        assert_eq!(angle.unit.as_deref(), Some("rad"));
        let kp = md.variable("controller.kp").unwrap();
        assert_eq!(kp.start, Some(Value::Real(40.0)));
        assert_eq!(kp.min, Some(0.0));
        // FMI 3.0: a non-float variable without variability is discrete.
        let steps = md.variable("steps").unwrap();
        assert_eq!(
            (steps.var_type, steps.variability),
            (VarType::Integer, Variability::Discrete)
        );
        let periodic = md.variable("controller.periodic_start").unwrap();
        assert_eq!(periodic.start, Some(Value::Boolean(true)));
        let trial = md.variable("gait.trial_file").unwrap();
        assert_eq!(trial.var_type, VarType::String);
        assert_eq!(trial.start, Some(Value::String("a <b>".into())));
        // Output value references become FMI 2.0-style 1-based indices.
        assert_eq!(md.structure_outputs, [2, 4]);
        let outs: Vec<_> = md.outputs().map(|v| v.name.as_str()).collect();
        assert_eq!(outs, ["knee.angle", "steps"]);
    }

    #[test]
    fn refuses_what_the_fmi3_importer_cannot_drive() {
        let with_vars = |vars: &str, structure: &str| {
            format!(
                r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t">
                <ModelVariables>{vars}</ModelVariables>
                <ModelStructure>{structure}</ModelStructure></fmiModelDescription>"#
            )
        };
        assert!(
            err_of(&with_vars(r#"<Float32 name="x" valueReference="1"/>"#, ""))
                .contains("'x' is of type Float32")
        );
        assert!(err_of(&with_vars(
            r#"<Float64 name="x" valueReference="1"><Dimension start="3"/></Float64>"#,
            ""
        ))
        .contains("'x' is an array"));
        assert!(err_of(&with_vars(
            r#"<Float64 name="x" valueReference="1"/>"#,
            r#"<Output valueReference="7"/>"#
        ))
        .contains("valueReference 7 names no variable"));
        assert!(err_of(&with_vars(
            r#"<Float64 name="x" valueReference="1"/><Float64 name="y" valueReference="1"/>"#,
            r#"<Output valueReference="1"/>"#
        ))
        .contains("share a valueReference"));
        // FMI 3.0 has instantiationToken, not guid.
        assert!(
            err_of(r#"<fmiModelDescription fmiVersion="3.0" modelName="m" guid="g"/>"#)
                .contains("lacks instantiationToken")
        );
    }

    fn err_of(xml: &str) -> String {
        match ModelDescription::parse(xml) {
            Ok(_) => panic!("expected an error for {xml}"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn rejects_bad_descriptions_with_clear_messages() {
        assert!(err_of("<notFmi/>").contains("expected <fmiModelDescription>"));
        assert!(
            err_of(r#"<fmiModelDescription fmiVersion="1.0" modelName="m" guid="g"/>"#)
                .contains("FMI 2.0 and 3.0 only")
        );
        assert!(
            err_of(r#"<fmiModelDescription fmiVersion="2.0" modelName="m"/>"#)
                .contains("lacks guid")
        );
        let with_vars = |vars: &str| {
            format!(
                r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
                <ModelVariables>{vars}</ModelVariables></fmiModelDescription>"#
            )
        };
        assert!(err_of(&with_vars(
            r#"<ScalarVariable name="x" valueReference="-1"><Real/></ScalarVariable>"#
        ))
        .contains("valueReference"));
        assert!(err_of(&with_vars(
            r#"<ScalarVariable name="x" valueReference="1"/>"#
        ))
        .contains("no Real/Integer"));
        assert!(err_of(&with_vars(
            r#"<ScalarVariable name="x" valueReference="1"><Real start="abc"/></ScalarVariable>"#
        ))
        .contains("'abc' is not a real number"));
        assert!(err_of(&with_vars(
            r#"<ScalarVariable name="x" valueReference="1"><Real/></ScalarVariable>
               <ScalarVariable name="x" valueReference="2"><Real/></ScalarVariable>"#
        ))
        .contains("declared twice"));
        assert!(err_of(&with_vars(
            r#"<ScalarVariable name="x" valueReference="1" causality="sideways"><Real/></ScalarVariable>"#
        ))
        .contains("unknown causality"));
        assert!(err_of(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
               <CoSimulation modelIdentifier="../evil"/></fmiModelDescription>"#
        )
        .contains("not a valid file name"));
        assert!(
            err_of(r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><a>"#)
                .contains("unclosed")
        );
        assert!(
            err_of(r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"></b>"#)
                .contains("XML error")
        );
        // A description without CoSimulation parses, but is refused for co-simulation.
        let me = ModelDescription::parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"/>"#,
        )
        .unwrap();
        assert!(me.co_simulation().is_err());
    }
}
