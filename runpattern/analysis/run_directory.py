"""Reading a run directory from disk: its log, its summary, the actuator limits it names.

A run directory written by ``runpattern simulate`` holds ``log.csv`` and
``summary.json``; this module reads them into :class:`~.run_data.RunData` (which
validates them) and finds the velocity and torque limits of the robot's
actuators for the report's torque-speed figure.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from ..errors import ReportError
from .run_data import RunData

__all__ = ["LOG_FILE", "SUMMARY_FILE", "actuator_limits", "read_log", "read_run"]

#: The log table of a run directory.
LOG_FILE = "log.csv"
#: The summary document of a run directory.
SUMMARY_FILE = "summary.json"


def read_run(run_dir: Path, name: str) -> RunData:
    """Read a run directory (log.csv + summary.json) into validated run data.

    Args:
        run_dir: The run directory.
        name: What the run is to the caller (``run``, ``baseline``), used in messages.

    Raises:
        ReportError: A file is missing, the summary is not valid JSON, or the
            contents fail :meth:`RunData.from_frames`'s checks.
    """
    log_path, summary_path = run_dir / LOG_FILE, run_dir / SUMMARY_FILE
    for path in (log_path, summary_path):
        if not path.is_file():
            raise ReportError(f"{name}: {path} not found (is {run_dir} a run directory?)")
    try:
        summary = json.loads(summary_path.read_text())
    except json.JSONDecodeError as error:
        raise ReportError(f"{name}: {summary_path} is not valid JSON ({error.msg})") from None
    return RunData.from_frames(pd.read_csv(log_path), summary, name=name)


def read_log(run_dir: Path) -> pd.DataFrame:
    """The log table of a run directory, unvalidated (Figure 8 needs only a few columns).

    Raises:
        ReportError: The directory has no log.
    """
    path = run_dir / LOG_FILE
    if not path.is_file():
        raise ReportError(f"{path} not found")
    return pd.read_csv(path)


def actuator_limits(run: RunData, actuators: Path | None) -> dict[str, tuple[float, float]]:
    """Velocity [rad/s] and torque [N·m] limits per joint from actuators.yaml.

    Args:
        run: The run; its summary may name the robot's actuators.yaml.
        actuators: An actuators.yaml to use instead, or None.

    Returns:
        Joint name → (velocity limit, torque limit); empty if no table is known.

    Raises:
        RobotDescriptionError: The table is missing or malformed.
    """
    from ..robot.actuators import load_actuator_table

    path = actuators
    if path is None and run.summary.get("actuators"):
        path = Path(str(run.summary["actuators"]))
    if path is None:
        return {}
    table = load_actuator_table(path, [joint.name for joint in run.joints])
    return {a.joint_name: (a.velocity_limit_rad_s, a.torque_limit_Nm) for a in table.actuators}
