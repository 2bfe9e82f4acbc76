//! A fixed-step co-simulation master for a flat system of FMUs (an SSP package or a
//! [`SystemStructure`] built in code).
//!
//! Life cycle: every component is instantiated (instance name = component name),
//! fmi2SetupExperiment(start, stop), the parameter set applied (names
//! `<Component>.<variable>`, in the instantiated state), fmi2EnterInitializationMode; the
//! connections are propagated in initialization mode (see below), then
//! fmi2ExitInitializationMode and the connections are propagated again.
//!
//! Propagation at a communication point: read every output connector, set every
//! connected input whose source value changed, and repeat until nothing changes (a fixed
//! point; with direct feed-through along an acyclic graph — controller → motor → patient —
//! this takes at most one pass per component). After it every output is the one of the
//! inputs at that time.
//!
//! Algorithms, communication step h, t_k = t0 + k h:
//! * [`Algorithm::GaussSeidel`]: the components step one after the other in the
//!   system's order; before its step a component's inputs are set from the latest outputs
//!   (those of components that already stepped to t_{k+1}, the others' at t_k), after it
//!   its outputs are read. Then propagation at t_{k+1}.
//! * [`Algorithm::Jacobi`]: every component steps from the consistent values at t_k; then
//!   propagation at t_{k+1}.
//! * [`Algorithm::JacobiStartValues`]: Jacobi, but nothing is exchanged before the first
//!   step (no propagation in initialization mode or at t_0): every connected input keeps
//!   its start value for the step from t_0, as in a master that never exchanges outputs
//!   before the first step; from t_1 on as Jacobi.
//! * [`Algorithm::Fmpy`]: exactly fmpy's `simulate_ssp` (fmpy 0.3): every connector starts
//!   at 0 and there is no propagation at initialization; in each step each component (in
//!   order) sets all its input connectors, steps and reads its outputs, then every
//!   connection copies its start connector's value to its end connector (Jacobi with the
//!   feed-through one step late); the loop is `while t < stop: …; t += h`, and the row
//!   labelled t holds the values after the step from t. Unconnected input connectors are
//!   refused in this mode (fmpy 0.3 would wire them to the previous input's source).
//!
//! Every connector is recorded (`<Component>.<connector>`).

use std::path::{Path, PathBuf};

use crate::ssp::{self, ConnectorKind, ParameterSet, ParameterValue, SystemStructure};
use crate::{Fmu, Instance, MasterError, Result, Value};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Algorithm {
    GaussSeidel,
    Jacobi,
    /// Jacobi without any exchange before the first step: every input keeps its start
    /// value (from the model description or the parameter sets) until t_1.
    JacobiStartValues,
    Fmpy,
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "gauss-seidel" => Ok(Algorithm::GaussSeidel),
            "jacobi" => Ok(Algorithm::Jacobi),
            "jacobi-start-values" => Ok(Algorithm::JacobiStartValues),
            "fmpy" => Ok(Algorithm::Fmpy),
            _ => Err(format!(
                "unknown algorithm '{s}' (gauss-seidel, jacobi, jacobi-start-values or fmpy)"
            )),
        }
    }
}

#[derive(Clone, Debug)]
pub struct SystemOptions {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub algorithm: Algorithm,
    /// `<Component>.<variable>` = value, applied before initialization.
    pub parameters: Vec<(String, Value)>,
}

/// Recorded connectors: one column per `<Component>.<connector>` (the same table, CSV
/// included, as a single FMU's simulation).
pub type SystemResult = crate::SimulationResult;

/// A connector's slot: its component, value reference, kind and current value.
struct Slot {
    component: usize,
    vr: u32,
    kind: ConnectorKind,
    value: f64,
    /// What was last set on an input (propagation sets only changed values).
    last_set: Option<f64>,
}

struct Member {
    name: String,
    fmu: Fmu,
}

/// The system's FMUs, opened; [`System::run`] instantiates them for one run.
pub struct System {
    members: Vec<Member>,
    names: Vec<String>,
    slots: Vec<(usize, u32, ConnectorKind)>,
    /// (start slot, end slot).
    connections: Vec<(usize, usize)>,
}

