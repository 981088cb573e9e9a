from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import LineCollection
from matplotlib.patches import Rectangle

from runpattern.analysis import RunData, steady_state_window
from runpattern.errors import ReportError
from runpattern.report import joint_figure, landing_figure, speed_figure, torque_speed_figure


def test_speed_figure(make_run):
    run = make_run()
    figure = speed_figure(run, steady_state_window(run))
    (axes,) = figure.axes
    assert [line.get_label() for line in axes.lines] == ["planned", "measured"]
    np.testing.assert_array_equal(axes.lines[1].get_ydata(), run.log["base_vx"])
    assert axes.get_xlabel() == "time [s]"
    assert axes.get_ylabel() == "forward speed [m/s]"
    legend = [text.get_text() for text in axes.get_legend().get_texts()]
    assert legend == ["planned", "measured", "statistics window"]


@pytest.mark.parametrize(
    ("quantity", "prefix", "unit"),
    [("speed", "dq_", "rad/s"), ("torque", "tau_", "N·m"), ("power", "power_", "W")],
)
def test_joint_figure_axes_and_lines(make_run, quantity, prefix, unit):
    run = make_run()
    figure = joint_figure(run, quantity, time_range_s=(0.5, 1.5))
    assert len(figure.axes) == 3
    names = ["crotch", "knee", "ankle pitch"]
    for axes, name in zip(figure.axes, names, strict=True):
        assert axes.get_ylabel() == f"{name} {quantity} [{unit}]"
        right, left = axes.lines
        assert (right.get_label(), left.get_label()) == ("right", "left")
        assert right.get_linewidth() < left.get_linewidth()  # thin right, bold left
    assert figure.axes[-1].get_xlabel() == "time [s]"
    shown = (run.time_s >= 0.5) & (run.time_s < 1.5)
    np.testing.assert_array_equal(
        figure.axes[1].lines[1].get_ydata(), run.log[f"{prefix}l_knee"][shown]
    )


def test_phase_bar_and_transitions(make_run):
    figure = joint_figure(make_run(), "torque", time_range_s=(0.5, 1.5))
    crotch = figure.axes[0]
    legend = [text.get_text() for text in crotch.get_legend().get_texts()]
    assert legend == ["right", "left", "flight", "right support", "left support"]
    bars = {c.get_label(): c for c in crotch.collections if c.get_label() in legend}
    # 0.5–1.5 s holds steps at 0.5, 0.75, 1.0, 1.25 s, each support then flight
    assert [len(bars[label].get_segments()) for label in legend[2:]] == [4, 2, 2]
    transitions = [c for c in figure.axes[2].collections if isinstance(c, LineCollection)]
    assert len(transitions) == 1 and len(transitions[0].get_segments()) == 7
    assert figure.axes[1].get_legend() is None


def test_walking_marks_double_support(make_run):
    figure = joint_figure(make_run(gait="walk"), "speed")
    legend = [text.get_text() for text in figure.axes[0].get_legend().get_texts()]
    assert "double support" in legend and "flight" not in legend


def test_joint_figure_refusals(make_run):
    run = make_run()
    with pytest.raises(ReportError, match="valid choices: speed, torque, power"):
        joint_figure(run, "current")
    roles = {k: v for k, v in run.summary["joint_roles"].items() if k != "l_knee"}
    no_knee = RunData.from_frames(run.log, {**run.summary, "joint_roles": roles})
    with pytest.raises(ReportError, match="no left joint with role knee"):
        joint_figure(no_knee, "speed")


def test_torque_speed_figure(make_run):
    run = make_run()
    limits = {"l_knee": (4.0, 1000.0), "r_knee": (4.0, 1000.0)}
    figure = torque_speed_figure(run, limits, steady_state_window(run))
    titles = [axes.get_title() for axes in figure.axes]
    assert len(figure.axes) == 6
    assert titles[0] == "crotch (no limit given)"
    knee = figure.axes[1]
    assert [line.get_label() for line in knee.lines] == ["left", "right"]
    assert (knee.get_xlabel(), knee.get_ylabel()) == ("speed [rad/s]", "torque [N·m]")
    (box,) = [patch for patch in knee.patches if isinstance(patch, Rectangle)]
    assert (box.get_x(), box.get_y(), box.get_width(), box.get_height()) == (
        -4.0,
        -1000.0,
        8.0,
        2000.0,
    )
    # left knee speed 4.8 cos: |cos| > 5/6 for a share 2·acos(5/6)/π of the time, the
    # right knee (peak 4.0) never exceeds; sampling moves the share by < 0.25 points
    expected_percent = 100 * (2 * math.acos(5 / 6) / math.pi) / 2
    measured_percent = float(titles[1].split(": ")[1].split(" %")[0])
    assert measured_percent == pytest.approx(expected_percent, abs=0.25)


def test_torque_speed_limit_refusals(make_run):
    run = make_run()
    with pytest.raises(ReportError, match=r"unknown joint.*valid choices"):
        torque_speed_figure(run, {"tail": (1.0, 1.0)})
    with pytest.raises(ReportError, match="must be positive"):
        torque_speed_figure(run, {"l_knee": (0.0, 1.0)})


def _hop_log(lift_m: float) -> pd.DataFrame:
    t = np.arange(0.0, 2.0, 0.001)
    phase = np.where((t % 0.3) < 0.18, "left_support", "flight")
    z = 0.75 + lift_m * np.sin(2 * np.pi * t / 0.3)
    on = phase != "flight"
    columns = {"t": t, "base_z": z, "base_z_ref": 0.75 + 0.0 * t, "phase": phase}
    columns |= {"contact_left": on, "contact_right": np.zeros_like(on)}
    for side in ("left", "right"):
        columns[f"leg_length_{side}"] = z - 0.05
        columns[f"leg_length_{side}_ref"] = 0.7 + 0.0 * t
    return pd.DataFrame(columns)


def test_landing_figure_has_one_column_per_run() -> None:
    figure = landing_figure({"with": _hop_log(0.02), "without": _hop_log(0.05)})
    axes = figure.axes
    assert len(axes) == 4
    assert [a.get_title() for a in axes[:2]] == ["with", "without"]
    assert axes[0].get_ylabel() == "vertical height [m]"
    assert axes[2].get_ylabel() == "leg length [m]"
    assert len(axes[0].get_lines()) == 2  # measured, planned
    assert len(axes[2].get_lines()) == 4  # two legs × measured, planned


def test_landing_figure_needs_the_leg_lengths() -> None:
    from runpattern.errors import ReportError

    with pytest.raises(ReportError, match="leg_length_left"):
        landing_figure({"x": _hop_log(0.02).drop(columns=["leg_length_left"])})


def test_figure8_png_is_the_landing_figure_rendered() -> None:
    from runpattern.outputs import png_bytes
    from runpattern.report import figure8_png

    logs = {"with": _hop_log(0.02), "without": _hop_log(0.05)}
    png = figure8_png(logs)
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    assert png == png_bytes(landing_figure(logs))  # same figure, same bytes
