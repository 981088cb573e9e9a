"""A sweep's top-level outputs: the requirement envelope and the figures a designer reads.

From the tidy ``sweep.csv`` table (:func:`runpattern.sweep.sweep_table`):

- :func:`envelope_table` — ``requirements.csv`` of the sweep: per joint, side
  and quantity the maximum over the cases that ran (a simulated case that did
  not fall and has requirement rows), with the case that set it: what the
  motors must cover over the whole range. A fallen case's peaks include the
  fall and are no requirement, so they stay out of the envelope (they are in
  ``sweep.csv``, flagged).
- :func:`peak_figure` — the peak speed, torque or power of each leg joint role
  (the larger side) against the first varied key; one line per combination of
  the other keys (``sim.torque_limits=true`` against ``false``); when the x
  key is ``gait.speed`` each point also appears, hollow, at the achieved
  speed (not for a fallen one); a fallen case is a red cross (at its value, or on the axis when it
  has none); the drive's limit from ``actuators.yaml`` is a dashed line (power:
  torque limit × velocity limit, the corner of the drive's box).
- :func:`speed_figure` — achieved against commanded speed, falls marked.
- :func:`envelope_figure` — each leg role's (peak speed, peak torque) per case
  in the torque–speed plane, the envelope corner and the limit box.

Figures are built on the Agg canvas without pyplot.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from ..analysis.metrics import PEAK_POWER, PEAK_SPEED, PEAK_TORQUE
from ..outputs import csv_bytes, png_bytes
from ..robot.roles import LEG_ROLES
from .requirements import MAX_SIDE, role_label

__all__ = [
    "ENVELOPE_COLUMNS",
    "PEAK_FIGURES",
    "SPEED_KEY",
    "envelope_figure",
    "envelope_table",
    "peak_figure",
    "speed_figure",
    "sweep_files",
]

#: The spec key of the commanded running speed [m/s].
SPEED_KEY = "gait.speed"
#: Columns of the sweep's requirements.csv (the envelope).
ENVELOPE_COLUMNS = ("joint", "role", "side", "quantity", "unit", "value", "case", "cases")
#: Figure file → (quantity, axis word, unit, limit kind) of the peak figures.
PEAK_FIGURES = {
    "peak_speed.png": (PEAK_SPEED, "peak |speed|", "rad/s", "speed"),
    "peak_torque.png": (PEAK_TORQUE, "peak |torque|", "N·m", "torque"),
    "peak_power.png": (PEAK_POWER, "peak |power|", "W", "power"),
}
#: Float format of the sweep's files: 6 significant digits.
_FLOAT_FORMAT = "%.6g"
_MAX_COLUMNS = 3
_FALL_COLOR = "tab:red"


def _new_figure(width_in: float, height_in: float) -> Figure:
    """A figure on the Agg canvas (never shown)."""
    figure = Figure(figsize=(width_in, height_in), layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def _ran(table: pd.DataFrame) -> pd.DataFrame:
    """Rows of cases that ran: simulated, not fallen, with a requirement value."""
    fell = table["fell"].astype(str).str.lower() == "true"
    return table[~fell & table["joint"].astype(str).ne("") & table["value"].notna()]


def envelope_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per joint × side × quantity, the maximum value over the cases that ran.

    Args:
        table: The tidy sweep table.

    Returns:
        :data:`ENVELOPE_COLUMNS`: ``value`` the maximum, ``case`` the first case
        that reached it, ``cases`` how many cases contributed; rows in the order
        they first appear in ``table``.
    """
    ran = _ran(table.fillna({"joint": ""}))
    rows = []
    for (joint, side, quantity), group in ran.groupby(
        ["joint", "side", "quantity"], sort=False, dropna=False
    ):
        values = group["value"].astype(float).to_numpy()
        best = group.iloc[int(np.argmax(values))]
        rows.append(
            {
                "joint": joint,
                "role": best["role"],
                "side": side,
                "quantity": quantity,
                "unit": best["unit"],
                "value": float(best["value"]),
                "case": best["case"],
                "cases": int(group["case"].nunique()),
            }
        )
    return pd.DataFrame(rows, columns=list(ENVELOPE_COLUMNS))


