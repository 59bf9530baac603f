//! Stateful fuzzing of the controller FMU's FMI 2.0 surface (issue 16): random sequences of
//! every FMI 2.0 function with random arguments — null, freed and foreign pointers, unknown and
//! wrongly typed value references, NaN, ±Inf, huge and out-of-range values, serialised states
//! that are valid, bit-flipped, truncated or garbage — against a reference model of the
//! standard's state table written here, independently of the library's own.
//!
//! Checked after every call: the status is the one the table (and the model description's
//! ranges) allow; a refused call changes nothing the instance would serialise; no panic reached
//! the master (a panic would be `fmi2Fatal` and an "internal error" log line); after
//! `fmi2Reset` the instance serialises to the same bytes as a freshly instantiated one; a state
//! restored with `fmi2SetFMUstate` serialises to the bytes it was taken with.
//!
//! CI runs a seeded run (`fuzz_fmi_calls`, 1000 cases of up to 100 calls); the long run is
//! `FUZZ_CASES=5000 cargo test --release -p limbic-harness --test fuzz_fmi -- --ignored fuzz`
//! (results in docs/results.md).

mod common;

use common::*;
use limbic::fmu::variables as v;
use limbic_harness::master::{Fmi2Library, Slave, UnpackedFmu};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngAlgorithm, RngSeed};
use proptest_state_machine::{ReferenceStateMachine, StateMachineTest};
use std::ffi::{c_char, c_int, c_void, CString};
use std::ptr::{null, null_mut};
use std::sync::{Arc, OnceLock};

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;
const DT: f64 = 0.05;

/// The standard's states (FMI 2.0 §4.2.4, Co-Simulation), as this test models them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum S {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
}

