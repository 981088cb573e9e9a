"""Stride-to-stride periodicity: what makes a stretch of running steady.

A stride is two steps; a step begins at a touchdown, measured from the contact
forces when the log has them (:mod:`.contact`), otherwise at the onset of a
planned single-support phase. Per stride this module measures

- the stride speed: the time mean of ``base_vx`` over the stride [m/s];
- the flight time: how long no foot is on the ground in the stride [s]
  (only when the log has contact forces);
- for each joint of :data:`STEADY_ROLES`, the peak |torque| [N·m] and the peak
  |speed| [rad/s] over the stride,

and compares consecutive strides: the relative change of a feature from stride
k to stride k + 1 is |v₊ − v| / max(|v|, |v₊|, floor), with the floor of
:mod:`.floors` for joint peaks, :data:`STRIDE_SPEED_FLOOR_M_S` and
:data:`FLIGHT_TIME_FLOOR_S` (so that two negligible values never count as a
change). A change is steady when it stays within the feature's tolerance:
:data:`SPEED_TOLERANCE`, :data:`FLIGHT_TIME_TOLERANCE`, :data:`PEAK_TOLERANCE`.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .contact import airborne, has_contact_forces, touchdown_times_s
from .floors import SPEED_FLOOR_RAD_S, TORQUE_FLOOR_NM
from .run_data import RunData

__all__ = [
    "FLIGHT_TIME_FLOOR_S",
    "FLIGHT_TIME_TOLERANCE",
    "PEAK_TOLERANCE",
    "SPEED_TOLERANCE",
    "STEADY_ROLES",
    "STEPS_PER_STRIDE",
    "STRIDE_SPEED_FLOOR_M_S",
    "StrideFeature",
    "StrideTable",
    "step_onset_times_s",
    "step_times_s",
    "stride_table",
]

FloatArray = NDArray[np.float64]
StrideMeasure = Callable[[float, float], float]

STEPS_PER_STRIDE = 2
"""A stride is a right and a left step."""

STEADY_ROLES = ("hip_pitch", "knee", "ankle_pitch")
"""Joint roles whose per-stride peaks must repeat: the joints of the paper's Table 2."""

SPEED_TOLERANCE = 0.03
"""Steady: the stride speed changes by at most 3 % from one stride to the next."""

FLIGHT_TIME_TOLERANCE = 0.10
"""Steady: the flight time per stride changes by at most 10 % from one stride to the next."""

PEAK_TOLERANCE = 0.10
"""Steady: each per-stride joint peak changes by at most 10 % from one stride to the next."""

STRIDE_SPEED_FLOOR_M_S = 0.01
"""Stride speeds below 1 cm/s are negligible (a robot marking time)."""

FLIGHT_TIME_FLOOR_S = 0.01
"""Flight times below 10 ms per stride are negligible (walking has none)."""

_SINGLE_SUPPORT = ("right_support", "left_support")


@dataclass(frozen=True)
class StrideFeature:
    """One quantity measured per stride.

    Attributes:
        name: What it is, e.g. ``stride speed`` or ``peak |torque| l_knee``.
        unit: Its unit, e.g. ``m/s``.
        tolerance: Largest steady stride-to-stride relative change (dimensionless).
        floor: Magnitude below which the feature is negligible, in ``unit``.
    """

    name: str
    unit: str
    tolerance: float
    floor: float


@dataclass(frozen=True, eq=False)
class StrideTable:
    """The strides of a stretch of a run and their features.

    Attributes:
        bounds_s: Stride boundaries in [s]; stride k is [bounds_s[k], bounds_s[k + 1]).
        features: What was measured, one per column of ``values``.
        values: values[k, f] is feature f of stride k, in the feature's unit.
        steps_from: ``touchdowns`` (contact forces) or ``planned phases``.
    """

    bounds_s: FloatArray
    features: tuple[StrideFeature, ...]
    values: FloatArray
    steps_from: str

    @property
    def n_strides(self) -> int:
        """Number of complete strides."""
        return max(len(self.bounds_s) - 1, 0)

    def changes(self) -> FloatArray:
        """changes[k, f]: relative change of feature f from stride k to k + 1 (dimensionless)."""
        before, after = self.values[:-1], self.values[1:]
        floors = np.array([feature.floor for feature in self.features])
        scale = np.maximum(np.maximum(np.abs(before), np.abs(after)), floors)
        return np.abs(after - before) / scale

    def steady_changes(self) -> NDArray[np.bool_]:
        """Whether each stride-to-stride change stays within every feature's tolerance."""
        tolerances = np.array([feature.tolerance for feature in self.features])
        return np.all(self.changes() <= tolerances, axis=1)

    def periodic_from(self, min_strides: int) -> int | None:
        """The first stride from which every later change is steady, over at least min_strides.

        Returns:
            Its index, or None when no run of ``min_strides`` steady strides
            reaches the last stride.
        """
        if self.n_strides < max(min_strides, 1):
            return None
        steady = self.steady_changes()
        first = self.n_strides - 1  # the last stride alone: no change to check
        while first > 0 and steady[first - 1]:
            first -= 1
        return first if self.n_strides - first >= min_strides else None

    def worst_change(self, first: int, stop: int) -> tuple[float, str]:
        """The change furthest beyond its tolerance among changes first..stop − 1.

        Change k is the one from stride k to stride k + 1.

        Returns:
            (relative change, feature name); (NaN, "") when the range is empty.
        """
        changes = self.changes()[max(first, 0) : stop]
        if changes.size == 0:
            return float("nan"), ""
        tolerances = np.array([feature.tolerance for feature in self.features])
        stride, index = np.unravel_index(int(np.argmax(changes / tolerances)), changes.shape)
        return float(changes[stride, index]), self.features[index].name


