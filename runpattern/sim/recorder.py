"""Preallocated log buffers for a run, turned into the log table at the end.

Every row is written into one preallocated float64 matrix through fixed column
slices (no per-step dict or DataFrame building). Column contract, in order:

``t``, ``base_x/y/z`` [m], ``base_roll/pitch/yaw`` [rad], ``base_vx/vy/vz``
[m/s]; for every actuated joint ``q_<joint>`` [rad], then ``dq_<joint>``
[rad/s], ``tau_<joint>`` [N·m] (the motor torque referred to the joint: the
controller's torque, clipped where torque limits are on; rotor acceleration
included, see :mod:`runpattern.sim.rotor_inertia`), ``power_<joint>`` [W]
(τ·q̇), ``tau_stop_<joint>`` [N·m] (the joint stop's torque,
:mod:`runpattern.sim.joint_stops`), ``tau_gear_<joint>`` [N·m] (the gearbox
output, τ − N²·I_rotor·q̈ over the row's step; τ for a joint without rotor;
NaN until the step after the row is taken); ``fz_left``, ``fz_right`` [N],
``contact_left``, ``contact_right`` (bool); ``q_ref_<joint>``,
``dq_ref_<joint>``, ``base_x/y/z_ref``, ``base_vx/vy/vz_ref`` and ``phase``
(planned phase, by name). Logs of a gait with a planned ZMP (walking) end with the ZMP columns of
:data:`runpattern.sim.zmp.ZMP_COLUMNS`: measured ``zmp_x``, ``zmp_y``, planned
``zmp_x_ref``, ``zmp_y_ref`` and ``zmp_margin`` (depth of the measured ZMP
inside the support polygon), all in [m], NaN where undefined.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from runpattern.errors import SimulationError
from runpattern.pattern.trajectory import Phase

from .backend import BaseState, FootContacts
from .zmp import ZMP_COLUMNS

__all__ = ["LOG_FLOAT_FORMAT", "Recorder", "SlipRecorder", "log_columns"]

FloatArray = NDArray[np.float64]

BASE_COLUMNS = (
    "base_x",
    "base_y",
    "base_z",
    "base_roll",
    "base_pitch",
    "base_yaw",
    "base_vx",
    "base_vy",
    "base_vz",
)
FOOT_COLUMNS = ("fz_left", "fz_right", "contact_left", "contact_right")
BASE_REF_COLUMNS = (
    "base_x_ref",
    "base_y_ref",
    "base_z_ref",
    "base_vx_ref",
    "base_vy_ref",
    "base_vz_ref",
)
JOINT_PREFIXES = ("q_", "dq_", "tau_", "power_", "tau_stop_", "tau_gear_")
#: Float format of log.csv: 9 significant digits (µrad, mN·m), fixed for determinism.
LOG_FLOAT_FORMAT = "%.9g"
JOINT_REF_PREFIXES = ("q_ref_", "dq_ref_")


def log_columns(joint_names: Sequence[str], with_zmp: bool = False) -> list[str]:
    """The log's column names, in order, for a joint list (ZMP columns last if asked)."""
    columns = ["t", *BASE_COLUMNS]
    for prefix in JOINT_PREFIXES:
        columns += [prefix + name for name in joint_names]
    columns += list(FOOT_COLUMNS)
    for prefix in JOINT_REF_PREFIXES:
        columns += [prefix + name for name in joint_names]
    columns += [*BASE_REF_COLUMNS, "phase"]
    if with_zmp:
        columns += list(ZMP_COLUMNS)
    return columns


