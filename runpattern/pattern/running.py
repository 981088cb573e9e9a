"""The running problem, its solution, and the running pattern from standstill (section 2).

:class:`RunningProblem` holds what a designer asks for (Table 1 of the paper and
the pattern's timing); it checks itself (:meth:`RunningProblem.check_constraints`)
and solves into a :class:`RunningSolution` (vertical α, ω; J_Φ, K, k_ẋ, λ; the
lateral orbit). :func:`generate_running_pattern` turns a solution into a
:class:`~runpattern.pattern.trajectory.Pattern`:

1. Start: both feet on the ground; the mass moves smoothly (quintic) from rest at
   the neutral height to the mid-support state of a right support (lowest point,
   l0 − α, with the lateral offset of the orbit).
2. Steps: support (eqs 1, 13), flight (ballistic), support on the other foot with
   the leg phase delayed by φ_delay (eqs 7–10), each touchdown placed by the
   foot-placement law (eq. 14) aimed at a desired speed that ramps up from 0 to
   ẋ_d over ``ramp_steps`` steps and then holds.
3. Feet: the stance foot is fixed; a swing foot's height follows z_mass − l with
   the paper's leg-length sinusoid during the flight phases next to its stance
   (eqs 5, 10), so it leaves and touches the ground with zero velocity and
   acceleration, and is interpolated in between (C–C', section 2.2) to clear the
   floor by ``swing_height``; horizontally it moves rest to rest (quintic).
4. Arms: wrist x relative to the waist = k_arm × foot x relative to the waist (eq. 24).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from ..side import SIDES, Side
from .footsteps import DEFAULT_STEP_WIDTH_M
from .horizontal import (
    FootPlacementLaw,
    LateralOrbit,
    SagittalControl,
    SupportDynamics,
    lateral_orbit,
)
from .splines import bump, cubic_rest_to_rest, quintic_hermite
from .trajectory import GaitKind, Pattern, Phase
from .vertical import VerticalSolution, solve_vertical

__all__ = ["RunningProblem", "RunningSolution", "generate_running_pattern"]

FloatArray = NDArray[np.float64]

#: Tolerance when snapping times to the sample grid, in [s].
TIME_EPSILON_S = 1e-9
#: Lateral eigenvalues must stay this far inside the unit circle (|λ| < 1).
UNIT_CIRCLE = 1.0

#: Gravity g when none is given, in [m/s²].
DEFAULT_GRAVITY_M_S2 = 9.81
#: Wrist-to-foot gain k_arm of eq. 24 (dimensionless), the paper's value.
DEFAULT_ARM_SWING_GAIN = -0.6
#: Lateral step eigenvalue λ_y (dimensionless): 0 settles the sway in one step.
DEFAULT_LATERAL_STEP_EIGENVALUE = 0.0
#: Swing-foot clearance at mid-swing, in [m].
DEFAULT_SWING_HEIGHT_M = 0.1
#: Steps over which the desired speed ramps from 0 to ẋ_d.
DEFAULT_RAMP_STEPS = 10
#: Steps held at ẋ_d after the ramp.
DEFAULT_HOLD_STEPS = 40
#: Standstill to the first support, in [s].
DEFAULT_START_TIME_S = 0.5
#: Sampling period of the pattern, in [s] (1 kHz).
DEFAULT_SAMPLE_PERIOD_S = 1e-3


@dataclass(frozen=True)
class RunningProblem:
    """A running request: the paper's Table 1 plus the pattern's timing.

    Attributes:
        speed_m_s: Desired running speed ẋ_d in [m/s], ≥ 0.
        support_time_s: T_support in [s].
        flight_time_s: T_flight in [s].
        leg_length_m: Neutral leg length l0 in [m].
        gravity_m_s2: Gravity g in [m/s²].
        speed_gain_m_per_m_s: k_ẋ in [m/(m/s)], or None when ``step_eigenvalue`` is given.
        step_eigenvalue: Desired λ of the step map (eq. 22), or None when the gain is given.
        arm_swing_gain: k_arm of eq. 24 (dimensionless).
        foot_placement: Neutral-point term of eq. 14.
        step_width_m: Lateral distance between the feet in [m].
        lateral_step_eigenvalue: Desired λ_y of the lateral step map.
        swing_height_m: Clearance of the swing foot at mid-swing in [m].
        ramp_steps: Steps over which the desired speed ramps from 0 to ẋ_d.
        hold_steps: Steps run at ẋ_d after the ramp.
        start_time_s: Duration of the start from standstill in [s].
        sample_period_s: Sampling period of the pattern in [s].
    """

    speed_m_s: float
    support_time_s: float
    flight_time_s: float
    leg_length_m: float
    gravity_m_s2: float = DEFAULT_GRAVITY_M_S2
    speed_gain_m_per_m_s: float | None = None
    step_eigenvalue: float | None = None
    arm_swing_gain: float = DEFAULT_ARM_SWING_GAIN
    foot_placement: FootPlacementLaw = FootPlacementLaw.RAIBERT
    step_width_m: float = DEFAULT_STEP_WIDTH_M
    lateral_step_eigenvalue: float = DEFAULT_LATERAL_STEP_EIGENVALUE
    swing_height_m: float = DEFAULT_SWING_HEIGHT_M
    ramp_steps: int = DEFAULT_RAMP_STEPS
    hold_steps: int = DEFAULT_HOLD_STEPS
    start_time_s: float = DEFAULT_START_TIME_S
    sample_period_s: float = DEFAULT_SAMPLE_PERIOD_S

    def _error(self, attribute: str, reason: str) -> ParameterError:
        return ParameterError(attribute, getattr(self, attribute), reason)

    def check_constraints(self) -> None:
        """Check every value and the cross-field conditions before any work.

        Raises:
            ParameterError: Naming the parameter and value of the first violation.
        """
        self._check_values()
        self._check_gain_choice()
        solution = self._solve_unchecked()
        self._check_stability(solution)
        offset = abs(solution.sagittal.touchdown_offset_m)
        if offset >= self.leg_length_m:
            raise self._error(
                "speed_m_s",
                f"steady touchdown offset |x_i| = {offset:.3f} m exceeds the leg length "
                f"l0 = {self.leg_length_m:.3f} m",
            )

    def _check_values(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, float) and not math.isfinite(value):
                raise self._error(f.name, "must be a finite number")
        positive = (
            "support_time_s",
            "flight_time_s",
            "leg_length_m",
            "gravity_m_s2",
            "step_width_m",
            "swing_height_m",
            "start_time_s",
            "sample_period_s",
        )
        for name in positive:
            if not getattr(self, name) > 0.0:
                raise self._error(name, "must be positive")
        if self.speed_m_s < 0.0:
            raise self._error("speed_m_s", "must be zero or positive")
        for name in ("ramp_steps", "hold_steps"):
            if getattr(self, name) < 1:
                raise self._error(name, "must be at least 1")
        if abs(self.lateral_step_eigenvalue) >= UNIT_CIRCLE:
            raise self._error("lateral_step_eigenvalue", "must satisfy |λ| < 1 (eq. 22)")
        if self.sample_period_s > min(self.support_time_s, self.flight_time_s) / 4.0:
            raise self._error(
                "sample_period_s", "sampling too coarse: under 4 samples per support or flight"
            )

    def _check_gain_choice(self) -> None:
        has_gain = self.speed_gain_m_per_m_s is not None
        has_eigenvalue = self.step_eigenvalue is not None
        if has_gain == has_eigenvalue:
            value = (self.speed_gain_m_per_m_s, self.step_eigenvalue)
            raise ParameterError(
                "speed_gain_m_per_m_s/step_eigenvalue",
                value,
                "give exactly one of the speed gain and the step eigenvalue",
            )

    def _check_stability(self, solution: RunningSolution) -> None:
        low, high = solution.stable_gain_range_m_per_m_s
        lam = solution.sagittal.step_eigenvalue
        if solution.sagittal.is_stable:
            return
        attribute = (
            "step_eigenvalue" if self.step_eigenvalue is not None else "speed_gain_m_per_m_s"
        )
        raise self._error(
            attribute,
            f"unstable step map: |λ| = {abs(lam):.3f} ≥ 1; the stable speed-gain range is "
            f"({low:.4f}, {high:.4f}) m/(m/s)",
        )

    def solve(self) -> RunningSolution:
        """Check the problem, then solve the vertical and horizontal elements.

        Raises:
            ParameterError: If :meth:`check_constraints` fails.
        """
        self.check_constraints()
        return self._solve_unchecked()

    def _solve_unchecked(self) -> RunningSolution:
        vertical = solve_vertical(
            self.flight_time_s, self.support_time_s, self.leg_length_m, self.gravity_m_s2
        )
        dynamics = SupportDynamics(vertical)
        J = dynamics.transition_matrix
        if self.speed_gain_m_per_m_s is not None:
            gain = self.speed_gain_m_per_m_s
        else:
            gain = SagittalControl.gain_for_eigenvalue(
                J, self.support_time_s, float(self.step_eigenvalue or 0.0), self.foot_placement
            )
        sagittal = SagittalControl(
            J, self.support_time_s, gain, self.speed_m_s, self.foot_placement
        )
        lateral = lateral_orbit(
            J, self.flight_time_s, self.step_width_m, self.lateral_step_eigenvalue
        )
        return RunningSolution(self, vertical, dynamics, sagittal, lateral)


@dataclass(frozen=True)
class RunningSolution:
    """Solved parameters of a running pattern.

    Attributes:
        problem: The request.
        vertical: α, ω and the vertical quantities (eqs 1–10).
        dynamics: Support-phase dynamics (eq. 13) with J_Φ.
        sagittal: Foot-placement law and step map (eqs 14–22).
        lateral: Lateral orbit and its placement law.
    """

    problem: RunningProblem
    vertical: VerticalSolution
    dynamics: SupportDynamics
    sagittal: SagittalControl
    lateral: LateralOrbit

    @property
    def stable_gain_range_m_per_m_s(self) -> tuple[float, float]:
        """Range of k_ẋ in [m/(m/s)] with |λ| < 1."""
        return SagittalControl.stable_gain_range(
            self.dynamics.transition_matrix,
            self.problem.support_time_s,
            self.problem.foot_placement,
        )

    def summary(self) -> dict[str, object]:
        """Solved parameters as a flat JSON-ready mapping, units in the keys."""
        v, s, lat = self.vertical, self.sagittal, self.lateral
        J = self.dynamics.transition_matrix
        lam = s.eigenvalues
        return {
            "alpha_m": v.alpha_m,
            "omega_rad_s": v.omega_rad_s,
            "phi_A_s": v.takeoff_phase_s,
            "zdot_A_m_s": v.takeoff_speed_m_s,
            "T_flight_s": v.flight_time_s,
            "T_support_s": v.support_time_s,
            "phi_delay_s": v.delay_s,
            "leg_length_m": v.leg_length_m,
            "leg_length_range_m": list(v.leg_length_range_m),
            "takeoff_height_m": v.takeoff_height_m,
            "peak_force_over_mg": v.peak_force_over_mg,
            "desired_speed_m_s": s.desired_speed_m_s,
            "foot_placement": s.law.value,
            "k_xdot": s.speed_gain_m_per_m_s,
            "step_eigenvalue": s.step_eigenvalue,
            "step_map_eigenvalues": [float(x) for x in lam],
            "k_xdot_stable_range": list(self.stable_gain_range_m_per_m_s),
            "J_phi": J.tolist(),
            "K": s.gain_matrix.tolist(),
            "steady_speed_m_s": s.steady_speed_m_s,
            "touchdown_x_m": s.touchdown_offset_m,
            "lateral_inset_m": lat.inset_m,
            "lateral_speed_m_s": lat.speed_m_s,
            "lateral_gain_m_per_m_s": lat.gain_m_per_m_s,
            "lateral_step_eigenvalue": lat.step_eigenvalue,
            "arm_swing_gain": self.problem.arm_swing_gain,
        }


@dataclass(frozen=True)
class _Supports:
    """Per-support-phase events of a running pattern (index j = 0 is the first support)."""

    touchdown_s: FloatArray
    side: tuple[Side, ...]  # the stance foot of each support
    foot_xy_m: FloatArray  # (n, 2) world position of the stance foot
    entry_x: FloatArray  # (n, 2) (x_i, ẋ_i) relative to the foot
    entry_y: FloatArray  # (n, 2) (y_i, ẏ_i) relative to the foot
    target_speed_m_s: FloatArray  # (n,) desired speed used to place the next foot


def _plan_supports(solution: RunningSolution) -> _Supports:
    """Run the pendulum and the placement laws step by step (eqs 13, 14, 21)."""
    p = solution.problem
    J = solution.dynamics.transition_matrix
    # One virtual support beyond the pattern's end gives the last swing a destination.
    n = 1 + p.ramp_steps + p.hold_steps + 1
    step_s = p.support_time_s + p.flight_time_s
    touchdown = np.asarray(p.start_time_s - p.support_time_s / 2.0 + step_s * np.arange(n), float)
    side = tuple(Side.RIGHT if j % 2 == 0 else Side.LEFT for j in range(n))
    foot = np.zeros((n, 2))
    entry_x = np.zeros((n, 2))
    entry_y = np.zeros((n, 2))
    target = np.zeros(n)
    lat = solution.lateral
    # The first support starts, virtually, half a support before the start ends,
    # in place (x = 0) and on the lateral orbit: entry (d, −v) on the right foot.
    foot[0] = (0.0, -p.step_width_m / 2.0)
    entry_y[0] = (lat.inset_m, -lat.speed_m_s)
    for j in range(n):
        target[j] = p.speed_m_s * min(1.0, (j + 1) / p.ramp_steps)
        if j + 1 == n:
            break
        x_f = J @ entry_x[j]
        y_f = J @ entry_y[j]
        landing_x = foot[j, 0] + x_f[0] + x_f[1] * p.flight_time_s
        landing_y = foot[j, 1] + y_f[0] + y_f[1] * p.flight_time_s
        entry_x[j + 1] = (solution.sagittal.placement_m(x_f[1], target[j]), x_f[1])
        entry_y[j + 1] = (lat.placement_m(y_f[1], side[j + 1]), y_f[1])
        foot[j + 1] = (landing_x - entry_x[j + 1, 0], landing_y - entry_y[j + 1, 0])
    worst = int(np.argmax(np.abs(entry_x[:, 0])))
    if abs(entry_x[worst, 0]) >= p.leg_length_m:
        raise ParameterError(
            "speed_m_s",
            p.speed_m_s,
            f"touchdown offset |x_i| = {abs(entry_x[worst, 0]):.3f} m at step {worst} "
            f"exceeds the leg length l0 = {p.leg_length_m:.3f} m",
        )
    return _Supports(touchdown, side, foot, entry_x, entry_y, target)


def generate_running_pattern(solution: RunningSolution) -> Pattern:
    """Sample the running pattern of a solved problem on a uniform grid.

    Args:
        solution: From :meth:`RunningProblem.solve`.

    Returns:
        The pattern from standstill through the speed ramp to the end of the last support.

    Raises:
        ParameterError: If a touchdown offset during the ramp exceeds the leg length.
    """
    p = solution.problem
    supports = _plan_supports(solution)
    end_s = supports.touchdown_s[-2] + p.support_time_s  # the last support is virtual
    n_samples = math.floor(end_s / p.sample_period_s + TIME_EPSILON_S) + 1
    t = np.arange(n_samples) * p.sample_period_s
    mass = _mass_trajectory(solution, supports, t)
    feet = {s: _foot_trajectory(solution, supports, mass, t, s) for s in SIDES}
    contact = {s: feet[s][2] for s in SIDES}
    phase = np.full(n_samples, Phase.FLIGHT, dtype=np.int64)
    phase[contact[Side.LEFT] & contact[Side.RIGHT]] = Phase.DOUBLE_SUPPORT
    phase[contact[Side.LEFT] & ~contact[Side.RIGHT]] = Phase.LEFT_SUPPORT
    phase[~contact[Side.LEFT] & contact[Side.RIGHT]] = Phase.RIGHT_SUPPORT
    k_arm = p.arm_swing_gain
    return Pattern(
        kind=GaitKind.RUN,
        time_s=t,
        mass_position_in_world=mass[0],
        mass_velocity_in_world=mass[1],
        mass_acceleration_in_world=mass[2],
        left_foot_position_in_world=feet[Side.LEFT][0],
        right_foot_position_in_world=feet[Side.RIGHT][0],
        left_foot_velocity_in_world=feet[Side.LEFT][1],
        right_foot_velocity_in_world=feet[Side.RIGHT][1],
        contact_left=contact[Side.LEFT],
        contact_right=contact[Side.RIGHT],
        phase=phase,
        # eq. 24: both measured along the running direction relative to the waist.
        left_wrist_x_in_waist=k_arm * (feet[Side.LEFT][0][:, 0] - mass[0][:, 0]),
        right_wrist_x_in_waist=k_arm * (feet[Side.RIGHT][0][:, 0] - mass[0][:, 0]),
        target_speed_m_s=mass[3],
    )


def _segment_index(supports: _Supports, t: FloatArray, step_s: float) -> NDArray[np.int64]:
    """Index of the support phase that a sample belongs to (its support or the next flight)."""
    j = np.floor((t - supports.touchdown_s[0]) / step_s + TIME_EPSILON_S).astype(np.int64)
    return np.clip(j, 0, len(supports.touchdown_s) - 1)


def _mass_trajectory(
    solution: RunningSolution, supports: _Supports, t: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Mass position, velocity, acceleration (each (N, 3)) and target speed (N,)."""
    p = solution.problem
    step_s = p.support_time_s + p.flight_time_s
    pos, vel, acc = np.zeros((len(t), 3)), np.zeros((len(t), 3)), np.zeros((len(t), 3))
    target = np.zeros(len(t))
    j = _segment_index(supports, t, step_s)
    tau = t - supports.touchdown_s[j]
    start = t < p.start_time_s - TIME_EPSILON_S
    support = ~start & (tau <= p.support_time_s + TIME_EPSILON_S)
    flight = ~start & ~support
    _fill_support(solution, supports, j, tau, support, pos, vel, acc)
    _fill_flight(solution, supports, j, tau - p.support_time_s, flight, pos, vel, acc)
    _fill_start(solution, supports, t, start, pos, vel, acc)
    target[~start] = supports.target_speed_m_s[j[~start]]
    return pos, vel, acc, target


