"""The controller interface and the precomputed references controllers track.

References are resampled onto the simulation's step grid before the loop
starts, so that a controller only indexes arrays by step number inside the
loop (no interpolation, no Python objects per step).
"""

from __future__ import annotations

import abc
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

from ..backend import BaseState, FootContacts

if TYPE_CHECKING:
    from runpattern.kinematics.whole_body import JointTrajectory

__all__ = ["Controller", "JointReferences"]

FloatArray = NDArray[np.float64]

GRID_TOLERANCE_S = 1e-9
"""Slack in [s] when comparing sample times with the grid."""


@dataclass(frozen=True)
class JointReferences:
    """Planned joint and base motion on a uniform time grid.

    Attributes:
        time_s: Sample times (N,) in [s], uniform, starting at 0.
        joint_names: Actuated joints, the column order of the joint arrays.
        q_ref_rad: Joint position references (N, n) in [rad].
        dq_ref_rad_s: Joint velocity references (N, n) in [rad/s].
        base_position_ref_in_world: Planned base link origin (N, 3) in [m].
        base_velocity_ref_in_world: Planned base link velocity (N, 3) in [m/s].
        phase: Planned contact phase (N,), values of :class:`runpattern.pattern.trajectory.Phase`.
        base_orientation_ref_xyzw: Planned base orientation (N, 4) quaternions, or None (upright).
        com_position_ref_in_world: Planned whole-body CoM (N, 3) in [m], or None.
    """

    time_s: FloatArray
    joint_names: tuple[str, ...]
    q_ref_rad: FloatArray
    dq_ref_rad_s: FloatArray
    base_position_ref_in_world: FloatArray
    base_velocity_ref_in_world: FloatArray
    phase: NDArray[np.int64]
    base_orientation_ref_xyzw: FloatArray | None = None
    com_position_ref_in_world: FloatArray | None = None

    def __post_init__(self) -> None:
        n_samples = self.time_s.shape[0]
        n_joints = len(self.joint_names)
        expected = {
            "q_ref_rad": (n_samples, n_joints),
            "dq_ref_rad_s": (n_samples, n_joints),
            "base_position_ref_in_world": (n_samples, 3),
            "base_velocity_ref_in_world": (n_samples, 3),
            "phase": (n_samples,),
        }
        if self.base_orientation_ref_xyzw is not None:
            expected["base_orientation_ref_xyzw"] = (n_samples, 4)
        if self.com_position_ref_in_world is not None:
            expected["com_position_ref_in_world"] = (n_samples, 3)
        for name, shape in expected.items():
            actual = getattr(self, name).shape
            if actual != shape:
                raise SimulationError(f"references.{name} has shape {actual}; expected {shape}")
        if n_samples < 2:
            raise SimulationError(f"references need at least 2 samples, got {n_samples}")

    @property
    def n_samples(self) -> int:
        """Number of samples N."""
        return int(self.time_s.shape[0])

    @property
    def dt_s(self) -> float:
        """Sampling period in [s]."""
        return float(self.time_s[1] - self.time_s[0])

    @property
    def duration_s(self) -> float:
        """Time of the last sample in [s]."""
        return float(self.time_s[-1])

    @classmethod
    def from_trajectory(
        cls, trajectory: JointTrajectory, phase: NDArray[np.int64]
    ) -> JointReferences:
        """References from inverse kinematics of a pattern and the pattern's phases.

        Args:
            trajectory: Joint and base references, e.g. the kinematics' JointTrajectory.
            phase: Planned phase per sample of the same grid, e.g. ``Pattern.phase``.
        """
        return cls(
            time_s=np.asarray(trajectory.time_s, dtype=np.float64),
            joint_names=tuple(trajectory.joint_names),
            q_ref_rad=np.asarray(trajectory.q_ref_rad, dtype=np.float64),
            dq_ref_rad_s=np.asarray(trajectory.dq_ref_rad_s, dtype=np.float64),
            base_position_ref_in_world=np.asarray(trajectory.base_position_in_world, dtype=float),
            base_velocity_ref_in_world=np.asarray(trajectory.base_velocity_in_world, dtype=float),
            phase=np.asarray(phase, dtype=np.int64),
            base_orientation_ref_xyzw=np.asarray(trajectory.base_quaternion_xyzw, dtype=float),
            com_position_ref_in_world=np.asarray(trajectory.com_target_in_world, dtype=float),
        )

    @classmethod
    def constant(
        cls,
        joint_names: Sequence[str],
        q_rad: FloatArray,
        base_position_in_world: Sequence[float],
        duration_s: float,
        dt_s: float,
        phase: int = 0,
    ) -> JointReferences:
        """A still pose held for a duration (standing tests).

        Args:
            joint_names: Actuated joints.
            q_rad: Pose to hold (n,) in [rad].
            base_position_in_world: Base link origin to hold (3,) in [m].
            duration_s: Length in [s].
            dt_s: Sampling period in [s].
            phase: Phase value for every sample (default double support).
        """
        n_samples = round(duration_s / dt_s) + 1
        time_s = np.arange(n_samples, dtype=np.float64) * dt_s
        q = np.tile(np.asarray(q_rad, dtype=float), (n_samples, 1))
        base = np.tile(np.asarray(base_position_in_world, dtype=float), (n_samples, 1))
        return cls(
            time_s=time_s,
            joint_names=tuple(joint_names),
            q_ref_rad=q,
            dq_ref_rad_s=np.zeros_like(q),
            base_position_ref_in_world=base,
            base_velocity_ref_in_world=np.zeros_like(base),
            phase=np.full(n_samples, phase, dtype=np.int64),
        )

    def resampled(self, dt_s: float) -> JointReferences:
        """The same references on a grid of period dt_s over the same duration.

        Positions and velocities are interpolated linearly; the phase is held
        from the last sample at or before each new time.
        """
        n_samples = int(np.floor(self.duration_s / dt_s + GRID_TOLERANCE_S)) + 1
        time_s = np.arange(n_samples, dtype=np.float64) * dt_s

        def interp(values: FloatArray) -> FloatArray:
            columns = [np.interp(time_s, self.time_s, column) for column in values.T]
            return np.stack(columns, axis=1)

        held = np.searchsorted(self.time_s, time_s + GRID_TOLERANCE_S, side="right") - 1
        orientation = None
        if self.base_orientation_ref_xyzw is not None:
            # Component-wise interpolation, renormalised: fine between close samples.
            orientation = interp(self.base_orientation_ref_xyzw)
            orientation /= np.linalg.norm(orientation, axis=1, keepdims=True)
        return JointReferences(
            time_s=time_s,
            joint_names=self.joint_names,
            q_ref_rad=interp(self.q_ref_rad),
            dq_ref_rad_s=interp(self.dq_ref_rad_s),
            base_position_ref_in_world=interp(self.base_position_ref_in_world),
            base_velocity_ref_in_world=interp(self.base_velocity_ref_in_world),
            phase=self.phase[np.clip(held, 0, self.n_samples - 1)],
            base_orientation_ref_xyzw=orientation,
            com_position_ref_in_world=(
                None
                if self.com_position_ref_in_world is None
                else interp(self.com_position_ref_in_world)
            ),
        )

    def index_at(self, time_s: float) -> int:
        """Index of the sample nearest a time, clipped to the grid."""
        index = round(time_s / self.dt_s)
        return min(max(index, 0), self.n_samples - 1)


class Controller(abc.ABC):
    """Computes joint torques from the measured state, once per step."""

    name: str = "controller"
    """Identifier written to the run summary."""

    @abc.abstractmethod
    def reset(self, references: JointReferences, dt_s: float) -> None:
        """Prepare a run: take the references (already on the step grid) and the step.

        Args:
            references: References sampled every dt_s.
            dt_s: Control step in [s].
        """

    @abc.abstractmethod
    def torques(
        self,
        t: float,
        q: FloatArray,
        dq: FloatArray,
        base_state: BaseState,
        contacts: FootContacts,
    ) -> FloatArray:
        """Actuator torques (n,) in [N·m] for the coming step.

        Args:
            t: Simulation time in [s].
            q: Joint positions (n,) in [rad].
            dq: Joint velocities (n,) in [rad/s].
            base_state: Measured base state.
            contacts: Measured foot contacts.
        """

    def diagnostics(self, since_s: float = 0.0) -> dict[str, float]:
        """Numbers the controller measured about itself from ``since_s`` [s] on, for the summary.

        None by default; the stabilised running controller gives eq. 24's k_arm as
        commanded and as realised (``arm_swing_gain_commanded``,
        ``arm_swing_gain_realised``, and per side).
        """
        return {}
