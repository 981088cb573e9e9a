"""Each foot's sole rectangle about its own ankle, as the walking stabiliser's CoP bound uses it."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from runpattern.errors import SimulationError
from runpattern.robot.sole import SoleRectangle as RobotSole
from runpattern.sim.backend import SoleRectangle
from runpattern.sim.controllers.factory import ankle_sole_rectangles


class _Robot:
    """A stand-in robot: each leg's sole frame (unrotated) and ankle in the zero pose [m]."""

    def __init__(self, sole_in_world_m, ankle_in_world_m) -> None:
        self.sole_in_world_m = {"left_sole": sole_in_world_m[0], "right_sole": sole_in_world_m[1]}
        self.ankle_in_world_m = {"l_ankle": ankle_in_world_m[0], "r_ankle": ankle_in_world_m[1]}
        legs = [
            SimpleNamespace(side=side, sole=SimpleNamespace(name=f"{side}_sole"), joint_names=[a])
            for side, a in (("left", "l_ankle"), ("right", "r_ankle"))
        ]
        self.description = SimpleNamespace(legs=legs)

    def neutral_joint_angles_rad(self):
        return np.zeros(2)

    def q_from(self, position, orientation, joints):
        return None

    def frame_pose(self, q, name):
        position = np.asarray(self.sole_in_world_m[name], dtype=float)
        return SimpleNamespace(rotation_in_world=np.eye(3), position_in_world=position)

    def joint_axis(self, q, name):
        return SimpleNamespace(origin_in_world=np.asarray(self.ankle_in_world_m[name], dtype=float))


def _sole(side: str, y_min_m: float, y_max_m: float) -> RobotSole:
    return RobotSole(side, f"{side}_sole", -0.05, 0.11, y_min_m, y_max_m, 0.0, "collision geometry")


def test_an_off_centre_ankle_keeps_each_foots_whole_sole():
    # Synthetic iCub-like feet: sole frames under the ankles (0.04 m below, 0.01 m ahead),
    # soles 0.16 m long (x −0.05 … 0.11 m) and 0.072 m wide, their centres 5 mm outboard
    # of the ankle: left y −0.031 … 0.041 m, right −0.041 … 0.031 m in the sole frame.
    robot = _Robot(
        sole_in_world_m=((0.01, 0.1, 0.0), (0.01, -0.1, 0.0)),
        ankle_in_world_m=((0.0, 0.1, 0.04), (0.0, -0.1, 0.04)),
    )
    soles = (_sole("left", -0.031, 0.041), _sole("right", -0.041, 0.031))
    left, right = ankle_sole_rectangles(SimpleNamespace(robot=robot), soles)
    # About the ankle: centre x 0.01 + 0.03 = 0.04 m ahead, half length 0.08 m; across it
    # the whole 0.036 m half width about a centre 5 mm outboard (tolerance 1e-12 m: round-off).
    expected_left = SoleRectangle(0.04, 0.005, 0.08, 0.036)
    expected_right = SoleRectangle(0.04, -0.005, 0.08, 0.036)
    for got, expected in ((left, expected_left), (right, expected_right)):
        np.testing.assert_allclose(
            [got.center_x_m, got.center_y_m, got.half_length_m, got.half_width_m],
            [
                expected.center_x_m,
                expected.center_y_m,
                expected.half_length_m,
                expected.half_width_m,
            ],
            atol=1e-12,
        )


def test_an_ankle_centred_over_its_sole_gives_the_symmetric_rectangle_exactly():
    robot = _Robot(((0.0, 0.1, 0.0), (0.0, -0.1, 0.0)), ((0.0, 0.1, 0.1), (0.0, -0.1, 0.1)))
    soles = (_sole("left", -0.07, 0.07), _sole("right", -0.07, 0.07))
    rectangles = ankle_sole_rectangles(SimpleNamespace(robot=robot), soles)
    assert rectangles == (SoleRectangle(0.03, 0.0, 0.08, 0.07),) * 2


def test_an_ankle_outside_its_sole_is_refused():
    robot = _Robot(((0.0, 0.1, 0.0), (0.0, -0.1, 0.0)), ((0.0, 0.1, 0.1), (0.0, -0.1, 0.1)))
    soles = (_sole("left", -0.07, 0.07), _sole("right", 0.01, 0.07))
    with pytest.raises(SimulationError, match="right ankle"):
        ankle_sole_rectangles(SimpleNamespace(robot=robot), soles)
