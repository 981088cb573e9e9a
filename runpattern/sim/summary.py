"""Summary numbers of a run (``summary.json``), computed from its log.

Steps, flights and support times come from the logged vertical contact
forces, not from the plan nor from the engine's contact flags (which report a
grazing contact of ~0 N): a foot is on the ground while ``fz_<side>`` exceeds
:data:`CONTACT_FORCE_THRESHOLD_N`, with two debounces (:func:`foot_on_ground`):
an air gap shorter than :data:`MIN_AIR_GAP_S` between two contacts of the same
foot, or before its first contact from the log's start (pybullet reports no
force before its first step), is part of the contact (a bounce at touchdown is
one landing), and a
contact shorter than :data:`MIN_CONTACT_S` that ends before the log does is no
contact (a 1 ms touch is not a step). A touchdown is then the first sample of
a foot's contact after the log's first sample; a flight is a maximal stretch
with neither foot on the ground that begins after the first sample and ends
before the last; a support is a maximal stretch of one foot's contact with both
ends inside the log. At the log's sampling period Δt a stretch of k samples
lasts k·Δt.

Speed, ground force and heading drift are taken over the last whole strides,
at most :data:`STRIDES_FOR_SPEED`, from one touchdown to the touchdown 2·k
steps later: the speed is the base's horizontal displacement over that time
(planned speed: the same for the planned base), the force is the mean of
fz_left + fz_right over m·g, the heading drift the change of the mean yaw of
a stride from the first of those strides to the last ([deg], positive to the
left; NaN with fewer than two strides). The heading peak is the largest
|yaw − yaw at t = 0| of the run. Undefined values (no stride, no flight) are
NaN, written as null. Timings are not results: :mod:`runpattern.sim.timing`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from .falls import Fall

__all__ = [
    "CONTACT_FORCE_THRESHOLD_N",
    "MIN_AIR_GAP_S",
    "MIN_CONTACT_S",
    "STRIDES_FOR_SPEED",
    "RunInfo",
    "RunSummary",
    "complete_runs",
    "foot_on_ground",
    "ground_contacts",
    "rising_edges",
    "summarize",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

STRIDES_FOR_SPEED = 10
"""Strides (two steps each) at the end of the run over which speed and force are averaged."""

STEPS_PER_STRIDE = 2
"""Touchdowns per stride (left and right)."""

CONTACT_FORCE_THRESHOLD_N = 20.0
"""Vertical force in [N] above which a foot counts as on the ground: 1.7 % of HRP1's
weight (1148 N), above the few newtons of a sole grazing the ground, far below a
stance's force (docs/controller.md, "Summary metrics")."""

MIN_AIR_GAP_S = 0.030
"""Shortest air gap in [s] between two contacts of one foot that separates them: a
shorter lift (the 14 ms bounce after a 3 ms first touch) belongs to the landing."""

MIN_CONTACT_S = 0.010
"""Shortest contact in [s] of a foot that counts (a 1–4 ms touch is not a step)."""

TIME_TOLERANCE_S = 1e-9
"""Slack in [s] on comparing a stretch's duration k·Δt with a minimum duration."""


@dataclass(frozen=True)
class RunInfo:
    """Facts about a run that the log does not hold.

    Attributes:
        fall: The detected fall, or None.
        slips_m: Horizontal sliding of each stance foot between touchdown and liftoff in [m].
        robot_mass_kg: Total robot mass in [kg].
        gravity_m_s2: Magnitude of gravity in [m/s^2].
        dt_s: Physics step in [s].
        sim_steps: Physics steps taken.
        controller: Controller name.
    """

    fall: Fall | None
    slips_m: tuple[float, ...]
    robot_mass_kg: float
    gravity_m_s2: float
    dt_s: float
    sim_steps: int
    controller: str


