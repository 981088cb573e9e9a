"""Analysis of simulated runs: validated run data, statistics window, per-joint metrics.

Reads run directories (:mod:`.run_directory`); never imports pybullet.
"""

from .metrics import METRIC_QUANTITIES, QUANTITY_UNITS, JointMetrics, joint_metrics, metrics_frame
from .run_data import JointInfo, RunData
from .run_directory import actuator_limits, read_log, read_run
from .window import StatsWindow, steady_state_window, step_onset_times_s

__all__ = [
    "METRIC_QUANTITIES",
    "QUANTITY_UNITS",
    "JointInfo",
    "JointMetrics",
    "RunData",
    "StatsWindow",
    "actuator_limits",
    "joint_metrics",
    "metrics_frame",
    "read_log",
    "read_run",
    "steady_state_window",
    "step_onset_times_s",
]
