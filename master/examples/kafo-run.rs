//! `kafo-run simulate --fmu F --stop-time T --step H --out F.csv [--start-time T0]
//! [--set NAME=VALUE]…`: one FMU through the master, the CSV `kafo simulate --fmu` writes
//! (both call `kafo_master::simulate_file`).
//!
//! The portable tests' master on the foreign platforms (win64 under wine, aarch64-linux
//! under qemu): it depends on the importer alone, so cross-building it (std rebuilt) takes
//! a fraction of the whole CLI's time (docs/platforms.md). The arguments are parsed by hand
//! for the same reason: clap is the CLI's, and these six options are all it takes.

use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: kafo-run simulate --fmu F.fmu --stop-time T --step H --out F.csv \
                     [--start-time T0] [--set NAME=VALUE]...";

fn main() -> ExitCode {
    match run(std::env::args().skip(1).collect()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("kafo-run: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: Vec<String>) -> Result<(), String> {
    let mut args = args.into_iter();
    if args.next().as_deref() != Some("simulate") {
        return Err(USAGE.into());
    }
    let (mut fmu, mut out, mut set) = (None, None, Vec::new());
    let (mut start, mut stop, mut step) = (0.0, None, None);
    while let Some(flag) = args.next() {
        let value = args
            .next()
            .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))?;
        let number = || -> Result<f64, String> {
            value
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{flag}: '{value}' is not a finite number"))
        };
        match flag.as_str() {
            "--fmu" => fmu = Some(PathBuf::from(&value)),
            "--out" => out = Some(PathBuf::from(&value)),
            "--start-time" => start = number()?,
            "--stop-time" => stop = Some(number()?),
            "--step" => step = Some(number()?),
            "--set" => set.push(value),
            _ => return Err(format!("unknown option {flag}\n{USAGE}")),
        }
    }
    let (Some(fmu), Some(out), Some(stop), Some(step)) = (fmu, out, stop, step) else {
        return Err(USAGE.into());
    };
    let result = kafo_master::simulate_file(&kafo_master::FileRun {
        fmu: &fmu,
        start_time: start,
        stop_time: stop,
        step_size: step,
        set: &set,
        out: &out,
    })
    .map_err(|e| e.to_string())?;
    println!(
        "{} rows of {} outputs written to {}",
        result.time.len(),
        result.names.len(),
        out.display()
    );
    Ok(())
}
