"""The paper's landing modification (Figure 9) on a short HRP1 hopping plan."""

from pathlib import Path

import numpy as np
import pytest

from runpattern.kinematics.leg_ik import make_leg_ik
from runpattern.kinematics.whole_body import WholeBodyKinematics
from runpattern.pattern.running import RunningProblem, generate_running_pattern
from runpattern.pattern.trajectory import Phase
from runpattern.robot.model import RobotModel
from runpattern.sim.backend import BaseState, ContactReading, FootContacts
from runpattern.sim.controllers.base import JointReferences
from runpattern.sim.controllers.paper.landing import LandingModification, landing_table

ROBOT = Path(__file__).resolve().parents[4] / "robots" / "hrp1" / "robot.yaml"
G = 9.81
AIR = FootContacts(ContactReading(0.0, False), ContactReading(0.0, False))


@pytest.fixture(scope="module")
def setup():  # type: ignore[no-untyped-def]
    robot = RobotModel.load(ROBOT)
    problem = RunningProblem(
        0.0, 0.18, 0.12, 0.521, speed_gain_m_per_m_s=0.24, ramp_steps=1, hold_steps=1
    )
    pattern = generate_running_pattern(problem.solve())
    trajectory = WholeBodyKinematics(robot).solve(pattern)
    references = JointReferences.from_trajectory(trajectory, pattern.phase)
    legs = [make_leg_ik(robot, side) for side in ("left", "right")]
    return references, legs, landing_table(references, legs)


def _base(references: JointReferences, k: int, dz: float = 0.0) -> BaseState:
    position = references.base_position_ref_in_world[k] + np.array([0.0, 0.0, dz])
    velocity = references.base_velocity_ref_in_world[k]
    return BaseState(position, np.array([0.0, 0.0, 0.0, 1.0]), np.zeros(3), velocity, np.zeros(3))


def test_table_finds_each_landing_and_its_leg(setup) -> None:  # type: ignore[no-untyped-def]
    references, _, table = setup
    phase = references.phase
    first_flight = int(np.argmax(phase == Phase.FLIGHT))
    touchdown = int(table.next_touchdown[first_flight])
    assert phase[touchdown - 1] == Phase.FLIGHT and phase[touchdown] == Phase.LEFT_SUPPORT
    assert table.next_side[first_flight] == 0  # the left foot lands after the first flight
    # The planned sole is on the ground at its touchdown (IK to 1e-9 m, FK by the chain).
    assert abs(table.sole_height_in_world[0, touchdown]) < 1e-6  # [m]


def test_planned_flight_needs_almost_no_shift(setup) -> None:  # type: ignore[no-untyped-def]
    references, legs, table = setup
    k = int(np.argmax(references.phase == Phase.FLIGHT))
    modification = LandingModification(table, legs, references.dt_s, G)
    modification.modify(
        k,
        k * references.dt_s,
        _base(references, k),
        AIR,
        references.q_ref_rad[k],
        references.dq_ref_rad_s[k],
    )
    # The body origin is not exactly ballistic (the CoM is): a few ms at most.
    assert abs(modification.shifts_s[0]) < 5e-3  # [s]


def test_a_low_takeoff_lands_early_and_retracts_the_leg(setup) -> None:  # type: ignore[no-untyped-def]
    references, legs, table = setup
    k = int(np.argmax(references.phase == Phase.FLIGHT))
    modification = LandingModification(table, legs, references.dt_s, G)
    low = _base(references, k, dz=-0.01)  # 1 cm lower at takeoff, same speed
    modification.modify(
        k, k * references.dt_s, low, AIR, references.q_ref_rad[k], references.dq_ref_rad_s[k]
    )
    shift = modification.shifts_s[0]
    # z0 + v τ − g τ²/2 = z_land with z0 − z_land = −0.01 m, v = ż_A = 0.5886 m/s.
    v = 0.5886
    expected_flight = (v + np.sqrt(v * v - 2 * G * 0.01)) / G
    planned_flight = (int(table.next_touchdown[k]) - k) * references.dt_s
    assert shift == pytest.approx(expected_flight - planned_flight, abs=5e-3)
    assert shift < -0.01
    # Later in the flight the landing (left) leg's sole is commanded higher than
    # planned: its height replays the plan shifted earlier, so the knee bends more.
    j = k + 40
    lower = _base(references, j, dz=-0.01)
    q, _ = modification.modify(
        j, j * references.dt_s, lower, AIR, references.q_ref_rad[j], references.dq_ref_rad_s[j]
    )
    knee = legs[0].chain.joint_indices[3]
    assert q[knee] != pytest.approx(references.q_ref_rad[j, knee], abs=1e-4)


def _first_flight(references: JointReferences) -> int:
    return int(np.argmax(references.phase == Phase.FLIGHT))


