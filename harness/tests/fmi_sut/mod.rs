//! The system under test of the FMI fuzz test (`fuzz_fmi.rs`): one controller FMU instance
//! driven through the raw C functions, with the FMU states and serialised states it holds.

use super::common::*;
use super::fmi_reference::*;
use limbic_controller_fmu::variables as v;
use limbic_harness::master::{Fmi2Library, Slave, UnpackedFmu};
use std::ffi::{c_char, c_int, c_void, CString};
use std::ptr::{null, null_mut};
use std::sync::{Arc, OnceLock};

/// The system under test: one instance of the controller FMU, the FMU states the test holds
/// (the freed ones kept as the dangling values they became), the serialised states, the last
/// freed instance pointer.
pub struct Sut {
    pub lib: Arc<Fmi2Library>,
    pub fmu: &'static UnpackedFmu,
    pub slave: Option<Slave>,
    /// Every state taken, and whether it is still alive.
    pub states: Vec<(*mut c_void, bool)>,
    pub serialized: Vec<Vec<u8>>,
    pub freed_instance: Option<*mut c_void>,
    pub fresh: &'static [u8],
    /// The FMI state before the next call (the reference's after the last one).
    pub s: S,
}

/// What the run covered: (state, call, status) triples, and the calls made.
pub static COVERAGE: std::sync::Mutex<(std::collections::BTreeSet<String>, u64)> =
    std::sync::Mutex::new((std::collections::BTreeSet::new(), 0));

/// θ̇'s declared bound in the cart-pole task (`models/cartpole.json`): the fuzzer's
/// out-of-range value lies just past it.
const THETA_DOT_MAX: f64 = 80.0;

pub fn cover(s: S, t: &T, status: c_int) {
    let name = format!("{t:?}");
    let call = name.split([' ', '(', '{']).next().unwrap_or("").to_string();
    if let Ok(mut c) = COVERAGE.lock() {
        c.0.insert(format!("{s:?} {call} -> {status}"));
        c.1 += 1;
    }
}

/// Print the coverage (for docs/results.md) and check that the run reached every state.
pub fn report_coverage() {
    let c = COVERAGE.lock().unwrap();
    let states: std::collections::BTreeSet<&str> =
        c.0.iter().filter_map(|k| k.split(' ').next()).collect();
    let accepted = c.0.iter().filter(|k| k.ends_with("-> 0")).count();
    println!(
        "fuzz: {} calls, {} distinct (state, call, status) triples ({accepted} accepted), states {states:?}",
        c.1,
        c.0.len()
    );
    if std::env::var("FUZZ_VERBOSE").is_ok() {
        for k in &c.0 {
            println!("  {k}");
        }
    }
    for s in [
        "Instantiated",
        "InitializationMode",
        "StepComplete",
        "Terminated",
        "Error",
    ] {
        assert!(states.contains(s), "the fuzz run never reached {s}");
    }
}

pub fn fixture() -> &'static (UnpackedFmu, Vec<u8>) {
    static FMU: OnceLock<(UnpackedFmu, Vec<u8>)> = OnceLock::new();
    FMU.get_or_init(|| {
        let fmu = unpacked(&small_task(), "fuzz_fmi");
        let lib = library(&fmu);
        let fresh = slave(&lib, &fmu).serialize_state().unwrap();
        (fmu, fresh)
    })
}

impl Sut {
    pub fn c(&self) -> *mut c_void {
        self.slave.as_ref().unwrap().component
    }

    pub fn snapshot(&mut self) -> Vec<u8> {
        self.slave.as_mut().unwrap().serialize_state().unwrap()
    }

    /// A pointer that is not a live state: `p` if it is not live now (the allocator may have
    /// given its address to a newer state), else the address of a local.
    pub fn dead(&self, p: *mut c_void, local: &mut u64) -> *mut c_void {
        if self.states.iter().any(|&(q, alive)| alive && q == p) {
            local as *mut u64 as *mut c_void
        } else {
            p
        }
    }

    /// State `i` (modulo the count), or a dangling or foreign pointer for a freed one.
    pub fn state(&self, i: u8, local: &mut u64) -> Option<(usize, *mut c_void)> {
        if self.states.is_empty() {
            return None;
        }
        let k = i as usize % self.states.len();
        let (p, alive) = self.states[k];
        Some((k, if alive { p } else { self.dead(p, local) }))
    }

