//! Crane-dynamics FMUs: FMI 2.0 co-simulation units of hydraulically driven cranes, with the
//! mechanics and the hydraulic drive as separate FMUs coupled by cylinder force and piston
//! velocity. See README.md.

pub mod alloc_count;
pub mod components;
pub mod fmi;
pub mod master;
pub mod models;
pub mod package;
pub mod reference;
pub mod solver;
pub mod ssp;
pub mod portable_math;
pub mod dual;

// fmi2Instantiate over the FMUs of this library (the generic FMI layer names no model).
export_models!(models::ALL);