def _x_values(table: pd.DataFrame, x_key: str | None) -> tuple[pd.Series, list[str] | None]:
    """The x position of each row and, for a non-numeric key, its tick labels."""
    if x_key is None:
        return pd.Series(0.0, index=table.index), ["base"]
    values = table[x_key]
    numeric = pd.to_numeric(values, errors="coerce")
    if numeric.notna().all() and values.map(lambda v: not isinstance(v, bool)).all():
        return numeric.astype(float), None
    labels = list(dict.fromkeys(values.astype(str)))
    return values.astype(str).map(labels.index).astype(float), labels


def _series(table: pd.DataFrame, keys: Sequence[str]) -> list[tuple[str, pd.DataFrame]]:
    """(label, rows) for each combination of the other varied keys, in grid order."""
    if not keys:
        return [("", table)]
    groups = table.groupby(list(keys), sort=False, dropna=False)
    return [
        (", ".join(f"{k}={v}" for k, v in zip(keys, values, strict=True)), rows)
        for values, rows in ((v if isinstance(v, tuple) else (v,), r) for v, r in groups)
    ]


def _per_case(rows: pd.DataFrame) -> pd.DataFrame:
    """One row per case (the first), in case order."""
    return rows.drop_duplicates("case")


def _leg_roles(table: pd.DataFrame) -> list[str]:
    """The leg roles the table has, hip to ankle, as the table names them."""
    present = set(table["role"].dropna().astype(str))
    return [role_label(role) for role in LEG_ROLES if role_label(role) in present]


def _role_limit(
    table: pd.DataFrame, role: str, limits: Mapping[str, tuple[float, float]], kind: str
) -> float | None:
    """The smallest limit of the joints of a role (speed, torque or power), or None."""
    joints = table.loc[(table["role"] == role) & (table["side"] == MAX_SIDE), "joint"]
    names = {name for text in joints.dropna().astype(str) for name in text.split("|")}
    known = [limits[name] for name in sorted(names) if name in limits]
    if not known:
        return None
    speed_rad_s = min(speed for speed, _ in known)
    torque_Nm = min(torque for _, torque in known)
    return {"speed": speed_rad_s, "torque": torque_Nm, "power": speed_rad_s * torque_Nm}[kind]


def _grid(count: int, width_in: float, height_in: float) -> tuple[Figure, list[Axes]]:
    columns = max(1, min(_MAX_COLUMNS, count))
    rows = max(1, math.ceil(count / columns))
    figure = _new_figure(width_in * columns, height_in * rows)
    axes = list(figure.subplots(rows, columns, squeeze=False).ravel())
    for extra in axes[count:]:
        figure.delaxes(extra)
    return figure, axes[:count]


def _mark_falls(axes: Axes, cases: pd.DataFrame, x: pd.Series, y: pd.Series | None) -> None:
    """A red cross at each fallen case: at its value, or on the x axis when it has none."""
    fell = cases["fell"].astype(str).str.lower() == "true"
    if not fell.any():
        return
    for index in cases.index[fell]:
        value = y[index] if y is not None else math.nan
        at_axis = not np.isfinite(value)
        axes.plot(
            x[index],
            0.0 if at_axis else value,
            "x",
            color=_FALL_COLOR,
            markersize=9,
            markeredgewidth=2,
            clip_on=False,
        )
    axes.plot([], [], "x", color=_FALL_COLOR, markeredgewidth=2, label="fell")


