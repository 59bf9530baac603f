//! The FMI 2.0 Co-Simulation state machine: which call is allowed in which state (the
//! standard's table of §4.2.4, as the reference FMU SDK encodes it). limbic never runs a step
//! asynchronously, so `StepInProgress` and `StepCanceled` are never entered; they are kept so
//! that the table reads as the standard's.

/// The states of an instance. `fmi2Error` from any call moves it to `Error`, `fmi2Fatal` to
/// `Fatal`; `fmi2Reset` returns from any state but `Fatal` to `Instantiated`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl State {
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    fn bit(self) -> u16 {
        1 << self as u16
    }
}

/// The standard an instance was made through. Both share this table: FMI 3.0's Step Mode is
/// [`State::StepComplete`], its Step Discarded [`State::StepFailed`], and a Co-Simulation FMU
/// without event mode (`hasEventMode="false"`) never enters the other FMI 3.0 states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    /// The functions' prefix: `fmi2` or `fmi3`.
    pub fn prefix(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2",
            Version::Fmi3 => "fmi3",
        }
    }

    /// An FMU state function's C name: `fmi2GetFMUstate`, `fmi3GetFMUState`, …
    pub fn fmu_state_function(self, verb: &str) -> String {
        let word = match self {
            Version::Fmi2 => "FMUstate",
            Version::Fmi3 => "FMUState",
        };
        match (self, verb) {
            (_, "SerializedSize") => format!("{}Serialized{word}Size", self.prefix()),
            (Version::Fmi3, "DeSerialize") => "fmi3DeserializeFMUState".into(),
            _ => format!("{}{verb}{word}", self.prefix()),
        }
    }
}

/// Every call that takes an instance (the state-free `fmi2GetTypesPlatform`, `fmi2GetVersion`
/// and `fmi2Instantiate` need no entry).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    SetReal,
    SetOther,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    /// An FMI 3.0 function for a feature limbic does not offer (event mode, clocks,
    /// configuration mode, derivatives, …), by its C name: allowed wherever the instance is
    /// usable, it returns fmi3Error with a log line saying what is missing.
    Unsupported(&'static str),
}

impl Call {
    /// The C name in the instance's standard, for log messages.
    pub fn name_in(self, version: Version) -> &'static str {
        match version {
            Version::Fmi2 => self.name(),
            Version::Fmi3 => self.name3(),
        }
    }

    fn name3(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi3SetDebugLogging",
            Call::FreeInstance => "fmi3FreeInstance",
            Call::SetupExperiment | Call::EnterInitializationMode => "fmi3EnterInitializationMode",
            Call::ExitInitializationMode => "fmi3ExitInitializationMode",
            Call::Terminate => "fmi3Terminate",
            Call::Reset => "fmi3Reset",
            Call::Get => "fmi3Get{Float64,Int32,Boolean,…}",
            Call::SetReal => "fmi3SetFloat64",
            Call::SetOther => "fmi3Set{Int32,Boolean,…}",
            Call::FmuState => "fmi3{Get,Set,Free,Serialize,Deserialize}FMUState",
            Call::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi3SetInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi3GetOutputDerivatives",
            Call::DoStep => "fmi3DoStep",
            Call::CancelStep | Call::GetStatus => self.name(),
            Call::Unsupported(name) => name,
        }
    }

    /// The C name, for log messages.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::Get => "fmi2Get{Real,Integer,Boolean,String}",
            Call::SetReal => "fmi2SetReal",
            Call::SetOther => "fmi2Set{Integer,Boolean,String}",
            Call::FmuState => "fmi2{Get,Set,Free,Serialize,DeSerialize}FMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2Get{,Real,Integer,Boolean,String}Status",
            Call::Unsupported(name) => name,
        }
    }

    fn mask(self) -> u16 {
        use State::*;
        let any = |s: &[State]| s.iter().fold(0u16, |m, s| m | s.bit());
        let settable = any(&[
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            StepCanceled,
            Terminated,
            Error,
        ]);
        let readable = any(&[
            InitializationMode,
            StepComplete,
            StepFailed,
            StepCanceled,
            Terminated,
            Error,
        ]);
        match self {
            Call::SetDebugLogging | Call::Unsupported(_) => settable | StepInProgress.bit(),
            Call::FreeInstance | Call::Reset | Call::FmuState => settable,
            Call::SetupExperiment | Call::EnterInitializationMode => Instantiated.bit(),
            Call::ExitInitializationMode => InitializationMode.bit(),
            Call::Terminate => any(&[StepComplete, StepFailed]),
            Call::Get | Call::GetDirectionalDerivative => readable,
            Call::SetReal | Call::SetOther | Call::SetRealInputDerivatives => {
                any(&[Instantiated, InitializationMode, StepComplete])
            }
            Call::GetRealOutputDerivatives => {
                any(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
            }
            Call::DoStep => StepComplete.bit(),
            Call::CancelStep => StepInProgress.bit(),
            Call::GetStatus => any(&[StepComplete, StepInProgress, StepFailed, Terminated]),
        }
    }

    pub fn allowed_in(self, state: State) -> bool {
        self.mask() & state.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fatal_allows_nothing_and_reset_leaves_everything_else() {
        for call in [Call::FreeInstance, Call::Reset, Call::Get, Call::DoStep] {
            assert!(!call.allowed_in(State::Fatal));
        }
        for s in State::ALL {
            let expected = !matches!(s, State::Fatal | State::StepInProgress);
            assert_eq!(Call::Reset.allowed_in(s), expected, "{s:?}");
        }
        assert!(Call::DoStep.allowed_in(State::StepComplete));
        assert!(!Call::DoStep.allowed_in(State::Terminated));
    }
}