@dataclass(frozen=True)
class RunSummary:
    """The ``summary.json`` fields; NaN where a quantity is undefined (written as null)."""

    fell: bool
    fall_time_s: float
    fall_reason: str | None
    steps: int
    steps_with_flight: int
    mean_speed_m_s: float
    planned_speed_m_s: float
    heading_drift_deg: float
    heading_peak_deg: float
    mean_flight_time_s: float
    mean_support_time_s: float
    grf_mean_over_mg: float
    slip_m: float
    robot_mass_kg: float
    dt_s: float
    controller: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready mapping; NaN becomes None."""
        return {
            key: None if isinstance(value, float) and math.isnan(value) else value
            for key, value in asdict(self).items()
        }


def rising_edges(flag: BoolArray) -> NDArray[np.intp]:
    """Indices k ≥ 1 where flag turns True."""
    return np.flatnonzero(flag[1:] & ~flag[:-1]) + 1


def _true_runs(flag: BoolArray) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """(starts, ends) of every True stretch, ends exclusive (end − start samples long)."""
    padded = np.concatenate(([0], flag.astype(np.int8), [0]))
    change = np.diff(padded)
    return np.flatnonzero(change == 1), np.flatnonzero(change == -1)


def foot_on_ground(fz_N: FloatArray, dt_log_s: float) -> BoolArray:
    """Whether a foot is on the ground at each log sample, from its vertical force.

    On the ground while fz > CONTACT_FORCE_THRESHOLD_N, then: an air gap shorter
    than MIN_AIR_GAP_S between two contacts, or before the first contact from the
    log's start, is filled (a bounce is part of the landing; the engine reports no
    force before its first step), and a contact shorter than MIN_CONTACT_S that ends before the last
    sample is removed (a brief touch is no contact). A stretch of k samples
    lasts k·Δt.

    Args:
        fz_N: Vertical contact force of one foot per sample (N,) in [N].
        dt_log_s: The log's sampling period Δt in [s].
    """
    on = np.asarray(fz_N, dtype=float) > CONTACT_FORCE_THRESHOLD_N
    starts, ends = _true_runs(on)
    # Gaps before each contact: from the previous contact's end (or the log's start:
    # the engine reports no force before its first step) to the contact's start.
    gap_starts = np.concatenate(([0], ends[:-1])) if starts.size else starts
    for gap_start, gap_end in zip(gap_starts, starts, strict=True):
        if (gap_end - gap_start) * dt_log_s < MIN_AIR_GAP_S - TIME_TOLERANCE_S:
            on[gap_start:gap_end] = True
    starts, ends = _true_runs(on)
    for start, end in zip(starts, ends, strict=True):
        short = (end - start) * dt_log_s < MIN_CONTACT_S - TIME_TOLERANCE_S
        if short and end < on.size:
            on[start:end] = False
    return on


def complete_runs(flag: BoolArray) -> list[tuple[int, int]]:
    """(start, end) index pairs of the True stretches that begin and end inside the signal.

    ``end`` is the first False index after the stretch, so the stretch has end − start samples.
    """
    starts, ends = _true_runs(flag)
    return [
        (int(start), int(end))
        for start, end in zip(starts, ends, strict=True)
        if start > 0 and end < flag.size
    ]


def _mean_duration(time_s: FloatArray, runs: list[tuple[int, int]]) -> float:
    """Mean of t[end] − t[start] over runs, NaN when there are none."""
    if not runs:
        return math.nan
    return float(np.mean([time_s[end] - time_s[start] for start, end in runs]))


def _stride_window(touchdowns: NDArray[np.intp]) -> tuple[int, int] | None:
    """Log indices (start, end) spanning the last whole strides, at most STRIDES_FOR_SPEED."""
    n_strides = min(STRIDES_FOR_SPEED, (touchdowns.size - 1) // STEPS_PER_STRIDE)
    if n_strides < 1:
        return None
    return int(touchdowns[-1 - STEPS_PER_STRIDE * n_strides]), int(touchdowns[-1])


def _speed(time_s: FloatArray, x: FloatArray, y: FloatArray, start: int, end: int) -> float:
    """Horizontal displacement over time between two indices in [m/s]."""
    distance = math.hypot(x[end] - x[start], y[end] - y[start])
    return distance / float(time_s[end] - time_s[start])


def _heading_drift_deg(yaw_rad: FloatArray, touchdowns: NDArray[np.intp]) -> float:
    """Change of the stride-mean yaw from the first to the last stride of the window, [deg]."""
    n_strides = min(STRIDES_FOR_SPEED, (touchdowns.size - 1) // STEPS_PER_STRIDE)
    if n_strides < 2:
        return math.nan
    edges = touchdowns[-1 - STEPS_PER_STRIDE * n_strides :: STEPS_PER_STRIDE]
    first = float(np.mean(yaw_rad[edges[0] : edges[1]]))
    last = float(np.mean(yaw_rad[edges[-2] : edges[-1]]))
    return math.degrees(last - first)


def _log_period_s(time_s: FloatArray) -> float:
    """The log's sampling period in [s] (its median spacing; 0 for fewer than two rows)."""
    return float(np.median(np.diff(time_s))) if time_s.size > 1 else 0.0


