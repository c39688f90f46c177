//! The version, instantiation, lifecycle and stepping functions of [`export_fmu!`](crate::export_fmu), for one model.

/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_export_lifecycle {
    () => {
        /// fmi3GetVersion: "3.0".
        #[no_mangle]
        pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
            api::get_version()
        }

        $crate::__fmi3_forward! {
            /// fmi3SetDebugLogging.
            fn fmi3SetDebugLogging(
                instance: fmi3Instance,
                logging_on: fmi3Boolean,
                n_categories: usize,
                categories: *const fmi3String,
            ) -> fmi3Status => set_debug_logging;

            /// fmi3InstantiateCoSimulation.
            fn fmi3InstantiateCoSimulation(
                instance_name: fmi3String,
                token: fmi3String,
                resource_path: fmi3String,
                visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                event_mode_used: fmi3Boolean,
                early_return_allowed: fmi3Boolean,
                required: *const fmi3ValueReference,
                n_required: usize,
                instance_environment: fmi3InstanceEnvironment,
                log_message: fmi3LogMessageCallback,
                intermediate_update: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance => instantiate_co_simulation;

            /// fmi3FreeInstance.
            fn fmi3FreeInstance(instance: fmi3Instance) => free_instance;

            /// fmi3EnterInitializationMode.
            fn fmi3EnterInitializationMode(
                instance: fmi3Instance,
                tolerance_defined: fmi3Boolean,
                tolerance: f64,
                start_time: f64,
                stop_time_defined: fmi3Boolean,
                stop_time: f64,
            ) -> fmi3Status => enter_initialization_mode;

            /// fmi3ExitInitializationMode.
            fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status => exit_initialization_mode;
            /// fmi3Terminate.
            fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status => terminate;
            /// fmi3Reset.
            fn fmi3Reset(instance: fmi3Instance) -> fmi3Status => reset;
            /// fmi3EnterConfigurationMode.
            fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status => enter_configuration_mode;
            /// fmi3ExitConfigurationMode.
            fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status => exit_configuration_mode;

            /// fmi3DoStep.
            fn fmi3DoStep(
                instance: fmi3Instance,
                current_communication_point: f64,
                communication_step_size: f64,
                no_set_fmu_state_prior: fmi3Boolean,
                event_handling_needed: *mut fmi3Boolean,
                terminate_simulation: *mut fmi3Boolean,
                early_return: *mut fmi3Boolean,
                last_successful_time: *mut f64,
            ) -> fmi3Status => do_step;
        }

        $crate::__fmi3_instantiate_other! {
            fmi3InstantiateModelExchange();
            fmi3InstantiateScheduledExecution(
                _clock_update: fmi3ClockUpdateCallback,
                _lock: fmi3LockPreemptionCallback,
                _unlock: fmi3UnlockPreemptionCallback,
            );
        }
    };
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution: NULL (Co-Simulation only),
/// with the reason logged under the function's name. Both begin with the same seven parameters,
/// so a row lists only the ones after `logMessage`.
/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_instantiate_other {
    ($($name:ident($($arg:ident: $t:ty),* $(,)?);)*) => {
        $crate::__fmi3_extern! {$(
            #[doc = concat!(stringify!($name), ": NULL (Co-Simulation only), with the reason logged.")]
            fn $name(
                instance_name: fmi3String,
                _token: fmi3String,
                _resource_path: fmi3String,
                _visible: fmi3Boolean,
                _logging_on: fmi3Boolean,
                instance_environment: fmi3InstanceEnvironment,
                log_message: fmi3LogMessageCallback,
                $($arg: $t),*
            ) -> fmi3Instance = api::instantiate_other(
                stringify!($name),
                instance_name,
                instance_environment,
                log_message,
            );
        )*}
    };
}
