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

pub struct Instance<M> {
    magic: u64,
    state: State,
    log: Logger,
    model: M,
    /// Variable index by value reference, per type (value references are small integers).
    by_vr: [Vec<Option<u16>>; 4],
    last_successful_time: f64,
    /// Where the next DoStep must start: the end of the last step (None before the first step,
    /// after a restored FMU state and after a reset: the next step may start anywhere, e.g. at
    /// the time a restored state was taken).
    expected_time: Option<f64>,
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

/// The instance behind `c`, if `c` is one (null, foreign and freed pointers are refused by the
/// registry before anything is read through them; with no instance there is no logger to
/// tell, so the status says it).
unsafe fn instance<'a, M>(c: Component) -> Option<&'a mut Instance<M>> {
    if !registry::INSTANCES.contains(c as *const ()) {
        return None;
    }
    // SAFETY: `c` is a live instance made by `instantiate` (the registry says so).
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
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

mod fmu_state;
mod lifecycle;
mod registry;
mod status;
mod values;

pub use fmu_state::*;
pub use lifecycle::*;
pub use status::*;
pub use values::*;
