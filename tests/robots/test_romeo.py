"""Romeo (example-robot-data): the soles its 30° ankle needs, its first steps, a short walk.

The diagnosis is in docs/robots.md (Romeo): with the soles at the support rectangle's
centre (where `runpattern robot init` puts them) the run's IK put a stance ankle pitch
past its -0.524 rad stop; 20 mm behind the ankle the whole pattern solves. The long
run and walk are ``make run-robots``.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from runpattern.errors import KinematicsError
from runpattern.spec import load_spec, resolve_robot_path
from runpattern.workflow import plan_simulation, run_plan, summary_document

ROOT = Path(__file__).resolve().parents[2]
ROBOT_YAML = ROOT / "robots" / "romeo" / "robot.yaml"
RUN_SPEC = ROOT / "configs" / "romeo_run.yaml"
#: The sole frame's x offset from the ankle link that `robot init` writes (the support
#: rectangle's centre) in [m]; robot.yaml moves it to -0.020 m.
INIT_SOLE_X_M = 0.023191
#: Simulated time of the short run in [s]: its pattern starts at 0.30 s; the heading
#: peaks in the first flight (0.52 s in the full run).
SHORT_RUN_S = 1.2
#: The run acceptance's heading bound in [°] (measured 4.46° over the full run).
MAX_HEADING_PEAK_DEG = 5.0
#: Steps of the short walk (first and last half steps included): 2 s standing, 2.4 s
#: of walking, 2 s standing.
SHORT_WALK_STEPS = 6


def test_the_run_needs_the_soles_behind_the_ankle(tmp_path: Path) -> None:
    description = yaml.safe_load(ROBOT_YAML.read_text(encoding="utf-8"))
    for leg in description["legs"].values():
        leg["sole_frame"]["offset_m"][0] = INIT_SOLE_X_M
    robot = tmp_path / "robot.yaml"
    robot.write_text(yaml.safe_dump(description), encoding="utf-8")
    spec = load_spec(RUN_SPEC, [f"robot={robot}"])
    with pytest.raises(KinematicsError, match="AnklePitch"):
        plan_simulation(spec, RUN_SPEC, robot)


def test_romeo_runs_its_first_steps_without_turning_past_the_bound() -> None:
    overrides = [f"sim.duration={SHORT_RUN_S}", "sim.snapshots=0", "sim.gif_frames=0"]
    spec = load_spec(RUN_SPEC, overrides)
    plan = plan_simulation(spec, RUN_SPEC, resolve_robot_path(spec, RUN_SPEC))
    summary = summary_document(plan, run_plan(plan))
    assert summary["fell"] is False
    assert summary["steps"] >= 3  # touchdowns after the start
    assert summary["heading_peak_deg"] < MAX_HEADING_PEAK_DEG


def test_romeo_walks_a_short_walk_without_falling() -> None:
    path = ROOT / "configs" / "romeo_walk.yaml"
    overrides = [f"gait.steps={SHORT_WALK_STEPS}", "sim.snapshots=0", "sim.gif_frames=0"]
    spec = load_spec(path, overrides)
    plan = plan_simulation(spec, path, resolve_robot_path(spec, path))
    summary = summary_document(plan, run_plan(plan))
    assert summary["fell"] is False
    assert summary["steps"] >= SHORT_WALK_STEPS - 1  # the first half step starts on both feet
