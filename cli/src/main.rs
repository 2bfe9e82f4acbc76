//! `kafo`: builds the FMUs, runs the paper's studies through the Rust FMI master, and
//! derives the embedded gait coefficients. Run `kafo help` for the commands.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use kafo::study::report::ReportOptions;
use kafo::study::{self, FinalTimeOptions, StudyPatient, TuneOptions};
use kafo_fmu::fmu;
use kafo_fmu::model::gait;
use kafo_fmu::model::mechanics;
use kafo_fmu::model::patient::PRESETS;
use kafo_master::package::{write_fmu, FmuContents, Platform};
use kafo_master::{self as master, Fmu, SimulationOptions};
use rayon::prelude::*;

/// kafo — reference FMI 2.0 FMUs of a stance-control knee-ankle-foot orthosis.
///
/// Without a command: build the FMUs into fmu-out/ and run the paper's three patients
/// (one nominal cycle through the Rust master, then the tuning / final-time studies and
/// the reproduction report in fmu-out/report/).
#[derive(Parser)]
#[command(name = "kafo", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
#[command(args_override_self = true)]
enum Command {
    /// Write DIR/<model>.fmu for every model (default DIR: fmu-out).
    #[command(args_override_self = true)]
    Build(BuildArgs),
    /// Write DIR/<model>.xml for every model (default DIR: modelDescription).
    #[command(args_override_self = true)]
    ModelDescription(ModelDescriptionArgs),
    /// Run an FMU (FMI 2.0 or 3.0, by its modelDescription.xml) through the Rust master and
    /// write its outputs; or, with --ssp, an SSP system (fmu-out/KafoSystem.ssp) through the
    /// Rust system master, writing every connector (defaults: the SSD's experiment,
    /// parameter set fair, Gauss-Seidel).
    #[command(args_override_self = true, allow_negative_numbers = true)]
    Simulate(SimulateArgs),
    /// Fit the gait Fourier series to Winter's raw markers and write the Rust source of the
    /// coefficients (defaults: ../shared/data, model/src/gait/coefficients.rs).
    #[command(args_override_self = true)]
    FitGait(FitGaitArgs),
    /// Write Winter's embedded stride as a gait-trial CSV (docs/gait-trials.md), the format
    /// of `gait.trial_file` and of --trial.
    #[command(args_override_self = true, allow_negative_numbers = true)]
    ExportTrial(ExportTrialArgs),
    /// Net joint torques of Winter's stride, one row per trial frame 1-70 (with --trial: of
    /// the trial's fitted stride, one row per sample of it, and the next toe-off).
    ///
    /// Columns: frame,time,phase,hip_angle,knee_angle,ankle_angle,grf_x,grf_y,cop_x,
    /// hip_torque,knee_torque,ankle_torque; SI units; default M: 57.75 kg.
    #[command(args_override_self = true, allow_negative_numbers = true)]
    InverseDynamics(InverseDynamicsArgs),
    /// PI gains (k_p, k_i) minimizing J over one cycle (0.987 s; with --trial its stride
    /// duration, or --duration).
    ///
    /// N×N grid over k_p ∈ [0.1, 100], k_i ∈ [0, 100] (default N 13), then Nelder–Mead;
    /// FILE: patient JSON (default: AIS C patient); --beta overrides the file's beta
    /// (default FMU: fmu-out/KafoOrthosis.fmu; periodic start default true).
    #[command(args_override_self = true, allow_negative_numbers = true)]
    Tune(TuneArgs),
    /// Shortest cycle duration in [0.1, 10] s from which on every longer duration has
    /// MISE < threshold [rad²], to 1e-4 s.
    #[command(args_override_self = true, allow_negative_numbers = true)]
    FinalTime(FinalTimeArgs),
    /// Write the FMUs, reference results and kafo's own import results in the layout of
    /// the FMI cross-check repository (modelica/fmi-cross-check).
    ///
    /// DIR/fmus/2.0/cs/linux64/kafo/<version>/<Model>/ gets <Model>.fmu, <Model>_ref.csv
    /// (every Real output over the model's DefaultExperiment, through the Rust master),
    /// <Model>_ref.opt, <Model>_in.csv (models with inputs) and ReadMe.txt;
    /// DIR/results/2.0/cs/linux64/kafo/<version>/kafo/<version>/<Model>/ gets
    /// <Model>_out.csv, passed (or failed) and ReadMe.txt. The FMI 3.0 archives (FMU_DIR/fmi3)
    /// get the same under fmus/3.0/ and results/3.0/.
    #[command(args_override_self = true)]
    CrossCheck(CrossCheckArgs),
    /// Convert an OpenSim trial (scaled .osim, IK .mot, force-plate .mot) into a gait-trial
    /// CSV: joint centres from the model's own kinematics, events from the vertical force,
    /// the model's body as settings (docs/gait-trials.md, "From OpenSim").
    #[command(args_override_self = true)]
    ImportOpensim(kafo::opensim::ImportOpensimArgs),
    /// Build the portable FMU binaries (linux64 against glibc 2.17, win64) and write
    /// DIR/<model>.fmu and DIR/KafoSystem.ssp with them (docs/platforms.md).
    ///
    /// Checks the tools each platform needs and names any that is missing with how to get
    /// it; installs them only with --install-tools.
    #[command(args_override_self = true)]
    Dist(DistArgs),
}

