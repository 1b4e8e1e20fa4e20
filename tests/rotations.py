"""Unit quaternions (w, x, y, z) and rotation matrices, as the FMU variables use them."""

from __future__ import annotations

import numpy as np


def quaternion_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a ⊗ b."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ])


def quaternion_from_axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    """q = (cos θ/2, sin θ/2 · k) for a unit axis k."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])


def quaternion_to_matrix(q: np.ndarray) -> np.ndarray:
    """R(q) for a unit quaternion q = (w, x, y, z)."""
    w, x, y, z = np.asarray(q) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rotation_angle_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle of a⁻¹ ⊗ b for rows of unit quaternions: 2·atan2(|vec|, |w|) ∈ [0, π] (sign-invariant)."""
    a, b = np.atleast_2d(a), np.atleast_2d(b)
    a = a / np.linalg.norm(a, axis=1, keepdims=True)
    b = b / np.linalg.norm(b, axis=1, keepdims=True)
    dot = np.abs(np.sum(a * b, axis=1))
    relative_vector = np.linalg.norm(
        a[:, :1] * b[:, 1:] - b[:, :1] * a[:, 1:] - np.cross(a[:, 1:], b[:, 1:]), axis=1
    )
    return 2.0 * np.arctan2(relative_vector, dot)


def axis_angle_between(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, float]:
    """(k, θ) with b = a ⊗ q(k, θ) (the rotation from a to b in a's frame)."""
    conjugate = np.array([a[0], -a[1], -a[2], -a[3]])
    relative = quaternion_multiply(conjugate, b)
    if relative[0] < 0:
        relative = -relative
    vector_norm = np.linalg.norm(relative[1:])
    angle = 2.0 * np.arctan2(vector_norm, relative[0])
    axis = relative[1:] / vector_norm if vector_norm > 0 else np.array([0.0, 0.0, 1.0])
    return axis, angle
