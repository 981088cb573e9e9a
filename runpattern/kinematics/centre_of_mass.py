"""Whole-body centre of mass of many configurations at once.

The whole-body IK evaluates the centre of mass for every sample of a pattern,
several times, with only the legs' angles changing between evaluations. Calling
pinocchio once per configuration costs a Python round trip each; here the
forward kinematics of the pinocchio model (joint placements, 1-DoF joint
motions, body inertias) runs on arrays of N configurations instead:
oMᵢ = oM_parent(i) · placementᵢ · motionᵢ(qᵢ), and the CoM is
Σ mᵢ · oMᵢ·cᵢ / Σ mᵢ (cᵢ the body's centre of mass in its joint frame), the
same sum pinocchio's ``centerOfMass`` makes (equal to round-off, tested).

The body frame (free-flyer root) is at the origin and unrotated; with the trunk
upright, as the whole-body IK keeps it, the CoM in the world is the body
position plus the CoM found here.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.robot.model import RobotModel

__all__ = ["BatchCentreOfMass"]

FloatArray = NDArray[np.float64]

#: Pinocchio joint index of the free-flyer root (0 is the universe).
_ROOT_JOINT_ID = 1
#: Pinocchio's 1-DoF joints with their axis in the joint frame: revolute, prismatic.
_AXIS_OF_JOINT = {
    "JointModelRX": (True, (1.0, 0.0, 0.0)),
    "JointModelRY": (True, (0.0, 1.0, 0.0)),
    "JointModelRZ": (True, (0.0, 0.0, 1.0)),
    "JointModelPX": (False, (1.0, 0.0, 0.0)),
    "JointModelPY": (False, (0.0, 1.0, 0.0)),
    "JointModelPZ": (False, (0.0, 0.0, 1.0)),
}
_UNALIGNED_JOINTS = {"JointModelRevoluteUnaligned": True, "JointModelPrismaticUnaligned": False}


@dataclass(frozen=True)
class _Body:
    """One pinocchio joint and the body it carries.

    Attributes:
        joint_id: Pinocchio joint index.
        parent_id: Its parent's joint index.
        angle_index: Column of the joint among the actuated joints.
        revolute: Revolute (angle in [rad]) or prismatic (displacement in [m]).
        axis: Unit axis in the joint frame (3,).
        placement_rotation: Joint frame in the parent's frame at q = 0, (3, 3).
        placement_translation: Its origin in the parent's frame (3,) in [m].
        mass_kg: The body's mass in [kg].
        lever_m: The body's centre of mass in the joint frame (3,) in [m].
    """

    joint_id: int
    parent_id: int
    angle_index: int
    revolute: bool
    axis: FloatArray
    placement_rotation: FloatArray
    placement_translation: FloatArray
    mass_kg: float
    lever_m: FloatArray

    def joint_frame(
        self, parent_rotation: FloatArray, parent_translation: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """The joint frame at q = 0, (N, 3, 3) and (N, 3) in [m], from its parent's."""
        translation = parent_translation + _apply(parent_rotation, self.placement_translation)
        if np.array_equal(self.placement_rotation, np.eye(3)):
            return parent_rotation, translation
        return np.einsum("nij,jk->nik", parent_rotation, self.placement_rotation), translation

    def moved(
        self, rotation: FloatArray, translation: FloatArray, q: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """The body frame after the joint's motion q (N,) from its frame at q = 0."""
        if not self.revolute:
            return rotation, translation + _apply(rotation, self.axis) * q[:, None]
        cos, sin = np.cos(q)[:, None], np.sin(q)[:, None]
        aligned = np.flatnonzero(self.axis == 1.0)
        if aligned.size == 1 and np.count_nonzero(self.axis) == 1:
            # About a frame axis i: only the columns j, k = i + 1, i + 2 (mod 3) turn.
            j, k = (int(aligned[0]) + 1) % 3, (int(aligned[0]) + 2) % 3
            turned = rotation.copy()
            turned[:, :, j] = cos * rotation[:, :, j] + sin * rotation[:, :, k]
            turned[:, :, k] = cos * rotation[:, :, k] - sin * rotation[:, :, j]
            return turned, translation
        return rotation @ _rotations_about(self.axis, q), translation


class BatchCentreOfMass:
    """Centre of mass of N configurations of one robot, the body frame fixed.

    Attributes:
        total_mass_kg: Mass of the whole robot in [kg].
    """

    def __init__(self, robot: RobotModel) -> None:
        """Read the kinematic tree and the inertias.

        Args:
            robot: The loaded robot (1-DoF actuated joints under a free-flyer root).

        Raises:
            ValueError: A joint type this batched form does not model.
        """
        model = robot.model
        root = model.inertias[_ROOT_JOINT_ID]
        placement = model.jointPlacements[_ROOT_JOINT_ID]
        self._root_mass_kg = float(root.mass)
        self._root_rotation = np.array(placement.rotation, dtype=float)
        self._root_translation = np.array(placement.translation, dtype=float)
        self._root_com_m = self._root_rotation @ np.asarray(root.lever) + self._root_translation
        self._bodies = tuple(
            _read_body(model, joint_id) for joint_id in range(_ROOT_JOINT_ID + 1, model.njoints)
        )
        self.total_mass_kg = self._root_mass_kg + sum(b.mass_kg for b in self._bodies)

    def subtree(self, joint_ids: Iterable[int]) -> tuple[int, ...]:
        """The given pinocchio joints and every joint below them, in model order."""
        inside = set(joint_ids)
        for body in self._bodies:  # model order: a parent comes before its children
            if body.parent_id in inside:
                inside.add(body.joint_id)
        return tuple(b.joint_id for b in self._bodies if b.joint_id in inside)

    def mass_moment_in_body(
        self,
        angles_rad: FloatArray,
        joint_ids: Iterable[int] | None = None,
        include_root: bool = True,
    ) -> FloatArray:
        """Σ mᵢ cᵢ over some bodies, each configuration's, in the body frame.

        Args:
            angles_rad: Actuated joint angles (N, n_joints) in [rad] (prismatic in [m]).
            joint_ids: Pinocchio joints whose bodies to sum (their ancestors' motion
                is applied); None for every actuated joint.
            include_root: Whether to add the root body's own mass.

        Returns:
            The mass-weighted centres of mass (N, 3) in [kg·m].
        """
        n_samples = len(angles_rad)
        wanted = set(joint_ids) if joint_ids is not None else {b.joint_id for b in self._bodies}
        needed = set(wanted)
        for body in reversed(self._bodies):
            if body.joint_id in needed:
                needed.add(body.parent_id)
        rotation: dict[int, FloatArray] = {
            _ROOT_JOINT_ID: np.tile(self._root_rotation, (n_samples, 1, 1))
        }
        translation: dict[int, FloatArray] = {
            _ROOT_JOINT_ID: np.tile(self._root_translation, (n_samples, 1))
        }
        moment = np.zeros((n_samples, 3))
        if include_root:
            moment += self._root_mass_kg * self._root_com_m
        for body in self._bodies:
            if body.joint_id not in needed:
                continue
            frame_r, frame_t = body.joint_frame(
                rotation[body.parent_id], translation[body.parent_id]
            )
            q = angles_rad[:, body.angle_index]
            rotation[body.joint_id], translation[body.joint_id] = body.moved(frame_r, frame_t, q)
            if body.joint_id in wanted and body.mass_kg > 0.0:
                com = translation[body.joint_id] + _apply(rotation[body.joint_id], body.lever_m)
                moment += body.mass_kg * com
        return moment

    def com_in_body(self, angles_rad: FloatArray) -> FloatArray:
        """Whole-body centre of mass of each configuration (N, 3) in [m], body frame."""
        return self.mass_moment_in_body(angles_rad) / self.total_mass_kg


def _read_body(model: object, joint_id: int) -> _Body:
    joint = model.joints[joint_id]  # type: ignore[attr-defined]
    name = joint.shortname()
    if name in _AXIS_OF_JOINT:
        revolute, axis = _AXIS_OF_JOINT[name]
        axis_in_joint = np.array(axis)
    elif name in _UNALIGNED_JOINTS:
        revolute = _UNALIGNED_JOINTS[name]
        axis_in_joint = np.asarray(joint.extract().axis, dtype=float)
    else:
        raise ValueError(f"joint {model.names[joint_id]!r}: type {name} is not 1-DoF")  # type: ignore[attr-defined]
    placement = model.jointPlacements[joint_id]  # type: ignore[attr-defined]
    inertia = model.inertias[joint_id]  # type: ignore[attr-defined]
    return _Body(
        joint_id=joint_id,
        parent_id=int(model.parents[joint_id]),  # type: ignore[attr-defined]
        angle_index=int(joint.idx_q) - 7,
        revolute=revolute,
        axis=axis_in_joint,
        placement_rotation=np.array(placement.rotation, dtype=float),
        placement_translation=np.array(placement.translation, dtype=float),
        mass_kg=float(inertia.mass),
        lever_m=np.array(inertia.lever, dtype=float),
    )


def _apply(rotations: FloatArray, vector: FloatArray) -> FloatArray:
    """R_k · v for rotations (N, 3, 3) and one vector (3,)."""
    return np.einsum("nij,j->ni", rotations, vector)


def _rotations_about(axis: FloatArray, angles_rad: FloatArray) -> FloatArray:
    """Rotation matrices (N, 3, 3) of the angles (N,) about one unit axis (Rodrigues)."""
    x, y, z = axis
    skew = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return (
        np.eye(3)
        + np.sin(angles_rad)[:, None, None] * skew
        + (1.0 - np.cos(angles_rad))[:, None, None] * (skew @ skew)
    )
