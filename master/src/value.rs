//! Typed variable values and the CLI's `--set NAME=VALUE` interpretation.

use std::fmt;

use super::model_description::{Causality, ModelDescription, ScalarVariable, VarType, Variability};
use super::{MasterError, Result};

#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(v) => write!(f, "{v:?}"),
            Value::Integer(v) => write!(f, "{v}"),
            Value::Boolean(v) => write!(f, "{v}"),
            Value::String(v) => write!(f, "{v}"),
        }
    }
}

/// Interpret `NAME=VALUE` by the declared type of variable NAME.
///
/// Booleans accept `true/false/1/0` (any case); Enumerations take their integer value.
pub fn parse_assignment(text: &str, md: &ModelDescription) -> Result<(String, Value)> {
    let (name, raw) = text.split_once('=').ok_or_else(|| {
        MasterError::InvalidArgument(format!("'{text}' is not of the form NAME=VALUE"))
    })?;
    let name = name.trim();
    if name.is_empty() {
        return Err(MasterError::InvalidArgument(format!(
            "'{text}' has an empty variable name"
        )));
    }
    let var = md.require(name)?;
    check_settable(var)?;
    let value = parse_value(raw, var)?;
    Ok((name.to_string(), value))
}

/// Parse `raw` as a value of the variable's declared type.
pub fn parse_value(raw: &str, var: &ScalarVariable) -> Result<Value> {
    let bad = |what: &str| {
        MasterError::InvalidArgument(format!("cannot set '{}': '{raw}' is not {what}", var.name))
    };
    // Strings keep their exact text; other types tolerate surrounding blanks.
    let t = raw.trim();
    Ok(match var.var_type {
        VarType::Real => {
            let v: f64 = t.parse().map_err(|_| bad("a real number"))?;
            if v.is_nan() {
                return Err(bad("a real number (NaN is refused)"));
            }
            Value::Real(v)
        }
        VarType::Integer => Value::Integer(t.parse().map_err(|_| bad("a 32-bit integer"))?),
        VarType::Enumeration => Value::Integer(
            t.parse()
                .map_err(|_| bad("an enumeration value (give its integer)"))?,
        ),
        VarType::Boolean => match t.to_ascii_lowercase().as_str() {
            "true" | "1" => Value::Boolean(true),
            "false" | "0" => Value::Boolean(false),
            _ => return Err(bad("a boolean (true/false/1/0)")),
        },
        VarType::String => Value::String(raw.to_string()),
    })
}

/// A master may only set parameters and inputs (and start values of other variables
/// with initial exact/approx, which the CLI has no use for).
pub fn check_settable(var: &ScalarVariable) -> Result<()> {
    let why = if var.variability == Variability::Constant {
        Some("it is a constant")
    } else {
        match var.causality {
            Causality::Output => Some("it is an output"),
            Causality::CalculatedParameter => Some("it is a calculated parameter"),
            Causality::Independent => Some("it is the independent variable"),
            Causality::Local => Some("it is a local variable"),
            Causality::Parameter | Causality::Input => None,
        }
    };
    match why {
        Some(why) => Err(MasterError::InvalidArgument(format!(
            "cannot set '{}': {why}",
            var.name
        ))),
        None => Ok(()),
    }
}

/// Coerce `value` to the variable's type where that loses nothing (integer → real).
pub(crate) fn coerce(value: &Value, var: &ScalarVariable) -> Result<Value> {
    let ok = match (var.var_type, value) {
        (VarType::Real, Value::Real(_))
        | (VarType::Integer | VarType::Enumeration, Value::Integer(_))
        | (VarType::Boolean, Value::Boolean(_))
        | (VarType::String, Value::String(_)) => value.clone(),
        (VarType::Real, Value::Integer(i)) => Value::Real(f64::from(*i)),
        _ => {
            return Err(MasterError::InvalidArgument(format!(
                "cannot set '{}' ({:?}) to {value:?}: wrong type",
                var.name, var.var_type
            )))
        }
    };
    Ok(ok)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MD: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
      <ModelVariables>
        <ScalarVariable name="Kp" valueReference="0" causality="parameter" variability="tunable"><Real start="1"/></ScalarVariable>
        <ScalarVariable name="n" valueReference="1" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
        <ScalarVariable name="on" valueReference="2" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
        <ScalarVariable name="label" valueReference="3" causality="parameter" variability="fixed"><String start=""/></ScalarVariable>
        <ScalarVariable name="mode" valueReference="4" causality="parameter" variability="fixed"><Enumeration declaredType="M" start="1"/></ScalarVariable>
        <ScalarVariable name="y" valueReference="5" causality="output"><Real/></ScalarVariable>
        <ScalarVariable name="c" valueReference="6" causality="parameter" variability="constant"><Real start="2"/></ScalarVariable>
      </ModelVariables></fmiModelDescription>"#;

    fn md() -> ModelDescription {
        ModelDescription::parse(MD).unwrap()
    }

    #[test]
    fn parses_by_declared_type() {
        let md = md();
        let p = |s: &str| parse_assignment(s, &md).unwrap();
        assert_eq!(p("Kp=2.5"), ("Kp".into(), Value::Real(2.5)));
        assert_eq!(p(" Kp = -1e3 "), ("Kp".into(), Value::Real(-1e3)));
        assert_eq!(p("Kp=3"), ("Kp".into(), Value::Real(3.0)));
        assert_eq!(p("n=-7"), ("n".into(), Value::Integer(-7)));
        assert_eq!(p("on=TRUE"), ("on".into(), Value::Boolean(true)));
        assert_eq!(p("on=0"), ("on".into(), Value::Boolean(false)));
        assert_eq!(
            p("label=a=b c"),
            ("label".into(), Value::String("a=b c".into()))
        );
        assert_eq!(p("label="), ("label".into(), Value::String(String::new())));
        assert_eq!(p("mode=2"), ("mode".into(), Value::Integer(2)));
    }

    #[test]
    fn clear_errors() {
        let md = md();
        let e = |s: &str| parse_assignment(s, &md).unwrap_err().to_string();
        assert!(e("nope=1").contains("no variable named 'nope'"));
        assert!(e("Kp").contains("NAME=VALUE"));
        assert!(e("=1").contains("empty variable name"));
        assert!(e("Kp=fast").contains("'fast' is not a real number"));
        assert!(e("Kp=nan").contains("NaN"));
        assert!(e("n=1.5").contains("32-bit integer"));
        assert!(e("n=99999999999").contains("32-bit integer"));
        assert!(e("on=yes").contains("boolean"));
        assert!(e("y=1").contains("it is an output"));
        assert!(e("c=1").contains("constant"));
    }

    #[test]
    fn coercion() {
        let md = md();
        let kp = md.variable("Kp").unwrap();
        assert_eq!(coerce(&Value::Integer(2), kp).unwrap(), Value::Real(2.0));
        assert!(coerce(&Value::Boolean(true), kp).is_err());
        let n = md.variable("n").unwrap();
        assert!(coerce(&Value::Real(1.0), n).is_err());
    }
}
