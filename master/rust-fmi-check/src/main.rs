//! `kafo-rust-fmi-check FMU STOP STEP OUT.csv [NAME=VALUE ...]`: import an FMI 3.0
//! Co-Simulation FMU with rust-fmi (`fmi` 0.8), instantiate it (no event mode, no early
//! return), enter initialization mode at t = 0 with stop time STOP, set the Float64,
//! Int32 and Boolean parameters given, exit, step to STOP at t_k = k·STEP and write every
//! output (Float64, Int32 and Boolean, in declaration order) at t_0 and after each step to
//! OUT.csv as `time,<names>` in Rust's shortest round-trip form, as kafo-master writes it.
//!
//! One workaround: rust-fmi 0.8's description parser is strict and misses parts of
//! fmi3ModelDescription.xsd (BaseUnit's exponents `A` and `K`, which it spells `a` and `k`;
//! Float64's `unit` and `displayUnit`), so the text given to it is adapted ([`for_rust_fmi`]);
//! the archive, the binary and every value reference, causality and type are used as they are.

use std::io::Write;

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::schema::fmi3::{AbstractVariableTrait, Causality, Variable};
use fmi::traits::FmiImport;

/// One recorded output: its name, value reference and how to read it.
enum Output {
    Float64(String, u32),
    Int32(String, u32),
    Boolean(String, u32),
}

fn main() {
    if let Err(e) = run() {
        eprintln!("kafo-rust-fmi-check: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [fmu, stop, step, out, sets @ ..] = args.as_slice() else {
        return Err("usage: kafo-rust-fmi-check FMU STOP STEP OUT.csv [NAME=VALUE ...]".into());
    };
    let stop: f64 = stop.parse().map_err(|_| format!("STOP '{stop}'"))?;
    let h: f64 = step.parse().map_err(|_| format!("STEP '{step}'"))?;
    let n = (stop / h).round() as u64;
    if h.is_nan() || h <= 0.0 || ((n as f64 * h) - stop).abs() > 1e-9 * h {
        return Err(format!("{stop} is not a whole number of steps of {h}"));
    }

    let import = open(fmu)?;
    let md = import.model_description();
    if md.fmi_version != "3.0" {
        return Err(format!("{fmu} is FMI {}, not 3.0", md.fmi_version));
    }
    let variables = &md.model_variables.variables;
    let mut outputs = Vec::new();
    for v in variables {
        let o = match v {
            Variable::Float64(x) if x.causality() == Causality::Output => {
                Output::Float64(x.name().to_string(), x.value_reference())
            }
            Variable::Int32(x) if x.causality() == Causality::Output => {
                Output::Int32(x.name().to_string(), x.value_reference())
            }
            Variable::Boolean(x) if x.causality() == Causality::Output => {
                Output::Boolean(x.name().to_string(), x.value_reference())
            }
            _ => continue,
        };
        outputs.push(o);
    }

    let mut inst = import
        .instantiate_cs(&md.model_name, false, false, false, false, &[])
        .map_err(|e| format!("instantiate_cs: {e}"))?;
    inst.enter_initialization_mode(None, 0.0, Some(stop))
        .map_err(|e| format!("enter_initialization_mode: {e}"))?;
    for s in sets {
        let (name, value) = s
            .split_once('=')
            .ok_or_else(|| format!("'{s}' is not NAME=VALUE"))?;
        let var = variables
            .iter()
            .find(|v| variable_name(v) == Some(name))
            .ok_or_else(|| format!("no variable '{name}'"))?;
        let bad = |e| format!("setting {name} = {value}: {e}");
        match var {
            Variable::Float64(x) => {
                let v: f64 = value.parse().map_err(|_| bad("not a number".into()))?;
                inst.set_float64(&[x.value_reference()], &[v])
                    .map_err(|e| bad(e.to_string()))?;
            }
            Variable::Int32(x) => {
                let v: i32 = value.parse().map_err(|_| bad("not an Int32".into()))?;
                inst.set_int32(&[x.value_reference()], &[v])
                    .map_err(|e| bad(e.to_string()))?;
            }
            Variable::Boolean(x) => {
                let v: bool = value.parse().map_err(|_| bad("not true/false".into()))?;
                inst.set_boolean(&[x.value_reference()], &[v])
                    .map_err(|e| bad(e.to_string()))?;
            }
            _ => return Err(bad("only Float64, Int32 and Boolean are set here".into())),
        }
    }
    inst.exit_initialization_mode()
        .map_err(|e| format!("exit_initialization_mode: {e}"))?;

    let file = std::fs::File::create(out).map_err(|e| format!("{out}: {e}"))?;
    let mut w = std::io::BufWriter::new(file);
    let io = |e: std::io::Error| format!("{out}: {e}");
    write!(w, "time").map_err(io)?;
    for o in &outputs {
        let (Output::Float64(name, _) | Output::Int32(name, _) | Output::Boolean(name, _)) = o;
        write!(w, ",{name}").map_err(io)?;
    }
    writeln!(w).map_err(io)?;
    let mut row = |inst: &mut fmi::fmi3::instance::InstanceCS, t: f64| -> Result<(), String> {
        write!(w, "{t:?}").map_err(io)?;
        for o in &outputs {
            let v = match o {
                Output::Float64(_, vr) => {
                    let mut x = [0.0];
                    inst.get_float64(&[*vr], &mut x)
                        .map_err(|e| e.to_string())?;
                    x[0]
                }
                Output::Int32(_, vr) => {
                    let mut x = [0];
                    inst.get_int32(&[*vr], &mut x).map_err(|e| e.to_string())?;
                    f64::from(x[0])
                }
                Output::Boolean(_, vr) => {
                    let mut x = [false];
                    inst.get_boolean(&[*vr], &mut x)
                        .map_err(|e| e.to_string())?;
                    if x[0] {
                        1.0
                    } else {
                        0.0
                    }
                }
            };
            write!(w, ",{v:?}").map_err(io)?;
        }
        writeln!(w).map_err(io)
    };
    row(&mut inst, 0.0)?;
    for k in 0..n {
        let t = k as f64 * h;
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
        inst.do_step(
            t,
            h,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
        .map_err(|e| format!("do_step at t = {t}: {e}"))?;
        if event || terminate || early {
            return Err(format!(
                "do_step at t = {t}: eventHandlingNeeded {event}, terminateSimulation \
                 {terminate}, earlyReturn {early}"
            ));
        }
        row(&mut inst, (k + 1) as f64 * h)?;
    }
    w.flush().map_err(io)?;
    inst.terminate().map_err(|e| format!("terminate: {e}"))?;
    Ok(())
}

/// Unpack `path` into a temporary directory and import it with rust-fmi.
fn open(path: &str) -> Result<Fmi3Import, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{path}: {e}"))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{path}: {e}"))?;
    let dir = tempfile::tempdir().map_err(|e| format!("temporary directory: {e}"))?;
    zip.extract(dir.path())
        .map_err(|e| format!("unpacking {path}: {e}"))?;
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml"))
        .map_err(|e| format!("{path}: modelDescription.xml: {e}"))?;
    Fmi3Import::new(dir, &for_rust_fmi(&xml)).map_err(|e| format!("{path}: {e}"))
}

