//! FMU state save/restore through the Rust master, for both FMUs: get/set, serialize →
//! free → deserialize → set, across instances, bad bytes and bad pointers.
//!
//! Documented behaviour checked here: a refused state call returns fmi2Error with a logged
//! reason and, as every fmi2Error does in this FMU's FMI layer, puts the instance in the
//! *error* state. The model itself is untouched (GetReal, allowed in *error*, reads the same
//! values), and fmi2SetFMUstate with a good state — the standard's recovery path — brings
//! the instance back to the saved state-machine state and simulation.

mod common;

use common::load_sharing_inputs::{winter_inputs, INPUT_NAMES};

use std::ffi::c_void;
use std::ptr;

use sha2::{Digest, Sha256};

use kafo_fmu::fmi2::types::*;
use kafo_fmu::fmu::kafo_orthosis::KafoOrthosis;
use kafo_fmu::fmu::load_sharing::LoadSharing;
use kafo_fmu::fmu::slave::FmuModel;
use kafo_fmu::fmu::state_codec::{seal, unseal, FORMAT_VERSION, MAGIC};
use kafo_fmu::fmu::variables::Access;
use kafo_master::{Fmu, FmuState, Instance, MasterError, Status};

const H: f64 = 1e-3;
const CYCLE: f64 = 0.987;
const STEPS: usize = 987;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Model {
    /// KafoOrthosis with the human model on (default), a voltage disturbance input.
    Kafo,
    /// LoadSharing driven by Winter's gait: angles, velocities, inverse-dynamics torques.
    Sharing,
}

/// Every Real variable of the model (parameters, inputs, outputs) — all compared.
fn real_names<M: FmuModel>() -> Vec<String> {
    M::table()
        .variables
        .iter()
        .filter(|v| matches!(v.access, Access::Float64 { .. }))
        .map(|v| v.name.clone())
        .collect()
}

/// Values at one communication point, as bits, plus the step's status (0 OK, 1 warning).
type Row = (u8, Vec<u64>);

struct Driver {
    model: Model,
    fmu: Fmu,
    names: Vec<String>,
    inputs: Vec<[f64; 9]>,
}

impl Driver {
    fn new(model: Model) -> Driver {
        let (path, names) = match model {
            Model::Kafo => (common::kafo_fmu(), real_names::<KafoOrthosis>()),
            Model::Sharing => (common::load_sharing_fmu(), real_names::<LoadSharing>()),
        };
        Driver {
            model,
            fmu: Fmu::open(path).unwrap(),
            names,
            inputs: if model == Model::Sharing {
                winter_inputs(CYCLE, H, STEPS)
            } else {
                Vec::new()
            },
        }
    }

    fn vrs(&self, inst: &Instance, names: &[&str]) -> Vec<u32> {
        names
            .iter()
            .map(|n| inst.value_reference(n).unwrap())
            .collect()
    }

    /// Instantiated, parameters set, initialized at t = 0 with stop time one cycle.
    fn initialized(&self, params: &[(&str, f64)]) -> Instance {
        self.initialized_with(params, &[], &[])
    }

    /// An instance after its initialization, with these real, integer and boolean start
    /// values (and, for LoadSharing, the first frame of its inputs).
    fn initialized_with(
        &self,
        params: &[(&str, f64)],
        integers: &[(&str, i32)],
        booleans: &[(&str, bool)],
    ) -> Instance {
        let mut i = self.fmu.instantiate("state", false, false).unwrap();
        i.setup_experiment(None, 0.0, Some(CYCLE)).unwrap();
        i.enter_initialization_mode().unwrap();
        for (n, v) in params {
            i.set_real_by_name(n, *v).unwrap();
        }
        for (n, v) in integers {
            i.set_integer_by_name(n, *v).unwrap();
        }
        for (n, v) in booleans {
            i.set_boolean_by_name(n, *v).unwrap();
        }
        if self.model == Model::Sharing {
            let vrs = self.vrs(&i, &INPUT_NAMES);
            i.set_real(&vrs, &self.inputs[0]).unwrap();
        }
        i.exit_initialization_mode().unwrap();
        i
    }

