"""Figures of a pattern (analogs of the paper's Figures 3, 5 and 7).

Returns matplotlib Figures built on the Agg canvas; saving them is the caller's job.
"""

from __future__ import annotations

import itertools

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from .trajectory import Pattern, Phase

__all__ = ["pattern_figure", "walking_figure"]

#: Length of the detail window of the vertical and horizontal plots, in [s].
DETAIL_WINDOW_S = 1.2
PHASE_COLOURS = {
    Phase.DOUBLE_SUPPORT: "#dddddd",
    Phase.RIGHT_SUPPORT: "#fde0c5",
    Phase.LEFT_SUPPORT: "#c9e4f5",
}


def _shade_phases(ax: Axes, pattern: Pattern, window: slice) -> None:
    t = pattern.time_s[window]
    phase = pattern.phase[window]
    edges = np.flatnonzero(np.diff(phase)) + 1
    bounds = np.concatenate([[0], edges, [len(t) - 1]])
    for lo, hi in itertools.pairwise(bounds):
        colour = PHASE_COLOURS.get(Phase(int(phase[lo])))
        if colour is not None:
            ax.axvspan(t[lo], t[hi], color=colour, lw=0)


def _detail_window(pattern: Pattern) -> slice:
    """The last DETAIL_WINDOW_S seconds: steady running at the target speed."""
    n = round(DETAIL_WINDOW_S / pattern.dt_s)
    return slice(max(0, pattern.n_samples - n), pattern.n_samples)


def pattern_figure(pattern: Pattern, gravity_m_s2: float, title: str = "") -> Figure:
    """Four panels of a pattern, analogs of the paper's Figures 3, 5 and 7.

    Heights and leg lengths (Fig. 5), ground force (Fig. 3), forward speed over
    the whole pattern, and the mass relative to the stance foot (Fig. 7), the
    detail panels over the last DETAIL_WINDOW_S seconds.

    Args:
        pattern: The pattern to draw.
        gravity_m_s2: g in [m/s²], for F_z / m·g.
        title: Figure title.
    """
    fig = Figure(figsize=(10, 9), constrained_layout=True)
    ax_z, ax_f, ax_v, ax_x = fig.subplots(4, 1)
    w = _detail_window(pattern)
    t = pattern.time_s[w]
    z = pattern.mass_position_in_world[w, 2]
    for ax in (ax_z, ax_f, ax_x):
        _shade_phases(ax, pattern, w)
    ax_z.plot(t, z, "k", lw=2, label="mass height z")
    ax_z.plot(t, z - pattern.right_foot_position_in_world[w, 2], lw=1, label="right leg l_R")
    ax_z.plot(t, z - pattern.left_foot_position_in_world[w, 2], lw=1, label="left leg l_L")
    ax_z.set_ylabel("height, leg length [m]")
    ax_z.legend(loc="upper right", fontsize="small")
    ax_f.plot(t, pattern.ground_force_over_mg(gravity_m_s2)[w], "k")
    ax_f.set_ylabel("F_z / m g")
    ax_v.plot(pattern.time_s, pattern.mass_velocity_in_world[:, 0], "k", label="mass ẋ")
    ax_v.plot(pattern.time_s, pattern.target_speed_m_s, "--", label="desired ẋ_d (ramp)")
    ax_v.set_ylabel("forward speed [m/s]")
    ax_v.legend(loc="lower right", fontsize="small")
    stance = np.where(
        pattern.contact_left[w],
        pattern.left_foot_position_in_world[w, 0],
        pattern.right_foot_position_in_world[w, 0],
    )
    supported = pattern.contact_left[w] | pattern.contact_right[w]
    relative = np.where(supported, pattern.mass_position_in_world[w, 0] - stance, np.nan)
    ax_x.plot(t, relative, "k", label="x (mass − stance foot)")
    ax_x.plot(t, pattern.mass_position_in_world[w, 1], label="y (lateral sway)")
    ax_x.set_ylabel("horizontal [m]")
    ax_x.set_xlabel("time [s]")
    ax_x.legend(loc="upper right", fontsize="small")
    if title:
        fig.suptitle(title)
    return fig


#: Sole size drawn in the walking figure's top view, in [m] (the HRP1-class sole).
SOLE_SIZE_M = (0.24, 0.14)


def _footprints(position: np.ndarray, contact: np.ndarray) -> list[tuple[float, float]]:
    rises = np.flatnonzero(np.diff(contact.astype(int), prepend=0) == 1)
    return [(float(position[i, 0]), float(position[i, 1])) for i in rises]


def walking_figure(pattern: Pattern, title: str = "") -> Figure:
    """ZMP reference, CoM and footsteps of a walking pattern.

    Panels: x against time, y against time (ZMP reference, CoM, feet), and a top
    view with the footprints, the CoM path and the ZMP path.

    Args:
        pattern: A pattern with a ZMP reference.
        title: Figure title.
    """
    fig = Figure(figsize=(10, 10), constrained_layout=True)
    ax_x, ax_y, ax_top = fig.subplots(3, 1)
    t = pattern.time_s
    zmp = pattern.zmp_reference_in_world
    for axis, ax, name in ((0, ax_x, "x"), (1, ax_y, "y")):
        if zmp is not None:
            ax.plot(t, zmp[:, axis], "--", label=f"ZMP reference {name}")
        ax.plot(t, pattern.mass_position_in_world[:, axis], "k", lw=2, label=f"CoM {name}")
        ax.plot(t, pattern.left_foot_position_in_world[:, axis], lw=1, label=f"left foot {name}")
        ax.plot(t, pattern.right_foot_position_in_world[:, axis], lw=1, label=f"right foot {name}")
        ax.set_ylabel(f"{name} [m]")
        ax.legend(loc="best", fontsize="small")
    ax_y.set_xlabel("time [s]")
    length, width = SOLE_SIZE_M
    for position, contact, colour in (
        (pattern.left_foot_position_in_world, pattern.contact_left, "tab:blue"),
        (pattern.right_foot_position_in_world, pattern.contact_right, "tab:orange"),
    ):
        for x, y in _footprints(position, contact):
            ax_top.add_patch(
                Rectangle((x - length / 2, y - width / 2), length, width, fill=False, color=colour)
            )
    ax_top.plot(
        pattern.mass_position_in_world[:, 0], pattern.mass_position_in_world[:, 1], "k", label="CoM"
    )
    if zmp is not None:
        ax_top.plot(zmp[:, 0], zmp[:, 1], "--", label="ZMP reference")
    ax_top.set_aspect("equal", adjustable="box")
    ax_top.set_xlabel("x [m]")
    ax_top.set_ylabel("y [m]")
    ax_top.legend(loc="best", fontsize="small")
    if title:
        fig.suptitle(title)
    return fig
