//! The live instances and FMU states handed out to the master, by address.
//!
//! A pointer the master passes back is dereferenced only after it is found here, so a freed,
//! foreign or corrupted pointer is refused without being read through (reading a freed
//! allocation to check a magic number would be undefined behaviour, and can crash when the
//! memory has been returned to the system). An instance is also *claimed* for the length of
//! each call: a second call on the same instance while one runs (from another thread, or from
//! the master's logger callback) is refused instead of aliasing the first call's `&mut`. The
//! sets are the library's only shared state; they hold addresses and that flag, nothing else.

use super::lock::Lock;
use std::collections::BTreeMap;

/// Address → whether a call holds it now.
pub(super) struct Registry(Lock<BTreeMap<usize, bool>>);

/// Why an address could not be claimed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Refused {
    /// Null, freed, or never handed out.
    NotLive,
    /// Live, but another call on it has not returned.
    Busy,
}

impl Registry {
    pub(super) const fn new() -> Self {
        Registry(Lock::new(BTreeMap::new()))
    }

    pub(super) fn insert(&self, p: *const ()) {
        self.0.with(|map| map.insert(p as usize, false));
    }

    /// Removes `p` if it is live and no call holds it (or the caller's own claim does, `claimed`).
    pub(super) fn remove(&self, p: *const (), claimed: bool) -> Result<(), Refused> {
        self.0.with(|map| match map.get(&(p as usize)) {
            None => Err(Refused::NotLive),
            Some(&busy) if busy != claimed => Err(Refused::Busy),
            Some(_) => {
                map.remove(&(p as usize));
                if map.is_empty() {
                    // An emptied map keeps its root node; a host that unloads the library
                    // after freeing everything would see it leak (valgrind: definitely lost).
                    *map = BTreeMap::new();
                }
                Ok(())
            }
        })
    }

    pub(super) fn contains(&self, p: *const ()) -> bool {
        !p.is_null() && self.0.with(|map| map.contains_key(&(p as usize)))
    }

    /// Marks `p` as held by the calling function, if it is live and free.
    pub(super) fn claim(&self, p: *const ()) -> Result<(), Refused> {
        self.0.with(|map| match map.get_mut(&(p as usize)) {
            None => Err(Refused::NotLive),
            Some(busy) if *busy => Err(Refused::Busy),
            Some(busy) => {
                *busy = true;
                Ok(())
            }
        })
    }

    pub(super) fn release(&self, p: *const ()) {
        self.0.with(|map| {
            if let Some(busy) = map.get_mut(&(p as usize)) {
                *busy = false;
            }
        })
    }
}

/// Instances made by `fmi2Instantiate` and not yet freed.
pub(super) static INSTANCES: Registry = Registry::new();
/// FMU states made by `fmi2GetFMUstate` / `fmi2DeSerializeFMUstate` and not yet freed (never
/// claimed: they are only read, inside a call that holds its instance).
pub(super) static STATES: Registry = Registry::new();

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_claimed_address_is_refused_until_released_and_cannot_be_removed_by_another() {
        let r = Registry::new();
        let (a, b) = (0x1000 as *const (), 0x2000 as *const ());
        assert_eq!(r.claim(a), Err(Refused::NotLive));
        r.insert(a);
        assert_eq!(r.claim(a), Ok(()));
        // A second call while the first runs (another thread, or the master's logger calling
        // back into the FMU) is refused instead of aliasing the first call's instance.
        assert_eq!(r.claim(a), Err(Refused::Busy));
        assert_eq!(
            r.remove(a, false),
            Err(Refused::Busy),
            "freed under a running call"
        );
        r.release(a);
        assert_eq!(r.claim(a), Ok(()));
        assert_eq!(r.remove(a, true), Ok(()), "the claim's holder frees it");
        assert_eq!(r.claim(a), Err(Refused::NotLive), "freed stays refused");
        assert!(!r.contains(b) && !r.contains(std::ptr::null()));
        r.insert(b);
        assert_eq!(r.remove(b, false), Ok(()));
        assert_eq!(r.remove(b, false), Err(Refused::NotLive), "freed twice");
    }
}
