//! The C types of the FMI 3.0 headers (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`) as the
//! ABI sees them. `fmi3Boolean` is C's `bool` (one byte): it is taken as a `u8` here, so that a
//! master passing a byte other than 0 or 1 cannot make a Rust `bool` invalid (anything but 0
//! is true, as in C). `fmi3Status` has the values of `fmi2Status` (without `Pending`), so one
//! [`Status`] serves both; what FMI 2.0 shapes the same way comes from [`crate::abi`].

use std::ffi::c_int;

pub use crate::abi::{
    Component as Instance, ComponentEnvironment as InstanceEnvironment, FmiString,
    FmuStatePtr as FmuState, LogMessageCallback, Status,
};

pub type ValueReference = u32;
pub type Float64 = f64;
pub type Int32 = i32;
pub type Boolean = u8;
pub type Byte = u8;
pub type Binary = *const u8;
pub type Clock = u8;
pub type UInt64 = u64;
/// `fmi3IntervalQualifier` and `fmi3DependencyKind`: C enums.
pub type Enum = c_int;

/// `fmi3IntermediateUpdateCallback` (never called: `providesIntermediateUpdate="false"`).
pub type IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        InstanceEnvironment,
        Float64,
        Boolean,
        Boolean,
        Boolean,
        Boolean,
        *mut Boolean,
        *mut Float64,
    ),
>;

/// The scheduled-execution callbacks (`fmi3ClockUpdateCallback`, `fmi3LockPreemptionCallback`,
/// `fmi3UnlockPreemptionCallback`): limbic offers no scheduled execution and never calls them.
pub type OpaqueCallback = Option<unsafe extern "C" fn()>;

/// The value reference of the independent variable `time` that FMI 3.0 requires every model
/// description to declare (§2.4.7.4); models keep their own references below it.
pub const TIME_VALUE_REFERENCE: ValueReference = 1_000_000_000;
