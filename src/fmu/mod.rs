//! FMU definitions without C types: variable tables, modelDescription.xml, packaging.
pub mod documentation;
pub mod gait_trial;
pub mod groups;
pub mod kafo_orthosis;
pub mod knee_controller;
pub mod knee_motor;
pub mod load_sharing;
pub mod model_description;
pub mod patient_gait;
pub mod slave;
pub mod state_codec;
pub mod trial_parameter;
pub mod units;
pub mod variables;

use std::path::Path;

use slave::{FmuModel, ModelSlave, Slave};

/// One FMU this binary can instantiate.
/// Creates an instance's model, given its decoded resource directory.
pub type CreateSlave = fn(Option<&Path>) -> Result<Box<dyn Slave>, String>;

pub struct Entry {
    pub model_identifier: &'static str,
    pub guid: fn() -> &'static str,
    pub model_description: fn() -> &'static str,
    /// The FMI 3.0 instantiation token and model description.
    pub token: fn() -> &'static str,
    pub model_description3: fn() -> &'static str,
    pub documentation: fn() -> String,
    pub create: CreateSlave,
}

fn entry<M: FmuModel>() -> Entry {
    Entry {
        model_identifier: M::info().model_identifier,
        guid: || &M::model_description().1,
        model_description: || &M::model_description().0,
        token: || &M::model_description3().1,
        model_description3: || &M::model_description3().0,
        documentation: || {
            documentation::render(
                M::info(),
                M::table(),
                &M::defaults(),
                &M::model_description().1,
                M::text(),
            )
        },
        create: |res| Ok(Box::new(ModelSlave::<M>::new(res)?)),
    }
}

/// Every FMU served by this binary; fmi2Instantiate picks one by GUID,
/// fmi3InstantiateCoSimulation by instantiation token.
pub fn registry() -> Vec<Entry> {
    vec![
        entry::<kafo_orthosis::KafoOrthosis>(),
        entry::<load_sharing::LoadSharing>(),
        entry::<knee_controller::KneeController>(),
        entry::<knee_motor::KneeMotor>(),
        entry::<patient_gait::PatientGait>(),
    ]
}
