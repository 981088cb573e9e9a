"""The text of report.md: our Tables 2, 3 and 4 beside the paper's.

The header says where every number comes from (robot, mass, spec, controller
mode, achieved speed, statistics window, step size), because impacts drive the
peaks and the peaks depend on the controller and on dt. A run or baseline that
fell is labelled at the top, and so is a statistics window that is not
periodic. The report states the steady-window criterion and the window found
(with the two-halves check), the gearbox and joint-stop torques when the log
has them, and every joint that touched its stop in the window. A ratio against
a baseline below its floor prints as an em dash.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..analysis.contact import CONTACT_FORCE_THRESHOLD_N, MIN_AIR_TIME_S
from ..analysis.floors import POWER_FLOOR_W, SPEED_FLOOR_RAD_S, TORQUE_FLOOR_NM
from ..analysis.metrics import (
    HALVES_TOLERANCE,
    MEAN_POWER,
    METRIC_QUANTITIES,
    OPTIONAL_QUANTITIES,
    PEAK_GEAR_TORQUE,
    PEAK_POWER,
    PEAK_SPEED,
    PEAK_STOP_TORQUE,
    PEAK_TORQUE,
    POWER_PER_KG,
    QUANTITY_UNITS,
    RMS_GEAR_TORQUE,
    RMS_STOP_TORQUE,
    RMS_TORQUE,
    halves_agreement,
)
from ..analysis.periodicity import (
    FLIGHT_TIME_TOLERANCE,
    PEAK_TOLERANCE,
    SPEED_TOLERANCE,
    STEADY_ROLES,
)
from ..analysis.run_data import RunData
from ..analysis.stops import STOP_TORQUE_THRESHOLD_NM, logs_stop_torque, stop_contacts
from ..analysis.window import MIN_STEADY_STRIDES, SOURCE_FALLBACK, SOURCE_OVERRIDE, StatsWindow
from ..errors import ReportError
from .paper import (
    HUMAN_MASS_KG,
    PAPER_ROLE_NAMES,
    PAPER_ROLES,
    TABLE2_RUNNING,
    TABLE3_WALKING,
    TABLE4_HRP1,
    TABLE4_HUMAN,
    PaperTable,
)
from .requirements import FALLEN_COLUMN, MAX_SIDE, role_label

__all__ = [
    "BELOW_FLOOR",
    "FALLEN_LABEL",
    "NOT_PERIODIC_LABEL",
    "QUANTITY_TITLES",
    "format_number",
    "report_markdown",
]

FALLEN_LABEL = "FROM A FALLEN RUN"
"""The label a report from a run or baseline that fell carries at its top."""

NOT_PERIODIC_LABEL = "STATISTICS WINDOW NOT PERIODIC"
"""The label a report carries at its top when a window fell back to the target speed."""

BELOW_FLOOR = "—"
"""What a ratio against a baseline below its floor prints as."""

QUANTITY_TITLES = {
    PEAK_SPEED: "speed, peak of abs.",
    PEAK_TORQUE: "torque, peak of abs.",
    PEAK_POWER: "power, peak of abs.",
    MEAN_POWER: "power, average of abs.",
    RMS_TORQUE: "torque, RMS",
    POWER_PER_KG: "power per kg, peak of abs.",
    PEAK_GEAR_TORQUE: "gearbox torque, peak of abs.",
    RMS_GEAR_TORQUE: "gearbox torque, RMS",
    PEAK_STOP_TORQUE: "stop torque, peak of abs.",
    RMS_STOP_TORQUE: "stop torque, RMS",
}
"""Row titles of the metrics, as the paper words them."""

_THREE_DIGITS_BELOW = 100.0
_RATIO_TWO_DIGITS_BELOW = 10.0
_MS_PER_S = 1e3
_MISSING = "–"
_PERCENT = 100.0
_RATIO_LEGEND = (
    "Parenthesized: ratio to the walking baseline; "
    f"{BELOW_FLOOR} where the baseline is below its floor (speed {SPEED_FLOOR_RAD_S:g} rad/s, "
    f"torque {TORQUE_FLOOR_NM:g} N·m, power {POWER_FLOOR_W:g} W): no meaningful ratio."
)


def format_number(value: float, *, ratio: bool = False) -> str:
    """A number as the paper prints it: three significant digits (two for ratios), no exponent.

    NaN prints as an en dash.
    """
    if not np.isfinite(value):
        return _MISSING
    limit = _RATIO_TWO_DIGITS_BELOW if ratio else _THREE_DIGITS_BELOW
    if abs(value) >= limit:
        return f"{value:.0f}"
    return f"{value:#.2g}" if ratio else f"{value:#.3g}"


def report_markdown(
    table: pd.DataFrame,
    run: RunData,
    baseline: RunData,
    window_run: StatsWindow,
    window_base: StatsWindow,
) -> str:
    """The whole report.md text.

    Args:
        table: The requirements table of :func:`~runpattern.report.requirements_table`.
        run: The running run.
        baseline: The walking baseline.
        window_run: Statistics window of the run.
        window_base: Statistics window of the baseline.

    Returns:
        Markdown text ending with a newline.
    """
    title = f"# Actuator requirements of {run.summary['robot']} running"
    parts = [title, *_fallen_notice(table, run, baseline)]
    parts += _not_periodic_notice(((run, window_run), (baseline, window_base)))
    parts += [_header(run, baseline, window_run, window_base)]
    parts += [_window_section(run, baseline, window_run, window_base)]
    parts += [_table2(table), _table3(table), _table4(table, run), _all_joints(table)]
    parts += [_gear_and_stop(table), _stops_section(run, window_run)]
    return "\n\n".join(parts) + "\n"


def _fallen_notice(table: pd.DataFrame, run: RunData, baseline: RunData) -> list[str]:
    """The prominent label when the run or the baseline fell, else nothing."""
    fallen = [data for data in (run, baseline) if data.fell]
    if not fallen and not bool(table[FALLEN_COLUMN].any()):
        return []
    details = "; ".join(f"the {data.name} {data.describe_fall()}" for data in fallen)
    return [
        f"> **⚠ {FALLEN_LABEL}** — {details}. These numbers are not a steady-state "
        "requirement: a fall and its recovery attempts drive the peaks."
    ]


def _not_periodic_notice(runs: Sequence[tuple[RunData, StatsWindow]]) -> list[str]:
    """The prominent label when a window fell back to the target speed, else nothing."""
    fallen_back = [(data, window) for data, window in runs if window.source == SOURCE_FALLBACK]
    if not fallen_back:
        return []
    details = "; ".join(f"the {data.name}: {window.note}" for data, window in fallen_back)
    return [
        f"> **⚠ {NOT_PERIODIC_LABEL}** — {details}. The window starts at the target "
        "speed instead; its numbers include a transient."
    ]


def _window_section(
    run: RunData, baseline: RunData, window_run: StatsWindow, window_base: StatsWindow
) -> str:
    """The steady-window criterion, the windows found and the two-halves check."""
    roles = ", ".join(role_label(role) for role in STEADY_ROLES)
    criterion = (
        "The window starts at the first stride, at or after the target speed, from which "
        "every later stride-to-stride change stays within tolerance, over at least "
        f"{MIN_STEADY_STRIDES} strides: stride speed {SPEED_TOLERANCE:.0%}, flight time per "
        f"stride {FLIGHT_TIME_TOLERANCE:.0%} (no foot above {CONTACT_FORCE_THRESHOLD_N:g} N), "
        f"and the per-stride peaks of |torque| and |speed| of {roles} {PEAK_TOLERANCE:.0%} "
        f"(relative to the larger of the two strides, or to {TORQUE_FLOOR_NM:g} N·m and "
        f"{SPEED_FLOOR_RAD_S:g} rad/s if larger). A stride is two steps; a step begins at a "
        f"touchdown, a foot's first contact force above {CONTACT_FORCE_THRESHOLD_N:g} N after "
        f"at least {MIN_AIR_TIME_S * _MS_PER_S:g} ms in the air (planned single-support onsets "
        "when the log has no contact forces). The window ends where the last stride before "
        "the end of the motion (log end, fall or planned stop) begins. Check: the peaks of "
        f"{roles} over the window's two halves agree within {HALVES_TOLERANCE:.0%}."
    )
    rows = [
        ("window", window_run.describe(), window_base.describe()),
        (
            "strides in the window / transient strides excluded",
            _strides(window_run),
            _strides(window_base),
        ),
        ("steps from", window_run.steps_from or _MISSING, window_base.steps_from or _MISSING),
        ("how it was found", _how(window_run), _how(window_base)),
        ("peaks over the two halves", _halves(run, window_run), _halves(baseline, window_base)),
    ]
    table = _markdown_table(["", "run", "walking baseline"], rows)
    return "## Statistics window\n\n" + criterion + "\n\n" + table


def _strides(window: StatsWindow) -> str:
    """``6 / 14``, or a dash for a given window."""
    if window.source == SOURCE_OVERRIDE:
        return _MISSING
    return f"{window.strides} / {window.transient_strides}"


def _how(window: StatsWindow) -> str:
    """The window's note, or that it was given."""
    return "given on the command line" if window.source == SOURCE_OVERRIDE else window.note


