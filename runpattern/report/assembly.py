"""Which files make a report, rendered in memory: the table, report.md, the figures.

:func:`build_report` turns a running run and its walking baseline into the
report folder's files as bytes (Tables 2–4 as ``requirements.csv``,
``report.md``, Figures 10 and 12–14 and the torque-speed plot) and, when given
a reference table, the regression check. :func:`figure8_png` renders the
Figure 8 analog. Nothing here writes files: the command layer does, through
:mod:`runpattern.outputs`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import pandas as pd

from ..analysis import RunData, StatsWindow, steady_state_window
from ..outputs import csv_bytes, png_bytes
from .figures import joint_figure, landing_figure, speed_figure, torque_speed_figure
from .markdown import report_markdown
from .regression import RegressionResult, compare_to_reference
from .requirements import check_inputs, requirements_table

__all__ = [
    "JOINT_PLOT_LENGTH_S",
    "REQUIREMENTS_FLOAT_FORMAT",
    "BuiltReport",
    "build_report",
    "figure8_png",
]

#: Float format of requirements.csv: 6 significant digits, far finer than any rtol.
REQUIREMENTS_FLOAT_FORMAT = "%.6g"
#: Length of the Figures 12–14 plots: two strides of the steady window, in [s].
JOINT_PLOT_LENGTH_S = 1.2


@dataclass(frozen=True)
class BuiltReport:
    """A report rendered in memory.

    Attributes:
        table: The requirements table (one row per joint × quantity).
        files: File name → contents, in the order they are written.
        regression: The check against the reference table, or None without one.
    """

    table: pd.DataFrame
    files: dict[str, bytes]
    regression: RegressionResult | None


def _plot_range(window: StatsWindow) -> tuple[float, float]:
    """The first JOINT_PLOT_LENGTH_S seconds of the statistics window (as the paper shows)."""
    return (window.start_s, min(window.end_s, window.start_s + JOINT_PLOT_LENGTH_S))


def build_report(
    run: RunData,
    baseline: RunData,
    *,
    allow_fallen: bool = False,
    window_start_s: float | None = None,
    window_end_s: float | None = None,
    limits: Mapping[str, tuple[float, float]] | None = None,
    reference: pd.DataFrame | None = None,
    rtol: float = 0.05,
    strict: bool = False,
) -> BuiltReport:
    """The actuator requirements of ``run`` against ``baseline``, and every report file.

    Args:
        run: The running run.
        baseline: The walking baseline.
        allow_fallen: Report a fallen run (its rows labelled as such) instead of refusing it.
        window_start_s: Start of the run's statistics window in [s]; with
            ``window_end_s`` None, the detected steady window is used when both are None.
        window_end_s: End of the run's statistics window in [s] (None: the run's end).
        limits: Joint name → (velocity [rad/s], torque [N·m]) limits for the
            torque-speed figure; None or empty: none drawn.
        reference: A stored requirements table to check the new one against, or None.
        rtol: Relative tolerance of that check.
        strict: Make rows the reference lacks fail that check (else they are listed as new).

    Raises:
        ReportError: The runs are incompatible, refused (a fall) or too short.
    """
    check_inputs(run, baseline, allow_fallen=allow_fallen)
    override = None
    if window_start_s is not None or window_end_s is not None:
        override = (window_start_s or 0.0, window_end_s if window_end_s is not None else math.inf)
    window_run = steady_state_window(run, override)
    window_base = steady_state_window(baseline)
    table = requirements_table(run, baseline, window_run, window_base, allow_fallen=allow_fallen)
    plot_range = _plot_range(window_run)
    files = {
        "requirements.csv": csv_bytes(table, REQUIREMENTS_FLOAT_FORMAT),
        "report.md": report_markdown(table, run, baseline, window_run, window_base).encode(),
        "speed.png": png_bytes(speed_figure(run, window_run)),
        "joint_speed.png": png_bytes(joint_figure(run, "speed", plot_range)),
        "joint_torque.png": png_bytes(joint_figure(run, "torque", plot_range)),
        "joint_power.png": png_bytes(joint_figure(run, "power", plot_range)),
        "torque_speed.png": png_bytes(torque_speed_figure(run, limits or {}, window_run)),
    }
    regression = (
        compare_to_reference(table, reference, rtol, strict=strict)
        if reference is not None
        else None
    )
    return BuiltReport(table, files, regression)


def figure8_png(logs: Mapping[str, pd.DataFrame]) -> bytes:
    """The Figure 8 analog (height and leg length, with and without Fig. 9) as PNG bytes.

    Args:
        logs: Label → log table of each hopping run.
    """
    return png_bytes(landing_figure(logs))
