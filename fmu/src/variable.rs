//! The variable table: one row per FMI scalar variable. The same table drives
//! value-reference dispatch in the binary and the modelDescription.xml writer.

use crate::state_machine::MachineState;

/// `causality` of a scalar variable (FMI 2.0 §2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Independent parameter, set by the importer.
    Parameter,
    /// Parameter computed from other parameters.
    CalculatedParameter,
    /// Input, set by the importer at communication points.
    Input,
    /// Output, read by the importer.
    Output,
    /// Internal variable, exposed for inspection.
    Local,
}

/// `variability` of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization (structural parameters).
    Fixed,
    /// Changeable at communication points (tunable parameters).
    Tunable,
    /// Changes only at communication points.
    Discrete,
    /// Changes continuously in time.
    Continuous,
}

/// `initial` attribute of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the value.
    Exact,
    /// The start value is a guess, the FMU may change it during initialization.
    Approx,
    /// Computed during initialization from other variables (no start value).
    Calculated,
}

/// Type-specific attributes and the start value.
#[derive(Clone, Debug, PartialEq)]
pub enum VariableKind {
    /// `<Real>`.
    Real {
        /// Start value (also the initial storage of calculated variables).
        start: f64,
        /// SI unit name, e.g. `rad`, `N.m` (declared in `<UnitDefinitions>`).
        unit: Option<&'static str>,
        /// Smallest allowed value.
        min: Option<f64>,
        /// Largest allowed value.
        max: Option<f64>,
    },
    /// `<Integer>`.
    Integer {
        /// Start value.
        start: i32,
        /// Smallest allowed value.
        min: Option<i32>,
        /// Largest allowed value.
        max: Option<i32>,
    },
    /// `<Boolean>`.
    Boolean {
        /// Start value.
        start: bool,
    },
}

/// The FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
}

/// One `<ScalarVariable>`. Its value reference is its index in the table.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarVariable {
    /// Structured name, e.g. `q[1]`.
    pub name: String,
    /// Human-readable description.
    pub description: String,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Initial attribute (None: the FMI default for the causality/variability pair).
    pub initial: Option<Initial>,
    /// Type, attributes and start value.
    pub kind: VariableKind,
    /// Index of the value in the storage array of its base type.
    pub slot: usize,
    /// Value references this output depends on directly at a communication point
    /// (`ModelStructure/Outputs`; empty = no direct feedthrough).
    pub output_dependencies: Vec<u32>,
    /// Value references this variable depends on during initialization
    /// (`ModelStructure/InitialUnknowns`; used when the variable is an initial unknown).
    pub initial_dependencies: Vec<u32>,
}

impl ScalarVariable {
    /// The base type of the variable.
    pub fn base_type(&self) -> BaseType {
        match self.kind {
            VariableKind::Real { .. } => BaseType::Real,
            VariableKind::Integer { .. } => BaseType::Integer,
            VariableKind::Boolean { .. } => BaseType::Boolean,
        }
    }

    /// The effective `initial` (declared, or the default of FMI 2.0 Table 2.2.7).
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        match (self.causality, self.variability) {
            (_, Variability::Constant) => Some(Initial::Exact),
            (Causality::Parameter, _) => Some(Initial::Exact),
            (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
            (Causality::Output | Causality::Local, _) => Some(Initial::Calculated),
            (Causality::Input, _) => None,
        }
    }

    /// Whether this variable is an `InitialUnknown` of the ModelStructure (FMI 2.0 §2.2.8):
    /// outputs with initial approx/calculated and calculated parameters.
    pub fn is_initial_unknown(&self) -> bool {
        match self.causality {
            Causality::Output => matches!(
                self.effective_initial(),
                Some(Initial::Approx | Initial::Calculated)
            ),
            Causality::CalculatedParameter => true,
            _ => false,
        }
    }
}

/// A contiguous run of slots of one base type: the storage of an array variable `x[1..n]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SlotRange {
    /// First slot.
    pub start: usize,
    /// Number of elements.
    pub len: usize,
}

impl SlotRange {
    /// The slots as a `Range` for slicing the storage.
    pub fn range(&self) -> std::ops::Range<usize> {
        self.start..self.start + self.len
    }
}

/// Per-variable options of the table builder beyond name, causality and variability.
#[derive(Clone, Debug, Default)]
pub struct Attributes {
    /// Description.
    pub description: String,
    /// Unit (Reals).
    pub unit: Option<&'static str>,
    /// Minimum (Reals).
    pub min: Option<f64>,
    /// Maximum (Reals).
    pub max: Option<f64>,
    /// Explicit initial.
    pub initial: Option<Initial>,
}

