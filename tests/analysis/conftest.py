"""A hand-built running log with contact forces: touchdowns, flights and joint peaks known."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd
import pytest

from runpattern.analysis import RunData

DT_S = 1e-3
STEP_S = 0.3  # one step: 0.18 s stance, then 0.12 s flight
STANCE_S = 0.18
STRIDE_S = 2 * STEP_S
FIRST_TOUCHDOWN_S = 0.05  # the right foot; the left lands one step later
STANCE_FORCE_N = 1500.0
SPEED_M_S = 3.0
ROLES = ("hip_pitch", "knee", "ankle_pitch", "elbow")

#: (time [s] → speed [m/s], time [s] → torque amplitude scale [-]) of a run.
Shape = Callable[[np.ndarray], np.ndarray]


def running_log(
    *,
    duration_s: float = 9.0,
    speed: Shape | None = None,
    amplitude: Shape | None = None,
    bounce: bool = False,
    extra: Callable[[np.ndarray], dict[str, np.ndarray]] | None = None,
    target_reached_time_s: float = 0.5,
) -> RunData:
    """A running log: feet alternate every STEP_S, every joint's torque peaks once per stride.

    Joint k has dq = (k+1)·amplitude(t)·sin(2πt/STRIDE_S) rad/s and tau = 100× that
    in N·m. With ``bounce`` every landing touches for 3 ms, lifts for 14 ms, then stays.
    """
    time_s = np.arange(round(duration_s / DT_S)) * DT_S
    speed_m_s = speed(time_s) if speed is not None else np.full_like(time_s, SPEED_M_S)
    scale = amplitude(time_s) if amplitude is not None else np.ones_like(time_s)
    columns: dict[str, Any] = {"t": time_s, "base_vx": speed_m_s, "base_vx_ref": speed_m_s}
    index = np.arange(len(time_s))  # samples, exact integer arithmetic below
    step, stance, first = (round(value / DT_S) for value in (STEP_S, STANCE_S, FIRST_TOUCHDOWN_S))
    for offset, side in ((0, "right"), (step, "left")):
        in_stride = np.mod(index - first - offset, 2 * step)
        down = (in_stride < stance) & (index >= first + offset)
        if bounce:
            down &= ~((in_stride >= 3) & (in_stride < 17))  # touch 3 ms, lift 14 ms
        columns[f"fz_{side}"] = np.where(down, STANCE_FORCE_N, 0.0)
    in_step = np.mod(index - first, 2 * step)
    columns["phase"] = np.select(
        [in_step < stance, (in_step >= step) & (in_step < step + stance)],
        ["right_support", "left_support"],
        "flight",
    )
    columns["target_speed"] = np.full_like(time_s, SPEED_M_S)
    joint_roles = {}
    wave = np.sin(2 * np.pi * time_s / STRIDE_S)
    for k, role in enumerate(ROLES):
        for prefix, side in (("l_", "left"), ("r_", "right")):
            joint = f"{prefix}{role}"
            joint_roles[joint] = {"role": role, "side": side}
            dq = (k + 1) * scale * wave
            tau = 100.0 * dq
            columns |= {
                f"q_{joint}": np.cumsum(dq) * DT_S,
                f"dq_{joint}": dq,
                f"tau_{joint}": tau,
                f"power_{joint}": tau * dq,
            }
    if extra is not None:
        columns |= extra(time_s)
    summary = {
        "gait": "run",
        "fell": False,
        "fall_time_s": None,
        "robot": "synthetic",
        "robot_mass_kg": 100.0,
        "controller": "stabilised",
        "spec": "configs/synthetic_run.yaml",
        "dt_s": DT_S,
        "mean_speed_m_s": SPEED_M_S,
        "planned_speed_m_s": SPEED_M_S,
        "target_reached_time_s": target_reached_time_s,
        "joint_roles": joint_roles,
    }
    return RunData.from_frames(pd.DataFrame(columns), summary, name="run")


class RunningLogBuilder:
    """:func:`running_log` with its timing constants, for tests to compute expectations from."""

    step_s = STEP_S
    stance_s = STANCE_S
    stride_s = STRIDE_S
    first_touchdown_s = FIRST_TOUCHDOWN_S
    speed_m_s = SPEED_M_S

    def __call__(self, **kwargs: Any) -> RunData:
        return running_log(**kwargs)


@pytest.fixture
def make_running_log() -> RunningLogBuilder:
    """The hand-built running-log builder :func:`running_log` and its constants."""
    return RunningLogBuilder()
