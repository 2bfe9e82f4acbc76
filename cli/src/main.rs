//! `kafo`: builds the FMUs, runs the paper's studies through the Rust FMI master, and
//! derives the embedded gait coefficients. Run `kafo help` for the commands.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use kafo::study::report::ReportOptions;
use kafo::study::{self, FinalTimeOptions, StudyPatient, TuneOptions};
use kafo_fmu::fmu;
use kafo_fmu::model::gait;
use kafo_fmu::model::mechanics;
use kafo_fmu::model::patient::PRESETS;
use kafo_master::package::{write_fmu, FmuContents, Platform};
use kafo_master::{self as master, Fmu, SimulationOptions, Value};

const USAGE: &str = "\
kafo — reference FMI 2.0 FMUs of a stance-control knee-ankle-foot orthosis

USAGE:
  kafo                      build the FMUs into fmu-out/ and run the paper's three patients
  kafo build [--out-dir DIR] [--library PATH]
                            write DIR/<model>.fmu for every model (default DIR: fmu-out)
  kafo model-description [--out-dir DIR]
                            write DIR/<model>.xml (default DIR: modelDescription)
  kafo simulate --fmu PATH --stop-time T --step H [--start-time T0] [--set NAME=VALUE]... --out FILE.csv
                            run an FMU through the Rust master and write its outputs
  kafo simulate --ssp FILE.ssp [--parameter-set low|fair|high] [--stop-time T] [--step H]
                [--algorithm gauss-seidel|jacobi|fmpy] --out FILE.csv
                            run an SSP system (fmu-out/KafoSystem.ssp) through the Rust system
                            master and write every connector (defaults: the SSD's experiment,
                            parameter set fair, Gauss-Seidel)
  kafo fit-gait [--data DIR] [--out FILE]
                            fit the gait Fourier series to Winter's raw markers and write the
                            Rust source of the coefficients
                            (defaults: ../shared/data, src/model/gait/coefficients.rs)
  kafo inverse-dynamics [--body-mass M] --out FILE.csv
                            net joint torques of Winter's stride, one row per trial frame 1-70
                            (frame,time,phase,hip_angle,knee_angle,ankle_angle,grf_x,grf_y,
                            cop_x,hip_torque,knee_torque,ankle_torque; SI units; default
                            M: 57.75 kg)
  kafo tune --beta B [--patient FILE] [--grid N] [--periodic-start true|false] [--json] [--fmu PATH]
                            PI gains (k_p, k_i) minimizing J over one nominal cycle (0.987 s):
                            N×N grid over k_p ∈ [0.1, 100], k_i ∈ [0, 100] (default N 13),
                            then Nelder–Mead; FILE: patient JSON (default: AIS C patient);
                            --beta overrides the file's beta (default FMU:
                            fmu-out/KafoOrthosis.fmu; periodic start default true)
  kafo final-time --kp KP --ki KI [--patient FILE] [--threshold 0.01] [--periodic-start true|false]
                  [--json] [--fmu PATH]
                            shortest cycle duration in [0.1, 10] s from which on every longer
                            duration has MISE < threshold [rad²], to 1e-4 s
  kafo help                 this text
