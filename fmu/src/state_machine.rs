//! The FMI 2.0 Co-Simulation state machine (FMI 2.0 §4.2.4): the states of an instance
//! and which function may be called in which state.

/// State of a Co-Simulation instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MachineState {
    /// After `fmi2Instantiate` / `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Initialized, between steps.
    StepComplete,
    /// The last `fmi2DoStep` failed.
    StepFailed,
    /// After `fmi2Terminate`.
    Terminated,
    /// A function returned `fmi2Error`; only inspection, rollback, reset and free remain.
    Error,
}

/// The FMI functions whose legality depends on the state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// fmi2SetupExperiment.
    SetupExperiment,
    /// fmi2EnterInitializationMode.
    EnterInitializationMode,
    /// fmi2ExitInitializationMode.
    ExitInitializationMode,
    /// fmi2Terminate.
    Terminate,
    /// fmi2Reset.
    Reset,
    /// fmi2Get{Real,Integer,Boolean,String}.
    GetValues,
    /// fmi2Set{Real,Integer,Boolean,String}.
    SetValues,
    /// fmi2GetFMUstate, fmi2SerializedFMUstateSize, fmi2SerializeFMUstate.
    GetFmuState,
    /// fmi2SetFMUstate, fmi2DeSerializeFMUstate, fmi2FreeFMUstate.
    SetFmuState,
    /// fmi2DoStep.
    DoStep,
    /// fmi2Get*Status.
    GetStatus,
    /// fmi2SetDebugLogging.
    SetDebugLogging,
}

impl MachineState {
    /// Whether `call` is allowed in this state (FMI 2.0 CS state machine, Table 4.2.4).
    pub fn allows(self, call: Call) -> bool {
        use Call as C;
        use MachineState as S;
        match call {
            C::SetupExperiment | C::EnterInitializationMode => self == S::Instantiated,
            C::ExitInitializationMode => self == S::InitializationMode,
            C::Terminate => matches!(self, S::StepComplete | S::StepFailed),
            C::Reset | C::SetDebugLogging | C::GetFmuState | C::SetFmuState => true,
            C::GetValues => !matches!(self, S::Instantiated),
            C::SetValues => matches!(
                self,
                S::Instantiated | S::InitializationMode | S::StepComplete
            ),
            C::DoStep => self == S::StepComplete,
            C::GetStatus => matches!(self, S::StepComplete | S::StepFailed | S::Terminated),
        }
    }

    /// Stable numeric code of the state (used in the serialized FMU state).
    pub fn code(self) -> u8 {
        match self {
            MachineState::Instantiated => 0,
            MachineState::InitializationMode => 1,
            MachineState::StepComplete => 2,
            MachineState::StepFailed => 3,
            MachineState::Terminated => 4,
            MachineState::Error => 5,
        }
    }

    /// The state of a numeric code, if valid.
    pub fn from_code(code: u8) -> Option<Self> {
        Some(match code {
            0 => MachineState::Instantiated,
            1 => MachineState::InitializationMode,
            2 => MachineState::StepComplete,
            3 => MachineState::StepFailed,
            4 => MachineState::Terminated,
            5 => MachineState::Error,
            _ => return None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_only_after_initialization() {
        assert!(!MachineState::Instantiated.allows(Call::DoStep));
        assert!(!MachineState::InitializationMode.allows(Call::DoStep));
        assert!(MachineState::StepComplete.allows(Call::DoStep));
        assert!(!MachineState::Error.allows(Call::DoStep));
        assert!(!MachineState::Terminated.allows(Call::SetValues));
    }

    #[test]
    fn codes_round_trip() {
        for s in [
            MachineState::Instantiated,
            MachineState::InitializationMode,
            MachineState::StepComplete,
            MachineState::StepFailed,
            MachineState::Terminated,
            MachineState::Error,
        ] {
            assert_eq!(MachineState::from_code(s.code()), Some(s));
        }
        assert_eq!(MachineState::from_code(6), None);
    }
}
