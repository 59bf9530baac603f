//! The reference model of the FMI fuzz test (`fuzz_fmi.rs`): the FMI 2.0 Co-Simulation state
//! table as the standard writes it (independently of the library's `machine.rs`), the calls the
//! generator makes with their arguments, and what each must return.

use limbic_controller_fmu::variables as v;
use proptest::prelude::*;
use proptest_state_machine::ReferenceStateMachine;
use std::ffi::c_int;

pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const DT: f64 = 0.05;

/// The standard's states (FMI 2.0 §4.2.4, Co-Simulation), as this test models them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum S {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
}

/// Which calls the standard's table allows in a state (written from the standard, not from the
/// library's `machine.rs`).
pub fn allowed(call: Call, s: S) -> bool {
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
pub enum Call {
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
pub enum Value {
    Valid,
    Nan,
    Inf,
    Huge,
    OutOfRange,
}

impl Value {
    pub fn real(self, valid: f64, max: f64) -> f64 {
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
pub enum Bytes {
    Valid(u8),
    BitFlip(u8, u32),
    Truncated(u8, u32),
    Garbage(u64),
}

#[derive(Clone, Copy, Debug)]
pub enum Pointer {
    /// A pointer the library never made (the address of one of the test's own variables).
    Foreign,
    Null,
    /// The instance freed by the last churn, if any (else a foreign one).
    Freed,
}

#[derive(Clone, Debug)]
pub enum T {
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
pub struct Ref {
    pub s: S,
    pub expected_time: Option<f64>,
    pub clock: f64,
    pub states: Vec<(bool, Option<S>)>,
    pub serialized: usize,
    pub expect: c_int,
    /// The last call was a successful reset / state restore (checked by the test).
    pub reset: bool,
    pub restored: Option<usize>,
}

/// The variables the generator picks value references from: known Reals, Integers and
/// Booleans, each other's types (wrong type) and unknown references.
pub const REALS: [u32; 4] = [0, 5, v::EMOTION, v::EXPLORATION_STD];
pub const INTEGERS: [u32; 2] = [v::SEED, v::HORIZON_USED];
pub const BOOLEANS: [u32; 2] = [v::EPISODE_END, v::LEARNING];
pub const UNKNOWN: u32 = 9_999;

pub fn any_vr(known: &'static [u32], other: &'static [u32]) -> BoxedStrategy<u32> {
    prop_oneof![
        4 => proptest::sample::select(known),
        1 => proptest::sample::select(other),
        1 => Just(UNKNOWN),
    ]
    .boxed()
}

pub fn value() -> BoxedStrategy<Value> {
    prop_oneof![
        6 => Just(Value::Valid),
        1 => Just(Value::Nan),
        1 => Just(Value::Inf),
        1 => Just(Value::Huge),
        1 => Just(Value::OutOfRange),
    ]
    .boxed()
}

pub fn bytes() -> BoxedStrategy<Bytes> {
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
            T::SetObservation {
                value: Value::Huge | Value::OutOfRange,
                ..
            } => r.expect = WARNING,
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
pub fn call_of(r: &Ref, t: &T) -> (Call, bool) {
    let live = |i: u8| !r.states.is_empty() && r.states[i as usize % r.states.len()].0;
    let fixed_ok = matches!(r.s, S::Instantiated | S::InitializationMode);
    match *t {
        T::Setup { valid } => (Call::Setup, valid),
        T::EnterInit => (Call::EnterInit, true),
        T::ExitInit => (Call::ExitInit, true),
        T::Terminate => (Call::Terminate, true),
        T::Reset | T::Churn => (Call::Always, true),
        T::DebugLogging { known, .. } => (Call::Always, known),
        // A finite observation outside its range is taken with a warning (input_policy = warn,
        // the default); NaN and ±Inf are refused.
        T::SetObservation { value, null } => (
            Call::Set,
            !matches!(value, Value::Nan | Value::Inf) && !null,
        ),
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

pub fn status_answered(kind: u8) -> bool {
    // fmi2GetStatus(fmi2DoStepStatus), fmi2GetRealStatus(fmi2LastSuccessfulTime) and
    // fmi2GetBooleanStatus(fmi2Terminated) answer; the rest concern asynchronous steps.
    matches!(kind, 0 | 5 | 6)
}
