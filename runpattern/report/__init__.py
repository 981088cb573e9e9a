"""The report: requirements table, report.md text, figures, regression check, paper numbers.

:func:`build_report` assembles the report folder's files in memory.
"""

from .assembly import (
    JOINT_PLOT_LENGTH_S,
    REQUIREMENTS_FLOAT_FORMAT,
    BuiltReport,
    build_report,
    figure8_png,
)
from .figures import joint_figure, landing_figure, speed_figure, torque_speed_figure
from .markdown import FALLEN_LABEL, report_markdown
from .paper import TABLE2_RUNNING, TABLE3_WALKING, TABLE4_HRP1, TABLE4_HUMAN, PaperTable
from .regression import MovedValue, RegressionResult, compare_to_reference, read_reference
from .requirements import REQUIREMENT_COLUMNS, check_inputs, requirements_table

__all__ = [
    "FALLEN_LABEL",
    "JOINT_PLOT_LENGTH_S",
    "REQUIREMENTS_FLOAT_FORMAT",
    "REQUIREMENT_COLUMNS",
    "TABLE2_RUNNING",
    "TABLE3_WALKING",
    "TABLE4_HRP1",
    "TABLE4_HUMAN",
    "BuiltReport",
    "MovedValue",
    "PaperTable",
    "RegressionResult",
    "build_report",
    "check_inputs",
    "compare_to_reference",
    "figure8_png",
    "joint_figure",
    "landing_figure",
    "read_reference",
    "report_markdown",
    "requirements_table",
    "speed_figure",
    "torque_speed_figure",
]
