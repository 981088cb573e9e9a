"""Output folders: checked before any work, rendered in memory, written as a whole.

Every output is rendered in memory first (:func:`csv_bytes`, :func:`parquet_bytes`,
:func:`png_bytes`; the files of a solved pattern, :func:`pattern_files`, and of a
run directory, :func:`run_files`, its log as Parquet or CSV, :class:`LogFormat`).
A command that writes:

1. checks its ``--out`` before any work (:func:`check_output_folder`,
   :func:`check_output_file`): not a file where a folder belongs, a writable
   place, not a folder holding another kind of output (a run, a pattern, a
   report, a sweep: :data:`OUTPUT_KINDS`);
2. holds the output's lock while it works and writes (:func:`output_lock`: an
   ``fcntl.flock`` on the sibling ``.NAME.lock``), so a second writer on the
   same ``--out`` fails at once, naming the holder;
3. writes the folder as a whole (:func:`replace_folder`): every file into a
   temporary sibling folder, then the old folder is swapped out by rename with
   SIGINT and SIGTERM held back, so a reader sees the old folder or the new
   one, never a mix (no old frames beside a new log). Files of the old folder
   that belong to no output kind (notes, a Figure 8 PNG) are kept. A single
   file (``figure8 --out FILE.png``) is written to a temporary name and renamed
   (:func:`write_file_atomically`).

Nothing is left behind by an interrupt: temporaries are removed, and those of a
killed writer are removed (or its old folder restored) by the next writer.
"""

from __future__ import annotations

import contextlib
import enum
import errno
import fcntl
import io
import json
import os
import shutil
import signal
import tempfile
from collections.abc import Collection, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from .csv_writer import csv_text
from .errors import OutputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure  # matplotlib is loaded by whoever draws one

    from .kinematics.whole_body import JointTrajectory
    from .pattern.gaits import GaitSolution
    from .sim.loop import SimulationResult

__all__ = [
    "OUTPUT_KINDS",
    "PATTERN_FOLDER",
    "REPORT_FOLDER",
    "RUN_FOLDER",
    "SNAPSHOT_TIME_DECIMALS",
    "SWEEP_FOLDER",
    "TIMING_FILE",
    "LogFormat",
    "OutputKind",
    "check_output_file",
    "check_output_folder",
    "csv_bytes",
    "json_bytes",
    "log_file",
    "output_lock",
    "parquet_bytes",
    "pattern_files",
    "png_bytes",
    "replace_folder",
    "run_files",
    "write_file_atomically",
]

#: Decimals [s] to which snapshot times are matched to the frame and GIF times (1 µs).
SNAPSHOT_TIME_DECIMALS = 6

#: Resolution of saved figures, in [dots per inch].
FIGURE_DPI = 110

#: File of a run directory holding the wall-clock numbers (wall time, steps per second).
TIMING_FILE = "timing.json"

#: Compression of a Parquet log: zstd at a fixed level (the bytes depend on both).
PARQUET_COMPRESSION = "zstd"
PARQUET_COMPRESSION_LEVEL = 3

#: Rows per Parquet row group, fixed so that the file's layout depends on the rows only
#: (2¹⁶ rows: one group for a 65 s log at 1 kHz).
PARQUET_ROW_GROUP_ROWS = 65_536


class LogFormat(enum.Enum):
    """File format of a run's log; the value is the file's suffix and the option's value."""

    PARQUET = "parquet"
    """``log.parquet``: columnar, compressed, full float64 precision (the default)."""
    CSV = "csv"
    """``log.csv``: text, 9 significant digits (``runpattern.sim.recorder.LOG_FLOAT_FORMAT``)."""

    @property
    def file_name(self) -> str:
        """The log's file name in a run directory."""
        return f"log.{self.value}"


@dataclass(frozen=True)
class OutputKind:
    """A kind of output folder, known by the files it holds.

    Attributes:
        name: What the folder is, for messages (``run``, ``report``, ...).
        markers: Files whose presence shows a folder holds this kind of output.
        owned: Top-level names (files or folders) this kind writes; on a rewrite
            they are all replaced, every other entry of the folder is kept.
    """

    name: str
    markers: tuple[str, ...]
    owned: tuple[str, ...]


