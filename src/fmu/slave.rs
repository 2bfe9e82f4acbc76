//! The model side of an FMU instance, as the FMI layer sees it: typed get/set by value
//! reference, the life-cycle hooks and a step. No C types; errors are messages to log.

use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::path::Path;
use std::sync::{Mutex, OnceLock};

use super::documentation::ModelText;
use super::model_description::FmuInfo;
use serde::de::DeserializeOwned;
use serde::Deserialize;
use serde::Serialize;

use super::model_description::{self, FmiVersion};

/// The cache key of the FMI 3.0 description (beside the model's own type).
struct Fmi3;
use super::state_codec::{decode_model, decode_value, encode_value};
use super::variables::{
    Access, BaseType, Causality, Decl, SetContext, Value, VariableError, VariableTable,
};

/// One value of type `T` per model type `K`, made by `init` on first use and kept for the
/// process (a generic function cannot own a static per type parameter, so this is the
/// per-model `OnceLock` of the table, modelDescription.xml and GUID).
fn cached<K: 'static, T: Send + Sync + 'static>(init: impl FnOnce() -> T) -> &'static T {
    type Map = HashMap<(TypeId, TypeId), &'static (dyn Any + Send + Sync)>;
    static CACHE: OnceLock<Mutex<Map>> = OnceLock::new();
    let key = (TypeId::of::<K>(), TypeId::of::<T>());
    let map = || {
        CACHE
            .get_or_init(Default::default)
            .lock()
            .unwrap_or_else(|e| e.into_inner())
    };
    let found = map().get(&key).copied();
    // `init` runs unlocked: it may itself use the cache (the XML needs the table).
    let value = found.unwrap_or_else(|| {
        let new: &'static T = Box::leak(Box::new(init()));
        *map().entry(key).or_insert(new)
    });
    value.downcast_ref().expect("the cache is keyed by type")
}

/// Result of a model step, mapped by the FMI layer to fmi2OK/Warning/Discard/Error.
#[derive(Clone, Debug, PartialEq)]
pub enum StepOutcome {
    Ok,
    /// Completed; a modelling condition the outputs report (an infeasible load-sharing
    /// demand, in `sharing.residual`). SPEC §9: logged (logStatusWarning), returned as
    /// fmi2OK, because some masters (OMSimulator) abort on fmi2Warning from fmi2DoStep.
    Condition(String),
    /// Completed with a warning: fmi2Warning (a model's `fmi.warning_status` turns
    /// conditions into this for masters that want them).
    Warning(String),
    Discard(String),
    Error(String),
}

/// A model that can be exported as an FMU: its variables plus life-cycle hooks. The table,
/// modelDescription.xml and GUID are derived once per process from [`FmuModel::variables`].
pub trait FmuModel: Clone + Send + 'static {
    const INFO: &'static FmuInfo;
    /// What the model is and its equations, for documentation/index.html.
    const TEXT: &'static ModelText;
    /// Every variable, in modelDescription order (see [`crate::table!`]).
    fn variables() -> Vec<(u32, Decl<Self>)>;
    /// Default parameter values; the start values of modelDescription.xml.
    fn defaults() -> Self;
    fn info() -> &'static FmuInfo {
        Self::INFO
    }
    fn text() -> &'static ModelText {
        Self::TEXT
    }
    fn table() -> &'static VariableTable<Self> {
        cached::<Self, _>(|| VariableTable::declare(Self::variables()))
    }
    /// The FMI 2.0 modelDescription.xml and its GUID (computed once per process).
    fn model_description() -> &'static (String, String) {
        cached::<Self, _>(|| {
            model_description::model_description(
                FmiVersion::V2,
                Self::INFO,
                Self::table(),
                &Self::defaults(),
            )
        })
    }
    /// The FMI 3.0 modelDescription.xml and its instantiation token, from the same table.
    fn model_description3() -> &'static (String, String) {
        cached::<(Self, Fmi3), _>(|| {
            model_description::model_description(
                FmiVersion::V3,
                Self::INFO,
                Self::table(),
                &Self::defaults(),
            )
        })
    }
    /// A fresh instance; `resources` is the decoded resource directory if the master gave one.
    fn instantiate(_resources: Option<&Path>) -> Result<Self, String> {
        Ok(Self::defaults())
    }
    /// After fmi2SetupExperiment (`x` holds the new start and stop time).
    fn setup_experiment(&mut self, _x: &Experiment) {}
    /// Called after each batch of set calls, to keep outputs consistent with inputs.
    fn after_set(&mut self, ctx: SetContext, x: &Experiment);
    /// Leaves initialization at `x.start_time`; warnings to log, or the reason it failed.
    fn exit_initialization(&mut self, x: &Experiment) -> Result<Vec<String>, String>;
    /// Informational messages of the last initialization (e.g. a trial's fit error), logged
    /// under logEvents.
    fn init_notes(&self) -> Vec<String> {
        Vec::new()
    }
    /// Conditions of the last initialization the master should see (e.g. a trial's
    /// plausibility warnings): logged under logStatusWarning, the call still returns fmi2OK
    /// (as a step's [`StepOutcome::Condition`]).
    fn init_conditions(&self) -> Vec<String> {
        Vec::new()
    }
    /// Advance from the master's time `t` by `h` (> 0, already checked).
    fn do_step(&mut self, t: f64, h: f64) -> StepOutcome;
    /// Before each step: makes `checkpoint` (an earlier clone of this model) hold what the
    /// step can change, so that [`FmuModel::rollback`] undoes a failed step. The default
    /// copies the whole model; a model whose steps change a small part copies that part.
    fn checkpoint(&self, checkpoint: &mut Self) {
        checkpoint.clone_from(self);
    }
    /// After a failed step: back to the model of the [`FmuModel::checkpoint`] before it.
    fn rollback(&mut self, checkpoint: &Self) {
        self.clone_from(checkpoint);
    }
    /// What a serialized FMU state carries: everything that affects future outputs
    /// (parameters included, so that a state decoded into a fresh instance reproduces the
    /// run); written with serde by [`super::state_codec`].
    type Saved: Serialize + DeserializeOwned;
    fn save(&self) -> Self::Saved;
    /// Overwrites `self` (a clone of a freshly instantiated model) with a saved state. On
    /// error `self` may be partly overwritten: callers restore into a scratch copy.
    fn restore(&mut self, saved: Self::Saved) -> Result<(), String>;
}

