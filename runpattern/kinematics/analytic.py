"""Closed-form leg inverse kinematics for legs with a spherical hip and a 2-axis ankle.

Geometry required (checked by :meth:`AnalyticLegIK.applies_to`): six revolute
joints; the axes of joints 1–3 meet in one point H (the hip), the axes of
joints 5–6 meet in one point A (the ankle), the knee (joint 4) axis passes
through neither. That is the HRP order (hip yaw, roll, pitch, knee, ankle pitch,
roll) of Kajita et al.'s robot, but any axis directions and link offsets work.

With G = T_target · T(0)⁻¹ = exp(ξ₁θ₁)···exp(ξ₆θ₆) (product of exponentials):

1. The knee alone sets the hip–ankle distance: |G·A − H| = |exp(ξ₄θ₄)·A − H|
   (Paden–Kahan subproblem 3).
2. The ankle joints map the hip point: exp(−ξ₆θ₆) exp(−ξ₅θ₅) exp(−ξ₄θ₄)·H = G⁻¹·H
   (subproblem 2 for θ₆, θ₅).
3. The hip joints make the remaining rotation about H: subproblem 2 on a point of
   axis 3 gives θ₁, θ₂; subproblem 1 on a point off axis 3 gives θ₃.

Each subproblem has up to two solutions; the one nearest the reference angles
(the previous sample's) is kept, which keeps the branch along a trajectory.

:meth:`AnalyticLegIK.solve_batch` runs the same steps on arrays of N poses at
once (numpy over the samples, no Python loop); it gives the per-sample
:meth:`AnalyticLegIK.solve`'s angles to round-off (1e-12 rad, tested).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import ReachError

from .leg_ik import LegChain, LegIK, ReachShortfall, axes_meet

__all__ = ["AnalyticLegIK", "subproblem_1", "subproblem_2", "subproblem_3"]

FloatArray = NDArray[np.float64]

#: Number of joints the closed form handles.
_N_LEG_JOINTS = 6
#: Smallest distance of a point from an axis for its rotation angle to be defined, in [m].
_ON_AXIS_M = 1e-12
#: Round-off allowed on a cosine or a squared length before a target counts as unreachable.
_ROUNDOFF = 1e-12
#: What each step of the closed form fails on, in solve order (the ReachError detail).
_STAGE_DETAILS = ("hip-to-ankle distance", "ankle orientation", "hip orientation")


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Cross product of two 3-vectors (numpy's ``cross`` is slow on tiny arrays)."""
    (a0, a1, a2), (b0, b1, b2) = a.tolist(), b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def _turn_angle(axis: FloatArray, u: FloatArray, v: FloatArray) -> tuple[float, float, float]:
    """Angle from u to v about ``axis``, with |u⊥|² and |v⊥|² (⊥: across the axis).

    Uses axis·(u⊥ × v⊥) = axis·(u × v) and u⊥·v⊥ = u·v − (axis·u)(axis·v); plain
    floats, as this runs several times per leg solve.
    """
    (w0, w1, w2), (u0, u1, u2), (v0, v1, v2) = axis.tolist(), u.tolist(), v.tolist()
    wu = w0 * u0 + w1 * u1 + w2 * u2
    wv = w0 * v0 + w1 * v1 + w2 * v2
    across_dot = u0 * v0 + u1 * v1 + u2 * v2 - wu * wv
    triple = w0 * (u1 * v2 - u2 * v1) + w1 * (u2 * v0 - u0 * v2) + w2 * (u0 * v1 - u1 * v0)
    u_sq = u0 * u0 + u1 * u1 + u2 * u2 - wu * wu
    v_sq = v0 * v0 + v1 * v1 + v2 * v2 - wv * wv
    return math.atan2(triple, across_dot), u_sq, v_sq


def _wrap_near(angle_rad: float, reference_rad: float) -> float:
    """``angle_rad`` shifted by a multiple of 2π to lie within π of ``reference_rad``."""
    return reference_rad + (angle_rad - reference_rad + np.pi) % (2.0 * np.pi) - np.pi


