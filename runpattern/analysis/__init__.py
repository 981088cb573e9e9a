"""Analysis of simulated runs: validated run data, statistics window, per-joint metrics.

Reads run directories (:mod:`.run_directory`); never imports pybullet.
"""

from .contact import CONTACT_FORCE_THRESHOLD_N, airborne, touchdown_times_s
from .metrics import (
    GEAR_QUANTITIES,
    METRIC_QUANTITIES,
    OPTIONAL_QUANTITIES,
    QUANTITY_UNITS,
    STOP_QUANTITIES,
    HalvesAgreement,
    JointMetrics,
    halves_agreement,
    joint_metrics,
    metrics_frame,
    quantity_floor,
)
from .periodicity import StrideTable, step_onset_times_s, stride_table
from .run_data import JointInfo, RunData
from .run_directory import actuator_limits, read_log, read_run
from .stops import STOP_TORQUE_THRESHOLD_NM, StopContact, stop_contacts
from .window import StatsWindow, steady_state_window, window_halves

__all__ = [
    "CONTACT_FORCE_THRESHOLD_N",
    "GEAR_QUANTITIES",
    "METRIC_QUANTITIES",
    "OPTIONAL_QUANTITIES",
    "QUANTITY_UNITS",
    "STOP_QUANTITIES",
    "STOP_TORQUE_THRESHOLD_NM",
    "HalvesAgreement",
    "JointInfo",
    "JointMetrics",
    "RunData",
    "StatsWindow",
    "StopContact",
    "StrideTable",
    "actuator_limits",
    "airborne",
    "halves_agreement",
    "joint_metrics",
    "metrics_frame",
    "quantity_floor",
    "read_log",
    "read_run",
    "steady_state_window",
    "step_onset_times_s",
    "stop_contacts",
    "stride_table",
    "touchdown_times_s",
    "window_halves",
]
