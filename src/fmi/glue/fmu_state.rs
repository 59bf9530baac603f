//! The FMU state functions: get, set, free, serialise, deserialise.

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

unsafe fn saved<'a>(p: FmuStatePtr) -> Result<&'a mut SavedState, FmuError> {
    if !registry::STATES.contains(p as *const ()) {
        return Err(FmuError::new(
            "FMUstate is not a state of this FMU (or freed)",
        ));
    }
    // SAFETY: `p` is a live state made by `store` (the registry says so).
    let s = unsafe { &mut *(p as *mut SavedState) };
    if s.magic != STATE_MAGIC {
        return Err(FmuError::new(
            "FMUstate is not a state of this FMU (or freed)",
        ));
    }
    Ok(s)
}

/// Put `bytes` into `*state`: a new state if it is null, else the master's state reused.
unsafe fn store(
    state: *mut FmuStatePtr,
    bytes: Vec<u8>,
    taken_in: Option<State>,
) -> Result<Status, FmuError> {
    if (*state).is_null() {
        let s = Box::new(SavedState {
            magic: STATE_MAGIC,
            taken_in,
            bytes,
        });
        *state = Box::into_raw(s) as FmuStatePtr;
        registry::STATES.insert(*state as *const ());
    } else {
        let s = saved(*state)?;
        s.bytes = bytes;
        s.taken_in = taken_in;
    }
    Ok(Status::Ok)
}

pub unsafe fn get_fmu_state<M: FmuModel>(c: Component, state: *mut FmuStatePtr) -> Status {
    with::<M>(c, Call::FmuState, |inst| {
        state_offered(inst)?;
        if state.is_null() {
            return Err(FmuError::new("FMUstate is a null pointer"));
        }
        store(state, inst.model.save_state(), Some(inst.state))
    })
}

/// Restores the model; from `Error` the instance also returns to the state the snapshot was
/// taken in (the standard's way out of an error), else it keeps its state.
pub unsafe fn set_fmu_state<M: FmuModel>(c: Component, state: FmuStatePtr) -> Status {
    with::<M>(c, Call::FmuState, |inst| {
        state_offered(inst)?;
        let s = saved(state)?;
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
    with::<M>(c, Call::FmuState, |inst| {
        state_offered(inst)?;
        if state.is_null() {
            return Err(FmuError::new("FMUstate is a null pointer"));
        }
        if (*state).is_null() {
            return Ok(Status::Ok);
        }
        let s = saved(*state)?;
        registry::STATES.remove(*state as *const ());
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
        store(state, src.to_vec(), None)
    })
}
