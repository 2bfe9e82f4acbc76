//! Physics of the human–orthosis–motor system. No FMI types here.
mod check;
pub mod controller;
pub mod gait;
pub mod human;
pub mod kafo;
pub mod knee_loop;
pub mod mechanics;
pub mod metrics;
pub mod motor;
pub mod muscle;
pub mod passive;
pub mod patient;
pub mod patient_gait;
pub mod sharing;
