//! The physics of the wagon on its track. Plain safe Rust with no knowledge of FMI.
//!
//! Data flows one way: `track`, `profile` -> `contact` -> `creep` -> `wagon` -> `assess`;
//! `simulation` is the facade the FMI adapter drives.
#![forbid(unsafe_code)]

pub mod alignment;
pub mod assess;
pub mod bodies;
pub mod contact;
pub mod creep;
pub mod fra;
pub mod input_files;
pub mod inputs;
pub mod kik_piotrowski;
pub mod modal;
pub mod newmark;
pub mod profile;
pub mod rail_heads;
pub mod simulation;
pub mod suspension;
/// The input-file reader shared by every FMU crate of the workspace (crate `model-files`).
pub use model_files as textfile;
pub mod track;
pub mod track_support;
pub mod vehicle;
pub mod wagon;