def _fill_support(
    solution: RunningSolution,
    supports: _Supports,
    j: NDArray[np.int64],
    tau: FloatArray,
    mask: NDArray[np.bool_],
    pos: FloatArray,
    vel: FloatArray,
    acc: FloatArray,
) -> None:
    v = solution.vertical
    tau_m = np.clip(tau[mask], 0.0, v.support_time_s)
    jm = j[mask]
    phi = solution.dynamics.fundamental_matrix(tau_m)
    stiffness = solution.dynamics.stiffness_per_s2(tau_m)
    for axis, entry in ((0, supports.entry_x), (1, supports.entry_y)):
        state = np.einsum("nij,nj->ni", phi, entry[jm])
        pos[mask, axis] = supports.foot_xy_m[jm, axis] + state[:, 0]
        vel[mask, axis] = state[:, 1]
        acc[mask, axis] = stiffness * state[:, 0]  # eq. 13
    theta = v.support_start_phase_rad + v.omega_rad_s * tau_m
    pos[mask, 2] = v.leg_length_m + v.alpha_m * np.sin(theta)  # eqs 1, 7, 10
    vel[mask, 2] = v.alpha_m * v.omega_rad_s * np.cos(theta)
    acc[mask, 2] = -v.alpha_m * v.omega_rad_s**2 * np.sin(theta)