#: A run directory (``simulate --out``); a rewrite replaces the log in either format.
RUN_FOLDER = OutputKind(
    "run",
    markers=(LogFormat.PARQUET.file_name, LogFormat.CSV.file_name, "summary.json"),
    owned=(
        LogFormat.PARQUET.file_name,
        LogFormat.CSV.file_name,
        "summary.json",
        TIMING_FILE,
        "run.gif",
        "frames",
    ),
)
#: A solved pattern (``solve --out``).
PATTERN_FOLDER = OutputKind(
    "pattern",
    markers=("pattern.csv", "solution.json"),
    owned=("pattern.csv", "pattern.png", "solution.json", "joints.csv"),
)
#: A report (``report --out``).
REPORT_FOLDER = OutputKind(
    "report",
    markers=("requirements.csv", "report.md"),
    owned=(
        "requirements.csv",
        "report.md",
        "speed.png",
        "joint_speed.png",
        "joint_torque.png",
        "joint_power.png",
        "torque_speed.png",
    ),
)
#: A sweep (``sweep --out``); its ``cases/`` folder of finished cases is kept across reruns.
SWEEP_FOLDER = OutputKind(
    "sweep",
    markers=("sweep.csv",),
    owned=(
        "sweep.csv",
        "requirements.csv",
        "speed.png",
        "peak_speed.png",
        "peak_torque.png",
        "peak_power.png",
        "torque_speed.png",
    ),
)
#: Every kind of output folder the tool writes.
OUTPUT_KINDS = (RUN_FOLDER, PATTERN_FOLDER, REPORT_FOLDER, SWEEP_FOLDER)


def csv_bytes(frame: pd.DataFrame, float_format: str) -> bytes:
    """A DataFrame as deterministic CSV bytes (fixed float format, LF line ends, no index).

    The bytes are those of pandas ``to_csv``, written by :func:`runpattern.csv_writer.csv_text`
    (one ``%`` formatting of the whole table instead of one Python call per value).
    """
    return csv_text(frame, float_format).encode()