    fn read(&self, inst: &mut Instance) -> Vec<u64> {
        let names: Vec<&str> = self.names.iter().map(|s| s.as_str()).collect();
        let vrs = self.vrs(inst, &names);
        let mut v = vec![0.0; vrs.len()];
        inst.get_real(&vrs, &mut v).unwrap();
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// Steps k0..k1 (step k goes from k·H), with the model's inputs, reading after each.
    fn run(&self, inst: &mut Instance, k0: usize, k1: usize) -> Vec<Row> {
        let dist = inst.value_reference("motor.voltage_disturbance").ok();
        let ivr = (self.model == Model::Sharing).then(|| self.vrs(inst, &INPUT_NAMES));
        let mut rows = Vec::new();
        for k in k0..k1 {
            if let Some(d) = dist {
                inst.set_real(&[d], &[0.5 * (0.05 * k as f64).sin()])
                    .unwrap();
            }
            let status = inst.do_step(k as f64 * H, H, false).unwrap();
            if let Some(ivr) = &ivr {
                inst.set_real(ivr, &self.inputs[k + 1]).unwrap();
            }
            rows.push((u8::from(status == Status::Warning), self.read(inst)));
        }
        rows
    }
}

fn params_a(model: Model) -> Vec<(&'static str, f64)> {
    match model {
        Model::Kafo => vec![("controller.kp", 25.0), ("controller.ki", 40.0)],
        Model::Sharing => vec![
            ("sharing.weight_orthosis", 2.0),
            ("patient.weakness[2]", 0.5),
            ("orthosis.max_torque[2]", 30.0),
        ],
    }
}

/// Instance A (parameters A and these integer start values) saves its state at step k1
/// and runs to k2; the state set again, serialized and deserialized, and moved into a
/// fresh instance B, must give the same run to the bit (and B the integers).
fn get_set_serialize_and_move(model: Model, k1: usize, k2: usize, integers: &[(&str, i32)]) {
    let d = Driver::new(model);
    let mut a = d.initialized_with(&params_a(model), integers, &[]);
    d.run(&mut a, 0, k1);
    let saved = a.get_fmu_state().unwrap();
    let at_t1 = d.read(&mut a);
    let first = d.run(&mut a, k1, k2);
    assert_ne!(d.read(&mut a), at_t1, "the run must change the state");
    // Setting a state restores the values at step k1 and the run from there, to the bit.
    let set_and_rerun = |inst: &mut Instance, state: &FmuState, what: &str| {
        inst.set_fmu_state(state).unwrap();
        assert_eq!(d.read(inst), at_t1, "{model:?} {integers:?}: {what}");
        assert_eq!(d.run(inst, k1, k2), first, "{model:?} {integers:?}: {what}");
    };

    // get → run → set → run again
    set_and_rerun(&mut a, &saved, "get/set");

    // serialize → free → deserialize → set
    let bytes = a.serialize_fmu_state(&saved).unwrap();
    assert_eq!(bytes.len(), a.serialized_fmu_state_size(&saved).unwrap());
    a.free_fmu_state(saved).unwrap();
    let restored = a.deserialize_fmu_state(&bytes).unwrap();
    set_and_rerun(&mut a, &restored, "serialized");
    // Serializing the deserialized state gives the same bytes.
    assert_eq!(a.serialize_fmu_state(&restored).unwrap(), bytes);
    a.free_fmu_state(restored).unwrap();

    // Into a fresh instance B (default parameters) after its initialization.
    let mut b = d.initialized(&[]);
    assert_ne!(d.read(&mut b), at_t1);
    let moved = b.deserialize_fmu_state(&bytes).unwrap();
    set_and_rerun(&mut b, &moved, "other instance");
    for &(name, value) in integers {
        assert_eq!(b.get_integer_by_name(name).unwrap(), value, "{name}");
    }
    b.free_fmu_state(moved).unwrap();
    b.terminate().unwrap();
    a.terminate().unwrap();
}

#[test]
fn kafo_orthosis_state_round_trips_bit_for_bit() {
    get_set_serialize_and_move(Model::Kafo, 300, 600, &[]);
    // The clarabel workspace is not part of a snapshot; the answers must not notice.
    get_set_serialize_and_move(Model::Kafo, 300, 600, &[("sharing.solver", 2)]);
}

#[test]
fn load_sharing_state_round_trips_bit_for_bit() {
    get_set_serialize_and_move(Model::Sharing, 300, 600, &[]);
}

#[test]
fn load_sharing_state_with_reserve_episode_round_trips() {
    // Without muscles the orthosis (limit 5 N·m at the knee) carries the whole active knee
    // demand; with fmi.warning_status a warning starts each episode beyond the limit. The
    // episode flag must be part of the state (statuses are compared too), so the state is
    // saved *inside* an episode (a fresh instance would otherwise warn at once) and the run
    // after it must start a new one. With the impulse-balanced GRF estimate the knee demand
    // (orthosis torque with an unlimited orthosis, N·m) is −5.3 … −5.4 from 0.375 to 0.40 s
    // and −38 at 0.47 s, back within ±5 at ≈ 0.685 s, then +5 … +8.8 from ≈ 0.733 to 0.90 s:
    // one episode over 0.375–0.685 s (the snapshot at 0.600 s sits in it, at −20 N·m) and
    // a new one at ≈ 0.733 s. Episodes before: ≈ 0.19 s (−5.7) and ≈ 0.27 s (+9.7).
    let d = Driver::new(Model::Sharing);
    let names: Vec<String> = (1..=8).map(|j| format!("patient.weakness[{j}]")).collect();
    let mut params: Vec<(&str, f64)> = names.iter().map(|n| (n.as_str(), 0.0)).collect();
    params.push(("orthosis.max_torque[2]", 5.0));
    let (k1, k2) = (600, 900);
    let mut a = d.initialized_with(&params, &[], &[("fmi.warning_status", true)]);
    let warm_up = d.run(&mut a, 0, k1);
    assert!(
        warm_up.iter().any(|r| r.0 == 1),
        "expected a reserve episode"
    );
    let residual = a.get_real_by_name("sharing.residual").unwrap();
    assert!(
        residual > 1.0,
        "the snapshot must be inside an episode: {residual}"
    );
    let s = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&s).unwrap();
    let first = d.run(&mut a, k1, k2);
    assert!(first.iter().any(|r| r.0 == 1), "expected a new episode");
    a.set_fmu_state(&s).unwrap();
    assert_eq!(d.run(&mut a, k1, k2), first);
    let mut b = d.initialized(&[]);
    let sb = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&sb).unwrap();
    assert_eq!(d.run(&mut b, k1, k2), first);
}