def subproblem_1(
    axis: FloatArray, point_on_axis: FloatArray, p: FloatArray, q: FloatArray
) -> float:
    """Angle θ of the rotation about ``axis`` (through ``point_on_axis``) taking p towards q.

    Paden–Kahan subproblem 1; exact when p and q lie at the same distance from the axis
    and the same height along it. Returns 0 for p on the axis (any angle works).
    """
    angle, u_sq, v_sq = _turn_angle(axis, p - point_on_axis, q - point_on_axis)
    if min(u_sq, v_sq) < _ON_AXIS_M**2:
        return 0.0
    return angle


def subproblem_2(
    axis_1: FloatArray, axis_2: FloatArray, meet: FloatArray, p: FloatArray, q: FloatArray
) -> tuple[list[tuple[float, float]], float]:
    """Angles (θ₁, θ₂) with exp(ω₁θ₁) exp(ω₂θ₂)·p = q, both axes through ``meet``.

    Paden–Kahan subproblem 2.

    Returns:
        The (up to two) solutions, and the shortfall in [m]: 0 when solvable, else
        how far the nearest reachable point is from q.
    """
    return _subproblem_2(_AxisPair.of(axis_1, axis_2), meet, p, q)


@dataclass(frozen=True)
class _AxisPair:
    """Two unit axes and what :func:`subproblem_2` needs of them alone, computed once."""

    axis_1: FloatArray
    axis_2: FloatArray
    cos_12: float
    normal: FloatArray
    normal_sq: float

    @classmethod
    def of(cls, axis_1: FloatArray, axis_2: FloatArray) -> _AxisPair:
        normal = _cross(axis_1, axis_2)
        return cls(axis_1, axis_2, float(axis_1 @ axis_2), normal, float(normal @ normal))


def _subproblem_2(
    axes: _AxisPair, meet: FloatArray, p: FloatArray, q: FloatArray
) -> tuple[list[tuple[float, float]], float]:
    """:func:`subproblem_2` with the axes' own quantities precomputed."""
    axis_1, axis_2, cos_12, normal = axes.axis_1, axes.axis_2, axes.cos_12, axes.normal
    u = p - meet
    v = q - meet
    denominator = cos_12**2 - 1.0
    axis_2_u, axis_1_v, u_sq = axis_2 @ u, axis_1 @ v, u @ u
    alpha = (cos_12 * axis_2_u - axis_1_v) / denominator
    beta = (cos_12 * axis_1_v - axis_2_u) / denominator
    gamma_sq = (u_sq - alpha**2 - beta**2 - 2.0 * alpha * beta * cos_12) / axes.normal_sq
    if gamma_sq < -_ROUNDOFF * max(1.0, float(u_sq)):
        return [], float(np.sqrt(-gamma_sq) * np.linalg.norm(normal))
    gammas = (0.0,) if gamma_sq <= 0.0 else (np.sqrt(gamma_sq), -np.sqrt(gamma_sq))
    solutions = []
    smallest_sq = _ON_AXIS_M**2
    for gamma in gammas:
        z = alpha * axis_1 + beta * axis_2 + gamma * normal
        # Subproblem 1 about axes through ``meet`` (u, z and v are already levers).
        theta_2, u_across_sq, z_across_sq = _turn_angle(axis_2, u, z)
        if min(u_across_sq, z_across_sq) < smallest_sq:
            theta_2 = 0.0
        theta_1, z_across_sq, v_across_sq = _turn_angle(axis_1, z, v)
        if min(z_across_sq, v_across_sq) < smallest_sq:
            theta_1 = 0.0
        solutions.append((theta_1, theta_2))
    return solutions, 0.0


