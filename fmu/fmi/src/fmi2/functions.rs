//! Every FMI 2.0 Co-Simulation function, generic over the model: those whose arguments are FMI
//! 2.0's own (instantiation with a callback table and a resource URI, `fmi2SetupExperiment`,
//! the 4-byte Booleans, the status queries, the unsupported derivatives) are written here over
//! [`crate::instance`]; those that mean the same in FMI 3.0 are its shared ones, re-exported.
//!
//! # Safety
//!
//! As for [`crate::instance`]: pointers as FMI 2.0 defines them, arrays of the stated lengths,
//! NUL-terminated strings.
#![allow(clippy::missing_safety_doc)]

use super::types::*;
use crate::instance::{c_str, register, set_values, shown_array, slice, slice_mut, with, Instance};
use crate::logger::{Category, Logger};
use crate::machine::{Call, State, Version};
use crate::model::{FmuError, FmuModel, VarType};
use crate::resources::resource_path;
use std::ffi::c_int;
use std::panic::{catch_unwind, AssertUnwindSafe};

pub use crate::instance::{
    exit_initialization_mode, free_fmu_state, free_instance, get_fmu_state, reset,
    serialized_fmu_state_size, set_fmu_state, terminate,
};

pub fn get_types_platform() -> FmiString {
    c"default".as_ptr()
}

