//! The functions this FMU does not provide (Event Mode, clocks, Model Exchange, derivatives,
//! Scheduled Execution) of [`export_fmu!`](crate::export_fmu), for one model.

/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_export_unavailable {
    () => {
        $crate::__fmi3_not_available! {
            /// fmi3EnterEventMode: refused (hasEventMode = false).
            fn fmi3EnterEventMode() = EnterEventMode;
            /// fmi3GetClock: this FMU has no clocks.
            fn fmi3GetClock(_vr: *const fmi3ValueReference, _nvr: usize, _values: *mut fmi3Clock)
                = GetClock;
            /// fmi3SetClock: this FMU has no clocks.
            fn fmi3SetClock(_vr: *const fmi3ValueReference, _nvr: usize, _values: *const fmi3Clock)
                = SetClock;
            /// fmi3EvaluateDiscreteStates: refused (no Event Mode).
            fn fmi3EvaluateDiscreteStates() = EvaluateDiscreteStates;
            /// fmi3UpdateDiscreteStates: refused (no Event Mode).
            fn fmi3UpdateDiscreteStates(
                _discrete_states_need_update: *mut fmi3Boolean,
                _terminate_simulation: *mut fmi3Boolean,
                _nominals_changed: *mut fmi3Boolean,
                _values_changed: *mut fmi3Boolean,
                _next_event_time_defined: *mut fmi3Boolean,
                _next_event_time: *mut f64,
            ) = UpdateDiscreteStates;
            /// fmi3EnterStepMode: refused (Step Mode follows fmi3ExitInitializationMode directly,
            /// without Event Mode).
            fn fmi3EnterStepMode() = EnterStepMode;
            /// fmi3ActivateModelPartition: Scheduled Execution, which this FMU does not implement.
            fn fmi3ActivateModelPartition(_clock_reference: fmi3ValueReference, _activation_time: f64)
                = ActivateModelPartition;
        }

        // The clock intervals and shifts: after the instance, the clocks' value references.
        $crate::__fmi3_not_available! {
            ClockTiming(_vr: *const fmi3ValueReference, _nvr: usize), "this FMU has no clocks";
            fmi3GetIntervalDecimal(_intervals: *mut f64, _qualifiers: *mut fmi3IntervalQualifier);
            fmi3GetIntervalFraction(
                _counters: *mut u64,
                _resolutions: *mut u64,
                _qualifiers: *mut fmi3IntervalQualifier,
            );
            fmi3GetShiftDecimal(_shifts: *mut f64);
            fmi3GetShiftFraction(_counters: *mut u64, _resolutions: *mut u64);
            fmi3SetIntervalDecimal(_intervals: *const f64);
            fmi3SetIntervalFraction(_counters: *const u64, _resolutions: *const u64);
            fmi3SetShiftDecimal(_shifts: *const f64);
            fmi3SetShiftFraction(_counters: *const u64, _resolutions: *const u64);
        }

        $crate::__fmi3_not_available! {
            ModelExchange(), "Model Exchange, which this FMU does not implement";
            fmi3EnterContinuousTimeMode();
            fmi3CompletedIntegratorStep(
                _no_set_prior: fmi3Boolean,
                _enter_event_mode: *mut fmi3Boolean,
                _terminate_simulation: *mut fmi3Boolean,
            );
            fmi3SetTime(_time: f64);
            fmi3SetContinuousStates(_states: *const f64, _n: usize);
            fmi3GetContinuousStateDerivatives(_derivatives: *mut f64, _n: usize);
            fmi3GetEventIndicators(_indicators: *mut f64, _n: usize);
            fmi3GetContinuousStates(_states: *mut f64, _n: usize);
            fmi3GetNominalsOfContinuousStates(_nominals: *mut f64, _n: usize);
            fmi3GetNumberOfEventIndicators(_n: *mut usize);
            fmi3GetNumberOfContinuousStates(_n: *mut usize);
        }

        $crate::__fmi3_no_derivatives! {
            fmi3GetDirectionalDerivative: GetDirectionalDerivative,
                "directional derivatives (providesDirectionalDerivatives = false)";
            fmi3GetAdjointDerivative: GetAdjointDerivative,
                "adjoint derivatives (providesAdjointDerivatives = false)";
        }

        $crate::__fmi3_extern! {
            /// fmi3GetOutputDerivatives: not provided (maxOutputDerivativeOrder = 0).
            fn fmi3GetOutputDerivatives(
                instance: fmi3Instance,
                _vr: *const fmi3ValueReference,
                _nvr: usize,
                _orders: *const i32,
                _values: *mut f64,
                _n_values: usize,
            ) -> fmi3Status = api::unsupported::<M>(
                instance,
                Call::GetOutputDerivatives,
                "output derivatives (maxOutputDerivativeOrder = 0)",
            );
        }
    };
}

/// Functions that refuse in every state, through the state machine
/// ([`not_available`](crate::api::not_available)): whatever their C parameters, each takes the
/// instance first and passes only it and its [`Call`](crate::machine::Call) on, so a row is its
/// parameters after the instance. Either each row names its call, `fn name(parameters) = Call;`,
/// or a group shares one call that carries the function's name (Model Exchange, the clock timing
/// functions): `Call(parameters every row begins with), "why";` and then `name(parameters);`.
/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_not_available {
    ($($(#[$doc:meta])* fn $name:ident($($arg:ident: $t:ty),* $(,)?) = $call:ident;)*) => {
        $crate::__fmi3_extern! {$(
            $(#[$doc])*
            fn $name(instance: fmi3Instance, $($arg: $t),*) -> fmi3Status
                = api::not_available::<M>(instance, Call::$call);
        )*}
    };
    ($call:ident $first:tt, $why:literal; $($name:ident($($arg:ident: $t:ty),* $(,)?);)*) => {
        $($crate::__fmi3_not_available!(@named $call $first $why $name($($arg: $t),*));)*
    };
    (@named $call:ident ($($first:ident: $first_t:ty),*) $why:literal $name:ident($($arg:ident: $t:ty),*)) => {
        $crate::__fmi3_extern! {
            #[doc = concat!(stringify!($name), ": ", $why, ".")]
            fn $name(instance: fmi3Instance, $($first: $first_t,)* $($arg: $t),*) -> fmi3Status
                = api::not_available::<M>(instance, Call::$call(stringify!($name)));
        }
    };
}

/// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative: one signature (unknowns, knowns,
/// seed, sensitivity), refused with the capability flag that is false
/// ([`unsupported`](crate::api::unsupported)).
/// Part of [`export_fmu!`](crate::export_fmu); not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_derivatives {
    ($($name:ident: $call:ident, $what:literal;)*) => {
        $crate::__fmi3_extern! {$(
            #[doc = concat!(stringify!($name), ": not provided.")]
            fn $name(
                instance: fmi3Instance,
                _unknowns: *const fmi3ValueReference,
                _n_unknowns: usize,
                _knowns: *const fmi3ValueReference,
                _n_knowns: usize,
                _seed: *const f64,
                _n_seed: usize,
                _sensitivity: *mut f64,
                _n_sensitivity: usize,
            ) -> fmi3Status = api::unsupported::<M>(instance, Call::$call, $what);
        )*}
    };
}
