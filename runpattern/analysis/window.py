"""The statistics window: the part of a run the actuator requirements are taken over.

The paper's Table 2 is read from steady running at the achieved speed, not from
the start-up transient nor from the steps before a stop.

**End.** The window ends where the last stride before the end of the motion
begins; the end of the motion is the first of: the end of the log, the fall,
the commanded speed leaving its target (a planned stop). Here a step begins at
the onset of a planned single-support phase (``right_support`` or
``left_support``).

**Start.** The window starts at the first stride, at or after the planned speed
reaches its target (``target_reached_time_s``), from which the run is periodic:
every later stride-to-stride change of the stride speed, the flight time and
the per-stride peaks of the key joints stays within its tolerance
(:mod:`.periodicity`), over at least :data:`MIN_STEADY_STRIDES` strides up to
the end. Those strides begin at measured touchdowns when the log has contact
forces. When no such run of strides exists, the window falls back to starting
at the target speed, and says why (source ``target_speed``, ``note``): the
report then states that its window holds a transient.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from ..errors import ReportError
from .periodicity import STEPS_PER_STRIDE, StrideTable, step_onset_times_s, stride_table
from .run_data import RunData

__all__ = [
    "MIN_STEADY_STRIDES",
    "PLANNED_STOP_SPEED_FRACTION",
    "SOURCE_FALLBACK",
    "SOURCE_OVERRIDE",
    "SOURCE_STEADY_STATE",
    "StatsWindow",
    "steady_state_window",
    "window_halves",
]

PLANNED_STOP_SPEED_FRACTION = 0.99
"""A planned stop begins where ``base_vx_ref`` falls below this fraction of its target value."""

MIN_STEADY_STRIDES = 4
"""A periodic window holds at least 4 complete strides (3 stride-to-stride changes)."""

SOURCE_STEADY_STATE = "steady_state"
"""Window source: starts where the run became periodic."""

SOURCE_FALLBACK = "target_speed"
"""Window source: starts at the target speed, because no periodic stretch was found."""

SOURCE_OVERRIDE = "override"
"""Window source: given explicitly as (start, end)."""

_SOURCE_WORDS = {
    SOURCE_STEADY_STATE: "periodic",
    SOURCE_FALLBACK: "from the target speed, not periodic",
    SOURCE_OVERRIDE: "given",
}


@dataclass(frozen=True)
class StatsWindow:
    """A half-open time interval [start_s, end_s) of a run's log.

    Attributes:
        start_s: First instant included, in [s].
        end_s: First instant excluded, in [s].
        n_samples: Number of log samples with start_s <= t < end_s.
        source: ``steady_state`` (periodic), ``target_speed`` (the fallback) or
            ``override`` (given).
        strides: Complete strides in the window that the periodicity check
            measured (0 for a given window).
        transient_strides: Complete strides between the target speed and the
            window's start that the check excluded.
        steps_from: Where the strides' steps came from: ``touchdowns``,
            ``planned phases``, or empty for a given window.
        note: Why the window is what it is, in words (the fallback's reason,
            the largest change that ended the transient); empty for a given window.
    """

    start_s: float
    end_s: float
    n_samples: int
    source: str
    strides: int = 0
    transient_strides: int = 0
    steps_from: str = ""
    note: str = ""

    @property
    def duration_s(self) -> float:
        """Length of the window in [s]."""
        return self.end_s - self.start_s

    def mask(self, time_s: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Which of these sample times, in [s], lie in the window."""
        return (time_s >= self.start_s) & (time_s < self.end_s)

    def sample_durations_s(self, time_s: NDArray[np.float64]) -> NDArray[np.float64]:
        """How long each sample in the window holds, in [s], in the order of ``mask``'s samples.

        A sample holds up to the next sample or the window's end, whichever is
        first; the log's last sample holds for the median sampling period.
        Time averages are sums of value × duration over the sum of durations.
        """
        last_next_s = time_s[-1] + float(np.median(np.diff(time_s)))
        next_s = np.append(time_s[1:], last_next_s)
        return (np.minimum(next_s, self.end_s) - time_s)[self.mask(time_s)]

    def describe(self) -> str:
        """One line for reports, e.g. ``3.000–9.400 s (6400 samples, periodic, 11 strides)``."""
        words = _SOURCE_WORDS[self.source]
        strides = f", {self.strides} strides" if self.strides else ""
        return f"{self.start_s:.3f}–{self.end_s:.3f} s ({self.n_samples} samples, {words}{strides})"


