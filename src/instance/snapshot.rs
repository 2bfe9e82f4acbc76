//! FMU states (fmi2GetFMUstate, fmi3GetFMUState and friends) at the instance level: an FMU state is a boxed snapshot of
//! the model and its experiment (see [`crate::fmu::slave::Slave::save_state`]) plus the
//! FMI layer's own state (state machine, terminate flag). The byte format of a
//! serialized state is [`crate::fmu::state_codec`]'s; no physics here.
//!
//! Every state an instance hands out stays in the instance's list until
//! fmi2FreeFMUstate or fmi2FreeInstance, and a pointer is only used after it was found in
//! that list: a foreign, freed or made-up pointer is refused with a reason and never
//! dereferenced. A state therefore belongs to the instance that made it (or deserialized
//! it); to move one to another instance, serialize it.

use std::ffi::c_void;

use super::Instance;
use serde::{Deserialize, Serialize};

use super::state::State;
use crate::fmu::slave::SavedModel;
use crate::fmu::state_codec::{decode_value, encode_value, seal, unseal};

/// Marks a live snapshot ("KAFOSNAP").
pub const SNAPSHOT_MAGIC: u64 = 0x4b41_464f_534e_4150;

/// The FMI layer's part of a state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FmiLevel {
    pub state: State,
    pub terminate_requested: bool,
}

/// An FMU state as both interfaces pass it (`StatePtr`, `fmi3FMUState`).
pub type StatePtr = *mut c_void;

/// What an FMU state points to.
pub struct Snapshot {
    magic: u64,
    guid: &'static str,
    fmi: FmiLevel,
    model: SavedModel,
}

fn address(s: &Snapshot) -> StatePtr {
    s as *const Snapshot as *mut c_void
}

impl Instance {
    /// Position of `p` in this instance's states, with the reason when it is not one.
    fn find_state(&self, p: StatePtr) -> Result<usize, String> {
        if p.is_null() {
            return Err("FMUstate is NULL".into());
        }
        let k = self
            .fmu_states
            .iter()
            .position(|s| address(s) == p)
            .ok_or_else(|| {
                format!("FMUstate {p:?} was not made by this instance or was already freed (a state moves to another instance only by serializing and deserializing it)")
            })?;
        let s = &self.fmu_states[k];
        if s.magic != SNAPSHOT_MAGIC {
            return Err(format!("FMUstate {p:?} is damaged (wrong magic number)"));
        }
        if s.guid != self.slave.guid() {
            return Err(format!(
                "FMUstate {p:?} belongs to the model with GUID {}, this instance's GUID is {}",
                s.guid,
                self.slave.guid()
            ));
        }
        Ok(k)
    }

    fn fmi_level(&self) -> FmiLevel {
        FmiLevel {
            state: self.state,
            terminate_requested: self.terminate_requested,
        }
    }

    fn keep(&mut self, snapshot: Snapshot) -> StatePtr {
        let b = Box::new(snapshot);
        let p = address(&b);
        self.fmu_states.push(b);
        p
    }

    /// fmi2GetFMUstate: a new state for NULL, else `current` (one of ours) overwritten.
    pub fn get_fmu_state(&mut self, current: StatePtr) -> Result<StatePtr, String> {
        let fmi = self.fmi_level();
        if current.is_null() {
            let snapshot = Snapshot {
                magic: SNAPSHOT_MAGIC,
                guid: self.slave.guid(),
                fmi,
                model: self.slave.save_state(),
            };
            return Ok(self.keep(snapshot));
        }
        let k = self.find_state(current)?;
        let s = &mut self.fmu_states[k];
        self.slave.save_state_into(&mut s.model)?;
        s.fmi = fmi;
        Ok(current)
    }

    /// fmi2SetFMUstate: model and FMI layer back to the snapshot.
    pub fn set_fmu_state(&mut self, p: StatePtr) -> Result<(), String> {
        let k = self.find_state(p)?;
        let s = &self.fmu_states[k];
        self.slave.restore_state(&s.model)?;
        let fmi = s.fmi;
        self.state = fmi.state;
        self.terminate_requested = fmi.terminate_requested;
        Ok(())
    }

    /// fmi2FreeFMUstate; NULL is ignored (standard).
    pub fn free_fmu_state(&mut self, p: StatePtr) -> Result<(), String> {
        if p.is_null() {
            return Ok(());
        }
        let k = self.find_state(p)?;
        let mut s = self.fmu_states.swap_remove(k);
        s.magic = 0;
        drop(s);
        Ok(())
    }

    /// The sealed bytes of one of this instance's states.
    pub fn serialize_fmu_state(&self, p: StatePtr) -> Result<Vec<u8>, String> {
        let s = &self.fmu_states[self.find_state(p)?];
        let mut payload = Vec::new();
        encode_value(&s.fmi, &mut payload)?;
        self.slave.encode_state(&s.model, &mut payload)?;
        Ok(seal(s.guid, &payload))
    }

    /// fmi2DeSerializeFMUstate: checks everything before anything is kept; `current`, if
    /// one of ours, is overwritten, else a new state is made. The instance is unchanged.
    pub fn deserialize_fmu_state(
        &mut self,
        bytes: &[u8],
        current: StatePtr,
    ) -> Result<StatePtr, String> {
        let payload = unseal(bytes, self.slave.guid())?;
        let (fmi, rest): (FmiLevel, _) = decode_value(payload, "FMI layer")?;
        if fmi.state == State::Fatal {
            return Err("invalid state: the state machine is in the fatal state".into());
        }
        let model = self.slave.decode_state(rest)?;
        let snapshot = Snapshot {
            magic: SNAPSHOT_MAGIC,
            guid: self.slave.guid(),
            fmi,
            model,
        };
        if !current.is_null() {
            if let Ok(k) = self.find_state(current) {
                *self.fmu_states[k] = snapshot;
                return Ok(current);
            }
        }
        Ok(self.keep(snapshot))
    }
}