def subproblem_3(
    axis: FloatArray, point_on_axis: FloatArray, p: FloatArray, q: FloatArray, distance_m: float
) -> tuple[list[float], float]:
    """Angles θ with |exp(ξθ)·p − q| = ``distance_m`` (Paden–Kahan subproblem 3).

    Returns:
        The (up to two) solutions, and the excess in [m]: 0 when solvable, else how
        far ``distance_m`` lies outside the reachable range of distances.
    """
    theta_0, u_sq, v_sq = _turn_angle(axis, p - point_on_axis, q - point_on_axis)
    r_u, r_v = math.sqrt(max(u_sq, 0.0)), math.sqrt(max(v_sq, 0.0))
    height = float(axis @ (p - q))
    in_plane = math.sqrt(max(distance_m**2 - height**2, 0.0))
    if in_plane > r_u + r_v:
        return [], float(distance_m - math.hypot(r_u + r_v, height))
    if in_plane < abs(r_u - r_v):
        return [], float(math.hypot(abs(r_u - r_v), height) - distance_m)
    cosine = min(max((r_u**2 + r_v**2 - in_plane**2) / (2.0 * r_u * r_v), -1.0), 1.0)
    spread = math.acos(cosine)
    return [float(theta_0 + spread), float(theta_0 - spread)], 0.0