";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        None => main_job(),
        Some("build") => build(&args[1..]).map(|paths| {
            for p in paths {
                println!("{}", p.display());
            }
        }),
        Some("model-description") => write_model_descriptions(&args[1..]),
        Some("simulate") => simulate(&args[1..]),
        Some("fit-gait") => fit_gait(&args[1..]),
        Some("inverse-dynamics") => inverse_dynamics(&args[1..]),
        Some("tune") => tune(&args[1..]),
        Some("final-time") => final_time(&args[1..]),
        Some("help" | "--help" | "-h") => {
            print!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown command '{other}'\n\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("kafo: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Options of a subcommand: `--name value` pairs, repeated names kept in order, and
/// value-less `--flag`s.
struct Options {
    pairs: Vec<(String, String)>,
    flags: Vec<String>,
}

impl Options {
    fn parse(args: &[String], known: &[&str]) -> Result<Self, String> {
        Self::parse_with_flags(args, known, &[])
    }

    fn parse_with_flags(args: &[String], known: &[&str], flags: &[&str]) -> Result<Self, String> {
        let mut pairs = Vec::new();
        let mut set_flags = Vec::new();
        let mut it = args.iter();
        while let Some(a) = it.next() {
            let Some(name) = a.strip_prefix("--") else {
                return Err(format!("unexpected argument '{a}'"));
            };
            if flags.contains(&name) {
                set_flags.push(name.to_string());
                continue;
            }
            if !known.contains(&name) {
                return Err(format!(
                    "unknown option '--{name}' (known: {})",
                    known
                        .iter()
                        .chain(flags)
                        .map(|k| format!("--{k}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
            let value = it
                .next()
                .ok_or_else(|| format!("option '--{name}' needs a value"))?;
            pairs.push((name.to_string(), value.clone()));
        }
        Ok(Options {
            pairs,
            flags: set_flags,
        })
    }

    fn flag(&self, name: &str) -> bool {
        self.flags.iter().any(|f| f == name)
    }

    fn boolean(&self, name: &str) -> Result<Option<bool>, String> {
        self.get(name)
            .map(|v| match v {
                "true" => Ok(true),
                "false" => Ok(false),
                _ => Err(format!("--{name} needs true or false, got '{v}'")),
            })
            .transpose()
    }

    fn get(&self, name: &str) -> Option<&str> {
        self.pairs
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    fn all(&self, name: &str) -> Vec<&str> {
        self.pairs
            .iter()
            .filter(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
            .collect()
    }

    fn number(&self, name: &str) -> Result<Option<f64>, String> {
        self.get(name)
            .map(|v| {
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| format!("--{name} needs a finite number, got '{v}'"))
            })
            .transpose()
    }
}

fn build(args: &[String]) -> Result<Vec<PathBuf>, String> {
    let o = Options::parse(args, &["out-dir", "library"])?;
    let out_dir = PathBuf::from(o.get("out-dir").unwrap_or("fmu-out"));
    let library = match o.get("library") {
        Some(p) => PathBuf::from(p),
        None => kafo::fmu_binary::host_library()?,
    };
    let binaries = [(Platform::Linux64, library)];
    let mut paths = fmu::registry()
        .iter()
        .map(|entry| {
            let documentation = (entry.documentation)();
            let contents = FmuContents {
                model_identifier: entry.model_identifier,
                model_description: (entry.model_description)(),
                documentation: &documentation,
                binaries: &binaries,
                resources: &[],
            };
            write_fmu(&contents, &out_dir)
        })
        .collect::<Result<Vec<_>, _>>()?;
    paths.push(kafo::ssp::write_kafo_system(&out_dir)?);
    Ok(paths)
}

fn write_model_descriptions(args: &[String]) -> Result<(), String> {
    let o = Options::parse(args, &["out-dir"])?;
    let dir = PathBuf::from(o.get("out-dir").unwrap_or("modelDescription"));
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    for entry in fmu::registry() {
        let path = dir.join(format!("{}.xml", entry.model_identifier));
        std::fs::write(&path, (entry.model_description)())
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        println!("{}", path.display());
    }
    Ok(())
}

fn simulate(args: &[String]) -> Result<(), String> {
    if args.iter().any(|a| a == "--ssp") {
        return kafo::ssp::simulate_command(args);
    }
    let o = Options::parse(
        args,
        &["fmu", "stop-time", "step", "start-time", "set", "out"],
    )?;
    let path = o.get("fmu").ok_or("simulate needs --fmu PATH")?;
    let out = o.get("out").ok_or("simulate needs --out FILE.csv")?;
    let stop = o
        .number("stop-time")?
        .ok_or("simulate needs --stop-time T")?;
    let step = o.number("step")?.ok_or("simulate needs --step H")?;
    let start = o.number("start-time")?.unwrap_or(0.0);
    if step <= 0.0 {
        return Err(format!("--step must be > 0, got {step}"));
    }
    if stop < start {
        return Err(format!("--stop-time {stop} is before --start-time {start}"));
    }
    let fmu = Fmu::open(path).map_err(|e| e.to_string())?;
    let mut parameters = Vec::new();
    for a in o.all("set") {
        parameters
            .push(master::parse_assignment(a, fmu.model_description()).map_err(|e| e.to_string())?);
    }
    let opts = SimulationOptions {
        start_time: start,
        stop_time: stop,
        step_size: step,
        parameters,
        outputs: Vec::new(),
        logging_on: false,
    };
    let result = master::simulate(&fmu, &opts).map_err(|e| e.to_string())?;
    result.write_csv(out).map_err(|e| e.to_string())?;
    println!(
        "{} rows of {} outputs written to {out}",
        result.time.len(),
        result.names.len()
    );
    Ok(())
}

/// The FMU of `--fmu`, default fmu-out/KafoOrthosis.fmu (written by `kafo build`).
fn open_kafo_fmu(o: &Options) -> Result<Fmu, String> {
    let path = o.get("fmu").unwrap_or("fmu-out/KafoOrthosis.fmu");
    Fmu::open(path).map_err(|e| {
        let hint = if o.get("fmu").is_none() {
            " (run `kafo build` first or pass --fmu PATH)"
        } else {
            ""
        };
        format!("cannot open {path}{hint}: {e}")
    })
}

/// `--patient FILE` (with β from `beta` unless the file has one), else the AIS C patient.
fn study_patient(o: &Options, beta: Option<f64>) -> Result<StudyPatient, String> {
    match o.get("patient") {
        Some(file) => study::load_patient_file(file, beta),
        None => Ok(StudyPatient::ais_c(beta.unwrap_or(0.5))),
    }
}

fn tune(args: &[String]) -> Result<(), String> {
    let o = Options::parse_with_flags(
        args,
        &["beta", "patient", "grid", "periodic-start", "fmu"],
        &["json"],
    )?;
    let beta = o.number("beta")?;
    if beta.is_none() && o.get("patient").is_none() {
        return Err("tune needs --beta B (or a --patient FILE with a beta)".to_string());
    }
    let mut patient = study_patient(&o, beta)?;
    if let Some(b) = beta {
        patient.beta = b;
    }
    patient.validate()?;
    let mut opts = TuneOptions::default();
    if let Some(n) = o.get("grid") {
        let n: usize = n
            .parse()
            .ok()
            .filter(|n| (2..=100).contains(n))
            .ok_or_else(|| format!("--grid needs an integer in 2..=100, got '{n}'"))?;
        opts.grid = (n, n);
    }
    if let Some(p) = o.boolean("periodic-start")? {
        opts.periodic_start = p;
    }
    let fmu = open_kafo_fmu(&o)?;
    let r = study::tune(&fmu, &patient, &opts).map_err(|e| e.to_string())?;
    if o.flag("json") {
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
            "grid_simulations": r.grid_simulations,
            "infeasible": r.infeasible,
        });
        println!("{j}");
    } else {
        println!(
            "patient {} (beta = {}), one cycle of {} s, periodic start {}",
            patient.name, patient.beta, opts.duration, opts.periodic_start
        );
        println!("kp = {:.4} V/rad, ki = {:.4} V/(rad·s)", r.kp, r.ki);
        println!(
            "J = {:.6} (muscle {:.6}, tracking {:.6}); MISE = {:.4e} rad²",
            r.cost, r.cost_muscle, r.cost_tracking, r.mise
        );
        println!(
            "{} simulations ({} grid {}×{}, {} local; {} discarded by the FMU as infeasible)",
            r.simulations,
            r.grid_simulations,
            opts.grid.0,
            opts.grid.1,
            r.simulations - r.grid_simulations,
            r.infeasible
        );
    }
    Ok(())
}

fn final_time(args: &[String]) -> Result<(), String> {
    let o = Options::parse_with_flags(
        args,
        &["kp", "ki", "patient", "threshold", "periodic-start", "fmu"],
        &["json"],
    )?;
    let kp = o.number("kp")?.ok_or("final-time needs --kp KP")?;
    let ki = o.number("ki")?.ok_or("final-time needs --ki KI")?;
    if kp < 0.0 || ki < 0.0 {
        return Err(format!("gains must be ≥ 0, got --kp {kp} --ki {ki}"));
    }
    let patient = study_patient(&o, Some(0.5))?;
    let mut opts = FinalTimeOptions::default();
    if let Some(t) = o.number("threshold")? {
        if t <= 0.0 {
            return Err(format!("--threshold must be > 0, got {t}"));
        }
        opts.threshold = t;
    }
    if let Some(p) = o.boolean("periodic-start")? {
        opts.periodic_start = p;
    }
    let fmu = open_kafo_fmu(&o)?;
    let r = study::final_time(&fmu, &patient, kp, ki, &opts).map_err(|e| e.to_string())?;
    if o.flag("json") {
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
        });
        println!("{j}");
    } else {
        let note = if r.at_range_start {
            " (every duration of the range passes: range start)"
        } else {
            ""
        };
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

fn fit_gait(args: &[String]) -> Result<(), String> {
    let o = Options::parse(args, &["data", "out"])?;
    let data = PathBuf::from(o.get("data").unwrap_or("../shared/data"));
    let out = PathBuf::from(o.get("out").unwrap_or("src/model/gait/coefficients.rs"));
    let report = gait::fit::fit_gait_command(&data, &out)?;
    println!("{report}");
    println!("coefficients written to {}", out.display());
    Ok(())
}

fn inverse_dynamics(args: &[String]) -> Result<(), String> {
    let o = Options::parse(args, &["body-mass", "out"])?;
    let out = o
        .get("out")
        .ok_or("inverse-dynamics needs --out FILE.csv")?;
    let mass = o
        .number("body-mass")?
        .unwrap_or(mechanics::DEFAULT_BODY_MASS);
    mechanics::BodyParameters::new(mass).validate()?;
    std::fs::write(out, mechanics::inverse_dynamics_csv(mass))
        .map_err(|e| format!("cannot write {out}: {e}"))?;
    println!("70 frames of inverse dynamics ({mass} kg) written to {out}");
    Ok(())
}

/// The README's first command: build the FMUs and run the three patients of SPEC §8 over
/// one nominal cycle through the Rust master.
fn main_job() -> Result<(), String> {
    let paths = build(&[])?;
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
        let mut parameters: Vec<(String, Value)> = p
            .fmu_parameters()
            .into_iter()
            .map(|(n, v)| (n, Value::Real(v)))
            .collect();
        parameters.push(("gait.duration".into(), Value::Real(duration)));
        parameters.push(("controller.periodic_start".into(), Value::Boolean(periodic)));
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