/// What `fmi2Set{Real,Integer,Boolean}` checks of one variable, packed for the per-value
/// path (a 40-input exchange checks 40 of them): derived from the [`ScalarVariable`] when
/// it is added, so both always agree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SetRule {
    /// Index of the value in the storage array of its base type.
    pub slot: usize,
    /// The base type.
    pub base_type: BaseType,
    /// The states it may be set in ([`MachineState::bit`] of each; `settable_in`).
    pub settable_states: u8,
    /// Smallest allowed value (−∞ if none; exact for Integer, whose values are i32).
    pub min: f64,
    /// Largest allowed value (+∞ if none).
    pub max: f64,
}

impl SetRule {
    fn of(variable: &ScalarVariable) -> SetRule {
        let (min, max) = match variable.kind {
            VariableKind::Real { min, max, .. } => (min, max),
            VariableKind::Integer { min, max, .. } => (min.map(f64::from), max.map(f64::from)),
            VariableKind::Boolean { .. } => (None, None),
        };
        SetRule {
            slot: variable.slot,
            base_type: variable.base_type(),
            settable_states: MachineState::ALL
                .into_iter()
                .filter(|&state| settable_in(variable, state))
                .fold(0, |bits, state| bits | state.bit()),
            min: min.unwrap_or(f64::NEG_INFINITY),
            max: max.unwrap_or(f64::INFINITY),
        }
    }
}

/// Whether `variable` may be set in `state` (FMI 2.0 CS, fmi2SetXXX footnotes 7–9).
pub fn settable_in(variable: &ScalarVariable, state: MachineState) -> bool {
    if variable.variability == Variability::Constant {
        return false;
    }
    let is_input = variable.causality == Causality::Input;
    match state {
        MachineState::Instantiated => {
            is_input
                || matches!(
                    variable.effective_initial(),
                    Some(Initial::Exact | Initial::Approx)
                )
        }
        MachineState::InitializationMode => {
            is_input || variable.effective_initial() == Some(Initial::Exact)
        }
        MachineState::StepComplete => {
            is_input
                || (variable.causality == Causality::Parameter
                    && variable.variability == Variability::Tunable)
        }
        _ => false,
    }
}

/// The whole variable table, with the number of storage slots per base type.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VariableTable {
    variables: Vec<ScalarVariable>,
    /// `set_rules[vr]` is [`SetRule::of`] `variables[vr]`.
    set_rules: Vec<SetRule>,
    reals: usize,
    integers: usize,
    booleans: usize,
}

impl VariableTable {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// All variables; the value reference of `variables()[i]` is `i`.
    pub fn variables(&self) -> &[ScalarVariable] {
        &self.variables
    }

    /// The variable with value reference `vr`, if any.
    pub fn get(&self, vr: u32) -> Option<&ScalarVariable> {
        self.variables.get(usize::try_from(vr).ok()?)
    }

    /// The set rule of value reference `vr`, if any.
    #[inline]
    pub fn set_rule(&self, vr: u32) -> Option<&SetRule> {
        self.set_rules.get(usize::try_from(vr).ok()?)
    }

    /// The variable named `name`, if any.
    pub fn by_name(&self, name: &str) -> Option<(u32, &ScalarVariable)> {
        self.variables
            .iter()
            .enumerate()
            .find(|(_, v)| v.name == name)
            .and_then(|(i, v)| Some((u32::try_from(i).ok()?, v)))
    }

    /// Number of storage slots of each base type: (Real, Integer, Boolean).
    pub fn slot_counts(&self) -> (usize, usize, usize) {
        (self.reals, self.integers, self.booleans)
    }

    fn push(
        &mut self,
        name: String,
        causality: Causality,
        variability: Variability,
        kind: VariableKind,
        attributes: &Attributes,
    ) -> usize {
        let slot = match kind {
            VariableKind::Real { .. } => {
                self.reals += 1;
                self.reals - 1
            }
            VariableKind::Integer { .. } => {
                self.integers += 1;
                self.integers - 1
            }
            VariableKind::Boolean { .. } => {
                self.booleans += 1;
                self.booleans - 1
            }
        };
        let variable = ScalarVariable {
            name,
            description: attributes.description.clone(),
            causality,
            variability,
            initial: attributes.initial,
            kind,
            slot,
            output_dependencies: Vec::new(),
            initial_dependencies: Vec::new(),
        };
        self.set_rules.push(SetRule::of(&variable));
        self.variables.push(variable);
        slot
    }

