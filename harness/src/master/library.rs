//! An FMU's shared library, opened with `libloading`, and every FMI 2.0 Co-Simulation function
//! in it ([`Fmi2Library`]), or every FMI 3.0 function ([`Fmi3Library`], in `library3.rs`).
//! Statuses come back as plain ints: a foreign library may return anything.

use limbic_fmi::types::CallbackFunctions;
use std::ffi::{c_char, c_int, c_uint, c_void};
use std::path::Path;
use thiserror::Error;

pub type C = *mut c_void;
type Vr = *const c_uint;

#[derive(Debug, Error)]
pub enum LibraryError {
    #[error("cannot load {path}: {source}")]
    Load {
        path: String,
        #[source]
        source: libloading::Error,
    },
    #[error("{path} does not export {symbol}")]
    Symbol { path: String, symbol: &'static str },
}

macro_rules! fmi_library {
    ($library:ident, $names:ident, $standard:literal:
     $($field:ident : $symbol:literal => fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The loaded library and its functions (the library stays open while this lives).
        pub struct $library {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
            _library: libloading::Library,
        }

        impl $library {
            /// Open `path` and resolve every function; a missing one is an error.
            pub fn open(path: &Path) -> Result<Self, LibraryError> {
                let shown = path.display().to_string();
                // SAFETY: loading runs the library's initialisers; an FMU's are trusted as the
                // code it is.
                let library = unsafe { libloading::Library::new(path) }.map_err(|source| {
                    LibraryError::Load { path: shown.clone(), source }
                })?;
                $(
                    // SAFETY: the symbol's type is the standard's prototype of that name.
                    let $field = unsafe {
                        *library
                            .get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(
                                concat!($symbol, "\0").as_bytes(),
                            )
                            .map_err(|_| LibraryError::Symbol {
                                path: shown.clone(),
                                symbol: $symbol,
                            })?
                    };
                )*
                Ok($library { $($field,)* _library: library })
            }
        }

        #[doc = concat!("Every ", $standard, " function name (what the header in `include/` declares).")]
        pub const $names: &[&str] = &[$($symbol),*];
    };
}
pub(crate) use fmi_library;

fmi_library! { Fmi2Library, FMI2_FUNCTIONS, "FMI 2.0 Co-Simulation":
    get_types_platform: "fmi2GetTypesPlatform" => fn() -> *const c_char;
    get_version: "fmi2GetVersion" => fn() -> *const c_char;
    set_debug_logging: "fmi2SetDebugLogging" => fn(C, c_int, usize, *const *const c_char) -> c_int;
    instantiate: "fmi2Instantiate" => fn(*const c_char, c_int, *const c_char, *const c_char,
        *const CallbackFunctions, c_int, c_int) -> C;
    free_instance: "fmi2FreeInstance" => fn(C);
    setup_experiment: "fmi2SetupExperiment" => fn(C, c_int, f64, f64, c_int, f64) -> c_int;
    enter_initialization_mode: "fmi2EnterInitializationMode" => fn(C) -> c_int;
    exit_initialization_mode: "fmi2ExitInitializationMode" => fn(C) -> c_int;
    terminate: "fmi2Terminate" => fn(C) -> c_int;
    reset: "fmi2Reset" => fn(C) -> c_int;
    get_real: "fmi2GetReal" => fn(C, Vr, usize, *mut f64) -> c_int;
    get_integer: "fmi2GetInteger" => fn(C, Vr, usize, *mut c_int) -> c_int;
    get_boolean: "fmi2GetBoolean" => fn(C, Vr, usize, *mut c_int) -> c_int;
    get_string: "fmi2GetString" => fn(C, Vr, usize, *mut *const c_char) -> c_int;
    set_real: "fmi2SetReal" => fn(C, Vr, usize, *const f64) -> c_int;
    set_integer: "fmi2SetInteger" => fn(C, Vr, usize, *const c_int) -> c_int;
    set_boolean: "fmi2SetBoolean" => fn(C, Vr, usize, *const c_int) -> c_int;
    set_string: "fmi2SetString" => fn(C, Vr, usize, *const *const c_char) -> c_int;
    get_fmu_state: "fmi2GetFMUstate" => fn(C, *mut *mut c_void) -> c_int;
    set_fmu_state: "fmi2SetFMUstate" => fn(C, *mut c_void) -> c_int;
    free_fmu_state: "fmi2FreeFMUstate" => fn(C, *mut *mut c_void) -> c_int;
    serialized_fmu_state_size: "fmi2SerializedFMUstateSize" => fn(C, *mut c_void, *mut usize) -> c_int;
    serialize_fmu_state: "fmi2SerializeFMUstate" => fn(C, *mut c_void, *mut c_char, usize) -> c_int;
    deserialize_fmu_state: "fmi2DeSerializeFMUstate" => fn(C, *const c_char, usize, *mut *mut c_void) -> c_int;
    get_directional_derivative: "fmi2GetDirectionalDerivative" => fn(C, Vr, usize, Vr, usize,
        *const f64, *mut f64) -> c_int;
    set_real_input_derivatives: "fmi2SetRealInputDerivatives" => fn(C, Vr, usize, *const c_int,
        *const f64) -> c_int;
    get_real_output_derivatives: "fmi2GetRealOutputDerivatives" => fn(C, Vr, usize, *const c_int,
        *mut f64) -> c_int;
    do_step: "fmi2DoStep" => fn(C, f64, f64, c_int) -> c_int;
    cancel_step: "fmi2CancelStep" => fn(C) -> c_int;
    get_status: "fmi2GetStatus" => fn(C, c_int, *mut c_int) -> c_int;
    get_real_status: "fmi2GetRealStatus" => fn(C, c_int, *mut f64) -> c_int;
    get_integer_status: "fmi2GetIntegerStatus" => fn(C, c_int, *mut c_int) -> c_int;
    get_boolean_status: "fmi2GetBooleanStatus" => fn(C, c_int, *mut c_int) -> c_int;
    get_string_status: "fmi2GetStringStatus" => fn(C, c_int, *mut *const c_char) -> c_int;
}