impl System {
    /// Opens every component's FMU, `source` relative to `root`; checks that every
    /// connector exists with the declared causality and that connections join an output
    /// to an input.
    pub fn open(structure: &SystemStructure, root: &Path) -> Result<System> {
        let mut members = Vec::new();
        let mut names = Vec::new();
        let mut slots = Vec::new();
        for (ci, c) in structure.components.iter().enumerate() {
            let path: PathBuf = root.join(&c.source);
            let fmu = Fmu::open(&path)?;
            for k in &c.connectors {
                let v = fmu.model_description().require(&k.name)?;
                let want = match k.kind {
                    ConnectorKind::Input => crate::Causality::Input,
                    ConnectorKind::Output => crate::Causality::Output,
                };
                if v.causality != want {
                    return Err(MasterError::InvalidArgument(format!(
                        "{}.{}: the connector is an {:?} but the FMU declares {:?}",
                        c.name, k.name, k.kind, v.causality
                    )));
                }
                if v.var_type != crate::VarType::Real {
                    return Err(MasterError::InvalidArgument(format!(
                        "{}.{}: only Real connectors are supported",
                        c.name, k.name
                    )));
                }
                if let (Some(a), Some(b)) = (&k.unit, &v.unit) {
                    if a != b {
                        return Err(MasterError::InvalidArgument(format!(
                            "{}.{}: connector unit {a} differs from the FMU's {b}",
                            c.name, k.name
                        )));
                    }
                }
                names.push(format!("{}.{}", c.name, k.name));
                slots.push((ci, v.value_reference, k.kind));
            }
            members.push(Member {
                name: c.name.clone(),
                fmu,
            });
        }
        let find = |el: &str, con: &str| {
            names
                .iter()
                .position(|n| *n == format!("{el}.{con}"))
                .ok_or_else(|| MasterError::UnknownVariable(format!("{el}.{con}")))
        };
        let mut connections = Vec::new();
        for c in &structure.connections {
            let a = find(&c.start_element, &c.start_connector)?;
            let b = find(&c.end_element, &c.end_connector)?;
            if slots[a].2 != ConnectorKind::Output || slots[b].2 != ConnectorKind::Input {
                return Err(MasterError::InvalidArgument(format!(
                    "connection {} -> {} must join an output to an input",
                    names[a], names[b]
                )));
            }
            if connections.iter().any(|&(_, e)| e == b) {
                return Err(MasterError::InvalidArgument(format!(
                    "input {} has two sources",
                    names[b]
                )));
            }
            connections.push((a, b));
        }
        Ok(System {
            members,
            names,
            slots,
            connections,
        })
    }

    pub fn connector_names(&self) -> &[String] {
        &self.names
    }

    /// One run; the instances are freed at the end.
    pub fn run(&self, o: &SystemOptions) -> Result<SystemResult> {
        if !(o.step_size.is_finite() && o.step_size > 0.0) || o.stop_time < o.start_time {
            return Err(MasterError::InvalidArgument(format!(
                "bad experiment: start {}, stop {}, step {}",
                o.start_time, o.stop_time, o.step_size
            )));
        }
        let mut run = self.start(o)?;
        let fmpy = o.algorithm == Algorithm::Fmpy;
        let mut result = SystemResult {
            names: self.names.clone(),
            ..SystemResult::default()
        };
        result.columns = vec![Vec::new(); self.names.len()];
        let h = o.step_size;
        if fmpy {
            let mut t = o.start_time;
            while t < o.stop_time {
                for ci in 0..self.members.len() {
                    run.fmpy_step(ci, t, h)?;
                }
                for &(a, b) in &self.connections {
                    run.slots[b].value = run.slots[a].value;
                }
                run.record(&mut result, t);
                t += h;
            }
        } else {
            if o.algorithm == Algorithm::JacobiStartValues {
                run.read_outputs(None)?;
                run.read_inputs()?;
            } else {
                run.propagate()?;
            }
            run.record(&mut result, o.start_time);
            let n = ((o.stop_time - o.start_time) / h - 1e-9).ceil().max(0.0) as u64;
            for k in 0..n {
                let t = o.start_time + k as f64 * h;
                let h_k = (o.stop_time - t).min(h);
                match o.algorithm {
                    Algorithm::GaussSeidel => {
                        for ci in 0..self.members.len() {
                            run.set_inputs(Some(ci))?;
                            run.instances[ci].do_step(t, h_k, true)?;
                            run.read_outputs(Some(ci))?;
                        }
                    }
                    _ => {
                        for inst in &mut run.instances {
                            inst.do_step(t, h_k, true)?;
                        }
                        run.read_outputs(None)?;
                    }
                }
                run.propagate()?;
                run.record(&mut result, t + h_k);
            }
        }
        for inst in run.instances.drain(..) {
            let mut inst = inst;
            inst.terminate()?;
            inst.free();
        }
        Ok(result)
    }

