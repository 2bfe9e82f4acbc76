//! `kafo cross-check`: the FMUs, their reference results and kafo's own import results
//! in the layout of the FMI cross-check repository (github.com/modelica/fmi-cross-check,
//! FMI-CROSS-CHECK-RULES.md, version 4.1):
//!
//! ```text
//! DIR/fmus/2.0/cs/linux64/kafo/<version>/<Model>/
//!     <Model>.fmu  <Model>_ref.csv  <Model>_ref.opt  [<Model>_in.csv]  ReadMe.txt
//! DIR/results/2.0/cs/linux64/kafo/<version>/kafo/<version>/<Model>/
//!     <Model>_out.csv  passed | failed  ReadMe.txt
//! ```
//!
//! and, from the FMI 3.0 archives, the same under `fmus/3.0/cs/linux64/...` and
//! `results/3.0/cs/linux64/...` ([`Tree::Fmi3`]; the platform directory keeps the
//! repository's vocabulary, the archive's binary is `binaries/x86_64-linux`).
//!
//! CSV rules (appendix B): comma separator, the first line holds the variable names in
//! double quotes, the first column is the time (monotonically increasing), numbers are
//! C floating-point literals, no comments, at most 1 MB per file.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use kafo_fmu::model::gait::GaitTrajectory;
use kafo_fmu::model::mechanics::{self, BodyParameters, BodyState};
use kafo_master::model_description::{Causality, ModelDescription, VarType};
use kafo_master::{
    simulate, AnyFmu, CoSimFmu, FmiVersion, SimulationOptions, SimulationResult, Value,
};

/// The exporting and importing tool's name in the tree.
pub const TOOL: &str = "kafo";
/// The platform directory: the FMUs carry binaries/linux64 only.
pub const PLATFORM: &str = "linux64";
/// The models written, each `<fmu-dir>/<Model>.fmu`.
pub const MODELS: [&str; 2] = ["KafoOrthosis", "LoadSharing"];
/// The size limit of every CSV (and result file) in the cross-check rules.
pub const MAX_CSV_BYTES: usize = 1_000_000;

/// kafo's version (the workspace version), the `<version>` directory.
pub fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The FMI version a tree is written for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tree {
    Fmi2,
    Fmi3,
}

impl Tree {
    /// The version directory, `2.0` or `3.0`.
    pub fn version_dir(self) -> &'static str {
        match self {
            Tree::Fmi2 => "2.0",
            Tree::Fmi3 => "3.0",
        }
    }

    fn fmi_version(self) -> FmiVersion {
        match self {
            Tree::Fmi2 => FmiVersion::Fmi2,
            Tree::Fmi3 => FmiVersion::Fmi3,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Tree::Fmi2 => "FMI 2.0",
            Tree::Fmi3 => "FMI 3.0",
        }
    }

    /// The binary directory inside the archive.
    fn binary_dir(self) -> &'static str {
        match self {
            Tree::Fmi2 => "binaries/linux64",
            Tree::Fmi3 => "binaries/x86_64-linux",
        }
    }

    /// The call that receives the tolerance.
    fn tolerance_call(self) -> &'static str {
        match self {
            Tree::Fmi2 => "fmi2SetupExperiment",
            Tree::Fmi3 => "fmi3EnterInitializationMode",
        }
    }
}

/// `DIR/fmus/2.0/cs/linux64/kafo/<version>/<model>`.
pub fn fmu_dir(root: &Path, model: &str) -> PathBuf {
    tree_fmu_dir(root, Tree::Fmi2, model)
}

/// `DIR/results/2.0/cs/linux64/kafo/<version>/kafo/<version>/<model>`.
pub fn result_dir(root: &Path, model: &str) -> PathBuf {
    tree_result_dir(root, Tree::Fmi2, model)
}

/// `DIR/fmus/<2.0|3.0>/cs/linux64/kafo/<version>/<model>`.
pub fn tree_fmu_dir(root: &Path, tree: Tree, model: &str) -> PathBuf {
    root.join("fmus")
        .join(tree.version_dir())
        .join("cs")
        .join(PLATFORM)
        .join(TOOL)
        .join(version())
        .join(model)
}