pub fn get_version() -> FmiString {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: null on any failure, logged through the master's logger when it gave one.
pub unsafe fn instantiate<M: FmuModel>(
    name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    resource_location: FmiString,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null (checked): the master's callback table, read once.
    let callbacks = unsafe { *functions };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the master's NUL-terminated strings (null refused by c_str), here and below.
        let name_str = unsafe { c_str(name, "instanceName") };
        let log = Logger::new(
            Some(callbacks),
            name_str.as_deref().unwrap_or("(unnamed)"),
            logging_on != FALSE,
        );
        let built = (|| {
            name_str.map_err(|e| FmuError::new(e.message.clone()))?;
            if fmu_type != CO_SIMULATION {
                return Err(FmuError::new(format!(
                    "fmuType {fmu_type}: this FMU supports Co-Simulation (1) only"
                )));
            }
            let guid = unsafe { c_str(guid, "fmuGUID") }?;
            let resources = if resource_location.is_null() {
                None
            } else {
                let uri = unsafe { c_str(resource_location, "fmuResourceLocation") }?;
                Some(resource_path(uri).map_err(FmuError::new)?)
            };
            let model = M::instantiate(resources.as_deref(), guid, &log)?;
            Ok(model)
        })();
        match built {
            Ok(model) => register(Version::Fmi2, model, log),
            Err(e) => {
                log.error(&format!("fmi2Instantiate: {}", e.message));
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

pub fn setup_experiment<M: FmuModel>(
    c: Component,
    tolerance_defined: Boolean,
    tolerance: Real,
    start_time: Real,
    stop_time_defined: Boolean,
    stop_time: Real,
) -> Status {
    let shown = |_: Version| {
        format!(
            "fmi2SetupExperiment(toleranceDefined={tolerance_defined}, tolerance={tolerance}, \
             startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time})"
        )
    };
    with::<M>(c, Call::SetupExperiment, shown, |inst| {
        let stop = (stop_time_defined != FALSE).then_some(stop_time);
        inst.setup(start_time, stop)?;
        Ok(Status::Ok)
    })
}

pub fn enter_initialization_mode<M: FmuModel>(c: Component) -> Status {
    let shown = |_: Version| "fmi2EnterInitializationMode()".to_string();
    with::<M>(c, Call::EnterInitializationMode, shown, |inst| {
        inst.state = State::InitializationMode;
        Ok(Status::Ok)
    })
}

pub fn do_step<M: FmuModel>(c: Component, time: Real, step: Real, no_set_prior: Boolean) -> Status {
    let shown = |_: Version| {
        format!(
            "fmi2DoStep(currentCommunicationPoint={time}, communicationStepSize={step}, \
             noSetFMUStatePriorToCurrentPoint={no_set_prior})"
        )
    };
    with::<M>(c, Call::DoStep, shown, |inst| {
        inst.step(time, step)?;
        Ok(Status::Ok)
    })
}

/// `fmi2SetDebugLogging`: the shared one, with FMI 2.0's int flag.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Component,
    on: Boolean,
    n: usize,
    categories: *const FmiString,
) -> Status {
    // SAFETY: the master's arguments, passed on unchanged.
    unsafe { crate::instance::set_debug_logging::<M>(c, on, n, categories) }
}

macro_rules! getter {
    ($name:ident, $fmi:literal, $ty:ty, $vt:expr, |$m:ident, $vr:ident| $get:expr) => {
        pub unsafe fn $name<M: FmuModel>(
            c: Component,
            vr: *const ValueReference,
            n: usize,
            value: *mut $ty,
        ) -> Status {
            // SAFETY: the master's array of `n` value references.
            let shown =
                |_: Version| format!("{}(vr={}, nvr={n})", $fmi, unsafe { shown_array(vr, n) });
            with::<M>(c, Call::Get, shown, |inst| {
                // SAFETY: the master's arrays of `n` value references and `n` values.
                let vrs = unsafe { slice(vr, n, "vr") }?;
                // SAFETY: as above; the value array is the master's to be written.
                let out = unsafe { slice_mut(value, n, "value") }?;
                for (o, &$vr) in out.iter_mut().zip(vrs) {
                    inst.variable($vt, $vr)?;
                    let $m = &inst.model;
                    *o = $get;
                }
                Ok(Status::Ok)
            })
        }
    };
}

getter!(get_real, "fmi2GetReal", Real, VarType::Real, |m, vr| m
    .get_real(vr));
getter!(
    get_integer,
    "fmi2GetInteger",
    Integer,
    VarType::Integer,
    |m, vr| m.get_integer(vr)
);
getter!(
    get_boolean,
    "fmi2GetBoolean",
    Boolean,
    VarType::Boolean,
    |m, vr| m.get_boolean(vr) as Boolean
);

/// No limbic model has string variables: every value reference is unknown.
pub unsafe fn get_string<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut FmiString,
) -> Status {
    // SAFETY: the master's array of `n` value references.
    let shown = |_: Version| {
        format!("fmi2GetString(vr={}, nvr={n})", unsafe {
            shown_array(vr, n)
        })
    };
    with::<M>(c, Call::Get, shown, |inst| {
        // SAFETY: the master's arrays of `n` value references and `n` values.
        let vrs = unsafe { slice(vr, n, "vr") }?;
        // SAFETY: as above.
        unsafe { slice_mut(value, n, "value") }?;
        match vrs.first() {
            Some(&v) => inst.variable(VarType::String, v).map(|_| Status::Ok),
            None => Ok(Status::Ok),
        }
    })
}

pub unsafe fn set_real<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const Real,
) -> Status {
    // SAFETY: the master's arrays, passed on unchanged.
    unsafe {
        set_values::<M, Real>(
            c,
            (Call::SetReal, "fmi2SetReal"),
            VarType::Real,
            vr,
            (n, None),
            value,
            Some,
            M::set_real,
        )
    }
}

pub unsafe fn set_integer<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const Integer,
) -> Status {
    let as_real = |x: Integer| Some(x as f64);
    // SAFETY: the master's arrays, passed on unchanged.
    unsafe {
        set_values::<M, Integer>(
            c,
            (Call::SetOther, "fmi2SetInteger"),
            VarType::Integer,
            vr,
            (n, None),
            value,
            as_real,
            M::set_integer,
        )
    }
}

pub unsafe fn set_boolean<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const Boolean,
) -> Status {
    let set = |m: &mut M, r: u32, x: Boolean| m.set_boolean(r, x != FALSE);
    // SAFETY: the master's arrays, passed on unchanged.
    unsafe {
        set_values::<M, Boolean>(
            c,
            (Call::SetOther, "fmi2SetBoolean"),
            VarType::Boolean,
            vr,
            (n, None),
            value,
            |_| None,
            set,
        )
    }
}

pub unsafe fn set_string<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const FmiString,
) -> Status {
    // SAFETY: the master's array of `n` value references.
    let shown = |_: Version| {
        format!("fmi2SetString(vr={}, nvr={n})", unsafe {
            shown_array(vr, n)
        })
    };
    with::<M>(c, Call::SetOther, shown, |inst| {
        // SAFETY: the master's arrays of `n` value references and `n` values.
        let vrs = unsafe { slice(vr, n, "vr") }?;
        // SAFETY: as above.
        unsafe { slice(value, n, "value") }?;
        match vrs.first() {
            Some(&v) => inst.settable(VarType::String, v).map(|_| Status::Ok),
            None => Ok(Status::Ok),
        }
    })
}