def _halves(data: RunData, window: StatsWindow) -> str:
    """The two-halves check in words."""
    try:
        agreement = halves_agreement(data, window)
    except ReportError as error:
        return f"not checked: {error}"
    verdict = "within" if agreement.within_tolerance else "BEYOND"
    unit = QUANTITY_UNITS[agreement.quantity]
    return (
        f"largest difference {agreement.worst_relative_difference:.1%} ({verdict} "
        f"{HALVES_TOLERANCE:.0%}): {agreement.joint} {QUANTITY_TITLES[agreement.quantity]} "
        f"{format_number(agreement.first_half)} / {format_number(agreement.second_half)} {unit}"
    )


def _gear_and_stop(table: pd.DataFrame) -> str:
    """Gearbox-side and joint-stop torque per role (max over sides), when the log has them."""
    heading = "## Gearbox and joint-stop torque (max over sides)"
    maxima = table[table["side"] == MAX_SIDE]
    quantities = [q for q in OPTIONAL_QUANTITIES if q in set(maxima["quantity"])]
    if not quantities:
        return (
            heading + "\n\nThe run's log records neither gearbox-side torque (`tau_gear_*`) "
            "nor joint-stop torque (`tau_stop_*`): a log from before they were logged."
        )
    rows = []
    for label in dict.fromkeys(maxima["role"]):
        cells = [_value_cell(maxima, label, quantity, "value") for quantity in quantities]
        rows.append((label, *cells))
    columns = ["role", *(_title(quantity) for quantity in quantities)]
    legend = (
        "Gearbox torque: the motor-side torque minus the torque that accelerates the "
        "reflected rotor inertia (what the gearbox carries). Stop torque: what the joint's "
        "limit stop carries instead of the drive. " + _RATIO_LEGEND
    )
    return heading + "\n\n" + legend + "\n\n" + _markdown_table(columns, rows)


