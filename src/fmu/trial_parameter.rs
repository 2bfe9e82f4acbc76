//! The `gait.trial_file` parameter as KafoOrthosis and PatientGait hold it: the name as
//! set, the trial applied at initialization and what a saved state keeps of them
//! (reading and fitting: [`super::gait_trial`]).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::gait_trial::{self, AppliedTrial};
use crate::model::gait::GaitTrajectory;
use crate::model::mechanics::BodyDimensions;

#[derive(Clone, Debug, Default)]
pub struct TrialParameter {
    /// `gait.trial_file` as set (applied at fmi2ExitInitializationMode).
    pub file: String,
    /// The trial in use (None: Winter's embedded stride).
    applied: Option<Arc<AppliedTrial>>,
    /// The decoded resource directory, for relative trial names.
    resources: Option<PathBuf>,
}

/// What a serialized state carries of the parameter: the name and the applied trial,
/// fitted gait included (a decoding instance need not read the file).
#[derive(Serialize, Deserialize)]
pub struct SavedTrial {
    file: String,
    applied: Option<AppliedTrial>,
}

impl TrialParameter {
    /// The parameter of an instance with these resources (start value: a packed trial).
    pub fn new(resources: Option<&Path>) -> Self {
        TrialParameter {
            file: gait_trial::start_value(resources),
            applied: None,
            resources: resources.map(Path::to_path_buf),
        }
    }

    /// Reads and fits the file (none: the embedded stride) and keeps it; the gait to use.
    /// `body` is the patient's body the model will run on, for the trial's hip-height check.
    pub fn apply(&mut self, body: &BodyDimensions) -> Result<Arc<GaitTrajectory>, String> {
        let applied =
            gait_trial::load(&self.file, self.resources.as_deref(), |g| body.geometry(g))?;
        self.applied = applied.map(Arc::new);
        Ok(self.gait())
    }

    /// The gait of the applied trial, or the embedded one.
    pub fn gait(&self) -> Arc<GaitTrajectory> {
        gait_trial::gait_of(self.applied.as_deref())
    }

    /// The fit report of the applied trial, logged at initialization.
    pub fn notes(&self) -> Vec<String> {
        self.applied.iter().map(|t| t.report.clone()).collect()
    }

    /// The applied trial's plausibility warnings, logged under logStatusWarning at
    /// initialization (which still returns fmi2OK).
    pub fn warnings(&self) -> Vec<String> {
        self.applied
            .iter()
            .flat_map(|t| t.warnings.iter().cloned())
            .collect()
    }

    pub fn save(&self) -> SavedTrial {
        SavedTrial {
            file: self.file.clone(),
            applied: self.applied.as_deref().cloned(),
        }
    }

    /// Back to a saved parameter; the gait to use (the saved one, not the instance's).
    pub fn restore(&mut self, saved: SavedTrial) -> Arc<GaitTrajectory> {
        self.file = saved.file;
        self.applied = saved.applied.map(Arc::new);
        self.gait()
    }
}

/// fmi2ExitInitializationMode of an FMU with a trial parameter, on a copy so that a refused
/// trial or a failed start leaves the instance as it was: `start` gets the copy and the
/// gait to start on; `body` the patient's body parameters of the FMU.
pub fn initialize_on_copy<F: Clone, T>(
    fmu: &mut F,
    trial: fn(&mut F) -> &mut TrialParameter,
    body: fn(&F) -> BodyDimensions,
    start: impl FnOnce(&mut F, Arc<GaitTrajectory>) -> Result<T, String>,
) -> Result<Vec<String>, String> {
    let mut next = fmu.clone();
    let body = body(&next);
    let gait = trial(&mut next).apply(&body)?;
    start(&mut next, gait)?;
    *fmu = next;
    Ok(Vec::new())
}

/// The life-cycle methods of the `FmuModel` impl of an FMU with a `trial` parameter and a
/// `model` that (re)starts on a gait (`restart`, `params.body`, `set_gait`, `initialize`):
/// KafoOrthosis and PatientGait, whose models share no trait. The trial's resource
/// directory comes with the instance; initialization runs on a copy
/// ([`initialize_on_copy`]); its notes and conditions are the trial's.
macro_rules! trial_lifecycle {
    () => {
        fn instantiate(resources: Option<&std::path::Path>) -> Result<Self, String> {
            Ok(Self {
                trial: $crate::fmu::trial_parameter::TrialParameter::new(resources),
                ..Self::defaults()
            })
        }

        fn setup_experiment(&mut self, x: &$crate::fmu::slave::Experiment) {
            self.model.restart(x.start_time);
        }

        fn exit_initialization(
            &mut self,
            x: &$crate::fmu::slave::Experiment,
        ) -> Result<Vec<String>, String> {
            $crate::fmu::trial_parameter::initialize_on_copy(
                self,
                |m| &mut m.trial,
                |m| m.model.params.body,
                |m, gait| {
                    m.model.set_gait(gait);
                    m.model.initialize(x.start_time)
                },
            )
        }

        fn init_notes(&self) -> Vec<String> {
            self.trial.notes()
        }

        fn init_conditions(&self) -> Vec<String> {
            self.trial.warnings()
        }
    };
}
pub(crate) use trial_lifecycle;
