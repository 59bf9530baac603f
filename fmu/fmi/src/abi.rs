//! What the FMI 2.0 and FMI 3.0 headers give the same C shape, as the shared parts of the layer
//! (the instance and its checks, the logger) see it: the status values, the opaque pointers of
//! instances and FMU states, value references (an unsigned int), strings and reals. Each
//! standard's `types` module re-exports these under its own names beside the types that differ
//! (Booleans, bytes, constants). The two log callbacks are here too, because the one logger
//! speaks both.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component` / `fmi3Instance`.
pub type Component = *mut c_void;
/// `fmi2ComponentEnvironment` / `fmi3InstanceEnvironment`.
pub type ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate` / `fmi3FMUState`.
pub type FmuStatePtr = *mut c_void;
/// `fmi2ValueReference` / `fmi3ValueReference` (both 32-bit unsigned on every FMI platform).
pub type ValueReference = c_uint;
/// `fmi2Real` / `fmi3Float64`.
pub type Real = f64;
/// `fmi2String` / `fmi3String`.
pub type FmiString = *const c_char;

/// `fmi2Status`; `fmi3Status` has the same values without `Pending`, so this serves both.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2CallbackLogger`: printf-style, so every message limbic sends has its `%` doubled.
pub type Logger =
    Option<unsafe extern "C" fn(ComponentEnvironment, FmiString, c_int, FmiString, FmiString, ...)>;

/// `fmi2CallbackFunctions`, copied at instantiation (limbic allocates with Rust's allocator and
/// never calls the memory functions; `canNotUseMemoryManagementFunctions` says so).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    pub logger: Logger,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(ComponentEnvironment, c_int)>,
    pub component_environment: ComponentEnvironment,
}

/// `fmi3LogMessageCallback`: not printf-style (FMI 3.0 §2.3.1).
pub type LogMessageCallback =
    Option<unsafe extern "C" fn(ComponentEnvironment, c_int, FmiString, FmiString)>;
