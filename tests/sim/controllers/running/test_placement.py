"""Foot placement of the stabilised controller: the paper's laws on the measured CoM."""

from __future__ import annotations

import numpy as np
import pytest

from runpattern.pattern.running import RunningProblem, RunningSolution
from runpattern.side import Side
from runpattern.sim.controllers.running.placement import PlacementPlanner

OFFSET_M = 0.27
DT_S = 1e-3


@pytest.fixture(scope="module")
def solution() -> RunningSolution:
    # Table 1 of the paper (configs/hrp1_run.yaml).
    return RunningProblem(
        speed_m_s=3.3,
        support_time_s=0.18,
        flight_time_s=0.12,
        leg_length_m=0.521,
        speed_gain_m_per_m_s=0.24,
    ).solve()


@pytest.fixture(scope="module")
def planner(solution: RunningSolution) -> PlacementPlanner:
    return PlacementPlanner(solution, OFFSET_M, DT_S)


def test_sagittal_offset_is_eq_14_by_hand(planner: PlacementPlanner) -> None:
    # x_i' = −(T_s/2)·ẋ_f − k(ẋ_f − ẋ_d) = −0.09·3.0 − 0.24·(3.0 − 3.3) = −0.198 m.
    offsets = planner.offsets_m(np.array([3.0, 0.0]), 3.3, landing_side=Side.LEFT)
    assert offsets[0] == pytest.approx(-0.198, abs=1e-12)


def test_lateral_offsets_keep_the_symmetric_orbit(planner: PlacementPlanner, solution) -> None:
    lateral = solution.lateral
    # Leaving the right foot moving left at +v, the mass lands d inside the left foot (y_i = −d).
    left = planner.offsets_m(np.array([3.3, lateral.speed_m_s]), 3.3, landing_side=Side.LEFT)
    right = planner.offsets_m(np.array([3.3, -lateral.speed_m_s]), 3.3, landing_side=Side.RIGHT)
    assert left[1] == pytest.approx(-lateral.inset_m, abs=1e-12)
    assert right[1] == pytest.approx(lateral.inset_m, abs=1e-12)


def test_lateral_feedback_places_the_foot_further_out_when_faster(solution) -> None:
    planner = PlacementPlanner(solution, OFFSET_M, DT_S)
    flipped = PlacementPlanner(solution, OFFSET_M, DT_S, lateral_feedback_sign=-1.0)
    v = solution.lateral.speed_m_s
    slope = (
        planner.offsets_m(np.array([0.0, v + 0.1]), 0.0, Side.LEFT)[1]
        - planner.offsets_m(np.array([0.0, v]), 0.0, Side.LEFT)[1]
    ) / 0.1
    phi21, phi22 = solution.dynamics.transition_matrix[1]
    k_y = solution.lateral.gain_m_per_m_s
    # dy_i'/dẏ = −(1 + Φ22)/Φ21 − k_y: faster leftward, foot further left (y_i' more negative).
    assert slope == pytest.approx(-(1 + phi22) / phi21 - k_y, rel=1e-9)
    assert slope < 0.0
    flipped_slope = (
        flipped.offsets_m(np.array([0.0, v + 0.1]), 0.0, Side.LEFT)[1]
        - flipped.offsets_m(np.array([0.0, v]), 0.0, Side.LEFT)[1]
    ) / 0.1
    assert flipped_slope == pytest.approx(-(1 + phi22) / phi21 + k_y, rel=1e-9)


def test_takeoff_state_uses_the_pendulum_transition(planner: PlacementPlanner, solution) -> None:
    J = solution.dynamics.transition_matrix
    state = np.array([-0.2, 3.1])
    position, velocity = planner.takeoff_state(
        np.array([state[0], 0.0]), np.array([state[1], 0.0]), 0.0
    )
    # From touchdown the remaining support is J_Φ itself (eq. 18), integration tolerance 1e-9.
    np.testing.assert_allclose([position[0], velocity[0]], J @ state, atol=1e-9)
    at_end = planner.takeoff_state(np.array([0.1, 0.0]), np.array([3.0, 0.0]), 0.18)
    np.testing.assert_allclose([at_end[0][0], at_end[1][0]], [0.1, 3.0], atol=1e-9)


def test_takeoff_state_is_consistent_along_the_support(planner: PlacementPlanner, solution) -> None:
    phi = solution.dynamics.fundamental_matrix(np.array([0.06]))[0]
    entry = np.array([-0.25, 3.2])
    mid = phi @ entry
    from_entry = planner.takeoff_state(np.array([entry[0], 0.0]), np.array([entry[1], 0.0]), 0.0)
    from_mid = planner.takeoff_state(np.array([mid[0], 0.0]), np.array([mid[1], 0.0]), 0.06)
    # Same trajectory seen from two instants: same takeoff (integration tolerance, 1e-8).
    np.testing.assert_allclose(from_mid[0], from_entry[0], atol=1e-8)
    np.testing.assert_allclose(from_mid[1], from_entry[1], atol=1e-8)


def test_ballistic_flight_time_by_hand(planner: PlacementPlanner) -> None:
    z_td = planner.touchdown_com_height_m
    # Leaving the touchdown height upward at ż: back at it after 2ż/g.
    assert planner.flight_time_s(z_td, 0.5886) == pytest.approx(2 * 0.5886 / 9.81, rel=1e-12)
    # Already below it and falling: no flight left.
    assert planner.flight_time_s(z_td - 0.01, -1.0) == 0.0


def test_predicted_foot_lands_at_the_placement_offset(planner: PlacementPlanner) -> None:
    com = np.array([1.0, 0.02, planner.touchdown_com_height_m + 0.01])
    velocity = np.array([3.2, 0.22, 0.1])
    prediction = planner.predict_from_flight(com, velocity, 3.3, landing_side=Side.LEFT)
    offsets = planner.offsets_m(velocity[:2], 3.3, Side.LEFT)
    np.testing.assert_allclose(
        prediction.com_at_touchdown_in_world[:2] - prediction.foot_in_world[:2], offsets, atol=1e-12
    )
    assert prediction.com_at_touchdown_in_world[2] == pytest.approx(
        planner.touchdown_com_height_m, abs=1e-12
    )


def test_commanded_speed_ramps_like_the_pattern(solution) -> None:
    planner = PlacementPlanner(solution, OFFSET_M, DT_S, speed_scale=1.1)
    # Ramp over 10 steps (pattern.ramp_steps), then hold ẋ_d, times the scale.
    assert planner.desired_speed_m_s(0) == pytest.approx(1.1 * 3.3 / 10)
    assert planner.desired_speed_m_s(9) == pytest.approx(1.1 * 3.3)
    assert planner.desired_speed_m_s(30) == pytest.approx(1.1 * 3.3)
