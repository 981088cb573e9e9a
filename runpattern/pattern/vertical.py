"""Vertical hopping of the two-legged pendulum: takeoff, flight, landing (eqs 1–10).

The leg length follows l = l0 + α sin ωt (eq. 1). The foot leaves the ground when
the reaction force m(g − αω² sin ωt) (eq. 2) reaches zero, at ωφ_A = asin(g/αω²)
(eq. 3), with vertical speed ż_A (eq. 4); the flight lasts 2ż_A/g (eq. 6), the
support π/ω + 2φ_A (eq. 9).

Inverse problem: with u = ωφ_A ∈ (0, π/2), eqs 3, 4, 6 and 9 give
T_flight / T_support = 2 cot(u) / (π + 2u), strictly decreasing from +∞ to 0 on
that interval. Every positive pair (T_flight, T_support) therefore has exactly
one solution, found here by a bracketed root search that cannot fail (the paper
used Newton's method on the two equations).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

from ..errors import ParameterError

__all__ = ["VerticalSolution", "solve_vertical"]

#: Absolute tolerance of the bracketed solve on u = ωφ_A, in [rad].
PHASE_TOLERANCE_RAD = 1e-15
#: Margin kept from the ends of the bracket (0, π/2), in [rad]; the ratio is finite there.
BRACKET_MARGIN_RAD = 1e-12
#: Relative tolerance of the bracketed solve (4 machine epsilons, the least brentq accepts).
PHASE_RELATIVE_TOLERANCE = 4.0 * 2.220446049250313e-16
#: Iteration cap of the bracketed solve; brentq needs ~50 at most on this smooth function.
MAX_ITERATIONS = 500


@dataclass(frozen=True)
class VerticalSolution:
    """The vertical element of a running pattern.

    Attributes:
        leg_length_m: Neutral leg length l0 in [m].
        alpha_m: Amplitude α of the leg-length oscillation in [m] (eq. 1).
        omega_rad_s: Frequency ω in [rad/s] (eq. 1).
        gravity_m_s2: Gravity g in [m/s²].
        flight_time_s: T_flight in [s] (eq. 6).
        support_time_s: T_support in [s] (eq. 9).
    """

    leg_length_m: float
    alpha_m: float
    omega_rad_s: float
    gravity_m_s2: float
    flight_time_s: float
    support_time_s: float

    @property
    def takeoff_phase_s(self) -> float:
        """Liftoff timing φ_A in [s] (eq. 3)."""
        ratio = self.gravity_m_s2 / (self.alpha_m * self.omega_rad_s**2)
        return math.asin(ratio) / self.omega_rad_s

    @property
    def takeoff_speed_m_s(self) -> float:
        """Vertical speed at takeoff ż_A in [m/s] (eq. 4)."""
        return self.alpha_m * self.omega_rad_s * math.cos(self.omega_rad_s * self.takeoff_phase_s)

    @property
    def delay_s(self) -> float:
        """φ_delay in [s]: the other leg's phase lag that makes landing smooth (eq. 8)."""
        return self.flight_time_s - 2.0 * (
            math.pi / (2.0 * self.omega_rad_s) - self.takeoff_phase_s
        )

    @property
    def step_period_s(self) -> float:
        """One step (support + flight) in [s]; a stride is two steps."""
        return self.support_time_s + self.flight_time_s

    @property
    def takeoff_height_m(self) -> float:
        """Mass height at takeoff and landing, l0 + α sin(ωφ_A), in [m]."""
        return self.leg_length_m + self.alpha_m * math.sin(self.omega_rad_s * self.takeoff_phase_s)

    @property
    def leg_length_range_m(self) -> tuple[float, float]:
        """(min, max) of the leg length l0 ∓ α over a cycle, in [m]."""
        return (self.leg_length_m - self.alpha_m, self.leg_length_m + self.alpha_m)

    @property
    def peak_force_over_mg(self) -> float:
        """Peak vertical ground force m(g + αω²) over m·g (eq. 2 at mid-support)."""
        return 1.0 + self.alpha_m * self.omega_rad_s**2 / self.gravity_m_s2

    @property
    def support_start_phase_rad(self) -> float:
        """Phase ωt of eq. 1 at touchdown, π − ωφ_A, in [rad] (start of eq. 13's interval)."""
        return math.pi - self.omega_rad_s * self.takeoff_phase_s

    def residuals(self) -> dict[str, float]:
        """Residuals of eqs 3, 4, 6 and 9 for this solution, in their own units.

        Returns:
            Mapping from equation label to residual: ``eq3`` in [s], ``eq4`` in
            [m/s], ``eq6`` and ``eq9`` in [s]. All are ~1e-16 for a converged solve.
        """
        g, a, w = self.gravity_m_s2, self.alpha_m, self.omega_rad_s
        phi = self.takeoff_phase_s
        zdot = self.takeoff_speed_m_s
        return {
            # eq. 3: the force (eq. 2) vanishes at φ_A.
            "eq3": (g - a * w**2 * math.sin(w * phi)) / (a * w**2),
            # eq. 4: the two closed forms of ż_A agree.
            "eq4": zdot - math.sqrt((a * w) ** 2 - (g / w) ** 2),
            "eq6": self.flight_time_s - 2.0 * zdot / g,
            "eq9": self.support_time_s - (math.pi / w + 2.0 * phi),
        }


def _flight_support_ratio(u_rad: float) -> float:
    """T_flight / T_support as a function of u = ωφ_A (eqs 3, 4, 6, 9 combined)."""
    return 2.0 / (math.tan(u_rad) * (math.pi + 2.0 * u_rad))


def solve_vertical(
    flight_time_s: float,
    support_time_s: float,
    leg_length_m: float,
    gravity_m_s2: float,
) -> VerticalSolution:
    """Find α and ω that give the requested flight and support times.

    Args:
        flight_time_s: T_flight in [s], > 0.
        support_time_s: T_support in [s], > 0.
        leg_length_m: Neutral leg length l0 in [m], > 0.
        gravity_m_s2: Gravity g in [m/s²], > 0.

    Returns:
        The unique solution (α, ω) and the quantities derived from it.

    Raises:
        ParameterError: If a time, the length or gravity is not a positive finite
            number (naming the argument, e.g. ``flight_time_s``).
    """
    for name, value in (
        ("flight_time_s", flight_time_s),
        ("support_time_s", support_time_s),
        ("leg_length_m", leg_length_m),
        ("gravity_m_s2", gravity_m_s2),
    ):
        if not (math.isfinite(value) and value > 0.0):
            raise ParameterError(name, value, "must be a positive finite number")
    target = flight_time_s / support_time_s
    lo, hi = BRACKET_MARGIN_RAD, math.pi / 2.0 - BRACKET_MARGIN_RAD
    # The ratio falls monotonically from +inf to 0 on (0, π/2): the bracket always holds a root.
    u = brentq(
        lambda x: _flight_support_ratio(x) - target,
        lo,
        hi,
        xtol=PHASE_TOLERANCE_RAD,
        rtol=PHASE_RELATIVE_TOLERANCE,
        maxiter=MAX_ITERATIONS,
    )
    omega = (math.pi + 2.0 * u) / support_time_s  # eq. 9
    alpha = gravity_m_s2 / (omega**2 * math.sin(u))  # eq. 3
    return VerticalSolution(
        leg_length_m=leg_length_m,
        alpha_m=alpha,
        omega_rad_s=omega,
        gravity_m_s2=gravity_m_s2,
        flight_time_s=flight_time_s,
        support_time_s=support_time_s,
    )
