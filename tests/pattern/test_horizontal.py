import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runpattern.pattern.horizontal import (
    FootPlacementLaw,
    SagittalControl,
    SupportDynamics,
    lateral_orbit,
)
from runpattern.pattern.vertical import solve_vertical
from runpattern.side import Side

G = 9.81


@pytest.fixture(scope="module")
def dynamics() -> SupportDynamics:
    return SupportDynamics(solve_vertical(0.12, 0.18, 0.521, G))


def test_transition_matrix_matches_finite_differences(dynamics: SupportDynamics) -> None:
    rng = np.random.default_rng(20261212)
    J = dynamics.transition_matrix
    h = 1e-4  # [m] and [m/s]; eq. 13 is linear, so central differences are exact up to rounding
    for _ in range(3):
        x0, v0 = rng.uniform(-0.3, 0.0), rng.uniform(0.0, 3.5)
        columns = []
        for dx, dv in ((h, 0.0), (0.0, h)):
            plus = np.array(dynamics.flow(x0 + dx, v0 + dv))
            minus = np.array(dynamics.flow(x0 - dx, v0 - dv))
            columns.append((plus - minus) / (2 * h))
        fd = np.column_stack(columns)
        np.testing.assert_allclose(fd, J, atol=1e-7)  # entries in [1], [s], [1/s]


def test_determinant_is_one(dynamics: SupportDynamics) -> None:
    # Liouville: the system matrix [[0, 1], [c, 0]] has zero trace.
    assert np.linalg.det(dynamics.transition_matrix) == pytest.approx(1.0, abs=1e-10)


def test_time_symmetric_support_has_equal_diagonal(dynamics: SupportDynamics) -> None:
    J = dynamics.transition_matrix
    assert J[0, 0] == pytest.approx(J[1, 1], abs=1e-10)


def test_table1_gain_eigenvalues(dynamics: SupportDynamics) -> None:
    J = dynamics.transition_matrix
    control = SagittalControl(J, 0.18, 0.24, 3.3)
    K = np.array([[0.0, -0.09 - 0.24], [0.0, 1.0]])  # eq. 20 by hand
    np.testing.assert_allclose(control.gain_matrix, K, atol=1e-15)
    by_numpy = np.sort(np.linalg.eigvals(K @ J).real)
    np.testing.assert_allclose(np.sort(control.eigenvalues.real), by_numpy, atol=1e-12)
    # Rank one: eigenvalues 0 and trace = Φ22 − (T_s/2 + k) Φ21.
    assert abs(control.eigenvalues[0]) < 1e-12
    assert control.step_eigenvalue == pytest.approx(J[1, 1] - 0.33 * J[1, 0], abs=1e-12)
    assert control.is_stable
    low, high = SagittalControl.stable_gain_range(J, 0.18)
    assert low < 0.24 < high


def test_steady_speed_is_the_fixed_point_of_the_iterated_map(dynamics: SupportDynamics) -> None:
    J = dynamics.transition_matrix
    control = SagittalControl(J, 0.18, 0.24, 3.3)
    state = np.array([0.0, 0.0])
    for _ in range(60):  # |λ|^60 ≈ 3e-13
        _, v_f = J @ state
        state = np.array([control.placement_m(v_f, 3.3), v_f])
    assert state[1] == pytest.approx(control.steady_speed_m_s, abs=1e-9)  # [m/s]
    assert state[0] == pytest.approx(control.touchdown_offset_m, abs=1e-9)  # [m]
    assert control.steady_speed_m_s != pytest.approx(3.3, abs=0.01)  # eq. 14 as written misses ẋ_d


def test_neutral_law_settles_at_the_desired_speed(dynamics: SupportDynamics) -> None:
    J = dynamics.transition_matrix
    k = SagittalControl.gain_for_eigenvalue(J, 0.18, 0.2, FootPlacementLaw.NEUTRAL)
    control = SagittalControl(J, 0.18, k, 3.3, FootPlacementLaw.NEUTRAL)
    assert control.step_eigenvalue == pytest.approx(0.2, abs=1e-12)
    assert control.steady_speed_m_s == pytest.approx(3.3, abs=1e-12)
    # Touchdown offset at the fixed point is symmetric: the mass leaves at −x_i.
    x_f, v_f = J @ np.array([control.touchdown_offset_m, 3.3])
    assert x_f == pytest.approx(-control.touchdown_offset_m, abs=1e-12)
    assert v_f == pytest.approx(3.3, abs=1e-12)


@settings(max_examples=40, deadline=None)
@given(
    flight=st.floats(0.03, 0.4),
    support=st.floats(0.08, 0.5),
    leg=st.floats(0.3, 1.2),
    eigenvalue=st.floats(-0.95, 0.95),
    law=st.sampled_from(list(FootPlacementLaw)),
)
def test_property_gain_from_eigenvalue_round_trips(
    flight: float, support: float, leg: float, eigenvalue: float, law: FootPlacementLaw
) -> None:
    dyn = SupportDynamics(solve_vertical(flight, support, leg, G))
    J = dyn.transition_matrix
    assert np.linalg.det(J) == pytest.approx(1.0, abs=1e-9)
    k = SagittalControl.gain_for_eigenvalue(J, support, eigenvalue, law)
    control = SagittalControl(J, support, k, 2.0, law)
    assert control.step_eigenvalue == pytest.approx(eigenvalue, abs=1e-9)
    low, high = SagittalControl.stable_gain_range(J, support, law)
    assert low < k < high
    for edge in (low, high):
        assert abs(SagittalControl(J, support, edge, 2.0, law).step_eigenvalue) == pytest.approx(
            1.0, abs=1e-9
        )


def test_lateral_orbit_is_periodic_and_fits_the_step_width(dynamics: SupportDynamics) -> None:
    J = dynamics.transition_matrix
    orbit = lateral_orbit(J, 0.12, 0.2, 0.0)
    d, v = orbit.inset_m, orbit.speed_m_s
    y_f, yd_f = J @ np.array([d, -v])  # right support: enter at (+d, −v)
    assert y_f == pytest.approx(d, abs=1e-12)  # leaves at (+d, +v)
    assert yd_f == pytest.approx(v, abs=1e-12)
    assert 2 * d + v * 0.12 == pytest.approx(0.2, abs=1e-12)  # feet ±0.1 m apart
    # Landing on the left foot at the nominal speed puts the mass at −d.
    assert orbit.placement_m(v, landing_side=Side.LEFT) == pytest.approx(-d, abs=1e-12)
    # docs/pattern.md: about 0.09 m inset and 0.2 m/s sideways worked for this gait.
    assert 0.07 < d < 0.1
    assert 0.15 < v < 0.3


def test_lateral_feedback_converges_with_its_eigenvalue(dynamics: SupportDynamics) -> None:
    J = dynamics.transition_matrix
    orbit = lateral_orbit(J, 0.12, 0.2, 0.5)
    assert orbit.step_eigenvalue == pytest.approx(0.5, abs=1e-12)
    state, side, errors = np.array([0.1, -0.35]), Side.LEFT, []
    for _ in range(12):
        _, yd_f = J @ state
        errors.append(abs(yd_f) - orbit.speed_m_s)
        state = np.array([orbit.placement_m(yd_f, side), yd_f])
        side = side.other
    ratios = np.array(errors[2:]) / np.array(errors[1:-1])
    np.testing.assert_allclose(np.abs(ratios), 0.5, atol=1e-6)
