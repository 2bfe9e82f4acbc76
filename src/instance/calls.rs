//! The bodies of the C functions both interfaces have (get/set, FMU states, debug
//! logging, refused capabilities): argument checks on raw pointers, then the instance.
//! Each `fmi2*` / `fmi3*` export is a one-line call of one of these with its own name
//! and state table, and converts the [`Status`] to its C type.

use std::ffi::c_char;

use super::snapshot::StatePtr;
use super::state::State;
use super::{array, array_mut, c_str, checked, Instance, Status};
use crate::fmu::slave::Slave;
use crate::fmu::variables::SetContext;

/// fmi2SetDebugLogging / fmi3SetDebugLogging.
///
/// # Safety
/// `c` as for [`super::guard`]; `categories` NULL or `n` C strings.
pub(crate) unsafe fn set_debug_logging(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    checked(c, function, allowed, |inst| {
        let Some(list) = array(categories, n) else {
            return inst.error(function, "categories is NULL but nCategories > 0");
        };
        let mut names = Vec::with_capacity(list.len());
        for &p in list {
            match c_str(p).map(|s| s.to_str()) {
                Some(Ok(s)) => names.push(s),
                _ => return inst.error(function, "a category is NULL or not UTF-8"),
            }
        }
        inst.set_debug_logging(function, logging_on, &names)
    })
}

/// The body of every typed getter: `get` reads one value reference.
///
/// # Safety
/// `vr` and `value` NULL or `nvr` elements each.
pub(crate) unsafe fn get_values<T>(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    vr: *const u32,
    nvr: usize,
    value: *mut T,
    get: impl Fn(&Instance, u32) -> Result<T, String>,
) -> Status {
    checked(c, function, allowed, |inst| {
        let (Some(vrs), Some(out)) = (array(vr, nvr), array_mut(value, nvr)) else {
            return inst.error(function, "vr or value is NULL but nvr > 0");
        };
        for (o, &r) in out.iter_mut().zip(vrs) {
            match get(inst, r) {
                Ok(v) => *o = v,
                Err(e) => return inst.error(function, &e),
            }
        }
        Status::Ok
    })
}

/// fmi2GetString / fmi3GetString: the strings stay valid until the next string call.
///
/// # Safety
/// As [`get_values`].
pub(crate) unsafe fn get_strings(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    vr: *const u32,
    nvr: usize,
    value: *mut *const c_char,
) -> Status {
    checked(c, function, allowed, |inst| {
        let (Some(vrs), Some(out)) = (array(vr, nvr), array_mut(value, nvr)) else {
            return inst.error(function, "vr or value is NULL but nvr > 0");
        };
        let mut strings = Vec::with_capacity(nvr);
        for &r in vrs {
            match get_string(inst, r) {
                Ok(s) => strings.push(s),
                Err(e) => return inst.error(function, &e),
            }
        }
        for (o, p) in out.iter_mut().zip(inst.hand_out_strings(strings)) {
            *o = p;
        }
        Status::Ok
    })
}

fn get_string(inst: &Instance, vr: u32) -> Result<String, String> {
    inst.slave.get_string(vr).map_err(|e| e.0)
}

/// The body of every setter: `set` converts the C values and hands them to the slave,
/// all or none; an error names the cause and that nothing was set.
///
/// # Safety
/// `vr` and `value` NULL or `nvr` elements each.
pub(crate) unsafe fn set_values<T>(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    vr: *const u32,
    nvr: usize,
    value: *const T,
    set: impl FnOnce(&mut dyn Slave, &[u32], &[T], SetContext) -> Result<(), String>,
) -> Status {
    checked(c, function, allowed, |inst| {
        let (Some(vrs), Some(vals)) = (array(vr, nvr), array(value, nvr)) else {
            return inst.error(function, "vr or value is NULL but nvr > 0");
        };
        let ctx = inst.set_context();
        match set(inst.slave.as_mut(), vrs, vals, ctx) {
            Ok(()) => Status::Ok,
            Err(e) => inst.error(function, &format!("{e}; nothing was set")),
        }
    })
}

/// C strings as `&str`, or the reason they are not.
///
/// # Safety
/// Each pointer NULL or a NUL-terminated string.
pub(crate) unsafe fn strs<'a>(values: &[*const c_char]) -> Result<Vec<&'a str>, String> {
    values
        .iter()
        .map(|&p| c_str(p).and_then(|s| s.to_str().ok()))
        .collect::<Option<Vec<&str>>>()
        .ok_or_else(|| "a value is NULL or not UTF-8".to_string())
}

