"""The Python-side references are self-consistent: v_d, a_d are the derivatives of p_d, quat_d."""

from __future__ import annotations

import numpy as np
import pytest

from references import MinimumJerkPose, PeriodicPath, ramped_phase
from rotations import quaternion_from_axis_angle, quaternion_multiply

START_Q = quaternion_from_axis_angle([1.0, 0.0, 0.0], np.pi)
REFERENCES = {
    "circle": PeriodicPath("circle", np.array([0.4, 0.0, 0.5]), START_Q),
    "figure_eight": PeriodicPath("figure_eight", np.array([0.4, 0.0, 0.5]), START_Q, tilt=0.3),
    "minimum_jerk": MinimumJerkPose(np.array([0.4, 0.0, 0.5]), START_Q, np.array([0.3, 0.2, 0.4]),
                                    quaternion_multiply(START_Q, quaternion_from_axis_angle([0, 1, 1], 0.5)), 2.0),
}
H = 1e-5


def angular_velocity_by_difference(reference, t: float) -> np.ndarray:
    """ω from (q(t+h) ⊗ q(t−h)⁻¹) ≈ exp(ω·2h) in the base frame."""
    plus, minus = reference(t + H).quaternion, reference(t - H).quaternion
    relative = quaternion_multiply(plus, np.array([minus[0], *(-minus[1:])]))
    return 2 * relative[1:] * np.sign(relative[0]) / (2 * H)


@pytest.mark.parametrize("name", REFERENCES)
def test_velocity_and_acceleration_are_derivatives(name):
    reference = REFERENCES[name]
    for t in np.linspace(0.05, 3.9, 40):
        now = reference(t)
        dp = (reference(t + H).position - reference(t - H).position) / (2 * H)
        dv = (reference(t + H).velocity - reference(t - H).velocity) / (2 * H)
        np.testing.assert_allclose(now.velocity[:3], dp, atol=1e-7)
        np.testing.assert_allclose(now.velocity[3:], angular_velocity_by_difference(reference, t), atol=1e-7)
        np.testing.assert_allclose(now.acceleration, dv, atol=1e-6)
        assert np.linalg.norm(now.quaternion) == pytest.approx(1.0, abs=1e-12)


def test_references_start_at_rest_at_the_start_pose():
    for reference in REFERENCES.values():
        start = reference(0.0)
        np.testing.assert_allclose(start.velocity, 0.0, atol=1e-15)
        np.testing.assert_allclose(start.position, [0.4, 0.0, 0.5], atol=1e-15)


def test_circle_has_the_requested_radius_and_frequency():
    circle = REFERENCES["circle"]
    center = np.array([0.5, 0.0, 0.5])
    for t in np.linspace(1.0, 5.0, 20):
        assert np.linalg.norm(circle(t).position - center) == pytest.approx(0.1, abs=1e-12)
    assert ramped_phase(3.0, np.pi, 1.0)[0] - ramped_phase(1.0, np.pi, 1.0)[0] == pytest.approx(2 * np.pi)
