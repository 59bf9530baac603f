//! The FMU state functions of both standards: get, set, free, serialise, deserialise. The
//! serialised bytes are taken as `u8` (FMI 3.0's `fmi3Byte`; FMI 2.0's `fmi2Byte` is a `char`,
//! cast at its call).

use super::*;

const STATE_MAGIC: u64 = 0x4C4D_4243_5354_4154; // "LMBCSTAT"

/// An `fmi2FMUstate`: the model's bytes and the FMI state they were taken in (None when they
/// came from `fmi2DeSerializeFMUstate`).
struct SavedState {
    magic: u64,
    taken_in: Option<State>,
    bytes: Vec<u8>,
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

/// The saved state behind `p`, if the registry knows it (anything else is refused unread).
///
/// # Safety
///
/// No other reference to the state is live during `'a` (the master does not use one FMU state
/// in two calls at once; FMI 2.0 §2.1.8).
unsafe fn saved<'a>(p: FmuStatePtr) -> Result<&'a mut SavedState, FmuError> {
    if !registry::STATES.contains(p as *const ()) {
        return Err(FmuError::new(
            "FMUstate is not a state of this FMU (or freed)",
        ));
    }
    // SAFETY: `p` is a live state made by `store` (the registry says so), and unaliased by the
    // caller's contract.
    let s = unsafe { &mut *(p as *mut SavedState) };
    if s.magic != STATE_MAGIC {
        return Err(FmuError::new(
            "FMUstate is not a state of this FMU (or freed)",
        ));
    }
    Ok(s)
}

/// Put `bytes` into `*state`: a new state if it is null, else the master's state reused.
///
/// # Safety
///
/// `state` is non-null and points to the master's writable `fmi2FMUstate`; as for [`saved`].
unsafe fn store(
    state: *mut FmuStatePtr,
    bytes: Vec<u8>,
    taken_in: Option<State>,
) -> Result<Status, FmuError> {
    // SAFETY: `state` is valid for reads and writes by the caller's contract.
    let slot = unsafe { &mut *state };
    if slot.is_null() {
        let s = Box::new(SavedState {
            magic: STATE_MAGIC,
            taken_in,
            bytes,
        });
        *slot = Box::into_raw(s) as FmuStatePtr;
        registry::STATES.insert(*slot as *const ());
    } else {
        // SAFETY: as for `saved`, by the caller's contract.
        let s = unsafe { saved(*slot) }?;
        s.bytes = bytes;
        s.taken_in = taken_in;
    }
    Ok(Status::Ok)
}

pub unsafe fn get_fmu_state<M: FmuModel>(c: Component, state: *mut FmuStatePtr) -> Status {
    let shown = |v: Version| format!("{}(FMUstate={state:?})", v.fmu_state_function("Get"));
    with::<M>(c, Call::FmuState, shown, |inst| {
        state_offered(inst)?;
        if state.is_null() {
            return Err(FmuError::new("FMUstate is a null pointer"));
        }
        // SAFETY: `state` is non-null (checked) and the master's writable fmi2FMUstate.
        unsafe { store(state, inst.model.save_state(), Some(inst.state)) }
    })
}

/// Restores the model; from `Error` the instance also returns to the state the snapshot was
/// taken in (the standard's way out of an error), else it keeps its state.
pub unsafe fn set_fmu_state<M: FmuModel>(c: Component, state: FmuStatePtr) -> Status {
    let shown = |v: Version| format!("{}(FMUstate={state:?})", v.fmu_state_function("Set"));
    with::<M>(c, Call::FmuState, shown, |inst| {
        state_offered(inst)?;
        // SAFETY: the master does not use this state elsewhere during the call.
        let s = unsafe { saved(state) }?;
        inst.model.restore_state(&s.bytes, &inst.log)?;
        // A restored state may belong to any time: the next step sets the clock.
        inst.expected_time = None;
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
    let shown = |v: Version| format!("{}(FMUstate={state:?})", v.fmu_state_function("Free"));
    with::<M>(c, Call::FmuState, shown, |inst| {
        state_offered(inst)?;
        if state.is_null() {
            return Err(FmuError::new("FMUstate is a null pointer"));
        }
        // SAFETY: non-null (checked): the master's writable fmi2FMUstate.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            return Ok(Status::Ok);
        }
        // SAFETY: the master does not use this state elsewhere during the call.
        let s = unsafe { saved(*slot) }?;
        let _ = registry::STATES.remove(*slot as *const (), false);
        s.magic = FREED_MAGIC;
        // SAFETY: made by `Box::into_raw` in `store`, out of the registry now: the last use.
        drop(unsafe { Box::from_raw(s as *mut SavedState) });
        *slot = std::ptr::null_mut();
        Ok(Status::Ok)
    })
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: Component,
    state: FmuStatePtr,
    size: *mut usize,
) -> Status {
    let shown = |v: Version| {
        format!(
            "{}(FMUstate={state:?})",
            v.fmu_state_function("SerializedSize")
        )
    };
    with::<M>(c, Call::FmuState, shown, |inst| {
        state_offered(inst)?;
        // SAFETY: the master does not use this state elsewhere during the call.
        let s = unsafe { saved(state) }?;
        if size.is_null() {
            return Err(FmuError::new("size is a null pointer"));
        }
        // SAFETY: non-null (checked): the master's writable size_t.
        unsafe { size.write(s.bytes.len()) };
        Ok(Status::Ok)
    })
}

pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Component,
    state: FmuStatePtr,
    out: *mut u8,
    size: usize,
) -> Status {
    let shown = |v: Version| {
        let f = v.fmu_state_function("Serialize");
        format!("{f}(FMUstate={state:?}, size={size})")
    };
    with::<M>(c, Call::FmuState, shown, |inst| {
        state_offered(inst)?;
        // SAFETY: the master does not use this state elsewhere during the call.
        let s = unsafe { saved(state) }?;
        if size < s.bytes.len() {
            return Err(FmuError::new(format!(
                "buffer of {size} bytes, the state needs {}",
                s.bytes.len()
            )));
        }
        // SAFETY: the master's buffer holds `size` ≥ the state's length bytes.
        let dst = unsafe { slice_mut(out, s.bytes.len(), "serializedState") }?;
        dst.copy_from_slice(&s.bytes);
        Ok(Status::Ok)
    })
}

pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: Component,
    bytes: *const u8,
    size: usize,
    state: *mut FmuStatePtr,
) -> Status {
    let shown = |v: Version| {
        let f = v.fmu_state_function("DeSerialize");
        format!("{f}(size={size}, FMUstate={state:?})")
    };
    with::<M>(c, Call::FmuState, shown, |inst| {
        state_offered(inst)?;
        if state.is_null() {
            return Err(FmuError::new("FMUstate is a null pointer"));
        }
        // SAFETY: the master's serialised state of `size` bytes.
        let src = unsafe { slice(bytes, size, "serializedState") }?;
        inst.model.check_state(src)?;
        // SAFETY: `state` is non-null (checked) and the master's writable fmi2FMUstate.
        unsafe { store(state, src.to_vec(), None) }
    })
}
