//! Every FMI 3.0 Co-Simulation function, generic over the model, over the same instances,
//! state machine and checks as FMI 2.0 ([`crate::instance`]): where the two standards'
//! functions mean the same (free, reset, terminate, leaving initialisation, the FMU state
//! functions) they are the shared ones, re-exported; here are the ones whose arguments differ
//! (instantiation with a native resource path and a plain log callback, `nValues`, one-byte
//! Booleans, the step's output flags, the independent variable `time`) and the answer for the
//! features limbic does not offer.
//!
//! # Safety
//!
//! As for [`crate::instance`]: pointers as FMI 3.0 defines them, arrays of the stated lengths,
//! NUL-terminated strings.
#![allow(clippy::missing_safety_doc)]

use super::types::{self as t3, Boolean as Bool3, TIME_VALUE_REFERENCE};
use crate::abi::{Component, FmiString, FmuStatePtr, Real, Status, ValueReference};
use crate::instance::{
    c_str, register, same_count, set_values, shown_array, slice, slice_mut, with, Instance,
};
use crate::logger::Logger;
use crate::machine::{Call, State, Version};
use crate::model::{FmuError, FmuModel, VarType};
use std::ffi::c_int;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

pub use crate::instance::{
    exit_initialization_mode, free_fmu_state, free_instance, get_fmu_state, reset,
    serialized_fmu_state_size, set_fmu_state, terminate,
};

pub fn get_version() -> FmiString {
    c"3.0".as_ptr()
}

/// `fmi3InstantiateCoSimulation`: null on any failure, logged through `logMessage` when the
/// master gave one. Event mode and intermediate variables are refused (the model description
/// says `hasEventMode="false"` and `providesIntermediateUpdate="false"`); an early return is
/// allowed but never taken.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    name: FmiString,
    token: FmiString,
    resource_path: FmiString,
    logging_on: Bool3,
    event_mode_used: Bool3,
    n_required_intermediate: usize,
    environment: t3::InstanceEnvironment,
    log_message: t3::LogMessageCallback,
) -> t3::Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the master's NUL-terminated strings (null refused by c_str), here and below.
        let name_str = unsafe { c_str(name, "instanceName") };
        let shown_name = name_str.as_deref().unwrap_or("(unnamed)");
        let log = Logger::new_fmi3(environment, log_message, shown_name, logging_on != 0);
        let built = (|| {
            name_str.map_err(|e| FmuError::new(e.message.clone()))?;
            if event_mode_used != 0 {
                return Err(FmuError::new(
                    "eventModeUsed = true: this FMU has no event mode (hasEventMode=\"false\")",
                ));
            }
            if n_required_intermediate != 0 {
                return Err(FmuError::new(format!(
                    "{n_required_intermediate} required intermediate variables: this FMU \
                     provides no intermediate update (providesIntermediateUpdate=\"false\")"
                )));
            }
            let token = unsafe { c_str(token, "instantiationToken") }?;
            let resources = if resource_path.is_null() {
                None
            } else {
                let path = unsafe { c_str(resource_path, "resourcePath") }?;
                Some(PathBuf::from(path))
            };
            M::instantiate(resources.as_deref(), token, &log)
        })();
        match built {
            Ok(model) => register(Version::Fmi3, model, log),
            Err(e) => {
                log.error(&format!("fmi3InstantiateCoSimulation: {}", e.message));
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: this FMU is a
/// Co-Simulation FMU only; null, with the reason logged.
pub unsafe fn instantiate_other(
    function: &str,
    name: FmiString,
    logging_on: Bool3,
    environment: t3::InstanceEnvironment,
    log_message: t3::LogMessageCallback,
) -> t3::Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the master's NUL-terminated string (null refused by c_str).
        let name = unsafe { c_str(name, "instanceName") }.unwrap_or("(unnamed)");
        let log = Logger::new_fmi3(environment, log_message, name, logging_on != 0);
        log.error(&format!(
            "{function}: this FMU supports Co-Simulation only (fmi3InstantiateCoSimulation)"
        ));
    }));
    std::ptr::null_mut()
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Component,
    on: Bool3,
    n: usize,
    categories: *const FmiString,
) -> Status {
    // SAFETY: the master's arguments, passed on unchanged.
    unsafe { crate::instance::set_debug_logging::<M>(c, c_int::from(on != 0), n, categories) }
}