class Recorder:
    """Fixed-size log of a run.

    Args:
        joint_names: Actuated joints, in array order.
        capacity_rows: Largest number of rows that will be recorded.
        with_zmp: Add the ZMP columns (walking logs).

    Raises:
        SimulationError: capacity_rows is not positive.
    """

    def __init__(
        self, joint_names: Sequence[str], capacity_rows: int, with_zmp: bool = False
    ) -> None:
        if capacity_rows < 1:
            raise SimulationError(f"capacity_rows = {capacity_rows!r}: must be at least 1")
        self.joint_names = tuple(joint_names)
        self.with_zmp = with_zmp
        self.columns = log_columns(self.joint_names, with_zmp)
        self._buffer = np.full((capacity_rows, len(self.columns)), np.nan)
        self._rows = 0
        n = len(self.joint_names)
        # Column slices of each block; see log_columns for the order.
        self._gear = slice(10 + 5 * n, 10 + 6 * n)
        self._feet = slice(10 + 6 * n, 14 + 6 * n)
        self._base_refs = slice(14 + 8 * n, 20 + 8 * n)
        self._phase = 20 + 8 * n
        # q, dq, tau, power, tau_stop, then q_ref, dq_ref: one slice each, written in place.
        self._joint_blocks = tuple(
            slice(start + k * n, start + (k + 1) * n)
            for start, count in ((10, 5), (14 + 6 * n, 2))
            for k in range(count)
        )
        self._zmp = slice(21 + 8 * n, 21 + 8 * n + len(ZMP_COLUMNS))

    @property
    def n_rows(self) -> int:
        """Rows recorded so far."""
        return self._rows

    def record(
        self,
        t: float,
        base: BaseState,
        q: FloatArray,
        dq: FloatArray,
        tau_Nm: FloatArray,
        tau_stop_Nm: FloatArray,
        contacts: FootContacts,
        q_ref: FloatArray,
        dq_ref: FloatArray,
        base_ref_in_world: FloatArray,
        phase: int,
        zmp: FloatArray | None = None,
    ) -> int:
        """Append one row; return its index (for :meth:`set_gear_torque`).

        Args:
            t: Time in [s].
            base: Measured base state.
            q: Joint positions (n,) in [rad].
            dq: Joint velocities (n,) in [rad/s].
            tau_Nm: Motor torques referred to the joints (n,) in [N·m].
            tau_stop_Nm: Joint-stop torques (n,) in [N·m].
            contacts: Foot contacts.
            q_ref: Joint position references (n,) in [rad].
            dq_ref: Joint velocity references (n,) in [rad/s].
            base_ref_in_world: Planned base position then velocity (6,) in [m], [m/s].
            phase: Planned phase value.
            zmp: Measured ZMP (x, y), planned ZMP (x, y) and margin (5,) in [m],
                for a recorder with ZMP columns; None leaves them NaN.

        Raises:
            SimulationError: The buffer is full.
        """
        if self._rows >= self._buffer.shape[0]:
            raise SimulationError(f"recorder full at {self._buffer.shape[0]} rows")
        row = self._buffer[self._rows]
        row[0] = t
        row[1:4] = base.position_in_world
        row[4:7] = base.rpy_rad
        row[7:10] = base.linear_velocity_in_world
        q_, dq_, tau_, power_, stop_, q_ref_, dq_ref_ = self._joint_blocks
        row[q_] = q
        row[dq_] = dq
        row[tau_] = tau_Nm
        np.multiply(tau_Nm, dq, out=row[power_])
        row[stop_] = tau_stop_Nm
        row[self._feet] = (
            contacts.left.normal_force_N,
            contacts.right.normal_force_N,
            contacts.left.in_contact,
            contacts.right.in_contact,
        )
        row[q_ref_] = q_ref
        row[dq_ref_] = dq_ref
        row[self._base_refs] = base_ref_in_world
        row[self._phase] = phase
        if zmp is not None and self.with_zmp:
            row[self._zmp] = zmp
        self._rows += 1
        return self._rows - 1

    def set_gear_torque(self, row: int, tau_gear_Nm: FloatArray) -> None:
        """Fill a recorded row's gearbox torques (n,) in [N·m], known one step later."""
        if not 0 <= row < self._rows:
            raise SimulationError(f"row {row} is not recorded (rows: {self._rows})")
        self._buffer[row, self._gear] = tau_gear_Nm

    def to_dataframe(self) -> pd.DataFrame:
        """The recorded rows as the log table (contacts bool, phase by name)."""
        frame = pd.DataFrame(self._buffer[: self._rows].copy(), columns=self.columns)
        for column in ("contact_left", "contact_right"):
            frame[column] = frame[column].astype(bool)
        labels = {phase.value: phase.label for phase in Phase}
        frame["phase"] = frame["phase"].astype(np.int64).map(labels)
        return frame


class SlipRecorder:
    """Horizontal sliding of each stance foot between its touchdown and liftoff.

    Call :meth:`update` every step; it queries foot positions only at contact edges.
    """

    def __init__(self) -> None:
        self._was_in_contact = [False, False]
        self._touchdown_xy: list[FloatArray | None] = [None, None]
        self.slips_m: list[float] = []

    def update(self, in_contact: tuple[bool, bool], foot_xy: Callable[[int], FloatArray]) -> None:
        """Register the contact state of (left, right).

        Args:
            in_contact: Whether (left, right) touch the ground now.
            foot_xy: Callable taking a foot index (0 left, 1 right) and returning
                its horizontal position (2,) in [m].
        """
        for foot, now in enumerate(in_contact):
            if now == self._was_in_contact[foot]:
                continue
            position = np.asarray(foot_xy(foot), dtype=float)
            touchdown = self._touchdown_xy[foot]
            if now:
                self._touchdown_xy[foot] = position
            elif touchdown is not None:
                self.slips_m.append(float(np.linalg.norm(position - touchdown)))
            self._was_in_contact[foot] = now