/// The description in the dialect rust-fmi 0.8's strict parser accepts: inside
/// `<BaseUnit …>` the exponents `A` and `K` as `a` and `k`, and from `<Float64 …>` the
/// `unit` and `displayUnit` attributes (which its schema lacks) removed; every other byte
/// unchanged. None of this changes a value the importer sets or reads.
fn for_rust_fmi(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(i) = rest.find('<') {
        out.push_str(&rest[..i]);
        let end = rest[i..].find('>').map_or(rest.len(), |j| i + j + 1);
        let tag = &rest[i..end];
        let name_end = tag[1..]
            .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
            .map_or(tag.len(), |j| j + 1);
        let edited = match &tag[1..name_end] {
            "BaseUnit" => tag.replace(" A=\"", " a=\"").replace(" K=\"", " k=\""),
            "Float64" => without_attributes(tag, &["unit", "displayUnit"]),
            _ => tag.to_string(),
        };
        out.push_str(&edited);
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// `tag` (`<Name a="…" …>`) without the attributes `names`.
fn without_attributes(tag: &str, names: &[&str]) -> String {
    let mut t = tag.to_string();
    for n in names {
        let key = format!(" {n}=\"");
        if let Some(i) = t.find(&key) {
            if let Some(j) = t[i + key.len()..].find('"') {
                t.replace_range(i..i + key.len() + j + 1, "");
            }
        }
    }
    t
}

fn variable_name(v: &Variable) -> Option<&str> {
    Some(match v {
        Variable::Float64(x) => x.name(),
        Variable::Int32(x) => x.name(),
        Variable::Boolean(x) => x.name(),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn only_what_rust_fmi_lacks_is_adapted() {
        let xml = r#"<Unit name="V"><BaseUnit kg="1" A="-1" K="2"/></Unit>
<Float64 name="x" valueReference="1" unit="V" displayUnit="mV" start="1"/><Int32 unit="A"/>"#;
        assert_eq!(
            super::for_rust_fmi(xml),
            r#"<Unit name="V"><BaseUnit kg="1" a="-1" k="2"/></Unit>
<Float64 name="x" valueReference="1" start="1"/><Int32 unit="A"/>"#
        );
    }
}