#[test]
fn the_state_machine_state_is_restored_with_the_snapshot() {
    let d = Driver::new(Model::Kafo);
    let mut i = d.fmu.instantiate("sm", false, false).unwrap();
    let s0 = i.get_fmu_state().unwrap(); // instantiated, default parameters
    i.setup_experiment(None, 0.0, Some(CYCLE)).unwrap();
    i.enter_initialization_mode().unwrap();
    i.set_real_by_name("controller.kp", 30.0).unwrap();
    i.exit_initialization_mode().unwrap();
    let first = d.run(&mut i, 0, 20);
    let s1 = i.get_fmu_state().unwrap(); // stepComplete at t = 0.02
    i.terminate().unwrap();
    // Terminated: a step is illegal (and the instance goes to error) ...
    assert_eq!(i.raw_do_step(0.02, H, fmi2False), fmi2Error);
    let e = i.get_fmu_state().unwrap(); // allowed in error
                                        // ... until the snapshot brings back stepComplete at t = 0.02.
    i.set_fmu_state(&s1).unwrap();
    d.run(&mut i, 20, 30);
    // Back to instantiated: setup and initialization are legal again and give the same run.
    i.set_fmu_state(&s0).unwrap();
    i.setup_experiment(None, 0.0, Some(CYCLE)).unwrap();
    i.enter_initialization_mode().unwrap();
    assert_eq!(i.get_real_by_name("controller.kp").unwrap(), 15.0);
    i.set_real_by_name("controller.kp", 30.0).unwrap();
    i.exit_initialization_mode().unwrap();
    assert_eq!(d.run(&mut i, 0, 20), first);
    // The snapshot taken in the error state restores the error state.
    i.set_fmu_state(&e).unwrap();
    assert_eq!(i.raw_do_step(0.02, H, fmi2False), fmi2Error);
    let log = i.take_log();
    assert!(log
        .iter()
        .any(|r| r.message.contains("illegal call in state error")));
    // The stop time is part of the FMI-level state: past it the step is discarded.
    i.set_fmu_state(&s1).unwrap();
    assert_eq!(i.raw_do_step(0.02, 1.0, fmi2False), fmi2Discard);
    assert!(i.get_boolean_status(fmi2Terminated).unwrap());
    i.set_fmu_state(&s1).unwrap();
    d.run(&mut i, 20, 21);
    for s in [s0, s1, e] {
        i.free_fmu_state(s).unwrap();
    }
}

/// The payload of a sealed state, resealed after `edit` (valid magic/version/checksum).
fn reseal(bytes: &[u8], guid: &str, edit: impl Fn(&mut Vec<u8>)) -> Vec<u8> {
    let mut payload = unseal(bytes, guid).unwrap().to_vec();
    edit(&mut payload);
    seal(guid, &payload)
}

