//! One communication point of the controller FMU through its C ABI, for the default
//! robot, in the master's order fmi2SetReal(every input) → fmi2GetReal(every Real
//! output) → fmi2DoStep: one control step (the get evaluates, the step only commits).
//! Also the order set → step → get, which needs two (the step evaluates the inputs just
//! set before committing, the get evaluates the held inputs at t + h), and one
//! evaluation alone (set + get, no step).
use criterion::{criterion_group, criterion_main, Criterion};
use fmu::fmi2_types::Fmi2Status;
use fmu::{Causality, FmuModel};
use fmu_conformance::{real_vrs, FmuLibrary, TestInstance};
use fmu_controller::ControllerModel;
use std::hint::black_box;

fn communication_point(c: &mut Criterion) {
    let exe = std::env::current_exe().expect("bench executable path");
    let library_path = exe
        .parent()
        .expect("target/<profile>/deps")
        .join("libfmu_controller.so");
    let library = FmuLibrary::load(&library_path).expect("load the controller cdylib");
    let table = ControllerModel::variables();
    let instance =
        TestInstance::new(&library, "bench", &ControllerModel::info().guid).expect("instantiate");
    let inputs = real_vrs(table, Causality::Input);
    let outputs = real_vrs(table, Causality::Output);
    let by_name = |name: &str| table.by_name(name).map(|(vr, _)| vr).expect(name);
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let mut values: Vec<f64> = vec![0.0; inputs.len()];
    for (i, vr) in inputs.iter().enumerate() {
        let name = &table.variables()[*vr as usize].name;
        values[i] = match name.as_str() {
            "quat_d[2]" => 1.0,
            "p_d[1]" => 0.35,
            "p_d[2]" => 0.05,
            "p_d[3]" => 0.45,
            _ => 0.0,
        };
        if let Some(index) = name
            .strip_prefix("q[")
            .or_else(|| name.strip_prefix("q_null["))
            .and_then(|rest| rest.strip_suffix(']'))
            .and_then(|n| n.parse::<usize>().ok())
        {
            values[i] = home.get(index - 1).copied().unwrap_or(0.0);
        }
    }
    let dq_first = inputs
        .iter()
        .position(|&vr| vr == by_name("dq[1]"))
        .expect("dq[1]");
    instance.initialize(&[]).expect("initialize");
    assert_eq!(instance.set_real(&inputs, &values), Fmi2Status::Ok);
    let mut out = vec![0.0; outputs.len()];
    let mut time = 0.0;
    let step = 1e-3;
    let api = instance.api;
    let component = instance.component;
    // SAFETY: live component, arrays of the stated lengths (also for `get` and `do_step`).
    let set = |values: &[f64]| unsafe {
        (api.set_real)(component, inputs.as_ptr(), inputs.len(), values.as_ptr())
    };
    // SAFETY: live component, `outputs` and `out` of the same length.
    let get = |out: &mut [f64]| unsafe {
        (api.get_real)(component, outputs.as_ptr(), outputs.len(), out.as_mut_ptr())
    };
    // SAFETY: live component.
    let do_step = |time: f64| unsafe { (api.do_step)(component, time, step, 1) };
    c.bench_function("fmi2_set_inputs_get_outputs_do_step_default_robot", |b| {
        b.iter(|| {
            values[dq_first] = 0.1 * (time * 7.0f64).sin();
            let statuses = (set(&values), get(&mut out), do_step(time));
            black_box(statuses);
            time += step;
            black_box(&out);
        })
    });
    c.bench_function("fmi2_set_inputs_do_step_get_outputs_default_robot", |b| {
        b.iter(|| {
            values[dq_first] = 0.1 * (time * 7.0f64).sin();
            let statuses = (set(&values), do_step(time), get(&mut out));
            black_box(statuses);
            time += step;
            black_box(&out);
        })
    });
    // One evaluation alone (set inputs + get outputs, no step): the feedthrough path.
    c.bench_function("fmi2_set_inputs_get_outputs_default_robot", |b| {
        b.iter(|| {
            values[dq_first] = 0.1 * (time * 7.0f64).sin();
            black_box((set(&values), get(&mut out)));
            black_box(&out);
        })
    });
}

/// The same control step without the FMU (reference figure for the FMU overhead).
fn control_step_alone(c: &mut Criterion) {
    let params = fmu_controller::controller_variables::start_params();
    let mut controller =
        control::Controller::new(fmu_controller::robot::Model, params).expect("valid parameters");
    let mut inputs = control::Inputs {
        q: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
        p_d: [0.35, 0.05, 0.45],
        quat_d: [0.0, 1.0, 0.0, 0.0],
        ..control::Inputs::default()
    };
    let mut out = control::Outputs::default();
    let mut time = 0.0;
    c.bench_function("control_step_alone_default_robot", |b| {
        b.iter(|| {
            inputs.dq[0] = 0.1 * (time * 7.0f64).sin();
            time += 1e-3;
            let result = controller.step(time, 1e-3, black_box(&inputs), &mut out);
            black_box((result.is_ok(), &out));
        })
    });
}

criterion_group!(benches, communication_point, control_step_alone);
criterion_main!(benches);