/// `DIR/results/<2.0|3.0>/cs/linux64/kafo/<version>/kafo/<version>/<model>`.
pub fn tree_result_dir(root: &Path, tree: Tree, model: &str) -> PathBuf {
    root.join("results")
        .join(tree.version_dir())
        .join("cs")
        .join(PLATFORM)
        .join(TOOL)
        .join(version())
        .join(TOOL)
        .join(version())
        .join(model)
}

/// The frame of Winter's stride (1–70) whose posture, joint velocities and net joint
/// torques are LoadSharing's constant input: frame 36 (phase 35/69 from right toe-off,
/// t = 35/69.9 s), early stance of the right leg (loading response: ground contact,
/// knee extensor demand of about -26 N m).
pub const INPUT_FRAME: u32 = 36;

/// Constant input values: `joint.angle[i]`, `joint.velocity[i]` from Winter's reference
/// gait and `joint.torque[i]` from its inverse dynamics (default body mass) at
/// [`INPUT_FRAME`]; any other input keeps its start value (0 without one).
pub fn input_values(md: &ModelDescription) -> Vec<(String, f64)> {
    let gait = GaitTrajectory::winter();
    let duration = gait.stride_duration;
    let t = f64::from(INPUT_FRAME - 1) / mechanics::inverse_dynamics::WINTER_FRAME_RATE;
    let state = BodyState::from_gait(&gait, t, duration);
    let body = BodyParameters::new(mechanics::DEFAULT_BODY_MASS);
    let tq = mechanics::inverse_dynamics::joint_torques_for_state(
        &gait,
        &body,
        &state,
        mechanics::ground_reaction::CopModel::FootRoll,
    );
    let joints = [state.right.hip, state.right.knee, state.right.ankle];
    let torques = [tq.hip, tq.knee, tq.ankle];
    md.variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.var_type == VarType::Real)
        .map(|v| {
            let indexed = |prefix: &str| {
                v.name
                    .strip_prefix(prefix)
                    .and_then(|r| r.strip_suffix(']'))
                    .and_then(|i| i.parse::<usize>().ok())
                    .filter(|i| (1..=3).contains(i))
                    .map(|i| i - 1)
            };
            let value = if let Some(i) = indexed("joint.angle[") {
                joints[i].q
            } else if let Some(i) = indexed("joint.velocity[") {
                joints[i].dq
            } else if let Some(i) = indexed("joint.torque[") {
                torques[i]
            } else {
                match v.start {
                    Some(Value::Real(x)) => x,
                    _ => 0.0,
                }
            };
            (v.name.clone(), value)
        })
        .collect()
}

/// The DefaultExperiment of the model: (start, stop, step, tolerance).
fn experiment(md: &ModelDescription) -> Result<(f64, f64, f64, f64), String> {
    let de = md
        .default_experiment
        .ok_or_else(|| format!("{} has no DefaultExperiment", md.model_name))?;
    let start = de.start_time.unwrap_or(0.0);
    let stop = de
        .stop_time
        .ok_or_else(|| format!("{}: DefaultExperiment without stopTime", md.model_name))?;
    let step = de
        .step_size
        .ok_or_else(|| format!("{}: DefaultExperiment without stepSize", md.model_name))?;
    Ok((start, stop, step, de.tolerance.unwrap_or(1e-4)))
}

/// A number as a C floating-point literal (Rust's shortest round-trip form is one).
fn number(x: f64) -> Result<String, String> {
    if x.is_finite() {
        Ok(format!("{x:?}"))
    } else {
        Err(format!("non-finite value {x} in a result"))
    }
}

/// CSV in the cross-check format (the `csv` crate): `"time","name",...` (every name
/// quoted) then one row per sample.
pub fn csv(time: &[f64], names: &[String], columns: &[Vec<f64>]) -> Result<String, String> {
    let csv_error = |e: csv::Error| format!("writing the CSV: {e}");
    let mut header = csv::WriterBuilder::new()
        .quote_style(csv::QuoteStyle::Always)
        .from_writer(Vec::new());
    header
        .write_record(std::iter::once("time").chain(names.iter().map(String::as_str)))
        .map_err(csv_error)?;
    let mut rows = csv::Writer::from_writer(header.into_inner().map_err(|e| e.to_string())?);
    let mut row = Vec::with_capacity(columns.len() + 1);
    for (k, t) in time.iter().enumerate() {
        row.clear();
        row.push(number(*t)?);
        for c in columns {
            row.push(number(c[k])?);
        }
        rows.write_record(&row).map_err(csv_error)?;
    }
    let bytes = rows.into_inner().map_err(|e| e.to_string())?;
    String::from_utf8(bytes).map_err(|e| e.to_string())
}

