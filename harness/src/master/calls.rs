//! What the FMI 2.0 and FMI 3.0 slaves do alike: a status checked against what the FMU logged
//! ([`SlaveError`]), and the FMU-state round trips (get, size, serialise, free; deserialise,
//! set, free) over either standard's functions ([`StateFunctions`]).

use super::log_sink::LogSink;
use std::ffi::{c_int, c_void};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum SlaveError {
    #[error("{call} returned status {status}{}", last_message(.log))]
    Status {
        call: &'static str,
        status: i32,
        log: Option<String>,
    },
    #[error("fmi2Instantiate failed{}", last_message(.0))]
    Instantiate(Option<String>),
}

fn last_message(m: &Option<String>) -> String {
    m.as_ref().map(|m| format!(": {m}")).unwrap_or_default()
}

/// OK and Warning are success (the FMU has logged the warning); anything else is an error that
/// carries the FMU's last message.
pub(super) fn check_status(
    sink: &LogSink,
    call: &'static str,
    status: c_int,
) -> Result<(), SlaveError> {
    if status == 0 || status == 1 {
        return Ok(());
    }
    let log = sink.all().last().map(|l| l.message.clone());
    Err(SlaveError::Status { call, status, log })
}

/// One standard's FMU-state functions on one live instance, and their names for errors.
pub(super) trait StateFunctions {
    /// get, size, serialise, free, deserialise, set.
    const NAMES: [&'static str; 6];
    fn check(&self, call: &'static str, status: c_int) -> Result<(), SlaveError>;
    /// # Safety
    ///
    /// Each pointer is valid as the standard's function of that name requires.
    unsafe fn get(&self, state: *mut *mut c_void) -> c_int;
    /// # Safety
    ///
    /// As for [`StateFunctions::get`].
    unsafe fn size(&self, state: *mut c_void, size: *mut usize) -> c_int;
    /// # Safety
    ///
    /// As for [`StateFunctions::get`]; `bytes` holds `size` bytes.
    unsafe fn serialize(&self, state: *mut c_void, bytes: *mut u8, size: usize) -> c_int;
    /// # Safety
    ///
    /// As for [`StateFunctions::get`]; `bytes` holds `size` bytes.
    unsafe fn deserialize(&self, bytes: *const u8, size: usize, state: *mut *mut c_void) -> c_int;
    /// # Safety
    ///
    /// As for [`StateFunctions::get`].
    unsafe fn set(&self, state: *mut c_void) -> c_int;
    /// # Safety
    ///
    /// As for [`StateFunctions::get`].
    unsafe fn free(&self, state: *mut *mut c_void) -> c_int;
}

/// The instance's state, serialised (get, size, serialise, free).
pub(super) fn serialize_state<S: StateFunctions>(s: &S) -> Result<Vec<u8>, SlaveError> {
    let [get, size_name, serialize, free, _, _] = S::NAMES;
    let mut state: *mut c_void = std::ptr::null_mut();
    // SAFETY: the state pointer is ours until freed below; the buffer has `size` bytes.
    unsafe {
        s.check(get, s.get(&mut state))?;
        let mut size = 0usize;
        let r = s.check(size_name, s.size(state, &mut size)).and_then(|_| {
            let mut bytes = vec![0u8; size];
            s.check(serialize, s.serialize(state, bytes.as_mut_ptr(), size))
                .map(|_| bytes)
        });
        s.check(free, s.free(&mut state))?;
        r
    }
}

/// Restore serialised bytes (deserialise, set, free).
pub(super) fn restore_state<S: StateFunctions>(s: &S, bytes: &[u8]) -> Result<(), SlaveError> {
    let [_, _, _, free, deserialize, set] = S::NAMES;
    let mut state: *mut c_void = std::ptr::null_mut();
    // SAFETY: as for serialize_state.
    unsafe {
        s.check(
            deserialize,
            s.deserialize(bytes.as_ptr(), bytes.len(), &mut state),
        )?;
        let r = s.check(set, s.set(state));
        s.check(free, s.free(&mut state))?;
        r
    }
}
