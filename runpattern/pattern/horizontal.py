"""Horizontal balance in the support phase and the foot-placement law (eqs 11–22).

With zero torque at the contact point, F_x/F_z = x/z (eq. 11), so in the support
phase ẍ = c(τ)·x with c(τ) = (g − αω² sin θ)/(l0 + α sin θ), θ = θ_td + ωτ
(eq. 13), τ the time since touchdown. The dynamics are linear in (x, ẋ): the map
from touchdown to takeoff (eqs 15–16) is a 2×2 state-transition matrix J_Φ
(eq. 18), the same for every state, with det J_Φ = 1 (the system matrix has zero
trace). The same equation governs the lateral coordinate y.

The foot-placement law (eq. 14) sets the touchdown offset x_i' from the takeoff
speed: x_i' = −c·ẋ_f − k(ẋ_f − ẋ_d), with c = T_support/2 in the paper
(``RAIBERT``) or c = (Φ22 − 1)/Φ21, the exact neutral point of the pendulum
(``NEUTRAL``, an extension: the closed loop then settles exactly at ẋ_d).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

from ..side import Side
from .vertical import VerticalSolution

__all__ = [
    "FootPlacementLaw",
    "LateralOrbit",
    "SagittalControl",
    "SupportDynamics",
    "lateral_orbit",
]

FloatArray = NDArray[np.float64]

#: Relative and absolute tolerances of the support-phase integration (eq. 13).
INTEGRATION_RTOL = 1e-12
INTEGRATION_ATOL = 1e-14


class FootPlacementLaw(enum.Enum):
    """Neutral-point term of the foot-placement law (eq. 14)."""

    RAIBERT = "raibert"
    NEUTRAL = "neutral"


@dataclass(frozen=True)
class SupportDynamics:
    """Support-phase pendulum dynamics ẍ = c(τ)·x (eq. 13) for one vertical solution."""

    vertical: VerticalSolution

    def stiffness_per_s2(self, tau_s: FloatArray | float) -> FloatArray:
        """c(τ) = F_z/(m z) in [1/s²] at time τ since touchdown (eq. 13)."""
        v = self.vertical
        theta = v.support_start_phase_rad + v.omega_rad_s * np.asarray(tau_s, dtype=float)
        return (v.gravity_m_s2 - v.alpha_m * v.omega_rad_s**2 * np.sin(theta)) / (
            v.leg_length_m + v.alpha_m * np.sin(theta)
        )

    def _rhs(self, tau_s: float, y: FloatArray) -> FloatArray:
        c = float(self.stiffness_per_s2(tau_s))
        # y holds two solutions column-wise: [x1, x2, xd1, xd2].
        return np.array([y[2], y[3], c * y[0], c * y[1]])

    @cached_property
    def _fundamental_solution(self) -> Any:
        return solve_ivp(
            self._rhs,
            (0.0, self.vertical.support_time_s),
            np.array([1.0, 0.0, 0.0, 1.0]),
            method="DOP853",
            rtol=INTEGRATION_RTOL,
            atol=INTEGRATION_ATOL,
            dense_output=True,
        )

    def fundamental_matrix(self, tau_s: FloatArray) -> FloatArray:
        """Φ(τ) with [x, ẋ](τ) = Φ(τ)·[x_i, ẋ_i], shape (len(τ), 2, 2).

        Args:
            tau_s: Times since touchdown in [s], within [0, T_support].
        """
        tau = np.atleast_1d(np.asarray(tau_s, dtype=float))
        y = self._fundamental_solution.sol(tau)  # (4, n)
        return np.stack([y[0:2].T, y[2:4].T], axis=1)

    @cached_property
    def transition_matrix(self) -> FloatArray:
        """J_Φ (eq. 18): the support phase's state transition from touchdown to takeoff."""
        y_end = self._fundamental_solution.y[:, -1]
        return np.array([[y_end[0], y_end[1]], [y_end[2], y_end[3]]])

    def flow(self, position_m: float, velocity_m_s: float) -> tuple[float, float]:
        """Integrate eq. 13 over one support phase from a touchdown state (eqs 15–16).

        Args:
            position_m: x_i, mass relative to the foot at touchdown, in [m].
            velocity_m_s: ẋ_i at touchdown in [m/s].

        Returns:
            (x_f, ẋ_f) at takeoff, in [m] and [m/s].
        """

        def rhs(tau: float, s: FloatArray) -> FloatArray:
            return np.array([s[1], float(self.stiffness_per_s2(tau)) * s[0]])

        sol = solve_ivp(
            rhs,
            (0.0, self.vertical.support_time_s),
            np.array([position_m, velocity_m_s]),
            method="DOP853",
            rtol=INTEGRATION_RTOL,
            atol=INTEGRATION_ATOL,
        )
        return float(sol.y[0, -1]), float(sol.y[1, -1])