/// The FMU state functions are shared; `fmi2Byte` is a `char`.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Component,
    state: FmuStatePtr,
    out: *mut Byte,
    size: usize,
) -> Status {
    // SAFETY: the master's buffer, passed on unchanged (a byte is a byte).
    unsafe { crate::instance::serialize_fmu_state::<M>(c, state, out as *mut u8, size) }
}

pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: Component,
    bytes: *const Byte,
    size: usize,
    state: *mut FmuStatePtr,
) -> Status {
    // SAFETY: the master's buffer, passed on unchanged (a byte is a byte).
    unsafe { crate::instance::deserialize_fmu_state::<M>(c, bytes as *const u8, size, state) }
}

fn unsupported(what: &str) -> Result<Status, FmuError> {
    Err(FmuError::new(format!(
        "{what} is not supported by this FMU"
    )))
}

pub fn get_directional_derivative<M: FmuModel>(c: Component) -> Status {
    let shown = |_: Version| "fmi2GetDirectionalDerivative(…)".to_string();
    with::<M>(c, Call::GetDirectionalDerivative, shown, |_| {
        unsupported("fmi2GetDirectionalDerivative (providesDirectionalDerivative=\"false\")")
    })
}

pub fn set_real_input_derivatives<M: FmuModel>(c: Component) -> Status {
    let shown = |_: Version| "fmi2SetRealInputDerivatives(…)".to_string();
    with::<M>(c, Call::SetRealInputDerivatives, shown, |_| {
        unsupported("fmi2SetRealInputDerivatives (canInterpolateInputs=\"false\")")
    })
}

pub fn get_real_output_derivatives<M: FmuModel>(c: Component) -> Status {
    let shown = |_: Version| "fmi2GetRealOutputDerivatives(…)".to_string();
    with::<M>(c, Call::GetRealOutputDerivatives, shown, |_| {
        unsupported("fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder=\"0\")")
    })
}

pub fn cancel_step<M: FmuModel>(c: Component) -> Status {
    let shown = |_: Version| "fmi2CancelStep()".to_string();
    with::<M>(c, Call::CancelStep, shown, |_| {
        unsupported("fmi2CancelStep (steps never run asynchronously)")
    })
}

/// The status queries: `fmi2LastSuccessfulTime` and `fmi2Terminated` are answered, the others
/// (which concern asynchronous steps) give `fmi2Discard` as the standard prescribes.
pub unsafe fn get_status<M: FmuModel, T>(
    c: Component,
    kind: c_int,
    value: *mut T,
    answer: impl FnOnce(&Instance<M>, c_int) -> Option<T>,
) -> Status {
    let shown = |_: Version| format!("{}(s={kind})", Call::GetStatus.name());
    with::<M>(c, Call::GetStatus, shown, |inst| {
        if value.is_null() {
            return Err(FmuError::new("value is a null pointer"));
        }
        match answer(inst, kind) {
            Some(v) => {
                // SAFETY: non-null (checked): the master's writable status value.
                unsafe { value.write(v) };
                Ok(Status::Ok)
            }
            None => {
                inst.log.log(
                    Status::Discard,
                    Category::Warning,
                    &format!("status kind {kind} is not available for this function"),
                );
                Ok(Status::Discard)
            }
        }
    })
}

pub fn real_status<M>(inst: &Instance<M>, kind: c_int) -> Option<Real> {
    (kind == LAST_SUCCESSFUL_TIME).then_some(inst.last_successful_time)
}

pub fn boolean_status<M>(_: &Instance<M>, kind: c_int) -> Option<Boolean> {
    (kind == TERMINATED).then_some(FALSE)
}

pub fn status_status<M>(_: &Instance<M>, kind: c_int) -> Option<c_int> {
    (kind == DO_STEP_STATUS).then_some(Status::Ok as c_int)
}

pub fn no_status<M, T>(_: &Instance<M>, _: c_int) -> Option<T> {
    None
}