#[derive(Args)]
struct DistArgs {
    /// Output directory of the .fmu files and the SSP.
    #[arg(long, value_name = "DIR", default_value = "dist")]
    out_dir: PathBuf,
    /// Platforms to build (repeatable; default: all): linux64, aarch64-linux, win64.
    /// The FMI 2.0 archives hold linux64 and win64 (FMI 2.0 has no aarch64 folder).
    #[arg(long = "platform", value_name = "NAME", action = clap::ArgAction::Append)]
    platforms: Vec<String>,
    /// Install missing tools: Debian packages (apt-get, with sudo unless root) and the
    /// PyPI packages of python/requirements-dist.txt into .venv.
    #[arg(long)]
    install_tools: bool,
    /// With win64: also build the test master kafo-run.exe (master/examples/kafo-run.rs;
    /// target/win/x86_64-win7-windows-gnu/release/examples/), which the tests run under wine.
    #[arg(long)]
    windows_cli: bool,
    /// With aarch64-linux: also build the aarch64 test master kafo-run
    /// (target/aarch64-unknown-linux-gnu/release/examples/), which the tests run under
    /// qemu-aarch64.
    #[arg(long)]
    arm_cli: bool,
}

#[derive(Args)]
struct BuildArgs {
    /// Output directory of the .fmu files.
    #[arg(long, value_name = "DIR", default_value = "fmu-out")]
    out_dir: PathBuf,
    /// The linux64 FMU library to package (default: this build's libkafo_fmu.so, brought
    /// up to date first under `cargo run`; the glibc-2.17 build comes from `kafo dist`).
    #[arg(long, value_name = "PATH")]
    library: Option<PathBuf>,
    /// A win64 FMU library (kafo_fmu.dll) to package as well (`kafo dist` builds one).
    #[arg(long, value_name = "PATH")]
    win64_library: Option<PathBuf>,
    /// A gait trial CSV to pack as resources/gait_trial.csv into KafoOrthosis.fmu and
    /// PatientGait.fmu, whose gait.trial_file then starts as "gait_trial.csv".
    #[arg(long, value_name = "FILE.csv")]
    trial: Option<PathBuf>,
}

#[derive(Args)]
struct ModelDescriptionArgs {
    /// Output directory of the <model>.xml files (FMI 2.0; FMI 3.0 in DIR/fmi3).
    #[arg(long, value_name = "DIR", default_value = "modelDescription")]
    out_dir: PathBuf,
}

#[derive(Args)]
struct SimulateArgs {
    /// The .fmu to run (FMI 2.0 or FMI 3.0 Co-Simulation).
    #[arg(
        long,
        value_name = "PATH",
        required_unless_present = "ssp",
        conflicts_with = "ssp"
    )]
    fmu: Option<PathBuf>,
    /// An SSP package to run instead (its components through the system master).
    #[arg(long, value_name = "FILE.ssp")]
    ssp: Option<PathBuf>,
    /// With --ssp: the system description to run — a patient (low, fair, high), a root
    /// .ssd file of the archive, or its name [default: SystemStructure.ssd, the fair patient].
    #[arg(long, value_name = "NAME", requires = "ssp")]
    variant: Option<String>,
    /// Removed: each patient is a variant of the system now (use --variant NAME).
    #[arg(long, value_name = "NAME", hide = true)]
    parameter_set: Option<String>,
    /// With --ssp: gauss-seidel (default), jacobi, jacobi-start-values (Jacobi with no
    /// exchange before the first step), or fmpy (fmpy's simulate_ssp exactly).
    #[arg(long, value_name = "ALGORITHM", requires = "ssp")]
    algorithm: Option<String>,
    /// Stop time [s] (with --ssp default: the SSD's DefaultExperiment).
    #[arg(long, value_name = "T", value_parser = finite, required_unless_present = "ssp")]
    stop_time: Option<f64>,
    /// Communication step size [s] (> 0); (stop - start) must be a whole number of steps
    /// (with --ssp default: the SSD's fixed step).
    #[arg(long, value_name = "H", value_parser = finite, required_unless_present = "ssp")]
    step: Option<f64>,
    /// Start time [s] (default 0, or the SSD's).
    #[arg(long, value_name = "T0", value_parser = finite)]
    start_time: Option<f64>,
    /// Start value of a parameter or (constant) input; repeatable. A relative
    /// gait.trial_file that exists in the working directory is passed as its absolute path
    /// (the FMU resolves relative names against its resources/).
    #[arg(long = "set", value_name = "NAME=VALUE", action = clap::ArgAction::Append, conflicts_with = "ssp")]
    set: Vec<String>,
    /// The CSV written: time and every output.
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
}

#[derive(Args)]
struct FitGaitArgs {
    /// Directory of Winter's raw marker data.
    #[arg(long, value_name = "DIR", default_value = "../shared/data")]
    data: PathBuf,
    /// The Rust source file written.
    #[arg(
        long,
        value_name = "FILE",
        default_value = "model/src/gait/coefficients.rs"
    )]
    out: PathBuf,
}

#[derive(Args)]
struct InverseDynamicsArgs {
    /// Body mass [kg] (default: the trial's body_mass setting, else 57.75).
    #[arg(long, value_name = "M", value_parser = finite)]
    body_mass: Option<f64>,
    /// A gait trial CSV (docs/gait-trials.md) instead of Winter's stride.
    #[arg(long, value_name = "FILE.csv")]
    trial: Option<PathBuf>,
    /// Body height [m], replacing the trial's height setting (without --trial: Winter's
    /// stride on a body of this height, lengths scaled by height / 1.4876 m).
    #[arg(long, value_name = "M", value_parser = finite)]
    height: Option<f64>,
    /// A segment length [m], replacing the trial's setting (NAME: thigh, leg, hat, heel,
    /// toe, ankle_height); repeatable.
    #[arg(long = "segment", value_name = "NAME=M", action = clap::ArgAction::Append, value_parser = segment)]
    segments: Vec<(usize, f64)>,
    /// The CSV written.
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
}

