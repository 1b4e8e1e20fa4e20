"""The FMUs work with more than our own master: fmpy.validate_fmu, fmpy.simulate_fmu, FMPy's SSP master."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet

from figures_table import POSITION_FLOOR_M, assert_within_documented
from mil.cosim import vector_names
from pinocchio_oracle import PinocchioChain
from repo_paths import MODELS_DIR, example_robot_data_dir, fmu_path
from rk4 import integrate_joint_dynamics
from rotations import rotation_angle_between
from scenarios import ROBOTS
from ssp_system import write_ssp
from tracking_metrics import report

# Every figure recorded here is asserted within 10× of its cell of the generated table
# fmu-interop of docs/validation.md §3 (tests/figures_table.py); below 1e-15 (rad, N·m) is round-off.
ROUND_OFF = 1e-15
ALL_FMUS = [(robot, role) for robot in ("arm7", "panda", "ur5") for role in ("controller", "plant")]
# Pinocchio models of the plants (URDF, base, tip) for the free-fall cross-check.
PLANT_MODELS = {
    "arm7": (lambda: MODELS_DIR / "arm7.urdf", "base_link", "tcp"),
    "panda": (lambda: example_robot_data_dir() / "panda_description/urdf/panda.urdf", "panda_link0", "panda_hand_tcp"),
}


@pytest.mark.parametrize(("robot_name", "role"), ALL_FMUS, ids=lambda value: str(value))
def test_validate_fmu_finds_no_problem(robot_name, role):
    problems = validate_fmu(str(fmu_path(robot_name, role)))
    assert problems == []


@pytest.mark.parametrize("variant", ["bare", "payload", "friction"])
@pytest.mark.parametrize("robot_name", list(PLANT_MODELS))
def test_plant_alone_with_simulate_fmu_falls_like_pinocchio(robot_name, variant):
    """fmpy.simulate_fmu of the plant with τ = 0 from home: q(0.2 s) (plant integrator at 1e-4 s) =
    Pinocchio RK4 at the same 1e-4 s step, to 1e-8 rad;
    also with a 1 kg payload at (0.02, 0, 0.05) in the tip frame, and with viscous friction."""
    robot = ROBOTS[robot_name]
    dof = len(robot.home)
    integrator_step, duration = 1e-4, 0.2
    start = dict(zip(vector_names("q0", dof), robot.home))
    start["integrator_step"] = integrator_step
    payload_center = np.array([0.02, 0.0, 0.05])
    friction = np.linspace(0.5, 2.0, dof)
    if variant == "payload":
        start.update({"payload_mass": 1.0, **dict(zip(vector_names("payload_com", 3), payload_center))})
    if variant == "friction":
        start.update(dict(zip(vector_names("friction", dof), friction)))
    result = simulate_fmu(str(robot.plant), stop_time=duration, output_interval=1e-3, start_values=start,
                          output=vector_names("q", dof))
    q_fmu = np.array([result[name][-1] for name in vector_names("q", dof)])
    assert result["time"][-1] == pytest.approx(duration)
    locate, base, tip = PLANT_MODELS[robot_name]
    oracle = PinocchioChain(locate(), base, tip)
    if variant == "payload":
        oracle.add_tip_payload(1.0, payload_center)
    home = np.asarray(robot.home)
    viscous = (lambda q, dq: -friction * dq) if variant == "friction" else None
    q_reference, _ = integrate_joint_dynamics(oracle, home, np.zeros(dof), duration, integrator_step, viscous)
    print(f"free fall {robot_name} ({variant}): |Δq| = {np.linalg.norm(q_reference - np.asarray(robot.home)):.3f} rad, "
          f"FMU vs Pinocchio max {np.max(np.abs(q_fmu - q_reference)):.2e} rad")
    fall, difference = float(np.linalg.norm(q_reference - home)), float(np.max(np.abs(q_fmu - q_reference)))
    report("plant alone vs pinocchio rk4", robot_name, variant=variant, fall_rad=fall,
           max_q_difference_rad=difference)
    assert fall > 1e-2  # it really fell
    np.testing.assert_allclose(q_fmu, q_reference, atol=1e-8)
    assert_within_documented(difference, "plant alone vs pinocchio rk4", robot_name, "max_q_difference_rad",
                             floor=ROUND_OFF, variant=variant)


@pytest.mark.parametrize("robot_name", ["arm7"])
def test_ssp_coupling_with_fmpy_master_reaches_the_goal(robot_name, tmp_path):
    """FMPy's SSP master (Jacobi coupling, one-step delay) with the controller's minimum-jerk generator."""
    robot = ROBOTS[robot_name]
    dof = len(robot.home)
    position, quaternion = robot.home_pose()
    goal = position + np.array([0.05, -0.05, 0.05])
    values = {"controller.reference": 1, "controller.ref_duration": 1.5}
    values.update({f"controller.ref_p[{i + 1}]": goal[i] for i in range(3)})
    values.update({f"controller.ref_quat[{i + 1}]": quaternion[i] for i in range(4)})
    values.update({f"controller.q_null[{i + 1}]": robot.home[i] for i in range(dof)})
    values.update({f"plant.q0[{i + 1}]": robot.home[i] for i in range(dof)})
    parameters = ParameterSet(name="scenario", parameters=[Parameter(name=k, value=v) for k, v in values.items()])
    ssp = write_ssp(tmp_path / f"{robot_name}.ssp", robot.controller, robot.plant)
    result = simulate_ssp(str(ssp), stop_time=3.0, step_size=1e-3, parameter_set=parameters)
    p = np.column_stack([result[f"plant.p[{i}]"] for i in range(1, 4)])
    quat = np.column_stack([result[f"plant.quat[{i}]"] for i in range(1, 5)])
    final_error = np.linalg.norm(p[-1] - goal)
    print(f"SSP {robot_name}: final position error {final_error * 1e6:.3g} µm after moving {np.linalg.norm(goal - position) * 1e3:.1f} mm")
    assert np.all(np.isfinite(p))
    assert np.linalg.norm(p[-1] - position) > 0.05  # it really moved
    report("ssp minimum-jerk", robot_name, move_m=float(np.linalg.norm(goal - position)),
           final_error_m=float(final_error))
    assert final_error <= 1e-3
    assert rotation_angle_between(quaternion, quat[-1])[0] <= 1e-2
    assert_within_documented(float(final_error), "ssp minimum-jerk", robot_name, "final_error_m", floor=POSITION_FLOOR_M)


@pytest.mark.parametrize("robot_name", list(PLANT_MODELS))
def test_controller_alone_with_simulate_fmu_holds_gravity(robot_name):
    """fmpy.simulate_fmu of the controller alone, inputs held at home at rest with the
    desired pose equal to the home pose: every law term but gravity compensation vanishes
    (zero task error, zero velocity, posture at q₀), so τ must be Pinocchio's g(q_home)."""
    robot = ROBOTS[robot_name]
    dof = len(robot.home)
    home = np.asarray(robot.home)
    position, quaternion = robot.home_pose()
    start = dict(zip(vector_names("q", dof), map(float, home)))
    start.update(zip(vector_names("p_d", 3), map(float, position)))
    start.update(zip(vector_names("quat_d", 4), map(float, quaternion)))
    outputs = vector_names("tau", dof) + ["status", "err_pos", "err_ori"]
    result = simulate_fmu(str(robot.controller), stop_time=0.05, output_interval=1e-3,
                          start_values=start, output=outputs)
    assert result["time"][-1] == pytest.approx(0.05)
    locate, base, tip = PLANT_MODELS[robot_name]
    gravity = PinocchioChain(locate(), base, tip).terms(home, np.zeros(dof)).gravity
    tau = np.array([result[name] for name in vector_names("tau", dof)]).T
    print(f"controller alone {robot_name}: {len(tau)} samples, max |τ − g| = {np.max(np.abs(tau - gravity)):.2e} N·m, "
          f"err_pos max {np.max(result['err_pos']):.1e} m")
    assert np.all(result["status"] == 0)
    assert np.max(result["err_pos"]) < 1e-9 and np.max(result["err_ori"]) < 1e-9
    np.testing.assert_allclose(tau, np.broadcast_to(gravity, tau.shape), rtol=1e-9, atol=1e-9)
    worst = float(np.max(np.abs(tau - gravity)))
    report("controller alone holds gravity", robot_name, max_tau_minus_g_nm=worst)
    assert_within_documented(worst, "controller alone holds gravity", robot_name, "max_tau_minus_g_nm",
                             floor=ROUND_OFF)
