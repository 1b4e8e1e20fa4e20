//! Runs N communication points of the controller FMU through its C ABI in the master's
//! order fmi2SetReal(every input) → fmi2GetReal(every Real output) → fmi2DoStep (the
//! configuration of `benches/fmi2_control_exchange.rs`), with no timing: for instruction
//! counts that do not depend on the machine's load (`bash tests/bench_instructions.sh`).
//!
//! `target/release/examples/exchange_instructions STEPS` (the cdylib must be built:
//! `cargo build --release -p fmu-controller`).

use fmu::fmi2_types::Fmi2Status;
use fmu::{Causality, FmuModel};
use fmu_conformance::{real_vrs, FmuLibrary, TestInstance};
use fmu_controller::ControllerModel;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps: usize = std::env::args()
        .nth(1)
        .ok_or("usage: exchange_instructions STEPS")?
        .parse()?;
    let exe = std::env::current_exe()?;
    let library_path = exe
        .parent()
        .and_then(|examples| examples.parent())
        .ok_or("target/<profile>/examples")?
        .join("libfmu_controller.so");
    let library = FmuLibrary::load(&library_path)?;
    let table = ControllerModel::variables();
    let instance = TestInstance::new(&library, "exchange", &ControllerModel::info().guid)?;
    let inputs = real_vrs(table, Causality::Input);
    let outputs = real_vrs(table, Causality::Output);
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let mut values = vec![0.0; inputs.len()];
    let mut dq_first = 0;
    for (i, vr) in inputs.iter().enumerate() {
        let name = table.variables()[*vr as usize].name.as_str();
        values[i] = match name {
            "quat_d[2]" => 1.0,
            "p_d[1]" => 0.35,
            "p_d[2]" => 0.05,
            "p_d[3]" => 0.45,
            "dq[1]" => {
                dq_first = i;
                0.0
            }
            _ => name
                .strip_prefix("q[")
                .or_else(|| name.strip_prefix("q_null["))
                .and_then(|rest| rest.strip_suffix(']'))
                .and_then(|n| n.parse::<usize>().ok())
                .and_then(|index| home.get(index - 1).copied())
                .unwrap_or(0.0),
        };
    }
    instance.initialize(&[])?;
    let api = instance.api;
    let component = instance.component;
    let mut out = vec![0.0; outputs.len()];
    let mut time = 0.0;
    let step = 1e-3;
    for _ in 0..steps {
        values[dq_first] = 0.1 * (time * 7.0f64).sin();
        // SAFETY: live component; every array holds the length passed with it.
        let statuses = unsafe {
            [
                (api.set_real)(component, inputs.as_ptr(), inputs.len(), values.as_ptr()),
                (api.get_real)(component, outputs.as_ptr(), outputs.len(), out.as_mut_ptr()),
                (api.do_step)(component, time, step, 1),
            ]
        };
        if statuses.iter().any(|s| *s != Fmi2Status::Ok) {
            return Err(format!("exchange at t = {time}: {statuses:?}").into());
        }
        time += step;
    }
    std::hint::black_box(&out);
    Ok(())
}
