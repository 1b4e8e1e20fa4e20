"""Reference kinematics and dynamics of a base → tip chain, computed with Pinocchio.

The chain is what the generated code models: joints off the base → tip path (e.g. the
Panda's fingers) are locked at 0 with `pinocchio.buildReducedModel`, and every quantity
is returned in *our* joint order (given by joint name) and in the base frame, following
the conventions of docs/architecture.md.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

GRAVITY_IN_BASE = np.array([0.0, 0.0, -9.81])
LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _links_and_joint_ends(urdf_path: Path) -> tuple[list[str], set[str], set[str]]:
    robot = ElementTree.parse(urdf_path).getroot()
    links = [link.get("name") for link in robot.findall("link")]
    parents = {joint.find("parent").get("link") for joint in robot.findall("joint")}
    children = {joint.find("child").get("link") for joint in robot.findall("joint")}
    return links, parents, children


def urdf_root(urdf_path: Path) -> str:
    """The root link of a URDF tree (the CLI's default base)."""
    links, _, children = _links_and_joint_ends(urdf_path)
    roots = [name for name in links if name not in children]
    if len(roots) != 1:
        raise ValueError(f"{urdf_path}: need exactly one root link, found {roots}")
    return roots[0]


def urdf_single_leaf(urdf_path: Path) -> str:
    """The only leaf link of a URDF tree (the CLI's default tip)."""
    links, parents, _ = _links_and_joint_ends(urdf_path)
    leaves = [name for name in links if name not in parents]
    if len(leaves) != 1:
        raise ValueError(f"{urdf_path}: need exactly one leaf link, found {leaves}")
    return leaves[0]


@dataclass(frozen=True)
class ModelTerms:
    """Every term of one state, in our joint order and the base frame."""

    position: np.ndarray  # (3,)
    rotation: np.ndarray  # (3, 3)
    jacobian: np.ndarray  # (6, n), linear rows first
    jacobian_derivative: np.ndarray  # (6, n)
    jacobian_dot_qdot: np.ndarray  # (6,)
    mass_matrix: np.ndarray  # (n, n)
    coriolis: np.ndarray  # (n,)
    gravity: np.ndarray  # (n,)


class PinocchioChain:
    """Pinocchio model of the chain base → tip of a URDF, addressed in our joint order."""

    def __init__(self, urdf_path: Path, base: str, tip: str, joint_names: list[str] | None = None):
        full = pin.buildModelFromUrdf(str(urdf_path))
        tip_id = full.getFrameId(tip, pin.FrameType.BODY)
        if tip_id >= full.nframes:
            raise ValueError(f"{urdf_path}: no link named {tip}")
        on_path = set()
        joint = full.frames[tip_id].parentJoint
        while joint != 0:
            on_path.add(joint)
            joint = full.parents[joint]
        locked = [j for j in range(1, full.njoints) if j not in on_path]
        self.model = pin.buildReducedModel(full, locked, pin.neutral(full)) if locked else full
        self.data = self.model.createData()
        self.tip_id = self.model.getFrameId(tip, pin.FrameType.BODY)
        self.base_id = self.model.getFrameId(base, pin.FrameType.BODY)
        if self.base_id >= self.model.nframes:
            raise ValueError(f"{urdf_path}: no link named {base}")
        if joint_names is None:  # Pinocchio's own order (for self-checks)
            joint_names = [self.model.names[j] for j in range(1, self.model.njoints)]
        if self.model.nv != len(joint_names):
            raise ValueError(f"chain has {self.model.nv} DOF, generated code {len(joint_names)}")
        # Our joint i ↔ Pinocchio configuration/velocity indices, matched by name.
        self.joint_ids = [self.model.getJointId(name) for name in joint_names]
        for name, joint_id in zip(joint_names, self.joint_ids):
            if joint_id >= self.model.njoints:
                raise ValueError(f"joint {name} of the generated code is not in the Pinocchio chain")
        self.idx_v = np.array([self.model.joints[j].idx_v for j in self.joint_ids])
        # The base must be fixed to the world: its placement is then constant.
        pin.framesForwardKinematics(self.model, self.data, pin.neutral(self.model))
        base_placement = self.data.oMf[self.base_id]
        if self.model.frames[self.base_id].parentJoint != 0:
            raise ValueError(f"base {base} moves with a joint")
        self.world_to_base = base_placement.inverse()
        self.rotation_base_world = self.world_to_base.rotation
        self.model.gravity.linear = base_placement.rotation @ GRAVITY_IN_BASE

    def add_tip_payload(self, mass: float, center_in_tip: np.ndarray) -> None:
        """Add a point mass at center_in_tip (tip frame) to the body carrying the tip frame."""
        frame = self.model.frames[self.tip_id]
        center = frame.placement.act(np.asarray(center_in_tip, float))
        joint = frame.parentJoint
        self.model.inertias[joint] = self.model.inertias[joint] + pin.Inertia(mass, center, np.zeros((3, 3)))
        self.data = self.model.createData()

    @property
    def dof(self) -> int:
        return self.model.nv

    def configuration(self, q: np.ndarray) -> np.ndarray:
        """Pinocchio configuration of our joint angles (continuous joints as cos, sin)."""
        q_pin = pin.neutral(self.model)
        for angle, joint_id in zip(q, self.joint_ids):
            joint = self.model.joints[joint_id]
            if joint.nq == 2:
                q_pin[joint.idx_q : joint.idx_q + 2] = [np.cos(angle), np.sin(angle)]
            else:
                q_pin[joint.idx_q] = angle
        return q_pin

    def velocity(self, dq: np.ndarray) -> np.ndarray:
        """Pinocchio velocity vector of our joint velocities."""
        v = np.zeros(self.model.nv)
        v[self.idx_v] = dq
        return v

    def position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower/upper position limits in our order (±inf for continuous joints)."""
        lower, upper = np.full(self.dof, -np.inf), np.full(self.dof, np.inf)
        for i, joint_id in enumerate(self.joint_ids):
            joint = self.model.joints[joint_id]
            if joint.nq == 1:
                lower[i] = self.model.lowerPositionLimit[joint.idx_q]
                upper[i] = self.model.upperPositionLimit[joint.idx_q]
        return lower, upper

    def effort_limits(self) -> np.ndarray:
        """URDF effort limits in our order."""
        return np.array([self.model.effortLimit[self.model.joints[j].idx_v] for j in self.joint_ids])

    def random_state(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """q uniform within the finite joint limits (else ±π), q̇ uniform in [−2, 2]."""
        lower, upper = self.position_limits()
        finite = np.isfinite(lower) & np.isfinite(upper) & (upper > lower)
        lower = np.where(finite, lower, -np.pi)
        upper = np.where(finite, upper, np.pi)
        return rng.uniform(lower, upper), rng.uniform(-2.0, 2.0, self.dof)

    def _to_base(self, motion: np.ndarray) -> np.ndarray:
        """Rotate stacked (linear; angular) 3-vectors of the world frame into the base frame."""
        rotated = motion.copy()
        rotated[:3] = self.rotation_base_world @ motion[:3]
        rotated[3:] = self.rotation_base_world @ motion[3:]
        return rotated

    def _our_columns(self, matrix: np.ndarray) -> np.ndarray:
        return matrix[:, self.idx_v]

    def terms(self, q: np.ndarray, dq: np.ndarray) -> ModelTerms:
        """All terms at (q, q̇) via FK, getFrameJacobian, the classical acceleration at q̈ = 0, CRBA and RNEA."""
        model, data = self.model, self.data
        q_pin, v = self.configuration(q), self.velocity(dq)

        pin.forwardKinematics(model, data, q_pin, v, np.zeros(model.nv))
        pin.updateFramePlacements(model, data)
        tip_in_base = self.world_to_base * data.oMf[self.tip_id]
        accel = pin.getFrameClassicalAcceleration(model, data, self.tip_id, LWA).vector

        pin.computeJointJacobians(model, data, q_pin)
        jacobian = pin.getFrameJacobian(model, data, self.tip_id, LWA)
        pin.computeJointJacobiansTimeVariation(model, data, q_pin, v)
        jacobian_dot = pin.getFrameJacobianTimeVariation(model, data, self.tip_id, LWA)

        pin.crba(model, data, q_pin)
        upper = np.triu(data.M)
        mass = upper + np.triu(upper, 1).T
        gravity = pin.computeGeneralizedGravity(model, data, q_pin).copy()
        coriolis = pin.nonLinearEffects(model, data, q_pin, v) - gravity

        order = self.idx_v
        return ModelTerms(
            position=tip_in_base.translation.copy(),
            rotation=tip_in_base.rotation.copy(),
            jacobian=self._to_base(self._our_columns(jacobian)),
            jacobian_derivative=self._to_base(self._our_columns(jacobian_dot)),
            jacobian_dot_qdot=self._to_base(accel),
            mass_matrix=mass[np.ix_(order, order)],
            coriolis=coriolis[order],
            gravity=gravity[order],
        )

    def jacobian_only(self, q: np.ndarray) -> np.ndarray:
        """J(q) alone (for finite-difference self-checks)."""
        q_pin = self.configuration(q)
        pin.computeJointJacobians(self.model, self.data, q_pin)
        pin.updateFramePlacements(self.model, self.data)
        jacobian = pin.getFrameJacobian(self.model, self.data, self.tip_id, LWA)
        return self._to_base(self._our_columns(jacobian))

    def coriolis_by_rnea(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """c = rnea(q, q̇, 0) − g(q): an independent route to the Coriolis vector."""
        q_pin, v = self.configuration(q), self.velocity(dq)
        tau = pin.rnea(self.model, self.data, q_pin, v, np.zeros(self.model.nv)).copy()
        gravity = pin.computeGeneralizedGravity(self.model, self.data, q_pin).copy()
        return (tau - gravity)[self.idx_v]

    def coriolis_by_matrix(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """c = C(q, q̇) q̇ with Pinocchio's Coriolis matrix."""
        q_pin, v = self.configuration(q), self.velocity(dq)
        coriolis_matrix = pin.computeCoriolisMatrix(self.model, self.data, q_pin, v)
        return (coriolis_matrix @ v)[self.idx_v]

    def inverse_dynamics(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        """τ = rnea(q, q̇, q̈) with gravity, in our order."""
        a = np.zeros(self.model.nv)
        a[self.idx_v] = ddq
        tau = pin.rnea(self.model, self.data, self.configuration(q), self.velocity(dq), a)
        return tau[self.idx_v]

    def forward_dynamics(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q̈ = M⁻¹(τ − c − g) by the ABA, in our order."""
        tau_pin = np.zeros(self.model.nv)
        tau_pin[self.idx_v] = tau
        ddq = pin.aba(self.model, self.data, self.configuration(q), self.velocity(dq), tau_pin)
        return ddq[self.idx_v]


class PinocchioTree(PinocchioChain):
    """Pinocchio's full model of a URDF (no reduction), fixed at `base`, with task frames
    `frames` (links), addressed in our joint order (matched by name)."""

    def __init__(self, urdf_path: Path, base: str, frames: list[str], joint_names: list[str]):
        self.model = pin.buildModelFromUrdf(str(urdf_path))
        self.data = self.model.createData()
        self.base_id = self.model.getFrameId(base, pin.FrameType.BODY)
        if self.base_id >= self.model.nframes:
            raise ValueError(f"{urdf_path}: no link named {base}")
        self.frame_ids = []
        for frame in frames:
            frame_id = self.model.getFrameId(frame, pin.FrameType.BODY)
            if frame_id >= self.model.nframes:
                raise ValueError(f"{urdf_path}: no link named {frame}")
            self.frame_ids.append(frame_id)
        self.tip_id = self.frame_ids[0]
        if self.model.nv != len(joint_names):
            raise ValueError(f"Pinocchio's model has {self.model.nv} DOF, generated code {len(joint_names)}")
        self.joint_ids = [self.model.getJointId(name) for name in joint_names]
        for name, joint_id in zip(joint_names, self.joint_ids):
            if joint_id >= self.model.njoints:
                raise ValueError(f"joint {name} of the generated code is not in Pinocchio's model")
        self.idx_v = np.array([self.model.joints[j].idx_v for j in self.joint_ids])
        pin.framesForwardKinematics(self.model, self.data, pin.neutral(self.model))
        if self.model.frames[self.base_id].parentJoint != 0:
            raise ValueError(f"base {base} moves with a joint")
        base_placement = self.data.oMf[self.base_id]
        self.world_to_base = base_placement.inverse()
        self.rotation_base_world = self.world_to_base.rotation
        self.model.gravity.linear = base_placement.rotation @ GRAVITY_IN_BASE

    def frame_terms(self, q: np.ndarray, dq: np.ndarray) -> list[ModelTerms]:
        """Every frame's terms (M, c, g repeated), in our order and the base frame."""
        model, data = self.model, self.data
        q_pin, v = self.configuration(q), self.velocity(dq)
        pin.forwardKinematics(model, data, q_pin, v, np.zeros(model.nv))
        pin.updateFramePlacements(model, data)
        poses = [self.world_to_base * data.oMf[frame_id] for frame_id in self.frame_ids]
        accelerations = [self._to_base(pin.getFrameClassicalAcceleration(model, data, frame_id, LWA).vector)
                         for frame_id in self.frame_ids]
        pin.computeJointJacobians(model, data, q_pin)
        pin.computeJointJacobiansTimeVariation(model, data, q_pin, v)
        pin.crba(model, data, q_pin)
        upper = np.triu(data.M)
        mass = upper + np.triu(upper, 1).T
        gravity = pin.computeGeneralizedGravity(model, data, q_pin).copy()
        coriolis = pin.nonLinearEffects(model, data, q_pin, v) - gravity
        order = self.idx_v
        out = []
        for frame_id, pose, acceleration in zip(self.frame_ids, poses, accelerations):
            out.append(ModelTerms(
                position=pose.translation.copy(),
                rotation=pose.rotation.copy(),
                jacobian=self._to_base(self._our_columns(pin.getFrameJacobian(model, data, frame_id, LWA))),
                jacobian_derivative=self._to_base(self._our_columns(
                    pin.getFrameJacobianTimeVariation(model, data, frame_id, LWA))),
                jacobian_dot_qdot=acceleration,
                mass_matrix=mass[np.ix_(order, order)],
                coriolis=coriolis[order],
                gravity=gravity[order],
            ))
        return out
