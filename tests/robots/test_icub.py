"""iCub (icub-models): the gains its specs and robot.yaml give, checked where they matter.

The diagnosis behind them is in docs/robots.md (iCub): on the derived gains the
standing robot of the walk sagged and fell over at 0.675 s, and the run's swing
knee was too soft to place the foot. The long runs are ``make run-robots``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runpattern.robot.gains import (
    coupled_pd_numbers,
    derive_gains,
    joint_space_inertia_kgm2,
    nominal_stance_configuration,
)
from runpattern.robot.model import RobotModel
from runpattern.robot.roles import find_joint_roles
from runpattern.sim.backend import MASSLESS_LINK_MASS_KG
from runpattern.sim.urdf_prune import PYBULLET_MAX_LINKS
from runpattern.spec import load_spec, resolve_robot_path
from runpattern.workflow import plan_simulation, run_plan, summary_document

pytest.importorskip("icub_models")

ROOT = Path(__file__).resolve().parents[2]
ROBOT_YAML = ROOT / "robots" / "icub" / "robot.yaml"
#: Simulation step of the specs in [s].
DT_S = 1e-3
#: Standing time simulated from the walk spec in [s] (its walk starts at 2.0 s; on the
#: derived gains the robot fell over at 0.675 s).
STANDING_S = 1.0
#: Simulated time of the short run in [s]: its pattern starts at 0.13 s, about 5 steps.
SHORT_RUN_S = 1.1
#: Steps of the short walk (first and last half steps included): 2 s standing, 2.4 s
#: of walking, 2 s standing.
SHORT_WALK_STEPS = 6
#: Least share of the short walk's double-support samples in which both feet carry the
#: 20 N contact threshold: measured 64 % with the load sharing, 35 % without it (and
#: without it the walk fell at 6.32 s).
MIN_DOUBLE_SUPPORT_LOADED = 0.5
#: Largest trunk tilt in [rad] allowed while standing (1°; on the derived gains the
#: trunk had pitched 10° back by 0.42 s).
MAX_STANDING_TILT_RAD = np.radians(1.0)


def test_the_stabilised_runs_swing_gains_are_robot_yamls_within_the_coupled_bound() -> None:
    robot = RobotModel.load(ROBOT_YAML)
    roles = find_joint_roles(robot)
    table = derive_gains(robot, roles, DT_S, stabilised_run=True, with_rotors=False)
    for side in ("l", "r"):
        for joint in (f"{side}_knee", f"{side}_hip_yaw"):
            assert (table[joint].kp_Nm_rad, table[joint].kv_Nms_rad) == (1000.0, 10.0)
    names = robot.joint_names
    kp = np.array([table[name].kp_Nm_rad for name in names])
    kv = np.array([table[name].kv_Nms_rad for name in names])
    mass_matrix = joint_space_inertia_kgm2(
        robot, nominal_stance_configuration(robot, roles), with_rotors=False
    )
    stiffness, damping = coupled_pd_numbers(mass_matrix, kp, kv, DT_S)
    # The rule's joints are scaled around the given ones to λ_max(dt·M⁻¹·Kv) = 1
    # (bound 2), and a + 2b stays under its bound 4 (robot.yaml states 1.00 and 2.10).
    assert damping == pytest.approx(1.0, abs=0.01)
    assert stiffness + 2.0 * damping == pytest.approx(2.10, abs=0.01)


def test_icub_stands_on_its_walk_gains() -> None:
    path = ROOT / "configs" / "icub_walk.yaml"
    spec = load_spec(path, [f"sim.duration={STANDING_S}", "sim.snapshots=0", "sim.gif_frames=0"])
    result = run_plan(plan_simulation(spec, path, resolve_robot_path(spec, path)))
    assert result.fall is None
    log = result.log
    tilt = np.hypot(log["base_roll"].to_numpy(), log["base_pitch"].to_numpy())
    assert tilt.max() < MAX_STANDING_TILT_RAD
    # Both feet carry the robot the whole time (20 N: the contact threshold of summary.json).
    settled = log["t"].to_numpy() > 0.05
    assert (log["fz_left"].to_numpy()[settled] > 20.0).all()
    assert (log["fz_right"].to_numpy()[settled] > 20.0).all()


def test_icub_runs_its_first_steps_without_falling() -> None:
    path = ROOT / "configs" / "icub_run.yaml"
    spec = load_spec(path, [f"sim.duration={SHORT_RUN_S}", "sim.snapshots=0", "sim.gif_frames=0"])
    plan = plan_simulation(spec, path, resolve_robot_path(spec, path))
    result = run_plan(plan)
    assert result.fall is None
    assert result.summary.steps >= 4  # touchdowns after the start
    # Its 213-link URDF is past pybullet's limit: the empty frames are left out of the
    # simulation, and pybullet's mass is pinocchio's plus 1 g per massless link it loaded.
    summary = summary_document(plan, result)
    left_out = summary["links_left_out_of_simulation"]
    assert isinstance(left_out, list) and len(left_out) > 213 - PYBULLET_MAX_LINKS
    massless = summary["massless_links"]
    assert isinstance(massless, list) and not set(massless) & set(left_out)
    assert summary["robot_mass_kg"] == pytest.approx(
        plan.robot.total_mass_kg + MASSLESS_LINK_MASS_KG * len(massless), abs=1e-9
    )


def test_icub_walks_a_short_walk_on_both_feet_in_double_support() -> None:
    path = ROOT / "configs" / "icub_walk.yaml"
    overrides = [f"gait.steps={SHORT_WALK_STEPS}", "sim.snapshots=0", "sim.gif_frames=0"]
    spec = load_spec(path, overrides)
    result = run_plan(plan_simulation(spec, path, resolve_robot_path(spec, path)))
    assert result.fall is None
    log = result.log
    t = log["t"].to_numpy()
    # The walk's double supports, without the standing before and after it.
    walking = (t > spec.pattern.start_time + 0.2) & (t < t[-1] - spec.pattern.start_time)
    double = walking & (log["phase"].to_numpy() == "double_support")
    both = (log["fz_left"].to_numpy() > 20.0) & (log["fz_right"].to_numpy() > 20.0)
    assert double.sum() > 0
    assert both[double].mean() >= MIN_DOUBLE_SUPPORT_LOADED
