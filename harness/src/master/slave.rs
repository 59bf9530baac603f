//! One FMI 2.0 instance driven safely: every call's status is checked, log messages are
//! collected (and optionally echoed: [`super::log_sink`]), and the instance is freed on drop.
//! What it does as an FMI 3.0 [`Slave3`](super::Slave3) does is shared ([`super::calls`]).

use super::calls::{check_status, restore_state, serialize_state, StateFunctions};
use super::library::{Fmi2Library, C};
use super::log_sink::LogSink;
use limbic_fmi::types::{CallbackFunctions, CO_SIMULATION};
use std::ffi::{c_char, c_int, c_void, CString};
use std::sync::Arc;

pub use super::calls::SlaveError;
pub use super::log_sink::{LogLine, MAX_LOG_LINES};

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
        check_status(&self.sink, call, status)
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
        serialize_state(self)
    }

    /// Restore serialised bytes (deserialise, set, free).
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), SlaveError> {
        restore_state(self, bytes)
    }
}

impl StateFunctions for Slave {
    const NAMES: [&'static str; 6] = [
        "fmi2GetFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SerializeFMUstate",
        "fmi2FreeFMUstate",
        "fmi2DeSerializeFMUstate",
        "fmi2SetFMUstate",
    ];
    fn check(&self, call: &'static str, status: c_int) -> Result<(), SlaveError> {
        Slave::check(self, call, status)
    }
    unsafe fn get(&self, state: *mut *mut c_void) -> c_int {
        // SAFETY: the caller's contract; `component` is this live instance.
        unsafe { (self.lib.get_fmu_state)(self.component, state) }
    }
    unsafe fn size(&self, state: *mut c_void, size: *mut usize) -> c_int {
        // SAFETY: as above.
        unsafe { (self.lib.serialized_fmu_state_size)(self.component, state, size) }
    }
    unsafe fn serialize(&self, state: *mut c_void, bytes: *mut u8, size: usize) -> c_int {
        // SAFETY: as above (fmi2Byte is a char: a byte is a byte).
        unsafe { (self.lib.serialize_fmu_state)(self.component, state, bytes as *mut c_char, size) }
    }
    unsafe fn deserialize(&self, bytes: *const u8, size: usize, state: *mut *mut c_void) -> c_int {
        // SAFETY: as above.
        unsafe {
            (self.lib.deserialize_fmu_state)(self.component, bytes as *const c_char, size, state)
        }
    }
    unsafe fn set(&self, state: *mut c_void) -> c_int {
        // SAFETY: as above.
        unsafe { (self.lib.set_fmu_state)(self.component, state) }
    }
    unsafe fn free(&self, state: *mut *mut c_void) -> c_int {
        // SAFETY: as above.
        unsafe { (self.lib.free_fmu_state)(self.component, state) }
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
