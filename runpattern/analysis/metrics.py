"""Per-joint actuator metrics over a statistics window (the paper's Tables 2–4).

Table 2 reports, per joint, the peak of the absolute joint speed, torque and
power, and the average of the absolute power; Table 4 the peak power divided by
the body mass. The RMS torque is added because it, not the peak, sets a motor's
continuous (thermal) rating. Time averages are integrals over the window
divided by its length (left Riemann sum, exact for a uniformly sampled log and
correct for a non-uniform one).

When the log has them, the gearbox-side torque (``tau_gear_<joint>``, what the
gearbox carries: the motor-side torque minus the torque that accelerates the
reflected rotor inertia, so impacts show here) and the joint-stop torque
(``tau_stop_<joint>``, what the limit stop carries instead of the drive) add
their peak |torque| and RMS; in an older log without those columns they are
None.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from ..errors import ReportError
from .floors import POWER_FLOOR_W, SPEED_FLOOR_RAD_S, TORQUE_FLOOR_NM
from .periodicity import STEADY_ROLES
from .run_data import GEAR_TORQUE_PREFIX, STOP_TORQUE_PREFIX, JointInfo, RunData
from .window import StatsWindow, window_halves

__all__ = [
    "GEAR_QUANTITIES",
    "HALVES_PEAK_QUANTITIES",
    "HALVES_TOLERANCE",
    "MEAN_POWER",
    "METRIC_QUANTITIES",
    "OPTIONAL_QUANTITIES",
    "PEAK_GEAR_TORQUE",
    "PEAK_POWER",
    "PEAK_SPEED",
    "PEAK_STOP_TORQUE",
    "PEAK_TORQUE",
    "POWER_PER_KG",
    "QUANTITY_UNITS",
    "RMS_GEAR_TORQUE",
    "RMS_STOP_TORQUE",
    "RMS_TORQUE",
    "STOP_QUANTITIES",
    "HalvesAgreement",
    "JointMetrics",
    "halves_agreement",
    "joint_metrics",
    "metrics_frame",
    "quantity_floor",
]

FloatArray = NDArray[np.float64]

PEAK_SPEED = "peak_abs_speed_rad_s"
"""Metric name: peak |joint speed| in [rad/s]."""

PEAK_TORQUE = "peak_abs_torque_Nm"
"""Metric name: peak |joint torque| in [N·m]."""

PEAK_POWER = "peak_abs_power_W"
"""Metric name: peak |joint power| in [W]."""

MEAN_POWER = "mean_abs_power_W"
"""Metric name: time average of |joint power| in [W]."""

RMS_TORQUE = "rms_torque_Nm"
"""Metric name: RMS joint torque in [N·m]."""

POWER_PER_KG = "peak_power_per_kg_W_kg"
"""Metric name: peak |joint power| over robot mass in [W/kg]."""

PEAK_GEAR_TORQUE = "peak_abs_gear_torque_Nm"
"""Metric name: peak |gearbox-side torque| in [N·m]."""

RMS_GEAR_TORQUE = "rms_gear_torque_Nm"
"""Metric name: RMS gearbox-side torque in [N·m]."""

PEAK_STOP_TORQUE = "peak_abs_stop_torque_Nm"
"""Metric name: peak |joint-stop torque| in [N·m]."""

RMS_STOP_TORQUE = "rms_stop_torque_Nm"
"""Metric name: RMS joint-stop torque in [N·m]."""

METRIC_QUANTITIES = (PEAK_SPEED, PEAK_TORQUE, PEAK_POWER, MEAN_POWER, RMS_TORQUE, POWER_PER_KG)
"""The metrics every log gives, in report order; each is a field of :class:`JointMetrics`."""

GEAR_QUANTITIES = (PEAK_GEAR_TORQUE, RMS_GEAR_TORQUE)
"""The gearbox-torque metrics, present when the log has ``tau_gear_<joint>``."""

STOP_QUANTITIES = (PEAK_STOP_TORQUE, RMS_STOP_TORQUE)
"""The joint-stop metrics, present when the log has ``tau_stop_<joint>``."""

OPTIONAL_QUANTITIES = (*GEAR_QUANTITIES, *STOP_QUANTITIES)
"""The metrics of the optional log columns, in report order after :data:`METRIC_QUANTITIES`."""

QUANTITY_UNITS = {
    PEAK_SPEED: "rad/s",
    PEAK_TORQUE: "N·m",
    PEAK_POWER: "W",
    MEAN_POWER: "W",
    RMS_TORQUE: "N·m",
    POWER_PER_KG: "W/kg",
    PEAK_GEAR_TORQUE: "N·m",
    RMS_GEAR_TORQUE: "N·m",
    PEAK_STOP_TORQUE: "N·m",
    RMS_STOP_TORQUE: "N·m",
}
"""Unit of each metric, as printed in tables."""

HALVES_PEAK_QUANTITIES = (PEAK_SPEED, PEAK_TORQUE, PEAK_POWER)
"""The peaks that :func:`halves_agreement` compares between a window's halves."""

