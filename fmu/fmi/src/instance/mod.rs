//! One FMU instance and the checks every call on it makes, whichever standard the call comes
//! through: each function checks the instance pointer, runs inside `catch_unwind` (a panic is
//! logged and becomes `fmi2Fatal`/`fmi3Fatal`), checks the call against the state machine,
//! checks every pointer and value reference, then dispatches to the model. The functions that
//! mean the same in both standards (free, reset, terminate, leaving initialisation, debug
//! logging, the FMU state) are here; [`crate::fmi2::functions`] and [`crate::fmi3::functions`]
//! add those whose arguments differ. All state lives in the instance but the registry of live
//! addresses (a short lock per call), so instances on different threads share nothing else.
//!
//! # Safety
//!
//! Every function takes its pointers as the standards define them: an instance from
//! `fmi2Instantiate` or `fmi3InstantiateCoSimulation` (looked up in a registry of live
//! instances before it is read through: null, freed and foreign pointers are refused, and so is
//! a second call on an instance while one runs), arrays of the stated length, NUL-terminated
//! strings. What a master cannot be checked on (an array shorter than it says) is the
//! standard's contract with the master.
#![allow(clippy::missing_safety_doc)]

use super::abi::{Component, FmiString, FmuStatePtr, Real, Status, ValueReference};
use super::logger::{Category, Logger};
use super::machine::{Call, State, Version};
use super::model::{FmuError, FmuModel, VarType, Variable};
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

const INSTANCE_MAGIC: u64 = 0x4C4D_4243_494E_5354; // "LMBCINST"
const FREED_MAGIC: u64 = 0x4652_4545_4446_4D55;

pub struct Instance<M> {
    magic: u64,
    /// The standard the instance was made through (names in log messages; FMI 3.0's `time`).
    version: Version,
    pub(crate) state: State,
    pub(crate) log: Logger,
    pub(crate) model: M,
    /// Variable index by value reference, per type (value references are small integers).
    by_vr: [Vec<Option<u16>>; 4],
    pub(crate) last_successful_time: f64,
    /// Where the next DoStep must start: the end of the last step (None before the first step,
    /// after a restored FMU state and after a reset: the next step may start anywhere, e.g. at
    /// the time a restored state was taken).
    expected_time: Option<f64>,
}

fn type_index(t: VarType) -> usize {
    t as usize
}

impl<M: FmuModel> Instance<M> {
    pub(crate) fn variable(&self, ty: VarType, vr: ValueReference) -> Result<&Variable, FmuError> {
        self.by_vr[type_index(ty)]
            .get(vr as usize)
            .copied()
            .flatten()
            .map(|i| &self.model.variables()[i as usize])
            .ok_or_else(|| FmuError::new(format!("unknown {ty:?} value reference {vr}")))
    }