/// Options shared by the studies on KafoOrthosis.fmu.
#[derive(Args)]
struct StudyArgs {
    /// Patient JSON file (default: the AIS C patient).
    #[arg(long, value_name = "FILE")]
    patient: Option<PathBuf>,
    /// Start on the loop's periodic orbit (true) or on the reference with the integrator
    /// at 0 (false).
    #[arg(long, value_name = "true|false", value_parser = clap::value_parser!(bool))]
    periodic_start: Option<bool>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// KafoOrthosis.fmu to run (default: fmu-out/KafoOrthosis.fmu, from `kafo build`).
    #[arg(long, value_name = "PATH")]
    fmu: Option<PathBuf>,
    /// A gait trial CSV (docs/gait-trials.md) as the reference instead of Winter's stride
    /// (gait.trial_file of every simulation); its plausibility warnings go to stderr.
    #[arg(long, value_name = "FILE.csv")]
    trial: Option<PathBuf>,
    /// Body mass [kg] (patient.body_mass; default: the patient file's, else the trial's
    /// body_mass setting, else 57.75).
    #[arg(long, value_name = "KG", value_parser = finite)]
    body_mass: Option<f64>,
    /// Body height [m] (patient.height; set only when given here or in the patient file).
    #[arg(long, value_name = "M", value_parser = finite)]
    height: Option<f64>,
    /// A segment length [m]: NAME = thigh, leg, hat, heel, toe (patient.NAME_length) or
    /// ankle_height (patient.ankle_height); repeatable; set only when given.
    #[arg(long = "segment", value_name = "NAME=M", action = clap::ArgAction::Append, value_parser = segment)]
    segments: Vec<(usize, f64)>,
}

impl StudyArgs {
    fn body(&self) -> study::BodyOptions {
        study::BodyOptions {
            body_mass: self.body_mass,
            height: self.height,
            segments: segment_slots(&self.segments),
        }
    }
}

/// `--segment` values by [`study::SEGMENTS`] index (the last given wins).
/// The body of `--height` and `--segment` as the FMU parameters patient.height and
/// patient.*_length take it (0 = not given: the trial's setting, else scaled with height).
fn body_options(
    height: Option<f64>,
    segments: &[(usize, f64)],
) -> Result<mechanics::body_dimensions::BodyDimensions, String> {
    let [thigh, leg, hat, heel, toe, ankle] = segment_slots(segments).map(|v| v.unwrap_or(0.0));
    let body = mechanics::body_dimensions::BodyDimensions::from_values([
        height.unwrap_or(0.0),
        thigh,
        leg,
        hat,
        heel,
        toe,
        ankle,
    ]);
    body.validate()?;
    Ok(body)
}

fn segment_slots(given: &[(usize, f64)]) -> [Option<f64>; 6] {
    let mut slots = [None; 6];
    for &(k, v) in given {
        slots[k] = Some(v);
    }
    slots
}

fn segment(s: &str) -> Result<(usize, f64), String> {
    study::parse_segment(s)
}

#[derive(Args)]
struct ExportTrialArgs {
    /// The CSV written.
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
    /// Sample intervals over the stride (≥ 17; default 200); the last row is the next
    /// toe-off.
    #[arg(long, value_name = "N")]
    samples: Option<usize>,
    /// Add grf_x, grf_y, cop_x: the right foot's estimated ground reaction (for a body of
    /// --body-mass kg).
    #[arg(long)]
    grf: bool,
    /// Body mass [kg] of the exported ground reaction (default 57.75).
    #[arg(long, value_name = "M", value_parser = finite)]
    body_mass: Option<f64>,
}

#[derive(Args)]
struct TuneArgs {
    /// Muscle/orthosis weight β ∈ [0, 1] (required unless the --patient file has one).
    #[arg(long, value_name = "B", value_parser = finite)]
    beta: Option<f64>,
    /// Grid points per gain, N in 2..=100 (default 13).
    #[arg(long, value_name = "N", value_parser = grid)]
    grid: Option<usize>,
    /// Cycle duration t_f [s] (default: the --trial's stride duration, else 0.987).
    #[arg(long, value_name = "S", value_parser = finite)]
    duration: Option<f64>,
    /// Simulate every grid point fully (by default the grid is searched branch-and-bound
    /// with the loop-only tracking term as the bound: the same gains and J, fewer
    /// simulations)
    #[arg(long)]
    exhaustive_grid: bool,
    #[command(flatten)]
    study: StudyArgs,
}

#[derive(Args)]
struct FinalTimeArgs {
    /// Proportional gain k_p [V/rad] (≥ 0).
    #[arg(long, value_name = "KP", value_parser = finite)]
    kp: f64,
    /// Integral gain k_i [V/(rad·s)] (≥ 0).
    #[arg(long, value_name = "KI", value_parser = finite)]
    ki: f64,
    /// MISE threshold [rad²] (> 0; default 0.01).
    #[arg(long, value_name = "X", value_parser = finite)]
    threshold: Option<f64>,
    #[command(flatten)]
    study: StudyArgs,
}