def test_table_knows_each_flights_takeoffs(setup) -> None:  # type: ignore[no-untyped-def]
    references, _, table = setup
    phase = references.phase
    k = _first_flight(references)
    # The first flight starts at the planned takeoff k; its support (right) started at
    # the last change into a support phase before k; the earliest takeoff is midway.
    support = max(j for j in range(1, k) if phase[j] != phase[j - 1])
    assert phase[support] == Phase.RIGHT_SUPPORT
    assert table.earliest_takeoff[support] == (support + k) // 2
    assert table.earliest_takeoff[k] == (support + k) // 2
    assert table.next_takeoff[support] == k and table.next_takeoff[k] == k
    # After the touchdown the next takeoff is the end of the left support.
    touchdown = int(table.next_touchdown[k])
    end = int(table.next_takeoff[touchdown])
    assert phase[end - 1] == Phase.LEFT_SUPPORT and phase[end] == Phase.FLIGHT


def test_a_bounce_early_in_support_is_no_takeoff(setup) -> None:  # type: ignore[no-untyped-def]
    references, legs, table = setup
    k = _first_flight(references)
    touchdown = int(table.next_touchdown[k])
    bounce = touchdown + 5  # 5 ms into the planned left support: both feet off the floor
    assert bounce < table.earliest_takeoff[bounce]
    modification = LandingModification(table, legs, references.dt_s, G)
    q, dq = modification.modify(
        bounce,
        bounce * references.dt_s,
        _base(references, bounce, dz=0.02),
        AIR,
        references.q_ref_rad[bounce],
        references.dq_ref_rad_s[bounce],
    )
    assert modification.shifts_s == []  # no flight started, no leg re-planned
    np.testing.assert_array_equal(q, references.q_ref_rad[bounce])
    np.testing.assert_array_equal(dq, references.dq_ref_rad_s[bounce])


def _fly_low(references, legs, table):  # type: ignore[no-untyped-def]
    """A flight from a 1 cm low takeoff, re-planned up to 10 steps before its touchdown."""
    k = _first_flight(references)
    modification = LandingModification(table, legs, references.dt_s, G)
    touchdown = int(table.next_touchdown[k])
    for j in range(k, touchdown - 10):
        modification.modify(
            j,
            j * references.dt_s,
            _base(references, j, dz=-0.01),
            AIR,
            references.q_ref_rad[j],
            references.dq_ref_rad_s[j],
        )
    return modification, touchdown - 10


def test_a_grazing_contact_is_no_touchdown(setup) -> None:  # type: ignore[no-untyped-def]
    references, legs, table = setup
    modification, j = _fly_low(references, legs, table)
    grazing = FootContacts(ContactReading(0.0, True), ContactReading(0.0, False))
    q, _ = modification.modify(
        j,
        j * references.dt_s,
        _base(references, j, dz=-0.01),
        grazing,
        references.q_ref_rad[j],
        references.dq_ref_rad_s[j],
    )
    knee = legs[0].chain.joint_indices[3]
    # Still re-planned: the left knee is not on its original reference.
    assert q[knee] != pytest.approx(references.q_ref_rad[j, knee], abs=1e-4)


def test_after_touchdown_the_leg_resumes_the_plan_by_the_takeoff(setup) -> None:  # type: ignore[no-untyped-def]
    references, legs, table = setup
    modification, j = _fly_low(references, legs, table)
    columns = list(legs[0].chain.joint_indices)
    replanned, _ = modification.modify(
        j - 1,
        (j - 1) * references.dt_s,
        _base(references, j - 1, dz=-0.01),
        AIR,
        references.q_ref_rad[j - 1],
        references.dq_ref_rad_s[j - 1],
    )
    loaded = FootContacts(ContactReading(500.0, True), ContactReading(0.0, False))
    q_ref, dq_ref = references.q_ref_rad, references.dq_ref_rad_s
    q, dq = modification.modify(
        j, j * references.dt_s, _base(references, j), loaded, q_ref[j], dq_ref[j]
    )
    end = int(table.next_takeoff[int(table.next_touchdown[_first_flight(references)])])
    offset = replanned[columns] - q_ref[j, columns]
    assert np.max(np.abs(offset)) > 1e-3  # [rad]: the landing really was re-planned
    # At the touchdown: the re-planned angles, moving at the planned rates less the
    # offset spread over the rest of the planned support.
    np.testing.assert_allclose(q[columns], replanned[columns], atol=1e-12)
    span_s = (end - j) * references.dt_s
    np.testing.assert_allclose(dq[columns], dq_ref[j, columns] - offset / span_s, atol=1e-12)
    # Halfway: half the offset left; at the planned takeoff: the original references.
    half = (j + end) // 2
    q_half, _ = modification.modify(
        half, half * references.dt_s, _base(references, half), loaded, q_ref[half], dq_ref[half]
    )
    share = (half - j) / (end - j)
    np.testing.assert_allclose(
        q_half[columns], q_ref[half, columns] + (1 - share) * offset, atol=1e-12
    )
    q_end, dq_end = modification.modify(
        end, end * references.dt_s, _base(references, end), loaded, q_ref[end], dq_ref[end]
    )
    np.testing.assert_array_equal(q_end, q_ref[end])
    np.testing.assert_array_equal(dq_end, dq_ref[end])