/// `fmi3EnterInitializationMode`: FMI 2.0's `fmi2SetupExperiment` and
/// `fmi2EnterInitializationMode` in one call (allowed in Instantiated only).
pub fn enter_initialization_mode<M: FmuModel>(
    c: Component,
    tolerance_defined: Bool3,
    tolerance: Real,
    start_time: Real,
    stop_time_defined: Bool3,
    stop_time: Real,
) -> Status {
    let shown = |_: Version| {
        format!(
            "fmi3EnterInitializationMode(toleranceDefined={tolerance_defined}, \
             tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, \
             stopTime={stop_time})"
        )
    };
    with::<M>(c, Call::SetupExperiment, shown, |inst| {
        inst.setup(start_time, (stop_time_defined != 0).then_some(stop_time))?;
        inst.state = State::InitializationMode;
        Ok(Status::Ok)
    })
}

/// `fmi3DoStep`: one step; the FMU never needs event handling, never asks to terminate and
/// never returns early, and `lastSuccessfulTime` is the end of the step.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: FmuModel>(
    c: Component,
    time: Real,
    step: Real,
    no_set_prior: Bool3,
    event_handling_needed: *mut Bool3,
    terminate_simulation: *mut Bool3,
    early_return: *mut Bool3,
    last_successful_time: *mut Real,
) -> Status {
    let shown = |_: Version| {
        format!(
            "fmi3DoStep(currentCommunicationPoint={time}, communicationStepSize={step}, \
             noSetFMUStatePriorToCurrentPoint={no_set_prior})"
        )
    };
    with::<M>(c, Call::DoStep, shown, |inst| {
        let flags = [
            (event_handling_needed, "eventHandlingNeeded"),
            (terminate_simulation, "terminateSimulation"),
            (early_return, "earlyReturn"),
        ];
        for (p, what) in flags {
            if p.is_null() {
                return Err(FmuError::new(format!("{what} is a null pointer")));
            }
        }
        if last_successful_time.is_null() {
            return Err(FmuError::new("lastSuccessfulTime is a null pointer"));
        }
        inst.step(time, step)?;
        for (p, _) in flags {
            // SAFETY: non-null (checked): the master's writable fmi3Boolean.
            unsafe { p.write(0) };
        }
        // SAFETY: non-null (checked): the master's writable fmi3Float64.
        unsafe { last_successful_time.write(inst.last_successful_time) };
        Ok(Status::Ok)
    })
}

/// Read `n` scalars with `read` after checking the arrays (`nValues` must equal `nvr`).
///
/// # Safety
///
/// `vr` and `values` are the master's arrays of `nvr` elements (null refused).
unsafe fn get_values<M: FmuModel, T>(
    c: Component,
    function: &'static str,
    vr: *const t3::ValueReference,
    (nvr, n_values): (usize, usize),
    values: *mut T,
    read: impl Fn(&Instance<M>, ValueReference) -> Result<T, FmuError>,
) -> Status {
    // SAFETY: the master's array of `nvr` value references.
    let shown = |_: Version| {
        let vrs = unsafe { shown_array(vr, nvr) };
        format!("{function}(vr={vrs}, nValueReferences={nvr}, nValues={n_values})")
    };
    with::<M>(c, Call::Get, shown, |inst| {
        same_count(nvr, n_values)?;
        // SAFETY: the master's arrays of `nvr` value references and values.
        let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
        // SAFETY: as above; the value array is the master's to be written.
        let out = unsafe { slice_mut(values, nvr, "values") }?;
        for (o, &r) in out.iter_mut().zip(vrs) {
            *o = read(inst, r)?;
        }
        Ok(Status::Ok)
    })
}

pub unsafe fn get_float64<M: FmuModel>(
    c: Component,
    vr: *const t3::ValueReference,
    nvr: usize,
    values: *mut Real,
    n_values: usize,
) -> Status {
    let read = |inst: &Instance<M>, r| {
        if r == TIME_VALUE_REFERENCE {
            return Ok(inst.last_successful_time);
        }
        inst.variable(VarType::Real, r)?;
        Ok(inst.model.get_real(r))
    };
    // SAFETY: the master's arrays, passed on unchanged.
    unsafe { get_values::<M, Real>(c, "fmi3GetFloat64", vr, (nvr, n_values), values, read) }
}

pub unsafe fn get_int32<M: FmuModel>(
    c: Component,
    vr: *const t3::ValueReference,
    nvr: usize,
    values: *mut i32,
    n_values: usize,
) -> Status {
    let read = |inst: &Instance<M>, r| {
        inst.variable(VarType::Integer, r)?;
        Ok(inst.model.get_integer(r))
    };
    // SAFETY: the master's arrays, passed on unchanged.
    unsafe { get_values::<M, i32>(c, "fmi3GetInt32", vr, (nvr, n_values), values, read) }
}

pub unsafe fn get_boolean<M: FmuModel>(
    c: Component,
    vr: *const t3::ValueReference,
    nvr: usize,
    values: *mut Bool3,
    n_values: usize,
) -> Status {
    let read = |inst: &Instance<M>, r| {
        inst.variable(VarType::Boolean, r)?;
        Ok(Bool3::from(inst.model.get_boolean(r)))
    };
    // SAFETY: the master's arrays, passed on unchanged.
    unsafe { get_values::<M, Bool3>(c, "fmi3GetBoolean", vr, (nvr, n_values), values, read) }
}