class AnalyticLegIK(LegIK):
    """Closed-form IK for a leg with a spherical hip and a two-axis ankle.

    Attributes:
        hip_in_body: Meeting point H of the hip axes, (3,) in [m].
        ankle_in_body: Meeting point A of the ankle axes, (3,) in [m].
    """

    def __init__(self, chain: LegChain) -> None:
        """Check the geometry and keep the hip and ankle points.

        Args:
            chain: Leg geometry satisfying :meth:`applies_to`.

        Raises:
            ValueError: The geometry does not allow the closed form.
        """
        super().__init__(chain)
        points = self._meeting_points(chain)
        if points is None:
            raise ValueError(f"{chain.limb}: geometry does not allow the closed-form IK")
        self.hip_in_body, self.ankle_in_body = points
        # exp(ξθ) rotates by I + sin θ K + (1 − cos θ) K², K the axis' cross-product matrix.
        self._skew = [_skew(axis) for axis in chain.axes_in_body]
        self._skew_sq = [k @ k for k in self._skew]
        self._across_axis_3 = _perpendicular(chain.axes_in_body[2])
        # Per-joint points as a tuple: indexing it per step is cheaper than the (6, 3) array.
        self._joint_points = tuple(np.array(p, dtype=float) for p in chain.points_in_body)
        # Ankle: roll then pitch (solutions are (−θ₆, −θ₅)); hip: yaw then roll.
        self._ankle_axes = _AxisPair.of(chain.axes_in_body[5], chain.axes_in_body[4])
        self._hip_axes = _AxisPair.of(chain.axes_in_body[0], chain.axes_in_body[1])

    @staticmethod
    def _meeting_points(chain: LegChain) -> tuple[FloatArray, FloatArray] | None:
        if chain.n_joints != _N_LEG_JOINTS or not all(chain.revolute):
            return None
        axes, points = chain.axes_in_body, chain.points_in_body
        hip = axes_meet(axes[:3], points[:3])
        ankle = axes_meet(axes[4:], points[4:])
        if hip is None or ankle is None:
            return None
        for point in (hip, ankle):
            offset = point - points[3]
            if np.linalg.norm(offset - axes[3] * (axes[3] @ offset)) < _ON_AXIS_M:
                return None
        return hip, ankle

    @classmethod
    def applies_to(cls, chain: LegChain) -> bool:
        """Whether the closed form handles this leg (see the module docstring)."""
        return cls._meeting_points(chain) is not None

    def solve(
        self,
        sole_position_in_body: FloatArray,
        sole_rotation_in_body: FloatArray,
        reference_rad: FloatArray,
        time_s: float,
    ) -> FloatArray:
        """Joint angles putting the sole at the given pose; see :meth:`LegIK.solve`."""
        g_rot, g_trans = self._displacement(sole_position_in_body, sole_rotation_in_body)
        knee = self._knee(g_rot, g_trans, reference_rad, time_s)
        ankle = self._ankle(g_rot, g_trans, knee, reference_rad, time_s)
        hip = self._hip(g_rot, g_trans, knee, ankle, reference_rad, time_s)
        angles = (*hip, knee, *ankle)
        return np.array([_wrap_near(a, r) for a, r in zip(angles, reference_rad, strict=True)])

    def _displacement(
        self, position: FloatArray, rotation: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """G = T_target · T(0)⁻¹ as (rotation, translation)."""
        g_rot = rotation @ self.chain.sole_rotation_in_body.T
        return g_rot, position - g_rot @ self.chain.sole_position_in_body

    def _screw(self, index: int, angle: float, point: FloatArray) -> FloatArray:
        """exp(ξ_index · angle) applied to a point."""
        lever = point - self._joint_points[index]
        return (
            point
            + math.sin(angle) * (self._skew[index] @ lever)
            + (1.0 - math.cos(angle)) * (self._skew_sq[index] @ lever)
        )

    def _knee(
        self, g_rot: FloatArray, g_trans: FloatArray, reference: FloatArray, time_s: float
    ) -> float:
        ankle_target = g_rot @ self.ankle_in_body + g_trans
        distance = float(np.linalg.norm(ankle_target - self.hip_in_body))
        solutions, excess = subproblem_3(
            self.chain.axes_in_body[3],
            self.chain.points_in_body[3],
            self.ankle_in_body,
            self.hip_in_body,
            distance,
        )
        if not solutions:
            raise ReachError(time_s, self.chain.limb, excess, "hip-to-ankle distance")
        return self._nearest_in_limits(solutions, 3, reference)

    def _ankle(
        self,
        g_rot: FloatArray,
        g_trans: FloatArray,
        knee: float,
        reference: FloatArray,
        time_s: float,
    ) -> tuple[float, float]:
        hip_seen_from_sole = g_rot.T @ (self.hip_in_body - g_trans)
        hip_after_knee = self._screw(3, -knee, self.hip_in_body)
        solutions, shortfall = _subproblem_2(
            self._ankle_axes, self.ankle_in_body, hip_after_knee, hip_seen_from_sole
        )
        if not solutions:
            raise ReachError(time_s, self.chain.limb, shortfall, "ankle orientation")
        # Solutions are (−θ₆, −θ₅); return (θ₅, θ₆).
        pairs = [(-t5, -t6) for t6, t5 in solutions]
        return self._nearest_pair(pairs, 4, reference)

    def _hip(
        self,
        g_rot: FloatArray,
        g_trans: FloatArray,
        knee: float,
        ankle: tuple[float, float],
        reference: FloatArray,
        time_s: float,
    ) -> tuple[float, float, float]:
        axes = self.chain.axes_in_body
        hip = self.hip_in_body

        def hip_rotation(point: FloatArray) -> FloatArray:
            """exp(ξ₁θ₁)exp(ξ₂θ₂)exp(ξ₃θ₃)·point = G·exp(−ξ₆θ₆)exp(−ξ₅θ₅)exp(−ξ₄θ₄)·point."""
            moved = self._screw(3, -knee, point)
            moved = self._screw(4, -ankle[0], moved)
            moved = self._screw(5, -ankle[1], moved)
            return g_rot @ moved + g_trans

        on_axis_3 = hip + axes[2]
        solutions, shortfall = _subproblem_2(
            self._hip_axes, hip, on_axis_3, hip_rotation(on_axis_3)
        )
        if not solutions:
            raise ReachError(time_s, self.chain.limb, shortfall, "hip orientation")
        yaw, roll = self._nearest_pair(solutions, 0, reference)
        off_axis_3 = hip + self._across_axis_3
        target = self._screw(0, -yaw, hip_rotation(off_axis_3))
        target = self._screw(1, -roll, target)
        pitch = subproblem_1(axes[2], hip, off_axis_3, target)
        return yaw, roll, pitch

    # ------------------------------------------------------------ batched (N samples)

    def solve_batch_clamped(
        self,
        time_s: FloatArray,
        sole_position_in_body: FloatArray,
        sole_rotation_in_body: FloatArray,
        reference_rad: FloatArray | None = None,
    ) -> tuple[FloatArray, ReachShortfall]:
        """The closed form on N poses at once; see :meth:`LegIK.solve_batch_clamped`.

        The steps of :meth:`solve` on arrays: a pose out of reach gets the knee at
        the end of its range and the ankle and hip at the nearest reachable
        orientation, and its shortfall is returned, not raised.
        """
        n_samples = len(time_s)
        if reference_rad is None:
            reference_rad = np.tile(self.chain.seed_rad, (n_samples, 1))
        rotation = np.asarray(sole_rotation_in_body, dtype=float)
        g_rot = rotation @ self.chain.sole_rotation_in_body.T
        g_trans = sole_position_in_body - _apply(g_rot, self.chain.sole_position_in_body)
        knee, knee_excess = self._knee_batch(g_rot, g_trans, reference_rad)
        ankle, ankle_excess = self._ankle_batch(g_rot, g_trans, knee, reference_rad)
        hip, hip_excess = self._hip_batch(g_rot, g_trans, knee, ankle, reference_rad)
        angles = np.column_stack([*hip, knee, *ankle])
        angles = _wrap_near_batch(angles, reference_rad)
        excess = np.stack([knee_excess, ankle_excess, hip_excess])
        failing = excess > 0.0
        stage = np.argmax(failing, axis=0)
        shortfall = ReachShortfall(
            excess_m=np.where(failing.any(axis=0), excess[stage, np.arange(n_samples)], 0.0),
            detail_index=stage.astype(np.int64),
            details=_STAGE_DETAILS,
        )
        return angles, shortfall

    def _screw_batch(self, index: int, angle: FloatArray, point: FloatArray) -> FloatArray:
        """exp(ξ_index · angle) applied to points: angles (N,), points (N, 3) or (3,)."""
        lever = point - self.chain.points_in_body[index]
        return (
            point
            + np.sin(angle)[:, None] * (lever @ self._skew[index].T)
            + (1.0 - np.cos(angle))[:, None] * (lever @ self._skew_sq[index].T)
        )

    def _knee_batch(
        self, g_rot: FloatArray, g_trans: FloatArray, reference: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """Knee angles (N,) and the hip-to-ankle distance's excess (N,) in [m]."""
        ankle_target = _apply(g_rot, self.ankle_in_body) + g_trans
        distance = np.linalg.norm(ankle_target - self.hip_in_body, axis=1)
        axis, point = self.chain.axes_in_body[3], self.chain.points_in_body[3]
        # Subproblem 3 with p = A, q = H: everything but the distance is geometry.
        theta_0, u_sq, v_sq = _turn_angle(
            axis, self.ankle_in_body - point, self.hip_in_body - point
        )
        r_u, r_v = math.sqrt(max(u_sq, 0.0)), math.sqrt(max(v_sq, 0.0))
        height = float(axis @ (self.ankle_in_body - self.hip_in_body))
        in_plane = np.sqrt(np.maximum(distance**2 - height**2, 0.0))
        too_far = distance - math.hypot(r_u + r_v, height)
        too_near = math.hypot(abs(r_u - r_v), height) - distance
        excess = np.where(
            in_plane > r_u + r_v, too_far, np.where(in_plane < abs(r_u - r_v), too_near, 0.0)
        )
        cosine = np.clip((r_u**2 + r_v**2 - in_plane**2) / (2.0 * r_u * r_v), -1.0, 1.0)
        spread = np.arccos(cosine)
        ref = reference[:, 3]
        first = _wrap_near_batch(theta_0 + spread, ref)
        second = _wrap_near_batch(theta_0 - spread, ref)
        low, high = self.chain.lower_limits_rad[3], self.chain.upper_limits_rad[3]
        violation_1 = np.maximum(np.maximum(low - first, 0.0), first - high)
        violation_2 = np.maximum(np.maximum(low - second, 0.0), second - high)
        # min() over (violation, distance) keeps the first on a tie.
        take_second = (violation_2 < violation_1) | (
            (violation_2 == violation_1) & (np.abs(second - ref) < np.abs(first - ref))
        )
        return np.where(take_second, second, first), excess

    def _ankle_batch(
        self, g_rot: FloatArray, g_trans: FloatArray, knee: FloatArray, reference: FloatArray
    ) -> tuple[tuple[FloatArray, FloatArray], FloatArray]:
        """(θ₅, θ₆) arrays (N,) and the ankle orientation's shortfall (N,) in [m]."""
        hip_seen_from_sole = _apply_transpose(g_rot, self.hip_in_body - g_trans)
        hip_after_knee = self._screw_batch(3, -knee, self.hip_in_body)
        theta_6, theta_5, shortfall = _subproblem_2_batch(
            self.chain.axes_in_body[5],
            self.chain.axes_in_body[4],
            self.ankle_in_body,
            hip_after_knee,
            hip_seen_from_sole,
        )
        # Solutions are (−θ₆, −θ₅); return (θ₅, θ₆).
        pair = _nearest_pair_batch(-theta_5, -theta_6, reference[:, 4], reference[:, 5])
        return pair, shortfall

    def _hip_batch(
        self,
        g_rot: FloatArray,
        g_trans: FloatArray,
        knee: FloatArray,
        ankle: tuple[FloatArray, FloatArray],
        reference: FloatArray,
    ) -> tuple[tuple[FloatArray, FloatArray, FloatArray], FloatArray]:
        """(yaw, roll, pitch) arrays (N,) and the hip orientation's shortfall (N,) in [m]."""
        axes = self.chain.axes_in_body
        hip = self.hip_in_body

        def hip_rotation(point: FloatArray) -> FloatArray:
            moved = self._screw_batch(3, -knee, point)
            moved = self._screw_batch(4, -ankle[0], moved)
            moved = self._screw_batch(5, -ankle[1], moved)
            return _apply(g_rot, moved) + g_trans

        on_axis_3 = hip + axes[2]
        yaw_2, roll_2, shortfall = _subproblem_2_batch(
            axes[0],
            axes[1],
            hip,
            np.broadcast_to(on_axis_3, (*knee.shape, 3)),
            hip_rotation(on_axis_3),
        )
        yaw, roll = _nearest_pair_batch(yaw_2, roll_2, reference[:, 0], reference[:, 1])
        off_axis_3 = hip + self._across_axis_3
        target = self._screw_batch(0, -yaw, hip_rotation(off_axis_3))
        target = self._screw_batch(1, -roll, target)
        pitch = _subproblem_1_batch(axes[2], hip, off_axis_3, target)
        return (yaw, roll, pitch), shortfall

    def _limit_violation(self, angle: float, index: int) -> float:
        low, high = self.chain.lower_limits_rad[index], self.chain.upper_limits_rad[index]
        return float(max(low - angle, 0.0, angle - high))

    def _nearest_in_limits(
        self, solutions: list[float], index: int, reference: FloatArray
    ) -> float:
        wrapped = [_wrap_near(s, float(reference[index])) for s in solutions]
        return min(
            wrapped,
            key=lambda a: (self._limit_violation(a, index), abs(a - reference[index])),
        )

    def _nearest_pair(
        self, pairs: list[tuple[float, float]], index: int, reference: FloatArray
    ) -> tuple[float, float]:
        ref_a, ref_b = float(reference[index]), float(reference[index + 1])

        def cost(pair: tuple[float, float]) -> float:
            a, b = _wrap_near(pair[0], ref_a), _wrap_near(pair[1], ref_b)
            return (a - ref_a) ** 2 + (b - ref_b) ** 2

        return min(pairs, key=cost)


def _skew(axis: FloatArray) -> FloatArray:
    """Cross-product matrix K of ``axis``: K v = axis × v."""
    x, y, z = axis
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _perpendicular(axis: FloatArray) -> FloatArray:
    """A unit vector perpendicular to ``axis``."""
    trial = np.eye(3)[int(np.argmin(np.abs(axis)))]
    normal = _cross(axis, trial)
    return normal / np.linalg.norm(normal)


# ---------------------------------------------------------------- batched helpers


def _apply(rotations: FloatArray, points: FloatArray) -> FloatArray:
    """R_k · p_k for rotations (N, 3, 3) (or one (3, 3)) and points (N, 3) (or one (3,))."""
    return np.einsum("...ij,...j->...i", rotations, points)


def _apply_transpose(rotations: FloatArray, points: FloatArray) -> FloatArray:
    """R_kᵀ · p_k, shapes as :func:`_apply`."""
    return np.einsum("...ji,...j->...i", rotations, points)


def _rows_dot(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise dot product of (N, 3) arrays (or a (3,) broadcast against them)."""
    return np.asarray(np.sum(a * b, axis=-1), dtype=np.float64)


def _wrap_near_batch(angle_rad: FloatArray, reference_rad: FloatArray) -> FloatArray:
    """:func:`_wrap_near` elementwise."""
    return reference_rad + (angle_rad - reference_rad + np.pi) % (2.0 * np.pi) - np.pi


def _turn_angle_batch(
    axis: FloatArray, u: FloatArray, v: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`_turn_angle` for rows of u and v (N, 3) about one axis (3,)."""
    wu = u @ axis
    wv = v @ axis
    across_dot = _rows_dot(u, v) - wu * wv
    triple = np.cross(u, v) @ axis
    u_sq = _rows_dot(u, u) - wu * wu
    v_sq = _rows_dot(v, v) - wv * wv
    return np.arctan2(triple, across_dot), u_sq, v_sq


def _subproblem_1_batch(
    axis: FloatArray, point_on_axis: FloatArray, p: FloatArray, q: FloatArray
) -> FloatArray:
    """:func:`subproblem_1` for rows of p and q (N, 3) (p may be one (3,))."""
    lever_p = np.broadcast_to(p - point_on_axis, q.shape)
    angle, u_sq, v_sq = _turn_angle_batch(axis, lever_p, q - point_on_axis)
    return np.where(np.minimum(u_sq, v_sq) < _ON_AXIS_M**2, 0.0, angle)


def _subproblem_2_batch(
    axis_1: FloatArray, axis_2: FloatArray, meet: FloatArray, p: FloatArray, q: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`subproblem_2` for rows of p and q (N, 3).

    Returns:
        θ₁ and θ₂, each (N, 2) (the +γ solution first, as :func:`subproblem_2`
        lists them; both the same where there is one), and the shortfall (N,) in [m].
        Where unsolvable, the solutions are those of the nearest solvable target (γ = 0).
    """
    u = p - meet
    v = q - meet
    cos_12 = float(axis_1 @ axis_2)
    denominator = cos_12**2 - 1.0
    alpha = (cos_12 * (u @ axis_2) - v @ axis_1) / denominator
    beta = (cos_12 * (v @ axis_1) - u @ axis_2) / denominator
    normal = _cross(axis_1, axis_2)
    u_sq = _rows_dot(u, u)
    gamma_sq = (u_sq - alpha**2 - beta**2 - 2.0 * alpha * beta * cos_12) / (normal @ normal)
    unsolvable = gamma_sq < -_ROUNDOFF * np.maximum(1.0, u_sq)
    shortfall = np.where(
        unsolvable, np.sqrt(np.maximum(-gamma_sq, 0.0)) * np.linalg.norm(normal), 0.0
    )
    gamma = np.sqrt(np.maximum(gamma_sq, 0.0))
    theta_1, theta_2 = np.empty((len(u), 2)), np.empty((len(u), 2))
    for column, sign in enumerate((1.0, -1.0)):
        z = alpha[:, None] * axis_1 + beta[:, None] * axis_2 + (sign * gamma)[:, None] * normal
        theta_2[:, column] = _subproblem_1_batch(axis_2, np.zeros(3), u, z)
        theta_1[:, column] = _subproblem_1_batch(axis_1, np.zeros(3), z, v)
    return theta_1, theta_2, shortfall


def _nearest_pair_batch(
    first: FloatArray, second: FloatArray, reference_1: FloatArray, reference_2: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Per row, the solution pair nearest the references, as ``_nearest_pair``.

    ``first`` and ``second`` (N, 2) hold the two solutions' angles in columns; the
    references are (N,) in [rad]. On a tie the first solution is kept, as min() does.
    """
    cost = (_wrap_near_batch(first, reference_1[:, None]) - reference_1[:, None]) ** 2 + (
        _wrap_near_batch(second, reference_2[:, None]) - reference_2[:, None]
    ) ** 2
    take = (cost[:, 1] < cost[:, 0]).astype(np.intp)
    rows = np.arange(len(take))
    return first[rows, take], second[rows, take]
