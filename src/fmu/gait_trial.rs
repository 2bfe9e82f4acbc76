//! The `gait.trial_file` parameter of KafoOrthosis and PatientGait: resolving the name
//! (path or `file:` URI; relative to the FMU's resources), reading the file and fitting it
//! with [`crate::model::gait::trial`]. Applied at fmi2ExitInitializationMode on a copy of
//! the instance, so a refused trial changes nothing.
//!
//! LoadSharing has no such parameter: it takes the joint angles and net torques as inputs
//! and computes nothing from gait kinematics (no reference, no inverse dynamics).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::model::gait::trial::load_trial_with;
use crate::model::gait::GaitTrajectory;
use crate::model::mechanics::kinematics::Geometry;

/// The description of the parameter in modelDescription.xml and the documentation.
pub const DESCRIPTION: &str = "User gait trial: a CSV file (path or file: URI; a relative path is resolved against the FMU's resources directory) of time [s] and hip, knee, ankle angles [deg or rad], optional hip_x/hip_y [m], HAT angle and the right foot's measured grf_x, grf_y [N], cop_x [m] (used in stance instead of the estimate); one stride is fitted at initialization (format: docs/gait-trials.md in the kafo repository). Empty = Winter's embedded stride";

/// The name under resources/ of a trial packed by `kafo build --trial FILE`: when an
/// instance's resources hold it, `gait.trial_file` starts as this relative name (the
/// start value `kafo build --trial` writes into that FMU's modelDescription.xml).
pub const PACKED_TRIAL: &str = "gait_trial.csv";

/// The start value of `gait.trial_file` for an instance with these resources.
pub fn start_value(resources: Option<&Path>) -> String {
    match resources {
        Some(dir) if dir.join(PACKED_TRIAL).is_file() => PACKED_TRIAL.to_string(),
        _ => String::new(),
    }
}

/// A trial in use: the gait it gave, the fit report that was logged (logEvents) and its
/// plausibility warnings (logStatusWarning; fmi2ExitInitializationMode still returns
/// fmi2OK).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AppliedTrial {
    pub gait: GaitTrajectory,
    pub report: String,
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// Where `name` points: a `file:` URI, an absolute path, or a path relative to the
/// resources directory.
pub fn resolve(name: &str, resources: Option<&Path>) -> Result<PathBuf, String> {
    if name.starts_with("file:") {
        return crate::instance::uri::file_uri_to_path(name);
    }
    let path = Path::new(name);
    if path.is_absolute() {
        return Ok(path.to_path_buf());
    }
    match resources {
        Some(dir) => Ok(dir.join(path)),
        None => Err(format!(
            "'{name}' is a relative path but the master gave no fmuResourceLocation to resolve it against"
        )),
    }
}

/// Reads and fits the trial `name`; `None` for the empty name (the embedded stride).
/// `geometry` gives the model geometry of the fitted trial for its hip-height check
/// ([`crate::model::gait::plausibility`]).
pub fn load(
    name: &str,
    resources: Option<&Path>,
    geometry: impl FnOnce(&GaitTrajectory) -> Geometry,
) -> Result<Option<AppliedTrial>, String> {
    if name.is_empty() {
        return Ok(None);
    }
    let fail = |e: String| format!("gait.trial_file '{name}': {e}");
    let path = resolve(name, resources).map_err(fail)?;
    let text = std::fs::read_to_string(&path)
        .map_err(|e| fail(format!("cannot read {}: {e}", path.display())))?;
    let shown = if path == Path::new(name) {
        String::new()
    } else {
        format!("{}: ", path.display())
    };
    let fit = load_trial_with(&text, &GaitTrajectory::winter(), geometry)
        .map_err(|e| fail(format!("{shown}{e}")))?;
    Ok(Some(AppliedTrial {
        report: format!("gait.trial_file {}: {}", path.display(), fit.report()),
        warnings: fit
            .warnings
            .iter()
            .map(|w| format!("gait.trial_file {}: warning: {w}", path.display()))
            .collect(),
        gait: fit.trajectory,
    }))
}

/// The gait of an applied trial, or the embedded one.
pub fn gait_of(trial: Option<&AppliedTrial>) -> Arc<GaitTrajectory> {
    Arc::new(trial.map_or_else(GaitTrajectory::winter, |t| t.gait.clone()))
}
