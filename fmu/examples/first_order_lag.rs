//! A minimal FMU on the layer (also the fixture of fmu's own C-ABI tests): a first-order
//! lag y' = (k u − y)/T, integrated exactly over each step, with a direct-feedthrough
//! output, Integer and Boolean parameters and internal state outside the variables.
//! Build: `cargo build -p fmu --example first_order_lag` → target/debug/examples/libfirst_order_lag.so.

use fmu::{
    Attributes, BaseType, Causality, FmuModel, Initial, ModelError, ModelInfo, Values, Variability,
    VariableTable,
};
use std::sync::LazyLock;

/// Storage slots of the variables.
struct Slots {
    u: usize,
    y: usize,
    feedthrough: usize,
    gain: usize,
    time_constant: usize,
    steps: usize,
    enabled: usize,
}

static TABLE: LazyLock<(VariableTable, Slots)> = LazyLock::new(|| {
    let mut t = VariableTable::new();
    let a = |d: &str, unit, initial| Attributes {
        description: d.to_owned(),
        unit,
        initial,
        ..Attributes::default()
    };
    let u = t.add_real(
        "u",
        Causality::Input,
        Variability::Continuous,
        0.0,
        &a("Input", Some("m"), None),
    );
    let y = t.add_real(
        "y",
        Causality::Output,
        Variability::Continuous,
        0.0,
        &a("Lagged output", Some("m"), Some(Initial::Calculated)),
    );
    let feedthrough = t.add_real(
        "k_u",
        Causality::Output,
        Variability::Continuous,
        0.0,
        &a(
            "Gain times input (direct feedthrough)",
            Some("m"),
            Some(Initial::Calculated),
        ),
    );
    let gain = t.add_real(
        "k",
        Causality::Parameter,
        Variability::Tunable,
        2.0,
        &Attributes {
            min: Some(-10.0),
            max: Some(10.0),
            ..a("Gain", None, Some(Initial::Exact))
        },
    );
    let time_constant = t.add_real(
        "T",
        Causality::Parameter,
        Variability::Fixed,
        0.05,
        &Attributes {
            min: Some(1e-6),
            ..a("Time constant", Some("s"), Some(Initial::Exact))
        },
    );
    let steps = t.add_integer(
        "steps",
        Causality::Output,
        Variability::Discrete,
        0,
        None,
        &a("Steps taken", None, Some(Initial::Calculated)),
    );
    let enabled = t.add_boolean(
        "enabled",
        Causality::Parameter,
        Variability::Tunable,
        true,
        &a("Integrate when true", None, Some(Initial::Exact)),
    );
    let (u_vr, k_vr) = (0, 3);
    t.set_variable_dependencies(1, &[], &[k_vr]);
    t.set_variable_dependencies(2, &[u_vr], &[u_vr, k_vr]);
    t.set_variable_dependencies(5, &[], &[]);
    let _ = BaseType::Real;
    (
        t,
        Slots {
            u,
            y,
            feedthrough,
            gain,
            time_constant,
            steps,
            enabled,
        },
    )
});

/// The example's fixed GUID (the robot FMUs hash their sources with
/// `fmu_packaging::guid::content_guid`; the runtime itself links no hash function).
pub const GUID: &str = "{5f1c0a3e-9b7d-4e21-8c64-f1a2b3c4d5e6}";

static INFO: LazyLock<ModelInfo> = LazyLock::new(|| ModelInfo {
    model_name: "first_order_lag".to_owned(),
    model_identifier: "first_order_lag".to_owned(),
    guid: GUID.to_owned(),
    description: "First-order lag (fmu layer example)".to_owned(),
    generation_tool: "fmu example".to_owned(),
    default_step_size: 0.001,
    default_stop_time: 1.0,
});

/// Input value on which `do_step` panics (exercises the layer's panic catching).
const PANIC_INPUT: f64 = 1234.5;

/// The lag; `elapsed` is internal state that is not a variable.
#[derive(Clone, Debug, Default)]
pub struct FirstOrderLag {
    elapsed: f64,
}

impl FmuModel for FirstOrderLag {
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn variables() -> &'static VariableTable {
        &TABLE.0
    }
    fn new() -> Self {
        FirstOrderLag::default()
    }
    /// y(0) = 0, k_u = k u.
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let s = &TABLE.1;
        values.real[s.y] = 0.0;
        self.calculate_outputs(values)
    }
    /// k_u = k u (direct feedthrough).
    fn calculate_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let s = &TABLE.1;
        values.real[s.feedthrough] = values.real[s.gain] * values.real[s.u];
        Ok(())
    }
    /// y(t + h) = k u + (y − k u) e^(−h/T), the exact solution for u held.
    /// Test hook: u = 1234.5 panics, to show that the layer catches panics.
    fn do_step(&mut self, values: &mut Values, _time: f64, step: f64) -> Result<(), ModelError> {
        let s = &TABLE.1;
        if values.real[s.u] == PANIC_INPUT {
            panic!("deliberate panic for input {PANIC_INPUT}");
        }
        self.calculate_outputs(values)?;
        if values.boolean[s.enabled] {
            let target = values.real[s.feedthrough];
            values.real[s.y] =
                target + (values.real[s.y] - target) * (-step / values.real[s.time_constant]).exp();
        }
        self.elapsed += step;
        values.integer[s.steps] = values.integer[s.steps].saturating_add(1);
        Ok(())
    }
    type State = LagState;
    fn state(&self) -> LagState {
        LagState {
            elapsed: self.elapsed,
        }
    }
    fn restore_state(&mut self, state: LagState) -> Result<(), ModelError> {
        if !state.elapsed.is_finite() {
            return Err(ModelError::InvalidState(format!(
                "elapsed = {} is not finite",
                state.elapsed
            )));
        }
        self.elapsed = state.elapsed;
        Ok(())
    }
}

/// What a serialized FMU state holds of the model besides the variables.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct LagState {
    /// Simulated time since the start [s].
    pub elapsed: f64,
}

fmu::export_fmi2!(FirstOrderLag);