/// A parsed cross-check CSV: variable names (without the time), time, one column per name.
pub type Table = (Vec<String>, Vec<f64>, Vec<Vec<f64>>);

/// Parses a cross-check CSV.
pub fn parse_csv(text: &str) -> Result<Table, String> {
    let mut lines = text.lines();
    let header = lines.next().ok_or("empty CSV")?;
    let names: Vec<String> = header
        .split(',')
        .map(|n| n.trim().trim_matches('"').to_string())
        .collect();
    if names.first().map(String::as_str) != Some("time") {
        return Err(format!("first column is '{}', not time", names[0]));
    }
    let mut time = Vec::new();
    let mut columns = vec![Vec::new(); names.len() - 1];
    for (k, line) in lines.enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("line {}: {e}", k + 2))?;
        if v.len() != names.len() {
            return Err(format!(
                "line {}: {} values for {} columns",
                k + 2,
                v.len(),
                names.len()
            ));
        }
        time.push(v[0]);
        for (c, x) in columns.iter_mut().zip(&v[1..]) {
            c.push(*x);
        }
    }
    Ok((names[1..].to_vec(), time, columns))
}

/// Parses `<Model>_ref.opt` (`Key, value` lines): (start, stop, step, reltol).
pub fn parse_opt(text: &str) -> Result<(f64, f64, f64, f64), String> {
    let get = |key: &str| {
        text.lines()
            .filter_map(|l| l.split_once(','))
            .find(|(k, _)| k.trim() == key)
            .ok_or_else(|| format!("no {key} in the .opt file"))
            .and_then(|(_, v)| v.trim().parse::<f64>().map_err(|e| format!("{key}: {e}")))
    };
    Ok((
        get("StartTime")?,
        get("StopTime")?,
        get("StepSize")?,
        get("RelTol")?,
    ))
}

