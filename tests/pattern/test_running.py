import dataclasses

import numpy as np
import pytest

from runpattern.errors import ParameterError
from runpattern.pattern.running import RunningProblem, RunningSolution, generate_running_pattern
from runpattern.pattern.table import PATTERN_CSV_FLOAT_FORMAT, pattern_frame
from runpattern.pattern.trajectory import Pattern, Phase

G = 9.81


@pytest.fixture(scope="module")
def pattern(table1_solution: RunningSolution) -> Pattern:
    return generate_running_pattern(table1_solution)


def _edges(flag: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    change = np.diff(flag.astype(int))
    return np.flatnonzero(change == 1) + 1, np.flatnonzero(change == -1)


def test_phases_last_as_planned(pattern: Pattern, table1_problem: RunningProblem) -> None:
    dt = pattern.dt_s
    flight = pattern.phase == Phase.FLIGHT
    starts, ends = _edges(flight)
    lengths = [(e - s + 1) * dt for s, e in zip(starts, ends[ends >= starts[0]], strict=False)]
    # A flight spans T_flight minus one sample (its ends are shared with supports), ±1 sample.
    np.testing.assert_allclose(lengths, table1_problem.flight_time_s, atol=1.5 * dt)
    n_supports = 1 + table1_problem.ramp_steps + table1_problem.hold_steps
    assert len(starts) == n_supports - 1


def test_stance_foot_is_still_and_on_the_ground(pattern: Pattern) -> None:
    for pos, vel, contact in (
        (
            pattern.left_foot_position_in_world,
            pattern.left_foot_velocity_in_world,
            pattern.contact_left,
        ),
        (
            pattern.right_foot_position_in_world,
            pattern.right_foot_velocity_in_world,
            pattern.contact_right,
        ),
    ):
        assert np.all(pos[contact, 2] == 0.0)
        assert np.all(vel[contact] == 0.0)
        assert pos[:, 2].min() >= -1e-12  # [m] never below the floor


def test_swing_foot_leaves_and_lands_with_zero_velocity(pattern: Pattern) -> None:
    """At a contact edge the swing foot is at rest; one sample away its speed is bounded.

    Horizontally the swing is a cubic whose end acceleration is 6Δ/T², at most
    about 70 m/s² here (Δ ≤ 2 m over T = 0.42 s): ≤ 100 m/s² · dt one sample away.
    Vertically (the paper's leg-length sinusoid, then C–C') velocity and
    acceleration are zero at the edges, so the speed is jerk·dt²/2; the first lift
    from standstill (0.1 m within T_support/2) has the largest jerk, ≤ 6e4 m/s³.
    """
    dt = pattern.dt_s
    for vel, contact in (
        (pattern.left_foot_velocity_in_world, pattern.contact_left),
        (pattern.right_foot_velocity_in_world, pattern.contact_right),
    ):
        rises, falls = _edges(contact)
        for idx in np.concatenate([rises - 1, falls + 1]):
            assert np.abs(vel[idx, :2]).max() < 100.0 * dt  # [m/s]
            assert abs(vel[idx, 2]) < 6e4 * dt**2 / 2  # [m/s]


def test_swing_foot_stays_within_a_straight_leg(pattern: Pattern) -> None:
    """In steady running the trailing foot stays reachable: mass-to-sole distance in
    the sagittal plane below 0.68 m (0.662 m once settled, 0.673 m eight steps after
    this fixture's short ramp; HRP1's hip-to-ankle reach is 0.72 m; with the
    quintic swing it reached 0.74 m). The ramp's transient is the robot check's job."""
    steady = pattern.time_s > pattern.time_s[-1] - 1.2  # the last two strides [s]
    for foot in (pattern.left_foot_position_in_world, pattern.right_foot_position_in_world):
        relative = (foot - pattern.mass_position_in_world)[steady]
        assert np.hypot(relative[:, 0], relative[:, 2]).max() < 0.68  # [m]


def test_mass_velocity_and_acceleration_continuous_at_landing(pattern: Pattern) -> None:
    """Eq. 8: no jump of ż, z̈ (and ẋ, ẍ: the force is zero at touchdown)."""
    dt = pattern.dt_s
    flight = pattern.phase == Phase.FLIGHT
    _, landings = _edges(flight)
    vel, acc = pattern.mass_velocity_in_world, pattern.mass_acceleration_in_world
    for i in landings[landings + 2 < pattern.n_samples]:
        jump_v = np.abs(vel[i + 1] - vel[i])
        jump_a = np.abs(acc[i + 1] - acc[i])
        # Over one sample the velocity changes by |a|·dt ≤ g·dt, the acceleration by
        # jerk·dt, and the jerk at landing is bounded by αω³ (z) and c'·x (x): ≤ 400 m/s³.
        assert jump_v.max() < G * dt * 1.01 + 1e-12
        assert jump_a.max() < 400.0 * dt


def test_positions_integrate_velocities(pattern: Pattern) -> None:
    dt = pattern.dt_s
    for pos, vel in (
        (pattern.mass_position_in_world, pattern.mass_velocity_in_world),
        (pattern.mass_velocity_in_world, pattern.mass_acceleration_in_world),
        (pattern.left_foot_position_in_world, pattern.left_foot_velocity_in_world),
    ):
        trapezoid = pos[0] + np.concatenate(
            [[0 * vel[0]], np.cumsum((vel[1:] + vel[:-1]) / 2, 0) * dt]
        )
        # Trapezoid error over the whole pattern: ≤ T·max|jerk|·dt²/12, a few mm at most.
        np.testing.assert_allclose(trapezoid, pos, atol=5e-3)


def test_stride_averaged_force_is_mg(pattern: Pattern, table1_problem: RunningProblem) -> None:
    """Conservation: over whole steps the mean vertical force is m·g."""
    step = table1_problem.support_time_s + table1_problem.flight_time_s
    n = round(step / pattern.dt_s)
    force = pattern.ground_force_over_mg(G)[-4 * n :]
    assert force.mean() == pytest.approx(1.0, abs=2e-3)  # [m·g], sampling error of the mean
    assert force.min() >= -1e-9 and force.max() == pytest.approx(2.7612, abs=1e-3)


def test_takeoff_speed_settles_at_the_solved_steady_speed(
    pattern: Pattern, table1_solution: RunningSolution
) -> None:
    flight = pattern.phase == Phase.FLIGHT
    takeoffs, _ = _edges(flight)
    speeds = pattern.mass_velocity_in_world[takeoffs, 0]
    # |λ|^8 ≈ 0.02 after the ramp: the last takeoffs are within 2 % of the fixed point.
    assert speeds[-1] == pytest.approx(table1_solution.sagittal.steady_speed_m_s, rel=0.02)


def test_arm_swing_follows_eq24(pattern: Pattern) -> None:
    x = pattern.mass_position_in_world[:, 0]
    expected = -0.6 * (pattern.left_foot_position_in_world[:, 0] - x)
    np.testing.assert_allclose(pattern.left_wrist_x_in_waist, expected, atol=1e-15)


def test_same_problem_gives_the_same_csv_bytes(table1_problem: RunningProblem) -> None:
    def csv() -> bytes:
        frame = pattern_frame(generate_running_pattern(table1_problem.solve()))
        return frame.to_csv(index=False, float_format=PATTERN_CSV_FLOAT_FORMAT).encode()

    assert csv() == csv()


@pytest.mark.parametrize(
    ("change", "parameter"),
    [
        ({"speed_gain_m_per_m_s": 0.5}, "speed_gain_m_per_m_s"),  # |λ| ≥ 1
        ({"step_eigenvalue": 0.0}, "speed_gain_m_per_m_s/step_eigenvalue"),  # both given
        ({"speed_m_s": 9.0}, "speed_m_s"),  # steady touchdown beyond the leg
        ({"sample_period_s": 0.05}, "sample_period_s"),  # under 4 samples per flight
        ({"hold_steps": 0}, "hold_steps"),
    ],
)
def test_a_bad_problem_names_its_own_parameter(
    table1_problem: RunningProblem, change: dict[str, object], parameter: str
) -> None:
    problem = dataclasses.replace(table1_problem, **change)  # type: ignore[arg-type]
    with pytest.raises(ParameterError) as info:
        problem.check_constraints()
    assert info.value.parameter == parameter
    if "/" not in parameter:
        assert info.value.value == getattr(problem, parameter)
    assert str(info.value).startswith(f"{parameter} = ")
