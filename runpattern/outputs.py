"""Output folders rendered in memory, and their atomic writing (the library writes nothing else).

Every output is rendered in memory first (:func:`csv_bytes`, :func:`png_bytes`;
the files of a solved pattern, :func:`pattern_files`, and of a run directory,
:func:`run_files`), then each file is written to a temporary name in the
destination folder and moved into place with :func:`os.replace`, so a reader
never sees a half-written file and a failure before the write leaves nothing
behind.
"""

from __future__ import annotations

import io
import json
import os
import tempfile
from collections.abc import Collection, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd
from matplotlib.figure import Figure

if TYPE_CHECKING:
    from .kinematics.whole_body import JointTrajectory
    from .pattern.gaits import GaitSolution
    from .sim.loop import SimulationResult

__all__ = [
    "SNAPSHOT_TIME_DECIMALS",
    "csv_bytes",
    "json_bytes",
    "pattern_files",
    "png_bytes",
    "run_files",
    "write_atomically",
]

#: Decimals [s] to which snapshot times are matched to the frame and GIF times (1 µs).
SNAPSHOT_TIME_DECIMALS = 6

#: Resolution of saved figures, in [dots per inch].
FIGURE_DPI = 110


def csv_bytes(frame: pd.DataFrame, float_format: str) -> bytes:
    """A DataFrame as deterministic CSV bytes (fixed float format, LF line ends)."""
    return frame.to_csv(index=False, float_format=float_format, lineterminator="\n").encode()


def json_bytes(document: object) -> bytes:
    """A JSON document, indented, keys in insertion order, with a final newline."""
    return (json.dumps(document, indent=2, allow_nan=True) + "\n").encode()


def png_bytes(figure: Figure) -> bytes:
    """A matplotlib figure rendered to PNG in memory (no timestamp metadata)."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=FIGURE_DPI, metadata={"Software": None})
    return buffer.getvalue()


def pattern_files(
    solution: GaitSolution, title: str, joints: JointTrajectory | None = None
) -> dict[str, bytes]:
    """The files of ``runpattern solve --out``: pattern.csv, solution.json, pattern.png.

    Args:
        solution: The solved gait.
        title: Title of the figure (the spec's path).
        joints: The pattern's joint references, written as joints.csv when given.
    """
    from .pattern.plot import pattern_figure, walking_figure
    from .pattern.table import PATTERN_CSV_FLOAT_FORMAT, pattern_frame
    from .pattern.trajectory import GaitKind

    pattern = solution.pattern
    if pattern.kind is GaitKind.WALK:
        figure = walking_figure(pattern, title=title)
    else:
        figure = pattern_figure(pattern, solution.gravity_m_s2, title=title)
    files = {
        "pattern.csv": csv_bytes(pattern_frame(pattern), PATTERN_CSV_FLOAT_FORMAT),
        "solution.json": json_bytes(solution.summary),
        "pattern.png": png_bytes(figure),
    }
    if joints is not None:
        from .kinematics.table import JOINTS_CSV_FLOAT_FORMAT, joints_frame

        files["joints.csv"] = csv_bytes(joints_frame(joints), JOINTS_CSV_FLOAT_FORMAT)
    return files


def run_files(
    result: SimulationResult,
    summary: Mapping[str, object],
    frame_times_s: Collection[float],
    gif_times_s: Collection[float],
) -> dict[str, bytes]:
    """The files of a run directory: log.csv, summary.json, timing.json, frames/*.png, run.gif.

    Args:
        result: The simulation's result, its snapshots included.
        summary: The summary.json document.
        frame_times_s: Times in [s] of the snapshots saved as PNG frames (Fig. 11).
        gif_times_s: Times in [s] of the snapshots of the animated GIF.
    """
    import numpy as np

    from .sim.recorder import LOG_FLOAT_FORMAT
    from .sim.snapshots import animated_gif
    from .sim.snapshots import png_bytes as snapshot_png_bytes
    from .workflow import GIF_FRAME_MS

    files = {
        "log.csv": csv_bytes(result.log, LOG_FLOAT_FORMAT),
        "summary.json": json_bytes(summary),
        # Wall-clock numbers differ run to run: beside the summary, not in it.
        "timing.json": json_bytes(result.timing.to_dict()),
    }
    frame_times, gif_times = (
        set(np.round(list(times), SNAPSHOT_TIME_DECIMALS)) for times in (frame_times_s, gif_times_s)
    )
    frames = [s for s in result.snapshots if round(s.time_s, SNAPSHOT_TIME_DECIMALS) in frame_times]
    gif = [s for s in result.snapshots if round(s.time_s, SNAPSHOT_TIME_DECIMALS) in gif_times]
    for k, snapshot in enumerate(frames):
        files[f"frames/frame_{k:02d}_t{snapshot.time_s:07.3f}s.png"] = snapshot_png_bytes(snapshot)
    if gif:
        files["run.gif"] = animated_gif(gif, GIF_FRAME_MS)
    return files


_DEFAULT_FILE_MODE = 0o666


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomically(out_dir: Path, files: Mapping[str, bytes]) -> list[Path]:
    """Write each named file into ``out_dir`` atomically; create folders as needed.

    Names may contain sub-folders (``frames/frame_00.png``).

    Returns:
        The paths written, in the order given.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, content in files.items():
        target = out_dir / name
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
        try:
            with os.fdopen(fd, "wb") as handle:
                handle.write(content)
            # mkstemp creates 0600; give the file the mode a plain open() would.
            os.chmod(tmp_name, _DEFAULT_FILE_MODE & ~_current_umask())
            os.replace(tmp_name, target)
        except BaseException:
            Path(tmp_name).unlink(missing_ok=True)
            raise
        written.append(target)
    return written