@dataclass(frozen=True)
class SagittalControl:
    """The sagittal foot-placement law and its step-to-step map (eqs 14, 19–22).

    Attributes:
        transition_matrix: J_Φ (eq. 18), dimensionless / [s] / [1/s] entries.
        support_time_s: T_support in [s].
        speed_gain_m_per_m_s: Feedback gain k_ẋ in [m/(m/s)].
        desired_speed_m_s: ẋ_d in [m/s].
        law: Neutral-point term of the placement law.
    """

    transition_matrix: FloatArray
    support_time_s: float
    speed_gain_m_per_m_s: float
    desired_speed_m_s: float
    law: FootPlacementLaw = FootPlacementLaw.RAIBERT

    @staticmethod
    def neutral_coefficient_s(
        transition_matrix: FloatArray, support_time_s: float, law: FootPlacementLaw
    ) -> float:
        """C of x_i' = −c·ẋ_f − k(ẋ_f − ẋ_d), in [s]."""
        if law is FootPlacementLaw.RAIBERT:
            return support_time_s / 2.0  # eq. 14 as written
        phi21, phi22 = transition_matrix[1]
        return float((phi22 - 1.0) / phi21)

    @property
    def neutral_s(self) -> float:
        """Neutral-point coefficient c in [s] for this law."""
        return self.neutral_coefficient_s(self.transition_matrix, self.support_time_s, self.law)

    @classmethod
    def gain_for_eigenvalue(
        cls,
        transition_matrix: FloatArray,
        support_time_s: float,
        eigenvalue: float,
        law: FootPlacementLaw = FootPlacementLaw.RAIBERT,
    ) -> float:
        """k_ẋ in [m/(m/s)] that puts the step map's nonzero eigenvalue at λ (eq. 22).

        K (eq. 20) has a zero first column, so K·J_Φ has rank one: its eigenvalues
        are 0 and trace(K·J_Φ) = Φ22 − (c + k)·Φ21, which is linear in k.
        """
        phi21, phi22 = transition_matrix[1]
        c = cls.neutral_coefficient_s(transition_matrix, support_time_s, law)
        return float((phi22 - eigenvalue) / phi21 - c)

    @classmethod
    def stable_gain_range(
        cls,
        transition_matrix: FloatArray,
        support_time_s: float,
        law: FootPlacementLaw = FootPlacementLaw.RAIBERT,
    ) -> tuple[float, float]:
        """Open interval of k_ẋ in [m/(m/s)] for which |λ| < 1 (eq. 22)."""
        ends = [
            cls.gain_for_eigenvalue(transition_matrix, support_time_s, lam, law)
            for lam in (1.0, -1.0)
        ]
        return (min(ends), max(ends))

    @property
    def gain_matrix(self) -> FloatArray:
        """K (eq. 20): placement law and speed conservation in flight."""
        return np.array([[0.0, -self.neutral_s - self.speed_gain_m_per_m_s], [0.0, 1.0]])

    @property
    def step_map(self) -> FloatArray:
        """K·J_Φ (eq. 21): deviation at one touchdown → deviation at the next."""
        return self.gain_matrix @ self.transition_matrix

    @property
    def eigenvalues(self) -> FloatArray:
        """Eigenvalues of K·J_Φ (eq. 22), sorted by modulus (0 first); real (rank one)."""
        lam = np.linalg.eigvals(self.step_map).real
        return np.asarray(lam[np.argsort(np.abs(lam))], dtype=float)

    @property
    def step_eigenvalue(self) -> float:
        """The nonzero eigenvalue λ = trace(K·J_Φ) of the step map."""
        return float(np.trace(self.step_map))

    @property
    def is_stable(self) -> bool:
        """Whether |λ| < 1 (eq. 22)."""
        return abs(self.step_eigenvalue) < 1.0

    def placement_m(self, takeoff_speed_m_s: float, desired_speed_m_s: float) -> float:
        """Next touchdown offset x_i' (mass relative to the foot) in [m] (eq. 14)."""
        k = self.speed_gain_m_per_m_s
        return -self.neutral_s * takeoff_speed_m_s - k * (takeoff_speed_m_s - desired_speed_m_s)

    @property
    def steady_speed_m_s(self) -> float:
        """Speed in [m/s] at which the closed loop settles (the fixed point of eq. 21).

        From ẋ* = Φ21·x_i* + Φ22·ẋ* with x_i* given by eq. 14:
        ẋ* = Φ21·k·ẋ_d / (1 − λ). Equals ẋ_d only for the NEUTRAL law.
        """
        phi21 = self.transition_matrix[1, 0]
        k = self.speed_gain_m_per_m_s
        return float(phi21 * k * self.desired_speed_m_s / (1.0 - self.step_eigenvalue))

    @property
    def touchdown_offset_m(self) -> float:
        """Steady touchdown offset x_i* in [m] (negative: the foot lands ahead of the mass)."""
        return self.placement_m(self.steady_speed_m_s, self.desired_speed_m_s)


