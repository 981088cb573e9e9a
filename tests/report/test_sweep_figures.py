"""The sweep's envelope table and figures, on a synthetic tidy table with known answers."""

import math

import numpy as np
import pandas as pd
import pytest

from runpattern.report.sweep import (
    ENVELOPE_COLUMNS,
    envelope_figure,
    envelope_table,
    peak_figure,
    speed_figure,
    sweep_files,
)

SPEEDS = (1.0, 2.0, 3.0)
KEYS = ("gait.speed", "sim.torque_limits")
ROLES = {"hip_pitch": "crotch", "knee": "knee"}
QUANTITIES = {
    "peak_abs_speed_rad_s": "rad/s",
    "peak_abs_torque_Nm": "N·m",
    "peak_abs_power_W": "W",
}
#: Knee and crotch velocity [rad/s] and torque [N·m] limits.
LIMITS = {
    "l_knee": (5.0, 320.0),
    "r_knee": (5.0, 320.0),
    "l_hip_pitch": (5.0, 300.0),
    "r_hip_pitch": (5.0, 300.0),
}


def _value(role: str, side: str, quantity: str, speed: float, limited: bool) -> float:
    """value = 100·speed (+10 on the knee, +1 on the left side, ×0.5 with limits)."""
    base = 100.0 * speed + (10.0 if role == "knee" else 0.0) + (1.0 if side == "left" else 0.0)
    scale = {"peak_abs_speed_rad_s": 0.01, "peak_abs_torque_Nm": 1.0, "peak_abs_power_W": 10.0}
    return base * scale[quantity] * (0.5 if limited else 1.0)


def _table(fall_at: float | None = 3.0) -> pd.DataFrame:
    """Two series (torque limits off/on) over three speeds; the limited one falls at ``fall_at``."""
    rows = []
    for limited in (False, True):
        for speed in SPEEDS:
            fell = limited and fall_at is not None and speed >= fall_at
            case = f"gait.speed={speed},sim.torque_limits={str(limited).lower()}"
            head = {
                "case": case,
                "gait.speed": speed,
                "sim.torque_limits": limited,
                "commanded_speed_m_s": speed,
                "achieved_speed_m_s": 0.9 * speed,
                "fell": fell,
                "fall_time_s": 1.5 if fell else math.nan,
                "fall_reason": "tilt" if fell else None,
                "steps_after_target": 10,
                "error": "",
            }
            for role, label in ROLES.items():
                for side in ("left", "right", "max"):
                    joint = f"l_{role}|r_{role}" if side == "max" else f"{side[0]}_{role}"
                    for quantity, unit in QUANTITIES.items():
                        value_side = "left" if side == "max" else side
                        value = _value(role, value_side, quantity, speed, limited)
                        rows.append(
                            head
                            | {
                                "joint": joint,
                                "role": label,
                                "side": side,
                                "quantity": quantity,
                                "unit": unit,
                                "value": value * (3.0 if fell else 1.0),  # the fall's impact
                                "from_fallen_run": fell,
                                "mode": "stabilised",
                            }
                        )
    return pd.DataFrame(rows)


def _crosses(axes) -> list:  # type: ignore[no-untyped-def]
    """The fall markers drawn (the legend's empty entry left out)."""
    return [line for line in axes.get_lines() if line.get_marker() == "x" and len(line.get_xdata())]


def test_envelope_is_the_maximum_over_the_cases_that_ran() -> None:
    table = _table()
    envelope = envelope_table(table)
    assert tuple(envelope.columns) == ENVELOPE_COLUMNS
    knee = envelope[(envelope["role"] == "knee") & (envelope["side"] == "max")]
    torque = knee[knee["quantity"] == "peak_abs_torque_Nm"].iloc[0]
    # The fallen 3 m/s limited case (3×) is left out; the largest is unlimited 3 m/s.
    assert torque["value"] == pytest.approx(_value("knee", "left", "peak_abs_torque_Nm", 3, False))
    assert torque["case"] == "gait.speed=3.0,sim.torque_limits=false"
    assert torque["cases"] == 5  # six cases, one fell
    assert len(envelope) == len(ROLES) * 3 * len(QUANTITIES)


