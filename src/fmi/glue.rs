//! The FMI 2.0 functions, generic over the model. Each one: checks the instance pointer, runs
//! inside `catch_unwind` (a panic is logged and becomes `fmi2Fatal`), checks the call against
//! the state machine, checks every pointer and value reference, then dispatches to the model.
//! Nothing here is global: all state lives in the instance, so instances on different threads
//! never share anything.
//!
//! # Safety
//!
//! Every function takes its pointers as FMI 2.0 defines them: an instance from
//! `fmi2Instantiate` (checked by its magic number; null, freed and foreign pointers are
//! refused), arrays of the stated length, NUL-terminated strings. What a master cannot be
//! checked on (an array shorter than it says) is the standard's contract with the master.
#![allow(clippy::missing_safety_doc)]

use super::logger::{Category, Logger};
use super::machine::{Call, State};
use super::model::{FmuError, FmuModel, VarType, Variable};
use super::resources::resource_path;
use super::types::*;
use std::ffi::{c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

const INSTANCE_MAGIC: u64 = 0x4C4D_4243_494E_5354; // "LMBCINST"
const FREED_MAGIC: u64 = 0x4652_4545_4446_4D55;
const STATE_MAGIC: u64 = 0x4C4D_4243_5354_4154; // "LMBCSTAT"

pub struct Instance<M> {
    magic: u64,
    state: State,
    log: Logger,
    model: M,
    /// Variable index by value reference, per type (value references are small integers).
    by_vr: [Vec<Option<u16>>; 4],
    last_successful_time: f64,
}

/// An `fmi2FMUstate`: the model's bytes and the FMI state they were taken in (None when they
/// came from `fmi2DeSerializeFMUstate`).
struct SavedState {
    magic: u64,
    taken_in: Option<State>,
    bytes: Vec<u8>,
}

fn type_index(t: VarType) -> usize {
    t as usize
}

impl<M: FmuModel> Instance<M> {
    fn variable(&self, ty: VarType, vr: ValueReference) -> Result<&Variable, FmuError> {
        self.by_vr[type_index(ty)]
            .get(vr as usize)
            .copied()
            .flatten()
            .map(|i| &self.model.variables()[i as usize])
            .ok_or_else(|| FmuError::new(format!("unknown {ty:?} value reference {vr}")))
    }

    fn settable(&self, ty: VarType, vr: ValueReference) -> Result<&Variable, FmuError> {
        let v = self.variable(ty, vr)?;
        if !v.settable_in(self.state) {
            return Err(FmuError::new(format!(
                "{} ({:?} {:?}) cannot be set in state {:?}",
                v.name, v.causality, v.variability, self.state
            )));
        }
        Ok(v)
    }
}

/// The instance behind `c`, if `c` is one (null and foreign or freed pointers are refused; with
/// no instance there is no logger to tell, so the status says it).
unsafe fn instance<'a, M>(c: Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() || !(c as usize).is_multiple_of(std::mem::align_of::<Instance<M>>()) {
        return None;
    }
    let inst = &mut *(c as *mut Instance<M>);
    (inst.magic == INSTANCE_MAGIC).then_some(inst)
}