HALVES_TOLERANCE = 0.10
"""A steady window's halves give the same peaks within 10 % (relative)."""

_FLOORS = {
    "rad/s": SPEED_FLOOR_RAD_S,
    "N·m": TORQUE_FLOOR_NM,
    "W": POWER_FLOOR_W,
}


def quantity_floor(quantity: str, mass_kg: float) -> float:
    """The magnitude below which a metric is negligible, in its unit (:mod:`.floors`).

    Args:
        quantity: A metric name.
        mass_kg: The robot's mass in [kg]; the power per kilogram's floor is
            the power floor over it.
    """
    if quantity == POWER_PER_KG:
        return POWER_FLOOR_W / mass_kg
    return _FLOORS[QUANTITY_UNITS[quantity]]


@dataclass(frozen=True)
class JointMetrics:
    """What one joint delivered over a window.

    Attributes:
        joint: Joint name, e.g. ``l_knee``.
        role: Joint role, e.g. ``knee``.
        side: ``left``, ``right`` or ``center``.
        peak_abs_speed_rad_s: max |dq| in [rad/s].
        peak_abs_torque_Nm: max |tau| in [N·m].
        peak_abs_power_W: max |power| in [W].
        mean_abs_power_W: Time average of |power| in [W].
        rms_torque_Nm: Root mean square of tau over time in [N·m].
        peak_power_per_kg_W_kg: peak |power| over the robot mass in [W/kg] (Table 4).
        peak_abs_gear_torque_Nm: max |gearbox-side torque| in [N·m]; None when not logged.
        rms_gear_torque_Nm: RMS gearbox-side torque in [N·m]; None when not logged.
        peak_abs_stop_torque_Nm: max |joint-stop torque| in [N·m]; None when not logged.
        rms_stop_torque_Nm: RMS joint-stop torque in [N·m]; None when not logged.
    """

    joint: str
    role: str
    side: str
    peak_abs_speed_rad_s: float
    peak_abs_torque_Nm: float
    peak_abs_power_W: float
    mean_abs_power_W: float
    rms_torque_Nm: float
    peak_power_per_kg_W_kg: float
    peak_abs_gear_torque_Nm: float | None = None
    rms_gear_torque_Nm: float | None = None
    peak_abs_stop_torque_Nm: float | None = None
    rms_stop_torque_Nm: float | None = None

    def has(self, quantity: str) -> bool:
        """Whether the metric named ``quantity`` was measured (the optional ones may be None)."""
        return getattr(self, quantity) is not None

    def value(self, quantity: str) -> float:
        """The metric named ``quantity``; NaN for an optional metric that was not logged."""
        value = getattr(self, quantity)
        return float("nan") if value is None else float(value)


def joint_metrics(run: RunData, window: StatsWindow) -> tuple[JointMetrics, ...]:
    """The metrics of every actuated joint of a run over a window.

    Args:
        run: The run.
        window: The statistics window.

    Returns:
        One :class:`JointMetrics` per joint, in the order of ``run.joints``.

    Raises:
        ReportError: The window holds fewer than 2 of this run's samples.
    """
    mask = window.mask(run.time_s)
    if np.count_nonzero(mask) < 2:
        raise ReportError(
            f"{run.name}: window {window.start_s:.3f}–{window.end_s:.3f} s holds fewer than "
            "2 of its log samples"
        )
    weights_s = window.sample_durations_s(run.time_s)
    return tuple(_one_joint(run, joint, mask, weights_s) for joint in run.joints)


