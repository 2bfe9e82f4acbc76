//! User-defined patients from a small JSON file, for example
//!
//! ```json
//! {
//!   "name": "AIS C, 70 kg",
//!   "weakness": [1.0, 0.2, 1.0, 0.2, 0.2, 0.2, 0.2, 0.2],
//!   "body_mass": 70.0,
//!   "beta": 0.5,
//!   "orthosis_max_torque": [100.0, 100.0, 100.0]
//! }
//! ```
//!
//! `name` and `weakness` (8 factors in [0, 1]; muscles 1 iliopsoas, 2 rectus femoris,
//! 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus) are
//! required; `body_mass` defaults to 57.75 kg, `orthosis_max_torque` to 100 N·m per joint
//! and `beta` may be left out (then the command line must give it). Unknown keys are
//! errors. The presets stay in [`kafo_fmu::model::patient`].

use std::path::Path;

use serde::Deserialize;

use super::{StudyPatient, DEFAULT_BODY_MASS, DEFAULT_MAX_TORQUE};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPatient {
    name: String,
    weakness: Vec<f64>,
    body_mass: Option<f64>,
    beta: Option<f64>,
    orthosis_max_torque: Option<Vec<f64>>,
}

/// A patient from JSON text. `beta` is the file's β if it has one, else `default_beta`;
/// with neither, an error. Errors are messages naming the offending key.
pub fn parse_patient_json(text: &str, default_beta: Option<f64>) -> Result<StudyPatient, String> {
    let raw: RawPatient =
        serde_json::from_str(text).map_err(|e| format!("invalid patient JSON: {e}"))?;
    if raw.name.trim().is_empty() {
        return Err("patient 'name' must not be empty".to_string());
    }
    let weakness: [f64; 8] = raw.weakness.as_slice().try_into().map_err(|_| {
        format!(
            "patient 'weakness' needs 8 factors (one per muscle group), got {}",
            raw.weakness.len()
        )
    })?;
    let orthosis_max_torque: [f64; 3] = match raw.orthosis_max_torque {
        None => DEFAULT_MAX_TORQUE,
        Some(v) => v.as_slice().try_into().map_err(|_| {
            format!(
                "patient 'orthosis_max_torque' needs 3 values (hip, knee, ankle), got {}",
                v.len()
            )
        })?,
    };
    let beta = raw.beta.or(default_beta).ok_or_else(|| {
        "the patient file has no 'beta' and none was given on the command line".to_string()
    })?;
    let p = StudyPatient {
        name: raw.name,
        beta,
        weakness,
        body_mass: raw.body_mass.unwrap_or(DEFAULT_BODY_MASS),
        orthosis_max_torque,
    };
    p.validate().map_err(|e| format!("invalid patient: {e}"))?;
    Ok(p)
}

/// [`parse_patient_json`] on the contents of `path`.
pub fn load_patient_file(
    path: impl AsRef<Path>,
    default_beta: Option<f64>,
) -> Result<StudyPatient, String> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read patient file {}: {e}", path.display()))?;
    parse_patient_json(&text, default_beta).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    const OK: &str = r#"{"name": "x", "weakness": [1, 0.2, 1, 0.2, 0.2, 0.2, 0.2, 0.2]}"#;

    #[test]
    fn defaults_and_beta_precedence() {
        let p = parse_patient_json(OK, Some(0.3)).unwrap();
        assert_eq!(p.beta, 0.3);
        assert_eq!(p.body_mass, DEFAULT_BODY_MASS);
        assert_eq!(p.orthosis_max_torque, DEFAULT_MAX_TORQUE);
        let with_beta = OK.replace("\"x\"", "\"x\", \"beta\": 0.9");
        assert_eq!(parse_patient_json(&with_beta, Some(0.3)).unwrap().beta, 0.9);
        assert!(parse_patient_json(OK, None).unwrap_err().contains("beta"));
    }

    #[test]
    fn rejects_bad_files() {
        let bad = [
            (
                r#"{"name": "x", "weakness": [1, 1]}"#.to_string(),
                "8 factors",
            ),
            (OK.replace("0.2, 0.2]", "0.2, 1.5]"), "weakness[8]"),
            (OK.replace("}", ", \"mass\": 3}"), "unknown field"),
            (OK.replace("}", ", \"body_mass\": -3}"), "body_mass"),
            (
                OK.replace("}", ", \"orthosis_max_torque\": [1, 2]}"),
                "3 values",
            ),
            (OK.replace("}", ", \"beta\": 2}"), "beta"),
            ("{".to_string(), "invalid patient JSON"),
            (r#"{"name": " ", "weakness": []}"#.to_string(), "name"),
        ];
        for (text, needle) in bad {
            let e = parse_patient_json(&text, Some(0.5)).unwrap_err();
            assert!(e.contains(needle), "{text}: {e}");
        }
    }
}