def ground_contacts(log: pd.DataFrame) -> tuple[BoolArray, BoolArray]:
    """(left, right) feet on the ground per row of a ``log.csv`` table (:func:`foot_on_ground`)."""
    dt_log = _log_period_s(log["t"].to_numpy(dtype=float))
    return (
        foot_on_ground(log["fz_left"].to_numpy(dtype=float), dt_log),
        foot_on_ground(log["fz_right"].to_numpy(dtype=float), dt_log),
    )


def summarize(log: pd.DataFrame, info: RunInfo) -> RunSummary:
    """Compute the run summary from a ``log.csv`` table and the run facts.

    Args:
        log: The table of :meth:`runpattern.sim.recorder.Recorder.to_dataframe`.
        info: Fall, slips, mass, step and controller of the run.
    """
    t = log["t"].to_numpy(dtype=float)
    left, right = ground_contacts(log)
    touchdowns = np.sort(np.concatenate((rising_edges(left), rising_edges(right))))
    flights = complete_runs(~(left | right))
    supports = complete_runs(left) + complete_runs(right)
    window = _stride_window(touchdowns)
    speed = planned = grf = math.nan
    if window is not None:
        start, end = window
        speed = _speed(t, log["base_x"].to_numpy(), log["base_y"].to_numpy(), start, end)
        planned = _speed(t, log["base_x_ref"].to_numpy(), log["base_y_ref"].to_numpy(), start, end)
        fz = (log["fz_left"] + log["fz_right"]).to_numpy(dtype=float)
        grf = float(np.mean(fz[start:end])) / (info.robot_mass_kg * info.gravity_m_s2)
    yaw = np.unwrap(log["base_yaw"].to_numpy(dtype=float))
    fall = info.fall
    return RunSummary(
        fell=fall is not None,
        fall_time_s=math.nan if fall is None else fall.time_s,
        fall_reason=None if fall is None else fall.reason.value,
        steps=int(touchdowns.size),
        steps_with_flight=len(flights),
        mean_speed_m_s=speed,
        planned_speed_m_s=planned,
        heading_drift_deg=_heading_drift_deg(yaw, touchdowns),
        heading_peak_deg=float(np.rad2deg(np.max(np.abs(yaw - yaw[0])))) if yaw.size else 0.0,
        mean_flight_time_s=_mean_duration(t, flights),
        mean_support_time_s=_mean_duration(t, supports),
        grf_mean_over_mg=grf,
        slip_m=float(np.mean(info.slips_m)) if info.slips_m else math.nan,
        robot_mass_kg=info.robot_mass_kg,
        dt_s=info.dt_s,
        controller=info.controller,
    )
