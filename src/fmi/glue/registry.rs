//! The live instances and FMU states handed out to the master, by address.
//!
//! A pointer the master passes back is dereferenced only after it is found here, so a freed,
//! foreign or corrupted pointer is refused without being read through (reading a freed
//! allocation to check a magic number would be undefined behaviour, and can crash when the
//! memory has been returned to the system). The sets are the library's only shared state; they
//! hold addresses, nothing else.

use std::collections::BTreeSet;
use std::sync::Mutex;

pub(super) struct Registry(Mutex<BTreeSet<usize>>);

impl Registry {
    pub(super) const fn new() -> Self {
        Registry(Mutex::new(BTreeSet::new()))
    }

    fn set(&self) -> std::sync::MutexGuard<'_, BTreeSet<usize>> {
        // Nothing panics while the lock is held; a poisoned set is still a valid set.
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub(super) fn insert(&self, p: *const ()) {
        self.set().insert(p as usize);
    }

    /// Removes `p`; false if it was not live.
    pub(super) fn remove(&self, p: *const ()) -> bool {
        self.set().remove(&(p as usize))
    }

    pub(super) fn contains(&self, p: *const ()) -> bool {
        !p.is_null() && self.set().contains(&(p as usize))
    }
}

/// Instances made by `fmi2Instantiate` and not yet freed.
pub(super) static INSTANCES: Registry = Registry::new();
/// FMU states made by `fmi2GetFMUstate` / `fmi2DeSerializeFMUstate` and not yet freed.
pub(super) static STATES: Registry = Registry::new();
