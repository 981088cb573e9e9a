"""The report's figures as matplotlib Figure objects (the paper's Figures 10, 12–14, and more).

Figures are built on the Agg canvas without pyplot, so nothing is ever shown
and no global figure state is kept; the command layer saves them. As in the
paper, joint plots draw the right leg with a thin line and the left leg with a
bold one, mark every phase transition with a vertical dotted line and show the
running phase at the top of the crotch graph: a dotted bar for flight, a thin
bar for right support, a bold bar for left support.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from matplotlib.transforms import blended_transform_factory
from numpy.typing import NDArray

from ..analysis.run_data import PHASE_LABELS, JointInfo, RunData
from ..analysis.window import StatsWindow
from ..errors import ReportError
from ..side import Side
from .paper import PAPER_ROLES
from .requirements import role_label, role_order

__all__ = [
    "JOINT_QUANTITIES",
    "joint_figure",
    "landing_figure",
    "speed_figure",
    "torque_speed_figure",
]

JOINT_QUANTITIES = {
    "speed": ("dq_", "speed", "rad/s", "Joint speed"),
    "torque": ("tau_", "torque", "N·m", "Joint torque"),
    "power": ("power_", "power", "W", "Joint power"),
}
"""quantity → (log column prefix, axis word, unit, title) for :func:`joint_figure`."""

RIGHT_LINE_WIDTH = 0.8
"""Line width of right-leg data (the paper's thin line), in [pt]."""

LEFT_LINE_WIDTH = 2.2
"""Line width of left-leg data (the paper's bold line), in [pt]."""

PHASE_BAR_HEIGHT = 0.93
"""Height of the phase bar in the crotch axes, as a fraction of the axes height."""

HEADROOM_FRACTION = 0.2
"""Space added above the data of the crotch axes for the phase bar, as a fraction of its range."""

_PHASE_STYLES = {
    "flight": (":", 1.2),
    "right_support": ("-", RIGHT_LINE_WIDTH),
    "left_support": ("-", LEFT_LINE_WIDTH),
    "double_support": ("-.", 1.2),
}
_MAX_COLUMNS = 3
_PERCENT = 100.0


def _new_figure(width_in: float, height_in: float) -> Figure:
    """A figure on the Agg canvas (never shown)."""
    figure = Figure(figsize=(width_in, height_in), layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def speed_figure(run: RunData, window: StatsWindow | None = None) -> Figure:
    """Figure 10: planned and measured forward speed against time.

    Args:
        run: The run.
        window: Statistics window to shade, if any.

    Returns:
        One axes with the lines ``planned`` (``base_vx_ref``) and ``measured`` (``base_vx``).
    """
    figure = _new_figure(7.0, 3.5)
    axes = figure.add_subplot()
    time_s = run.time_s
    axes.plot(time_s, run.log["base_vx_ref"].to_numpy(dtype=float), "--", label="planned")
    axes.plot(time_s, run.log["base_vx"].to_numpy(dtype=float), "-", label="measured")
    if window is not None:
        axes.axvspan(window.start_s, window.end_s, alpha=0.15, label="statistics window")
    axes.set_xlabel("time [s]")
    axes.set_ylabel("forward speed [m/s]")
    axes.set_title(f"Running speed ({run.summary['robot']}, {run.summary['controller']})")
    axes.legend(loc="lower right")
    return figure


def joint_figure(
    run: RunData, quantity: str, time_range_s: tuple[float, float] | None = None
) -> Figure:
    """Figures 12–14: speed, torque or power of crotch, knee and ankle pitch against time.

    Args:
        run: The run.
        quantity: ``speed``, ``torque`` or ``power``.
        time_range_s: (start, end) in [s] to plot, end excluded; the whole log when None.

    Returns:
        Three stacked axes (crotch, knee, ankle pitch), each with the lines
        ``right`` (thin) and ``left`` (bold); the crotch axes also carries the
        phase bar, labelled by phase in its legend.

    Raises:
        ReportError: Unknown quantity, or the run lacks a left or right joint of
            one of the three roles.
    """
    if quantity not in JOINT_QUANTITIES:
        raise ReportError(
            f"joint figure quantity = {quantity!r}; valid choices: {', '.join(JOINT_QUANTITIES)}"
        )
    prefix, word, unit, title = JOINT_QUANTITIES[quantity]
    shown = _time_mask(run.time_s, time_range_s)
    figure = _new_figure(7.0, 8.0)
    all_axes = figure.subplots(len(PAPER_ROLES), 1, sharex=True)
    for axes, role in zip(all_axes, PAPER_ROLES, strict=True):
        for side, width in (
            (Side.RIGHT.value, RIGHT_LINE_WIDTH),
            (Side.LEFT.value, LEFT_LINE_WIDTH),
        ):
            joint = _required_joint(run, role, side)
            values = run.column(prefix, joint)[shown]
            axes.plot(run.time_s[shown], values, "k-", linewidth=width, label=side)
        axes.set_ylabel(f"{_display(role)} {word} [{unit}]")
        _mark_transitions(axes, run, shown)
    _phase_bar(all_axes[0], run, shown)
    all_axes[-1].set_xlabel("time [s]")
    figure.suptitle(f"{title} ({run.summary['robot']}, {run.summary['controller']})")
    return figure


def torque_speed_figure(
    run: RunData,
    limits: Mapping[str, tuple[float, float]],
    window: StatsWindow | None = None,
) -> Figure:
    """Each joint's operating points in the torque–speed plane, with its limit box.

    Args:
        run: The run.
        limits: joint name → (velocity limit in [rad/s], torque limit in [N·m]);
            joints without an entry are drawn without a box.
        window: Only the samples of this window when given, else the whole log.

    Returns:
        One axes per joint role (in the requirements table's role order), lines
        ``right`` / ``left`` / ``center`` of operating points, one rectangle per
        distinct limit; the title gives the share of points outside the box.

    Raises:
        ReportError: A limit names an unknown joint or is not positive.
    """
    _check_limits(run, limits)
    roles = role_order([joint.role for joint in run.joints])
    shown = window.mask(run.time_s) if window is not None else np.ones(len(run.log), bool)
    columns = min(_MAX_COLUMNS, len(roles))
    rows = math.ceil(len(roles) / columns)
    figure = _new_figure(4.0 * columns, 3.2 * rows)
    grid = figure.subplots(rows, columns, squeeze=False).ravel()
    for axes, role in zip(grid, roles, strict=False):
        joints = [joint for joint in run.joints if joint.role == role]
        _operating_points(axes, run, joints, limits, shown)
        axes.set_title(_outside_title(run, role, joints, limits, shown))
    for axes in grid[len(roles) :]:
        figure.delaxes(axes)
    figure.suptitle(f"Torque–speed operating points ({run.summary['robot']})")
    return figure


def _display(role: str) -> str:
    """A role as printed on a figure, e.g. ``crotch``, ``ankle pitch``."""
    return role_label(role).replace("_", " ")


def _time_mask(time_s: NDArray[np.float64], time_range_s: tuple[float, float] | None) -> NDArray:
    """Samples inside the plotted time range (all when None)."""
    if time_range_s is None:
        return np.ones(time_s.shape, dtype=bool)
    start_s, end_s = time_range_s
    shown = (time_s >= start_s) & (time_s < end_s)
    if np.count_nonzero(shown) < 2:
        raise ReportError(f"time range {time_range_s} s holds fewer than 2 log samples")
    return shown


def _required_joint(run: RunData, role: str, side: str) -> JointInfo:
    """The joint of this role and side; refuse a run that has none."""
    joint = run.joint(role, side)
    if joint is None:
        roles = sorted({f"{j.side} {j.role}" for j in run.joints})
        raise ReportError(
            f"{run.name}: no {side} joint with role {role} in joint_roles; "
            f"it has {', '.join(roles)}"
        )
    return joint


def _phase_runs(run: RunData, shown: NDArray) -> list[tuple[str, float, float]]:
    """Contiguous phase intervals (label, start in [s], end in [s]) among the shown samples."""
    time_s = run.time_s[shown]
    phase = run.log["phase"].astype(str).to_numpy()[shown]
    starts = np.flatnonzero(np.concatenate(([True], phase[1:] != phase[:-1])))
    ends = np.append(starts[1:], len(phase) - 1)
    pairs = zip(starts, ends, strict=True)
    return [(str(phase[i]), float(time_s[i]), float(time_s[j])) for i, j in pairs]


def _mark_transitions(axes: Axes, run: RunData, shown: NDArray) -> None:
    """Vertical dotted lines at every phase transition (the paper's phase timing marks)."""
    transitions_s = [start_s for _, start_s, _ in _phase_runs(run, shown)[1:]]
    transform = blended_transform_factory(axes.transData, axes.transAxes)
    axes.vlines(transitions_s, 0.0, 1.0, transform=transform, colors="0.5", linestyles=":", lw=0.6)


def _phase_bar(axes: Axes, run: RunData, shown: NDArray) -> None:
    """The phase bar at the top of the crotch axes, one labelled collection per phase."""
    low, high = axes.get_ylim()
    axes.set_ylim(low, high + HEADROOM_FRACTION * (high - low))
    transform = blended_transform_factory(axes.transData, axes.transAxes)
    intervals = _phase_runs(run, shown)
    for label in PHASE_LABELS:
        segments = [
            [(start_s, PHASE_BAR_HEIGHT), (end_s, PHASE_BAR_HEIGHT)]
            for name, start_s, end_s in intervals
            if name == label
        ]
        if not segments:
            continue
        style, width = _PHASE_STYLES[label]
        bar = LineCollection(
            segments, colors="k", linestyles=style, linewidths=width, transform=transform
        )
        bar.set_label(label.replace("_", " "))
        axes.add_collection(bar, autolim=False)
    axes.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=6, frameon=False)


def _check_limits(run: RunData, limits: Mapping[str, tuple[float, float]]) -> None:
    """Refuse limits of unknown joints and non-positive limits."""
    names = [joint.name for joint in run.joints]
    unknown = sorted(set(limits) - set(names))
    if unknown:
        raise ReportError(
            f"actuator limits name unknown joint(s) {', '.join(unknown)}; "
            f"valid choices: {', '.join(names)}"
        )
    for name, (speed_rad_s, torque_Nm) in limits.items():
        if not (speed_rad_s > 0.0 and torque_Nm > 0.0):
            raise ReportError(
                f"actuator limits of {name} = ({speed_rad_s}, {torque_Nm}); "
                "velocity [rad/s] and torque [N·m] limits must be positive"
            )


def _operating_points(
    axes: Axes,
    run: RunData,
    joints: list[JointInfo],
    limits: Mapping[str, tuple[float, float]],
    shown: NDArray,
) -> None:
    """Scatter (speed, torque) of each joint of a role and draw its distinct limit boxes."""
    for joint in joints:
        speed_rad_s = run.column("dq_", joint)[shown]
        torque_Nm = run.column("tau_", joint)[shown]
        axes.plot(speed_rad_s, torque_Nm, ".", markersize=1.5, alpha=0.5, label=joint.side)
    boxes = list(dict.fromkeys(limits[joint.name] for joint in joints if joint.name in limits))
    for speed_rad_s, torque_Nm in boxes:
        corner = (-speed_rad_s, -torque_Nm)
        box = Rectangle(corner, 2 * speed_rad_s, 2 * torque_Nm, fill=False, ec="r", label="limit")
        axes.add_patch(box)
    axes.autoscale_view()
    axes.grid(True, linewidth=0.3)
    axes.set_xlabel("speed [rad/s]")
    axes.set_ylabel("torque [N·m]")
    axes.legend(loc="upper right", markerscale=6, fontsize="small")


def _outside_title(
    run: RunData,
    role: str,
    joints: list[JointInfo],
    limits: Mapping[str, tuple[float, float]],
    shown: NDArray,
) -> str:
    """Role name and the share of operating points outside their joint's box."""
    limited = [joint for joint in joints if joint.name in limits]
    if not limited:
        return f"{_display(role)} (no limit given)"
    outside = total = 0
    for joint in limited:
        speed_limit_rad_s, torque_limit_Nm = limits[joint.name]
        speed_rad_s = np.abs(run.column("dq_", joint)[shown])
        torque_Nm = np.abs(run.column("tau_", joint)[shown])
        outside += int(
            np.count_nonzero((speed_rad_s > speed_limit_rad_s) | (torque_Nm > torque_limit_Nm))
        )
        total += speed_rad_s.size
    return f"{_display(role)}: {_PERCENT * outside / total:.1f} % outside the limits"


#: Time shown by the Figure 8 analog from the first flight on, in [s] (about three hops).
LANDING_FIGURE_SPAN_S = 1.2


def landing_figure(
    runs: Mapping[str, pd.DataFrame], span_s: float = LANDING_FIGURE_SPAN_S
) -> Figure:
    """Figure 8 analog: vertical height and leg length at zero speed, per run.

    One column per run (e.g. "with landing modification", "without"): the body
    height measured and planned on top, the leg lengths measured (bold left,
    thin right) and planned (dashed) below, from the first planned flight on.

    Args:
        runs: Label → log table with ``t``, ``base_z``, ``base_z_ref``, ``phase`` and
            ``leg_length_<side>[_ref]`` columns.
        span_s: Length shown in [s].

    Raises:
        ReportError: A log lacks a column or has no flight phase.
    """
    needed = ("t", "base_z", "base_z_ref", "phase", "leg_length_left", "leg_length_left_ref")
    figure = _new_figure(5.0 * len(runs), 6.0)
    grid = figure.subplots(2, len(runs), squeeze=False, sharey="row")
    for column, (label, log) in enumerate(runs.items()):
        missing = [name for name in needed if name not in log.columns]
        if missing:
            raise ReportError(f"{label}: log lacks {missing} (run runpattern simulate again)")
        flights = np.flatnonzero(log["phase"].to_numpy() == "flight")
        if flights.size == 0:
            raise ReportError(f"{label}: no planned flight phase in the log")
        t = log["t"].to_numpy(dtype=float)
        shown = (t >= t[flights[0]] - 0.1) & (t <= t[flights[0]] + span_s)
        top, bottom = grid[0, column], grid[1, column]
        top.plot(t[shown], log["base_z"].to_numpy(float)[shown], "k", lw=1.6, label="measured")
        top.plot(t[shown], log["base_z_ref"].to_numpy(float)[shown], "k--", lw=1.0, label="planned")
        top.set_title(label)
        top.set_ylabel("vertical height [m]")
        for side, width in (
            (Side.LEFT.value, LEFT_LINE_WIDTH),
            (Side.RIGHT.value, RIGHT_LINE_WIDTH),
        ):
            measured = log[f"leg_length_{side}"].to_numpy(float)[shown]
            planned = log[f"leg_length_{side}_ref"].to_numpy(float)[shown]
            bottom.plot(t[shown], measured, "k", lw=width, label=f"{side} measured")
            bottom.plot(t[shown], planned, "--", color="grey", lw=width, label=f"{side} planned")
        bottom.set_ylabel("leg length [m]")
        bottom.set_xlabel("time [s]")
        for axes in (top, bottom):
            on_ground = log["contact_left"].to_numpy(bool) | log["contact_right"].to_numpy(bool)
            axes.fill_between(
                t[shown],
                0,
                1,
                where=~on_ground[shown],
                transform=axes.get_xaxis_transform(),
                color="#c9e4f5",
                alpha=0.5,
                lw=0,
            )
        top.legend(loc="upper right", fontsize="small")
        bottom.legend(loc="lower right", fontsize="small")
    return figure
