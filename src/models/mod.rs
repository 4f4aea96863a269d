//! The FMUs this crate builds. Each model is one file that declares its variable table and
//! its equations; `ALL` lists them for the C API (selection by GUID) and the packager.

pub mod auger_drive;
pub mod auger_mechanics;
pub mod crane_drive;
pub mod crane_mechanics;
pub mod cylinder_lift;
pub mod pass_through;
pub mod pile_luffing_drive;
pub mod pile_luffing_mechanics;
pub mod slewing_drive;
pub mod slewing_mechanics;
pub mod tlm_port;
pub mod units;

use crate::fmi::model::ModelInfo;

/// Every FMU in this library.
pub static ALL: &[&ModelInfo] = &[
    &auger_mechanics::INFO,
    &auger_drive::INFO,
    &crane_mechanics::INFO,
    &crane_drive::INFO,
    &slewing_mechanics::INFO,
    &slewing_drive::INFO,
    &pile_luffing_mechanics::INFO,
    &pile_luffing_drive::INFO,
    &pass_through::INFO,
    &cylinder_lift::INFO,
];