@dataclass(frozen=True)
class HalvesAgreement:
    """How well a window's two halves agree on the key joints' peaks.

    Attributes:
        worst_relative_difference: Largest |a − b| / max(a, b, floor) over the
            joints of :data:`~.periodicity.STEADY_ROLES` and
            :data:`HALVES_PEAK_QUANTITIES` (dimensionless).
        joint: The joint where it occurs.
        quantity: The metric where it occurs.
        first_half: That metric over the first half, in its unit.
        second_half: That metric over the second half, in its unit.
    """

    worst_relative_difference: float
    joint: str
    quantity: str
    first_half: float
    second_half: float

    @property
    def within_tolerance(self) -> bool:
        """Whether the halves agree within :data:`HALVES_TOLERANCE`."""
        return self.worst_relative_difference <= HALVES_TOLERANCE


def halves_agreement(run: RunData, window: StatsWindow) -> HalvesAgreement:
    """Compare the key joints' peaks over the first and the second half of a window.

    Raises:
        ReportError: A half holds fewer than 2 samples, or the run has no joint
            of the key roles.
    """
    first, second = (joint_metrics(run, half) for half in window_halves(run, window))
    worst: HalvesAgreement | None = None
    for a, b in zip(first, second, strict=True):
        if a.role not in STEADY_ROLES:
            continue
        for quantity in HALVES_PEAK_QUANTITIES:
            va, vb = a.value(quantity), b.value(quantity)
            scale = max(abs(va), abs(vb), quantity_floor(quantity, run.robot_mass_kg))
            difference = abs(va - vb) / scale
            if worst is None or difference > worst.worst_relative_difference:
                worst = HalvesAgreement(difference, a.joint, quantity, va, vb)
    if worst is None:
        raise ReportError(f"{run.name}: no joint of the roles {', '.join(STEADY_ROLES)}")
    return worst


def metrics_frame(metrics: tuple[JointMetrics, ...]) -> pd.DataFrame:
    """The metrics as a table, one row per joint, columns joint, role, side and the metrics."""
    columns = ["joint", "role", "side", *METRIC_QUANTITIES]
    rows = [[getattr(item, column) for column in columns] for item in metrics]
    return pd.DataFrame(rows, columns=columns)


def _one_joint(
    run: RunData, joint: JointInfo, mask: NDArray[np.bool_], weights_s: FloatArray
) -> JointMetrics:
    """The metrics of one joint over the masked samples."""
    speed_rad_s = run.column("dq_", joint)[mask]
    torque_Nm = run.column("tau_", joint)[mask]
    power_W = run.column("power_", joint)[mask]
    peak_power_W = float(np.max(np.abs(power_W)))
    optional: dict[str, float] = {}
    for prefix, (peak, rms) in (
        (GEAR_TORQUE_PREFIX, GEAR_QUANTITIES),
        (STOP_TORQUE_PREFIX, STOP_QUANTITIES),
    ):
        if run.has_column(prefix, joint):
            extra_Nm = run.column(prefix, joint)[mask]
            optional[peak] = float(np.max(np.abs(extra_Nm)))
            optional[rms] = float(np.sqrt(_time_mean(extra_Nm**2, weights_s)))
    return JointMetrics(
        joint=joint.name,
        role=joint.role,
        side=joint.side,
        peak_abs_speed_rad_s=float(np.max(np.abs(speed_rad_s))),
        peak_abs_torque_Nm=float(np.max(np.abs(torque_Nm))),
        peak_abs_power_W=peak_power_W,
        mean_abs_power_W=_time_mean(np.abs(power_W), weights_s),
        rms_torque_Nm=float(np.sqrt(_time_mean(torque_Nm**2, weights_s))),
        peak_power_per_kg_W_kg=peak_power_W / run.robot_mass_kg,
        **optional,
    )


def _time_mean(values: FloatArray, weights_s: FloatArray) -> float:
    """Time average of a sampled signal with the given sample durations in [s]."""
    return float(np.sum(values * weights_s) / np.sum(weights_s))
