//! One FMU instance driven safely: every call's status is checked, log messages are collected
//! (and optionally echoed), and the instance is freed on drop.

use super::library::{Fmi2Library, C};
use limbic_fmi::types::{CallbackFunctions, CO_SIMULATION};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::{Arc, Mutex};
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

type SinkFn = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

extern "C" {
    /// The variadic logger, in `csrc/fmi_logger.c`.
    fn limbic_master_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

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

/// Called by the C shim with the formatted message.
///
/// # Safety
///
/// `env` is the `LogSink` this module registered as componentEnvironment (or null); the strings
/// are NUL-terminated or null.
unsafe extern "C" fn deliver_to_sink(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the boxed LogSink of a live Slave (it outlives its instance).
    let sink = unsafe { &*(env as *const LogSink) };
    // SAFETY: the FMU passes NUL-terminated strings or null (FMI 2.0 §2.1.5).
    let (category, message) = unsafe { (text(category), text(message)) };
    let line = LogLine {
        status,
        category,
        message,
    };
    // SAFETY: as above.
    sink.push(&unsafe { text(instance) }, line);
}

pub struct Slave {
    pub lib: Arc<Fmi2Library>,
    pub component: C,
    sink: Box<LogSink>,
    _callbacks: Box<CallbackFunctions>,
}

// SAFETY: an FMI instance may be used from any one thread at a time; `Slave` is not `Sync`.
unsafe impl Send for Slave {}

impl Slave {
    /// `fmi2Instantiate` for Co-Simulation.
    pub fn instantiate(
        lib: Arc<Fmi2Library>,
        name: &str,
        guid: &str,
        resource_uri: Option<&str>,
        logging_on: bool,
        echo: bool,
    ) -> Result<Slave, SlaveError> {
        let sink = LogSink::new(echo);
        let callbacks = Box::new(CallbackFunctions {
            // SAFETY: the shim has exactly the fmi2CallbackLogger prototype.
            logger: Some(limbic_master_logger),
            allocate_memory: Some(calloc_shim),
            free_memory: Some(free_shim),
            step_finished: None,
            component_environment: &*sink as *const LogSink as *mut c_void,
        });
        let name = CString::new(name).unwrap_or_default();
        let guid = CString::new(guid).unwrap_or_default();
        let uri = resource_uri.map(|u| CString::new(u).unwrap_or_default());
        // SAFETY: every pointer is valid for the call; callbacks and sink outlive the instance.
        let component = unsafe {
            (lib.instantiate)(
                name.as_ptr(),
                CO_SIMULATION,
                guid.as_ptr(),
                uri.as_ref().map_or(std::ptr::null(), |u| u.as_ptr()),
                &*callbacks,
                0,
                logging_on as c_int,
            )
        };
        if component.is_null() {
            let last = sink.lines.lock().ok().and_then(|l| l.last().cloned());
            return Err(SlaveError::Instantiate(last.map(|l| l.message)));
        }
        Ok(Slave {
            lib,
            component,
            sink,
            _callbacks: callbacks,
        })
    }

    /// Messages logged so far.
    pub fn log(&self) -> Vec<LogLine> {
        self.sink.all()
    }

    pub fn clear_log(&self) {
        self.sink.clear()
    }

    /// OK and Warning are success (the FMU has logged the warning); anything else is an error.
    pub fn check(&self, call: &'static str, status: c_int) -> Result<(), SlaveError> {
        if status == 0 || status == 1 {
            return Ok(());
        }
        let log = self.log().last().map(|l| l.message.clone());
        Err(SlaveError::Status { call, status, log })
    }

    /// setupExperiment at t0, enter and exit initialisation.
    pub fn initialize(&mut self, start_time: f64) -> Result<(), SlaveError> {
        let c = self.component;
        // SAFETY: `c` is this live instance.
        unsafe {
            self.check(
                "fmi2SetupExperiment",
                (self.lib.setup_experiment)(c, 0, 0.0, start_time, 0, 0.0),
            )?;
            self.check(
                "fmi2EnterInitializationMode",
                (self.lib.enter_initialization_mode)(c),
            )?;
            self.check(
                "fmi2ExitInitializationMode",
                (self.lib.exit_initialization_mode)(c),
            )
        }
    }

    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both arrays hold vr.len() elements.
        let s =
            unsafe { (self.lib.set_real)(self.component, vr.as_ptr(), vr.len(), values.as_ptr()) };
        self.check("fmi2SetReal", s)
    }

    pub fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both arrays hold vr.len() elements.
        let s = unsafe {
            (self.lib.get_real)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetReal", s)
    }

    pub fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError> {
        // SAFETY: as for set_real.
        let s = unsafe {
            (self.lib.set_integer)(self.component, vr.as_ptr(), vr.len(), values.as_ptr())
        };
        self.check("fmi2SetInteger", s)
    }

    pub fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError> {
        // SAFETY: as for get_real.
        let s = unsafe {
            (self.lib.get_integer)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetInteger", s)
    }

    pub fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError> {
        let ints: Vec<c_int> = values.iter().map(|&b| b as c_int).collect();
        // SAFETY: as for set_real.
        let s =
            unsafe { (self.lib.set_boolean)(self.component, vr.as_ptr(), vr.len(), ints.as_ptr()) };
        self.check("fmi2SetBoolean", s)
    }

    pub fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<(), SlaveError> {
        let mut ints: Vec<c_int> = vec![0; values.len()];
        // SAFETY: as for get_real.
        let s = unsafe {
            (self.lib.get_boolean)(self.component, vr.as_ptr(), vr.len(), ints.as_mut_ptr())
        };
        for (b, &i) in values.iter_mut().zip(&ints) {
            *b = i != 0;
        }
        self.check("fmi2GetBoolean", s)
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        // SAFETY: live instance.
        let s = unsafe { (self.lib.do_step)(self.component, t, h, 1) };
        self.check("fmi2DoStep", s)
    }

    pub fn terminate(&mut self) -> Result<(), SlaveError> {
        // SAFETY: live instance.
        let s = unsafe { (self.lib.terminate)(self.component) };
        self.check("fmi2Terminate", s)
    }

    pub fn reset(&mut self) -> Result<(), SlaveError> {
        // SAFETY: live instance.
        let s = unsafe { (self.lib.reset)(self.component) };
        self.check("fmi2Reset", s)
    }

    /// The instance's state, serialised (get, size, serialise, free).
    pub fn serialize_state(&mut self) -> Result<Vec<u8>, SlaveError> {
        let lib = self.lib.clone();
        let c = self.component;
        let mut state: *mut c_void = std::ptr::null_mut();
        // SAFETY: the state pointer is ours until freed below; the buffer has `size` bytes.
        unsafe {
            self.check("fmi2GetFMUstate", (lib.get_fmu_state)(c, &mut state))?;
            let mut size = 0usize;
            let r = self
                .check(
                    "fmi2SerializedFMUstateSize",
                    (lib.serialized_fmu_state_size)(c, state, &mut size),
                )
                .and_then(|_| {
                    let mut bytes = vec![0u8; size];
                    self.check(
                        "fmi2SerializeFMUstate",
                        (lib.serialize_fmu_state)(
                            c,
                            state,
                            bytes.as_mut_ptr() as *mut c_char,
                            size,
                        ),
                    )
                    .map(|_| bytes)
                });
            self.check("fmi2FreeFMUstate", (lib.free_fmu_state)(c, &mut state))?;
            r
        }
    }

    /// Restore serialised bytes (deserialise, set, free).
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), SlaveError> {
        let lib = self.lib.clone();
        let c = self.component;
        let mut state: *mut c_void = std::ptr::null_mut();
        // SAFETY: as for serialize_state.
        unsafe {
            self.check(
                "fmi2DeSerializeFMUstate",
                (lib.deserialize_fmu_state)(
                    c,
                    bytes.as_ptr() as *const c_char,
                    bytes.len(),
                    &mut state,
                ),
            )?;
            let r = self.check("fmi2SetFMUstate", (lib.set_fmu_state)(c, state));
            self.check("fmi2FreeFMUstate", (lib.free_fmu_state)(c, &mut state))?;
            r
        }
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        // SAFETY: the instance is live and never used after this.
        unsafe { (self.lib.free_instance)(self.component) };
    }
}

unsafe extern "C" fn calloc_shim(n: usize, size: usize) -> *mut c_void {
    extern "C" {
        fn calloc(n: usize, size: usize) -> *mut c_void;
    }
    // SAFETY: libc's calloc accepts any sizes (null when it cannot allocate).
    unsafe { calloc(n, size) }
}

unsafe extern "C" fn free_shim(p: *mut c_void) {
    extern "C" {
        fn free(p: *mut c_void);
    }
    // SAFETY: `p` is null or came from calloc_shim (the FMU frees only what it allocated).
    unsafe { free(p) }
}