    /// Instantiates every component, applies the parameters and initializes (with the
    /// propagation of the chosen algorithm): the instances at the start time.
    fn start(&self, o: &SystemOptions) -> Result<Run<'_>> {
        let mut run = Run {
            system: self,
            instances: Vec::new(),
            slots: self
                .slots
                .iter()
                .map(|&(component, vr, kind)| Slot {
                    component,
                    vr,
                    kind,
                    value: 0.0,
                    last_set: None,
                })
                .collect(),
        };
        let fmpy = o.algorithm == Algorithm::Fmpy;
        if fmpy {
            // fmpy 0.3's get_connections gives an unconnected input the source of the
            // input before it (a loop variable left over), or fails on the first one.
            for (i, s) in self.slots.iter().enumerate() {
                if s.2 == ConnectorKind::Input && !self.connections.iter().any(|&(_, b)| b == i) {
                    return Err(MasterError::InvalidArgument(format!(
                        "fmpy mode: the input connector {} is not connected (fmpy's simulate_ssp would wire it to another input's source); leave it out of the SSD",
                        self.names[i]
                    )));
                }
            }
        }
        for m in &self.members {
            let mut inst = m.fmu.instantiate(&m.name, false, false)?;
            let stop = (!fmpy).then_some(o.stop_time);
            inst.setup_experiment(None, o.start_time, stop)?;
            run.instances.push(inst);
        }
        for (name, value) in &o.parameters {
            let (ci, var) = self.member_of(name)?;
            run.instances[ci].set_value_by_name(var, value)?;
        }
        for inst in &mut run.instances {
            inst.enter_initialization_mode()?;
        }
        if !fmpy && o.algorithm != Algorithm::JacobiStartValues {
            run.propagate()?;
        }
        for inst in &mut run.instances {
            inst.exit_initialization_mode()?;
        }
        Ok(run)
    }

    /// The values of `names` (`<Component>.<variable>`, Real) right after initialization
    /// with these options: what the components were given (parameters, start values).
    pub fn initial_values(&self, o: &SystemOptions, names: &[&str]) -> Result<Vec<f64>> {
        let mut run = self.start(o)?;
        let mut out = Vec::new();
        for name in names {
            let (ci, var) = self.member_of(name)?;
            out.push(run.instances[ci].get_real_by_name(var)?);
        }
        for inst in run.instances.drain(..) {
            let mut inst = inst;
            inst.terminate()?;
            inst.free();
        }
        Ok(out)
    }

    /// The component (index) and variable of `<Component>.<variable>`.
    fn member_of<'n>(&self, name: &'n str) -> Result<(usize, &'n str)> {
        self.members
            .iter()
            .enumerate()
            .find_map(|(i, m)| {
                name.strip_prefix(m.name.as_str())
                    .and_then(|r| r.strip_prefix('.'))
                    .map(|v| (i, v))
            })
            .ok_or_else(|| {
                MasterError::UnknownVariable(format!("{name} (no component of that name)"))
            })
    }
}

struct Run<'s> {
    system: &'s System,
    instances: Vec<Instance>,
    slots: Vec<Slot>,
}

impl Run<'_> {
    fn read_outputs(&mut self, only: Option<usize>) -> Result<()> {
        for s in &mut self.slots {
            if s.kind == ConnectorKind::Output && only.is_none_or(|c| c == s.component) {
                let mut v = [0.0];
                self.instances[s.component].get_real(&[s.vr], &mut v)?;
                s.value = v[0];
            }
        }
        Ok(())
    }

    /// Reads the inputs' current values (their start values before any exchange).
    fn read_inputs(&mut self) -> Result<()> {
        for s in &mut self.slots {
            if s.kind == ConnectorKind::Input {
                let mut v = [0.0];
                self.instances[s.component].get_real(&[s.vr], &mut v)?;
                s.value = v[0];
                s.last_set = Some(v[0]);
            }
        }
        Ok(())
    }

    /// Copies sources to connected inputs (of one component, or all) and sets those that
    /// changed, one fmi2SetReal per component; true if any did.
    fn set_inputs(&mut self, only: Option<usize>) -> Result<bool> {
        let mut batches: Vec<(Vec<u32>, Vec<f64>)> =
            vec![(Vec::new(), Vec::new()); self.instances.len()];
        for &(a, b) in &self.system.connections {
            let v = self.slots[a].value;
            let s = &mut self.slots[b];
            if only.is_some_and(|c| c != s.component) {
                continue;
            }
            s.value = v;
            if s.last_set.map(f64::to_bits) != Some(v.to_bits()) {
                batches[s.component].0.push(s.vr);
                batches[s.component].1.push(v);
                s.last_set = Some(v);
            }
        }
        let mut changed = false;
        for (inst, (vrs, values)) in self.instances.iter_mut().zip(&batches) {
            if !vrs.is_empty() {
                inst.set_real(vrs, values)?;
                changed = true;
            }
        }
        Ok(changed)
    }

    fn propagate(&mut self) -> Result<()> {
        for _ in 0..=self.instances.len() + 1 {
            self.read_outputs(None)?;
            if !self.set_inputs(None)? {
                return Ok(());
            }
        }
        Err(MasterError::InvalidArgument(
            "the connections do not settle: an algebraic loop through direct feed-through".into(),
        ))
    }

    /// fmpy's do_step(component, time, step_size).
    fn fmpy_step(&mut self, ci: usize, t: f64, h: f64) -> Result<()> {
        for s in &self.slots {
            if s.component == ci && s.kind == ConnectorKind::Input {
                self.instances[ci].set_real(&[s.vr], &[s.value])?;
            }
        }
        self.instances[ci].do_step(t, h, true)?;
        self.read_outputs(Some(ci))
    }

    fn record(&self, r: &mut SystemResult, t: f64) {
        r.time.push(t);
        for (col, s) in r.columns.iter_mut().zip(&self.slots) {
            col.push(s.value);
        }
    }
}