/// The FMI-level facts of an instance besides its model (Reference-FMUs' `ModelInstance`
/// fields), kept by [`ModelSlave`] for every model: the experiment and the clock.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// The current communication point: the start time, then the end of the last step.
    pub time: f64,
    /// fmi2ExitInitializationMode succeeded.
    pub initialized: bool,
}

/// The [`FmuModel`] saving of an FMU whose saved state is all of it (plain data): `Saved`
/// is the FMU itself, saved as a clone and restored by assignment.
macro_rules! saved_whole {
    () => {
        type Saved = Self;

        fn save(&self) -> Self {
            self.clone()
        }

        fn restore(&mut self, saved: Self) -> Result<(), String> {
            *self = saved;
            Ok(())
        }
    };
}
pub(crate) use saved_whole;

/// An opaque snapshot of an instance (for fmi2GetFMUstate and step checkpoints): a
/// [`Saved`] of its [`FmuModel`].
pub type SavedModel = Box<dyn Any + Send>;

/// A snapshot: the experiment and a clone of the model.
struct Saved<M> {
    x: Experiment,
    model: M,
}

/// Object-safe view of an instance, so one binary can serve several FMUs.
pub trait Slave: Send {
    fn info(&self) -> &'static FmuInfo;
    fn guid(&self) -> &'static str;
    /// The name and type of the variable with value reference `vr`.
    fn variable(&self, vr: u32) -> Option<(&'static str, BaseType)>;
    fn get_real(&self, vr: u32) -> Result<f64, VariableError>;
    fn get_integer(&self, vr: u32) -> Result<i32, VariableError>;
    fn get_boolean(&self, vr: u32) -> Result<bool, VariableError>;
    fn get_string(&self, vr: u32) -> Result<String, VariableError>;
    /// All-or-nothing: either every value is applied or none is.
    fn set_reals(
        &mut self,
        vrs: &[u32],
        values: &[f64],
        ctx: SetContext,
    ) -> Result<(), VariableError>;
    fn set_integers(
        &mut self,
        vrs: &[u32],
        values: &[i32],
        ctx: SetContext,
    ) -> Result<(), VariableError>;
    fn set_booleans(
        &mut self,
        vrs: &[u32],
        values: &[bool],
        ctx: SetContext,
    ) -> Result<(), VariableError>;
    fn set_strings(
        &mut self,
        vrs: &[u32],
        values: &[&str],
        ctx: SetContext,
    ) -> Result<(), VariableError>;
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>);
    fn experiment(&self) -> &Experiment;
    fn exit_initialization(&mut self) -> Result<Vec<String>, String>;
    fn init_notes(&self) -> Vec<String>;
    fn init_conditions(&self) -> Vec<String>;
    fn do_step(&mut self, t: f64, h: f64) -> StepOutcome;
    /// Before a step: a checkpoint of what it can change, in `into` (made on first use).
    fn checkpoint(&self, into: &mut Option<SavedModel>) -> Result<(), String>;
    /// After a failed step: back to the checkpoint made before it.
    fn rollback(&mut self, checkpoint: &SavedModel) -> Result<(), String>;
    /// The first Real output (name, value) that is NaN or infinite, if any.
    fn non_finite_output(&self) -> Option<(&'static str, f64)>;
    fn time(&self) -> f64;
    /// Back to the state right after instantiation.
    fn reset(&mut self);
    /// A snapshot of the model's complete state.
    fn save_state(&self) -> SavedModel;
    /// Overwrites `saved` in place with the model's current state.
    fn save_state_into(&self, saved: &mut SavedModel) -> Result<(), String>;
    /// Restores a snapshot of [`Slave::save_state`]; fails, changing nothing, if it is
    /// another model's.
    fn restore_state(&mut self, saved: &SavedModel) -> Result<(), String>;
    /// Appends the snapshot as portable payload bytes.
    fn encode_state(&self, saved: &SavedModel, out: &mut Vec<u8>) -> Result<(), String>;
    /// A snapshot from payload bytes (every byte must be used); the instance is unchanged.
    fn decode_state(&self, bytes: &[u8]) -> Result<SavedModel, String>;
}

const FOREIGN: &str = "the FMU state belongs to another model";

/// The generic [`Slave`] of an [`FmuModel`].
pub struct ModelSlave<M: FmuModel> {
    model: M,
    x: Experiment,
    fresh: M,
    table: &'static VariableTable<M>,
    /// Positions in `table` of the Real outputs, which every step checks for non-finite
    /// values (found once per process: scanning every variable's causality after each step
    /// was ≈ 5 % of a loop-only KafoOrthosis cycle).
    real_outputs: &'static [usize],
}

/// The cache key of [`ModelSlave::real_outputs`].
struct RealOutputs;

impl<M: FmuModel> ModelSlave<M> {
    pub fn new(resources: Option<&Path>) -> Result<Self, String> {
        let model = M::instantiate(resources)?;
        Ok(ModelSlave {
            fresh: model.clone(),
            model,
            x: Experiment::default(),
            table: M::table(),
            real_outputs: cached::<(M, RealOutputs), Vec<usize>>(|| {
                let t = M::table();
                (0..t.variables.len())
                    .filter(|&i| {
                        let v = &t.variables[i];
                        v.causality == Causality::Output
                            && matches!(v.access, Access::Float64 { .. })
                    })
                    .collect()
            }),
        })
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    /// The value reference of the variable `name`, which must exist (for tests).
    #[cfg(test)]
    pub fn vr(&self, name: &str) -> u32 {
        match self.table.by_name(name) {
            Some((vr, _)) => vr,
            None => panic!("{} has no variable {name}", std::any::type_name::<M>()),
        }
    }

    /// Copies the experiment into `saved` (a snapshot of this model) and the model with
    /// `store` (a checkpoint or a full copy).
    fn store_into(
        &self,
        saved: &mut SavedModel,
        store: impl FnOnce(&M, &mut M),
    ) -> Result<(), String> {
        let saved = saved.downcast_mut::<Saved<M>>().ok_or(FOREIGN)?;
        saved.x = self.x;
        store(&self.model, &mut saved.model);
        Ok(())
    }

    /// Takes the experiment back from `saved` (a snapshot of this model) and the model
    /// with `restore` (a rollback or a full copy).
    fn restore_from(
        &mut self,
        saved: &SavedModel,
        restore: impl FnOnce(&mut M, &M),
    ) -> Result<(), String> {
        let saved = saved.downcast_ref::<Saved<M>>().ok_or(FOREIGN)?;
        self.x = saved.x;
        restore(&mut self.model, &saved.model);
        Ok(())
    }

    /// All-or-nothing: every value checked, then every value set, then `after_set`.
    fn set_all<T: Value>(
        &mut self,
        vrs: &[u32],
        values: impl Iterator<Item = T> + Clone,
        ctx: SetContext,
    ) -> SetResult {
        for (&vr, v) in vrs.iter().zip(values.clone()) {
            self.table.check(vr, &v, ctx)?;
        }
        for (&vr, v) in vrs.iter().zip(values) {
            self.table.set(&mut self.model, vr, v);
        }
        self.model.after_set(ctx, &self.x);
        Ok(())
    }
}

type SetResult = Result<(), VariableError>;

impl<M: FmuModel> Slave for ModelSlave<M> {
    fn info(&self) -> &'static FmuInfo {
        M::info()
    }
    fn guid(&self) -> &'static str {
        &M::model_description().1
    }
    fn variable(&self, vr: u32) -> Option<(&'static str, BaseType)> {
        let v = self.table.by_reference(vr)?;
        Some((v.name.as_str(), v.access.base_type()))
    }
    fn get_real(&self, vr: u32) -> Result<f64, VariableError> {
        self.table.get(&self.model, vr)
    }
    fn get_integer(&self, vr: u32) -> Result<i32, VariableError> {
        self.table.get(&self.model, vr)
    }
    fn get_boolean(&self, vr: u32) -> Result<bool, VariableError> {
        self.table.get(&self.model, vr)
    }
    fn get_string(&self, vr: u32) -> Result<String, VariableError> {
        self.table.get(&self.model, vr)
    }
    fn set_reals(&mut self, vrs: &[u32], values: &[f64], ctx: SetContext) -> SetResult {
        self.set_all(vrs, values.iter().copied(), ctx)
    }
    fn set_integers(&mut self, vrs: &[u32], values: &[i32], ctx: SetContext) -> SetResult {
        self.set_all(vrs, values.iter().copied(), ctx)
    }
    fn set_booleans(&mut self, vrs: &[u32], values: &[bool], ctx: SetContext) -> SetResult {
        self.set_all(vrs, values.iter().copied(), ctx)
    }
    fn set_strings(&mut self, vrs: &[u32], values: &[&str], ctx: SetContext) -> SetResult {
        self.set_all(vrs, values.iter().map(|s| s.to_string()), ctx)
    }
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) {
        self.x.start_time = start_time;
        self.x.stop_time = stop_time;
        self.x.time = start_time;
        self.model.setup_experiment(&self.x);
    }
    fn experiment(&self) -> &Experiment {
        &self.x
    }
    fn exit_initialization(&mut self) -> Result<Vec<String>, String> {
        let warnings = self.model.exit_initialization(&self.x)?;
        self.x.time = self.x.start_time;
        self.x.initialized = true;
        Ok(warnings)
    }
    fn init_conditions(&self) -> Vec<String> {
        self.model.init_conditions()
    }
    fn init_notes(&self) -> Vec<String> {
        self.model.init_notes()
    }
    fn do_step(&mut self, t: f64, h: f64) -> StepOutcome {
        let outcome = self.model.do_step(t, h);
        if matches!(
            outcome,
            StepOutcome::Ok | StepOutcome::Condition(_) | StepOutcome::Warning(_)
        ) {
            self.x.time = t + h;
        }
        outcome
    }
    fn checkpoint(&self, into: &mut Option<SavedModel>) -> Result<(), String> {
        match into {
            Some(saved) => self.store_into(saved, M::checkpoint),
            None => {
                *into = Some(self.save_state());
                Ok(())
            }
        }
    }
    fn rollback(&mut self, checkpoint: &SavedModel) -> Result<(), String> {
        self.restore_from(checkpoint, M::rollback)
    }
    fn non_finite_output(&self) -> Option<(&'static str, f64)> {
        let t = self.table;
        self.real_outputs
            .iter()
            .map(|&i| &t.variables[i])
            .find_map(|v| match &v.access {
                Access::Float64 { get, .. } => {
                    let x = get(&self.model, v.index);
                    (!x.is_finite()).then_some((v.name.as_str(), x))
                }
                _ => None,
            })
    }
    fn time(&self) -> f64 {
        self.x.time
    }
    fn reset(&mut self) {
        self.model = self.fresh.clone();
        self.x = Experiment::default();
    }
    fn save_state(&self) -> SavedModel {
        Box::new(Saved {
            x: self.x,
            model: self.model.clone(),
        })
    }
    fn save_state_into(&self, saved: &mut SavedModel) -> Result<(), String> {
        self.store_into(saved, |model, copy| copy.clone_from(model))
    }
    fn restore_state(&mut self, saved: &SavedModel) -> Result<(), String> {
        self.restore_from(saved, M::clone_from)
    }
    fn encode_state(&self, saved: &SavedModel, out: &mut Vec<u8>) -> Result<(), String> {
        let s = saved.downcast_ref::<Saved<M>>().ok_or(FOREIGN)?;
        encode_value(&s.x, out)?;
        encode_value(&s.model.save(), out)
    }
    fn decode_state(&self, bytes: &[u8]) -> Result<SavedModel, String> {
        let (x, rest) = decode_value::<Experiment>(bytes, "experiment")?;
        let saved = decode_model::<M::Saved>(rest)?;
        let mut model = self.fresh.clone();
        model.restore(saved)?;
        Ok(Box::new(Saved { x, model }))
    }
}

/// A step's modelling condition as its outcome: a [`StepOutcome::Condition`] (fmi2OK), or
/// fmi2Warning when the model's `fmi.warning_status` parameter asks for it.
pub fn condition_outcome(message: Option<String>, warning_status: bool) -> StepOutcome {
    match message {
        None => StepOutcome::Ok,
        Some(m) if warning_status => StepOutcome::Warning(m),
        Some(m) => StepOutcome::Condition(m),
    }
}