def _stops_section(run: RunData, window: StatsWindow) -> str:
    """Every joint that touched its stop in the window: how long and how hard."""
    heading = "## Joint stops in the window"
    if not logs_stop_torque(run):
        return heading + "\n\nNot known: the run's log has no stop torque (`tau_stop_*`)."
    threshold = f"|stop torque| > {STOP_TORQUE_THRESHOLD_NM:g} N·m"
    contacts = stop_contacts(run, window)
    if not contacts:
        return heading + f"\n\nNo joint touched its stop ({threshold}) in the window."
    rows = [
        (
            contact.joint,
            role_label(contact.role),
            contact.side,
            f"{contact.duration_s:.3f}",
            f"{contact.fraction * _PERCENT:.1f}",
            format_number(contact.peak_abs_torque_Nm),
        )
        for contact in contacts
    ]
    columns = ["joint", "role", "side", "on the stop [s]", "of the window [%]", "peak [N·m]"]
    text = f"⚠ {len(contacts)} joint(s) touched their stop ({threshold}) in the window:"
    return heading + "\n\n" + text + "\n\n" + _markdown_table(columns, rows)


def _header(
    run: RunData, baseline: RunData, window_run: StatsWindow, window_base: StatsWindow
) -> str:
    """Where the numbers come from, run and baseline side by side."""
    rows = [
        ("robot", str(run.summary["robot"]), str(baseline.summary["robot"])),
        ("robot mass [kg]", f"{run.robot_mass_kg:.1f}", f"{baseline.robot_mass_kg:.1f}"),
        ("spec", str(run.summary["spec"]), str(baseline.summary["spec"])),
        ("controller mode", str(run.summary["controller"]), str(baseline.summary["controller"])),
        ("planned speed [m/s]", *_pair(run, baseline, "planned_speed_m_s")),
        ("achieved mean speed [m/s]", *_pair(run, baseline, "mean_speed_m_s")),
        (
            "mean speed in the window [m/s]",
            _decimals(_window_speed_m_s(run, window_run)),
            _decimals(_window_speed_m_s(baseline, window_base)),
        ),
        ("statistics window", window_run.describe(), window_base.describe()),
        ("step size dt [ms]", _dt_ms(run), _dt_ms(baseline)),
        ("fell", _fell(run), _fell(baseline)),
        ("heading: stride-mean drift / peak [deg]", _heading(run), _heading(baseline)),
        ("eq. 24 k_arm: commanded / realised", _k_arm(run), _k_arm(baseline)),
    ]
    return _markdown_table(["", "run", "walking baseline"], rows)


