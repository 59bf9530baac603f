//! The C types of the FMI 2.0 headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), as the
//! ABI sees them: `fmi2Boolean` is a 4-byte int, `fmi2ValueReference` an unsigned int. What
//! FMI 3.0 shapes the same way comes from [`crate::abi`].

use std::ffi::{c_char, c_int};

pub use crate::abi::{
    CallbackFunctions, Component, ComponentEnvironment, FmiString, FmuStatePtr, Logger, Real,
    Status, ValueReference,
};

pub type Integer = c_int;
pub type Boolean = c_int;
pub type Byte = c_char;

pub const TRUE: Boolean = 1;
pub const FALSE: Boolean = 0;

/// `fmi2Type`.
pub const MODEL_EXCHANGE: c_int = 0;
pub const CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind`.
pub const DO_STEP_STATUS: c_int = 0;
pub const PENDING_STATUS: c_int = 1;
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;
