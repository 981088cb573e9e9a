"""Sweep speed-up: a 4-case simulated sweep on a local Dask cluster of 2 workers against 1.

Four short HRP1 running cases (1.0–2.5 m/s, 4 ramp and 4 held steps, no
snapshots) are simulated through :func:`runpattern.sweep.run_sweep` with
``workers=1`` and then ``workers=2``; each wall time includes starting and
stopping the cluster. Four equal-ish cases on two workers can at best halve
the time, so the ratio's ceiling is 2. The machine's load average is printed
before and after: other processes on a shared machine lower the ratio. Run:
``.venv/bin/python benchmarks/bench_sweep.py``.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

from runpattern.sweep import CaseResult, plan_sweep, run_sweep

SPEC = Path(__file__).resolve().parents[1] / "configs" / "hrp1_run.yaml"
VARY = ["gait.speed=1.0,1.5,2.0,2.5"]
SETTINGS = [
    "pattern.ramp_steps=4",
    "pattern.hold_steps=4",
    "sim.snapshots=0",
    "sim.gif_frames=0",
]
#: The speed-up the issue asks for on a 2-core machine.
TARGET_SPEED_UP = 1.7


def _time_sweep(workers: int) -> float:
    """Wall time in [s] of the sweep on ``workers`` local Dask workers."""
    plan = plan_sweep(SPEC, VARY, SETTINGS)
    results: list[CaseResult] = []
    start = time.perf_counter()
    run_sweep(plan, True, results.append, workers=workers)
    elapsed = time.perf_counter() - start
    errors = [r.case_id for r in results if b'"error": ""' not in r.files["case.json"]]
    assert len(results) == len(plan.cases), "a case is missing"
    if errors:
        print(f"  note: cases with an error or no window: {', '.join(errors)}")
    return elapsed


def main() -> None:
    """Print both wall times and their ratio."""
    with tempfile.TemporaryDirectory():
        load_before = os.getloadavg()
        one = _time_sweep(1)
        two = _time_sweep(2)
        load_after = os.getloadavg()
    print(f"sweep of 4 simulated cases: 1 worker {one:.1f} s, 2 workers {two:.1f} s")
    print(
        f"speed-up 2 workers / 1 worker = {one / two:.2f}x (target >= {TARGET_SPEED_UP}x, "
        f"{os.cpu_count()} CPUs; load average 1 min {load_before[0]:.1f} before, "
        f"{load_after[0]:.1f} after)"
    )


if __name__ == "__main__":
    main()
