"""`runpattern solve SPEC --out DIR` with the robot: seconds per second of pattern, two writers.

Runs the command as users run it (its own process, imports included) on
``configs/hrp1_run.yaml``, alternately with the package's CSV writer
(:func:`runpattern.csv_writer.csv_text`) and with the former pandas ``to_csv``
writer (:func:`runpattern.csv_writer.pandas_csv_text`, put in its place by the
launcher below), and prints for each the median wall and CPU time, the wall
time per simulated second of pattern against issue 12's target, the ratio of
the two, and whether the two commands wrote the same bytes. Then times the two
writers alone on the same pattern.csv and joints.csv tables, in this process.

The machine is shared: the CPU time (user + system of the command) is the
steadier figure; the wall time counts waiting for a core.
Run: ``.venv/bin/python benchmarks/bench_solve.py`` (``make bench``).
"""

from __future__ import annotations

import filecmp
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

from runpattern.csv_writer import csv_text, pandas_csv_text
from runpattern.kinematics.table import JOINTS_CSV_FLOAT_FORMAT
from runpattern.pattern.table import PATTERN_CSV_FLOAT_FORMAT

ROOT = Path(__file__).resolve().parents[1]
SPEC = "configs/hrp1_run.yaml"
#: Issue 12's target: wall seconds of `solve --out` per simulated second of pattern.
TARGET_S_PER_PATTERN_S = 0.25
#: Commands per writer (alternated, so both see the same machine load).
REPEATS = 3
#: Repetitions of the in-process writer timing.
WRITER_REPEATS = 3
#: The files of a solve that are CSV, and their float formats.
CSV_FILES = {"pattern.csv": PATTERN_CSV_FLOAT_FORMAT, "joints.csv": JOINTS_CSV_FLOAT_FORMAT}

#: The CLI with the pandas writer in place of the fast one (the writer before issue 12).
PANDAS_LAUNCHER = (
    "import sys\n"
    "import runpattern.outputs as outputs\n"
    "from runpattern.csv_writer import pandas_csv_text\n"
    "outputs.csv_text = pandas_csv_text\n"
    "from runpattern.cli import main\n"
    "sys.argv[0] = 'runpattern'\n"
    "main()\n"
)
WRITERS = {
    "fast writer": [str(Path(sys.executable).with_name("runpattern"))],
    "pandas to_csv": [sys.executable, "-c", PANDAS_LAUNCHER],
}


def _timed(command: list[str]) -> tuple[float, float]:
    """Run ``command`` in the repository; its wall and CPU (user + system) seconds."""
    before = os.times()
    start = time.perf_counter()
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, check=False)
    wall_s = time.perf_counter() - start
    after = os.times()
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed:\n{done.stderr}")
    cpu_s = (after.children_user - before.children_user) + (
        after.children_system - before.children_system
    )
    return wall_s, cpu_s


def _pattern_duration_s(folder: Path) -> float:
    """Length of the solved pattern in [s]: its last sample time."""
    return float(pd.read_csv(folder / "pattern.csv", usecols=["t"])["t"].iloc[-1])


def main() -> None:
    """Run, time and print."""
    with tempfile.TemporaryDirectory(prefix="bench-solve-") as folder:
        outs = {name: Path(folder) / name.replace(" ", "_") for name in WRITERS}
        times: dict[str, list[tuple[float, float]]] = {name: [] for name in WRITERS}
        for _ in range(REPEATS):
            for name, launcher in WRITERS.items():
                command = [*launcher, "solve", SPEC, "--out", str(outs[name]), "--quiet"]
                times[name].append(_timed(command))
        fast, slow = outs["fast writer"], outs["pandas to_csv"]
        duration_s = _pattern_duration_s(fast)
        identical = all(
            filecmp.cmp(fast / name, slow / name, shallow=False)
            for name in (*CSV_FILES, "solution.json", "pattern.png")
        )
        tables = {name: pd.read_csv(fast / name) for name in CSV_FILES}
    print(
        f"solve {SPEC} --out (robot included), {duration_s:.2f} s of pattern, {REPEATS} runs each:"
    )
    medians = {}
    for name, measured in times.items():
        wall_s = statistics.median(wall for wall, _ in measured)
        cpu_s = statistics.median(cpu for _, cpu in measured)
        medians[name] = (wall_s, cpu_s)
        print(
            f"  {name:14s} wall {wall_s:5.2f} s ({wall_s / duration_s:.3f} s per pattern s, "
            f"target {TARGET_S_PER_PATTERN_S}), CPU {cpu_s:5.2f} s "
            f"({cpu_s / duration_s:.3f} s per pattern s)"
        )
    (fast_wall, fast_cpu), (slow_wall, slow_cpu) = medians["fast writer"], medians["pandas to_csv"]
    print(
        f"  pandas / fast: wall {slow_wall / fast_wall:.2f}x, CPU {slow_cpu / fast_cpu:.2f}x; "
        f"outputs byte-identical: {identical}"
    )
    for name, frame in tables.items():
        float_format = CSV_FILES[name]
        seconds = {}
        for writer in (pandas_csv_text, csv_text):
            runs = []
            for _ in range(WRITER_REPEATS):
                start = time.perf_counter()
                writer(frame, float_format)
                runs.append(time.perf_counter() - start)
            seconds[writer.__name__] = min(runs)
        print(
            f"  {name} ({frame.shape[0]} x {frame.shape[1]}): pandas "
            f"{seconds['pandas_csv_text']:.3f} s, fast {seconds['csv_text']:.3f} s, "
            f"{seconds['pandas_csv_text'] / seconds['csv_text']:.1f}x"
        )


if __name__ == "__main__":
    main()
