//! Soak: 10⁷ control steps of one controller instance through the FMI entry points
//! (fmi2SetReal of q, q̇ → fmi2DoStep → fmi2GetReal of τ, as an importer's loop does),
//! with a deterministic measured motion around the home pose. Resident memory must stay
//! flat within 1 MB from the end of a 10⁵-step warm-up to the last step, and the live
//! heap bytes (counting allocator) must not change at all.
//!
//! `FMI_SOAK_STEPS` overrides the number of steps (default 10⁷) for local experiments.

use fmu::entry_points as ep;
use fmu::fmi2_types::*;
use fmu::FmuModel;
use fmu_controller::ControllerModel;
use std::ptr::null;
use std::time::Instant;

type M = ControllerModel;

#[path = "common/live_bytes_allocator.rs"]
mod live_bytes_allocator;
use live_bytes_allocator::{live_bytes, CountingAllocator};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

/// Resident set size of this process [kB] (`VmRSS` of /proc/self/status).
fn resident_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    status
        .lines()
        .find_map(|line| line.strip_prefix("VmRSS:"))
        .and_then(|rest| rest.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmRSS in /proc/self/status")
}

fn vrs(name: &str, len: usize) -> Vec<u32> {
    (1..=len)
        .map(|i| {
            M::variables()
                .by_name(&format!("{name}[{i}]"))
                .map(|(vr, _)| vr)
                .unwrap_or_else(|| panic!("no variable {name}[{i}]"))
        })
        .collect()
}

unsafe extern "C" fn ignore_log(
    _environment: Fmi2ComponentEnvironment,
    _instance: Fmi2String,
    _status: Fmi2Status,
    _category: Fmi2String,
    _format: Fmi2String,
    _argument: Fmi2String,
) {
}

type FixedLogger = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    Fmi2Status,
    Fmi2String,
    Fmi2String,
    Fmi2String,
);

fn set(c: Fmi2Component, vrs: &[u32], values: &[f64]) {
    assert_eq!(vrs.len(), values.len());
    // SAFETY: both arrays hold vrs.len() elements.
    let status = unsafe { ep::set_real::<M>(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
    assert_eq!(status, Fmi2Status::Ok);
}

fn get(c: Fmi2Component, vrs: &[u32], out: &mut [f64]) {
    assert_eq!(vrs.len(), out.len());
    // SAFETY: both arrays hold vrs.len() elements.
    let status = unsafe { ep::get_real::<M>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
    assert_eq!(status, Fmi2Status::Ok);
}

#[test]
fn ten_million_control_steps_keep_memory_flat() {
    let steps: u64 = std::env::var("FMI_SOAK_STEPS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000_000);
    const WARM_UP: u64 = 100_000;
    const SAMPLE_EVERY: u64 = 1_000_000;
    let (q_vrs, dq_vrs, tau_vrs) = (vrs("q", 7), vrs("dq", 7), vrs("tau", 7));
    let (p_vrs, p_d_vrs) = (vrs("p", 3), vrs("p_d", 3));
    let (quat_vrs, quat_d_vrs) = (vrs("quat", 4), vrs("quat_d", 4));
    // SAFETY: the layer calls the logger with "%s" and one string argument only.
    let logger = unsafe {
        std::mem::transmute::<
            FixedLogger,
            unsafe extern "C" fn(
                Fmi2ComponentEnvironment,
                Fmi2String,
                Fmi2Status,
                Fmi2String,
                Fmi2String,
                ...
            ),
        >(ignore_log)
    };
    let functions = Fmi2CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let guid = std::ffi::CString::new(M::info().guid.clone()).expect("GUID");
    // SAFETY: valid strings and callbacks (copied by the layer).
    let c = unsafe {
        ep::instantiate::<M>(
            c"soak".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            null(),
            &functions,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    };
    assert!(!c.is_null());
    assert_eq!(
        ep::setup_experiment::<M>(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
        Fmi2Status::Ok
    );
    assert_eq!(ep::enter_initialization_mode::<M>(c), Fmi2Status::Ok);
    set(c, &q_vrs, &HOME);
    // Hold the home pose: the reference is the tip pose at home.
    let (mut p, mut quat) = ([0.0; 3], [0.0; 4]);
    get(c, &p_vrs, &mut p);
    get(c, &quat_vrs, &mut quat);
    set(c, &p_d_vrs, &p);
    set(c, &quat_d_vrs, &quat);
    assert_eq!(ep::exit_initialization_mode::<M>(c), Fmi2Status::Ok);

    let step = 1e-3;
    let (mut q, mut dq, mut tau) = ([0.0; 7], [0.0; 7], [0.0; 7]);
    let mut resident = Vec::with_capacity((steps / SAMPLE_EVERY) as usize + 3);
    let mut live_after_warm_up = 0;
    let mut max_torque = 0.0f64;
    let started = Instant::now();
    for k in 0..steps {
        // A deterministic measured motion: ±0.05 rad around home, periods 1–2.2 s,
        // repeating every 10⁴ steps so the reference time does not grow large.
        let t = (k % 10_000) as f64 * step;
        for j in 0..7 {
            let w = std::f64::consts::TAU / (1.0 + 0.2 * j as f64);
            q[j] = HOME[j] + 0.05 * (w * t).sin();
            dq[j] = 0.05 * w * (w * t).cos();
        }
        set(c, &q_vrs, &q);
        set(c, &dq_vrs, &dq);
        let status = ep::do_step::<M>(c, k as f64 * step, step, FMI2_TRUE);
        assert_eq!(status, Fmi2Status::Ok, "step {k}");
        get(c, &tau_vrs, &mut tau);
        if k % 1000 == 0 {
            max_torque = tau.iter().fold(max_torque, |m, t| m.max(t.abs()));
            assert!(tau.iter().all(|t| t.is_finite()), "step {k}: {tau:?}");
        }
        if k + 1 == WARM_UP {
            live_after_warm_up = live_bytes();
            resident.push(resident_kb());
        } else if k + 1 > WARM_UP && (k + 1) % SAMPLE_EVERY == 0 {
            resident.push(resident_kb());
        }
    }
    let elapsed = started.elapsed();
    resident.push(resident_kb());
    let live_growth = live_bytes() - live_after_warm_up;
    ep::free_instance::<M>(c);
    let (low, high) = (
        resident.iter().copied().min().unwrap_or(0),
        resident.iter().copied().max().unwrap_or(0),
    );
    println!(
        "{steps} steps in {:.1} s ({:.2} µs per set q, set q̇, step, get τ); resident {low}–{high} kB \
         over {} samples; live heap growth {live_growth} bytes; max |τ| {max_torque:.1} N·m",
        elapsed.as_secs_f64(),
        elapsed.as_secs_f64() * 1e6 / steps as f64,
        resident.len()
    );
    fmu_conformance::figures::record_figures(
        "fmi soak",
        "arm7",
        &[
            ("steps", steps as f64),
            ("resident_growth_kb", (high - low) as f64),
            ("live_heap_growth_bytes", live_growth as f64),
            ("max_abs_tau_nm", max_torque),
        ],
    );
    assert!(
        high - low <= 1024,
        "resident memory grew by {} kB",
        high - low
    );
    assert_eq!(
        live_growth, 0,
        "the control loop leaked {live_growth} bytes"
    );
}
