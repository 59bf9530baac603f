//! [`export_fmi2!`](crate::export_fmi2): the unprefixed `fmi2*` symbols of an FMI 2.0
//! Co-Simulation FMU for a model, each calling its function in [`super::functions`], in the
//! crate that builds the shared library (see [`crate`] for why a macro).

/// Export every FMI 2.0 Co-Simulation function for `$model` (an [`FmuModel`]).
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        use $crate::fmi2::functions as fmi2_glue;
        use $crate::fmi2::types as fmi2_t;

        #[no_mangle]
        pub extern "C" fn fmi2GetTypesPlatform() -> fmi2_t::FmiString {
            fmi2_glue::get_types_platform()
        }
        #[no_mangle]
        pub extern "C" fn fmi2GetVersion() -> fmi2_t::FmiString {
            fmi2_glue::get_version()
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: fmi2_t::Component,
            on: fmi2_t::Boolean,
            n: usize,
            categories: *const fmi2_t::FmiString,
        ) -> fmi2_t::Status {
            fmi2_glue::set_debug_logging::<$model>(c, on, n, categories)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Instantiate(
            name: fmi2_t::FmiString,
            fmu_type: std::ffi::c_int,
            guid: fmi2_t::FmiString,
            resources: fmi2_t::FmiString,
            functions: *const fmi2_t::CallbackFunctions,
            visible: fmi2_t::Boolean,
            logging_on: fmi2_t::Boolean,
        ) -> fmi2_t::Component {
            fmi2_glue::instantiate::<$model>(
                name, fmu_type, guid, resources, functions, visible, logging_on,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2_t::Component) {
            fmi2_glue::free_instance::<$model>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: fmi2_t::Component,
            tolerance_defined: fmi2_t::Boolean,
            tolerance: f64,
            start: f64,
            stop_defined: fmi2_t::Boolean,
            stop: f64,
        ) -> fmi2_t::Status {
            fmi2_glue::setup_experiment::<$model>(
                c,
                tolerance_defined,
                tolerance,
                start,
                stop_defined,
                stop,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: fmi2_t::Component,
        ) -> fmi2_t::Status {
            fmi2_glue::enter_initialization_mode::<$model>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: fmi2_t::Component,
        ) -> fmi2_t::Status {
            fmi2_glue::exit_initialization_mode::<$model>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Terminate(c: fmi2_t::Component) -> fmi2_t::Status {
            fmi2_glue::terminate::<$model>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Reset(c: fmi2_t::Component) -> fmi2_t::Status {
            fmi2_glue::reset::<$model>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetReal(
            c: fmi2_t::Component,
            vr: *const fmi2_t::ValueReference,
            n: usize,
            v: *mut f64,
        ) -> fmi2_t::Status {
            fmi2_glue::get_real::<$model>(c, vr, n, v)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: fmi2_t::Component,
            vr: *const fmi2_t::ValueReference,
            n: usize,
            v: *mut fmi2_t::Integer,
        ) -> fmi2_t::Status {
            fmi2_glue::get_integer::<$model>(c, vr, n, v)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: fmi2_t::Component,
            vr: *const fmi2_t::ValueReference,
            n: usize,
            v: *mut fmi2_t::Boolean,
        ) -> fmi2_t::Status {
            fmi2_glue::get_boolean::<$model>(c, vr, n, v)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetString(
            c: fmi2_t::Component,
            vr: *const fmi2_t::ValueReference,
            n: usize,
            v: *mut fmi2_t::FmiString,
        ) -> fmi2_t::Status {
            fmi2_glue::get_string::<$model>(c, vr, n, v)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetReal(
            c: fmi2_t::Component,
            vr: *const fmi2_t::ValueReference,
            n: usize,
            v: *const f64,
        ) -> fmi2_t::Status {
            fmi2_glue::set_real::<$model>(c, vr, n, v)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: fmi2_t::Component,
            vr: *const fmi2_t::ValueReference,
            n: usize,
            v: *const fmi2_t::Integer,
        ) -> fmi2_t::Status {
            fmi2_glue::set_integer::<$model>(c, vr, n, v)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: fmi2_t::Component,
            vr: *const fmi2_t::ValueReference,
            n: usize,
            v: *const fmi2_t::Boolean,
        ) -> fmi2_t::Status {
            fmi2_glue::set_boolean::<$model>(c, vr, n, v)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetString(
            c: fmi2_t::Component,
            vr: *const fmi2_t::ValueReference,
            n: usize,
            v: *const fmi2_t::FmiString,
        ) -> fmi2_t::Status {
            fmi2_glue::set_string::<$model>(c, vr, n, v)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: fmi2_t::Component,
            s: *mut fmi2_t::FmuStatePtr,
        ) -> fmi2_t::Status {
            fmi2_glue::get_fmu_state::<$model>(c, s)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: fmi2_t::Component,
            s: fmi2_t::FmuStatePtr,
        ) -> fmi2_t::Status {
            fmi2_glue::set_fmu_state::<$model>(c, s)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: fmi2_t::Component,
            s: *mut fmi2_t::FmuStatePtr,
        ) -> fmi2_t::Status {
            fmi2_glue::free_fmu_state::<$model>(c, s)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: fmi2_t::Component,
            s: fmi2_t::FmuStatePtr,
            size: *mut usize,
        ) -> fmi2_t::Status {
            fmi2_glue::serialized_fmu_state_size::<$model>(c, s, size)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: fmi2_t::Component,
            s: fmi2_t::FmuStatePtr,
            bytes: *mut fmi2_t::Byte,
            size: usize,
        ) -> fmi2_t::Status {
            fmi2_glue::serialize_fmu_state::<$model>(c, s, bytes, size)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: fmi2_t::Component,
            bytes: *const fmi2_t::Byte,
            size: usize,
            s: *mut fmi2_t::FmuStatePtr,
        ) -> fmi2_t::Status {
            fmi2_glue::deserialize_fmu_state::<$model>(c, bytes, size, s)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: fmi2_t::Component,
            _unknown: *const fmi2_t::ValueReference,
            _n_unknown: usize,
            _known: *const fmi2_t::ValueReference,
            _n_known: usize,
            _dv_known: *const f64,
            _dv_unknown: *mut f64,
        ) -> fmi2_t::Status {
            fmi2_glue::get_directional_derivative::<$model>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: fmi2_t::Component,
            _vr: *const fmi2_t::ValueReference,
            _n: usize,
            _order: *const fmi2_t::Integer,
            _v: *const f64,
        ) -> fmi2_t::Status {
            fmi2_glue::set_real_input_derivatives::<$model>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: fmi2_t::Component,
            _vr: *const fmi2_t::ValueReference,
            _n: usize,
            _order: *const fmi2_t::Integer,
            _v: *mut f64,
        ) -> fmi2_t::Status {
            fmi2_glue::get_real_output_derivatives::<$model>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DoStep(
            c: fmi2_t::Component,
            t: f64,
            h: f64,
            no_set_prior: fmi2_t::Boolean,
        ) -> fmi2_t::Status {
            fmi2_glue::do_step::<$model>(c, t, h, no_set_prior)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2CancelStep(c: fmi2_t::Component) -> fmi2_t::Status {
            fmi2_glue::cancel_step::<$model>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: fmi2_t::Component,
            kind: std::ffi::c_int,
            v: *mut std::ffi::c_int,
        ) -> fmi2_t::Status {
            fmi2_glue::get_status::<$model, _>(c, kind, v, fmi2_glue::status_status)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: fmi2_t::Component,
            kind: std::ffi::c_int,
            v: *mut f64,
        ) -> fmi2_t::Status {
            fmi2_glue::get_status::<$model, _>(c, kind, v, fmi2_glue::real_status)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: fmi2_t::Component,
            kind: std::ffi::c_int,
            v: *mut fmi2_t::Integer,
        ) -> fmi2_t::Status {
            fmi2_glue::get_status::<$model, _>(c, kind, v, fmi2_glue::no_status)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: fmi2_t::Component,
            kind: std::ffi::c_int,
            v: *mut fmi2_t::Boolean,
        ) -> fmi2_t::Status {
            fmi2_glue::get_status::<$model, _>(c, kind, v, fmi2_glue::boolean_status)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: fmi2_t::Component,
            kind: std::ffi::c_int,
            v: *mut fmi2_t::FmiString,
        ) -> fmi2_t::Status {
            fmi2_glue::get_status::<$model, _>(c, kind, v, fmi2_glue::no_status)
        }
    };
}