    /// Adds the Real array `name[1..=starts.len()]` and returns its storage slots.
    pub fn add_real_array(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        starts: &[f64],
        attributes: &Attributes,
    ) -> SlotRange {
        let start_slot = self.reals;
        for (i, &start) in starts.iter().enumerate() {
            let kind = VariableKind::Real {
                start,
                unit: attributes.unit,
                min: attributes.min,
                max: attributes.max,
            };
            self.push(
                format!("{name}[{}]", i + 1),
                causality,
                variability,
                kind,
                attributes,
            );
        }
        SlotRange {
            start: start_slot,
            len: starts.len(),
        }
    }

    /// Adds the Real scalar `name` and returns its storage slot.
    pub fn add_real(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        start: f64,
        attributes: &Attributes,
    ) -> usize {
        let kind = VariableKind::Real {
            start,
            unit: attributes.unit,
            min: attributes.min,
            max: attributes.max,
        };
        self.push(name.to_owned(), causality, variability, kind, attributes)
    }

    /// Adds the Integer scalar `name` (with optional min/max) and returns its storage slot.
    pub fn add_integer(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        start: i32,
        min_max: Option<(i32, i32)>,
        attributes: &Attributes,
    ) -> usize {
        let kind = VariableKind::Integer {
            start,
            min: min_max.map(|m| m.0),
            max: min_max.map(|m| m.1),
        };
        self.push(name.to_owned(), causality, variability, kind, attributes)
    }

    /// Adds the Boolean scalar `name` and returns its storage slot.
    pub fn add_boolean(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        start: bool,
        attributes: &Attributes,
    ) -> usize {
        self.push(
            name.to_owned(),
            causality,
            variability,
            VariableKind::Boolean { start },
            attributes,
        )
    }

    /// Value references of every variable of `causality`, in table order.
    pub fn value_references_of(&self, causality: Causality) -> Vec<u32> {
        self.variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == causality)
            .filter_map(|(i, _)| u32::try_from(i).ok())
            .collect()
    }

    /// Value references of the variables of `base_type` stored in `slots`.
    pub fn value_references(&self, base_type: BaseType, slots: SlotRange) -> Vec<u32> {
        self.variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.base_type() == base_type && slots.range().contains(&v.slot))
            .filter_map(|(i, _)| u32::try_from(i).ok())
            .collect()
    }

    /// Declares, for every variable of `base_type` in `outputs`, the direct-feedthrough
    /// dependencies (`ModelStructure/Outputs`) and the initialization dependencies.
    pub fn set_dependencies(
        &mut self,
        base_type: BaseType,
        outputs: SlotRange,
        output_dependencies: &[u32],
        initial_dependencies: &[u32],
    ) {
        for v in &mut self.variables {
            if v.base_type() == base_type && outputs.range().contains(&v.slot) {
                v.output_dependencies = output_dependencies.to_vec();
                v.initial_dependencies = initial_dependencies.to_vec();
            }
        }
    }

    /// Declares the dependencies of the single variable `vr` (see [`ScalarVariable`]);
    /// false if there is no such variable.
    pub fn set_variable_dependencies(
        &mut self,
        vr: u32,
        output_dependencies: &[u32],
        initial_dependencies: &[u32],
    ) -> bool {
        match usize::try_from(vr)
            .ok()
            .and_then(|i| self.variables.get_mut(i))
        {
            Some(v) => {
                v.output_dependencies = output_dependencies.to_vec();
                v.initial_dependencies = initial_dependencies.to_vec();
                true
            }
            None => false,
        }
    }

    /// The start values of every variable, in storage layout.
    pub fn start_values(&self) -> Values {
        let mut values = Values {
            real: vec![0.0; self.reals],
            integer: vec![0; self.integers],
            boolean: vec![false; self.booleans],
        };
        for v in &self.variables {
            match v.kind {
                VariableKind::Real { start, .. } => values.real[v.slot] = start,
                VariableKind::Integer { start, .. } => values.integer[v.slot] = start,
                VariableKind::Boolean { start } => values.boolean[v.slot] = start,
            }
        }
        values
    }
}

/// The current value of every variable, one array per base type, indexed by slot.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Values {
    /// Real values.
    pub real: Vec<f64>,
    /// Integer values.
    pub integer: Vec<i32>,
    /// Boolean values.
    pub boolean: Vec<bool>,
}

impl Values {
    /// The Reals of an array variable.
    pub fn reals(&self, slots: SlotRange) -> &[f64] {
        self.real.get(slots.range()).unwrap_or(&[])
    }

    /// The Reals of an array variable, mutable.
    pub fn reals_mut(&mut self, slots: SlotRange) -> &mut [f64] {
        self.real.get_mut(slots.range()).unwrap_or(&mut [])
    }
}
