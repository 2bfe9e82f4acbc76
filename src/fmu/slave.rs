//! The model side of an FMU instance, as the FMI layer sees it: typed get/set by value
//! reference, the life-cycle hooks and a step. No C types; errors are messages to log.

use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};
use std::path::Path;

use super::documentation::ModelText;
use super::model_description::FmuInfo;
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::model_description;
use super::state_codec::{decode_model, encode_value};
use super::variables::{Access, Causality, Decl, SetContext, VariableError, VariableTable};

/// One value of type `T` per model type `K`, made by `init` on first use and kept for the
/// process (a generic function cannot own a static per type parameter, so this is the
/// per-model `OnceLock` of the table, modelDescription.xml and GUID).
fn cached<K: 'static, T: Send + Sync + 'static>(init: impl FnOnce() -> T) -> &'static T {
    type Map = HashMap<(TypeId, TypeId), &'static (dyn Any + Send + Sync)>;
    static CACHE: OnceLock<Mutex<Map>> = OnceLock::new();
    let key = (TypeId::of::<K>(), TypeId::of::<T>());
    let map = || CACHE.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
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
    /// modelDescription.xml and its GUID (computed once per process; immutable after).
    fn model_description() -> &'static (String, String) {
        cached::<Self, _>(|| {
            model_description::model_description(Self::INFO, Self::table(), &Self::defaults())
        })
    }
    /// A fresh instance; `resources` is the decoded resource directory if the master gave one.
    fn instantiate(_resources: Option<&Path>) -> Result<Self, String> {
        Ok(Self::defaults())
    }
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>);
    /// Called after each batch of set calls, to keep outputs consistent with inputs.
    fn after_set(&mut self, ctx: SetContext);
    fn exit_initialization(&mut self) -> Result<Vec<String>, String>;
    /// Informational messages of the last initialization (e.g. a trial's fit error), logged
    /// under logEvents.
    fn init_notes(&self) -> Vec<String> {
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
    fn time(&self) -> f64;
    /// What a serialized FMU state carries: everything that affects future outputs
    /// (parameters included, so that a state decoded into a fresh instance reproduces the
    /// run); written with serde by [`super::state_codec`].
    type Saved: Serialize + DeserializeOwned;
    fn save(&self) -> Self::Saved;
    /// Overwrites `self` (a clone of a freshly instantiated model) with a saved state. On
    /// error `self` may be partly overwritten: callers restore into a scratch copy.
    fn restore(&mut self, saved: Self::Saved) -> Result<(), String>;
}

/// An opaque snapshot of a model (for fmi2GetFMUstate): a clone of the [`FmuModel`].
pub type SavedModel = Box<dyn Any + Send>;

/// Object-safe view of an instance, so one binary can serve several FMUs.
pub trait Slave: Send {
    fn info(&self) -> &'static FmuInfo;
    fn guid(&self) -> &'static str;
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
    fn exit_initialization(&mut self) -> Result<Vec<String>, String>;
    fn init_notes(&self) -> Vec<String>;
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
    fresh: M,
    table: &'static VariableTable<M>,
}

impl<M: FmuModel> ModelSlave<M> {
    pub fn new(resources: Option<&Path>) -> Result<Self, String> {
        let model = M::instantiate(resources)?;
        Ok(ModelSlave {
            fresh: model.clone(),
            model,
            table: M::table(),
        })
    }

    pub fn model(&self) -> &M {
        &self.model
    }
}

