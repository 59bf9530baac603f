//! One FMI 3.0 Co-Simulation instance driven as [`Slave`](super::Slave) drives an FMI 2.0
//! one: statuses checked, log messages collected, freed on drop. FMI 3.0's log callback is not
//! variadic, so it is a plain Rust function here (passed by pointer, never exported).

use super::library3::Fmi3Library;
use super::slave::{text, LogLine, LogSink, SlaveError};
use std::ffi::{c_char, c_int, c_void, CString};
use std::sync::Arc;

pub struct Slave3 {
    pub lib: Arc<Fmi3Library>,
    pub instance: *mut c_void,
    sink: Box<LogSink>,
    name: String,
}

// SAFETY: an FMI instance may be used from any one thread at a time; `Slave3` is not `Sync`.
unsafe impl Send for Slave3 {}

/// `fmi3LogMessageCallback`: the environment is the slave's `LogSink`.
///
/// # Safety
///
/// `env` is null or the `LogSink` of a live `Slave3`; the strings are NUL-terminated or null.
unsafe extern "C" fn log_message(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the boxed LogSink of a live Slave3 (it outlives its instance).
    let sink = unsafe { &*(env as *const LogSink) };
    // SAFETY: the FMU passes NUL-terminated strings or null.
    let (category, message) = unsafe { (text(category), text(message)) };
    let line = LogLine {
        status,
        category,
        message,
    };
    sink.push("fmi3", line);
}

impl Slave3 {
    /// `fmi3InstantiateCoSimulation` without event mode or intermediate updates.
    pub fn instantiate(
        lib: Arc<Fmi3Library>,
        name: &str,
        token: &str,
        resource_path: Option<&str>,
        logging_on: bool,
        echo: bool,
    ) -> Result<Slave3, SlaveError> {
        let sink = LogSink::new(echo);
        let c_name = CString::new(name).unwrap_or_default();
        let token = CString::new(token).unwrap_or_default();
        let path = resource_path.map(|u| CString::new(u).unwrap_or_default());
        let env = &*sink as *const LogSink as *mut c_void;
        // SAFETY: every pointer is valid for the call; the sink outlives the instance.
        let instance = unsafe {
            (lib.instantiate_co_simulation)(
                c_name.as_ptr(),
                token.as_ptr(),
                path.as_ref().map_or(std::ptr::null(), |u| u.as_ptr()),
                0,
                logging_on as u8,
                0,
                0,
                std::ptr::null(),
                0,
                env,
                Some(log_message),
                None,
            )
        };
        if instance.is_null() {
            let last = sink.all().last().cloned();
            return Err(SlaveError::Instantiate(last.map(|l| l.message)));
        }
        Ok(Slave3 {
            lib,
            instance,
            sink,
            name: name.to_string(),
        })
    }

    /// The instance's name, as it was instantiated.
    pub fn name(&self) -> &str {
        &self.name
    }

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