/// A function of a capability the FMU declares false: Error with the reason.
///
/// # Safety
/// As [`super::guard`].
pub(crate) unsafe fn unsupported(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    why: &str,
) -> Status {
    checked(c, function, allowed, |inst| {
        inst.error(function, &format!("not supported: {why}"))
    })
}

/// The end of an FMU-state call: OK after `ok` has used the value, else Error with the
/// reason.
fn conclude<T>(
    inst: &Instance,
    function: &str,
    result: Result<T, String>,
    ok: impl FnOnce(&Instance, T),
) -> Status {
    match result {
        Ok(v) => {
            ok(inst, v);
            Status::Ok
        }
        Err(e) => inst.error(function, &e),
    }
}

const NULL_STATE_POINTER: &str = "FMUstate (the pointer to the state) is NULL";

/// fmi2GetFMUstate / fmi3GetFMUState.
///
/// # Safety
/// `state` NULL or a writable pointer.
pub(crate) unsafe fn get_fmu_state(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    state: *mut StatePtr,
) -> Status {
    checked(c, function, allowed, |inst| {
        if state.is_null() {
            return inst.error(function, NULL_STATE_POINTER);
        }
        let saved = inst.get_fmu_state(*state);
        conclude(inst, function, saved, |inst, p| {
            inst.log_event(&format!("{function}: state {p:?} saved"));
            *state = p;
        })
    })
}

/// fmi2SetFMUstate / fmi3SetFMUState.
///
/// # Safety
/// As [`super::guard`]; `state` is checked against the instance's own states.
pub(crate) unsafe fn set_fmu_state(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    state: StatePtr,
) -> Status {
    checked(c, function, allowed, |inst| {
        let restored = inst
            .set_fmu_state(state)
            .map_err(|e| format!("{e}; nothing was changed"));
        conclude(inst, function, restored, |inst, ()| {
            let (time, mode) = (inst.slave.time(), inst.state);
            let text = format!("{function}: state {state:?} restored (time {time}, {mode})");
            inst.log_event(&text);
        })
    })
}

/// fmi2FreeFMUstate / fmi3FreeFMUState; NULL (or a pointer to NULL) is nothing to free.
///
/// # Safety
/// `state` NULL or a valid pointer.
pub(crate) unsafe fn free_fmu_state(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    state: *mut StatePtr,
) -> Status {
    checked(c, function, allowed, |inst| {
        if state.is_null() {
            return Status::Ok;
        }
        let freed = inst.free_fmu_state(*state);
        conclude(inst, function, freed, |_, ()| *state = std::ptr::null_mut())
    })
}

/// fmi2SerializedFMUstateSize / fmi3SerializedFMUStateSize.
///
/// # Safety
/// `size` NULL or writable.
pub(crate) unsafe fn serialized_size(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    state: StatePtr,
    size: *mut usize,
) -> Status {
    checked(c, function, allowed, |inst| {
        if size.is_null() {
            return inst.error(function, "size is NULL");
        }
        let bytes = inst.serialize_fmu_state(state);
        conclude(inst, function, bytes, |_, b| *size = b.len())
    })
}

/// fmi2SerializeFMUstate / fmi3SerializeFMUState.
///
/// # Safety
/// `out` NULL or `size` writable bytes.
pub(crate) unsafe fn serialize(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    state: StatePtr,
    out: *mut u8,
    size: usize,
) -> Status {
    checked(c, function, allowed, |inst| {
        let bytes = match inst.serialize_fmu_state(state) {
            Ok(b) => b,
            Err(e) => return inst.error(function, &e),
        };
        if size < bytes.len() {
            return inst.error(
                function,
                &format!(
                    "the buffer holds {size} bytes, the state needs {} (the serialized size)",
                    bytes.len()
                ),
            );
        }
        let Some(out) = array_mut(out, bytes.len()) else {
            return inst.error(function, "serializedState is NULL");
        };
        out.copy_from_slice(&bytes);
        Status::Ok
    })
}

/// fmi2DeSerializeFMUstate / fmi3DeserializeFMUState.
///
/// # Safety
/// `bytes` NULL or `size` readable bytes; `state` NULL or writable.
pub(crate) unsafe fn deserialize(
    c: *mut std::ffi::c_void,
    function: &str,
    allowed: &[State],
    bytes: *const u8,
    size: usize,
    state: *mut StatePtr,
) -> Status {
    checked(c, function, allowed, |inst| {
        if state.is_null() {
            return inst.error(function, NULL_STATE_POINTER);
        }
        let Some(bytes) = array(bytes, size) else {
            return inst.error(function, "serializedState is NULL but size > 0");
        };
        let made = inst
            .deserialize_fmu_state(bytes, *state)
            .map_err(|e| format!("{e}; no state was made"));
        conclude(inst, function, made, |_, p| *state = p)
    })
}