def peak_figure(
    table: pd.DataFrame,
    keys: Sequence[str],
    quantity: str,
    limits: Mapping[str, tuple[float, float]],
) -> Figure:
    """One leg role per axes: ``quantity`` (side ``max``) against the first varied key.

    Args:
        table: The tidy sweep table.
        keys: The varied keys; the first is the x axis, the others make the series.
        quantity: ``peak_abs_speed_rad_s``, ``peak_abs_torque_Nm`` or ``peak_abs_power_W``.
        limits: Joint name → (velocity limit [rad/s], torque limit [N·m]).
    """
    _, word, unit, kind = next(v for v in PEAK_FIGURES.values() if v[0] == quantity)
    x_key = keys[0] if keys else None
    roles = _leg_roles(table)
    figure, grid = _grid(max(1, len(roles)), 4.2, 3.2)
    for axes, role in zip(grid, roles or [""], strict=True):
        chosen = table[(table["role"] == role) & (table["side"] == MAX_SIDE)]
        chosen = chosen[chosen["quantity"] == quantity]
        for label, rows in _series(table, keys[1:]):
            cases = _per_case(rows)
            x, ticks = _x_values(cases, x_key)
            values = chosen.set_index("case")["value"].astype(float)
            y = cases["case"].map(values).astype(float)
            y.index = cases.index
            lines = axes.plot(x, y, "o-", label=label or "commanded")
            if x_key == SPEED_KEY:
                achieved = pd.to_numeric(cases["achieved_speed_m_s"], errors="coerce")
                ran = cases["fell"].astype(str).str.lower() != "true"  # a fall has no pace
                axes.plot(
                    achieved[ran],
                    y[ran],
                    "o",
                    mfc="none",
                    color=lines[0].get_color(),
                    label=f"{label}, at achieved speed" if label else "at achieved speed",
                )
            _mark_falls(axes, cases, x, y)
            if ticks is not None:
                axes.set_xticks(range(len(ticks)), ticks)
        limit = _role_limit(table, role, limits, kind)
        if limit is not None:
            axes.axhline(limit, linestyle="--", color="k", linewidth=1.0, label="drive limit")
        axes.set_title(role)
        axes.set_xlabel(_x_label(x_key))
        axes.set_ylabel(f"{word} [{unit}]")
        axes.grid(True, linewidth=0.3)
        axes.legend(fontsize="x-small")
    figure.suptitle(f"{word.capitalize()} of the leg joints over the sweep (larger side)")
    return figure


def _x_label(x_key: str | None) -> str:
    if x_key == SPEED_KEY:
        return "running speed [m/s] (filled: commanded; hollow: achieved)"
    return x_key or "case"


def speed_figure(table: pd.DataFrame, keys: Sequence[str]) -> Figure:
    """Achieved speed (last 10 strides) against the first varied key; falls marked."""
    x_key = keys[0] if keys else None
    figure = _new_figure(6.5, 4.0)
    axes = figure.add_subplot()
    for label, rows in _series(table, keys[1:]):
        cases = _per_case(rows)
        x, ticks = _x_values(cases, x_key)
        achieved = pd.to_numeric(cases["achieved_speed_m_s"], errors="coerce")
        axes.plot(x, achieved, "o-", label=label or "achieved")
        _mark_falls(axes, cases, x, achieved)
        if ticks is not None:
            axes.set_xticks(range(len(ticks)), ticks)
    if x_key == SPEED_KEY:
        commanded = pd.to_numeric(table["commanded_speed_m_s"], errors="coerce")
        span = [float(commanded.min()), float(commanded.max())]
        axes.plot(span, span, "k:", linewidth=1.0, label="achieved = commanded")
    axes.set_xlabel(x_key or "case")
    axes.set_ylabel("achieved speed [m/s]")
    axes.grid(True, linewidth=0.3)
    axes.legend(fontsize="small")
    axes.set_title("Achieved running speed over the sweep")
    return figure


