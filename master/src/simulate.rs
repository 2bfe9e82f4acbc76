//! A fixed-step co-simulation run of a single FMU, recording outputs to columns.

use std::io::Write;
use std::path::Path;

use super::cosim::{CoSimFmu, CoSimInstance};
use super::model_description::VarType;
use super::value::{check_settable, coerce, Value};
use super::{MasterError, Result};

#[derive(Debug, Clone)]
pub struct SimulationOptions {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    /// Start values of parameters and (constant) inputs, set in initialization mode.
    pub parameters: Vec<(String, Value)>,
    /// Variables to record; empty means every causality="output" variable.
    pub outputs: Vec<String>,
    /// Passed to fmi2Instantiate / fmi3InstantiateCoSimulation.
    pub logging_on: bool,
}

impl SimulationOptions {
    /// Start/stop/step from the DefaultExperiment, with the given fallbacks.
    pub fn from_default_experiment<F: CoSimFmu + ?Sized>(
        fmu: &F,
        start: f64,
        stop: f64,
        step: f64,
    ) -> Self {
        let de = fmu
            .model_description()
            .default_experiment
            .unwrap_or_default();
        SimulationOptions {
            start_time: de.start_time.unwrap_or(start),
            stop_time: de.stop_time.unwrap_or(stop),
            step_size: de.step_size.unwrap_or(step),
            parameters: Vec::new(),
            outputs: Vec::new(),
            logging_on: false,
        }
    }
}

/// One run of one .fmu file as `kafo simulate --fmu` and the cross-built test master
/// `kafo-run` take it (master/examples/kafo-run.rs): both go through [`simulate_file`].
#[derive(Debug, Clone)]
pub struct FileRun<'a> {
    pub fmu: &'a Path,
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    /// `NAME=VALUE` start values, parsed by the variable's declared type.
    pub set: &'a [String],
    /// The CSV written: time and every output.
    pub out: &'a Path,
}

/// Opens `run.fmu` (FMI 2.0 or 3.0, as its modelDescription.xml says), sets the start
/// values, simulates and writes the CSV. A relative `gait.trial_file` that exists in the
/// working directory is passed as its absolute path (the FMU resolves relative names
/// against its resources/).
pub fn simulate_file(run: &FileRun) -> Result<SimulationResult> {
    let invalid = |m: String| Err(MasterError::InvalidArgument(m));
    if run.step_size.is_nan() || run.step_size <= 0.0 {
        return invalid(format!("--step must be > 0, got {}", run.step_size));
    }
    if run.stop_time < run.start_time {
        return invalid(format!(
            "--stop-time {} is before --start-time {}",
            run.stop_time, run.start_time
        ));
    }
    let fmu = super::AnyFmu::open(run.fmu)?;
    let mut parameters = Vec::new();
    for s in run.set {
        let (name, mut value) = super::parse_assignment(s, fmu.model_description())?;
        if let (true, Value::String(v)) = (name == "gait.trial_file", &value) {
            let p = Path::new(v);
            if p.is_relative() && !v.is_empty() && p.is_file() {
                let abs = std::path::absolute(p)
                    .map_err(|e| MasterError::io(format!("gait.trial_file {v}"), e))?;
                value = Value::String(abs.to_string_lossy().into_owned());
            }
        }
        parameters.push((name, value));
    }
    let opts = SimulationOptions {
        start_time: run.start_time,
        stop_time: run.stop_time,
        step_size: run.step_size,
        parameters,
        outputs: Vec::new(),
        logging_on: false,
    };
    let result = simulate(&fmu, &opts)?;
    result.write_csv(run.out)?;
    Ok(result)
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimulationResult {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    /// One column per name, each as long as `time`.
    pub columns: Vec<Vec<f64>>,
}

impl SimulationResult {
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[i])
    }

    /// CSV with header `time,name1,...`; numbers in Rust's shortest round-trip form.
    pub fn write_csv(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let io_err = |e| MasterError::io(format!("writing {}", path.display()), e);
        let file = std::fs::File::create(path).map_err(io_err)?;
        let mut w = std::io::BufWriter::new(file);
        self.write_csv_to(&mut w).map_err(io_err)?;
        w.flush().map_err(io_err)
    }

    pub fn write_csv_to(&self, w: &mut impl Write) -> std::io::Result<()> {
        write_results_csv(w, &self.time, &self.names, &self.columns)
    }
}