fn fail(call: Call, e: FmuError, inst_state: &mut State, log: &Logger) -> Status {
    log.error(&format!("{}: {}", call.name(), e.message));
    if e.fatal {
        *inst_state = State::Fatal;
        Status::Fatal
    } else {
        if *inst_state != State::Fatal {
            *inst_state = State::Error;
        }
        Status::Error
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Run `f` on the instance with every check of the module's contract.
unsafe fn with<M: FmuModel>(
    c: Component,
    call: Call,
    f: impl FnOnce(&mut Instance<M>) -> Result<Status, FmuError>,
) -> Status {
    let Some(inst) = instance::<M>(c) else {
        return Status::Error;
    };
    let p: *mut Instance<M> = inst;
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `p` is the checked instance; nothing else holds it during the call.
        let inst = unsafe { &mut *p };
        if !call.allowed_in(inst.state) {
            let e = FmuError::new(format!("not allowed in state {:?}", inst.state));
            return fail(call, e, &mut inst.state, &inst.log);
        }
        if inst.log.enabled(Category::Calls) {
            inst.log.log(Status::Ok, Category::Calls, call.name());
        }
        match f(inst) {
            Ok(s) => s,
            Err(e) => fail(call, e, &mut inst.state, &inst.log),
        }
    }));
    result.unwrap_or_else(|panic| {
        // SAFETY: as above; the closure that held the borrow has unwound.
        let inst = unsafe { &mut *p };
        let e = FmuError {
            fatal: true,
            message: format!("internal error (panic): {}", panic_message(&*panic)),
        };
        fail(call, e, &mut inst.state, &inst.log)
    })
}

fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], FmuError> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(FmuError::new(format!("{what} is a null pointer")));
    }
    // SAFETY: the master passes arrays of `n` elements (FMI 2.0 §2.1.7).
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], FmuError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(FmuError::new(format!("{what} is a null pointer")));
    }
    // SAFETY: as for `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

