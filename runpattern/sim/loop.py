"""The simulate loop: precomputed references, batch reads and writes, fall check, log.

Each step k at time t = k·Δt: read the joints, base and foot contacts; stop
on a fall; ask the controller for actuator torques τ (clipped to the torque
limits, if any); add the joint stops' torque τ_stop (:mod:`runpattern.sim.joint_stops`;
the engine enforces no position limit); write τ + τ_stop in one call; log the
row (state at t, τ and τ_stop held over [t, t + Δt]; with a planned ZMP, also
the measured ZMP of the contact points, :mod:`runpattern.sim.zmp`); step the
engine. The row's gearbox torque τ − N²·I_rotor·q̈ is filled in at step k + 1,
from the velocity change over the step (:func:`~runpattern.sim.rotor_inertia.gearbox_torque_Nm`);
after the last row (a fall's included) the engine takes one more step for it.
Rotor inertia, if any, is part of the loaded robot (:mod:`runpattern.sim.rotor_inertia`).
References are resampled onto the Δt grid before the loop, so the loop only
indexes arrays.

No user-interface code lives here: the CLI passes a ``progress`` callback.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from runpattern.errors import SimulationError

from .backend import Backend
from .controllers.base import Controller, JointReferences
from .falls import Fall, FallDetector
from .joint_stops import JointStops
from .recorder import Recorder, SlipRecorder
from .rotor_inertia import gearbox_torque_Nm
from .snapshots import CameraSettings, Snapshot, capture
from .summary import RunInfo, RunSummary, summarize
from .timing import RunTiming
from .zmp import ZmpReference, measure_zmp

__all__ = [
    "InitialState",
    "LoopOptions",
    "ProgressCallback",
    "SimulationResult",
    "simulate",
]

FloatArray = NDArray[np.float64]

ProgressCallback = Callable[[float, float], None]
"""Called as progress(t_s, duration_s) every ``LoopOptions.progress_every_steps`` steps."""

IDENTITY_XYZW = (0.0, 0.0, 0.0, 1.0)
"""Upright base orientation (quaternion x, y, z, w)."""


@dataclass(frozen=True)
class InitialState:
    """State the robot starts from.

    Attributes:
        base_position_in_world: Base link origin (3,) in [m].
        base_orientation_xyzw: Base orientation quaternion (4,).
        q_rad: Joint positions (n,) in [rad].
        dq_rad_s: Joint velocities (n,) in [rad/s].
        base_linear_velocity_in_world: Base link velocity (3,) in [m/s].
        base_angular_velocity_in_world: Base angular velocity (3,) in [rad/s].
    """

    base_position_in_world: tuple[float, float, float]
    base_orientation_xyzw: tuple[float, float, float, float]
    q_rad: FloatArray
    dq_rad_s: FloatArray
    base_linear_velocity_in_world: tuple[float, float, float] = (0.0, 0.0, 0.0)
    base_angular_velocity_in_world: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @classmethod
    def from_references(cls, references: JointReferences) -> InitialState:
        """The first planned sample: base pose (upright if none planned), joints, velocities."""
        position = references.base_position_ref_in_world[0]
        velocity = references.base_velocity_ref_in_world[0]
        orientation = IDENTITY_XYZW
        if references.base_orientation_ref_xyzw is not None:
            x, y, z, w = (float(v) for v in references.base_orientation_ref_xyzw[0])
            orientation = (x, y, z, w)
        return cls(
            base_position_in_world=(float(position[0]), float(position[1]), float(position[2])),
            base_orientation_xyzw=orientation,
            q_rad=references.q_ref_rad[0].copy(),
            dq_rad_s=references.dq_ref_rad_s[0].copy(),
            base_linear_velocity_in_world=(
                float(velocity[0]),
                float(velocity[1]),
                float(velocity[2]),
            ),
        )


@dataclass(frozen=True)
class LoopOptions:
    """How the loop runs and what it keeps.

    Attributes:
        record_every: Log one row every this many steps.
        stop_on_fall: End the run at the first detected fall.
        progress_every_steps: Steps between progress callbacks.
        snapshot_times_s: Times in [s] at which to render a frame.
        camera: Camera for the frames.
        torque_limits_Nm: Per-joint torque limit (n,) in [N·m] the commanded torques are
            clipped to (an actuator that saturates), or None for no limit (the
            reproduction's default: the point is to find what the torque must be).
    """

    record_every: int = 1
    stop_on_fall: bool = True
    progress_every_steps: int = 100
    snapshot_times_s: tuple[float, ...] = ()
    camera: CameraSettings = field(default_factory=CameraSettings)
    torque_limits_Nm: FloatArray | None = None


@dataclass(frozen=True)
class SimulationResult:
    """What a run leaves.

    Attributes:
        log: The log table (``log.parquet`` or ``log.csv``).
        info: Run facts outside the log (fall, slips, mass, step).
        summary: The ``summary.json`` numbers.
        snapshots: Rendered frames.
        timing: The loop's wall-clock cost (``timing.json``).
        controller_diagnostics: What the controller measured about itself
            (:meth:`~runpattern.sim.controllers.base.Controller.diagnostics`), e.g.
            eq. 24's k_arm as commanded and as realised; empty by default.
    """

    log: pd.DataFrame
    info: RunInfo
    summary: RunSummary
    snapshots: tuple[Snapshot, ...]
    timing: RunTiming
    controller_diagnostics: Mapping[str, float] = field(default_factory=dict)

    @property
    def fall(self) -> Fall | None:
        """The detected fall, or None."""
        return self.info.fall


def _check_inputs(backend: Backend, references: JointReferences, options: LoopOptions) -> None:
    """Raise when the references do not match the robot or options are out of range."""
    if tuple(references.joint_names) != tuple(backend.joint_names):
        raise SimulationError(
            f"references are for joints {references.joint_names}, "
            f"the robot has {backend.joint_names}"
        )
    counts = {
        "record_every": options.record_every,
        "progress_every_steps": options.progress_every_steps,
    }
    for name, value in counts.items():
        if value < 1:
            raise SimulationError(f"options.{name} = {value!r}: must be at least 1")


def _reset(backend: Backend, initial: InitialState) -> None:
    """Put the robot in its initial state."""
    backend.reset(
        initial.base_position_in_world,
        initial.base_orientation_xyzw,
        initial.q_rad,
        initial.dq_rad_s,
        initial.base_linear_velocity_in_world,
        initial.base_angular_velocity_in_world,
    )


def _snapshot_steps(times_s: Sequence[float], dt_s: float, n_steps: int) -> set[int]:
    """Step indices nearest the requested snapshot times, inside the run."""
    return {round(t / dt_s) for t in times_s if 0 <= round(t / dt_s) < n_steps}


def simulate(
    backend: Backend,
    controller: Controller,
    references: JointReferences,
    *,
    duration_s: float | None = None,
    fall_detector: FallDetector | None = None,
    initial: InitialState | None = None,
    options: LoopOptions | None = None,
    progress: ProgressCallback | None = None,
    zmp_reference: ZmpReference | None = None,
) -> SimulationResult:
    """Run the robot on the references until the end, a fall, or duration_s.

    Args:
        backend: Engine with the robot loaded.
        controller: Torque controller; reset here with the resampled references.
        references: Planned motion (any sampling period; resampled to the step).
        duration_s: Simulated time in [s]; default the references' duration.
        fall_detector: Fall check; default :class:`FallDetector` with its default tilt.
        initial: Start state; default :meth:`InitialState.from_references`.
        options: Logging, fall and snapshot options.
        progress: Optional callback progress(t_s, duration_s).
        zmp_reference: Planned ZMP (walking); when given, the log gets the measured
            and planned ZMP columns (:data:`runpattern.sim.zmp.ZMP_COLUMNS`).

    Raises:
        SimulationError: Inputs do not match the robot.
    """
    options = options or LoopOptions()
    _check_inputs(backend, references, options)
    refs = references.resampled(backend.dt_s)
    duration = refs.duration_s if duration_s is None else duration_s
    initial = initial or InitialState.from_references(refs)
    _reset(backend, initial)
    controller.reset(refs, backend.dt_s)
    run = _Run(backend, controller, refs, fall_detector or FallDetector(), options)
    # Stops sized on the inertia of the start pose (docs/controller.md, "Joint stops").
    run.stops = JointStops.from_inertia(
        *backend.joint_position_limits, backend.joint_inertia_kg_m2(), backend.dt_s
    )
    if zmp_reference is not None:
        run.zmp_refs = zmp_reference.on_grid(backend.dt_s, refs.n_samples)
    return run.execute(round(duration / backend.dt_s), progress)


class _Run:
    """State of one simulate call: buffers, references and the step body."""

    def __init__(
        self,
        backend: Backend,
        controller: Controller,
        refs: JointReferences,
        detector: FallDetector,
        options: LoopOptions,
    ) -> None:
        self.backend = backend
        self.controller = controller
        self.refs = refs
        self.detector = detector
        self.options = options
        self.base_refs = np.hstack(
            (refs.base_position_ref_in_world, refs.base_velocity_ref_in_world)
        )
        self.slips = SlipRecorder()
        self.feet = _foot_xy(backend)
        self.snapshots: list[Snapshot] = []
        self.fall: Fall | None = None
        self.recorder = Recorder(backend.joint_names, 1)
        self.zmp_refs: FloatArray | None = None
        self.stops = JointStops.none(len(backend.joint_names))
        self.reflected_kg_m2 = backend.reflected_inertia_kg_m2
        # The last logged row waiting for its gearbox torque: (row, q̇ at its step, τ).
        self.pending: tuple[int, FloatArray, FloatArray] | None = None
        self.pending_stepped = False

    def execute(self, n_steps: int, progress: ProgressCallback | None) -> SimulationResult:
        """Step n_steps times (or until a fall) and collect the result."""
        dt = self.backend.dt_s
        self.recorder = Recorder(
            self.backend.joint_names,
            n_steps // self.options.record_every + 2,
            with_zmp=self.zmp_refs is not None,
        )
        snapshot_steps = _snapshot_steps(self.options.snapshot_times_s, dt, n_steps)
        start = time.perf_counter()
        steps_done = 0
        for k in range(n_steps):
            if not self.step(k, k * dt, k in snapshot_steps):
                break
            steps_done += 1
            if progress is not None and k % self.options.progress_every_steps == 0:
                progress(k * dt, n_steps * dt)
        wall_time_s = time.perf_counter() - start
        self.finish_pending_row()
        info = RunInfo(
            fall=self.fall,
            slips_m=tuple(self.slips.slips_m),
            robot_mass_kg=self.backend.robot_mass_kg,
            gravity_m_s2=self.backend.gravity_m_s2,
            dt_s=dt,
            sim_steps=steps_done,
            controller=self.controller.name,
        )
        log = self.recorder.to_dataframe()
        return SimulationResult(
            log,
            info,
            summarize(log, info),
            tuple(self.snapshots),
            RunTiming(wall_time_s=wall_time_s, sim_steps=steps_done),
        )

    def finish_pending_row(self) -> None:
        """Fill the last logged row's gearbox torque, stepping once more if the run ended there."""
        if self.pending is None:
            return
        if not self.pending_stepped:
            self.backend.step()
        self.fill_gear_torque(self.backend.joint_states()[1])

    def fill_gear_torque(self, dq_next: FloatArray) -> None:
        """Gearbox torque of the pending row from the velocity one step after it."""
        if self.pending is None:
            return
        row, dq, tau = self.pending
        self.recorder.set_gear_torque(
            row, gearbox_torque_Nm(tau, self.reflected_kg_m2, dq, dq_next, self.backend.dt_s)
        )
        self.pending = None

    def step(self, k: int, t: float, snapshot: bool) -> bool:
        """One control step at time t; False when the run ends here (a fall)."""
        backend = self.backend
        q, dq = backend.joint_states()
        self.fill_gear_torque(dq)
        base = backend.base_state()
        contacts = backend.foot_contacts()
        new_fall = None
        if self.fall is None:
            new_fall = self.detector.check(t, base, backend.non_foot_link_on_ground())
            self.fall = new_fall
        tau = self.controller.torques(t, q, dq, base, contacts)
        limits = self.options.torque_limits_Nm
        if limits is not None:
            tau = np.clip(tau, -limits, limits)
        tau_stop = self.stops.torques(q, dq)
        backend.apply_torques(tau + tau_stop)
        # The fall's own row is always logged, whatever the logging rate.
        if k % self.options.record_every == 0 or new_fall is not None:
            i = min(k, self.refs.n_samples - 1)
            row = self.recorder.record(
                t, base, q, dq, tau, tau_stop, contacts, self.refs.q_ref_rad[i],
                self.refs.dq_ref_rad_s[i], self.base_refs[i], int(self.refs.phase[i]),
                self._zmp_row(i),
            )  # fmt: skip
            self.pending = (row, dq, np.array(tau, dtype=float))
            self.pending_stepped = False
        if new_fall is not None and self.options.stop_on_fall:
            return False
        self.slips.update((contacts.left.in_contact, contacts.right.in_contact), self.feet)
        if snapshot:
            self.snapshots.append(capture(backend, t, self.options.camera))
        backend.step()
        self.pending_stepped = True
        return True

    def _zmp_row(self, i: int) -> FloatArray | None:
        """Measured ZMP (x, y), planned ZMP (x, y) and margin, [m]; None without a plan."""
        if self.zmp_refs is None:
            return None
        measured = measure_zmp(*self.backend.foot_contact_points())
        return np.concatenate((measured.zmp_in_world, self.zmp_refs[i], [measured.margin_m]))


def _foot_xy(backend: Backend) -> Callable[[int], FloatArray]:
    """Function giving the horizontal position of foot 0 (left) or 1 (right)."""
    links = backend.foot_link_names

    def foot_xy(foot: int) -> FloatArray:
        return backend.link_position_in_world(links[foot])[:2]

    return foot_xy