def _heading(data: RunData) -> str:
    """Stride-mean heading drift and peak |yaw − yaw₀| in [deg] (dashes where not logged)."""
    drift, peak = (data.summary.get(key) for key in ("heading_drift_deg", "heading_peak_deg"))
    return f"{_decimals(drift)} / {_decimals(peak)}"


def _k_arm(data: RunData) -> str:
    """Eq. 24's gain as the spec commands it and as the arms realised it (from the run)."""
    commanded = data.summary.get("arm_swing_gain_commanded", data.summary.get("arm_swing_gain"))
    realised = data.summary.get("arm_swing_gain_realised")
    return f"{_decimals(commanded)} / {_decimals(realised)}"


def _pair(run: RunData, baseline: RunData, key: str) -> tuple[str, str]:
    """A summary number of the run and of the baseline, three decimals; null prints as a dash."""
    return _decimals(run.summary[key]), _decimals(baseline.summary[key])


def _decimals(value: object) -> str:
    """A number with three decimals, or a dash for None or NaN."""
    number = math.nan if value is None else float(value)  # type: ignore[arg-type]
    return f"{number:.3f}" if math.isfinite(number) else _MISSING


def _window_speed_m_s(data: RunData, window: StatsWindow) -> float:
    """Mean measured forward speed over the window in [m/s]."""
    return float(np.mean(data.log["base_vx"].to_numpy(dtype=float)[window.mask(data.time_s)]))


def _dt_ms(data: RunData) -> str:
    """The simulator step size in [ms]."""
    return f"{float(data.summary['dt_s']) * _MS_PER_S:g}"


def _fell(data: RunData) -> str:
    """``no``, or how it fell."""
    return data.describe_fall() if data.fell else "no"


def _table2(table: pd.DataFrame) -> str:
    """Running: ours (ratio to our walking) beside the paper's Table 2."""
    quantities = TABLE2_RUNNING.quantities
    rows = [
        (_title(quantity), *_ours_and_paper(table, quantity, "value", TABLE2_RUNNING))
        for quantity in quantities
    ]
    heading = (
        f"## Table 2 — running (paper: {TABLE2_RUNNING.subject} at "
        f"{TABLE2_RUNNING.speed_m_s} m/s)\n\n{_RATIO_LEGEND}"
    )
    return heading + "\n\n" + _markdown_table(_paper_columns(), rows)


def _table3(table: pd.DataFrame) -> str:
    """Walking: our baseline beside the paper's Table 3."""
    rows = [
        (_title(quantity), *_ours_and_paper(table, quantity, "baseline", TABLE3_WALKING))
        for quantity in TABLE3_WALKING.quantities
    ]
    heading = (
        f"## Table 3 — walking (paper: {TABLE3_WALKING.subject} at {TABLE3_WALKING.speed_m_s} m/s)"
    )
    return heading + "\n\n" + _markdown_table(_paper_columns(), rows)