unsafe fn c_str<'a>(p: FmiString, what: &str) -> Result<&'a str, FmuError> {
    if p.is_null() {
        return Err(FmuError::new(format!("{what} is a null pointer")));
    }
    CStr::from_ptr(p)
        .to_str()
        .map_err(|_| FmuError::new(format!("{what} is not UTF-8")))
}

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
    let callbacks = *functions;
    let result = catch_unwind(AssertUnwindSafe(|| {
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
            let mut by_vr: [Vec<Option<u16>>; 4] = Default::default();
            for (i, v) in model.variables().iter().enumerate() {
                let table = &mut by_vr[type_index(v.ty)];
                let vr = v.value_reference as usize;
                if table.len() <= vr {
                    table.resize(vr + 1, None);
                }
                table[vr] = Some(i as u16);
            }
            Ok((model, by_vr))
        })();
        match built {
            Ok((model, by_vr)) => {
                let inst = Box::new(Instance {
                    magic: INSTANCE_MAGIC,
                    state: State::Instantiated,
                    log,
                    model,
                    by_vr,
                    last_successful_time: 0.0,
                });
                Box::into_raw(inst) as Component
            }
            Err(e) => {
                log.error(&format!("fmi2Instantiate: {}", e.message));
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`, allowed in every state (also `Fatal`, where the standard allows nothing:
/// freeing cannot make an instance worse, and refusing would leak it).
pub unsafe fn free_instance<M: FmuModel>(c: Component) {
    let Some(inst) = instance::<M>(c) else {
        return;
    };
    inst.magic = FREED_MAGIC;
    let boxed = Box::from_raw(inst as *mut Instance<M>);
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Component,
    on: Boolean,
    n: usize,
    categories: *const FmiString,
) -> Status {
    with::<M>(c, Call::SetDebugLogging, |inst| {
        let mut names = Vec::with_capacity(n);
        for &p in slice(categories, n, "categories")? {
            names.push(unsafe { c_str(p, "category") }?.to_string());
        }
        let unknown = inst.log.set(on != FALSE, &names);
        if unknown.is_empty() {
            Ok(Status::Ok)
        } else {
            Err(FmuError::new(format!("unknown log categories {unknown:?}")))
        }
    })
}

pub unsafe fn setup_experiment<M: FmuModel>(
    c: Component,
    _tolerance_defined: Boolean,
    _tolerance: Real,
    start_time: Real,
    stop_time_defined: Boolean,
    stop_time: Real,
) -> Status {
    with::<M>(c, Call::SetupExperiment, |inst| {
        let stop = (stop_time_defined != FALSE).then_some(stop_time);
        if !start_time.is_finite() || stop.is_some_and(|s| s.is_nan() || s < start_time) {
            return Err(FmuError::new(format!(
                "startTime {start_time} / stopTime {stop:?} are not a time interval"
            )));
        }
        inst.model.setup_experiment(start_time, stop);
        inst.last_successful_time = start_time;
        Ok(Status::Ok)
    })
}

pub unsafe fn enter_initialization_mode<M: FmuModel>(c: Component) -> Status {
    with::<M>(c, Call::EnterInitializationMode, |inst| {
        inst.state = State::InitializationMode;
        Ok(Status::Ok)
    })
}

pub unsafe fn exit_initialization_mode<M: FmuModel>(c: Component) -> Status {
    with::<M>(c, Call::ExitInitializationMode, |inst| {
        inst.model.exit_initialization(&inst.log)?;
        inst.state = State::StepComplete;
        Ok(Status::Ok)
    })
}

pub unsafe fn terminate<M: FmuModel>(c: Component) -> Status {
    with::<M>(c, Call::Terminate, |inst| {
        inst.state = State::Terminated;
        Ok(Status::Ok)
    })
}

pub unsafe fn reset<M: FmuModel>(c: Component) -> Status {
    with::<M>(c, Call::Reset, |inst| {
        inst.model.reset()?;
        inst.state = State::Instantiated;
        inst.last_successful_time = 0.0;
        Ok(Status::Ok)
    })
}

macro_rules! getter {
    ($name:ident, $ty:ty, $vt:expr, |$m:ident, $vr:ident| $get:expr) => {
        pub unsafe fn $name<M: FmuModel>(
            c: Component,
            vr: *const ValueReference,
            n: usize,
            value: *mut $ty,
        ) -> Status {
            with::<M>(c, Call::Get, |inst| {
                let vrs = slice(vr, n, "vr")?;
                let out = slice_mut(value, n, "value")?;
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

getter!(get_real, Real, VarType::Real, |m, vr| m.get_real(vr));
getter!(get_integer, Integer, VarType::Integer, |m, vr| m
    .get_integer(vr));
getter!(
    get_boolean,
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
    with::<M>(c, Call::Get, |inst| {
        let vrs = slice(vr, n, "vr")?;
        slice_mut(value, n, "value")?;
        match vrs.first() {
            Some(&v) => inst.variable(VarType::String, v).map(|_| Status::Ok),
            None => Ok(Status::Ok),
        }
    })
}

fn check_range(v: &Variable, value: f64) -> Result<(), FmuError> {
    if !value.is_finite() {
        return Err(FmuError::new(format!(
            "{} = {value}: not a finite number; nothing was computed from it",
            v.name
        )));
    }
    if v.min.is_some_and(|lo| value < lo) || v.max.is_some_and(|hi| value > hi) {
        return Err(FmuError::new(format!(
            "{} = {value} is outside [{}, {}]",
            v.name,
            v.min.unwrap_or(f64::NEG_INFINITY),
            v.max.unwrap_or(f64::INFINITY)
        )));
    }
    Ok(())
}

/// Set values one by one after checking them all (variable, type, state, value), so a refused
/// call changes nothing. `as_real` gives the value's range-checked number (None: no range).
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<M: FmuModel, T: Copy>(
    c: Component,
    call: Call,
    ty: VarType,
    vr: *const ValueReference,
    n: usize,
    value: *const T,
    as_real: fn(T) -> Option<f64>,
    set: fn(&mut M, u32, T) -> Result<(), FmuError>,
) -> Status {
    with::<M>(c, call, |inst| {
        let (vrs, vals) = (slice(vr, n, "vr")?, slice(value, n, "value")?);
        for (&r, &x) in vrs.iter().zip(vals) {
            let var = inst.settable(ty, r)?;
            if let Some(x) = as_real(x) {
                check_range(var, x)?;
            }
        }
        for (&r, &x) in vrs.iter().zip(vals) {
            set(&mut inst.model, r, x)?;
        }
        Ok(Status::Ok)
    })
}

pub unsafe fn set_real<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const Real,
) -> Status {
    set_values::<M, Real>(
        c,
        Call::SetReal,
        VarType::Real,
        vr,
        n,
        value,
        Some,
        M::set_real,
    )
}

pub unsafe fn set_integer<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const Integer,
) -> Status {
    let as_real = |x: Integer| Some(x as f64);
    set_values::<M, Integer>(
        c,
        Call::SetOther,
        VarType::Integer,
        vr,
        n,
        value,
        as_real,
        M::set_integer,
    )
}

pub unsafe fn set_boolean<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const Boolean,
) -> Status {
    let set = |m: &mut M, r: u32, x: Boolean| m.set_boolean(r, x != FALSE);
    set_values::<M, Boolean>(
        c,
        Call::SetOther,
        VarType::Boolean,
        vr,
        n,
        value,
        |_| None,
        set,
    )
}

pub unsafe fn set_string<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const FmiString,
) -> Status {
    with::<M>(c, Call::SetOther, |inst| {
        let vrs = slice(vr, n, "vr")?;
        slice(value, n, "value")?;
        match vrs.first() {
            Some(&v) => inst.settable(VarType::String, v).map(|_| Status::Ok),
            None => Ok(Status::Ok),
        }
    })
}

pub unsafe fn do_step<M: FmuModel>(
    c: Component,
    time: Real,
    step: Real,
    _no_set_prior: Boolean,
) -> Status {
    with::<M>(c, Call::DoStep, |inst| {
        if !time.is_finite() || !step.is_finite() || step <= 0.0 {
            return Err(FmuError::new(format!(
                "currentCommunicationPoint {time}, communicationStepSize {step}: need finite \
                 values and a positive step"
            )));
        }
        inst.model.do_step(time, step, &inst.log)?;
        inst.last_successful_time = time + step;
        Ok(Status::Ok)
    })
}

fn unsupported(what: &str) -> Result<Status, FmuError> {
    Err(FmuError::new(format!(
        "{what} is not supported by this FMU"
    )))
}

pub unsafe fn get_directional_derivative<M: FmuModel>(c: Component) -> Status {
    with::<M>(c, Call::GetDirectionalDerivative, |_| {
        unsupported("fmi2GetDirectionalDerivative (providesDirectionalDerivative=\"false\")")
    })
}

pub unsafe fn set_real_input_derivatives<M: FmuModel>(c: Component) -> Status {
    with::<M>(c, Call::SetRealInputDerivatives, |_| {
        unsupported("fmi2SetRealInputDerivatives (canInterpolateInputs=\"false\")")
    })
}

pub unsafe fn get_real_output_derivatives<M: FmuModel>(c: Component) -> Status {
    with::<M>(c, Call::GetRealOutputDerivatives, |_| {
        unsupported("fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder=\"0\")")
    })
}

pub unsafe fn cancel_step<M: FmuModel>(c: Component) -> Status {
    with::<M>(c, Call::CancelStep, |_| {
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
    with::<M>(c, Call::GetStatus, |inst| {
        if value.is_null() {
            return Err(FmuError::new("value is a null pointer"));
        }
        match answer(inst, kind) {
            Some(v) => {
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

fn state_offered<M: FmuModel>(inst: &Instance<M>) -> Result<(), FmuError> {
    if inst.model.has_state() {
        Ok(())
    } else {
        Err(FmuError::new(
            "the FMU state functions are not supported by this FMU (canGetAndSetFMUstate=\"false\")",
        ))
    }
}

unsafe fn saved<'a>(p: FmuStatePtr) -> Result<&'a mut SavedState, FmuError> {
    if p.is_null() || !(p as usize).is_multiple_of(std::mem::align_of::<SavedState>()) {
        return Err(FmuError::new("FMUstate is not a state of this FMU"));
    }
    let s = &mut *(p as *mut SavedState);
    if s.magic != STATE_MAGIC {
        return Err(FmuError::new(
            "FMUstate is not a state of this FMU (or freed)",
        ));
    }
    Ok(s)
}

pub unsafe fn get_fmu_state<M: FmuModel>(c: Component, state: *mut FmuStatePtr) -> Status {
    with::<M>(c, Call::FmuState, |inst| {
        state_offered(inst)?;
        if state.is_null() {
            return Err(FmuError::new("FMUstate is a null pointer"));
        }
        let bytes = inst.model.save_state();
        let taken_in = Some(inst.state);
        if (*state).is_null() {
            let s = Box::new(SavedState {
                magic: STATE_MAGIC,
                taken_in,
                bytes,
            });
            *state = Box::into_raw(s) as FmuStatePtr;
        } else {
            let s = saved(*state)?;
            s.bytes = bytes;
            s.taken_in = taken_in;
        }
        Ok(Status::Ok)
    })
}

/// Restores the model; from `Error` the instance also returns to the state the snapshot was
/// taken in (the standard's way out of an error), else it keeps its state.
pub unsafe fn set_fmu_state<M: FmuModel>(c: Component, state: FmuStatePtr) -> Status {
    with::<M>(c, Call::FmuState, |inst| {
        state_offered(inst)?;
        let s = saved(state)?;
        inst.model.restore_state(&s.bytes, &inst.log)?;
        if inst.state == State::Error {
            inst.state = match s.taken_in {
                Some(State::Error) | None => State::StepComplete,
                Some(t) => t,
            };
        }
        Ok(Status::Ok)
    })
}

pub unsafe fn free_fmu_state<M: FmuModel>(c: Component, state: *mut FmuStatePtr) -> Status {
    with::<M>(c, Call::FmuState, |inst| {
        state_offered(inst)?;
        if state.is_null() {
            return Err(FmuError::new("FMUstate is a null pointer"));
        }
        if (*state).is_null() {
            return Ok(Status::Ok);
        }
        let s = saved(*state)?;
        s.magic = FREED_MAGIC;
        drop(Box::from_raw(s as *mut SavedState));
        *state = std::ptr::null_mut();
        Ok(Status::Ok)
    })
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: Component,
    state: FmuStatePtr,
    size: *mut usize,
) -> Status {
    with::<M>(c, Call::FmuState, |inst| {
        state_offered(inst)?;
        let s = saved(state)?;
        if size.is_null() {
            return Err(FmuError::new("size is a null pointer"));
        }
        *size = s.bytes.len();
        Ok(Status::Ok)
    })
}

pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Component,
    state: FmuStatePtr,
    out: *mut Byte,
    size: usize,
) -> Status {
    with::<M>(c, Call::FmuState, |inst| {
        state_offered(inst)?;
        let s = saved(state)?;
        if size < s.bytes.len() {
            return Err(FmuError::new(format!(
                "buffer of {size} bytes, the state needs {}",
                s.bytes.len()
            )));
        }
        let dst = slice_mut(out as *mut u8, s.bytes.len(), "serializedState")?;
        dst.copy_from_slice(&s.bytes);
        Ok(Status::Ok)
    })
}

pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: Component,
    bytes: *const Byte,
    size: usize,
    state: *mut FmuStatePtr,
) -> Status {
    with::<M>(c, Call::FmuState, |inst| {
        state_offered(inst)?;
        if state.is_null() {
            return Err(FmuError::new("FMUstate is a null pointer"));
        }
        let src = slice(bytes as *const u8, size, "serializedState")?;
        inst.model.check_state(src)?;
        if (*state).is_null() {
            let s = Box::new(SavedState {
                magic: STATE_MAGIC,
                taken_in: None,
                bytes: src.to_vec(),
            });
            *state = Box::into_raw(s) as FmuStatePtr;
        } else {
            let s = saved(*state)?;
            s.bytes = src.to_vec();
            s.taken_in = None;
        }
        Ok(Status::Ok)
    })
}
