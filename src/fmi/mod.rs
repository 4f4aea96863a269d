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

/// The exported `fmi2Instantiate` of a library built on this layer, over its models (the list it
/// selects from by GUID and library name), written once in the library's root:
/// `export_models!(models::ALL);` with a `&'static [&'static ModelInfo]`.
#[macro_export]
macro_rules! export_models {
    ($models:expr) => {
        /// FMI 2.0 `fmi2Instantiate` of this library's models ([`fmi::capi::instantiate`]).
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Instantiate(
            instance_name: ::fmi::fmi2::binding::fmi2String,
            fmu_type: ::fmi::fmi2::binding::fmi2Type,
            guid: ::fmi::fmi2::binding::fmi2String,
            resource_location: ::fmi::fmi2::binding::fmi2String,
            functions: *const ::fmi::fmi2::binding::fmi2CallbackFunctions,
            visible: ::fmi::fmi2::binding::fmi2Boolean,
            logging_on: ::fmi::fmi2::binding::fmi2Boolean,
        ) -> ::fmi::fmi2::binding::fmi2Component {
            $crate::fmi::capi::instantiate($models, instance_name, fmu_type, guid, resource_location, functions, visible, logging_on)
        }
        const _: ::fmi::fmi2::binding::fmi2InstantiateTYPE = Some(fmi2Instantiate);
    };
}
