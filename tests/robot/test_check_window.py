"""robot check: stance angles against the limits, the running l0 window, the gain verdict.

The synthetic biped (tests/robot/conftest.py: thigh = shank = 0.3 m, all pitch axes
along +y, knee 0 .. 2.5 rad) is computed by hand: with the trunk upright and the
sole flat, a leg of hip-to-ankle distance l whose ankle lies d ahead of the hip has
β = acos(l / 0.6) (half the knee bend, the cosine rule) and φ = asin(d / l) (the
leg's lean), so knee = 2β, hip pitch = −(β + φ), ankle pitch = −β + φ.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
import yaml
from scipy.optimize import brentq

from runpattern.errors import ReachError
from runpattern.robot.check import check_robot, render_robot_report, simulated_mass_kg
from runpattern.robot.masses import check_link_masses
from runpattern.robot.model import RobotModel
from runpattern.robot.roles import find_joint_roles
from runpattern.robot.stance import (
    JOINT_LIMIT_MARGIN_RAD,
    WINDOW_TOLERANCE_M,
    StanceExcursion,
    leg_length_window,
    stance_at,
)

REPO = Path(__file__).resolve().parents[2]
#: Thigh + shank of the biped, in [m].
LEG_M = 0.6
#: Angle tolerance of the IK against the hand formulas, in [rad].
ANGLE_TOL_RAD = 1e-6
#: The narrowed ankle-pitch limit of the biped variant, in [rad].
ANKLE_LIMIT_RAD = 0.5
#: An excursion chosen by hand (below, touchdown above, foot ahead, start above), in [m].
EXCURSION = StanceExcursion(
    below_m=0.02, touchdown_above_m=0.01, foot_ahead_m=0.05, start_above_m=0.03
)


def _narrow_ankles(biped: Path) -> Path:
    """The biped with its ankle pitches limited to ±ANKLE_LIMIT_RAD."""
    urdf = biped.parent / "biped.urdf"
    text = re.sub(
        r'(name="[lr]_ankle_pitch" type="revolute">.*?<limit lower=")-1.5(" upper=")1.5',
        rf"\g<1>{-ANKLE_LIMIT_RAD}\g<2>{ANKLE_LIMIT_RAD}",
        urdf.read_text(),
    )
    assert text.count(f'lower="{-ANKLE_LIMIT_RAD}"') == 2
    urdf.write_text(text)
    return biped


@pytest.mark.parametrize("ahead_m", [0.0, 0.05, -0.05])
def test_stance_angles_of_the_biped_match_the_hand_formulas(biped: Path, ahead_m: float):
    robot = RobotModel.load(biped)
    length = 0.45
    stance = stance_at(robot, find_joint_roles(robot), length, ankle_ahead_m=ahead_m)
    beta = math.acos(length / LEG_M)
    phi = math.asin(ahead_m / length)
    assert stance.knee_bend_rad == pytest.approx(2.0 * beta, abs=ANGLE_TOL_RAD)
    assert stance.ankle_pitch_rad == pytest.approx(-beta + phi, abs=ANGLE_TOL_RAD)
    # Nearest limit: hip pitch −(β + φ) or ankle −β + φ against ±1.5, knee 2β against 0 .. 2.5.
    margins = {
        "hip_pitch": 1.5 - abs(beta + phi),
        "knee": min(2.0 * beta, 2.5 - 2.0 * beta),
        "ankle_pitch": 1.5 - abs(-beta + phi),
    }
    assert stance.tightest_margin_rad == pytest.approx(min(margins.values()), abs=ANGLE_TOL_RAD)


def _hand_window(margin_rad: float, start_above_m: float) -> tuple[float, float]:
    """The window of the narrowed biped for EXCURSION, from the formulas in the docstring."""
    bound = ANKLE_LIMIT_RAD - margin_rad
    # Bottom of the support: β(l0 − below) ≤ bound.
    low_bottom = LEG_M * math.cos(bound) + EXCURSION.below_m
    # Takeoff (ankle behind): β(L) + asin(d / L) ≤ bound, L = hypot(l0 + above, d).
    d = EXCURSION.foot_ahead_m
    takeoff = brentq(lambda L: math.acos(L / LEG_M) + math.asin(d / L) - bound, 0.2, LEG_M)
    low_takeoff = math.sqrt(takeoff**2 - d**2) - EXCURSION.touchdown_above_m
    # The knee keeps the margin from 0: l ≤ 0.6·cos(margin / 2), at the start and at touchdown.
    longest = LEG_M * math.cos(margin_rad / 2.0)
    high = min(
        longest - start_above_m,
        math.sqrt(longest**2 - d**2) - EXCURSION.touchdown_above_m,
    )
    return max(low_bottom, low_takeoff), high


def test_window_of_the_narrowed_biped_matches_the_hand_bounds(biped: Path):
    robot = RobotModel.load(_narrow_ankles(biped))
    window = leg_length_window(robot, find_joint_roles(robot), EXCURSION)
    low, high = _hand_window(JOINT_LIMIT_MARGIN_RAD, EXCURSION.start_above_m)
    assert low < high
    assert window.lowest_m == pytest.approx(low, abs=WINDOW_TOLERANCE_M)
    assert window.highest_m == pytest.approx(high, abs=WINDOW_TOLERANCE_M)
    assert "ankle_pitch" in window.binding and "the start's rise" in window.binding


def test_no_window_names_both_binding_limits(biped: Path):
    robot = RobotModel.load(_narrow_ankles(biped))
    excursion = StanceExcursion(
        EXCURSION.below_m, EXCURSION.touchdown_above_m, EXCURSION.foot_ahead_m, 0.06
    )
    low, high = _hand_window(JOINT_LIMIT_MARGIN_RAD, excursion.start_above_m)
    assert low > high  # by hand: no l0 fits
    window = leg_length_window(robot, find_joint_roles(robot), excursion)
    assert window.lowest_m is None and window.highest_m is None
    assert "the start's rise is out of reach" in window.binding
    assert "ankle_pitch" in window.binding


def test_g1_window_holds_the_l0_that_solves():
    # Found by trial (docs/robots.md): 0.56 m solves; the init default 0.477 m stops the
    # IK with the ankle pitch past -0.873 rad. The window's reason below names that ankle.
    report = check_robot(REPO / "robots" / "g1" / "robot.yaml")
    window = report.window
    assert window is not None and window.lowest_m is not None and window.highest_m is not None
    assert window.lowest_m > 0.477
    assert window.lowest_m < 0.56 < window.highest_m
    assert "ankle_pitch" in window.binding
    text = render_robot_report(report)
    assert "l0 window for running: " in text and "assumed: a run with the paper's timing" in text
    assert "ankle pitch -0.873 .. +0.524" in text  # the limits the table is judged against


def test_icub_window_with_a_quiet_start_holds_its_spec_l0():
    # configs/icub_run.yaml: l0 = 0.40 m with a start that does not rise (0.13 s).
    report = check_robot(REPO / "robots" / "icub" / "robot.yaml")
    quiet = report.window_quiet_start
    assert quiet is not None and quiet.lowest_m is not None and quiet.highest_m is not None
    assert quiet.lowest_m < 0.40 < quiet.highest_m
    assert report.window is not None and report.window.lowest_m is None  # the 0.5 s start


@pytest.fixture()
def romeo(tmp_path: Path) -> Path:
    from runpattern.robot.description import package_share_dir
    from runpattern.robot.init import init_robot_yaml

    urdf = package_share_dir("example-robot-data") / "robots/romeo_description/urdf/romeo.urdf"
    out = tmp_path / "romeo.yaml"
    out.write_text(init_robot_yaml(urdf.resolve(), None, out))
    return out


def test_romeo_has_no_window_and_its_ankle_binds(romeo: Path):
    # Romeo's ankle pitch turns only to -0.524 rad: no l0 was found by trial.
    robot = RobotModel.load(romeo)
    from runpattern.robot.check import running_excursion
    from runpattern.robot.stance import leg_geometry

    roles = find_joint_roles(robot)
    longest = min(leg_geometry(robot, roles, s).leg_length_max_m for s in ("left", "right"))
    window = leg_length_window(robot, roles, running_excursion(longest))
    assert window.lowest_m is None
    assert "AnklePitch" in window.binding and "out of reach" in window.binding


def test_romeo_mass_is_the_one_pybullet_simulates(romeo: Path):
    # robot check said 40.529 kg (the URDF); the loader adds 1 g stand-ins (24 fingers, root).
    from runpattern.sim.backend import robot_load_spec
    from runpattern.sim.pybullet_backend import PybulletBackend

    robot = RobotModel.load(romeo)
    backend = PybulletBackend()
    try:
        backend.load_robot(robot_load_spec(robot.description, None))
        simulated = backend.robot_mass_kg
    finally:
        backend.close()
    assert simulated_mass_kg(check_link_masses(robot.description.urdf_path)) == pytest.approx(
        simulated, abs=1e-9
    )
    assert simulated == pytest.approx(40.529 + 25e-3, abs=1e-3)


def _g1_with_gains(tmp_path: Path, gains: dict) -> Path:
    """G1 as `robot init` writes it (no actuators.yaml: no rotor inertia), with ``gains:``."""
    doc = yaml.safe_load((REPO / "robots" / "g1" / "robot.yaml").read_text())
    del doc["actuators"]
    doc["gains"] = gains
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_check_says_stable_only_if_simulate_accepts(tmp_path: Path):
    # G1 without rotors, hip yaw kp 4000, kv 40 in robot.yaml: each joint alone is stable,
    # the coupled modes are not (λ = 2.75, simulate refused it); robot check said
    # "checked stable".
    robot_yaml = _g1_with_gains(tmp_path, {"hip_yaw": {"kp": 4000.0, "kv": 40.0}})
    report = check_robot(robot_yaml)
    assert "PD unstable together" in report.stability
    assert "robot.yaml gains: (by role)" in report.stability
    text = render_robot_report(report)
    assert "checked stable" not in text and "NOT stable" in text


def test_simulate_refusal_names_the_robot_yaml_not_sim_gains(tmp_path: Path):
    from typer.testing import CliRunner

    from runpattern.cli import app

    robot_yaml = _g1_with_gains(tmp_path, {"hip_yaw": {"kp": 4000.0, "kv": 40.0}})
    spec = yaml.safe_load((REPO / "configs" / "g1_run.yaml").read_text())
    spec["robot"] = str(robot_yaml)
    spec_path = tmp_path / "spec.yaml"
    spec_path.write_text(yaml.safe_dump(spec))
    result = CliRunner().invoke(
        app, ["simulate", str(spec_path), "--out", str(tmp_path / "run"), "--quiet"]
    )
    assert result.exit_code == 2, result.output
    assert "sim.gains" not in result.output
    assert "robot.yaml gains: (by role)" in result.output and "λ_max" in result.output
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize(
    ("excess_m", "text"),
    [(2.34e-3, "2.3 mm out of reach"), (4.2e-5, "42 µm out of reach"), (3e-7, "0.3 µm")],
)
def test_reach_miss_gives_meaningful_digits(excess_m: float, text: str):
    assert text in str(ReachError(0.27, "left_leg", excess_m))
