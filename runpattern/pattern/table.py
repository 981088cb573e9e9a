"""A pattern as a flat table (the columns of ``pattern.csv``)."""

from __future__ import annotations

import pandas as pd

from .trajectory import Pattern, Phase

__all__ = ["PATTERN_CSV_FLOAT_FORMAT", "pattern_frame"]

#: Float format of pattern.csv: 10 significant digits (sub-µm for metres), fixed so the
#: same spec gives the same bytes.
PATTERN_CSV_FLOAT_FORMAT = "%.10g"


def pattern_frame(pattern: Pattern) -> pd.DataFrame:
    """A pattern as one row per sample.

    Columns: t [s], phase (name), com_x/y/z [m], com_vx/vy/vz [m/s], com_ax/ay/az
    [m/s²], foot_left_x/y/z and foot_right_x/y/z [m], contact_left/right (0/1),
    wrist_left_x/wrist_right_x [m] (relative to the waist, eq. 24),
    target_speed [m/s], and zmp_x/zmp_y [m] when the gait has a ZMP reference.
    """
    columns: dict[str, object] = {"t": pattern.time_s}
    columns["phase"] = [Phase(int(v)).label for v in pattern.phase]
    for axis, name in enumerate("xyz"):
        columns[f"com_{name}"] = pattern.mass_position_in_world[:, axis]
    for axis, name in enumerate("xyz"):
        columns[f"com_v{name}"] = pattern.mass_velocity_in_world[:, axis]
    for axis, name in enumerate("xyz"):
        columns[f"com_a{name}"] = pattern.mass_acceleration_in_world[:, axis]
    for side, position in (
        ("left", pattern.left_foot_position_in_world),
        ("right", pattern.right_foot_position_in_world),
    ):
        for axis, name in enumerate("xyz"):
            columns[f"foot_{side}_{name}"] = position[:, axis]
    columns["contact_left"] = pattern.contact_left.astype(int)
    columns["contact_right"] = pattern.contact_right.astype(int)
    columns["wrist_left_x"] = pattern.left_wrist_x_in_waist
    columns["wrist_right_x"] = pattern.right_wrist_x_in_waist
    columns["target_speed"] = pattern.target_speed_m_s
    if pattern.zmp_reference_in_world is not None:
        columns["zmp_x"] = pattern.zmp_reference_in_world[:, 0]
        columns["zmp_y"] = pattern.zmp_reference_in_world[:, 1]
    frame = pd.DataFrame(columns)
    numeric = frame.select_dtypes("float").columns
    frame[numeric] = frame[numeric] + 0.0  # turn -0.0 into 0.0 so the CSV shows no "-0"
    return frame