impl<M: FmuModel> Slave for ModelSlave<M> {
    fn info(&self) -> &'static FmuInfo {
        M::info()
    }
    fn guid(&self) -> &'static str {
        &M::model_description().1
    }
    fn get_real(&self, vr: u32) -> Result<f64, VariableError> {
        self.table.get_real(&self.model, vr)
    }
    fn get_integer(&self, vr: u32) -> Result<i32, VariableError> {
        self.table.get_integer(&self.model, vr)
    }
    fn get_boolean(&self, vr: u32) -> Result<bool, VariableError> {
        self.table.get_boolean(&self.model, vr)
    }
    fn get_string(&self, vr: u32) -> Result<String, VariableError> {
        self.table.get_string(&self.model, vr)
    }
    fn set_reals(
        &mut self,
        vrs: &[u32],
        values: &[f64],
        ctx: SetContext,
    ) -> Result<(), VariableError> {
        let t = self.table;
        for (&vr, &v) in vrs.iter().zip(values) {
            t.check_real(vr, v, ctx)?;
        }
        for (&vr, &v) in vrs.iter().zip(values) {
            t.set_real(&mut self.model, vr, v);
        }
        self.model.after_set(ctx);
        Ok(())
    }
    fn set_integers(
        &mut self,
        vrs: &[u32],
        values: &[i32],
        ctx: SetContext,
    ) -> Result<(), VariableError> {
        let t = self.table;
        for (&vr, &v) in vrs.iter().zip(values) {
            t.check_integer(vr, v, ctx)?;
        }
        for (&vr, &v) in vrs.iter().zip(values) {
            t.set_integer(&mut self.model, vr, v);
        }
        self.model.after_set(ctx);
        Ok(())
    }
    fn set_booleans(
        &mut self,
        vrs: &[u32],
        values: &[bool],
        ctx: SetContext,
    ) -> Result<(), VariableError> {
        let t = self.table;
        for &vr in vrs {
            t.check_boolean(vr, ctx)?;
        }
        for (&vr, &v) in vrs.iter().zip(values) {
            t.set_boolean(&mut self.model, vr, v);
        }
        self.model.after_set(ctx);
        Ok(())
    }
    fn set_strings(
        &mut self,
        vrs: &[u32],
        values: &[&str],
        ctx: SetContext,
    ) -> Result<(), VariableError> {
        let t = self.table;
        for &vr in vrs {
            t.check_string(vr, ctx)?;
        }
        for (&vr, &v) in vrs.iter().zip(values) {
            t.set_string(&mut self.model, vr, v);
        }
        self.model.after_set(ctx);
        Ok(())
    }
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) {
        self.model.setup_experiment(start_time, stop_time);
    }
    fn exit_initialization(&mut self) -> Result<Vec<String>, String> {
        self.model.exit_initialization()
    }
    fn init_notes(&self) -> Vec<String> {
        self.model.init_notes()
    }
    fn do_step(&mut self, t: f64, h: f64) -> StepOutcome {
        self.model.do_step(t, h)
    }
    fn checkpoint(&self, into: &mut Option<SavedModel>) -> Result<(), String> {
        match into {
            Some(saved) => self
                .model
                .checkpoint(saved.downcast_mut::<M>().ok_or(FOREIGN)?),
            None => *into = Some(Box::new(self.model.clone())),
        }
        Ok(())
    }
    fn rollback(&mut self, checkpoint: &SavedModel) -> Result<(), String> {
        self.model
            .rollback(checkpoint.downcast_ref::<M>().ok_or(FOREIGN)?);
        Ok(())
    }
    fn non_finite_output(&self) -> Option<(&'static str, f64)> {
        let t = self.table;
        t.variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .find_map(|v| match &v.access {
                Access::Float64 { get, .. } => {
                    let x = get(&self.model, v.index);
                    (!x.is_finite()).then_some((v.name.as_str(), x))
                }
                _ => None,
            })
    }
    fn time(&self) -> f64 {
        self.model.time()
    }
    fn reset(&mut self) {
        self.model = self.fresh.clone();
    }
    fn save_state(&self) -> SavedModel {
        Box::new(self.model.clone())
    }
    fn save_state_into(&self, saved: &mut SavedModel) -> Result<(), String> {
        let m = saved.downcast_mut::<M>().ok_or(FOREIGN)?;
        m.clone_from(&self.model);
        Ok(())
    }
    fn restore_state(&mut self, saved: &SavedModel) -> Result<(), String> {
        let m = saved.downcast_ref::<M>().ok_or(FOREIGN)?;
        self.model.clone_from(m);
        Ok(())
    }
    fn encode_state(&self, saved: &SavedModel, out: &mut Vec<u8>) -> Result<(), String> {
        encode_value(&saved.downcast_ref::<M>().ok_or(FOREIGN)?.save(), out)
    }
    fn decode_state(&self, bytes: &[u8]) -> Result<SavedModel, String> {
        let saved = decode_model::<M::Saved>(bytes)?;
        let mut m = self.fresh.clone();
        m.restore(saved)?;
        Ok(Box::new(m))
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
