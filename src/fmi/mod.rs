//! Generic FMI 2.0 co-simulation layer, written once for every model: C API, state machine,
//! logging, value access, FMU-state serialisation, and the XML generated from the variable
//! tables. It knows nothing about cranes.

pub mod capi;
pub mod declare;
pub mod instance;
pub mod model;
pub mod units;
pub mod vars;
pub mod xml;