fn write(path: &Path, contents: &[u8]) -> Result<(), String> {
    if path.extension().is_some_and(|e| e == "csv") && contents.len() > MAX_CSV_BYTES {
        return Err(format!(
            "{} would be {} bytes, over the cross-check limit of 1 MB",
            path.display(),
            contents.len()
        ));
    }
    std::fs::write(path, contents).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn run(
    fmu: &AnyFmu,
    (start, stop, step): (f64, f64, f64),
    inputs: &[(String, f64)],
    outputs: &[String],
) -> Result<SimulationResult, String> {
    let opts = SimulationOptions {
        start_time: start,
        stop_time: stop,
        step_size: step,
        parameters: inputs
            .iter()
            .map(|(n, v)| (n.clone(), Value::Real(*v)))
            .collect(),
        outputs: outputs.to_vec(),
        logging_on: false,
    };
    simulate(fmu, &opts).map_err(|e| format!("{}: {e}", fmu.model_description().model_name))
}

/// Opens `path`, which must be an FMU of the tree's FMI version.
fn open(path: &Path, tree: Tree) -> Result<AnyFmu, String> {
    let fmu = AnyFmu::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    if fmu.version() != tree.fmi_version() {
        return Err(format!(
            "{} is not an {} FMU (fmiVersion {})",
            path.display(),
            tree.name(),
            fmu.model_description().fmi_version
        ));
    }
    Ok(fmu)
}

/// The exporting side: `fmus/.../<model>/`. Returns the directory.
fn export(fmu_path: &Path, root: &Path, tree: Tree, model: &str) -> Result<PathBuf, String> {
    let fmu = open(fmu_path, tree)?;
    let md = fmu.model_description();
    let (start, stop, step, tol) = experiment(md)?;
    let dir = tree_fmu_dir(root, tree, model);
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    std::fs::copy(fmu_path, dir.join(format!("{model}.fmu")))
        .map_err(|e| format!("cannot copy {}: {e}", fmu_path.display()))?;

    let inputs = input_values(md);
    if !inputs.is_empty() {
        // Constant signals: one row at the start and one at the stop time (linear
        // interpolation in between, as the rules prescribe, keeps them constant).
        let names: Vec<String> = inputs.iter().map(|(n, _)| n.clone()).collect();
        let columns: Vec<Vec<f64>> = inputs.iter().map(|(_, v)| vec![*v, *v]).collect();
        let text = csv(&[start, stop], &names, &columns)?;
        write(&dir.join(format!("{model}_in.csv")), text.as_bytes())?;
    }

    let outputs: Vec<String> = md
        .outputs()
        .filter(|v| v.var_type == VarType::Real)
        .map(|v| v.name.clone())
        .collect();
    let r = run(&fmu, (start, stop, step), &inputs, &outputs)?;
    let text = csv(&r.time, &r.names, &r.columns)?;
    write(&dir.join(format!("{model}_ref.csv")), text.as_bytes())?;

    let opt = format!(
        "StartTime, {}\nStopTime, {}\nStepSize, {}\nRelTol, {}\n",
        number(start)?,
        number(stop)?,
        number(step)?,
        number(tol)?
    );
    write(&dir.join(format!("{model}_ref.opt")), opt.as_bytes())?;

    let mut readme = format!(
        "{model}.fmu: {fmi} co-simulation FMU exported by kafo {} ({} binary).\n\
         {}\n\n\
         {model}_ref.csv: every Real output variable ({} of them), computed by kafo's\n\
         own {fmi} master (kafo_master::simulate): fixed communication step {step} s\n\
         from {start} s to {stop} s (the model's DefaultExperiment, tolerance {tol}\n\
         passed to {}), outputs sampled at every communication point.\n\
         {model}_ref.opt: StartTime, StopTime, StepSize (fixed step) and RelTol of that run.\n",
        version(),
        tree.binary_dir(),
        md.description.clone().unwrap_or_default(),
        outputs.len(),
        tree.tolerance_call(),
        fmi = tree.name(),
    );
    let joint_inputs: Vec<&str> = inputs
        .iter()
        .map(|(n, _)| n.as_str())
        .filter(|n| n.starts_with("joint."))
        .collect();
    if !inputs.is_empty() {
        let _ = writeln!(
            readme,
            "{model}_in.csv: CONSTANT input signals (one row at StartTime, one at StopTime),\n\
             set in initialization mode and held over the run."
        );
    }
    if !joint_inputs.is_empty() {
        let _ = writeln!(
            readme,
            "{}: the right leg's joint angles [rad] and velocities [rad/s] of Winter's\n\
             reference gait and its net joint torques [N m] from kafo's inverse dynamics\n\
             ({} kg body mass) at frame {INPUT_FRAME} of the 70 frames of Winter's stride\n\
             (early stance of the right leg), i.e. the load sharing of one frozen posture.",
            joint_inputs.join(", "),
            mechanics::DEFAULT_BODY_MASS
        );
    }
    let other_inputs: Vec<&str> = inputs
        .iter()
        .map(|(n, _)| n.as_str())
        .filter(|n| !n.starts_with("joint."))
        .collect();
    if !other_inputs.is_empty() {
        let _ = writeln!(
            readme,
            "{}: their start values from modelDescription.xml.",
            other_inputs.join(", ")
        );
    }
    readme.push_str(
        "\nParameters keep their start values from modelDescription.xml. Generated by\n\
         `kafo cross-check`.\n",
    );
    write(&dir.join("ReadMe.txt"), readme.as_bytes())?;
    Ok(dir)
}

/// The importing side: runs `<Model>.fmu` of the fmus tree as the .opt and _in.csv
/// prescribe, writes `_out.csv` with the reference's variables and `passed` or `failed`
/// after comparing with `_ref.csv`. Returns whether it passed and a note.
fn import(root: &Path, tree: Tree, model: &str) -> Result<(bool, String), String> {
    let src = tree_fmu_dir(root, tree, model);
    let read = |name: String| {
        let p = src.join(name);
        std::fs::read_to_string(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))
    };
    let (start, stop, step, rel_tol) = parse_opt(&read(format!("{model}_ref.opt"))?)?;
    let (ref_names, ref_time, ref_columns) = parse_csv(&read(format!("{model}_ref.csv"))?)?;
    let in_path = src.join(format!("{model}_in.csv"));
    let mut inputs = Vec::new();
    if in_path.is_file() {
        let (names, _, columns) = parse_csv(&read(format!("{model}_in.csv"))?)?;
        for (n, c) in names.into_iter().zip(columns) {
            let first = *c.first().ok_or("empty input CSV")?;
            if c.iter().any(|&x| x != first) {
                return Err(format!(
                    "input {n} varies over time; kafo's master sets constant inputs only"
                ));
            }
            inputs.push((n, first));
        }
    }
    let fmu_path = src.join(format!("{model}.fmu"));
    let fmu = open(&fmu_path, tree)?;
    let r = run(&fmu, (start, stop, step), &inputs, &ref_names)?;

    let dir = tree_result_dir(root, tree, model);
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    write(
        &dir.join(format!("{model}_out.csv")),
        csv(&r.time, &r.names, &r.columns)?.as_bytes(),
    )?;

    // Same time grid, every value within RelTol of the reference, relative to the
    // largest magnitude of its signal (plus that tolerance as absolute floor).
    let mut worst = (0.0f64, String::new());
    let mut ok = r.time.len() == ref_time.len()
        && r.time
            .iter()
            .zip(&ref_time)
            .all(|(a, b)| (a - b).abs() <= 1e-9 * step);
    for ((name, out), reference) in r.names.iter().zip(&r.columns).zip(&ref_columns) {
        let scale = reference.iter().fold(rel_tol, |m, x| m.max(x.abs()));
        for (a, b) in out.iter().zip(reference) {
            let e = (a - b).abs() / scale;
            if e > worst.0 {
                worst = (e, name.clone());
            }
        }
    }
    ok &= worst.0 <= rel_tol;
    let note = if worst.1.is_empty() {
        "identical to the reference".to_string()
    } else {
        format!(
            "largest deviation {:.3e} (relative to the signal's peak) in {}",
            worst.0, worst.1
        )
    };
    let (marker, other) = if ok {
        ("passed", "failed")
    } else {
        ("failed", "passed")
    };
    let _ = std::fs::remove_file(dir.join(other));
    write(&dir.join(marker), b"")?;
    let readme = format!(
        "{model}.fmu (exported by kafo {v}) imported by kafo {v}'s {fmi} master\n\
         (kafo_master::simulate, Rust, dlopen of {bin}): StartTime {start},\n\
         StopTime {stop}, fixed communication step {step} s from {model}_ref.opt{inputs};\n\
         every variable of {model}_ref.csv recorded at each communication point into\n\
         {model}_out.csv.\n\n\
         Result: {marker} ({note}; criterion: every sample within RelTol = {rel_tol} of\n\
         the reference, relative to the signal's peak magnitude, on the same time grid).\n\n\
         Note: exporter and importer are the same tool here (a self-check of the\n\
         files' consistency), not an independent cross-check. Reproduce with\n\
         `kafo cross-check --out DIR`.\n",
        v = version(),
        fmi = tree.name(),
        bin = tree.binary_dir(),
        inputs = if inputs.is_empty() {
            String::new()
        } else {
            format!(
                ", the {} constant inputs of {model}_in.csv set in initialization mode",
                inputs.len()
            )
        },
    );
    write(&dir.join("ReadMe.txt"), readme.as_bytes())?;
    Ok((ok, note))
}

