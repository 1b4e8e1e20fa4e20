//! The 1:1 mapping between the FMU's stored values and `control::Params` / `Inputs` /
//! `Outputs` (slot layout in [`crate::controller_variables`]); allocation-free.

use crate::controller_variables::{ControllerVariables, NO_LIMIT};
use crate::robot::DOF;
use control::{Inputs, Law, NullProjector, Outputs, Params, ReferenceKind, TaskKind};
use fmu::{read_real_array, write_real_array, ModelError, Values};

/// An FMU limit as a `control::Params` limit: [`NO_LIMIT`] (or more) becomes infinity.
pub fn limit_from_fmu(value: f64) -> f64 {
    if value >= NO_LIMIT {
        f64::INFINITY
    } else {
        value
    }
}

fn invalid(name: &str, value: i32) -> ModelError {
    ModelError::InvalidParameter {
        name: name.to_owned(),
        reason: format!("{value} is not one of the enumerated values"),
    }
}

fn integer(values: &Values, slot: usize) -> i32 {
    values.integer.get(slot).copied().unwrap_or(0)
}

fn boolean(values: &Values, slot: usize) -> bool {
    values.boolean.get(slot).copied().unwrap_or(false)
}

fn real(values: &Values, slot: usize) -> f64 {
    values.real.get(slot).copied().unwrap_or(f64::NAN)
}

/// The controller parameters held in `values` (range checks are `Params::validate`'s).
pub fn read_params(v: &ControllerVariables, values: &Values) -> Result<Params<DOF>, ModelError> {
    let law_value = integer(values, v.law);
    let task_value = integer(values, v.task);
    let reference_value = integer(values, v.reference);
    let projector_value = integer(values, v.null_projector);
    let mut axis_mask = [true; 6];
    for (i, selected) in axis_mask.iter_mut().enumerate() {
        *selected = boolean(values, v.axis_mask.start + i);
    }
    Ok(Params {
        law: Law::from_index(law_value).ok_or_else(|| invalid("law", law_value))?,
        task: TaskKind::from_index(task_value).ok_or_else(|| invalid("task", task_value))?,
        axis_mask,
        reference: ReferenceKind::from_index(reference_value)
            .ok_or_else(|| invalid("reference", reference_value))?,
        ref_p: read_real_array(values, v.ref_p),
        ref_quat: read_real_array(values, v.ref_quat),
        ref_duration: real(values, v.ref_duration),
        ref_center: read_real_array(values, v.ref_center),
        ref_radius: real(values, v.ref_radius),
        ref_frequency: real(values, v.ref_frequency),
        ref_ori_amplitude: real(values, v.ref_ori_amplitude),
        kp: read_real_array(values, v.kp),
        kd: read_real_array(values, v.kd),
        zeta: read_real_array(values, v.zeta),
        use_damping_ratio: boolean(values, v.use_damping_ratio),
        kp_joint: read_real_array(values, v.kp_joint),
        kd_joint: read_real_array(values, v.kd_joint),
        kp_null: real(values, v.kp_null),
        kd_null: real(values, v.kd_null),
        null_projector: NullProjector::from_index(projector_value)
            .ok_or_else(|| invalid("null_projector", projector_value))?,
        tau_null_max: limit_from_fmu(real(values, v.tau_null_max)),
        dls_sigma_threshold: limit_from_fmu(real(values, v.dls_sigma_threshold)),
        dls_lambda_max: real(values, v.dls_lambda_max),
        tau_max: read_real_array::<DOF>(values, v.tau_max).map(limit_from_fmu),
        tau_rate_max: read_real_array::<DOF>(values, v.tau_rate_max).map(limit_from_fmu),
        err_clip_pos: limit_from_fmu(real(values, v.err_clip_pos)),
        err_clip_ori: limit_from_fmu(real(values, v.err_clip_ori)),
        gravity_comp: boolean(values, v.gravity_comp),
        coriolis_comp: boolean(values, v.coriolis_comp),
        joint_limit_gain: real(values, v.joint_limit_gain),
        joint_limit_margin: real(values, v.joint_limit_margin),
        use_q_null_input: boolean(values, v.use_q_null_input),
    })
}

/// The controller inputs held in `values`.
pub fn read_inputs(v: &ControllerVariables, values: &Values) -> Inputs<DOF> {
    Inputs {
        q: read_real_array(values, v.q),
        dq: read_real_array(values, v.dq),
        p_d: read_real_array(values, v.p_d),
        quat_d: read_real_array(values, v.quat_d),
        v_d: read_real_array(values, v.v_d),
        a_d: read_real_array(values, v.a_d),
        q_null: read_real_array(values, v.q_null),
    }
}

/// Stores the controller outputs into `values`.
pub fn write_outputs(v: &ControllerVariables, values: &mut Values, out: &Outputs<DOF>) {
    write_real_array(values, v.tau, &out.tau);
    write_real_array(values, v.p, &out.p);
    write_real_array(values, v.quat, &out.quat);
    write_real_array(values, v.p_ref, &out.p_ref);
    write_real_array(values, v.quat_ref, &out.quat_ref);
    for (slot, value) in [
        (v.err_pos, out.err_pos),
        (v.err_ori, out.err_ori),
        (v.sigma_min, out.sigma_min),
    ] {
        if let Some(stored) = values.real.get_mut(slot) {
            *stored = value;
        }
    }
    if let Some(stored) = values.boolean.get_mut(v.saturated) {
        *stored = out.saturated;
    }
    if let Some(stored) = values.integer.get_mut(v.status) {
        *stored = out.status;
    }
}
