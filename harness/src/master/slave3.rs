//! One FMI 3.0 Co-Simulation instance driven as [`Slave`](super::Slave) drives an FMI 2.0
//! one, with the same shared parts ([`super::calls`], [`super::log_sink`]): statuses checked,
//! log messages collected, freed on drop. FMI 3.0's log callback is not variadic, so it is a
//! plain Rust function (passed by pointer, never exported).

use super::calls::{check_status, restore_state, serialize_state, SlaveError, StateFunctions};
use super::library3::Fmi3Library;
use super::log_sink::{log_message, LogLine, LogSink};
use std::ffi::{c_int, c_void, CString};
use std::sync::Arc;

pub struct Slave3 {
    pub lib: Arc<Fmi3Library>,
    pub instance: *mut c_void,
    sink: Box<LogSink>,
    name: String,
}

// SAFETY: an FMI instance may be used from any one thread at a time; `Slave3` is not `Sync`.
unsafe impl Send for Slave3 {}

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
        check_status(&self.sink, call, status)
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
        serialize_state(self)
    }

    /// Restore serialised bytes (deserialise, set, free).
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<(), SlaveError> {
        restore_state(self, bytes)
    }
}

impl StateFunctions for Slave3 {
    const NAMES: [&'static str; 6] = [
        "fmi3GetFMUState",
        "fmi3SerializedFMUStateSize",
        "fmi3SerializeFMUState",
        "fmi3FreeFMUState",
        "fmi3DeserializeFMUState",
        "fmi3SetFMUState",
    ];
    fn check(&self, call: &'static str, status: c_int) -> Result<(), SlaveError> {
        Slave3::check(self, call, status)
    }
    unsafe fn get(&self, state: *mut *mut c_void) -> c_int {
        // SAFETY: the caller's contract; `instance` is this live instance.
        unsafe { (self.lib.get_fmu_state)(self.instance, state) }
    }
    unsafe fn size(&self, state: *mut c_void, size: *mut usize) -> c_int {
        // SAFETY: as above.
        unsafe { (self.lib.serialized_fmu_state_size)(self.instance, state, size) }
    }
    unsafe fn serialize(&self, state: *mut c_void, bytes: *mut u8, size: usize) -> c_int {
        // SAFETY: as above.
        unsafe { (self.lib.serialize_fmu_state)(self.instance, state, bytes, size) }
    }
    unsafe fn deserialize(&self, bytes: *const u8, size: usize, state: *mut *mut c_void) -> c_int {
        // SAFETY: as above.
        unsafe { (self.lib.deserialize_fmu_state)(self.instance, bytes, size, state) }
    }
    unsafe fn set(&self, state: *mut c_void) -> c_int {
        // SAFETY: as above.
        unsafe { (self.lib.set_fmu_state)(self.instance, state) }
    }
    unsafe fn free(&self, state: *mut *mut c_void) -> c_int {
        // SAFETY: as above.
        unsafe { (self.lib.free_fmu_state)(self.instance, state) }
    }
}

impl Drop for Slave3 {
    fn drop(&mut self) {
        // SAFETY: the instance is live and never used after this.
        unsafe { (self.lib.free_instance)(self.instance) };
    }
}
