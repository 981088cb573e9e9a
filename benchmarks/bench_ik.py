"""Benchmark: the whole-body IK of the reproduction pattern, batched against per sample.

Run with ``make bench``. Solves ``configs/hrp1_run.yaml``'s pattern on its robot
with :meth:`WholeBodyKinematics.solve` (every sample at once) and with
:meth:`WholeBodyKinematics.solve_per_sample` (the Python loop over samples) in
the same process, prints the median of each, the ratio, the batched IK's cost
per second of pattern, and how far the two results are apart.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from runpattern.kinematics.whole_body import JointTrajectory, WholeBodyKinematics
from runpattern.pattern.gaits import solve_gait
from runpattern.robot.model import RobotModel
from runpattern.spec import load_spec, resolve_robot_path

#: The reproduction's running spec.
SPEC = Path(__file__).resolve().parents[1] / "configs" / "hrp1_run.yaml"
#: Repetitions of the batched solve and of the per-sample one (slow: once is enough).
BATCHED_REPEATS = 5
PER_SAMPLE_REPEATS = 1


def _median_s(solve: Callable[[], JointTrajectory], repeats: int) -> tuple[float, JointTrajectory]:
    times, results = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        results.append(solve())
        times.append(time.perf_counter() - start)
    return statistics.median(times), results[-1]


def main() -> None:
    """Measure and print."""
    spec = load_spec(SPEC)
    robot_path = resolve_robot_path(spec, SPEC)
    if robot_path is None:
        raise SystemExit(f"{SPEC} names no robot")
    robot = RobotModel.load(robot_path)
    pattern = solve_gait(spec, height_offset_m=robot.description.pendulum.height_offset_m).pattern
    kinematics = WholeBodyKinematics(robot)
    batched_s, batched = _median_s(lambda: kinematics.solve(pattern), BATCHED_REPEATS)
    per_sample_s, per_sample = _median_s(
        lambda: kinematics.solve_per_sample(pattern), PER_SAMPLE_REPEATS
    )
    duration_s = float(pattern.time_s[-1] - pattern.time_s[0])
    difference = np.max(np.abs(batched.q_ref_rad - per_sample.q_ref_rad))
    print(
        f"whole-body IK of {SPEC.name} ({pattern.n_samples} samples, {duration_s:.2f} s): "
        f"batched {batched_s:.3f} s (median of {BATCHED_REPEATS}, "
        f"{batched_s / duration_s:.3f} s per pattern second), "
        f"per sample {per_sample_s:.2f} s: {per_sample_s / batched_s:.1f}x faster; "
        f"angles apart by {difference:.1e} rad at most"
    )


if __name__ == "__main__":
    main()