def steady_state_window(run: RunData, override_s: tuple[float, float] | None = None) -> StatsWindow:
    """The statistics window of a run, automatic or given.

    Args:
        run: The run.
        override_s: Explicit (start, end) in [s]; used as given when not None.

    Returns:
        The window, with its sample count; an automatic window starts where the
        run became periodic, or at the target speed when it never did (see
        :attr:`StatsWindow.note`).

    Raises:
        ReportError: The override is not a non-empty interval inside the log, the
            run never reached its target speed, or no full stride is left.
    """
    if override_s is not None:
        return _override_window(run, override_s)
    target_s = run.target_reached_time_s
    if target_s is None:
        raise ReportError(
            f"{run.name}: target_reached_time_s is missing, the planned speed never reached "
            "its target; give the statistics window explicitly"
        )
    end_s = _last_stride_start_s(run, target_s)
    table = stride_table(run, target_s, end_s)
    first = table.periodic_from(MIN_STEADY_STRIDES)
    if first is None:
        return _fallback_window(run, table, target_s, end_s)
    start_s = float(table.bounds_s[first])
    change, feature = table.worst_change(first - 1, first)
    note = (
        f"periodic from the first stride after the target speed ({table.n_strides} strides)"
        if first == 0
        else f"{first} transient stride(s) excluded; the last change beyond tolerance: "
        f"{feature} {change:.1%}"
    )
    return replace(
        _make_window(run, start_s, end_s, SOURCE_STEADY_STATE),
        strides=table.n_strides - first,
        transient_strides=first,
        steps_from=table.steps_from,
        note=note,
    )


def window_halves(run: RunData, window: StatsWindow) -> tuple[StatsWindow, StatsWindow]:
    """The first and the second half of a window, each as a window over the given source.

    Raises:
        ReportError: A half holds fewer than 2 samples.
    """
    middle_s = window.start_s + 0.5 * window.duration_s
    return (
        _make_window(run, window.start_s, middle_s, window.source),
        _make_window(run, middle_s, window.end_s, window.source),
    )


def _fallback_window(
    run: RunData, table: StrideTable, target_s: float, end_s: float
) -> StatsWindow:
    """The window from the target speed, with the reason no periodic window was found."""
    if table.n_strides < MIN_STEADY_STRIDES:
        reason = (
            f"only {table.n_strides} complete stride(s) between the target speed and the "
            f"window's end, fewer than {MIN_STEADY_STRIDES}"
        )
    else:
        last = table.n_strides - 1  # changes 0 .. last - 1
        change, feature = table.worst_change(last - (MIN_STEADY_STRIDES - 1), last)
        reason = (
            f"no {MIN_STEADY_STRIDES} strides up to the end repeat within tolerance "
            f"(e.g. {feature} changes by {change:.1%})"
        )
    return replace(
        _make_window(run, target_s, end_s, SOURCE_FALLBACK),
        strides=table.n_strides,
        steps_from=table.steps_from,
        note=reason,
    )


def _motion_end_s(run: RunData, start_s: float) -> float:
    """End of the motion: log end, fall, or where the planned speed leaves its target."""
    time_s = run.time_s
    end_s = float(time_s[-1])
    fall_s = run.fall_time_s
    if fall_s is not None:
        end_s = min(end_s, fall_s)
    # The commanded (ramp) speed when the log has it: the planned body speed of a
    # run swings by ±5 % within every step, which is no stop.
    column = "target_speed" if "target_speed" in run.log.columns else "base_vx_ref"
    reference_m_s = run.log[column].to_numpy(dtype=float)
    after = time_s >= start_s
    if np.any(after):
        target_m_s = reference_m_s[np.argmax(after)]
        stopping = after & (reference_m_s < PLANNED_STOP_SPEED_FRACTION * target_m_s)
        if np.any(stopping):
            end_s = min(end_s, float(time_s[np.argmax(stopping)]))
    return end_s


def _last_stride_start_s(run: RunData, start_s: float) -> float:
    """Onset of the last stride (two steps) before the end of the motion, in [s]."""
    motion_end_s = _motion_end_s(run, start_s)
    onsets_s = step_onset_times_s(run)
    onsets_s = onsets_s[(onsets_s > start_s) & (onsets_s < motion_end_s)]
    if onsets_s.size < STEPS_PER_STRIDE:
        raise ReportError(
            f"{run.name}: fewer than {STEPS_PER_STRIDE} steps begin between the target speed "
            f"({start_s:.3f} s) and the end of the motion ({motion_end_s:.3f} s); no steady "
            "state is left once the last stride is excluded; give the window explicitly"
        )
    return float(onsets_s[-STEPS_PER_STRIDE])


def _override_window(run: RunData, override_s: tuple[float, float]) -> StatsWindow:
    """The window as given, checked against the log's time range."""
    start_s, end_s = float(override_s[0]), float(override_s[1])
    time_s = run.time_s
    if not start_s < end_s:
        raise ReportError(f"{run.name}: window ({start_s}, {end_s}) s must have start < end")
    if end_s <= time_s[0] or start_s > time_s[-1]:
        raise ReportError(
            f"{run.name}: window ({start_s}, {end_s}) s lies outside the log "
            f"({time_s[0]:.3f}–{time_s[-1]:.3f} s)"
        )
    return _make_window(run, start_s, end_s, SOURCE_OVERRIDE)


def _make_window(run: RunData, start_s: float, end_s: float, source: str) -> StatsWindow:
    """Count the samples and refuse an empty window."""
    n_samples = int(np.count_nonzero((run.time_s >= start_s) & (run.time_s < end_s)))
    if n_samples < 2:
        raise ReportError(
            f"{run.name}: window {start_s:.3f}–{end_s:.3f} s holds {n_samples} sample(s); "
            "at least 2 are needed"
        )
    return StatsWindow(start_s=start_s, end_s=end_s, n_samples=n_samples, source=source)
