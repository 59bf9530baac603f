//! The registry's lock: a pthread mutex on Unix rather than std's futex-based `Mutex`. The
//! exclusion is the same; the difference is that valgrind's race detectors (helgrind, DRD)
//! understand pthread locks and not raw futexes, so a C host that drives the FMU from several
//! threads can be checked for data races with the library's own locking visible to them.

use std::cell::UnsafeCell;

pub(super) struct Lock<T> {
    #[cfg(unix)]
    mutex: UnsafeCell<libc::pthread_mutex_t>,
    #[cfg(not(unix))]
    mutex: std::sync::Mutex<()>,
    value: UnsafeCell<T>,
}

// SAFETY: `value` is only reached through `with`, which holds the mutex for the whole access.
unsafe impl<T: Send> Sync for Lock<T> {}
// SAFETY: as above; the mutex itself may move between threads while unlocked.
unsafe impl<T: Send> Send for Lock<T> {}

/// Unlocks when dropped, so that the lock is released even if the critical section unwinds.
#[cfg(unix)]
struct Unlock<'a>(&'a UnsafeCell<libc::pthread_mutex_t>);

#[cfg(unix)]
impl Drop for Unlock<'_> {
    fn drop(&mut self) {
        // SAFETY: this thread locked the mutex in `with`; it is a static, never moved.
        unsafe { libc::pthread_mutex_unlock(self.0.get()) };
    }
}

impl<T> Lock<T> {
    pub(super) const fn new(value: T) -> Self {
        Lock {
            #[cfg(unix)]
            mutex: UnsafeCell::new(libc::PTHREAD_MUTEX_INITIALIZER),
            #[cfg(not(unix))]
            mutex: std::sync::Mutex::new(()),
            value: UnsafeCell::new(value),
        }
    }

    /// Run `f` on the value with the lock held.
    pub(super) fn with<R>(&self, f: impl FnOnce(&mut T) -> R) -> R {
        #[cfg(unix)]
        let _held = {
            // SAFETY: a default (non-recursive) mutex, initialised statically, never moved while
            // in use (the registries are statics); `Unlock` releases it on this thread.
            unsafe { libc::pthread_mutex_lock(self.mutex.get()) };
            Unlock(&self.mutex)
        };
        #[cfg(not(unix))]
        let _held = self.mutex.lock().unwrap_or_else(|e| e.into_inner());
        // SAFETY: the lock is held until `_held` drops after `f`: no other access exists.
        f(unsafe { &mut *self.value.get() })
    }
}
