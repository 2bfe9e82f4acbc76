//! User-defined patients from a small JSON file, for example
//!
//! ```json
//! {
//!   "name": "AIS C, 70 kg",
//!   "weakness": [1.0, 0.2, 1.0, 0.2, 0.2, 0.2, 0.2, 0.2],
//!   "body_mass": 70.0,
//!   "beta": 0.5,
//!   "orthosis_max_torque": [100.0, 100.0, 100.0],
//!   "height": 1.80,
//!   "segments": {"thigh": 0.43, "leg": 0.45}
//! }
//! ```
//!
//! `name` and `weakness` (8 factors in [0, 1]; muscles 1 iliopsoas, 2 rectus femoris,
//! 3 glutei, 4 hamstrings, 5 vasti, 6 gastrocnemius, 7 tibialis anterior, 8 soleus) are
//! required; `body_mass` defaults to 57.75 kg, `orthosis_max_torque` to 100 N·m per joint
//! and `beta` may be left out (then the command line must give it). `height` [m] and
//! `segments` (lengths [m] by name: thigh, leg, hat, heel, toe, ankle_height; FMU parameters
//! `patient.height`, `patient.<name>_length`, `patient.ankle_height`) are optional and set
//! only when given. Unknown keys are errors. The presets stay in [`kafo_fmu::model::patient`].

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
    height: Option<f64>,
    segments: Option<RawSegments>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawSegments {
    thigh: Option<f64>,
    leg: Option<f64>,
    hat: Option<f64>,
    heel: Option<f64>,
    toe: Option<f64>,
    ankle_height: Option<f64>,
}

/// A patient from JSON text. `beta` is the file's β if it has one, else `default_beta`;
/// with neither, an error. Errors are messages naming the offending key.
pub fn parse_patient_json(text: &str, default_beta: Option<f64>) -> Result<StudyPatient, String> {
    parse_patient_json_with_mass(text, default_beta).map(|(p, _)| p)
}

/// [`parse_patient_json`], and the file's `body_mass` if it has one (the studies take the
/// trial's body mass when neither the command line nor the file gives one).
pub fn parse_patient_json_with_mass(
    text: &str,
    default_beta: Option<f64>,
) -> Result<(StudyPatient, Option<f64>), String> {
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
    let g = raw.segments.unwrap_or_default();
    let p = StudyPatient {
        name: raw.name,
        beta,
        weakness,
        body_mass: raw.body_mass.unwrap_or(DEFAULT_BODY_MASS),
        orthosis_max_torque,
        height: raw.height,
        segments: [g.thigh, g.leg, g.hat, g.heel, g.toe, g.ankle_height],
    };
    p.validate().map_err(|e| format!("invalid patient: {e}"))?;
    Ok((p, raw.body_mass))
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

/// [`parse_patient_json_with_mass`] on the contents of `path`.
pub fn load_patient_file_with_mass(
    path: impl AsRef<Path>,
    default_beta: Option<f64>,
) -> Result<(StudyPatient, Option<f64>), String> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read patient file {}: {e}", path.display()))?;
    parse_patient_json_with_mass(&text, default_beta)
        .map_err(|e| format!("{}: {e}", path.display()))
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
        assert_eq!((p.height, p.segments), (None, [None; 6]));
        assert_eq!(parse_patient_json_with_mass(OK, Some(0.3)).unwrap().1, None);
    }

    /// Height and segments reach the patient and its FMU parameters (only those given);
    /// the file's mass is reported as given.
    #[test]
    fn height_and_segments() {
        let text = OK.replace(
            "}",
            ", \"body_mass\": 72.6, \"height\": 1.8, \"segments\": {\"thigh\": 0.43, \"ankle_height\": 0.07}}",
        );
        let (p, mass) = parse_patient_json_with_mass(&text, Some(0.5)).unwrap();
        assert_eq!(mass, Some(72.6));
        assert_eq!(p.height, Some(1.8));
        assert_eq!(p.segments, [Some(0.43), None, None, None, None, Some(0.07)]);
        let params = p.fmu_parameters();
        let get = |n: &str| params.iter().find(|(k, _)| k == n).map(|(_, v)| *v);
        assert_eq!(get("patient.height"), Some(1.8));
        assert_eq!(get("patient.thigh_length"), Some(0.43));
        assert_eq!(get("patient.ankle_height"), Some(0.07));
        assert_eq!(get("patient.leg_length"), None);
        assert_eq!(get("patient.body_mass"), Some(72.6));
        // Without them, no such parameter is set.
        let plain = parse_patient_json(OK, Some(0.5)).unwrap().fmu_parameters();
        assert!(plain.iter().all(|(k, _)| k == "patient.body_mass"
            || !k.starts_with("patient.")
            || k.starts_with("patient.weakness")));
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
            (
                OK.replace("}", ", \"height\": 0}"),
                "height must be a length > 0",
            ),
            (
                OK.replace("}", ", \"segments\": {\"shank\": 0.4}}"),
                "unknown field `shank`",
            ),
            (
                OK.replace("}", ", \"segments\": {\"leg\": -0.4}}"),
                "leg must be a length > 0",
            ),
            (r#"{"name": " ", "weakness": []}"#.to_string(), "name"),
        ];
        for (text, needle) in bad {
            let e = parse_patient_json(&text, Some(0.5)).unwrap_err();
            assert!(e.contains(needle), "{text}: {e}");
        }
    }
}