def test_envelope_of_a_table_without_runs_is_empty() -> None:
    table = _table().assign(fell=True)
    assert envelope_table(table).empty


def test_peak_figure_draws_each_case_the_fall_and_the_limit() -> None:
    figure = peak_figure(_table(), KEYS, "peak_abs_torque_Nm", LIMITS)
    axes = {ax.get_title(): ax for ax in figure.axes}
    assert set(axes) == {"crotch", "knee"}
    knee = axes["knee"]
    lines = {line.get_label(): line for line in knee.get_lines()}
    off = lines["sim.torque_limits=False"]
    np.testing.assert_allclose(off.get_xdata(), SPEEDS)
    expected = [_value("knee", "left", "peak_abs_torque_Nm", s, False) for s in SPEEDS]
    np.testing.assert_allclose(off.get_ydata(), expected)
    achieved = lines["sim.torque_limits=False, at achieved speed"]
    np.testing.assert_allclose(achieved.get_xdata(), [0.9 * s for s in SPEEDS])
    limit = lines["drive limit"]
    np.testing.assert_allclose(limit.get_ydata(), [320.0, 320.0])
    crosses = [
        line for line in knee.get_lines() if line.get_marker() == "x" and len(line.get_xdata())
    ]
    assert [float(line.get_xdata()[0]) for line in crosses] == [3.0]  # the limited 3 m/s fell


def test_power_limit_is_the_drive_corner() -> None:
    figure = peak_figure(_table(), KEYS, "peak_abs_power_W", LIMITS)
    crotch = next(ax for ax in figure.axes if ax.get_title() == "crotch")
    limit = next(line for line in crotch.get_lines() if line.get_label() == "drive limit")
    assert limit.get_ydata()[0] == pytest.approx(5.0 * 300.0)


def test_a_fallen_case_without_numbers_is_marked_on_the_axis() -> None:
    table = _table()
    fallen = table["fell"].astype(bool)
    table.loc[fallen, "value"] = math.nan
    figure = peak_figure(table, KEYS, "peak_abs_speed_rad_s", {})
    knee = next(ax for ax in figure.axes if ax.get_title() == "knee")
    crosses = [
        line for line in knee.get_lines() if line.get_marker() == "x" and len(line.get_xdata())
    ]
    assert [(float(c.get_xdata()[0]), float(c.get_ydata()[0])) for c in crosses] == [(3.0, 0.0)]
    assert not [line for line in knee.get_lines() if line.get_label() == "drive limit"]


def test_speed_and_envelope_figures_and_files() -> None:
    table = _table()
    speed = speed_figure(table, KEYS)
    lines = {line.get_label(): line for line in speed.axes[0].get_lines()}
    np.testing.assert_allclose(lines["sim.torque_limits=True"].get_ydata(), [0.9, 1.8, 2.7])
    envelope = envelope_figure(table, KEYS, LIMITS)
    knee = next(ax for ax in envelope.axes if ax.get_title() == "knee")
    star = next(line for line in knee.get_lines() if line.get_label() == "envelope")
    assert float(star.get_xdata()[0]) == pytest.approx(
        _value("knee", "left", "peak_abs_speed_rad_s", 3, False)
    )
    assert [patch.get_height() for patch in knee.patches] == [320.0]
    files = sweep_files(table, KEYS, LIMITS)
    assert sorted(files) == sorted(
        [
            "sweep.csv",
            "requirements.csv",
            "speed.png",
            "peak_speed.png",
            "peak_torque.png",
            "peak_power.png",
            "torque_speed.png",
        ]
    )
    assert all(content for content in files.values())
    assert files == sweep_files(table, KEYS, LIMITS)  # deterministic bytes