def step_onset_times_s(run: RunData) -> FloatArray:
    """Times in [s] at which a planned single-support phase begins (a planned step)."""
    phase = run.log["phase"].astype(str).to_numpy()
    changed = np.concatenate(([False], phase[1:] != phase[:-1]))
    onsets = changed & np.isin(phase, _SINGLE_SUPPORT)
    return run.time_s[onsets]


def step_times_s(run: RunData) -> tuple[FloatArray, str]:
    """Step onsets in [s]: measured touchdowns when the log has contact forces, else planned.

    Returns:
        (times, ``touchdowns`` or ``planned phases``).
    """
    if has_contact_forces(run):
        return touchdown_times_s(run), "touchdowns"
    return step_onset_times_s(run), "planned phases"


def stride_table(run: RunData, start_s: float, end_s: float) -> StrideTable:
    """The complete strides that begin at or after start_s and end by end_s, in [s].

    The first stride begins at the first step onset at or after ``start_s``.
    """
    onsets_s, steps_from = step_times_s(run)
    onsets_s = onsets_s[(onsets_s >= start_s) & (onsets_s <= end_s)]
    bounds_s = onsets_s[::STEPS_PER_STRIDE]
    features, columns = _features(run)
    values = np.array(
        [[column(lo, hi) for column in columns] for lo, hi in itertools.pairwise(bounds_s)],
        dtype=float,
    ).reshape(max(len(bounds_s) - 1, 0), len(features))
    return StrideTable(bounds_s=bounds_s, features=features, values=values, steps_from=steps_from)


def _features(run: RunData) -> tuple[tuple[StrideFeature, ...], list[StrideMeasure]]:
    """The features of this run and, for each, a function (start_s, end_s) → value."""
    time_s = run.time_s
    speed_m_s = run.log["base_vx"].to_numpy(dtype=float)
    next_s = np.append(time_s[1:], time_s[-1] + float(np.median(np.diff(time_s))))
    held_s = next_s - time_s  # how long each sample holds, in [s]

    def in_stride(lo: float, hi: float) -> NDArray[np.bool_]:
        return (time_s >= lo) & (time_s < hi)

    def mean_speed(lo: float, hi: float) -> float:
        mask = in_stride(lo, hi)
        return float(np.sum(speed_m_s[mask] * held_s[mask]) / np.sum(held_s[mask]))

    features = [StrideFeature("stride speed", "m/s", SPEED_TOLERANCE, STRIDE_SPEED_FLOOR_M_S)]
    columns: list[StrideMeasure] = [mean_speed]
    if has_contact_forces(run):
        in_air = airborne(run)

        def flight(lo: float, hi: float) -> float:
            mask = in_stride(lo, hi) & in_air
            return float(np.sum(held_s[mask]))

        features.append(
            StrideFeature("flight time", "s", FLIGHT_TIME_TOLERANCE, FLIGHT_TIME_FLOOR_S)
        )
        columns.append(flight)
    for joint in run.joints:
        if joint.role not in STEADY_ROLES:
            continue
        for prefix, label, unit, floor in (
            ("tau_", "torque", "N·m", TORQUE_FLOOR_NM),
            ("dq_", "speed", "rad/s", SPEED_FLOOR_RAD_S),
        ):
            signal = np.abs(run.column(prefix, joint))

            def peak(lo: float, hi: float, signal: FloatArray = signal) -> float:
                return float(np.max(signal[in_stride(lo, hi)]))

            name = f"peak |{label}| {joint.name}"
            features.append(StrideFeature(name, unit, PEAK_TOLERANCE, floor))
            columns.append(peak)
    return tuple(features), columns