/// An unpacked SSP package: the structure of one of its system descriptions (the default
/// SystemStructure.ssd or a variant), that description's parameter sets and its folder.
pub struct SspPackage {
    pub structure: SystemStructure,
    /// The archive-root .ssd file the structure comes from.
    pub variant: String,
    /// The .ssv files the description binds to the system (names `<Component>.<variable>`),
    /// in binding order.
    pub parameter_sets: Vec<ParameterSet>,
    /// The .ssv files bound to components (bare variable names): (component, set), in the
    /// order of the components and their bindings.
    pub component_parameter_sets: Vec<(String, ParameterSet)>,
    dir: tempfile::TempDir,
}

/// The default system description of an SSP archive (SSP 1.0, "SSP archive").
pub const DEFAULT_SSD: &str = "SystemStructure.ssd";

/// A system description at the archive root: its file and its `name` attribute.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    pub file: String,
    pub name: String,
    /// The names of the parameter sets it binds.
    pub parameter_sets: Vec<String>,
}

fn entry_text(path: &Path, name: &str) -> Result<String> {
    String::from_utf8(ssp::read_entry(path, name)?)
        .map_err(|_| MasterError::Archive(format!("{name} is not UTF-8")))
}

impl SspPackage {
    /// Unpacks the .ssp and reads SystemStructure.ssd and every bound .ssv.
    pub fn open(path: &Path) -> Result<SspPackage> {
        Self::open_variant(path, None)
    }

    /// The system descriptions at the root of the archive (SSP 1.0: SystemStructure.ssd is
    /// the default variant, every other root .ssd a variant), SystemStructure.ssd first.
    pub fn variants(path: &Path) -> Result<Vec<Variant>> {
        let f = std::fs::File::open(path)
            .map_err(|e| MasterError::io(format!("cannot open {}", path.display()), e))?;
        let z = zip::ZipArchive::new(f)
            .map_err(|e| MasterError::Archive(format!("{}: {e}", path.display())))?;
        let mut files: Vec<String> = z
            .file_names()
            .filter_map(|n| n.ok())
            .filter(|n| !n.contains('/') && n.ends_with(".ssd"))
            .map(|n| n.into_owned())
            .collect();
        files.sort_by_key(|n| (n != DEFAULT_SSD, n.clone()));
        if files.first().map(String::as_str) != Some(DEFAULT_SSD) {
            return Err(MasterError::Archive(format!(
                "{}: no {DEFAULT_SSD} at the archive root",
                path.display()
            )));
        }
        let mut out = Vec::new();
        for file in files {
            let s = ssp::read_ssd(&entry_text(path, &file)?)
                .map_err(|e| MasterError::Archive(format!("{file}: {e}")))?;
            let mut sets: Vec<String> = Vec::new();
            let sources = s
                .parameter_bindings
                .iter()
                .chain(s.components.iter().flat_map(|c| &c.parameter_bindings));
            for src in sources {
                let name = ssp::read_ssv(&entry_text(path, src)?)?.name;
                if !sets.contains(&name) {
                    sets.push(name);
                }
            }
            out.push(Variant {
                file,
                name: s.name,
                parameter_sets: sets,
            });
        }
        Ok(out)
    }

