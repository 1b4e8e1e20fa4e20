"""Issue 11: the plant FMU as a real robot, through FMPy.

Open loop against Pinocchio (armature as model.armature, scaled body inertias), and closed
loop with the controller FMU: each effect's signature on tracking (stiction's offset under
Cartesian PD + g, sensor noise raising the RMS error with its level, latency shrinking the
range of stable gains). The figures are in docs/validation.md ("The plant as a real robot");
each is asserted within 10× of what that page says.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from fmpy import simulate_fmu

from mil.cosim import vector_names
from figures_table import assert_within_documented, documented
from pinocchio_oracle import PinocchioChain
from references import PoseHold
from repo_paths import MODELS_DIR
from scenarios import LAW_CARTESIAN_PD, ROBOTS, gains_for, run_tracking
from rk4 import integrate_joint_dynamics
from tracking_metrics import report, tracking_figures

ROBOT = ROBOTS["arm7"]
DOF = len(ROBOT.home)
HOME = np.asarray(ROBOT.home)
# The closed-loop figures are asserted within 10× of what the generated table of
# docs/validation.md, "The plant as a real robot", shows (tests/figures_table.py).
SWEEP_KP = (1e2, 4e2, 1.6e3, 6.4e3, 2.56e4, 1e5)


def within_ten_times(value: float, documented: float) -> bool:
    return documented / 10 <= value <= documented * 10


def oracle() -> PinocchioChain:
    return PinocchioChain(MODELS_DIR / "arm7.urdf", "base_link", "tcp")


def free_motion(chain: PinocchioChain, q0: np.ndarray, dq0: np.ndarray, duration: float, step: float) -> np.ndarray:
    """q(duration) for τ = 0 (the tests' one RK4, tests/rk4.py)."""
    return integrate_joint_dynamics(chain, q0, dq0, duration, step)[0]


def plant_final_q(start: dict, duration: float) -> np.ndarray:
    result = simulate_fmu(str(ROBOT.plant), stop_time=duration, output_interval=1e-3, start_values=start,
                          output=vector_names("q", DOF))
    assert result["time"][-1] == pytest.approx(duration)
    return np.array([result[name][-1] for name in vector_names("q", DOF)])


def test_armature_free_motion_equals_pinocchio_aba_with_model_armature():
    """τ = 0 from a non-zero velocity for 0.5 s at the default integrator step (1 ms) vs Pinocchio's ABA
    with model.armature integrated at 2e-5 s: within 1e-7 rad."""
    armature = np.linspace(0.05, 0.3, DOF)
    dq0 = np.linspace(0.8, -0.6, DOF)
    start = dict(zip(vector_names("q0", DOF), HOME))
    start.update(zip(vector_names("dq0", DOF), dq0))
    start.update(zip(vector_names("armature", DOF), armature))
    q_fmu = plant_final_q(start, 0.5)
    chain = oracle()
    chain.model.armature[chain.idx_v] = armature
    chain.data = chain.model.createData()
    q_ref = free_motion(chain, HOME, dq0, 0.5, 2e-5)
    q_no_armature = free_motion(oracle(), HOME, dq0, 0.5, 1e-3)
    error = np.max(np.abs(q_fmu - q_ref))
    print(f"armature free motion 0.5 s: FMU vs Pinocchio max {error:.2e} rad; "
          f"armature changes q by {np.max(np.abs(q_ref - q_no_armature)):.3f} rad")
    effect = float(np.max(np.abs(q_ref - q_no_armature)))
    report("armature free motion vs pinocchio", "arm7", max_q_difference_rad=float(error), effect_rad=effect)
    assert effect > 1e-2  # the armature matters
    assert error <= 1e-7
    # Within 10× of the generated table plant-effects-open-loop (docs/validation.md §5).
    assert_within_documented(float(error), "armature free motion vs pinocchio", "arm7", "max_q_difference_rad",
                             floor=1e-15)


def test_mass_and_inertia_scaling_equal_pinocchio_with_the_same_scaled_inertias():
    """Bodies with m_k → s_k m_k (centre of mass kept) and I_c,k → r_k I_c,k: free fall 0.2 s
    equals Pinocchio with the same inertias (plant at integrator_step 1e-4 s, Pinocchio RK4 at 1e-4 s)."""
    mass_scale = np.linspace(0.7, 1.5, DOF)
    inertia_scale = np.linspace(1.4, 0.6, DOF)
    start = dict(zip(vector_names("q0", DOF), HOME))
    start["integrator_step"] = 1e-4
    start.update(zip(vector_names("mass_scale", DOF), mass_scale))
    start.update(zip(vector_names("inertia_scale", DOF), inertia_scale))
    q_fmu = plant_final_q(start, 0.2)
    chain = oracle()
    for k, joint in enumerate(chain.joint_ids):
        inertia = chain.model.inertias[joint]
        chain.model.inertias[joint] = pin.Inertia(inertia.mass * mass_scale[k], inertia.lever,
                                                  inertia.inertia * inertia_scale[k])
    chain.data = chain.model.createData()
    q_ref = free_motion(chain, HOME, np.zeros(DOF), 0.2, 1e-4)
    q_nominal = free_motion(oracle(), HOME, np.zeros(DOF), 0.2, 1e-4)
    error = np.max(np.abs(q_fmu - q_ref))
    print(f"scaled bodies free fall 0.2 s: FMU vs Pinocchio max {error:.2e} rad; "
          f"scaling changes q by {np.max(np.abs(q_ref - q_nominal)):.2e} rad")
    effect = float(np.max(np.abs(q_ref - q_nominal)))
    report("scaled bodies free fall vs pinocchio", "arm7", max_q_difference_rad=float(error), effect_rad=effect)
    assert effect > 1e-3
    assert error <= 1e-8
    assert_within_documented(float(error), "scaled bodies free fall vs pinocchio", "arm7", "max_q_difference_rad",
                             floor=1e-15)


def hold(offset: np.ndarray, stop_time: float, law: int = 4, controller: dict | None = None,
         plant: dict | None = None):
    position, quaternion = ROBOT.home_pose()
    return run_tracking(ROBOT, PoseHold(position + offset, quaternion), stop_time=stop_time, law=law,
                        controller_parameters=controller, plant_parameters=plant)


def test_stiction_leaves_an_offset_under_cartesian_pd_and_gravity_compensation():
    """A 1 cm step under PD + g: without friction the tip converges; with 1.5 N·m of Coulomb
    friction on every joint it sticks short of the goal (the offset stays at the end)."""
    gains = gains_for(LAW_CARTESIAN_PD, DOF)
    offset = np.array([0.01, 0.0, 0.0])
    smooth = tracking_figures(hold(offset, 3.0, LAW_CARTESIAN_PD, gains), start=2.5)
    coulomb = dict(zip(vector_names("coulomb", DOF), [1.5] * DOF))
    sticky = tracking_figures(hold(offset, 3.0, LAW_CARTESIAN_PD, gains, coulomb), start=2.5)
    report("stiction under PD + g", "arm7", offset_without_m=smooth.max_position, offset_with_m=sticky.max_position)
    assert smooth.max_position < 1e-4
    assert sticky.max_position > 10 * smooth.max_position
    assert within_ten_times(sticky.max_position, documented("stiction under PD + g", "arm7", "offset_with_m"))


def test_velocity_noise_raises_the_rms_error_with_its_level():
    """Holding home under OSID with Gaussian noise on the dq outputs: RMS position error ∝ σ."""
    rms = {}
    for std in (0.0, 1e-3, 1e-2):
        noise = dict(zip(vector_names("noise_dq_std", DOF), [std] * DOF))
        rms[std] = tracking_figures(hold(np.zeros(3), 1.5, plant=noise), start=0.5).rms_position
        report("velocity noise", "arm7", noise_dq_std=std, rms_position_m=rms[std])
    assert rms[0.0] < rms[1e-3] / 10
    assert rms[1e-2] > 3 * rms[1e-3]
    for std in (1e-3, 1e-2):
        assert within_ten_times(rms[std], documented("velocity noise", "arm7", "rms_position_m", noise_dq_std=std))


def largest_stable_kp(delay_steps: int) -> float:
    """The largest K_P of SWEEP_KP (tried in order, stopping at the first unstable one) that holds
    the 2 cm step to < 1 mm over 1.2 … 1.5 s; recorded with the first unstable gain and its error."""
    stable, unstable = 0.0, {}
    for kp in SWEEP_KP:
        gains = {f"kp[{i}]": kp for i in range(1, 7)}
        result = hold(np.array([0.02, 0.0, 0.0]), 1.5, controller=gains,
                      plant={"output_delay_steps": delay_steps})
        final = tracking_figures(result, start=1.2)
        ok = bool(np.isfinite(final.max_position) and final.max_position < 1e-3)
        report("latency vs gain", "arm7", delay_steps=delay_steps, kp=kp, max_error_m=final.max_position, stable=ok)
        if not ok:
            unstable = {"first_unstable_kp": kp, "first_unstable_max_error_m": final.max_position}
            break
        stable = kp
    report("largest stable gain", "arm7", delay_steps=delay_steps, largest_stable_kp=stable, **unstable)
    return stable


def test_output_latency_shrinks_the_stable_gain_range():
    """OSID holding a 2 cm step: the largest stable K_P (of ×4 steps from 100) with the outputs
    delayed 5 ms is far below the one without delay."""
    undelayed, delayed = largest_stable_kp(0), largest_stable_kp(5)
    print(f"largest stable kp: {undelayed:g} without delay, {delayed:g} with 5 steps")
    assert delayed < undelayed / 4
    for delay_steps, measured in ((0, undelayed), (5, delayed)):
        shown = documented("largest stable gain", "arm7", "largest_stable_kp", delay_steps=delay_steps)
        assert within_ten_times(measured, shown)


def test_noise_and_delays_continue_bit_for_bit_after_fmu_state_restore_through_fmpy(tmp_path):
    """FMPy's FMU2Slave: get + serialize the FMU state mid-run with noise, Coulomb, mismatch and
    both delays on; the continuation after setFMUstate and after deserialize equals the first."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    description = read_model_description(str(ROBOT.plant))
    refs = {v.name: v.valueReference for v in description.modelVariables}
    slave = FMU2Slave(guid=description.guid, unzipDirectory=extract(str(ROBOT.plant), str(tmp_path)),
                      modelIdentifier=description.coSimulation.modelIdentifier, instanceName="plant")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    reals = {**dict(zip(vector_names("q0", DOF), HOME)), **dict(zip(vector_names("noise_q_std", DOF), [1e-3] * DOF)),
             **dict(zip(vector_names("noise_dq_std", DOF), [1e-2] * DOF)), "coulomb[2]": 1.0, "mass_scale[3]": 1.3}
    slave.setReal([refs[n] for n in reals], list(reals.values()))
    slave.setInteger([refs["noise_seed"], refs["output_delay_steps"], refs["input_delay_steps"]], [5, 3, 2])
    slave.exitInitializationMode()
    outputs = [refs[n] for n in vector_names("q", DOF) + vector_names("dq", DOF)]
    taus = [refs[n] for n in vector_names("tau", DOF)]

    def run(start: int, steps: int) -> np.ndarray:
        rows = []
        for n in range(start, start + steps):
            slave.setReal(taus, list(2.0 * np.sin(0.05 * n + np.arange(DOF))))
            slave.doStep(currentCommunicationPoint=n * 1e-3, communicationStepSize=1e-3)
            rows.append(slave.getReal(outputs))
        return np.array(rows)

    run(0, 40)
    state = slave.getFMUstate()
    serialized = slave.serializeFMUstate(state)
    first = run(40, 30)
    slave.setFMUstate(state)
    again = run(40, 30)
    restored = slave.deSerializeFMUstate(serialized)
    slave.setFMUstate(restored)
    third = run(40, 30)
    slave.freeFMUstate(state)
    slave.freeFMUstate(restored)
    slave.terminate()
    slave.freeInstance()
    assert np.array_equal(first, again) and np.array_equal(first, third)
    assert np.std(np.diff(first[:, DOF:], axis=0)) > 1e-3  # the noise is really on
