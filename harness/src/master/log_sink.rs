//! Where an FMU's log messages go, for a slave of either standard: a sink that keeps the newest
//! lines (and echoes them when asked), and the two standards' callbacks that fill it (FMI 2.0's
//! through the variadic C shim, FMI 3.0's directly).

use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::Mutex;

/// A message the FMU sent to the logger, after printf formatting.
#[derive(Debug, Clone, PartialEq)]
pub struct LogLine {
    pub status: i32,
    pub category: String,
    pub message: String,
}

/// The most log lines a sink keeps (the newest ones).
pub const MAX_LOG_LINES: usize = 10_000;

/// Where the logger callback puts messages: the instance's componentEnvironment. `deliver` comes
/// first: the C shim reads it at
/// `env` and calls it with the formatted message, so that no Rust function needs an exported
/// C name (an exported name would leak out of every shared library that links the harness,
/// such as the plant FMU's).
#[repr(C)]
pub struct LogSink {
    deliver: SinkFn,
    pub lines: Mutex<Vec<LogLine>>,
    pub echo: bool,
}

impl LogSink {
    pub fn new(echo: bool) -> Box<LogSink> {
        Box::new(LogSink {
            deliver: deliver_to_sink,
            lines: Mutex::new(Vec::new()),
            echo,
        })
    }

    /// Keep a message (and echo it to stderr when asked).
    pub fn push(&self, instance: &str, line: LogLine) {
        if self.echo {
            eprintln!(
                "[{instance}] {} {}: {}",
                line.status, line.category, line.message
            );
        }
        if let Ok(mut lines) = self.lines.lock() {
            // A long run that warns every step must not grow without bound: the older half goes.
            if lines.len() >= MAX_LOG_LINES {
                lines.drain(..MAX_LOG_LINES / 2);
            }
            lines.push(line);
        }
    }

    pub fn all(&self) -> Vec<LogLine> {
        self.lines.lock().map(|l| l.clone()).unwrap_or_default()
    }

    pub fn clear(&self) {
        if let Ok(mut l) = self.lines.lock() {
            l.clear();
        }
    }
}

/// FMI 2.0's callback as the C shim calls it (`csrc/fmi_logger.c`), with the message formatted.
type SinkFn = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

/// # Safety
///
/// `p` is null or a NUL-terminated string.
pub(super) unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: non-null and NUL-terminated by the caller's contract.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Keep a message the FMU passed as C strings in the sink at `env`.
///
/// # Safety
///
/// `env` is null or the `LogSink` of a live slave (it outlives its instance); the strings are
/// NUL-terminated or null (FMI 2.0 §2.1.5, FMI 3.0 §2.3.1).
unsafe fn deliver(
    env: *mut c_void,
    instance: &str,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the boxed LogSink of a live slave, by the caller's contract.
    let sink = unsafe { &*(env as *const LogSink) };
    // SAFETY: NUL-terminated or null, by the caller's contract.
    let (category, message) = unsafe { (text(category), text(message)) };
    let line = LogLine {
        status,
        category,
        message,
    };
    sink.push(instance, line);
}

/// Called by FMI 2.0's C shim with the formatted message.
///
/// # Safety
///
/// As for [`deliver`]; `instance` is NUL-terminated or null.
unsafe extern "C" fn deliver_to_sink(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the caller's contract, passed on.
    unsafe { deliver(env, &text(instance), status, category, message) }
}

/// `fmi3LogMessageCallback`: the environment is the slave's `LogSink`.
///
/// # Safety
///
/// As for [`deliver`].
pub(super) unsafe extern "C" fn log_message(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the caller's contract, passed on.
    unsafe { deliver(env, "fmi3", status, category, message) }
}