def parquet_bytes(frame: pd.DataFrame) -> bytes:
    """A DataFrame as deterministic Parquet bytes: the same table gives the same bytes.

    The pandas schema metadata (which names the pandas version) is dropped; the
    compression, its level and the row-group size are fixed
    (:data:`PARQUET_COMPRESSION`, :data:`PARQUET_ROW_GROUP_ROWS`); Parquet itself
    stores no timestamp. The file's ``created_by`` names the pyarrow version, so
    the bytes are the same for the same pyarrow. Columns keep their dtypes (float64
    at full precision, bool, string).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(frame, preserve_index=False).replace_schema_metadata(None)
    buffer = pa.BufferOutputStream()
    pq.write_table(
        table,
        buffer,
        row_group_size=PARQUET_ROW_GROUP_ROWS,
        compression=PARQUET_COMPRESSION,
        compression_level=PARQUET_COMPRESSION_LEVEL,
        use_dictionary=True,
        write_statistics=True,
        store_schema=False,
    )
    return bytes(buffer.getvalue())


def log_file(frame: pd.DataFrame, log_format: LogFormat) -> tuple[str, bytes]:
    """A run's log table as its file name and bytes in the chosen format."""
    if log_format is LogFormat.PARQUET:
        return log_format.file_name, parquet_bytes(frame)
    from .sim.recorder import LOG_FLOAT_FORMAT

    return log_format.file_name, csv_bytes(frame, LOG_FLOAT_FORMAT)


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
    log_format: LogFormat = LogFormat.PARQUET,
) -> dict[str, bytes]:
    """The files of a run directory: the log, summary.json, timing.json, frames/*.png, run.gif.

    ``summary.json`` describes the result only, so identical runs give identical
    bytes; the wall-clock numbers go into ``timing.json``. The summary gains
    ``log_rows``, the row count of the log.

    Args:
        result: The simulation's result, its snapshots included.
        summary: The summary.json document.
        frame_times_s: Times in [s] of the snapshots saved as PNG frames (Fig. 11).
        gif_times_s: Times in [s] of the snapshots of the animated GIF.
        log_format: ``log.parquet`` (default) or ``log.csv``.
    """
    import numpy as np

    from .analysis.run_data import LOG_ROWS_KEY
    from .sim.snapshots import animated_gif
    from .sim.snapshots import png_bytes as snapshot_png_bytes
    from .workflow import GIF_FRAME_MS

    described = dict(summary)
    described[LOG_ROWS_KEY] = len(result.log)  # a reader can tell a cut log from a short run
    log_name, log_bytes = log_file(result.log, log_format)
    files = {
        log_name: log_bytes,
        "summary.json": json_bytes(described),
        # Wall-clock numbers differ run to run: beside the summary, not in it.
        TIMING_FILE: json_bytes(result.timing.to_dict()),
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


#: Mode of a new file or folder before the umask, as plain ``open``/``mkdir`` give.
_DEFAULT_FILE_MODE = 0o666
_DEFAULT_FOLDER_MODE = 0o777
#: Signals held back while an old folder is swapped for the new one.
_DEFERRED_SIGNALS = frozenset({signal.SIGINT, signal.SIGTERM})


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _nearest_existing(path: Path) -> Path:
    """``path`` or its closest ancestor that exists (the folder a new path is created in)."""
    for candidate in (path, *path.parents):
        if os.path.lexists(candidate):
            return candidate
    return Path(".")


def _check_writable_place(out: Path, option: str) -> None:
    """Raise unless ``out``'s parent is (or can be created in) a writable folder.

    Tried, not inferred from permission bits: a temporary folder is created
    there and removed (this also holds for root, a read-only mount, quotas).
    """
    place = _nearest_existing(out.parent)
    if not place.is_dir():
        raise OutputError(f"{option} {out}: {place} is a file, not a folder")
    try:
        probe = tempfile.mkdtemp(prefix=".runpattern-probe-", dir=place)
    except OSError as error:
        raise OutputError(
            f"{option} {out}: cannot write in {place} ({error.strerror or error})"
        ) from None
    os.rmdir(probe)


def check_output_folder(out: Path, kind: OutputKind, option: str = "--out") -> None:
    """Refuse an output folder before any work.

    Args:
        out: The folder a command is asked to write.
        kind: What it will write there.
        option: The command-line option that named it, for the message.

    Raises:
        OutputError: ``out`` is a file, cannot be written, or holds another
            kind of output (a run directory given as a report's ``--out``).
    """
    try:
        is_dir = out.is_dir()
        exists = os.path.lexists(out)
    except OSError as error:  # a symlink loop, a name too long
        raise OutputError(f"{option} {out}: {error.strerror or error}") from None
    if exists and not is_dir:
        raise OutputError(f"{option} {out}: exists and is not a folder; give a folder")
    if is_dir:
        for other in OUTPUT_KINDS:
            # A marker this kind writes itself (a sweep's requirements.csv) is no sign of another.
            found = [
                m
                for m in other.markers
                if other != kind and m not in kind.owned and (out / m).exists()
            ]
            if found:
                raise OutputError(
                    f"{option} {out}: holds a {other.name} ({', '.join(found)}), "
                    f"not a {kind.name}; choose another folder"
                )
    _check_writable_place(out, option)


def check_output_file(out: Path, option: str = "--out") -> None:
    """Refuse an output file before any work: a folder there, or an unwritable place.

    Raises:
        OutputError: ``out`` is a folder or its folder cannot be written.
    """
    try:
        is_dir = out.is_dir()
    except OSError as error:
        raise OutputError(f"{option} {out}: {error.strerror or error}") from None
    if is_dir:
        raise OutputError(f"{option} {out}: is a folder; give a file name")
    _check_writable_place(out, option)


def _lock_path(out: Path) -> Path:
    return out.parent / f".{out.name}.lock"


@contextlib.contextmanager
def output_lock(out: Path, holder: str, option: str = "--out") -> Iterator[None]:
    """Hold the lock of an output path (``flock`` on its sibling ``.NAME.lock``).

    Take it before the work, release it after the write: a second writer on
    the same path fails at once instead of mixing its files with the first's.
    The lock file records the holder and is removed on release. The lock dies
    with its process, so a killed writer never blocks the next one.

    Args:
        out: The output folder or file.
        holder: Who holds it, written into the lock file (``runpattern simulate``).
        option: The command-line option that named ``out``, for the message.

    Raises:
        OutputError: Another process holds the lock (the message names it).
    """
    created = [folder for folder in (out.parent, *out.parent.parents) if not folder.exists()]
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        fd = _acquire(out, option)
    except OSError as error:
        _remove_empty(created)
        raise OutputError(f"{option} {out}: cannot lock ({error.strerror or error})") from None
    except BaseException:
        _remove_empty(created)
        raise
    try:
        os.ftruncate(fd, 0)
        os.write(fd, f"pid {os.getpid()}, {holder}\n".encode())
        yield
    finally:
        with contextlib.suppress(OSError):
            _lock_path(out).unlink()
        os.close(fd)
        if not os.path.lexists(out):  # nothing written: take back the folders made for it
            _remove_empty(created)


def _remove_empty(folders: list[Path]) -> None:
    """Remove each folder (deepest first) if it is empty."""
    for folder in folders:
        with contextlib.suppress(OSError):
            folder.rmdir()


def _acquire(out: Path, option: str) -> int:
    """The open, ``flock``-ed descriptor of ``out``'s lock file.

    Raises:
        OutputError: Another process holds the lock (the message names it).
    """
    path = _lock_path(out)
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, _DEFAULT_FILE_MODE & ~_current_umask())
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as error:
            os.close(fd)
            if error.errno not in (errno.EAGAIN, errno.EACCES):
                raise OutputError(f"{option} {out}: cannot lock ({error.strerror})") from None
            with contextlib.suppress(OSError):
                owner = path.read_text().strip()
                raise OutputError(
                    f"{option} {out}: being written by another process ({owner or 'unknown'}); "
                    "wait for it or choose another folder"
                ) from None
            raise OutputError(f"{option} {out}: being written by another process") from None
        # The file may have been removed by its last holder between open and flock.
        try:
            same = os.path.samestat(os.fstat(fd), os.stat(path))
        except FileNotFoundError:
            same = False
        if same:
            return fd
        os.close(fd)