/// A well-formed container of another format version.
fn with_version(bytes: &[u8], guid: &str, version: u32) -> Vec<u8> {
    let payload = unseal(bytes, guid).unwrap();
    let mut out = MAGIC.to_vec();
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u64).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    let sum = Sha256::digest(&out);
    out.extend_from_slice(&sum);
    out
}

fn expect_error(r: Result<impl std::fmt::Debug, MasterError>, function: &str, reason: &str) {
    let e = r.expect_err("must fail");
    assert_eq!(e.status(), Some(fmi2Error), "{e:?}");
    assert!(
        e.log().iter().any(|l| l.status == fmi2Error
            && l.message.contains(function)
            && l.message.contains(reason)),
        "expected '{reason}' from {function}, got {:?}",
        e.log()
    );
}

fn bad_bytes_are_refused(model: Model) {
    let d = Driver::new(model);
    let other = Driver::new(match model {
        Model::Kafo => Model::Sharing,
        Model::Sharing => Model::Kafo,
    });
    let mut o = other.initialized(&[]);
    other.run(&mut o, 0, 5);
    let so = o.get_fmu_state().unwrap();
    let foreign = o.serialize_fmu_state(&so).unwrap();

    let mut a = d.initialized(&params_a(model));
    d.run(&mut a, 0, 50);
    let good_state = a.get_fmu_state().unwrap();
    let good = a.serialize_fmu_state(&good_state).unwrap();
    let guid = a.fmu().model_description().guid.clone();
    let at = d.read(&mut a);

    let flip = |k: usize| {
        let mut b = good.clone();
        b[k] ^= 0x01;
        b
    };
    let next_version = format!("format version {} is not supported", FORMAT_VERSION + 1);
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty", Vec::new(), "too few"),
        ("header only", good[..40].to_vec(), "too few"),
        (
            "one byte short",
            good[..good.len() - 1].to_vec(),
            "checksum",
        ),
        ("half", good[..good.len() / 2].to_vec(), "checksum"),
        (
            "one byte more",
            [good.as_slice(), &[0]].concat(),
            "checksum",
        ),
        ("flipped magic", flip(0), "magic"),
        ("flipped version", flip(8), "version"),
        ("flipped GUID byte", flip(22), "checksum"),
        ("flipped payload byte", flip(good.len() / 2), "checksum"),
        ("flipped checksum", flip(good.len() - 1), "checksum"),
        ("other model", foreign.clone(), "GUID"),
        (
            "next version",
            with_version(&good, &guid, FORMAT_VERSION + 1),
            &next_version,
        ),
        (
            "version 3 (start/stop time and clock in each model)",
            with_version(&good, &guid, 3),
            "format version 3 is not supported",
        ),
        (
            "version 1 (the hand-written codec before serde)",
            with_version(&good, &guid, 1),
            "format version 1 is not supported",
        ),
        (
            "version 2 (before gait trials)",
            with_version(&good, &guid, 2),
            "format version 2 is not supported",
        ),
        (
            "payload short",
            reseal(&good, &guid, |p| {
                p.pop();
            }),
            "invalid state: model state",
        ),
        (
            "payload long",
            reseal(&good, &guid, |p| p.push(0)),
            "unread bytes",
        ),
        (
            "bad state-machine code",
            reseal(&good, &guid, |p| p[0] = 9),
            "invalid state: FMI layer",
        ),
        (
            "fatal state-machine state",
            reseal(&good, &guid, |p| p[0] = 8),
            "fatal state",
        ),
        (
            "bad boolean",
            // Postcard: the state's variant (1 byte), then the terminate flag.
            reseal(&good, &guid, |p| p[1] = 7),
            "0 or 1",
        ),
    ];
    assert_eq!(
        with_version(&good, &guid, FORMAT_VERSION),
        good,
        "the test's builder matches the format"
    );
    for (what, bytes, reason) in &cases {
        expect_error(
            a.deserialize_fmu_state(bytes),
            "fmi2DeSerializeFMUstate",
            reason,
        );
        // The model is unchanged; the instance is in the error state (fmi2Error).
        assert_eq!(d.read(&mut a), at, "{what}: outputs changed");
        let status = a.raw_do_step(0.05, H, fmi2False);
        assert_eq!(status, fmi2Error, "{what}: a step in the error state");
        assert!(a
            .take_log()
            .iter()
            .any(|r| r.message.contains("illegal call in state error")));
        // Recovery by the standard's route: set a good state.
        a.set_fmu_state(&good_state).unwrap();
    }
    // The instance still simulates exactly like one that never saw bad bytes.
    let after = d.run(&mut a, 50, 100);
    let mut fresh = d.initialized(&params_a(model));
    d.run(&mut fresh, 0, 50);
    assert_eq!(d.run(&mut fresh, 50, 100), after);
    // fmi2Reset also recovers an instance in the error state.
    let _ = a.deserialize_fmu_state(&foreign);
    a.reset().unwrap();
}