@dataclass(frozen=True)
class LateralOrbit:
    """Periodic lateral sway with feet at ±width/2 ("the same method", section 2.3).

    In right support the mass enters at y = +d relative to the foot moving at −v,
    and leaves at (+d, +v); it flies for T_flight and lands at −d relative to the
    left foot, the mirror image. The placement law
    y_i' = −(1 + Φ22)/Φ21·ẏ_f − k_y(ẏ_f − s·v) (s = +1 landing on the left foot)
    keeps that orbit; its step eigenvalue is λ_y = −1 − k_y·Φ21.

    Attributes:
        inset_m: d, touchdown offset of the mass inside the stance foot in [m].
        speed_m_s: v, lateral speed at touchdown and takeoff in [m/s].
        gain_m_per_m_s: k_y in [m/(m/s)].
        transition_matrix: J_Φ of the support phase.
    """

    inset_m: float
    speed_m_s: float
    gain_m_per_m_s: float
    transition_matrix: FloatArray

    @property
    def step_eigenvalue(self) -> float:
        """λ_y = −1 − k_y·Φ21 of the lateral step map (mirrored coordinates)."""
        return float(-1.0 - self.gain_m_per_m_s * self.transition_matrix[1, 0])

    def placement_m(self, takeoff_speed_m_s: float, landing_side: Side) -> float:
        """Next lateral touchdown offset y_i' (mass relative to the foot) in [m].

        Args:
            takeoff_speed_m_s: ẏ_f in [m/s].
            landing_side: The foot that lands next.
        """
        phi21, phi22 = self.transition_matrix[1]
        symmetric = -(1.0 + phi22) / phi21 * takeoff_speed_m_s
        nominal_speed = landing_side.lateral_sign * self.speed_m_s
        return float(symmetric - self.gain_m_per_m_s * (takeoff_speed_m_s - nominal_speed))


def lateral_orbit(
    transition_matrix: FloatArray, flight_time_s: float, step_width_m: float, eigenvalue: float
) -> LateralOrbit:
    """The symmetric lateral orbit for feet ``step_width_m`` apart.

    Args:
        transition_matrix: J_Φ of the support phase.
        flight_time_s: T_flight in [s].
        step_width_m: Lateral distance between the feet in [m].
        eigenvalue: Desired lateral step eigenvalue λ_y, |λ_y| < 1.

    Returns:
        The orbit: d solves 2d + v·T_flight = width with v = Φ21·d/(1 + Φ22).
    """
    phi21, phi22 = transition_matrix[1]
    inset = step_width_m / (2.0 + flight_time_s * phi21 / (1.0 + phi22))
    speed = phi21 * inset / (1.0 + phi22)
    gain = -(1.0 + eigenvalue) / phi21
    return LateralOrbit(
        inset_m=float(inset),
        speed_m_s=float(speed),
        gain_m_per_m_s=float(gain),
        transition_matrix=transition_matrix,
    )
