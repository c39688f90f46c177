//! [`fmi2_export!`](crate::fmi2_export): the 34 `#[no_mangle] extern "C"` functions of FMI 2.0
//! Co-Simulation (25 common, 9 co-simulation) for one model, each a one-line call into
//! [`super::api`]. A cdylib invokes it once, for its model.

/// Exports the FMI 2.0 Co-Simulation functions for the model type `$model` (an
/// [`FmuModel`](crate::fmi2::FmuModel)). Invoke it once per shared library.
///
/// `fmi2_export!(unexported Model)` defines the same 34 functions without `#[no_mangle]`: callable
/// from Rust (tests, benches) under their FMI names, but not C symbols of the library, so that
/// another cdylib linking this rlib can export its own model under the same names (rotor/).
#[macro_export]
macro_rules! fmi2_export {
    (unexported $model:ty) => {
        $crate::fmi2_export!(@all [] $model);
    };
    ($model:ty) => {
        $crate::fmi2_export!(@all [no_mangle] $model);
    };
    (@all [$($symbol:ident)?] $model:ty) => {
        /// fmi2GetTypesPlatform: "default".
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::fmi2::api::get_types_platform()
        }

        /// fmi2GetVersion: "2.0".
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi2::api::get_version()
        }

        /// fmi2SetDebugLogging.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::fmi2::types::fmi2Component,
            logging_on: $crate::fmi2::types::fmi2Boolean,
            n_categories: usize,
            categories: *const $crate::fmi2::types::fmi2String,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::set_debug_logging::<$model>(c, logging_on, n_categories, categories) }
        }

        /// fmi2Instantiate.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2Instantiate(
            instance_name: $crate::fmi2::types::fmi2String,
            fmu_type: ::std::ffi::c_int,
            fmu_guid: $crate::fmi2::types::fmi2String,
            fmu_resource_location: $crate::fmi2::types::fmi2String,
            functions: *const $crate::fmi2::types::fmi2CallbackFunctions,
            visible: $crate::fmi2::types::fmi2Boolean,
            logging_on: $crate::fmi2::types::fmi2Boolean,
        ) -> $crate::fmi2::types::fmi2Component {
            unsafe {
                $crate::fmi2::api::instantiate::<$model>(
                    instance_name,
                    fmu_type,
                    fmu_guid,
                    fmu_resource_location,
                    functions,
                    visible,
                    logging_on,
                )
            }
        }

        /// fmi2FreeInstance.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::fmi2::types::fmi2Component) {
            unsafe { $crate::fmi2::api::free_instance::<$model>(c) }
        }

        /// fmi2SetupExperiment.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::fmi2::types::fmi2Component,
            tolerance_defined: $crate::fmi2::types::fmi2Boolean,
            tolerance: f64,
            start_time: f64,
            stop_time_defined: $crate::fmi2::types::fmi2Boolean,
            stop_time: f64,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe {
                $crate::fmi2::api::setup_experiment::<$model>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }
        }

        /// fmi2EnterInitializationMode.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::fmi2::types::fmi2Component,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::enter_initialization_mode::<$model>(c) }
        }

        /// fmi2ExitInitializationMode.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::fmi2::types::fmi2Component,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::exit_initialization_mode::<$model>(c) }
        }

        /// fmi2Terminate.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::fmi2::types::fmi2Component,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::terminate::<$model>(c) }
        }

        /// fmi2Reset.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::fmi2::types::fmi2Component,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::reset::<$model>(c) }
        }

        $crate::fmi2_export!(@get [$($symbol)?] $model, fmi2GetReal, get_real, f64);
        $crate::fmi2_export!(@get [$($symbol)?] $model, fmi2GetInteger, get_integer, $crate::fmi2::types::fmi2Integer);
        $crate::fmi2_export!(@get [$($symbol)?] $model, fmi2GetBoolean, get_boolean, $crate::fmi2::types::fmi2Boolean);
        $crate::fmi2_export!(@get [$($symbol)?] $model, fmi2GetString, get_string, $crate::fmi2::types::fmi2String);
        $crate::fmi2_export!(@set [$($symbol)?] $model, fmi2SetReal, set_real, f64);
        $crate::fmi2_export!(@set [$($symbol)?] $model, fmi2SetInteger, set_integer, $crate::fmi2::types::fmi2Integer);
        $crate::fmi2_export!(@set [$($symbol)?] $model, fmi2SetBoolean, set_boolean, $crate::fmi2::types::fmi2Boolean);
        $crate::fmi2_export!(@set [$($symbol)?] $model, fmi2SetString, set_string, $crate::fmi2::types::fmi2String);

        /// fmi2GetFMUstate.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::fmi2::types::fmi2Component,
            state: *mut $crate::fmi2::types::fmi2FMUstate,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::get_fmu_state::<$model>(c, state) }
        }

        /// fmi2SetFMUstate.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::fmi2::types::fmi2Component,
            state: $crate::fmi2::types::fmi2FMUstate,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::set_fmu_state::<$model>(c, state) }
        }

        /// fmi2FreeFMUstate.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::fmi2::types::fmi2Component,
            state: *mut $crate::fmi2::types::fmi2FMUstate,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::free_fmu_state::<$model>(c, state) }
        }

        /// fmi2SerializedFMUstateSize.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::fmi2::types::fmi2Component,
            state: $crate::fmi2::types::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::serialized_fmu_state_size::<$model>(c, state, size) }
        }

        /// fmi2SerializeFMUstate.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::fmi2::types::fmi2Component,
            state: $crate::fmi2::types::fmi2FMUstate,
            serialized_state: *mut $crate::fmi2::types::fmi2Byte,
            size: usize,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::serialize_fmu_state::<$model>(c, state, serialized_state, size) }
        }

        /// fmi2DeSerializeFMUstate.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::fmi2::types::fmi2Component,
            serialized_state: *const $crate::fmi2::types::fmi2Byte,
            size: usize,
            state: *mut $crate::fmi2::types::fmi2FMUstate,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::de_serialize_fmu_state::<$model>(c, serialized_state, size, state) }
        }

        /// fmi2GetDirectionalDerivative: not provided, fmi2Error.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::fmi2::types::fmi2Component,
            _v_unknown_ref: *const $crate::fmi2::types::fmi2ValueReference,
            _n_unknown: usize,
            _v_known_ref: *const $crate::fmi2::types::fmi2ValueReference,
            _n_known: usize,
            _dv_known: *const f64,
            _dv_unknown: *mut f64,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::get_directional_derivative::<$model>(c) }
        }

        /// fmi2SetRealInputDerivatives: not provided, fmi2Error.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::fmi2::types::fmi2Component,
            _vr: *const $crate::fmi2::types::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::fmi2::types::fmi2Integer,
            _value: *const f64,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::set_real_input_derivatives::<$model>(c) }
        }

        /// fmi2GetRealOutputDerivatives: not provided, fmi2Error.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::fmi2::types::fmi2Component,
            _vr: *const $crate::fmi2::types::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::fmi2::types::fmi2Integer,
            _value: *mut f64,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::get_real_output_derivatives::<$model>(c) }
        }

        /// fmi2DoStep.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::fmi2::types::fmi2Component,
            current_communication_point: f64,
            communication_step_size: f64,
            no_set_fmu_state_prior_to_current_point: $crate::fmi2::types::fmi2Boolean,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe {
                $crate::fmi2::api::do_step::<$model>(
                    c,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior_to_current_point,
                )
            }
        }

        /// fmi2CancelStep: there is never a step to cancel, fmi2Error.
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::fmi2::types::fmi2Component,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::cancel_step::<$model>(c) }
        }

        $crate::fmi2_export!(@status [$($symbol)?] $model, fmi2GetStatus, get_status, $crate::fmi2::types::fmi2Status);
        $crate::fmi2_export!(@status [$($symbol)?] $model, fmi2GetRealStatus, get_real_status, f64);
        $crate::fmi2_export!(@status [$($symbol)?] $model, fmi2GetIntegerStatus, get_integer_status, $crate::fmi2::types::fmi2Integer);
        $crate::fmi2_export!(@status [$($symbol)?] $model, fmi2GetBooleanStatus, get_boolean_status, $crate::fmi2::types::fmi2Boolean);
        $crate::fmi2_export!(@status [$($symbol)?] $model, fmi2GetStringStatus, get_string_status, $crate::fmi2::types::fmi2String);
    };

    (@get [$($symbol:ident)?] $model:ty, $name:ident, $api:ident, $t:ty) => {
        #[doc = concat!(stringify!($name), ".")]
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn $name(
            c: $crate::fmi2::types::fmi2Component,
            vr: *const $crate::fmi2::types::fmi2ValueReference,
            nvr: usize,
            value: *mut $t,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::$api::<$model>(c, vr, nvr, value) }
        }
    };

    (@set [$($symbol:ident)?] $model:ty, $name:ident, $api:ident, $t:ty) => {
        #[doc = concat!(stringify!($name), ".")]
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn $name(
            c: $crate::fmi2::types::fmi2Component,
            vr: *const $crate::fmi2::types::fmi2ValueReference,
            nvr: usize,
            value: *const $t,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::$api::<$model>(c, vr, nvr, value) }
        }
    };

    (@status [$($symbol:ident)?] $model:ty, $name:ident, $api:ident, $t:ty) => {
        #[doc = concat!(stringify!($name), ".")]
        ///
        /// # Safety
        /// As the FMI 2.0 standard requires of the host (see `bearing::fmi2::api`).
        $(#[$symbol])?
        #[allow(non_snake_case)] // the FMI names, also when not exported
        pub unsafe extern "C" fn $name(
            c: $crate::fmi2::types::fmi2Component,
            s: ::std::ffi::c_int,
            value: *mut $t,
        ) -> $crate::fmi2::types::fmi2Status {
            unsafe { $crate::fmi2::api::$api::<$model>(c, s, value) }
        }
    };
}