#[test]
fn kafo_orthosis_refuses_bad_bytes_with_a_reason() {
    bad_bytes_are_refused(Model::Kafo);
}

#[test]
fn load_sharing_refuses_bad_bytes_with_a_reason() {
    bad_bytes_are_refused(Model::Sharing);
}

#[test]
fn bad_pointers_are_refused_and_free_and_reuse_follow_the_standard() {
    let d = Driver::new(Model::Kafo);
    let mut a = d.initialized(&[]);
    let mut b = d.initialized(&[]);
    d.run(&mut a, 0, 10);
    let sa = a.get_fmu_state().unwrap();

    // Another instance's state, a made-up pointer, NULL: refused with a reason.
    expect_error(
        b.set_fmu_state(&sa),
        "fmi2SetFMUstate",
        "not made by this instance",
    );
    let sb = b.get_fmu_state().unwrap(); // allowed in the error state; restores it
    b.set_fmu_state(&sb).unwrap();
    let bogus = unsafe { FmuState::from_raw(0x1234usize as *mut c_void) };
    expect_error(a.set_fmu_state(&bogus), "fmi2SetFMUstate", "not made by");
    expect_error(
        a.serialize_fmu_state(&bogus),
        "fmi2SerializedFMUstateSize",
        "not made by",
    );
    let null = unsafe { FmuState::from_raw(ptr::null_mut()) };
    expect_error(a.set_fmu_state(&null), "fmi2SetFMUstate", "NULL");
    a.set_fmu_state(&sa).unwrap();

    // fmi2FreeFMUstate of NULL (either level) is OK and does nothing.
    a.free_fmu_state(unsafe { FmuState::from_raw(ptr::null_mut()) })
        .unwrap();
    let f = a.functions();
    let c = a.component();
    assert_eq!(unsafe { (f.fmi2FreeFMUstate)(c, ptr::null_mut()) }, fmi2OK);

    // fmi2GetFMUstate into a non-NULL pointer overwrites that state in place.
    let mut p = sa.as_raw();
    let first = d.run(&mut a, 10, 20);
    let at_20 = d.read(&mut a);
    let f = a.functions();
    let c = a.component();
    assert_eq!(unsafe { (f.fmi2GetFMUstate)(c, &mut p) }, fmi2OK);
    assert_eq!(p, sa.as_raw(), "the same state is reused");
    let cont = d.run(&mut a, 20, 30);
    a.set_fmu_state(&sa).unwrap();
    assert_eq!(d.read(&mut a), at_20, "the reused state holds t = 0.02");
    assert_eq!(first.last().unwrap().1, at_20);
    assert_eq!(d.run(&mut a, 20, 30), cont);

    // Free sets *FMUstate = NULL; the freed pointer is refused afterwards.
    let f = a.functions();
    let c = a.component();
    let mut q = sa.as_raw();
    assert_eq!(unsafe { (f.fmi2FreeFMUstate)(c, &mut q) }, fmi2OK);
    assert!(q.is_null());
    expect_error(a.set_fmu_state(&sa), "fmi2SetFMUstate", "already freed");
    expect_error(
        a.free_fmu_state(unsafe { FmuState::from_raw(sa.as_raw()) }),
        "fmi2FreeFMUstate",
        "already freed",
    );
    // A wrong buffer size is refused.
    let s = a.get_fmu_state().unwrap();
    let n = a.serialized_fmu_state_size(&s).unwrap();
    let mut buf = vec![0u8; n - 1];
    let f = a.functions();
    let c = a.component();
    let status = unsafe {
        (f.fmi2SerializeFMUstate)(c, s.as_raw(), buf.as_mut_ptr() as *mut fmi2Byte, n - 1)
    };
    assert_eq!(status, fmi2Error);
    assert!(a
        .take_log()
        .iter()
        .any(|r| r.message.contains(&format!("the state needs {n}"))));
    // States not freed by the master are released with the instance.
    let _leak = a.get_fmu_state().unwrap();
    a.free();
    b.free();
}