    /// fmi3EnterInitializationMode at t0 (no stop time), then leave it: Step Mode.
    pub fn initialize(&mut self, start_time: f64) -> Result<(), SlaveError> {
        let c = self.instance;
        // SAFETY: `c` is this live instance.
        unsafe {
            self.check(
                "fmi3EnterInitializationMode",
                (self.lib.enter_initialization_mode)(c, 0, 0.0, start_time, 0, 0.0),
            )?;
            self.check(
                "fmi3ExitInitializationMode",
                (self.lib.exit_initialization_mode)(c),
            )
        }
    }

    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        let n = vr.len();
        // SAFETY: both arrays hold n elements.
        let s =
            unsafe { (self.lib.set_float64)(self.instance, vr.as_ptr(), n, values.as_ptr(), n) };
        self.check("fmi3SetFloat64", s)
    }

    pub fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        let n = vr.len();
        // SAFETY: both arrays hold n elements.
        let s = unsafe {
            (self.lib.get_float64)(self.instance, vr.as_ptr(), n, values.as_mut_ptr(), n)
        };
        self.check("fmi3GetFloat64", s)
    }

    pub fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        let n = vr.len();
        // SAFETY: as for set_real.
        let s = unsafe { (self.lib.set_int32)(self.instance, vr.as_ptr(), n, values.as_ptr(), n) };
        self.check("fmi3SetInt32", s)
    }

    pub fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        let n = vr.len();
        // SAFETY: as for get_real.
        let s =
            unsafe { (self.lib.get_int32)(self.instance, vr.as_ptr(), n, values.as_mut_ptr(), n) };
        self.check("fmi3GetInt32", s)
    }

    pub fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        let bytes: Vec<u8> = values.iter().map(|&b| b as u8).collect();
        let n = vr.len();
        // SAFETY: as for set_real.
        let s = unsafe { (self.lib.set_boolean)(self.instance, vr.as_ptr(), n, bytes.as_ptr(), n) };
        self.check("fmi3SetBoolean", s)
    }

    pub fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        let mut bytes = vec![0u8; values.len()];
        let n = vr.len();
        // SAFETY: as for get_real.
        let s =
            unsafe { (self.lib.get_boolean)(self.instance, vr.as_ptr(), n, bytes.as_mut_ptr(), n) };
        for (b, &x) in values.iter_mut().zip(&bytes) {
            *b = x != 0;
        }
        self.check("fmi3GetBoolean", s)
    }

    /// One step; the FMU's flags must say nothing is pending (limbic's never do) and
    /// `lastSuccessfulTime` must be the step's end.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        let (mut event, mut terminate, mut early) = (1u8, 1u8, 1u8);
        let mut last = f64::NAN;
        // SAFETY: live instance; every output points to a local.
        let s = unsafe {
            (self.lib.do_step)(
                self.instance,
                t,
                h,
                1,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        self.check("fmi3DoStep", s)?;
        if event != 0 || terminate != 0 || early != 0 || last != t + h {
            return Err(SlaveError::Status {
                call: "fmi3DoStep",
                status: 0,
                log: Some(format!(
                    "unexpected outputs: eventHandlingNeeded {event}, terminateSimulation \
                     {terminate}, earlyReturn {early}, lastSuccessfulTime {last} (step ends at {})",
                    t + h
                )),
            });
        }
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), SlaveError> {
        // SAFETY: live instance.
        let s = unsafe { (self.lib.terminate)(self.instance) };
        self.check("fmi3Terminate", s)
    }

    pub fn reset(&mut self) -> Result<(), SlaveError> {
        // SAFETY: live instance.
        let s = unsafe { (self.lib.reset)(self.instance) };
        self.check("fmi3Reset", s)
    }

    /// The instance's state, serialised (get, size, serialise, free).
    pub fn serialize_state(&mut self) -> Result<Vec<u8>, SlaveError> {
        let lib = self.lib.clone();
        let c = self.instance;
        let mut state: *mut c_void = std::ptr::null_mut();
        // SAFETY: the state pointer is ours until freed below; the buffer has `size` bytes.
        unsafe {
            self.check("fmi3GetFMUState", (lib.get_fmu_state)(c, &mut state))?;
            let mut size = 0usize;
            let r = self
                .check(
                    "fmi3SerializedFMUStateSize",
                    (lib.serialized_fmu_state_size)(c, state, &mut size),
                )
                .and_then(|_| {
                    let mut bytes = vec![0u8; size];
                    self.check(
                        "fmi3SerializeFMUState",
                        (lib.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), size),
                    )
                    .map(|_| bytes)
                });
            self.check("fmi3FreeFMUState", (lib.free_fmu_state)(c, &mut state))?;
            r
        }
    }

    /// Restore serialised bytes (deserialise, set, free).
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), SlaveError> {
        let lib = self.lib.clone();
        let c = self.instance;
        let mut state: *mut c_void = std::ptr::null_mut();
        // SAFETY: as for serialize_state.
        unsafe {
            self.check(
                "fmi3DeserializeFMUState",
                (lib.deserialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), &mut state),
            )?;
            let r = self.check("fmi3SetFMUState", (lib.set_fmu_state)(c, state));
            self.check("fmi3FreeFMUState", (lib.free_fmu_state)(c, &mut state))?;
            r
        }
    }
}

impl Drop for Slave3 {
    fn drop(&mut self) {
        // SAFETY: the instance is live and never used after this.
        unsafe { (self.lib.free_instance)(self.instance) };
    }
}
