//! RailWagon: a nonlinear, three-dimensional 48-DOF railway wagon-on-track model
//! (Durali & Jalili, "Investigation of wagon derailment moving on random rail
//! irregularities using nonlinear 3-dimensional model"), shipped as an FMI 2.0
//! Co-Simulation FMU.
//!
//! `model` is the physics, plain safe Rust that knows nothing of FMI;
//! `fmi2` is the thin adapter that exports the FMI 2.0 CS C API over it;
//! `simd` runs the model's vectorised kernels with the widest vectors the CPU has
//! (runtime dispatch, the same bits on every path).

pub mod fmi2;
pub mod model;
pub mod simd;