def _fill_flight(
    solution: RunningSolution,
    supports: _Supports,
    j: NDArray[np.int64],
    tau_flight: FloatArray,
    mask: NDArray[np.bool_],
    pos: FloatArray,
    vel: FloatArray,
    acc: FloatArray,
) -> None:
    v = solution.vertical
    J = solution.dynamics.transition_matrix
    jm, tf = j[mask], tau_flight[mask]
    for axis, entry in ((0, supports.entry_x), (1, supports.entry_y)):
        takeoff = entry[jm] @ J.T
        pos[mask, axis] = supports.foot_xy_m[jm, axis] + takeoff[:, 0] + takeoff[:, 1] * tf
        vel[mask, axis] = takeoff[:, 1]
        acc[mask, axis] = 0.0
    g = v.gravity_m_s2
    pos[mask, 2] = v.takeoff_height_m + v.takeoff_speed_m_s * tf - 0.5 * g * tf**2
    vel[mask, 2] = v.takeoff_speed_m_s - g * tf
    acc[mask, 2] = -g


def _fill_start(
    solution: RunningSolution,
    supports: _Supports,
    t: FloatArray,
    mask: NDArray[np.bool_],
    pos: FloatArray,
    vel: FloatArray,
    acc: FloatArray,
) -> None:
    """Quintic from rest at (0, 0, l0) to the mid-support state of the first support."""
    p, v = solution.problem, solution.vertical
    half = np.array([p.support_time_s / 2.0])
    mid_y = solution.dynamics.fundamental_matrix(half)[0] @ supports.entry_y[0]
    mid_c = float(solution.dynamics.stiffness_per_s2(half[0]))
    ends = {
        0: ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
        1: ((0.0, 0.0, 0.0), (supports.foot_xy_m[0, 1] + mid_y[0], mid_y[1], mid_c * mid_y[0])),
        2: (
            (v.leg_length_m, 0.0, 0.0),
            (v.leg_length_m - v.alpha_m, 0.0, v.alpha_m * v.omega_rad_s**2),
        ),
    }
    for axis, (begin, end) in ends.items():
        pp, vv, aa = quintic_hermite(t[mask], p.start_time_s, begin, end)
        pos[mask, axis], vel[mask, axis], acc[mask, axis] = pp, vv, aa


