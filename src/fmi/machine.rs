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
}

impl Call {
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
            Call::SetDebugLogging => settable | StepInProgress.bit(),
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