@contextlib.contextmanager
def _signals_deferred() -> Iterator[None]:
    """Hold back SIGINT and SIGTERM (delivered on exit) so a swap is never cut in half."""
    try:
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, _DEFERRED_SIGNALS)
    except (AttributeError, ValueError, OSError):  # no pthread_sigmask
        yield
        return
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _temporaries(out: Path, role: str) -> list[Path]:
    return sorted(out.parent.glob(f".{out.name}.{role}-*"))


def _recover(out: Path) -> None:
    """Undo what a killed writer left: restore its old folder if the swap was cut, drop temps.

    Called with the output's lock held, so nothing found here is in use.
    """
    old = _temporaries(out, "old")
    if old and not os.path.lexists(out):
        os.rename(old[-1], out)
        old = old[:-1]
    for stale in (*old, *_temporaries(out, "tmp")):
        shutil.rmtree(stale, ignore_errors=True)


def _write_tree(root: Path, files: Mapping[str, bytes]) -> list[Path]:
    mode = _DEFAULT_FILE_MODE & ~_current_umask()
    written = []
    for name, content in files.items():
        target = root / name
        target.parent.mkdir(parents=True, exist_ok=True)
        with open(target, "wb") as handle:
            handle.write(content)
        os.chmod(target, mode)
        written.append(target)
    return written


def _carry_over(old: Path, new: Path, replaced: set[str]) -> None:
    """Link (or copy) every entry of ``old`` not in ``replaced`` into ``new``."""
    for entry in old.iterdir():
        if entry.name in replaced:
            continue
        target = new / entry.name
        if entry.is_symlink():
            os.symlink(os.readlink(entry), target)
        elif entry.is_dir():
            shutil.copytree(entry, target, symlinks=True)
        else:
            try:
                os.link(entry, target)
            except OSError:
                shutil.copy2(entry, target)


def replace_folder(out: Path, kind: OutputKind, files: Mapping[str, bytes]) -> list[Path]:
    """Write ``files`` as the folder ``out``, replacing what an older write of this kind left.

    The files are written into a temporary sibling folder; entries of the old
    folder that ``kind`` does not own are carried over; then the old folder is
    renamed away, the new one renamed into place and the old one removed, with
    SIGINT and SIGTERM held back. Until the swap the old folder is untouched;
    after it, none of its own files remain. Hold :func:`output_lock` around
    the call. Names may contain sub-folders (``frames/frame_00.png``).

    Returns:
        The paths written (under ``out``), in the order given.

    Raises:
        OutputError: The folder cannot be written (the message names it).
    """
    target = out.resolve() if out.is_symlink() else out
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        _recover(target)
        staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-", dir=target.parent))
    except OSError as error:
        raise OutputError(f"--out {out}: cannot write ({error.strerror or error})") from None
    try:
        os.chmod(staging, _DEFAULT_FOLDER_MODE & ~_current_umask())
        _write_tree(staging, files)
        if target.is_dir():
            replaced = set(kind.owned) | {Path(name).parts[0] for name in files}
            _carry_over(target, staging, replaced)
        with _signals_deferred():
            if target.is_dir():
                retired = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
                os.rename(target, retired)  # replaces the empty placeholder
                os.rename(staging, target)
                shutil.rmtree(retired, ignore_errors=True)
            else:
                os.rename(staging, target)
    except OSError as error:
        shutil.rmtree(staging, ignore_errors=True)
        raise OutputError(f"--out {out}: cannot write ({error.strerror or error})") from None
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return [out / name for name in files]


def write_file_atomically(path: Path, content: bytes) -> Path:
    """Write one file through a temporary sibling and a rename (SIGINT/SIGTERM held back).

    Raises:
        OutputError: The file cannot be written (the message names it).
    """
    tmp_name = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "wb") as handle:
            handle.write(content)
        # mkstemp creates 0600; give the file the mode a plain open() would.
        os.chmod(tmp_name, _DEFAULT_FILE_MODE & ~_current_umask())
        with _signals_deferred():
            os.replace(tmp_name, path)
    except OSError as error:
        if tmp_name is not None:
            Path(tmp_name).unlink(missing_ok=True)
        raise OutputError(f"--out {path}: cannot write ({error.strerror or error})") from None
    except BaseException:
        if tmp_name is not None:
            Path(tmp_name).unlink(missing_ok=True)
        raise
    return path
