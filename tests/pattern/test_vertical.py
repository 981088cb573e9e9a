import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runpattern.errors import ParameterError
from runpattern.pattern.vertical import solve_vertical

G = 9.81


def test_table1_alpha_omega() -> None:
    s = solve_vertical(0.12, 0.18, 0.521, G)
    # Table 1 prints α = 0.0296 m and ω = 24.2 rad/s: the tolerances are half its last digit.
    assert s.alpha_m == pytest.approx(0.0296, abs=0.00005)
    assert s.omega_rad_s == pytest.approx(24.2, abs=0.05)


def test_table1_derived_quantities_by_hand() -> None:
    s = solve_vertical(0.12, 0.18, 0.521, G)
    # ż_A = g T_flight / 2 (eq. 6) exactly; φ_delay = T_f − π/ω + 2φ_A (eq. 8).
    assert s.takeoff_speed_m_s == pytest.approx(G * 0.12 / 2, abs=1e-12)  # [m/s]
    expected_delay = 0.12 - math.pi / s.omega_rad_s + 2 * s.takeoff_phase_s
    assert s.delay_s == pytest.approx(expected_delay, abs=1e-15)  # [s]
    assert s.peak_force_over_mg == pytest.approx(1 + s.alpha_m * s.omega_rad_s**2 / G)
    assert s.leg_length_range_m == pytest.approx((0.521 - s.alpha_m, 0.521 + s.alpha_m))


def test_table1_residuals_below_1e_10() -> None:
    residuals = solve_vertical(0.12, 0.18, 0.521, G).residuals()
    assert set(residuals) == {"eq3", "eq4", "eq6", "eq9"}
    for name, value in residuals.items():
        assert abs(value) < 1e-10, name  # [s] or [m/s]


def test_landing_is_smooth_eq8() -> None:
    """The landing leg's sinusoid (eq. 7) meets the ballistic flight in height,
    speed and acceleration at t = φ_A + T_flight."""
    s = solve_vertical(0.12, 0.18, 0.521, G)
    a, w = s.alpha_m, s.omega_rad_s
    t_land = s.takeoff_phase_s + s.flight_time_s
    theta = w * (t_land - s.delay_s)
    assert s.leg_length_m + a * math.sin(theta) == pytest.approx(s.takeoff_height_m, abs=1e-12)
    assert a * w * math.cos(theta) == pytest.approx(-s.takeoff_speed_m_s, abs=1e-12)
    assert -a * w**2 * math.sin(theta) == pytest.approx(-G, abs=1e-10)


@settings(max_examples=200, deadline=None)
@given(
    flight=st.floats(0.01, 1.0),
    support=st.floats(0.05, 1.0),
    leg=st.floats(0.2, 1.5),
    gravity=st.floats(1.0, 30.0),
)
def test_property_any_positive_pair_is_solved(
    flight: float, support: float, leg: float, gravity: float
) -> None:
    s = solve_vertical(flight, support, leg, gravity)
    assert 0 < s.omega_rad_s * s.takeoff_phase_s < math.pi / 2
    assert s.alpha_m * s.omega_rad_s**2 > gravity  # the foot must leave the ground
    for name, value in s.residuals().items():
        assert abs(value) < 1e-10 * max(1.0, support), name


@pytest.mark.parametrize(
    ("args", "field"),
    [
        ((0.0, 0.18, 0.5, G), "flight_time_s"),
        ((0.1, -0.18, 0.5, G), "support_time_s"),
        ((0.1, 0.18, float("nan"), G), "leg_length_m"),
        ((0.1, 0.18, 0.5, float("inf")), "gravity_m_s2"),
    ],
)
def test_bad_values_name_the_parameter(args: tuple[float, ...], field: str) -> None:
    with pytest.raises(ParameterError) as info:
        solve_vertical(*args)
    assert info.value.parameter == field