/// The results CSV of a simulation or a system run (the `csv` crate): header
/// `time,name1,...` (a name quoted only where it needs it), one row per sample, numbers
/// in Rust's shortest round-trip form, a column without a sample at that row empty.
pub(crate) fn write_results_csv(
    w: &mut impl Write,
    time: &[f64],
    names: &[String],
    columns: &[Vec<f64>],
) -> std::io::Result<()> {
    let mut out = csv::Writer::from_writer(w);
    out.write_record(std::iter::once("time").chain(names.iter().map(String::as_str)))?;
    let mut row = Vec::with_capacity(columns.len() + 1);
    for (k, t) in time.iter().enumerate() {
        row.clear();
        row.push(format!("{t:?}"));
        row.extend(
            columns
                .iter()
                .map(|c| c.get(k).map_or_else(String::new, |v| format!("{v:?}"))),
        );
        out.write_record(&row)?;
    }
    out.flush()
}

/// What to read per recorded variable: grouped by type so each sample is one call
/// per type.
struct Recorder {
    real: (Vec<u32>, Vec<usize>),
    integer: (Vec<u32>, Vec<usize>),
    boolean: (Vec<u32>, Vec<usize>),
}

impl Recorder {
    fn sample(&self, inst: &mut impl CoSimInstance, columns: &mut [Vec<f64>]) -> Result<()> {
        if !self.real.0.is_empty() {
            let mut v = vec![0.0; self.real.0.len()];
            inst.get_real(&self.real.0, &mut v)?;
            for (&col, x) in self.real.1.iter().zip(v) {
                columns[col].push(x);
            }
        }
        if !self.integer.0.is_empty() {
            let mut v = vec![0; self.integer.0.len()];
            inst.get_integer(&self.integer.0, &mut v)?;
            for (&col, x) in self.integer.1.iter().zip(v) {
                columns[col].push(f64::from(x));
            }
        }
        if !self.boolean.0.is_empty() {
            let mut v = vec![false; self.boolean.0.len()];
            inst.get_boolean(&self.boolean.0, &mut v)?;
            for (&col, x) in self.boolean.1.iter().zip(v) {
                columns[col].push(if x { 1.0 } else { 0.0 });
            }
        }
        Ok(())
    }
}

/// Number of steps n with start + n*h == stop (to 1e-6 of a step), or an error.
fn step_count(start: f64, stop: f64, h: f64) -> Result<u64> {
    let bad = |m: String| Err(MasterError::InvalidArgument(m));
    if !(start.is_finite() && stop.is_finite() && h.is_finite()) {
        return bad(format!(
            "start {start}, stop {stop} and step {h} must be finite"
        ));
    }
    if h <= 0.0 {
        return bad(format!("step size must be positive, got {h}"));
    }
    if stop < start {
        return bad(format!("stop time {stop} is before start time {start}"));
    }
    let n = ((stop - start) / h).round();
    if n > 1e12 {
        return bad(format!("{n} steps is too many"));
    }
    // Generous enough for decimal steps like 0.1 that are inexact in binary.
    if ((start + n * h) - stop).abs() > 1e-6 * h {
        return bad(format!(
            "(stop - start) = {} is not a whole number of steps of {h}",
            stop - start
        ));
    }
    Ok(n as u64)
}

