"""`make run`'s total after install: its commands, timed one by one, against the one-minute target.

Runs the reproduction's commands exactly as the Makefile's ``run`` target does
(solve, simulate run, simulate walk, report, the two Figure 8 hops and the
figure), each as its own process like ``make`` starts it, but writing into a
temporary folder instead of ``reports/hrp1`` (the committed reference is not
touched). Prints each command's wall time, the total and its ratio to the
target. Run: ``.venv/bin/python benchmarks/bench_run.py`` (``make bench``).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNPATTERN = Path(sys.executable).with_name("runpattern")
#: Issue 12's target for `make run` after install, in [s].
TARGET_S = 60.0


def commands(out: Path) -> list[tuple[str, list[str]]]:
    """The Makefile's ``run`` target with every output under ``out``."""
    run, walk, hop, flat = (out / name for name in ("run", "walk", "hop", "hop_no_landing"))
    hop_spec = "configs/hrp1_hop.yaml"
    return [
        ("solve", ["solve", "configs/hrp1_run.yaml", "--out", str(out / "pattern")]),
        ("simulate run", ["simulate", "configs/hrp1_run.yaml", "--out", str(run), "-q"]),
        ("simulate walk", ["simulate", "configs/hrp1_walk.yaml", "--out", str(walk), "-q"]),
        ("report", ["report", str(run), "--baseline", str(walk), "--out", str(out / "report")]),
        ("simulate hop", ["simulate", hop_spec, "--out", str(hop), "-q"]),
        (
            "simulate hop, no landing",
            [
                "simulate",
                hop_spec,
                "--set",
                "sim.landing_modification=false",
                "--out",
                str(flat),
                "-q",
            ],
        ),
        ("figure8", ["figure8", str(hop), str(flat), "--out", str(out / "figure8.png")]),
    ]


def main() -> None:
    """Run, time and print."""
    total = 0.0
    with tempfile.TemporaryDirectory(prefix="bench-run-") as folder:
        for name, arguments in commands(Path(folder)):
            start = time.perf_counter()
            done = subprocess.run(
                [str(RUNPATTERN), *arguments],
                cwd=ROOT,
                capture_output=True,
                text=True,
                env={**os.environ, "COLUMNS": "100"},
                check=False,
            )
            seconds = time.perf_counter() - start
            total += seconds
            status = "" if done.returncode == 0 else f"  (exit {done.returncode})"
            print(f"   {name:26s} {seconds:6.1f} s{status}")
    print(
        f"make run's commands: {total:.1f} s = {total / TARGET_S:.2f} x the "
        f"{TARGET_S:.0f} s target (on {os.cpu_count()} cores, "
        f"load average {os.getloadavg()[0]:.1f} at the end)"
    )


if __name__ == "__main__":
    main()