#[derive(Args)]
struct CrossCheckArgs {
    /// Root of the cross-check tree written.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Directory holding KafoOrthosis.fmu and LoadSharing.fmu (from `kafo build`).
    #[arg(long, value_name = "DIR", default_value = "fmu-out")]
    fmu_dir: PathBuf,
    /// Directory holding their FMI 3.0 archives, for the 3.0 tree (default: FMU_DIR/fmi3
    /// if it exists; without it only the 2.0 tree is written).
    #[arg(long, value_name = "DIR")]
    fmi3_fmu_dir: Option<PathBuf>,
}

/// A finite f64 (clap names the option in its error).
fn finite(s: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("needs a finite number, got '{s}'"))
}

fn grid(s: &str) -> Result<usize, String> {
    s.parse::<usize>()
        .ok()
        .filter(|n| (2..=100).contains(n))
        .ok_or_else(|| format!("needs an integer in 2..=100, got '{s}'"))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => main_job(),
        Some(Command::Build(a)) => build(&a).map(|paths| {
            for p in paths {
                println!("{}", p.display());
            }
        }),
        Some(Command::ModelDescription(a)) => write_model_descriptions(&a),
        Some(Command::Simulate(a)) => simulate(&a),
        Some(Command::FitGait(a)) => fit_gait(&a),
        Some(Command::ExportTrial(a)) => export_trial(&a),
        Some(Command::InverseDynamics(a)) => inverse_dynamics(&a),
        Some(Command::Tune(a)) => tune(&a),
        Some(Command::FinalTime(a)) => final_time(&a),
        Some(Command::CrossCheck(a)) => cross_check(&a),
        Some(Command::ImportOpensim(a)) => kafo::opensim::run(&a),
        Some(Command::Dist(a)) => dist(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("kafo: {e}");
            ExitCode::FAILURE
        }
    }
}

fn build(a: &BuildArgs) -> Result<Vec<PathBuf>, String> {
    let linux64 = match &a.library {
        Some(p) => p.clone(),
        None => kafo::fmu_binary::host_library()?,
    };
    let mut binaries = vec![(Platform::Linux64, linux64)];
    if let Some(p) = &a.win64_library {
        binaries.push((Platform::Win64, p.clone()));
    }
    package(&binaries, &a.out_dir, a.trial.as_deref())
}

/// `kafo dist`: the portable binaries (kafo::dist), packaged like `kafo build` does.
fn dist(a: &DistArgs) -> Result<(), String> {
    let binaries = kafo::dist::build_binaries(&kafo::dist::DistOptions {
        platforms: a.platforms.clone(),
        install_tools: a.install_tools,
        windows_cli: a.windows_cli,
        arm_cli: a.arm_cli,
    })?;
    for (platform, lib) in binaries.iter().filter(|(p, _)| !p.fmi2_standard()) {
        println!(
            "{} library (FMI 3.0 archives only): {}",
            platform.fmi3_folder(),
            lib.display()
        );
    }
    for p in package(&binaries, &a.out_dir, None)? {
        let len = std::fs::metadata(&p)
            .map_err(|e| format!("{}: {e}", p.display()))?
            .len();
        println!("{} ({len} bytes)", p.display());
        let fmi3 = p.parent().is_some_and(|d| d.ends_with("fmi3"));
        let max = if fmi3 {
            kafo::dist::MAX_FMI3_FMU_BYTES
        } else {
            kafo::dist::MAX_FMU_BYTES
        };
        if p.extension().is_some_and(|e| e == "fmu") && len > max {
            return Err(format!(
                "{} is {len} bytes, over the limit of {max}",
                p.display()
            ));
        }
    }
    Ok(())
}

/// Writes DIR/<model>.fmu (FMI 2.0) and DIR/fmi3/<model>.fmu (FMI 3.0) for every model
/// with `binaries`, and DIR/KafoSystem.ssp.
fn package(
    binaries: &[(Platform, PathBuf)],
    out_dir: &Path,
    trial: Option<&Path>,
) -> Result<Vec<PathBuf>, String> {
    let trial = match trial {
        Some(f) => {
            for w in kafo::study::load_trial_file(f)?.warning_lines() {
                eprintln!("kafo build: {w}");
            }
            let bytes =
                std::fs::read(f).map_err(|e| format!("cannot read {}: {e}", f.display()))?;
            Some(vec![(
                kafo_fmu::fmu::gait_trial::PACKED_TRIAL.to_string(),
                bytes,
            )])
        }
        None => None,
    };
    // In parallel: compressing the binaries is most of the packaging time.
    let fmi3_dir = out_dir.join("fmi3");
    let registry = fmu::registry();
    let versions: Vec<(bool, &fmu::Entry)> = [false, true]
        .into_iter()
        .flat_map(|v| registry.iter().map(move |e| (v, e)))
        .collect();
    // FMI 2.0 archives hold the platforms FMI 2.0 names; FMI 3.0 ones every platform.
    let fmi2_binaries: Vec<(Platform, PathBuf)> = binaries
        .iter()
        .filter(|(p, _)| p.fmi2_standard())
        .cloned()
        .collect();
    let mut paths = versions
        .par_iter()
        .filter(|&&(fmi3, _)| fmi3 || !fmi2_binaries.is_empty())
        .map(|&(fmi3, entry)| {
            let binaries = if fmi3 { binaries } else { &fmi2_binaries[..] };
            let documentation = (entry.documentation)();
            let description = if fmi3 {
                (entry.model_description3)()
            } else {
                (entry.model_description)()
            };
            // Only the FMUs with the parameter get the trial.
            let (description, resources) = match &trial {
                Some(r) if description.contains(TRIAL_VARIABLE) => {
                    (with_packed_trial_start(description)?, r.as_slice())
                }
                _ => (description.to_string(), &[][..]),
            };
            let contents = FmuContents {
                fmi3,
                model_identifier: entry.model_identifier,
                model_description: &description,
                documentation: &documentation,
                binaries,
                resources,
            };
            write_fmu(&contents, if fmi3 { &fmi3_dir } else { out_dir })
        })
        .collect::<Result<Vec<_>, _>>()?;
    if !fmi2_binaries.is_empty() {
        paths.extend(kafo::ssp::write_kafo_system(out_dir)?);
    }
    Ok(paths)
}