def _foot_trajectory(
    solution: RunningSolution,
    supports: _Supports,
    mass: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    t: FloatArray,
    side: Side,
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """One foot's sole position, velocity (each (N, 3)) and contact flag (N,)."""
    p = solution.problem
    own = [j for j, stance in enumerate(supports.side) if stance is side]
    initial_xy = np.array([0.0, side.lateral_sign * p.step_width_m / 2.0])
    # Stance intervals: standing at the start, then each own support.
    starts = [0.0]
    ends = [supports.touchdown_s[0] + p.support_time_s if side is Side.RIGHT else p.start_time_s]
    places = [initial_xy]
    for j in own:
        if j == 0:
            continue
        starts.append(float(supports.touchdown_s[j]))
        ends.append(float(supports.touchdown_s[j] + p.support_time_s))
        places.append(supports.foot_xy_m[j])
    pos = np.zeros((len(t), 3))
    vel = np.zeros((len(t), 3))
    contact = np.zeros(len(t), dtype=bool)
    for k, (t0, t1, xy) in enumerate(zip(starts, ends, places, strict=True)):
        on = (t >= t0 - TIME_EPSILON_S) & (t <= t1 + TIME_EPSILON_S)
        pos[on, :2] = xy
        contact[on] = True
        if k + 1 < len(starts):
            swing = (t > t1 + TIME_EPSILON_S) & (t < starts[k + 1] - TIME_EPSILON_S)
            _fill_swing(
                solution,
                mass,
                t,
                swing,
                (t1, starts[k + 1]),
                (xy, places[k + 1]),
                k == 0 and side is Side.LEFT,
                pos,
                vel,
            )
    return pos, vel, contact


def _leg_length(solution: RunningSolution, theta: FloatArray) -> tuple[FloatArray, FloatArray]:
    v = solution.vertical
    return (
        v.leg_length_m + v.alpha_m * np.sin(theta),
        v.alpha_m * v.omega_rad_s * np.cos(theta),
    )


def _after_takeoff_height(
    solution: RunningSolution,
    mass: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    tau_s: FloatArray,
    mask: NDArray[np.bool_],
) -> tuple[FloatArray, FloatArray]:
    """Foot height z_mass − l while the leg continues its sinusoid after takeoff (eq. 5)."""
    v = solution.vertical
    theta = v.omega_rad_s * v.takeoff_phase_s + v.omega_rad_s * tau_s
    length, length_rate = _leg_length(solution, theta)
    return mass[0][mask, 2] - length, mass[1][mask, 2] - length_rate


def _before_landing_height(
    solution: RunningSolution,
    mass: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    time_to_touchdown_s: FloatArray,
    mask: NDArray[np.bool_],
) -> tuple[FloatArray, FloatArray]:
    """Foot height z_mass − l on the landing leg's delayed sinusoid (eqs 7, 10)."""
    v = solution.vertical
    theta = v.support_start_phase_rad - v.omega_rad_s * time_to_touchdown_s
    length, length_rate = _leg_length(solution, theta)
    return mass[0][mask, 2] - length, mass[1][mask, 2] - length_rate


def _fill_swing(
    solution: RunningSolution,
    mass: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    t: FloatArray,
    mask: NDArray[np.bool_],
    times: tuple[float, float],
    places: tuple[FloatArray, FloatArray],
    from_standstill: bool,
    pos: FloatArray,
    vel: FloatArray,
) -> None:
    """Swing between two stance intervals: rest-to-rest horizontally, C–C' vertically.

    Horizontally a cubic, not a quintic: it leaves and lands at rest but starts
    accelerating at once, so the trailing foot does not lag behind the body out
    of the leg's reach (at 3.3 m/s a quintic leaves it 0.45 m behind and 0.55 m
    below the mass, beyond a 0.72 m leg; the cubic keeps it within 0.37 m).
    """
    p, v = solution.problem, solution.vertical
    t0, t1 = times
    ts = t[mask] - t0
    for axis in (0, 1):
        pos[mask, axis], vel[mask, axis] = cubic_rest_to_rest(
            ts, t1 - t0, float(places[0][axis]), float(places[1][axis])
        )
    lift_end = t0 if from_standstill else t0 + p.flight_time_s
    land_start = t1 - p.flight_time_s
    rising = mask & (t < lift_end)
    falling = mask & (t >= land_start)
    middle = mask & ~rising & ~falling
    if np.any(rising):
        pos[rising, 2], vel[rising, 2] = _after_takeoff_height(
            solution, mass, t[rising] - t0, rising
        )
    pos[falling, 2], vel[falling, 2] = _before_landing_height(
        solution, mass, t1 - t[falling], falling
    )
    start_state = (
        (0.0, 0.0, 0.0) if from_standstill else _flight_foot_state(v, p.flight_time_s, True)
    )
    end_state = _flight_foot_state(v, p.flight_time_s, False)
    duration = land_start - lift_end
    tm = t[middle] - lift_end
    z, zd, _ = quintic_hermite(tm, duration, start_state, end_state)
    z_mid, _, _ = quintic_hermite(np.array([duration / 2.0]), duration, start_state, end_state)
    hump, hump_rate = bump(tm, duration)
    lift = p.swing_height_m - float(z_mid[0])
    pos[middle, 2] = z + lift * hump
    vel[middle, 2] = zd + lift * hump_rate


def _flight_foot_state(
    v: VerticalSolution, flight_time_s: float, after_takeoff: bool
) -> tuple[float, float, float]:
    """Swing-foot (z, ż, z̈) at points C and C' of Figure 5.

    C ends the flight after the foot's own takeoff; C' starts the flight before its
    own landing.
    """
    g = v.gravity_m_s2
    if after_takeoff:
        # Mass at landing of the other leg: back at the takeoff height, falling at ż_A.
        z_mass, zd_mass = v.takeoff_height_m, -v.takeoff_speed_m_s
        theta = v.omega_rad_s * (v.takeoff_phase_s + flight_time_s)
    else:
        # Mass at takeoff of the other leg: rising at ż_A.
        z_mass, zd_mass = v.takeoff_height_m, v.takeoff_speed_m_s
        theta = v.support_start_phase_rad - v.omega_rad_s * flight_time_s
    a, w = v.alpha_m, v.omega_rad_s
    length = v.leg_length_m + a * math.sin(theta)
    length_rate = a * w * math.cos(theta)
    length_acc = -a * w**2 * math.sin(theta)
    return (z_mass - length, zd_mass - length_rate, -g - length_acc)
