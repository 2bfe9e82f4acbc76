//! The `patient.height`, `patient.*_length`, `patient.ankle_height` parameters and their
//! `patient.effective_*` read-backs, one block for every FMU that has them. The rule is the
//! model's ([`crate::model::mechanics::body_dimensions`]); this file only maps variables.

use super::variables::{Causality as C, RealSpec, TableBuilder, Variability as V};
use crate::model::mechanics::body_dimensions::{
    BodyDimensions, EffectiveBody, MAX_HEIGHT, MAX_LENGTH,
};

/// An FMU whose model has body dimensions.
pub trait HasBody {
    fn body(&self) -> &BodyDimensions;
    fn body_mut(&mut self) -> &mut BodyDimensions;
    /// The body in use: the parameters resolved against the gait trial.
    fn effective_body(&self) -> EffectiveBody;
}

const ZERO: &str = "; 0: from the gait trial if it gives one, else scaled with the height";

/// (name, description) of the parameters, in [`BodyDimensions::values`] order.
pub const PARAMETERS: [(&str, &str); 7] = [
    ("patient.height", "Body height; 0: the gait trial's height, else Winter's subject (1.4875 m = (thigh + leg)/(0.245 + 0.246), Winter Fig. 4.1); lengths not given scale with it"),
    ("patient.thigh_length", "Thigh length, hip -> knee joint"),
    ("patient.leg_length", "Leg (shank) length, knee -> ankle joint"),
    ("patient.hat_length", "HAT length, hip -> shoulder joint"),
    ("patient.heel_length", "Foot: ankle -> heel, along the foot"),
    ("patient.toe_length", "Foot: ankle -> toe, along the foot"),
    ("patient.ankle_height", "Foot: ankle above the sole"),
];

/// The descriptions with the meaning of 0 (the height's says it itself).
fn description(k: usize) -> &'static str {
    static TEXT: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    let text = TEXT.get_or_init(|| {
        PARAMETERS
            .iter()
            .enumerate()
            .map(|(k, (_, d))| {
                if k == 0 {
                    d.to_string()
                } else {
                    format!("{d}{ZERO}")
                }
            })
            .collect()
    });
    &text[k]
}

/// (name, description) of the read-backs.
pub const EFFECTIVE: [(&str, &str); 7] = [
    ("patient.effective_height", "Body height the model uses"),
    (
        "patient.effective_thigh_length",
        "Thigh length the model uses (hip -> knee)",
    ),
    (
        "patient.effective_leg_length",
        "Leg length the model uses (knee -> ankle)",
    ),
    (
        "patient.effective_hat_length",
        "HAT length the model uses (hip -> shoulder)",
    ),
    (
        "patient.effective_heel_length",
        "Ankle -> heel length the model uses",
    ),
    (
        "patient.effective_toe_length",
        "Ankle -> toe length the model uses",
    ),
    (
        "patient.effective_ankle_height",
        "Ankle height above the sole the model uses",
    ),
];

fn get<M: HasBody>(m: &M, k: usize) -> f64 {
    m.body().values()[k]
}

fn set<M: HasBody>(m: &mut M, k: usize, v: f64) {
    let b = m.body_mut();
    *[
        &mut b.height,
        &mut b.thigh_length,
        &mut b.leg_length,
        &mut b.hat_length,
        &mut b.heel_length,
        &mut b.toe_length,
        &mut b.ankle_height,
    ][k] = v;
}

fn effective<M: HasBody>(m: &M, k: usize) -> f64 {
    let b = m.effective_body();
    [
        b.height,
        b.thigh_length,
        b.leg_length,
        b.hat_length,
        b.heel_length,
        b.toe_length,
        b.ankle_height,
    ][k]
}

/// Adds the first `count` parameters at value references `vr`, `vr + 1`, … and, when
/// `read_back`, their `patient.effective_*` calculated parameters at `vr + 10`, ….
pub fn add<M: HasBody + 'static>(t: &mut TableBuilder<M>, vr: u32, count: usize, read_back: bool) {
    // The table's accessors take an element index: each variable here is its own
    // one-element "array" slot k, so one generic accessor serves all seven.
    macro_rules! each {
        ($k:literal) => {
            if $k < count {
                t.real(
                    C::Parameter,
                    V::Fixed,
                    RealSpec {
                        vr: vr + $k,
                        name: PARAMETERS[$k].0,
                        description: description($k),
                        unit: Some("m"),
                        min: Some(0.0),
                        max: Some(if $k == 0 { MAX_HEIGHT } else { MAX_LENGTH }),
                        get: |m, _| get(m, $k),
                        set: Some(|m, _, v| set(m, $k, v)),
                    },
                    0,
                    None,
                );
            }
        };
    }
    each!(0);
    each!(1);
    each!(2);
    each!(3);
    each!(4);
    each!(5);
    each!(6);
    if !read_back {
        return;
    }
    macro_rules! back {
        ($k:literal) => {
            if $k < count {
                t.real(
                    C::CalculatedParameter,
                    V::Fixed,
                    RealSpec {
                        vr: vr + 10 + $k,
                        name: EFFECTIVE[$k].0,
                        description: EFFECTIVE[$k].1,
                        unit: Some("m"),
                        min: None,
                        max: None,
                        get: |m, _| effective(m, $k),
                        set: None,
                    },
                    0,
                    None,
                );
            }
        };
    }
    back!(0);
    back!(1);
    back!(2);
    back!(3);
    back!(4);
    back!(5);
    back!(6);
}