def _table4(table: pd.DataFrame, run: RunData) -> str:
    """Peak power per kilogram: ours, the paper's HRP1, the paper's human runner."""
    ours = [format_number(_max_row(table, role, POWER_PER_KG, "value")) for role in PAPER_ROLES]
    hrp1 = [_paper_cell(TABLE4_HRP1, role, POWER_PER_KG) for role in PAPER_ROLES]
    human = [_paper_cell(TABLE4_HUMAN, role, POWER_PER_KG) for role in PAPER_ROLES]
    rows = [
        (f"ours: {run.summary['robot']}, {run.robot_mass_kg:.1f} kg", *ours),
        (f"paper: HRP1 at {TABLE4_HRP1.speed_m_s} m/s", *hrp1),
        (f"paper: human, {HUMAN_MASS_KG:g} kg, {TABLE4_HUMAN.speed_m_s} m/s", *human),
    ]
    columns = [f"peak power per kg [{QUANTITY_UNITS[POWER_PER_KG]}]"]
    columns += [PAPER_ROLE_NAMES[role] for role in PAPER_ROLES]
    return "## Table 4 — peak power per kilogram\n\n" + _markdown_table(columns, rows)


def _all_joints(table: pd.DataFrame) -> str:
    """Every joint role, max over sides: value (ratio to walking) per quantity."""
    maxima = table[table["side"] == MAX_SIDE]
    labels = list(dict.fromkeys(maxima["role"]))
    rows = []
    for label in labels:
        cells = [_value_cell(maxima, label, quantity, "value") for quantity in METRIC_QUANTITIES]
        rows.append((label, *cells))
    columns = ["role", *(_title(quantity) for quantity in METRIC_QUANTITIES)]
    heading = f"## All joints (max over sides)\n\n{_RATIO_LEGEND}"
    return heading + "\n\n" + _markdown_table(columns, rows)


def _paper_columns() -> list[str]:
    """Column titles: quantity, then ours and paper for crotch, knee, ankle."""
    columns = ["quantity"]
    for role in PAPER_ROLES:
        name = PAPER_ROLE_NAMES[role]
        columns += [f"{name} (ours)", f"{name} (paper)"]
    return columns


def _ours_and_paper(
    table: pd.DataFrame, quantity: str, column: str, paper: PaperTable
) -> list[str]:
    """Cells ours, paper for each tabulated role."""
    maxima = table[table["side"] == MAX_SIDE]
    cells = []
    for role in PAPER_ROLES:
        with_ratio = column == "value"
        cells.append(_value_cell(maxima, role_label(role), quantity, column, with_ratio))
        cells.append(_paper_cell(paper, role, quantity))
    return cells


def _value_cell(
    maxima: pd.DataFrame, label: str, quantity: str, column: str, with_ratio: bool = True
) -> str:
    """Our number, with its ratio to walking in parentheses when asked and known."""
    row = maxima[(maxima["role"] == label) & (maxima["quantity"] == quantity)]
    if row.empty:
        return _MISSING
    text = format_number(float(row[column].iloc[0]))
    ratio = float(row["ratio"].iloc[0])
    if with_ratio and math.isfinite(ratio):
        text += f" ({format_number(ratio, ratio=True)})"
    elif with_ratio and math.isfinite(float(row["baseline"].iloc[0])):
        text += f" ({BELOW_FLOOR})"  # a baseline below its floor: no meaningful ratio
    return text


def _paper_cell(paper: PaperTable, role: str, quantity: str) -> str:
    """The paper's number, with its parenthesized ratio where it prints one."""
    value = paper.value(role, quantity)
    if value is None:
        return _MISSING
    ratio = paper.ratio(role, quantity)
    text = format_number(value)
    return text if ratio is None else f"{text} ({format_number(ratio, ratio=True)})"


def _max_row(table: pd.DataFrame, role: str, quantity: str, column: str) -> float:
    """One number of the max row of a role, NaN when the role is absent."""
    selected = table[
        (table["side"] == MAX_SIDE)
        & (table["role"] == role_label(role))
        & (table["quantity"] == quantity)
    ]
    return math.nan if selected.empty else float(selected[column].iloc[0])


def _title(quantity: str) -> str:
    """Row title with unit, e.g. ``speed, peak of abs. [rad/s]``."""
    return f"{QUANTITY_TITLES[quantity]} [{QUANTITY_UNITS[quantity]}]"


def _markdown_table(columns: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A GitHub-flavoured markdown table; a ``|`` inside a cell is escaped."""

    def line(cells: Sequence[str]) -> str:
        return "| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |"

    lines = [line(columns), "|" + "---|" * len(columns)]
    lines += [line(row) for row in rows]
    return "\n".join(lines)