    pub fn call(&mut self, t: &T) -> c_int {
        let lib = self.lib.clone();
        let c = self.c();
        let mut local = 0u64;
        // SAFETY: every pointer passed is valid for the call, or null, or one the library must
        // refuse without reading through (that is what is tested); arrays have the lengths given.
        unsafe {
            match *t {
                T::Setup { valid } => {
                    let start = if valid { 0.0 } else { f64::NAN };
                    (lib.setup_experiment)(c, 0, 0.0, start, 0, 0.0)
                }
                T::EnterInit => (lib.enter_initialization_mode)(c),
                T::ExitInit => (lib.exit_initialization_mode)(c),
                T::Terminate => (lib.terminate)(c),
                T::Reset => (lib.reset)(c),
                T::Churn => {
                    let old = self.c();
                    self.slave = None;
                    self.slave = Some(slave(&self.lib, self.fmu));
                    self.freed_instance = (old != self.c()).then_some(old);
                    OK
                }
                T::DebugLogging { known, on } => {
                    let name =
                        CString::new(if known { "logEvents" } else { "logNothing" }).unwrap();
                    let names = [name.as_ptr()];
                    (lib.set_debug_logging)(c, on as c_int, 1, names.as_ptr())
                }
                T::SetObservation {
                    value,
                    null: no_array,
                } => {
                    let x: Vec<f64> = (0..5)
                        .map(|i| {
                            if i == 2 {
                                value.real(0.5, THETA_DOT_MAX)
                            } else {
                                HANGING[i]
                            }
                        })
                        .collect();
                    let vrs: Vec<u32> = (0..5).collect();
                    let p = if no_array { null() } else { x.as_ptr() };
                    (lib.set_real)(c, vrs.as_ptr(), 5, p)
                }
                T::SetReward { value } => {
                    let x = [value.real(-1.0, 1.0)];
                    (lib.set_real)(c, &5, 1, x.as_ptr())
                }
                T::SetExplorationStd { valid } => {
                    let x = [if valid { 0.2 } else { -0.1 }];
                    (lib.set_real)(c, &v::EXPLORATION_STD, 1, x.as_ptr())
                }
                T::SetOutput => (lib.set_real)(c, &v::EMOTION, 1, [0.5].as_ptr()),
                T::SetUnknown => (lib.set_real)(c, &UNKNOWN, 1, [0.5].as_ptr()),
                T::SetSeed { valid } => {
                    let x = [if valid { 7 } else { -3 }];
                    (lib.set_integer)(c, &v::SEED, 1, x.as_ptr())
                }
                T::SetEpisodeEnd(b) => {
                    (lib.set_boolean)(c, &v::EPISODE_END, 1, [b as c_int].as_ptr())
                }
                T::GetReal { vr, null: n } => {
                    let mut x = [0.0];
                    let p = if n { null_mut() } else { x.as_mut_ptr() };
                    (lib.get_real)(c, &vr, 1, p)
                }
                T::GetInteger { vr } => (lib.get_integer)(c, &vr, 1, [0].as_mut_ptr()),
                T::GetBoolean { vr } => (lib.get_boolean)(c, &vr, 1, [0].as_mut_ptr()),
                T::GetString { n } => {
                    let mut s: *const c_char = null();
                    (lib.get_string)(c, &0, n, &mut s)
                }
                T::DoStep { time, step } => (lib.do_step)(c, time, step, 1),
                T::CancelStep => (lib.cancel_step)(c),
                T::Unsupported(k) => {
                    let vr = [0u32];
                    let order = [1 as c_int];
                    let mut x = [0.0];
                    match k {
                        0 => (lib.get_directional_derivative)(
                            c,
                            vr.as_ptr(),
                            1,
                            vr.as_ptr(),
                            1,
                            [1.0].as_ptr(),
                            x.as_mut_ptr(),
                        ),
                        1 => (lib.set_real_input_derivatives)(
                            c,
                            vr.as_ptr(),
                            1,
                            order.as_ptr(),
                            [1.0].as_ptr(),
                        ),
                        _ => (lib.get_real_output_derivatives)(
                            c,
                            vr.as_ptr(),
                            1,
                            order.as_ptr(),
                            x.as_mut_ptr(),
                        ),
                    }
                }
                T::GetStatus(k) => {
                    let (mut st, mut re, mut int, mut b) =
                        (0 as c_int, 0.0, 0 as c_int, 0 as c_int);
                    let mut s: *const c_char = null();
                    match k {
                        0 => (lib.get_status)(c, 0, &mut st),
                        1 => (lib.get_status)(c, 1, &mut st),
                        2 => (lib.get_real_status)(c, 0, &mut re),
                        3 => (lib.get_integer_status)(c, 0, &mut int),
                        4 => (lib.get_string_status)(c, 2, &mut s),
                        5 => (lib.get_real_status)(c, 2, &mut re),
                        6 => (lib.get_boolean_status)(c, 3, &mut b),
                        _ => (lib.get_boolean_status)(c, 0, &mut b),
                    }
                }
                T::GetState => {
                    let mut p = null_mut();
                    let s = (lib.get_fmu_state)(c, &mut p);
                    if s == OK {
                        self.states.push((p, true));
                    }
                    s
                }
                T::SetState(i) | T::FreeState(i) => {
                    let free = matches!(t, T::FreeState(_));
                    if self.states.is_empty() {
                        return if free {
                            let mut p = null_mut();
                            (lib.free_fmu_state)(c, &mut p)
                        } else {
                            (lib.set_fmu_state)(c, null_mut())
                        };
                    }
                    let (k, mut p) = self.state(i, &mut local).unwrap();
                    if free {
                        let s = (lib.free_fmu_state)(c, &mut p);
                        if s == OK {
                            self.states[k].1 = false;
                        }
                        s
                    } else {
                        (lib.set_fmu_state)(c, p)
                    }
                }
                T::Serialize { state, short } => {
                    if self.states.is_empty() {
                        return (lib.serialize_fmu_state)(
                            c,
                            null_mut(),
                            [0 as c_char; 8].as_mut_ptr(),
                            8,
                        );
                    }
                    let (_, p) = self.state(state, &mut local).unwrap();
                    let mut size = 0usize;
                    if (lib.serialized_fmu_state_size)(c, p, &mut size) != OK {
                        size = 64;
                    }
                    let size = if short { size / 2 } else { size };
                    let mut buf = vec![0u8; size];
                    let s = (lib.serialize_fmu_state)(c, p, buf.as_mut_ptr() as *mut c_char, size);
                    if s == OK {
                        self.serialized.push(buf);
                    }
                    s
                }
                T::Deserialize(b) => {
                    let pick = |i: u8| {
                        self.serialized
                            .get(i as usize % self.serialized.len().max(1))
                    };
                    let bytes: Vec<u8> = match (b, self.serialized.is_empty()) {
                        (Bytes::Garbage(_), _) | (_, true) => {
                            let seed = match b {
                                Bytes::Garbage(seed) => seed,
                                _ => 0x9E37_79B9_7F4A_7C15,
                            };
                            let mut x = seed | 1;
                            (0..256)
                                .map(|_| {
                                    x ^= x << 13;
                                    x ^= x >> 7;
                                    x ^= x << 17;
                                    x as u8
                                })
                                .collect()
                        }
                        (Bytes::Valid(i), false) => pick(i).unwrap().clone(),
                        (Bytes::BitFlip(i, bit), false) => {
                            let mut x = pick(i).unwrap().clone();
                            let bit = bit as usize % (8 * x.len());
                            x[bit / 8] ^= 1 << (bit % 8);
                            x
                        }
                        (Bytes::Truncated(i, n), false) => {
                            let x = pick(i).unwrap();
                            x[..n as usize % x.len()].to_vec()
                        }
                    };
                    let mut p = null_mut();
                    let s = (lib.deserialize_fmu_state)(
                        c,
                        bytes.as_ptr() as *const c_char,
                        bytes.len(),
                        &mut p,
                    );
                    if s == OK {
                        self.states.push((p, true));
                    }
                    s
                }
                T::NotAnInstance(which, f) => {
                    let p = match (which, self.freed_instance) {
                        (Pointer::Null, _) => null_mut(),
                        (Pointer::Freed, Some(p)) if p != c => p,
                        _ => &mut local as *mut u64 as *mut c_void,
                    };
                    match f % 4 {
                        0 => (lib.do_step)(p, 0.0, DT, 1),
                        1 => (lib.get_real)(p, &0, 1, [0.0].as_mut_ptr()),
                        2 => (lib.reset)(p),
                        _ => {
                            let mut q = null_mut();
                            (lib.get_fmu_state)(p, &mut q)
                        }
                    }
                }
            }
        }
    }
}
