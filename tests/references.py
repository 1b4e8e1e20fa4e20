"""Task-space references fed to the controller from Python: p_d, quat_d, v_d, a_d at t.

Each reference is smooth (C² in position, C¹ in angular velocity) and consistent: v_d
and a_d are the exact time derivatives of p_d and of the orientation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mil.cosim import vector_names
from rotations import quaternion_from_axis_angle, quaternion_multiply, quaternion_to_matrix, axis_angle_between


@dataclass(frozen=True)
class TaskReference:
    """Desired pose, twist (linear; angular) and its derivative at one instant."""

    position: np.ndarray
    quaternion: np.ndarray
    velocity: np.ndarray  # (6,)
    acceleration: np.ndarray  # (6,)

    def as_inputs(self) -> dict[str, float]:
        """The controller input names of docs/architecture.md."""
        values = {}
        for name, vector in [("p_d", self.position), ("quat_d", self.quaternion),
                             ("v_d", self.velocity), ("a_d", self.acceleration)]:
            values.update(zip(vector_names(name, len(vector)), map(float, vector)))
        return values


def minimum_jerk(t: float, duration: float) -> tuple[float, float, float]:
    """s = 10τ³ − 15τ⁴ + 6τ⁵ with τ = t/T clamped to [0, 1], and ṡ, s̈."""
    if duration <= 0 or t >= duration:
        return 1.0, 0.0, 0.0
    if t <= 0:
        return 0.0, 0.0, 0.0
    tau = t / duration
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    ds = 30 * tau**2 * (1 - tau) ** 2 / duration
    dds = 60 * tau * (1 - 3 * tau + 2 * tau**2) / duration**2
    return s, ds, dds


def ramped_phase(t: float, rate: float, ramp: float) -> tuple[float, float, float]:
    """θ, θ̇, θ̈ with θ̇ = rate·s(t/ramp) (minimum-jerk speed-up from rest), then constant rate."""
    if ramp <= 0:
        return rate * t, rate, 0.0
    if t >= ramp:
        return rate * (ramp / 2 + t - ramp), rate, 0.0
    tau = max(t, 0.0) / ramp
    integral = ramp * tau**4 * (2.5 - 3 * tau + tau**2)  # ∫₀ᵗ s dt
    s, ds, _ = minimum_jerk(t, ramp)
    return rate * integral, rate * s, rate * ds


@dataclass(frozen=True)
class PoseHold:
    """Constant pose, zero twist."""

    position: np.ndarray
    quaternion: np.ndarray

    def __call__(self, t: float) -> TaskReference:
        return TaskReference(np.asarray(self.position, float), np.asarray(self.quaternion, float),
                             np.zeros(6), np.zeros(6))


@dataclass(frozen=True)
class MinimumJerkPose:
    """Straight line and single-axis rotation from pose 0 to pose 1 along s(t) (minimum jerk)."""

    start_position: np.ndarray
    start_quaternion: np.ndarray
    goal_position: np.ndarray
    goal_quaternion: np.ndarray
    duration: float
    start_time: float = 0.0

    def __call__(self, t: float) -> TaskReference:
        s, ds, dds = minimum_jerk(t - self.start_time, self.duration)
        p0, p1 = np.asarray(self.start_position, float), np.asarray(self.goal_position, float)
        axis, angle = axis_angle_between(self.start_quaternion, self.goal_quaternion)
        quaternion = quaternion_multiply(self.start_quaternion, quaternion_from_axis_angle(axis, s * angle))
        axis_in_base = quaternion_to_matrix(self.start_quaternion) @ axis  # ω = R₀ k θ ṡ
        velocity = np.concatenate([(p1 - p0) * ds, axis_in_base * angle * ds])
        acceleration = np.concatenate([(p1 - p0) * dds, axis_in_base * angle * dds])
        return TaskReference(p0 + (p1 - p0) * s, quaternion, velocity, acceleration)


@dataclass(frozen=True)
class PeriodicPath:
    """p = p₀ + f(θ) in the plane spanned by unit vectors u, v; orientation R_z(α·sin θ)·R₀;
    θ = 2π·frequency·t after a minimum-jerk speed-up of `ramp` seconds.

    `shape` 'circle': f(θ) = r((1 − cos θ) u + sin θ v) (centre p₀ + r u); 'figure_eight':
    f(θ) = r(sin θ u + ½ sin 2θ v). α = `tilt` rad (0 keeps the orientation constant).
    """

    shape: str
    start_position: np.ndarray
    start_quaternion: np.ndarray
    radius: float = 0.1
    frequency: float = 0.5
    tilt: float = 0.0
    ramp: float = 1.0
    u: tuple[float, float, float] = (1.0, 0.0, 0.0)
    v: tuple[float, float, float] = (0.0, 1.0, 0.0)

    def _path(self, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r, u, v = self.radius, np.asarray(self.u, float), np.asarray(self.v, float)
        if self.shape == "circle":
            coefficients = [(1 - np.cos(theta), np.sin(theta)), (np.sin(theta), np.cos(theta)),
                            (np.cos(theta), -np.sin(theta))]
        elif self.shape == "figure_eight":
            coefficients = [(np.sin(theta), 0.5 * np.sin(2 * theta)), (np.cos(theta), np.cos(2 * theta)),
                            (-np.sin(theta), -2 * np.sin(2 * theta))]
        else:
            raise ValueError(f"unknown path shape {self.shape!r}")
        f, df, ddf = (r * (a * u + b * v) for a, b in coefficients)
        return f, df, ddf

    def __call__(self, t: float) -> TaskReference:
        theta, dtheta, ddtheta = ramped_phase(t, 2 * np.pi * self.frequency, self.ramp)
        f, df, ddf = self._path(theta)
        position = np.asarray(self.start_position, float) + f
        linear_velocity = df * dtheta
        linear_acceleration = ddf * dtheta**2 + df * ddtheta
        # φ = α sin θ about the base z axis: ω = φ̇ e_z, ω̇ = φ̈ e_z.
        phi = self.tilt * np.sin(theta)
        dphi = self.tilt * np.cos(theta) * dtheta
        ddphi = self.tilt * (np.cos(theta) * ddtheta - np.sin(theta) * dtheta**2)
        z = np.array([0.0, 0.0, 1.0])
        quaternion = quaternion_multiply(quaternion_from_axis_angle(z, phi), self.start_quaternion)
        return TaskReference(
            position, quaternion,
            np.concatenate([linear_velocity, dphi * z]),
            np.concatenate([linear_acceleration, ddphi * z]),
        )


def as_external_inputs(reference, extra=None):
    """Adapter for CoSimulation.external_inputs: t ↦ reference(t).as_inputs() (+ extra(t))."""

    def inputs(t: float) -> dict[str, float]:
        values = reference(t).as_inputs()
        if extra is not None:
            values.update(extra(t))
        return values

    return inputs