    /// Unpacks the .ssp and reads one of its system descriptions and the .ssv files it
    /// binds. `variant`: None for SystemStructure.ssd, else a root .ssd file (with or
    /// without `.ssd`), the `name` of a root system description, or the name of the one
    /// parameter set a root system description binds.
    pub fn open_variant(path: &Path, variant: Option<&str>) -> Result<SspPackage> {
        let variants = Self::variants(path)?;
        let chosen = match variant {
            None => &variants[0],
            Some(v) => {
                let by = |f: &dyn Fn(&Variant) -> bool| -> Vec<&Variant> {
                    variants.iter().filter(|x| f(x)).collect()
                };
                let mut found = by(&|x| x.file == v || x.file == format!("{v}.ssd"));
                if found.is_empty() {
                    found = by(&|x| x.name == v);
                }
                if found.is_empty() {
                    found = by(&|x| x.parameter_sets.len() == 1 && x.parameter_sets[0] == v);
                }
                match found.as_slice() {
                    [one] => *one,
                    _ => {
                        let list = variants
                            .iter()
                            .map(|x| {
                                format!(
                                    "{} (name {}, parameter sets {})",
                                    x.file,
                                    x.name,
                                    x.parameter_sets.join(", ")
                                )
                            })
                            .collect::<Vec<_>>()
                            .join("; ");
                        let what = if found.is_empty() {
                            "no"
                        } else {
                            "more than one"
                        };
                        return Err(MasterError::InvalidArgument(format!(
                            "{}: {what} system description matches variant '{v}' (the archive has: {list})",
                            path.display()
                        )));
                    }
                }
            }
        };
        let dir = crate::archive::unpack(path, "kafo-ssp-")?;
        let structure = ssp::read_ssd(&entry_text(path, &chosen.file)?)?;
        let mut parameter_sets = Vec::new();
        for src in &structure.parameter_bindings {
            parameter_sets.push(ssp::read_ssv(&entry_text(path, src)?)?);
        }
        let mut component_parameter_sets = Vec::new();
        for c in &structure.components {
            for src in &c.parameter_bindings {
                component_parameter_sets
                    .push((c.name.clone(), ssp::read_ssv(&entry_text(path, src)?)?));
            }
        }
        Ok(SspPackage {
            structure,
            variant: chosen.file.clone(),
            parameter_sets,
            component_parameter_sets,
            dir,
        })
    }

    /// Every bound parameter set, the system's then the components', each in binding order
    /// (SSP semantics: a later binding overrides an earlier one), as master assignments
    /// (`<Component>.<variable>`).
    pub fn bound_parameters(&self) -> Vec<(String, Value)> {
        let mut out: Vec<(String, Value)> =
            self.parameter_sets.iter().flat_map(assignments).collect();
        for (c, set) in &self.component_parameter_sets {
            out.extend(
                assignments(set)
                    .into_iter()
                    .map(|(n, v)| (format!("{c}.{n}"), v)),
            );
        }
        out
    }

    /// The names of the parameter sets bound to the system, then to components (a
    /// name repeated next to itself listed once).
    pub fn parameter_set_names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self
            .parameter_sets
            .iter()
            .chain(self.component_parameter_sets.iter().map(|(_, p)| p))
            .map(|p| p.name.as_str())
            .collect();
        names.dedup();
        names
    }

    pub fn root(&self) -> &Path {
        self.dir.path()
    }

    pub fn system(&self) -> Result<System> {
        System::open(&self.structure, self.root())
    }

    /// The values of the parameter sets of this name (bound to the system or to
    /// components) as master assignments (`<Component>.<variable>`).
    pub fn parameters(&self, set: &str) -> Result<Vec<(String, Value)>> {
        let mut out: Vec<(String, Value)> = self
            .parameter_sets
            .iter()
            .filter(|p| p.name == set)
            .flat_map(assignments)
            .collect();
        let mut found = self.parameter_sets.iter().filter(|p| p.name == set).count();
        for (c, p) in &self.component_parameter_sets {
            if p.name == set {
                found += 1;
                out.extend(
                    assignments(p)
                        .into_iter()
                        .map(|(n, v)| (format!("{c}.{n}"), v)),
                );
            }
        }
        if found == 0 {
            return Err(MasterError::InvalidArgument(format!(
                "no parameter set '{set}' (the system description binds: {})",
                self.parameter_set_names().join(", ")
            )));
        }
        Ok(out)
    }
}

/// A parameter set as master assignments.
pub fn assignments(p: &ParameterSet) -> Vec<(String, Value)> {
    p.parameters
        .iter()
        .map(|(n, v)| {
            let v = match v {
                ParameterValue::Real { value, .. } => Value::Real(*value),
                ParameterValue::Integer(i) => Value::Integer(*i),
                ParameterValue::Boolean(b) => Value::Boolean(*b),
            };
            (n.clone(), v)
        })
        .collect()
}
