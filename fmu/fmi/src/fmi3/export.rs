//! [`export_fmi3!`](crate::export_fmi3): the unprefixed `fmi3*` symbols of an FMI 3.0
//! Co-Simulation FMU for a model, each calling its function in [`super::functions`], in the
//! crate that builds the shared library (as [`export_fmi2!`](crate::export_fmi2) for FMI 2.0,
//! and for the same reason: see [`crate`]). Every function
//! of the standard's common, Co-Simulation and Model Exchange / Scheduled Execution APIs is
//! exported, so that masters which bind every symbol at load time find them all; those for
//! features the model description does not declare return `fmi3Error` (or null) and log why.

/// Export every FMI 3.0 function for `$model` (an [`FmuModel`](crate::FmuModel)).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        use $crate::fmi3::functions as fmi3_glue;
        use $crate::fmi3::types as fmi3_t;

        type Fmi3Vr = fmi3_t::ValueReference;
        type Fmi3Status = fmi3_t::Status;

        #[no_mangle]
        pub extern "C" fn fmi3GetVersion() -> fmi3_t::FmiString {
            fmi3_glue::get_version()
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetDebugLogging(
            instance: fmi3_t::Instance,
            on: fmi3_t::Boolean,
            n: usize,
            categories: *const fmi3_t::FmiString,
        ) -> Fmi3Status {
            fmi3_glue::set_debug_logging::<$model>(instance, on, n, categories)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            name: fmi3_t::FmiString,
            token: fmi3_t::FmiString,
            resource_path: fmi3_t::FmiString,
            _visible: fmi3_t::Boolean,
            logging_on: fmi3_t::Boolean,
            event_mode_used: fmi3_t::Boolean,
            _early_return_allowed: fmi3_t::Boolean,
            _required: *const Fmi3Vr,
            n_required: usize,
            environment: fmi3_t::InstanceEnvironment,
            log_message: fmi3_t::LogMessageCallback,
            _intermediate_update: fmi3_t::IntermediateUpdateCallback,
        ) -> fmi3_t::Instance {
            fmi3_glue::instantiate_co_simulation::<$model>(
                name,
                token,
                resource_path,
                logging_on,
                event_mode_used,
                n_required,
                environment,
                log_message,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            name: fmi3_t::FmiString,
            _token: fmi3_t::FmiString,
            _resource_path: fmi3_t::FmiString,
            _visible: fmi3_t::Boolean,
            logging_on: fmi3_t::Boolean,
            environment: fmi3_t::InstanceEnvironment,
            log_message: fmi3_t::LogMessageCallback,
        ) -> fmi3_t::Instance {
            fmi3_glue::instantiate_other(
                "fmi3InstantiateModelExchange",
                name,
                logging_on,
                environment,
                log_message,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
            name: fmi3_t::FmiString,
            _token: fmi3_t::FmiString,
            _resource_path: fmi3_t::FmiString,
            _visible: fmi3_t::Boolean,
            logging_on: fmi3_t::Boolean,
            environment: fmi3_t::InstanceEnvironment,
            log_message: fmi3_t::LogMessageCallback,
            _clock_update: fmi3_t::OpaqueCallback,
            _lock_preemption: fmi3_t::OpaqueCallback,
            _unlock_preemption: fmi3_t::OpaqueCallback,
        ) -> fmi3_t::Instance {
            fmi3_glue::instantiate_other(
                "fmi3InstantiateScheduledExecution",
                name,
                logging_on,
                environment,
                log_message,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3_t::Instance) {
            fmi3_glue::free_instance::<$model>(instance)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterInitializationMode(
            instance: fmi3_t::Instance,
            tolerance_defined: fmi3_t::Boolean,
            tolerance: f64,
            start: f64,
            stop_defined: fmi3_t::Boolean,
            stop: f64,
        ) -> Fmi3Status {
            fmi3_glue::enter_initialization_mode::<$model>(
                instance,
                tolerance_defined,
                tolerance,
                start,
                stop_defined,
                stop,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3_t::Instance) -> Fmi3Status {
            fmi3_glue::exit_initialization_mode::<$model>(instance)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3Terminate(instance: fmi3_t::Instance) -> Fmi3Status {
            fmi3_glue::terminate::<$model>(instance)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3Reset(instance: fmi3_t::Instance) -> Fmi3Status {
            fmi3_glue::reset::<$model>(instance)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetFloat64(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut f64,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_float64::<$model>(instance, vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetFloat64(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const f64,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_float64::<$model>(instance, vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetInt32(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut i32,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_int32::<$model>(instance, vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetInt32(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const i32,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_int32::<$model>(instance, vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetBoolean(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut fmi3_t::Boolean,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_boolean::<$model>(instance, vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetBoolean(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const fmi3_t::Boolean,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_boolean::<$model>(instance, vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetFloat32(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut f32,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_none::<$model, f32>(instance, "fmi3GetFloat32", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetFloat32(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const f32,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_none::<$model, f32>(instance, "fmi3SetFloat32", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetInt8(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut i8,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_none::<$model, i8>(instance, "fmi3GetInt8", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetInt8(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const i8,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_none::<$model, i8>(instance, "fmi3SetInt8", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetUInt8(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut u8,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_none::<$model, u8>(instance, "fmi3GetUInt8", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetUInt8(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const u8,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_none::<$model, u8>(instance, "fmi3SetUInt8", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetInt16(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut i16,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_none::<$model, i16>(instance, "fmi3GetInt16", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetInt16(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const i16,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_none::<$model, i16>(instance, "fmi3SetInt16", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetUInt16(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut u16,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_none::<$model, u16>(instance, "fmi3GetUInt16", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetUInt16(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const u16,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_none::<$model, u16>(instance, "fmi3SetUInt16", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetUInt32(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut u32,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_none::<$model, u32>(instance, "fmi3GetUInt32", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetUInt32(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const u32,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_none::<$model, u32>(instance, "fmi3SetUInt32", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetInt64(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut i64,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_none::<$model, i64>(instance, "fmi3GetInt64", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetInt64(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const i64,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_none::<$model, i64>(instance, "fmi3SetInt64", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetUInt64(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut u64,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_none::<$model, u64>(instance, "fmi3GetUInt64", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetUInt64(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const u64,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_none::<$model, u64>(instance, "fmi3SetUInt64", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetString(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *mut fmi3_t::FmiString,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_none::<$model, fmi3_t::FmiString>(instance, "fmi3GetString", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetString(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            values: *const fmi3_t::FmiString,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_none::<$model, fmi3_t::FmiString>(instance, "fmi3SetString", vr, nvr, values, n_values)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetBinary(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            _value_sizes: *mut usize,
            values: *mut fmi3_t::Binary,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::get_none::<$model, fmi3_t::Binary>(
                instance,
                "fmi3GetBinary",
                vr,
                nvr,
                values,
                n_values,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetBinary(
            instance: fmi3_t::Instance,
            vr: *const Fmi3Vr,
            nvr: usize,
            _value_sizes: *const usize,
            values: *const fmi3_t::Binary,
            n_values: usize,
        ) -> Fmi3Status {
            fmi3_glue::set_none::<$model, fmi3_t::Binary>(
                instance,
                "fmi3SetBinary",
                vr,
                nvr,
                values,
                n_values,
            )
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetClock(
            instance: fmi3_t::Instance,
            _vr: *const Fmi3Vr,
            _nvr: usize,
            _values: *mut fmi3_t::Clock,
        ) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetClock", "no clocks")
        }
        #[no_mangle]
        pub extern "C" fn fmi3SetClock(
            instance: fmi3_t::Instance,
            _vr: *const Fmi3Vr,
            _nvr: usize,
            _values: *const fmi3_t::Clock,
        ) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3SetClock", "no clocks")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetFMUState(
            instance: fmi3_t::Instance,
            state: *mut fmi3_t::FmuState,
        ) -> Fmi3Status {
            fmi3_glue::get_fmu_state::<$model>(instance, state)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetFMUState(
            instance: fmi3_t::Instance,
            state: fmi3_t::FmuState,
        ) -> Fmi3Status {
            fmi3_glue::set_fmu_state::<$model>(instance, state)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3FreeFMUState(
            instance: fmi3_t::Instance,
            state: *mut fmi3_t::FmuState,
        ) -> Fmi3Status {
            fmi3_glue::free_fmu_state::<$model>(instance, state)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
            instance: fmi3_t::Instance,
            state: fmi3_t::FmuState,
            size: *mut usize,
        ) -> Fmi3Status {
            fmi3_glue::serialized_fmu_state_size::<$model>(instance, state, size)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SerializeFMUState(
            instance: fmi3_t::Instance,
            state: fmi3_t::FmuState,
            bytes: *mut fmi3_t::Byte,
            size: usize,
        ) -> Fmi3Status {
            fmi3_glue::serialize_fmu_state::<$model>(instance, state, bytes, size)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3DeserializeFMUState(
            instance: fmi3_t::Instance,
            bytes: *const fmi3_t::Byte,
            size: usize,
            state: *mut fmi3_t::FmuState,
        ) -> Fmi3Status {
            fmi3_glue::deserialize_fmu_state::<$model>(instance, bytes, size, state)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3DoStep(
            instance: fmi3_t::Instance,
            time: f64,
            step: f64,
            no_set_prior: fmi3_t::Boolean,
            event_handling_needed: *mut fmi3_t::Boolean,
            terminate_simulation: *mut fmi3_t::Boolean,
            early_return: *mut fmi3_t::Boolean,
            last_successful_time: *mut f64,
        ) -> Fmi3Status {
            fmi3_glue::do_step::<$model>(
                instance,
                time,
                step,
                no_set_prior,
                event_handling_needed,
                terminate_simulation,
                early_return,
                last_successful_time,
            )
        }
        #[no_mangle]
        pub extern "C" fn fmi3EnterEventMode(instance: fmi3_t::Instance) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3EnterEventMode", "hasEventMode=\"false\"")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetNumberOfVariableDependencies(instance: fmi3_t::Instance, _0: Fmi3Vr, _1: *mut usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetNumberOfVariableDependencies", "no dependency information beyond the model structure")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetVariableDependencies(instance: fmi3_t::Instance, _0: Fmi3Vr, _1: *mut usize, _2: *mut Fmi3Vr, _3: *mut usize, _4: *mut fmi3_t::Enum, _5: usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetVariableDependencies", "no dependency information beyond the model structure")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetDirectionalDerivative(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *const Fmi3Vr, _3: usize, _4: *const f64, _5: usize, _6: *mut f64, _7: usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetDirectionalDerivative", "providesDirectionalDerivatives=\"false\"")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetAdjointDerivative(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *const Fmi3Vr, _3: usize, _4: *const f64, _5: usize, _6: *mut f64, _7: usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetAdjointDerivative", "providesAdjointDerivatives=\"false\"")
        }
        #[no_mangle]
        pub extern "C" fn fmi3EnterConfigurationMode(instance: fmi3_t::Instance) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3EnterConfigurationMode", "no structural parameters")
        }
        #[no_mangle]
        pub extern "C" fn fmi3ExitConfigurationMode(instance: fmi3_t::Instance) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3ExitConfigurationMode", "no structural parameters")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetIntervalDecimal(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *mut f64, _3: *mut fmi3_t::Enum) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetIntervalDecimal", "no clocks")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetIntervalFraction(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *mut u64, _3: *mut u64, _4: *mut fmi3_t::Enum) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetIntervalFraction", "no clocks")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetShiftDecimal(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *mut f64) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetShiftDecimal", "no clocks")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetShiftFraction(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *mut u64, _3: *mut u64) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetShiftFraction", "no clocks")
        }
        #[no_mangle]
        pub extern "C" fn fmi3SetIntervalDecimal(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *const f64) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3SetIntervalDecimal", "no clocks")
        }
        #[no_mangle]
        pub extern "C" fn fmi3SetIntervalFraction(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *const u64, _3: *const u64) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3SetIntervalFraction", "no clocks")
        }
        #[no_mangle]
        pub extern "C" fn fmi3SetShiftDecimal(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *const f64) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3SetShiftDecimal", "no clocks")
        }
        #[no_mangle]
        pub extern "C" fn fmi3SetShiftFraction(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *const u64, _3: *const u64) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3SetShiftFraction", "no clocks")
        }
        #[no_mangle]
        pub extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3_t::Instance) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3EvaluateDiscreteStates", "hasEventMode=\"false\"")
        }
        #[no_mangle]
        pub extern "C" fn fmi3UpdateDiscreteStates(instance: fmi3_t::Instance, _0: *mut fmi3_t::Boolean, _1: *mut fmi3_t::Boolean, _2: *mut fmi3_t::Boolean, _3: *mut fmi3_t::Boolean, _4: *mut fmi3_t::Boolean, _5: *mut f64) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3UpdateDiscreteStates", "hasEventMode=\"false\"")
        }
        #[no_mangle]
        pub extern "C" fn fmi3EnterStepMode(instance: fmi3_t::Instance) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3EnterStepMode", "hasEventMode=\"false\": the instance is in Step Mode after fmi3ExitInitializationMode")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetOutputDerivatives(instance: fmi3_t::Instance, _0: *const Fmi3Vr, _1: usize, _2: *const i32, _3: *mut f64, _4: usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetOutputDerivatives", "maxOutputDerivativeOrder=\"0\"")
        }
        #[no_mangle]
        pub extern "C" fn fmi3ActivateModelPartition(instance: fmi3_t::Instance, _0: Fmi3Vr, _1: f64) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3ActivateModelPartition", "Co-Simulation only")
        }
        #[no_mangle]
        pub extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3_t::Instance) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3EnterContinuousTimeMode", "Co-Simulation only")
        }
        #[no_mangle]
        pub extern "C" fn fmi3CompletedIntegratorStep(instance: fmi3_t::Instance, _0: fmi3_t::Boolean, _1: *mut fmi3_t::Boolean, _2: *mut fmi3_t::Boolean) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3CompletedIntegratorStep", "Co-Simulation only")
        }
        #[no_mangle]
        pub extern "C" fn fmi3SetTime(instance: fmi3_t::Instance, _0: f64) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3SetTime", "Co-Simulation only")
        }
        #[no_mangle]
        pub extern "C" fn fmi3SetContinuousStates(instance: fmi3_t::Instance, _0: *const f64, _1: usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3SetContinuousStates", "Co-Simulation only")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetContinuousStateDerivatives(instance: fmi3_t::Instance, _0: *mut f64, _1: usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetContinuousStateDerivatives", "Co-Simulation only")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetEventIndicators(instance: fmi3_t::Instance, _0: *mut f64, _1: usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetEventIndicators", "Co-Simulation only")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetContinuousStates(instance: fmi3_t::Instance, _0: *mut f64, _1: usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetContinuousStates", "Co-Simulation only")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetNominalsOfContinuousStates(instance: fmi3_t::Instance, _0: *mut f64, _1: usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetNominalsOfContinuousStates", "Co-Simulation only")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetNumberOfEventIndicators(instance: fmi3_t::Instance, _0: *mut usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetNumberOfEventIndicators", "Co-Simulation only")
        }
        #[no_mangle]
        pub extern "C" fn fmi3GetNumberOfContinuousStates(instance: fmi3_t::Instance, _0: *mut usize) -> Fmi3Status {
            fmi3_glue::unsupported::<$model>(instance, "fmi3GetNumberOfContinuousStates", "Co-Simulation only")
        }
    };
}