const TRIAL_VARIABLE: &str = "name=\"gait.trial_file\"";

/// The model description with gait.trial_file starting as the packed trial's name. The
/// GUID stays the binary's: it identifies the variables, which are unchanged, and the
/// binary starts gait.trial_file with that name itself when resources/ holds the trial.
fn with_packed_trial_start(description: &str) -> Result<String, String> {
    let at = description
        .find(TRIAL_VARIABLE)
        .ok_or("model description without gait.trial_file")?;
    // FMI 2.0: <String start=""/>; FMI 3.0: <Start value=""/> inside <String>.
    let packed = kafo_fmu::fmu::gait_trial::PACKED_TRIAL;
    for (empty, attribute) in [
        ("<String start=\"\"/>", "<String start=\""),
        ("<Start value=\"\"/>", "<Start value=\""),
    ] {
        if let Some(k) = description[at..].find(empty).map(|k| at + k) {
            return Ok(format!(
                "{}{attribute}{packed}\"/>{}",
                &description[..k],
                &description[k + empty.len()..]
            ));
        }
    }
    Err("gait.trial_file has no empty start value".into())
}

fn write_model_descriptions(a: &ModelDescriptionArgs) -> Result<(), String> {
    let dir3 = a.out_dir.join("fmi3");
    for dir in [&a.out_dir, &dir3] {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    for entry in fmu::registry() {
        for (dir, text) in [
            (&a.out_dir, (entry.model_description)()),
            (&dir3, (entry.model_description3)()),
        ] {
            let path = dir.join(format!("{}.xml", entry.model_identifier));
            std::fs::write(&path, text)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            println!("{}", path.display());
        }
    }
    Ok(())
}

fn simulate(a: &SimulateArgs) -> Result<(), String> {
    if let Some(set) = &a.parameter_set {
        return Err(format!(
            "--parameter-set was removed: each patient is a system description of its own now; use --ssp FILE --variant {set}"
        ));
    }
    if let Some(ssp) = &a.ssp {
        return kafo::ssp::simulate_command(&kafo::ssp::SspRun {
            path: ssp,
            variant: a.variant.as_deref(),
            algorithm: a.algorithm.as_deref(),
            start_time: a.start_time,
            stop_time: a.stop_time,
            step: a.step,
            out: &a.out,
        });
    }
    let (Some(fmu_path), Some(stop), Some(step)) = (&a.fmu, a.stop_time, a.step) else {
        return Err("simulate needs --fmu PATH --stop-time T --step H (or --ssp FILE.ssp)".into());
    };
    // FMI 2.0 or 3.0, as its modelDescription.xml says; the same run and CSV either way.
    let result = master::simulate_file(&master::FileRun {
        fmu: fmu_path,
        start_time: a.start_time.unwrap_or(0.0),
        stop_time: stop,
        step_size: step,
        set: &a.set,
        out: &a.out,
    })
    .map_err(|e| e.to_string())?;
    println!(
        "{} rows of {} outputs written to {}",
        result.time.len(),
        result.names.len(),
        a.out.display()
    );
    Ok(())
}

/// The FMU of `--fmu`, default fmu-out/KafoOrthosis.fmu (written by `kafo build`).
fn open_kafo_fmu(s: &StudyArgs) -> Result<Fmu, String> {
    let path = s
        .fmu
        .clone()
        .unwrap_or_else(|| PathBuf::from("fmu-out/KafoOrthosis.fmu"));
    Fmu::open(&path).map_err(|e| {
        let hint = if s.fmu.is_none() {
            " (run `kafo build` first or pass --fmu PATH)"
        } else {
            ""
        };
        format!("cannot open {}{hint}: {e}", path.display())
    })
}

/// `--patient FILE` (with β from `beta` unless the file has one), else the AIS C patient;
/// then the body of the command line, the file and the `--trial` (whose plausibility
/// warnings are printed on stderr): see [`study::apply_body`].
fn study_patient(
    s: &StudyArgs,
    beta: Option<f64>,
) -> Result<(StudyPatient, study::MassSource, Option<study::LoadedTrial>), String> {
    let (mut patient, file_mass) = match &s.patient {
        Some(file) => study::load_patient_file_with_mass(file, beta)?,
        None => (StudyPatient::ais_c(beta.unwrap_or(0.5)), None),
    };
    let trial = s.trial.as_deref().map(study::load_trial_file).transpose()?;
    if let Some(t) = &trial {
        for w in t.warning_lines() {
            eprintln!("kafo: {w}");
        }
    }
    let source = study::apply_body(
        &mut patient,
        &s.body(),
        file_mass,
        trial.as_ref().map(|t| &t.fit.trajectory.body),
    );
    patient.validate()?;
    Ok((patient, source, trial))
}

/// The patient's body for the printout: mass (and its source), height and segments given.
fn body_text(patient: &StudyPatient, source: study::MassSource) -> String {
    let mut t = format!("{} kg ({})", patient.body_mass, source.label());
    if let Some(h) = patient.height {
        t.push_str(&format!(", height {h} m"));
    }
    for ((name, _), v) in study::SEGMENTS.iter().zip(patient.segments) {
        if let Some(v) = v {
            t.push_str(&format!(", {name} {v} m"));
        }
    }
    t
}

fn tune(a: &TuneArgs) -> Result<(), String> {
    let beta = a.beta;
    if beta.is_none() && a.study.patient.is_none() {
        return Err("tune needs --beta B (or a --patient FILE with a beta)".to_string());
    }
    let (mut patient, mass_source, trial) = study_patient(&a.study, beta)?;
    if let Some(b) = beta {
        patient.beta = b;
    }
    patient.validate()?;
    let mut opts = TuneOptions {
        bounded_grid: !a.exhaustive_grid,
        ..TuneOptions::default()
    };
    if let Some(n) = a.grid {
        opts.grid = (n, n);
    }
    if let Some(p) = a.study.periodic_start {
        opts.periodic_start = p;
    }
    opts.trial = a.study.trial.clone();
    // The cycle: --duration, else the trial's own stride, else Winter's.
    let duration_source = match (a.duration, &trial) {
        (Some(d), _) => {
            opts.duration = d;
            "--duration"
        }
        (None, Some(t)) => {
            opts.duration = t.fit.stride_duration;
            "the trial's stride"
        }
        (None, None) => "Winter's stride",
    };
    let fmu = open_kafo_fmu(&a.study)?;
    let r = study::tune(&fmu, &patient, &opts).map_err(|e| e.to_string())?;
    // One recorded cycle at the tuned gains for what J does not say: how the knee torque is
    // shared and the peak muscle power (population studies report them per patient), on
    // the same reference as the tuning.
    let cycle = study::report::record_cycle_on(
        &fmu,
        &patient,
        r.kp,
        r.ki,
        opts.duration,
        opts.periodic_start,
        trial.as_ref().map(|t| t.path.as_str()),
    )
    .and_then(|c| study::report::summarize(&c, r.kp, r.ki))
    .map_err(|e| format!("recording the tuned cycle: {e}"))?;
    if a.study.json {
        let j = serde_json::json!({
            "patient": patient.name,
            "beta": patient.beta,
            "kp": r.kp,
            "ki": r.ki,
            "cost": r.cost,
            "cost_muscle": r.cost_muscle,
            "cost_tracking": r.cost_tracking,
            "mise": r.mise,
            "simulations": r.simulations,
            "evaluations": r.evaluations,
            "grid_simulations": r.grid_simulations,
            "bound_simulations": r.bound_simulations,
            "grid_skipped": r.grid_skipped,
            "infeasible": r.infeasible,
            "duration": opts.duration,
            "body_mass": patient.body_mass,
            "height": patient.height,
            "trial": trial.as_ref().map(|t| t.path.clone()),
            "grid": opts.grid.0,
            "orthosis_share": cycle.orthosis_share(),
            "orthosis_knee_impulse": cycle.orthosis_knee_impulse,
            "muscle_knee_impulse": cycle.muscle_knee_impulse,
            "peak_muscle_power": cycle.peak_muscle_power,
            "peak_orthosis_knee_torque": cycle.peak_orthosis_knee_torque,
            "max_residual": cycle.max_residual,
            "summary_simulations": 1,
        });
        println!("{j}");
    } else {
        println!(
            "patient {} (beta = {}, {}), one cycle of {} s ({duration_source}), periodic start {}",
            patient.name,
            patient.beta,
            body_text(&patient, mass_source),
            opts.duration,
            opts.periodic_start
        );
        println!("kp = {:.4} V/rad, ki = {:.4} V/(rad·s)", r.kp, r.ki);
        println!(
            "J = {:.6} (muscle {:.6}, tracking {:.6}); MISE = {:.4e} rad²",
            r.cost, r.cost_muscle, r.cost_tracking, r.mise
        );
        println!(
            "{} simulations for {} evaluations of J ({} grid {}×{} with {} loop-only bounds and {} points skipped, {} local; {} evaluations discarded by the FMU as infeasible)",
            r.simulations,
            r.evaluations,
            r.grid_simulations,
            opts.grid.0,
            opts.grid.1,
            r.bound_simulations,
            r.grid_skipped,
            r.simulations - r.grid_simulations,
            r.infeasible
        );
        println!(
            "at the tuned gains: orthosis share of the knee torque {:.1} %, peak muscle power {:.1} W, \
             peak orthosis knee torque {:.1} N·m, max reserve torque {:.3e} N·m (1 more simulation)",
            100.0 * cycle.orthosis_share(),
            cycle.peak_muscle_power,
            cycle.peak_orthosis_knee_torque,
            cycle.max_residual
        );
    }
    Ok(())
}

fn final_time(a: &FinalTimeArgs) -> Result<(), String> {
    let (kp, ki) = (a.kp, a.ki);
    if kp < 0.0 || ki < 0.0 {
        return Err(format!("gains must be ≥ 0, got --kp {kp} --ki {ki}"));
    }
    let (patient, mass_source, _) = study_patient(&a.study, Some(0.5))?;
    let mut opts = FinalTimeOptions::default();
    if let Some(t) = a.threshold {
        if t <= 0.0 {
            return Err(format!("--threshold must be > 0, got {t}"));
        }
        opts.threshold = t;
    }
    if let Some(p) = a.study.periodic_start {
        opts.periodic_start = p;
    }
    opts.trial = a.study.trial.clone();
    let fmu = open_kafo_fmu(&a.study)?;
    let r = study::final_time(&fmu, &patient, kp, ki, &opts).map_err(|e| e.to_string())?;
    if a.study.json {
        let j = serde_json::json!({
            "kp": kp,
            "ki": ki,
            "threshold": opts.threshold,
            "final_time": r.final_time,
            "mise": r.mise,
            "lower": r.lower,
            "lower_mise": r.lower_mise,
            "at_range_start": r.at_range_start,
            "simulations": r.simulations,
            "body_mass": patient.body_mass,
            "height": patient.height,
        });
        println!("{j}");
    } else {
        let note = if r.at_range_start {
            " (every duration of the range passes: range start)"
        } else {
            ""
        };
        println!(
            "patient {} ({})",
            patient.name,
            body_text(&patient, mass_source)
        );
        println!(
            "final time t_f = {:.4} s{note}: MISE = {:.6} rad² < {} rad² for every longer duration up to {} s",
            r.final_time, r.mise, opts.threshold, opts.range.1
        );
        if let (Some(lo), Some(m)) = (r.lower, r.lower_mise) {
            println!("at {lo:.4} s MISE = {m:.6} rad²");
        }
        println!("{} simulations", r.simulations);
    }
    Ok(())
}

fn fit_gait(a: &FitGaitArgs) -> Result<(), String> {
    let report = gait::fit::fit_gait_command(&a.data, &a.out)?;
    println!("{report}");
    println!("coefficients written to {}", a.out.display());
    Ok(())
}

fn inverse_dynamics(a: &InverseDynamicsArgs) -> Result<(), String> {
    let (csv, frames, mass) = match &a.trial {
        Some(f) => {
            let text = std::fs::read_to_string(f)
                .map_err(|e| format!("cannot read {}: {e}", f.display()))?;
            let fit = gait::trial::load_trial(&text, &gait::GaitTrajectory::winter())
                .map_err(|e| format!("{}: {e}", f.display()))?;
            for w in &fit.warnings {
                eprintln!("kafo: warning: trial {}: {w}", f.display());
            }
            println!("{}", fit.report());
            let mass = a
                .body_mass
                .or(fit.trajectory.body.body_mass)
                .unwrap_or(mechanics::DEFAULT_BODY_MASS);
            mechanics::BodyParameters::new(mass).validate()?;
            let frames = fit.stride_samples + 1;
            // The command line's body over the trial's settings, applied as the FMUs apply
            // patient.*: lengths, and Winter's hip path scaled when the trial gives none.
            let body = body_options(a.height, &a.segments)?;
            let gait = body.apply(&fit.trajectory);
            (
                mechanics::inverse_dynamics::inverse_dynamics_csv_for(&gait, mass, frames),
                frames,
                mass,
            )
        }
        None => {
            let mass = a.body_mass.unwrap_or(mechanics::DEFAULT_BODY_MASS);
            mechanics::BodyParameters::new(mass).validate()?;
            if a.height.is_none() && a.segments.is_empty() {
                (mechanics::inverse_dynamics_csv(mass), 70, mass)
            } else {
                // Winter's stride on the body the options give, at the 70 trial frames.
                let body = body_options(a.height, &a.segments)?;
                let gait = body.apply(&gait::GaitTrajectory::winter());
                let csv = mechanics::inverse_dynamics::inverse_dynamics_csv_for(&gait, mass, 70);
                (csv, 70, mass)
            }
        }
    };
    std::fs::write(&a.out, csv).map_err(|e| format!("cannot write {}: {e}", a.out.display()))?;
    println!(
        "{frames} frames of inverse dynamics ({mass} kg) written to {}",
        a.out.display()
    );
    Ok(())
}

fn export_trial(a: &ExportTrialArgs) -> Result<(), String> {
    let samples = a.samples.unwrap_or(200);
    let mass = a.body_mass.unwrap_or(mechanics::DEFAULT_BODY_MASS);
    mechanics::BodyParameters::new(mass).validate()?;
    let w = gait::GaitTrajectory::winter();
    let rows = a
        .grf
        .then(|| mechanics::measured_grf::estimated_rows(&w, mass, samples));
    let mut title = String::from(
        "Winter's stride (Biomechanics and Motor Control of Human Movement, Appendix A), \
         right toe-off to toe-off, as embedded in kafo (kafo export-trial)",
    );
    if a.grf {
        title.push_str(&format!(
            "\ngrf_x, grf_y, cop_x: the right foot's estimated ground reaction for {mass} kg"
        ));
    }
    let csv = gait::trial::export_csv(&w, samples, rows.as_ref(), &title)?;
    std::fs::write(&a.out, csv).map_err(|e| format!("cannot write {}: {e}", a.out.display()))?;
    println!(
        "{} rows of Winter's stride written to {}",
        samples + 1,
        a.out.display()
    );
    Ok(())
}

fn cross_check(a: &CrossCheckArgs) -> Result<(), String> {
    use kafo::cross_check::{write_trees, Tree};
    let default3 = a.fmu_dir.join("fmi3");
    let fmi3 = match &a.fmi3_fmu_dir {
        Some(d) if !d.is_dir() => {
            return Err(format!("--fmi3-fmu-dir {}: no such directory", d.display()))
        }
        Some(d) => Some(d.as_path()),
        None => default3.is_dir().then_some(default3.as_path()),
    };
    let mut trees = vec![(Tree::Fmi2, a.fmu_dir.as_path())];
    trees.extend(fmi3.map(|d| (Tree::Fmi3, d)));
    let report = write_trees(&trees, &a.out)?;
    print!("{report}");
    if fmi3.is_none() {
        println!(
            "no {}: the FMI 3.0 tree was not written",
            default3.display()
        );
    }
    Ok(())
}

/// The README's first command: build the FMUs and run the three patients of SPEC §8 over
/// one nominal cycle through the Rust master.
fn main_job() -> Result<(), String> {
    let paths = build(&BuildArgs {
        out_dir: PathBuf::from("fmu-out"),
        library: None,
        win64_library: None,
        trial: None,
    })?;
    for p in &paths {
        println!("built {}", p.display());
    }
    let kafo_path = Path::new("fmu-out").join("KafoOrthosis.fmu");
    let fmu = Fmu::open(&kafo_path).map_err(|e| e.to_string())?;
    let duration = 0.987;
    println!();
    println!("One nominal gait cycle ({duration} s, 1 ms communication step) through the Rust FMI master,");
    println!("paper Table 1 gains, AIS C weakness. Start 'ref': on the reference with the integrator at 0");
    println!("(SPEC §7); start 'orbit': on the loop's periodic orbit (a patient already walking).");
    println!(
        "{:<16} {:>5} {:>4} {:>5} {:>5} {:>12} {:>9} {:>8} {:>8} {:>8} {:>10} {:>10} {:>10}",
        "patient",
        "start",
        "beta",
        "kp",
        "ki",
        "MISE[rad2]",
        "|e|max°",
        "J",
        "J_musc",
        "J_track",
        "|To,k|max",
        "|Pm|max W",
        "resid.max"
    );
    for (p, periodic) in [false, true]
        .iter()
        .flat_map(|&b| PRESETS.iter().map(move |p| (p, b)))
    {
        let parameters = study::report::cycle_assignments(p.fmu_parameters(), duration, periodic);
        let outputs = [
            "knee.error",
            "metrics.mise",
            "metrics.cost",
            "metrics.cost_muscle",
            "metrics.cost_tracking",
            "orthosis.torque[2]",
            "muscle.power",
            "sharing.residual",
        ];
        let opts = SimulationOptions {
            start_time: 0.0,
            stop_time: duration,
            step_size: 1e-3,
            parameters,
            outputs: outputs.iter().map(|s| s.to_string()).collect(),
            logging_on: false,
        };
        let r = master::simulate(&fmu, &opts).map_err(|e| e.to_string())?;
        let col = |n: &str| r.column(n).ok_or_else(|| format!("no {n} output"));
        let last =
            |n: &str| col(n).and_then(|c| c.last().copied().ok_or_else(|| format!("{n} is empty")));
        let peak = |n: &str| col(n).map(|c| c.iter().fold(0.0f64, |m, e| m.max(e.abs())));
        println!(
            "{:<16} {:>5} {:>4} {:>5} {:>5} {:>12.4e} {:>9.2} {:>8.4} {:>8.4} {:>8.4} {:>10.1} {:>10.1} {:>10.1}",
            p.disability,
            if periodic { "orbit" } else { "ref" },
            p.beta,
            p.kp,
            p.ki,
            last("metrics.mise")?,
            peak("knee.error")?.to_degrees(),
            last("metrics.cost")?,
            last("metrics.cost_muscle")?,
            last("metrics.cost_tracking")?,
            peak("orthosis.torque[2]")?,
            peak("muscle.power")?,
            peak("sharing.residual")?,
        );
    }
    println!("\n|To,k|max: peak orthosis knee torque [N·m]; resid.max: peak reserve torque the muscles and orthosis could not supply [N·m].");

    // The paper's studies (SPEC §8) on the same FMU: tuned gains, final times, the
    // reproduction report (kafo::study::report) in fmu-out/report/.
    println!("\nTuning (k_p, k_i) per patient at t_f = {duration} s (J, periodic-orbit start, k_p ∈ [0.1, 100],");
    println!("k_i ∈ [0, 100]) and final times (MISE < 0.01 rad²) at the Table 1 and tuned gains:");
    let started = std::time::Instant::now();
    let tty = std::io::stdout().is_terminal();
    let mut progress = |done: usize, total: usize, msg: &str| {
        let t = started.elapsed().as_secs_f64();
        if tty {
            let width = 24;
            let filled = (width * done) / total.max(1);
            print!(
                "\r\x1b[2K[{}{}] {done}/{total} {t:6.1} s  {msg}",
                "#".repeat(filled),
                "-".repeat(width - filled)
            );
            if done == total {
                println!();
            }
            let _ = std::io::stdout().flush();
        } else {
            println!("[{done}/{total}] {t:7.1} s  {msg}");
        }
    };
    let report = study::report::run(&fmu, &PRESETS, &ReportOptions::default(), &mut progress)
        .map_err(|e| e.to_string())?;
    let dir = Path::new("fmu-out").join("report");
    let files = study::report::write(&report, &dir).map_err(|e| e.to_string())?;
    println!(
        "{} report files written to {}/ (report.md: table and plots)",
        files.len(),
        dir.display()
    );
    println!("studies took {:.1} s\n", started.elapsed().as_secs_f64());
    println!(
        "Reproduction table (also {}):",
        dir.join("report.md").display()
    );
    print!("{}", report.table_text());
    Ok(())
}