/// Instantiate, initialise with `opts.parameters`, step from start to stop at
/// t_k = start + k*h, record outputs at t_0 and after every step, terminate, free. The
/// same calls in both FMI versions (an [`crate::AnyFmu`] runs the one it declares).
pub fn simulate<F: CoSimFmu + ?Sized>(
    fmu: &F,
    opts: &SimulationOptions,
) -> Result<SimulationResult> {
    let md = fmu.model_description();
    let h = opts.step_size;
    let n = step_count(opts.start_time, opts.stop_time, h)?;

    // Validate everything before touching the FMU, so mistakes give clean errors.
    let mut params = Vec::with_capacity(opts.parameters.len());
    for (name, value) in &opts.parameters {
        let var = md.require(name)?;
        check_settable(var)?;
        params.push((name.as_str(), coerce(value, var)?));
    }
    let names: Vec<String> = if opts.outputs.is_empty() {
        md.outputs().map(|v| v.name.clone()).collect()
    } else {
        opts.outputs.clone()
    };
    let mut rec = Recorder {
        real: (Vec::new(), Vec::new()),
        integer: (Vec::new(), Vec::new()),
        boolean: (Vec::new(), Vec::new()),
    };
    for (col, name) in names.iter().enumerate() {
        let var = md.require(name)?;
        let slot = match var.var_type {
            VarType::Real => &mut rec.real,
            VarType::Integer | VarType::Enumeration => &mut rec.integer,
            VarType::Boolean => &mut rec.boolean,
            VarType::String => {
                return Err(MasterError::InvalidArgument(format!(
                    "cannot record String variable '{name}' in a numeric result"
                )))
            }
        };
        slot.0.push(var.value_reference);
        slot.1.push(col);
    }

    let samples = usize::try_from(n + 1).unwrap_or(usize::MAX);
    let mut time = Vec::with_capacity(samples);
    let mut columns = vec![Vec::with_capacity(samples); names.len()];

    let mut inst = fmu.instantiate_cs(&md.model_name, false, opts.logging_on)?;
    let tolerance = md.default_experiment.and_then(|d| d.tolerance);
    inst.initialize(tolerance, opts.start_time, Some(opts.stop_time))?;
    for (name, value) in &params {
        inst.set_value_by_name(name, value)?;
    }
    inst.exit_initialization_mode()?;

    time.push(opts.start_time);
    rec.sample(&mut inst, &mut columns)?;
    for k in 0..n {
        // From k, not accumulated, so that no rounding drift builds up.
        let t = opts.start_time + k as f64 * h;
        inst.step(t, h)?;
        time.push(opts.start_time + (k + 1) as f64 * h);
        rec.sample(&mut inst, &mut columns)?;
    }
    inst.terminate()?;
    drop(inst);
    Ok(SimulationResult {
        names,
        time,
        columns,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_counts() {
        assert_eq!(step_count(0.0, 1.0, 0.1).unwrap(), 10);
        assert_eq!(step_count(0.0, 1.5, 1e-3).unwrap(), 1500);
        assert_eq!(step_count(2.0, 2.0, 0.5).unwrap(), 0);
        assert!(step_count(0.0, 1.0, 0.3).is_err());
        assert!(step_count(0.0, 1.0, 0.0).is_err());
        assert!(step_count(1.0, 0.0, 0.1).is_err());
        assert!(step_count(0.0, f64::INFINITY, 0.1).is_err());
    }

    #[test]
    fn csv_round_trips() {
        let r = SimulationResult {
            names: vec!["a".into(), "b,c".into()],
            time: vec![0.0, 0.1],
            columns: vec![vec![1.0, 0.1 + 0.2], vec![-1e-300, f64::NAN]],
        };
        let mut out = Vec::new();
        r.write_csv_to(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(
            text,
            "time,a,\"b,c\"\n0.0,1.0,-1e-300\n0.1,0.30000000000000004,NaN\n"
        );
        let back: f64 = "0.30000000000000004".parse().unwrap();
        assert_eq!(back, 0.1 + 0.2);
        assert_eq!(r.column("b,c").unwrap()[0], -1e-300);
        assert!(r.column("zz").is_none());
    }
}