    pub(crate) fn settable(&self, ty: VarType, vr: ValueReference) -> Result<&Variable, FmuError> {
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

/// A call's hold on the instance behind `c`: made only when the registry knows `c` as a live
/// instance that no other call holds (null, foreign and freed pointers are refused before
/// anything is read through them; with no instance there is no logger to tell, so the status
/// says it), released when dropped.
struct Claimed<M> {
    c: Component,
    _model: std::marker::PhantomData<M>,
}

impl<M> Claimed<M> {
    fn new(c: Component) -> Result<Self, registry::Refused> {
        registry::INSTANCES.claim(c as *const ())?;
        Ok(Claimed {
            c,
            _model: std::marker::PhantomData,
        })
    }

    fn instance(&mut self) -> Option<&mut Instance<M>> {
        // SAFETY: `c` is a live instance made by `instantiate` with this library's model type
        // (the registry says so), and this claim is the only one on it: no other reference to
        // it exists until the claim is dropped.
        let inst = unsafe { &mut *(self.c as *mut Instance<M>) };
        (inst.magic == INSTANCE_MAGIC).then_some(inst)
    }
}

impl<M> Drop for Claimed<M> {
    fn drop(&mut self) {
        registry::INSTANCES.release(self.c as *const ());
    }
}

fn fail(call: Call, version: Version, e: FmuError, inst_state: &mut State, log: &Logger) -> Status {
    log.error(&format!("{}: {}", call.name_in(version), e.message));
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

/// Run `f` on the instance with every check of the module's contract. Safe for any `c`: the
/// registry decides whether it is an instance, and claims it for the call. `shown` writes the
/// call with its arguments for `logFmiCalls` (only evaluated when that category is on; it is
/// told the instance's standard, which names some functions differently).
pub(crate) fn with<M: FmuModel>(
    c: Component,
    call: Call,
    shown: impl FnOnce(Version) -> String,
    f: impl FnOnce(&mut Instance<M>) -> Result<Status, FmuError>,
) -> Status {
    let Ok(mut claim) = Claimed::<M>::new(c) else {
        return Status::Error;
    };
    let Some(inst) = claim.instance() else {
        return Status::Error;
    };
    let p: *mut Instance<M> = inst;
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `p` is the claimed instance; nothing else holds it during the call.
        let inst = unsafe { &mut *p };
        if inst.log.enabled(Category::Calls) {
            inst.log
                .log(Status::Ok, Category::Calls, &shown(inst.version));
        }
        if !call.allowed_in(inst.state) {
            let e = FmuError::new(format!("not allowed in state {:?}", inst.state));
            return fail(call, inst.version, e, &mut inst.state, &inst.log);
        }
        match f(inst) {
            Ok(s) => s,
            Err(e) => fail(call, inst.version, e, &mut inst.state, &inst.log),
        }
    }));
    result.unwrap_or_else(|panic| {
        // SAFETY: as above; the closure that held the borrow has unwound.
        let inst = unsafe { &mut *p };
        let e = FmuError {
            fatal: true,
            message: format!("internal error (panic): {}", panic_message(&*panic)),
        };
        fail(call, inst.version, e, &mut inst.state, &inst.log)
    })
}

/// The master's array for the call log: `[a, b, …]`, at most 16 elements, `null` for null.
///
/// # Safety
///
/// As for [`slice`].
pub(crate) unsafe fn shown_array<T: std::fmt::Debug>(ptr: *const T, n: usize) -> String {
    const MOST: usize = 16;
    if ptr.is_null() {
        return "null".into();
    }
    // SAFETY: non-null; the master's array of `n` elements by the caller's contract.
    let all = unsafe { std::slice::from_raw_parts(ptr, n) };
    let head: Vec<String> = all.iter().take(MOST).map(|x| format!("{x:?}")).collect();
    let more = if n > MOST { ", …" } else { "" };
    format!("[{}{more}]", head.join(", "))
}

/// The master's array of `n` elements at `ptr` (null refused unless `n` is 0).
///
/// # Safety
///
/// A non-null `ptr` points to `n` initialised elements that stay valid and unchanged for `'a`
/// (FMI 2.0 §2.1.7, FMI 3.0 §2.2.3: the master's arrays have the stated length).
pub(crate) unsafe fn slice<'a, T>(
    ptr: *const T,
    n: usize,
    what: &str,
) -> Result<&'a [T], FmuError> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(FmuError::new(format!("{what} is a null pointer")));
    }
    // SAFETY: non-null, and `n` elements long by the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The master's writable array of `n` elements at `ptr`.
///
/// # Safety
///
/// As for [`slice`], and nothing else reads or writes the array during `'a`.
pub(crate) unsafe fn slice_mut<'a, T>(
    ptr: *mut T,
    n: usize,
    what: &str,
) -> Result<&'a mut [T], FmuError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(FmuError::new(format!("{what} is a null pointer")));
    }
    // SAFETY: as for `slice`, and exclusive by the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// The master's NUL-terminated string at `p`.
///
/// # Safety
///
/// A non-null `p` points to a NUL-terminated string that stays valid for `'a`.
pub(crate) unsafe fn c_str<'a>(p: FmiString, what: &str) -> Result<&'a str, FmuError> {
    if p.is_null() {
        return Err(FmuError::new(format!("{what} is a null pointer")));
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| FmuError::new(format!("{what} is not UTF-8")))
}

mod fmu_state;
mod lifecycle;
mod lock;
mod registry;
mod values;

pub use fmu_state::*;
pub use lifecycle::*;
pub(crate) use values::{same_count, set_values};