def envelope_figure(
    table: pd.DataFrame, keys: Sequence[str], limits: Mapping[str, tuple[float, float]]
) -> Figure:
    """Each leg role's (peak speed, peak torque) per case, the envelope corner, the limit box."""
    roles = _leg_roles(table)
    figure, grid = _grid(max(1, len(roles)), 4.2, 3.4)
    maximum = table[table["side"] == MAX_SIDE]
    ran = _ran(maximum)
    for axes, role in zip(grid, roles or [""], strict=True):
        of_role = maximum[maximum["role"] == role]
        peaks = of_role.pivot_table(
            index="case", columns="quantity", values="value", aggfunc="first", sort=False
        )
        if PEAK_SPEED in peaks and PEAK_TORQUE in peaks:
            fell = of_role.drop_duplicates("case").set_index("case")["fell"]
            fallen = fell.astype(str).str.lower().reindex(peaks.index) == "true"
            axes.plot(
                peaks.loc[~fallen, PEAK_SPEED], peaks.loc[~fallen, PEAK_TORQUE], "o", label="case"
            )
            if fallen.any():
                axes.plot(
                    peaks.loc[fallen, PEAK_SPEED],
                    peaks.loc[fallen, PEAK_TORQUE],
                    "x",
                    color=_FALL_COLOR,
                    label="fell",
                )
            for case, point in peaks.iterrows():
                axes.annotate(
                    _short(str(case), keys),
                    (float(point[PEAK_SPEED]), float(point[PEAK_TORQUE])),
                    fontsize="xx-small",
                    xytext=(3, 3),
                    textcoords="offset points",
                )
            kept = ran[ran["role"] == role].pivot_table(
                index="case", columns="quantity", values="value", aggfunc="first"
            )
            if PEAK_SPEED in kept and PEAK_TORQUE in kept:
                axes.plot(
                    kept[PEAK_SPEED].max(),
                    kept[PEAK_TORQUE].max(),
                    "*",
                    markersize=14,
                    color="k",
                    label="envelope",
                )
        speed = _role_limit(table, role, limits, "speed")
        torque = _role_limit(table, role, limits, "torque")
        if speed is not None and torque is not None:
            axes.add_patch(Rectangle((0, 0), speed, torque, fill=False, ec="r", label="drive"))
        axes.set_xlim(left=0.0)
        axes.set_ylim(bottom=0.0)
        axes.autoscale_view()
        axes.set_title(role)
        axes.set_xlabel("peak |speed| [rad/s]")
        axes.set_ylabel("peak |torque| [N·m]")
        axes.grid(True, linewidth=0.3)
        axes.legend(fontsize="x-small", loc="lower right")
    figure.suptitle("Torque–speed envelope across the cases (larger side)")
    return figure


def _short(case: str, keys: Sequence[str]) -> str:
    """A case label without the key names (``2.5, true``)."""
    parts = case.split(",")
    return ", ".join(part.partition("=")[2] or part for part in parts) if keys else case


def sweep_files(
    table: pd.DataFrame,
    keys: Sequence[str],
    limits: Mapping[str, tuple[float, float]],
) -> dict[str, bytes]:
    """The sweep's top-level files: sweep.csv, requirements.csv and the figures, as bytes.

    Without simulated requirement rows (a solve-only sweep) only sweep.csv.

    Args:
        table: The tidy sweep table.
        keys: The varied keys (the first is the figures' x axis).
        limits: Joint name → (velocity limit [rad/s], torque limit [N·m]); may be empty.
    """
    files = {"sweep.csv": csv_bytes(table, _FLOAT_FORMAT)}
    if not (table["side"] == MAX_SIDE).any():
        return files
    files["requirements.csv"] = csv_bytes(envelope_table(table), _FLOAT_FORMAT)
    files["speed.png"] = png_bytes(speed_figure(table, keys))
    for name, (quantity, *_) in PEAK_FIGURES.items():
        files[name] = png_bytes(peak_figure(table, keys, quantity, limits))
    files["torque_speed.png"] = png_bytes(envelope_figure(table, keys, limits))
    return files