/// A getter for a type no limbic variable has (Float32, the other integer types, String,
/// Binary): every value reference is unknown; an empty request succeeds.
pub unsafe fn get_none<M: FmuModel, T>(
    c: Component,
    function: &'static str,
    vr: *const t3::ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
) -> Status {
    let read = |_: &Instance<M>, r| -> Result<T, FmuError> {
        Err(FmuError::new(format!(
            "unknown value reference {r}: this FMU has no variable of the type {function} reads"
        )))
    };
    // SAFETY: the master's arrays, passed on unchanged.
    unsafe { get_values::<M, T>(c, function, vr, (nvr, n_values), values, read) }
}

pub unsafe fn set_float64<M: FmuModel>(
    c: Component,
    vr: *const t3::ValueReference,
    nvr: usize,
    values: *const Real,
    n_values: usize,
) -> Status {
    // SAFETY: the master's arrays, passed on unchanged.
    unsafe {
        set_values::<M, Real>(
            c,
            (Call::SetReal, "fmi3SetFloat64"),
            VarType::Real,
            vr,
            (nvr, Some(n_values)),
            values,
            Some,
            M::set_real,
        )
    }
}

pub unsafe fn set_int32<M: FmuModel>(
    c: Component,
    vr: *const t3::ValueReference,
    nvr: usize,
    values: *const i32,
    n_values: usize,
) -> Status {
    let as_real = |x: i32| Some(x as f64);
    // SAFETY: the master's arrays, passed on unchanged.
    unsafe {
        set_values::<M, i32>(
            c,
            (Call::SetOther, "fmi3SetInt32"),
            VarType::Integer,
            vr,
            (nvr, Some(n_values)),
            values,
            as_real,
            M::set_integer,
        )
    }
}

pub unsafe fn set_boolean<M: FmuModel>(
    c: Component,
    vr: *const t3::ValueReference,
    nvr: usize,
    values: *const Bool3,
    n_values: usize,
) -> Status {
    let set = |m: &mut M, r: u32, x: Bool3| m.set_boolean(r, x != 0);
    // SAFETY: the master's arrays, passed on unchanged.
    unsafe {
        set_values::<M, Bool3>(
            c,
            (Call::SetOther, "fmi3SetBoolean"),
            VarType::Boolean,
            vr,
            (nvr, Some(n_values)),
            values,
            |_| None,
            set,
        )
    }
}

/// A setter for a type no limbic variable has: every value reference is unknown (checked in
/// the same order as the setters that have variables: state, counts, arrays, references).
pub unsafe fn set_none<M: FmuModel, T>(
    c: Component,
    function: &'static str,
    vr: *const t3::ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
) -> Status {
    // SAFETY: the master's array of `nvr` value references.
    let shown = |_: Version| {
        let vrs = unsafe { shown_array(vr, nvr) };
        format!("{function}(vr={vrs}, nValueReferences={nvr}, nValues={n_values})")
    };
    with::<M>(c, Call::SetOther, shown, |_| {
        same_count(nvr, n_values)?;
        // SAFETY: the master's arrays of `nvr` value references and values.
        let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
        // SAFETY: as above.
        unsafe { slice(values, nvr, "values") }?;
        match vrs.first() {
            Some(r) => Err(FmuError::new(format!(
                "unknown value reference {r}: this FMU has no variable of the type {function} sets"
            ))),
            None => Ok(Status::Ok),
        }
    })
}

/// A function for a feature this FMU does not offer: fmi3Error (state permitting), logged
/// with what the model description says about it.
pub fn unsupported<M: FmuModel>(c: Component, function: &'static str, why: &str) -> Status {
    let shown = |_: Version| format!("{function}(…)");
    with::<M>(c, Call::Unsupported(function), shown, |_| {
        Err(FmuError::new(format!("not supported by this FMU ({why})")))
    })
}

/// The FMU state functions are shared; `fmi3Byte` is the shared functions' `u8`.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Component,
    state: FmuStatePtr,
    out: *mut t3::Byte,
    size: usize,
) -> Status {
    // SAFETY: the master's buffer, passed on unchanged.
    unsafe { crate::instance::serialize_fmu_state::<M>(c, state, out, size) }
}

pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: Component,
    bytes: *const t3::Byte,
    size: usize,
    state: *mut FmuStatePtr,
) -> Status {
    // SAFETY: the master's buffer, passed on unchanged.
    unsafe { crate::instance::deserialize_fmu_state::<M>(c, bytes, size, state) }
}