/// Which calls the standard's table allows in a state (written from the standard, not from the
/// library's `machine.rs`).
fn allowed(call: Call, s: S) -> bool {
    use S::*;
    match call {
        Call::Setup | Call::EnterInit => s == Instantiated,
        Call::ExitInit => s == InitializationMode,
        Call::Terminate => s == StepComplete,
        Call::DoStep => s == StepComplete,
        Call::Set => matches!(s, Instantiated | InitializationMode | StepComplete),
        Call::Get => s != Instantiated,
        Call::Always => true,
        Call::Status => matches!(s, StepComplete | Terminated),
        Call::Never => false,
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Call {
    Setup,
    EnterInit,
    ExitInit,
    Terminate,
    DoStep,
    Set,
    Get,
    /// Reset, FMU states, debug logging: every state but Fatal and StepInProgress.
    Always,
    /// The status queries (StepComplete, StepFailed, StepCanceled, Terminated).
    Status,
    /// CancelStep (StepInProgress only, which a synchronous FMU never enters).
    Never,
}

#[derive(Clone, Copy, Debug)]
enum Value {
    Valid,
    Nan,
    Inf,
    Huge,
    OutOfRange,
}

impl Value {
    fn real(self, valid: f64, max: f64) -> f64 {
        match self {
            Value::Valid => valid,
            Value::Nan => f64::NAN,
            Value::Inf => f64::NEG_INFINITY,
            Value::Huge => 1e300,
            Value::OutOfRange => max + 1e-9 * max.abs().max(1.0),
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Bytes {
    Valid(u8),
    BitFlip(u8, u32),
    Truncated(u8, u32),
    Garbage(u64),
}

#[derive(Clone, Copy, Debug)]
enum Pointer {
    /// A pointer the library never made (the address of one of the test's own variables).
    Foreign,
    Null,
    /// The instance freed by the last churn, if any (else a foreign one).
    Freed,
}

#[derive(Clone, Debug)]
enum T {
    Setup {
        valid: bool,
    },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    /// fmi2FreeInstance, then fmi2Instantiate again.
    Churn,
    DebugLogging {
        known: bool,
        on: bool,
    },
    SetObservation {
        value: Value,
        null: bool,
    },
    SetReward {
        value: Value,
    },
    SetExplorationStd {
        valid: bool,
    },
    SetOutput,
    SetUnknown,
    SetSeed {
        valid: bool,
    },
    SetEpisodeEnd(bool),
    GetReal {
        vr: u32,
        null: bool,
    },
    GetInteger {
        vr: u32,
    },
    GetBoolean {
        vr: u32,
    },
    GetString {
        n: usize,
    },
    /// The communication point is generated from the reference's clock (possibly with a gap).
    DoStep {
        time: f64,
        step: f64,
    },
    CancelStep,
    Unsupported(u8),
    GetStatus(u8),
    GetState,
    SetState(u8),
    FreeState(u8),
    Serialize {
        state: u8,
        short: bool,
    },
    Deserialize(Bytes),
    /// A call on an instance pointer that is not a live instance.
    NotAnInstance(Pointer, u8),
}

/// The reference: the FMI state, the clock, the FMU states taken (alive, and the FMI state they
/// were taken in; None: deserialised) and the count of serialised states, and the status the
/// last call must have returned.
#[derive(Clone, Debug)]
struct Ref {
    s: S,
    expected_time: Option<f64>,
    clock: f64,
    states: Vec<(bool, Option<S>)>,
    serialized: usize,
    expect: c_int,
    /// The last call was a successful reset / state restore (checked by the test).
    reset: bool,
    restored: Option<usize>,
}

/// The variables the generator picks value references from: known Reals, Integers and
/// Booleans, each other's types (wrong type) and unknown references.
const REALS: [u32; 4] = [0, 5, v::EMOTION, v::EXPLORATION_STD];
const INTEGERS: [u32; 2] = [v::SEED, v::HORIZON_USED];
const BOOLEANS: [u32; 2] = [v::EPISODE_END, v::LEARNING];
const UNKNOWN: u32 = 9_999;

fn any_vr(known: &'static [u32], other: &'static [u32]) -> BoxedStrategy<u32> {
    prop_oneof![
        4 => proptest::sample::select(known),
        1 => proptest::sample::select(other),
        1 => Just(UNKNOWN),
    ]
    .boxed()
}

fn value() -> BoxedStrategy<Value> {
    prop_oneof![
        6 => Just(Value::Valid),
        1 => Just(Value::Nan),
        1 => Just(Value::Inf),
        1 => Just(Value::Huge),
        1 => Just(Value::OutOfRange),
    ]
    .boxed()
}

fn bytes() -> BoxedStrategy<Bytes> {
    prop_oneof![
        3 => any::<u8>().prop_map(Bytes::Valid),
        2 => (any::<u8>(), any::<u32>()).prop_map(|(i, b)| Bytes::BitFlip(i, b)),
        1 => (any::<u8>(), any::<u32>()).prop_map(|(i, n)| Bytes::Truncated(i, n)),
        1 => any::<u64>().prop_map(Bytes::Garbage),
    ]
    .boxed()
}

impl ReferenceStateMachine for Ref {
    type State = Ref;
    type Transition = T;

    fn init_state() -> BoxedStrategy<Ref> {
        Just(Ref {
            s: S::Instantiated,
            expected_time: None,
            clock: 0.0,
            states: Vec::new(),
            serialized: 0,
            expect: OK,
            reset: false,
            restored: None,
        })
        .boxed()
    }

    fn transitions(state: &Ref) -> BoxedStrategy<T> {
        // Lean towards the calls that move the instance on, so that sequences reach every state.
        let lifecycle = match state.s {
            S::Instantiated => prop_oneof![Just(T::EnterInit), any::<bool>().prop_map(|valid| T::Setup { valid })].boxed(),
            S::InitializationMode => Just(T::ExitInit).boxed(),
            S::StepComplete => prop_oneof![
                6 => (proptest::bool::weighted(0.1), prop_oneof![8 => Just(DT), 1 => Just(2.0 * DT), 1 => Just(-DT), 1 => Just(f64::NAN)])
                    .prop_map({
                        let t0 = state.expected_time.unwrap_or(state.clock);
                        move |(gap, step)| T::DoStep { time: t0 + if gap { 1.0 } else { 0.0 }, step }
                    }),
                1 => Just(T::Terminate),
            ]
            .boxed(),
            S::Terminated | S::Error => prop_oneof![Just(T::Reset), any::<u8>().prop_map(T::SetState)].boxed(),
        };
        prop_oneof![
            12 => lifecycle,
            4 => (value(), proptest::bool::weighted(0.1)).prop_map(|(value, null)| T::SetObservation { value, null }),
            1 => value().prop_map(|value| T::SetReward { value }),
            1 => any::<bool>().prop_map(|valid| T::SetExplorationStd { valid }),
            1 => Just(T::SetOutput),
            1 => Just(T::SetUnknown),
            1 => any::<bool>().prop_map(|valid| T::SetSeed { valid }),
            2 => proptest::bool::weighted(0.2).prop_map(T::SetEpisodeEnd),
            2 => (any_vr(&REALS, &INTEGERS), proptest::bool::weighted(0.1)).prop_map(|(vr, null)| T::GetReal { vr, null }),
            1 => any_vr(&INTEGERS, &BOOLEANS).prop_map(|vr| T::GetInteger { vr }),
            1 => any_vr(&BOOLEANS, &REALS).prop_map(|vr| T::GetBoolean { vr }),
            1 => (0usize..2).prop_map(|n| T::GetString { n }),
            1 => Just(T::Reset),
            1 => Just(T::Churn),
            1 => (any::<bool>(), any::<bool>()).prop_map(|(known, on)| T::DebugLogging { known, on }),
            1 => Just(T::CancelStep),
            1 => (0u8..3).prop_map(T::Unsupported),
            1 => (0u8..8).prop_map(T::GetStatus),
            3 => Just(T::GetState),
            2 => any::<u8>().prop_map(T::SetState),
            1 => any::<u8>().prop_map(T::FreeState),
            2 => (any::<u8>(), proptest::bool::weighted(0.2)).prop_map(|(state, short)| T::Serialize { state, short }),
            2 => bytes().prop_map(T::Deserialize),
            1 => (prop_oneof![Just(Pointer::Foreign), Just(Pointer::Null), Just(Pointer::Freed)], any::<u8>())
                .prop_map(|(p, f)| T::NotAnInstance(p, f)),
        ]
        .boxed()
    }

    fn apply(mut r: Ref, t: &T) -> Ref {
        r.reset = false;
        r.restored = None;
        let (call, valid) = call_of(&r, t);
        if !allowed(call, r.s) || !valid {
            if !matches!(t, T::NotAnInstance(..)) {
                r.s = S::Error;
            }
            r.expect = ERROR;
            return r;
        }
        r.expect = OK;
        match *t {
            T::Setup { .. } => r.expected_time = None,
            T::EnterInit => r.s = S::InitializationMode,
            T::ExitInit => r.s = S::StepComplete,
            T::Terminate => r.s = S::Terminated,
            T::Reset | T::Churn => {
                r.s = S::Instantiated;
                r.expected_time = None;
                r.clock = 0.0;
                r.reset = matches!(t, T::Reset);
            }
            T::DoStep { time, step } => {
                r.clock = time + step;
                r.expected_time = Some(time + step);
            }
            T::GetStatus(k) if !status_answered(k) => r.expect = DISCARD,
            T::GetState => r.states.push((true, Some(r.s))),
            T::SetState(i) => {
                let i = i as usize % r.states.len();
                if r.s == S::Error {
                    r.s = match r.states[i].1 {
                        Some(S::Error) | None => S::StepComplete,
                        Some(s) => s,
                    };
                }
                r.expected_time = None;
                r.restored = Some(i);
            }
            T::FreeState(i) if !r.states.is_empty() => {
                let i = i as usize % r.states.len();
                r.states[i].0 = false;
            }
            T::Serialize { .. } => r.serialized += 1,
            T::Deserialize(_) => r.states.push((true, None)),
            _ => {}
        }
        r
    }
}

/// The call's row in the table, and whether its arguments are valid (given the state for the
/// arguments that depend on it).
fn call_of(r: &Ref, t: &T) -> (Call, bool) {
    let live = |i: u8| !r.states.is_empty() && r.states[i as usize % r.states.len()].0;
    let fixed_ok = matches!(r.s, S::Instantiated | S::InitializationMode);
    match *t {
        T::Setup { valid } => (Call::Setup, valid),
        T::EnterInit => (Call::EnterInit, true),
        T::ExitInit => (Call::ExitInit, true),
        T::Terminate => (Call::Terminate, true),
        T::Reset | T::Churn => (Call::Always, true),
        T::DebugLogging { known, .. } => (Call::Always, known),
        T::SetObservation { value, null } => (Call::Set, matches!(value, Value::Valid) && !null),
        // The reward input has no declared range: any finite value.
        T::SetReward { value } => (Call::Set, !matches!(value, Value::Nan | Value::Inf)),
        T::SetExplorationStd { valid } => (Call::Set, valid),
        T::SetOutput | T::SetUnknown => (Call::Set, false),
        T::SetSeed { valid } => (Call::Set, valid && fixed_ok),
        T::SetEpisodeEnd(_) => (Call::Set, true),
        T::GetReal { vr, null } => (Call::Get, REALS.contains(&vr) && !null),
        T::GetInteger { vr } => (Call::Get, INTEGERS.contains(&vr)),
        T::GetBoolean { vr } => (Call::Get, BOOLEANS.contains(&vr)),
        T::GetString { n } => (Call::Get, n == 0),
        T::DoStep { time, step } => {
            let continues = r.expected_time.is_none_or(|e| e == time);
            (Call::DoStep, step == DT && time.is_finite() && continues)
        }
        T::CancelStep => (Call::Never, false),
        T::Unsupported(_) => (Call::Always, false),
        T::GetStatus(_) => (Call::Status, true),
        T::GetState => (Call::Always, true),
        // fmi2FreeFMUstate of a null state: nothing to do.
        T::FreeState(_) if r.states.is_empty() => (Call::Always, true),
        T::SetState(i) | T::FreeState(i) => (Call::Always, live(i)),
        T::Serialize { state, short } => (Call::Always, live(state) && !short),
        T::Deserialize(b) => (
            Call::Always,
            matches!(b, Bytes::Valid(_)) && r.serialized > 0,
        ),
        T::NotAnInstance(..) => (Call::Always, false),
    }
}

fn status_answered(kind: u8) -> bool {
    // fmi2GetStatus(fmi2DoStepStatus), fmi2GetRealStatus(fmi2LastSuccessfulTime) and
    // fmi2GetBooleanStatus(fmi2Terminated) answer; the rest concern asynchronous steps.
    matches!(kind, 0 | 5 | 6)
}

/// The system under test: one instance of the controller FMU, the FMU states the test holds
/// (the freed ones kept as the dangling values they became), the serialised states, the last
/// freed instance pointer.
struct Sut {
    lib: Arc<Fmi2Library>,
    fmu: &'static UnpackedFmu,
    slave: Option<Slave>,
    /// Every state taken, and whether it is still alive.
    states: Vec<(*mut c_void, bool)>,
    serialized: Vec<Vec<u8>>,
    freed_instance: Option<*mut c_void>,
    fresh: &'static [u8],
    /// The FMI state before the next call (the reference's after the last one).
    s: S,
}

/// What the run covered: (state, call, status) triples, and the calls made.
static COVERAGE: std::sync::Mutex<(std::collections::BTreeSet<String>, u64)> =
    std::sync::Mutex::new((std::collections::BTreeSet::new(), 0));

fn cover(s: S, t: &T, status: c_int) {
    let name = format!("{t:?}");
    let call = name.split([' ', '(', '{']).next().unwrap_or("").to_string();
    if let Ok(mut c) = COVERAGE.lock() {
        c.0.insert(format!("{s:?} {call} -> {status}"));
        c.1 += 1;
    }
}

/// Print the coverage (for docs/results.md) and check that the run reached every state.
fn report_coverage() {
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

fn fixture() -> &'static (UnpackedFmu, Vec<u8>) {
    static FMU: OnceLock<(UnpackedFmu, Vec<u8>)> = OnceLock::new();
    FMU.get_or_init(|| {
        let fmu = unpacked(&small_task(), "fuzz_fmi");
        let lib = library(&fmu);
        let fresh = slave(&lib, &fmu).serialize_state().unwrap();
        (fmu, fresh)
    })
}

impl Sut {
    fn c(&self) -> *mut c_void {
        self.slave.as_ref().unwrap().component
    }

    fn snapshot(&mut self) -> Vec<u8> {
        self.slave.as_mut().unwrap().serialize_state().unwrap()
    }

    /// A pointer that is not a live state: `p` if it is not live now (the allocator may have
    /// given its address to a newer state), else the address of a local.
    fn dead(&self, p: *mut c_void, local: &mut u64) -> *mut c_void {
        if self.states.iter().any(|&(q, alive)| alive && q == p) {
            local as *mut u64 as *mut c_void
        } else {
            p
        }
    }

    /// State `i` (modulo the count), or a dangling or foreign pointer for a freed one.
    fn state(&self, i: u8, local: &mut u64) -> Option<(usize, *mut c_void)> {
        if self.states.is_empty() {
            return None;
        }
        let k = i as usize % self.states.len();
        let (p, alive) = self.states[k];
        Some((k, if alive { p } else { self.dead(p, local) }))
    }

    fn call(&mut self, t: &T) -> c_int {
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
                                value.real(0.5, 50.0)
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

struct FmiTest;

impl StateMachineTest for FmiTest {
    type SystemUnderTest = Sut;
    type Reference = Ref;

    fn init_test(_: &Ref) -> Sut {
        let (fmu, fresh) = fixture();
        let lib = library(fmu);
        Sut {
            slave: Some(slave(&lib, fmu)),
            lib,
            fmu,
            states: Vec::new(),
            serialized: Vec::new(),
            freed_instance: None,
            fresh,
            s: S::Instantiated,
        }
    }

    fn apply(mut sut: Sut, after: &Ref, t: T) -> Sut {
        let refused = after.expect == ERROR;
        let snapshot = refused.then(|| sut.snapshot());
        sut.slave.as_ref().unwrap().clear_log();
        let status = sut.call(&t);
        cover(sut.s, &t, status);
        sut.s = after.s;
        let log = sut.slave.as_ref().unwrap().log();
        assert!(
            !log.iter().any(|l| l.message.contains("internal error")),
            "{t:?}: a panic reached the FMI layer: {log:?}"
        );
        assert_eq!(status, after.expect, "{t:?}: status; log {log:?}");
        if let Some(snapshot) = snapshot {
            assert!(
                sut.snapshot() == snapshot,
                "{t:?}: a refused call changed the instance"
            );
        }
        if after.reset {
            assert!(
                sut.snapshot() == sut.fresh,
                "after fmi2Reset the instance is not a fresh one"
            );
        }
        if let (Some(i), T::SetState(_)) = (after.restored, &t) {
            let p = sut.states[i].0;
            let (lib, c) = (sut.lib.clone(), sut.c());
            let mut size = 0usize;
            // SAFETY: `p` is a live state of this test; the buffer has `size` bytes.
            let taken = unsafe {
                assert_eq!((lib.serialized_fmu_state_size)(c, p, &mut size), OK);
                let mut buf = vec![0u8; size];
                assert_eq!(
                    (lib.serialize_fmu_state)(c, p, buf.as_mut_ptr() as *mut c_char, size),
                    OK
                );
                buf
            };
            assert!(
                sut.snapshot() == taken,
                "a restored state does not serialise as taken"
            );
        }
        sut
    }

    fn check_invariants(sut: &Sut, r: &Ref) {
        assert_eq!(sut.states.len(), r.states.len(), "states taken");
        assert_eq!(sut.serialized.len(), r.serialized, "states serialised");
        for (k, (&(_, alive), &(ref_alive, _))) in sut.states.iter().zip(&r.states).enumerate() {
            assert_eq!(alive, ref_alive, "state {k} alive");
        }
    }

    fn teardown(mut sut: Sut) {
        let (lib, c) = (sut.lib.clone(), sut.c());
        for (p, alive) in &mut sut.states {
            if *alive {
                // SAFETY: a live state of this test, freed once.
                unsafe { (lib.free_fmu_state)(c, p) };
            }
        }
    }
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed()),
        ..Config::default()
    }
}

/// `FUZZ_SEED` (default 1): the seed of the case generator.
fn seed() -> u64 {
    std::env::var("FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

/// `FUZZ_CASES` for the long run (default 2000).
fn long_cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000)
}

proptest_state_machine::prop_state_machine! {
    #![proptest_config(config(1000))]
    fn fuzz_fmi_calls_seeded(sequential 1..100 => FmiTest);
}

/// The seeded run, then its coverage.
#[test]
fn fuzz_fmi_calls() {
    fuzz_fmi_calls_seeded();
    report_coverage();
}

proptest_state_machine::prop_state_machine! {
    #![proptest_config(config(long_cases()))]
    fn fuzz_fmi_calls_long_run(sequential 1..120 => FmiTest);
}

#[test]
#[ignore = "the long fuzz run: FUZZ_CASES=5000 cargo test --release -p limbic-harness --test fuzz_fmi -- --ignored fuzz"]
fn fuzz_fmi_calls_long() {
    fuzz_fmi_calls_long_run();
    report_coverage();
}
