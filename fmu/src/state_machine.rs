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

    /// Every state, in the order of the FMI 2.0 state diagram.
    pub const ALL: [MachineState; 6] = [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepComplete,
        MachineState::StepFailed,
        MachineState::Terminated,
        MachineState::Error,
    ];

    /// This state's bit in a set of states (one bit per variant of [`MachineState::ALL`]).
    pub fn bit(self) -> u8 {
        1 << (self as u8)
    }

    /// Stable name of the state (written into the serialized FMU state).
    pub fn name(self) -> &'static str {
        match self {
            MachineState::Instantiated => "Instantiated",
            MachineState::InitializationMode => "InitializationMode",
            MachineState::StepComplete => "StepComplete",
            MachineState::StepFailed => "StepFailed",
            MachineState::Terminated => "Terminated",
            MachineState::Error => "Error",
        }
    }

    /// The state of a name written by [`MachineState::name`], if valid.
    pub fn from_name(name: &str) -> Option<Self> {
        MachineState::ALL.into_iter().find(|s| s.name() == name)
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
    fn names_round_trip() {
        for s in MachineState::ALL {
            assert_eq!(MachineState::from_name(s.name()), Some(s));
        }
        assert_eq!(MachineState::from_name("Stepping"), None);
    }
}
