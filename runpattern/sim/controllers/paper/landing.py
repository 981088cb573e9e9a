"""The paper's landing modification (section 3.2, Figure 9).

A multibody robot does not fly like the point mass: it takes off with less
upward momentum than planned and lands early, kicking the floor twice (the
paper's Figure 8). Kajita et al. therefore modified "the vertical leg
trajectory just before the landing time ... relative to the flight trajectory
of the robot body", keeping the horizontal element, and resumed the original
trajectory after landing.

Here, at the measured takeoff (both feet leave the ground), the flight of the
whole-body CoM — the one point that is exactly ballistic — is predicted from
the measured body height and vertical speed plus the planned CoM-to-body offset
(the legs retract, so the body origin itself rises faster than the CoM), and
with it the time t_L at which the CoM comes down to its planned landing height. The
landing leg's planned sole height is then replayed shifted in time so that it
reaches the ground at t_L (sole z target at time t = planned sole z at
t − (t_L − t_B), t_B the planned landing), while its horizontal position
relative to the body stays as planned. The leg's joint references come from
the leg IK of that target, expressed in the measured body frame.

Three rules keep the modification on the planned flight (docs/faithful_mode.md,
"Second attempt", gives the runs that showed each one):

- A takeoff is the planned flight's only from the middle of the support before
  it on: an earlier moment with both feet off the floor is a bounce off the
  landing, and taking it for a takeoff would re-plan the *other* leg for a
  landing one step ahead and extend it to the floor.
- The touchdown is a foot carrying a normal force: pybullet also reports
  contact points within its margin, millimetres above the floor, with zero force.
- After the touchdown the leg takes up the original motion at once, at its
  planned rates (it goes on shortening under the falling body), with the offset
  between its re-planned and its original angles at the touchdown fading out
  linearly by the planned takeoff ("the motion resumes its original trajectory
  to achieve the next takeoff"). Holding the re-planned angles at the touchdown
  and returning to the plan within a few tens of ms makes the leg rigid at the
  impact and then asks it to shorten at once: the foot leaves the floor again.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import ReachError
from runpattern.kinematics.leg_ik import LegIK
from runpattern.pattern.trajectory import Phase
from runpattern.side import SIDES, Side

from ...backend import BaseState, FootContacts
from ..base import JointReferences

__all__ = ["LandingModification", "LandingTable", "landing_table"]

FloatArray = NDArray[np.float64]
_SUPPORT_OF = {Side.LEFT: Phase.LEFT_SUPPORT, Side.RIGHT: Phase.RIGHT_SUPPORT}


@dataclass(frozen=True)
class LandingTable:
    """Per-sample planned quantities the modification replays (precomputed).

    Attributes:
        sole_in_body: Planned sole position in the body frame, (2, N, 3) in [m].
        sole_rotation_in_body: Planned sole orientation in the body frame, (2, N, 3, 3).
        sole_height_in_world: Planned sole height above the ground, (2, N) in [m].
        next_touchdown: Index of the next planned touchdown at or after each sample (N,);
            N where there is none.
        next_side: :attr:`Side.index` of the leg landing at that touchdown, (N,); −1 if none.
        earliest_takeoff: First sample at which a measured takeoff starts the flight
            that ends at ``next_touchdown`` (N,): the middle of the planned support
            before that flight.
        next_takeoff: Index of the next planned takeoff (support → flight) at or after
            each sample (N,); N where there is none.
        base_height_ref: Planned body-frame height at each sample, (N,) in [m].
        com_minus_base_height: Planned CoM height minus body height, (N,) in [m].
        com_minus_base_rate: Its time derivative, (N,) in [m/s].
    """

    sole_in_body: FloatArray
    sole_rotation_in_body: FloatArray
    sole_height_in_world: FloatArray
    next_touchdown: NDArray[np.int64]
    next_side: NDArray[np.int64]
    earliest_takeoff: NDArray[np.int64]
    next_takeoff: NDArray[np.int64]
    base_height_ref: FloatArray
    com_minus_base_height: FloatArray
    com_minus_base_rate: FloatArray


def landing_table(references: JointReferences, legs: Sequence[LegIK]) -> LandingTable:
    """Forward kinematics of the planned legs, and where each flight lands.

    Args:
        references: The run's references on the control grid.
        legs: Leg IK of the left and the right leg (their chains give the FK).
    """
    n = references.n_samples
    sole = np.zeros((2, n, 3))
    rotation = np.zeros((2, n, 3, 3))
    for s, leg in enumerate(legs):
        columns = list(leg.chain.joint_indices)
        for k in range(n):
            sole[s, k], rotation[s, k] = leg.chain.sole_pose_in_body(
                references.q_ref_rad[k, columns]
            )
    base_z = references.base_position_ref_in_world[:, 2]
    # The body stays upright in the plan, so world height = body height + body-frame z.
    height = base_z[None, :] + sole[:, :, 2]
    next_touchdown = np.full(n, n, dtype=np.int64)
    next_side = np.full(n, -1, dtype=np.int64)
    phase = references.phase
    touchdowns = [
        (k, side.index)
        for k in range(1, n)
        for side in SIDES
        if phase[k] == _SUPPORT_OF[side] and phase[k - 1] == Phase.FLIGHT
    ]
    # The next touchdown at or after each sample.
    index = 0
    for k in range(n):
        while index < len(touchdowns) and touchdowns[index][0] < k:
            index += 1
        if index < len(touchdowns):
            next_touchdown[k], next_side[k] = touchdowns[index]
    earliest_takeoff, next_takeoff = _takeoff_indices(phase, next_touchdown)
    if references.com_position_ref_in_world is None:
        offset = np.zeros(n)
    else:
        offset = references.com_position_ref_in_world[:, 2] - base_z
    rate = np.gradient(offset, references.dt_s)
    return LandingTable(
        sole,
        rotation,
        height,
        next_touchdown,
        next_side,
        earliest_takeoff,
        next_takeoff,
        base_z,
        offset,
        rate,
    )


def _takeoff_indices(
    phase: NDArray[np.int64], next_touchdown: NDArray[np.int64]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Per sample: the earliest takeoff of the flight ahead, and the next planned takeoff.

    The flight ahead of sample k ends at next_touchdown[k]; it starts at the last
    takeoff (a support sample followed by a flight sample) before that touchdown,
    and its support started at the last change into a support phase before that.
    """
    n = len(phase)
    flight = phase == Phase.FLIGHT
    changed = np.flatnonzero(phase[1:] != phase[:-1]) + 1
    takeoffs = changed[flight[changed]]
    if takeoffs.size == 0:
        return np.zeros(n, dtype=np.int64), np.full(n, n, dtype=np.int64)
    support_starts = np.concatenate(([0], changed[~flight[changed]]))
    # The next takeoff at or after each sample.
    position = np.searchsorted(takeoffs, np.arange(n), side="left")
    next_takeoff = np.append(takeoffs, n)[position].astype(np.int64)
    # The takeoff starting the flight that ends at each sample's next touchdown,
    # then the start of the support before it.
    flight_index = np.searchsorted(takeoffs, next_touchdown, side="left") - 1
    has_flight = flight_index >= 0
    start = takeoffs[np.maximum(flight_index, 0)]
    support = support_starts[np.searchsorted(support_starts, start, side="left") - 1]
    earliest = np.where(has_flight, (support + start) // 2, 0).astype(np.int64)
    return earliest, next_takeoff


@dataclass(frozen=True)
class _Blend:
    """The return to the plan after a modified landing, reached at end_step.

    offset_rad is the re-planned minus the original angles of the leg at the touchdown.
    """

    start_step: int
    end_step: int
    side: Side
    offset_rad: FloatArray


@dataclass
class _Flight:
    """The flight in progress: which leg lands, and the time shift of its replay."""

    side: Side
    touchdown_index: int
    shift_s: float


class LandingModification:
    """Re-plans the landing leg's references during each flight (Figure 9).

    Args:
        table: From :func:`landing_table`.
        legs: Leg IK, left then right.
        dt_s: Control step in [s].
        gravity_m_s2: g in [m/s²], for the ballistic prediction.
    """

    def __init__(
        self, table: LandingTable, legs: Sequence[LegIK], dt_s: float, gravity_m_s2: float
    ) -> None:
        self.table = table
        self.legs = tuple(legs)
        self.dt_s = dt_s
        self.gravity_m_s2 = gravity_m_s2
        self._flight: _Flight | None = None
        self._previous: FloatArray | None = None
        self._blend: _Blend | None = None
        self.shifts_s: list[float] = []

    def reset(self) -> None:
        """Forget any flight in progress (a new run)."""
        self._flight = None
        self._previous = None
        self._blend = None
        self.shifts_s = []

    def _predicted_landing_s(
        self, k: int, t: float, base: BaseState, touchdown_index: int
    ) -> float:
        """When the ballistic CoM comes down to its planned landing height, in [s]."""
        table = self.table
        z0 = float(base.position_in_world[2]) + float(table.com_minus_base_height[k])
        vz = float(base.linear_velocity_in_world[2]) + float(table.com_minus_base_rate[k])
        z_land = float(
            table.base_height_ref[touchdown_index] + table.com_minus_base_height[touchdown_index]
        )
        g = self.gravity_m_s2
        discriminant = vz * vz + 2.0 * g * (z0 - z_land)
        # No real root: the body never comes back up to it; land at the apex.
        fall_s = (vz + math.sqrt(discriminant)) / g if discriminant > 0.0 else vz / g
        return t + max(fall_s, 0.0)

    def _start_flight(self, k: int, t: float, base: BaseState) -> None:
        touchdown = int(self.table.next_touchdown[k])
        index = int(self.table.next_side[k])
        if index < 0:
            self._flight = None
            return
        landing_s = self._predicted_landing_s(k, t, base, touchdown)
        shift = landing_s - touchdown * self.dt_s
        self._flight = _Flight(Side.from_index(index), touchdown, shift)
        self.shifts_s.append(shift)

    def modify(
        self,
        k: int,
        t: float,
        base: BaseState,
        contacts: FootContacts,
        q_ref: FloatArray,
        dq_ref: FloatArray,
    ) -> tuple[FloatArray, FloatArray]:
        """References of step k with the landing leg re-planned during flight.

        Args:
            k: Control step index.
            t: Time in [s].
            base: Measured base state.
            contacts: Measured foot contacts.
            q_ref: Planned joint angles of step k (n,) in [rad].
            dq_ref: Planned joint rates of step k (n,) in [rad/s].

        Returns:
            Possibly modified (q_ref, dq_ref).
        """
        airborne = not (contacts.left.in_contact or contacts.right.in_contact)
        if airborne and self._flight is None and k >= self.table.earliest_takeoff[k]:
            self._start_flight(k, t, base)
        flight = self._flight
        if flight is None:
            return self._blended(k, q_ref, dq_ref)
        foot = (contacts.left, contacts.right)[flight.side.index]
        landed = foot.in_contact and foot.normal_force_N > 0.0
        if landed or k > flight.touchdown_index + round(abs(flight.shift_s) / self.dt_s) + 1:
            self._flight = None
            if self._previous is not None:
                end = max(int(self.table.next_takeoff[flight.touchdown_index]), k + 1)
                columns = list(self.legs[flight.side.index].chain.joint_indices)
                offset = self._previous - q_ref[columns]
                self._blend = _Blend(k, end, flight.side, offset)
            self._previous = None
            return self._blended(k, q_ref, dq_ref)
        return self._replanned(k, t, base, flight, q_ref, dq_ref)

    def _blended(
        self, k: int, q_ref: FloatArray, dq_ref: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """After landing, resume the original trajectory by the planned takeoff, without a jump."""
        blend = self._blend
        if blend is None:
            return q_ref, dq_ref
        span_s = (blend.end_step - blend.start_step) * self.dt_s
        share = (k - blend.start_step) / (blend.end_step - blend.start_step)
        if share >= 1.0:
            self._blend = None
            return q_ref, dq_ref
        columns = list(self.legs[blend.side.index].chain.joint_indices)
        q, dq = q_ref.copy(), dq_ref.copy()
        # The original motion from the touchdown on, its offset fading out: the leg
        # keeps the planned rates (it goes on shortening under the falling body).
        q[columns] = q_ref[columns] + (1.0 - share) * blend.offset_rad
        dq[columns] = dq_ref[columns] - blend.offset_rad / span_s
        return q, dq

    def _replanned(
        self,
        k: int,
        t: float,
        base: BaseState,
        flight: _Flight,
        q_ref: FloatArray,
        dq_ref: FloatArray,
    ) -> tuple[FloatArray, FloatArray]:
        table, s = self.table, flight.side.index
        shifted = min(max(round((t - flight.shift_s) / self.dt_s), 0), flight.touchdown_index)
        rotation_body = _rotation_from_xyzw(base.orientation_xyzw)
        position_body = np.asarray(base.position_in_world, dtype=float)
        # Horizontal element as planned, relative to the body; height replayed in time.
        target_world = position_body + rotation_body @ table.sole_in_body[s, k]
        target_world[2] = table.sole_height_in_world[s, shifted]
        target_in_body = rotation_body.T @ (target_world - position_body)
        rotation_in_body = rotation_body.T @ table.sole_rotation_in_body[s, k]
        leg = self.legs[s]
        columns = list(leg.chain.joint_indices)
        try:
            angles = leg.solve(target_in_body, rotation_in_body, q_ref[columns], t)
        except ReachError:
            return q_ref, dq_ref  # a target out of reach: keep the plan for this step
        q = q_ref.copy()
        dq = dq_ref.copy()
        q[columns] = angles
        if self._previous is not None:
            dq[columns] = (angles - self._previous) / self.dt_s
        self._previous = angles
        return q, dq


def _rotation_from_xyzw(quaternion: Sequence[float] | FloatArray) -> FloatArray:
    x, y, z, w = (float(v) for v in quaternion)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