/// Writes the FMI 2.0 tree under `root` from `fmu_dir/<Model>.fmu` (see the module
/// documentation); returns a summary. Fails if an import did not pass.
pub fn write_tree(fmu_dir_in: &Path, root: &Path) -> Result<String, String> {
    write_trees(&[(Tree::Fmi2, fmu_dir_in)], root)
}

/// Writes the tree of each (version, `<dir>/<Model>.fmu`) under `root`; returns a
/// summary. Fails if an import did not pass.
pub fn write_trees(trees: &[(Tree, &Path)], root: &Path) -> Result<String, String> {
    let mut summary = String::new();
    let mut failed = Vec::new();
    for &(tree, fmu_dir_in) in trees {
        for model in MODELS {
            let fmu_path = fmu_dir_in.join(format!("{model}.fmu"));
            let dir = export(&fmu_path, root, tree, model)?;
            let (ok, note) = import(root, tree, model)?;
            let _ = writeln!(summary, "{}", dir.display());
            let _ = writeln!(
                summary,
                "{}: {} ({note})",
                tree_result_dir(root, tree, model).display(),
                if ok { "passed" } else { "failed" }
            );
            if !ok {
                failed.push(format!("{model} ({})", tree.name()));
            }
        }
    }
    if failed.is_empty() {
        Ok(summary)
    } else {
        Err(format!("{summary}import failed for {}", failed.join(", ")))
    }
}
