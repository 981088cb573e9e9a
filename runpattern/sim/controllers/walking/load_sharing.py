"""Load sharing between the feet: foot-force difference control, double support and landing.

The walking pattern plans its ZMP to travel from the rear foot to the front one
during each double support, so the two feet share the vertical load in the ratio
of the ZMP's place between them. The joint PD (eq. 23) holds both soles flat at
their planned heights, and a millimetre of error decides which foot carries the
body: a front foot a millimetre above the ground (measured on iCub: 0.7-3.5 mm
through the 80-100 ms double support, with the trunk pitched back 0.4-1.2 deg)
carries nothing, and the rear foot keeps the whole weight until its swing
tears it off the ground.

Kajita et al. (2010, "Biped walking stabilization based on linear inverted
pendulum tracking") control the difference of the two feet's heights by the
difference of their loads. With f_L, f_R the measured vertical loads, s the
left foot's planned share and Δf_ref = (2 s − 1)(f_L + f_R):

    ż = ((f_L − f_R) − Δf_ref) / D − z / T

and the left sole is raised by z / 2 and the right lowered by z / 2 relative to
the trunk. A foot carrying less than its share is lowered; T returns z to zero
after the double support. Here z acts through the joint PD's stiffness: each leg
joint j gets k_p,j ∂θ_j/∂z · (±z / 2), ∂θ/∂z the joint rates that raise the sole
straight up without turning it, at the nominal stance (the leg's Jacobian), so
that the walking stabiliser's CoP bound still clips the ankles' share.

D sets two speeds. While one planted foot carries the whole weight m g that the
plan shares equally, the feet's height difference closes at m g / D (each foot
moving half of it): :data:`DEFAULT_LOAD_SHARING_SPEED_M_S` closes iCub's gap
within its double support. On the ground the leak T leaves a part of a gap g:
the steady state ż = 0 gives f_L − f_R = −k g / (1 + k T / D) against −k g.
On the ground the loop's time constant is D / k, k the leg's stiffness along
its length (the knee's k_p / r², r = ∂l/∂θ_knee); D is raised where needed to
keep that time constant at least :data:`MIN_TIME_CONSTANT_STEPS` control steps
(TALOS's 9.3e6 N/m legs: otherwise 1.9 ms). The torques are added before the
stabiliser's CoP bound: added after it, the ankles' share tipped HRP1's feet
onto their edges and drove them off the ground in its first double support.

In single support the plan gives the stance foot the whole load (s = 1 in left
support, 0 in right support), so ż = −2 f_swing / D − z / T: a swing foot that
touches the ground before its planned touchdown, or stays loaded after its
planned lift-off, is raised (and the stance foot lowered by as much) at
2 f_swing / D, while a swing foot off the ground leaves z to relax to zero.
Why: TALOS's swing foot, 0.6 mm lower than planned 30-40 ms before its
touchdown, struck the ground at 0.1 m/s (the plan's 0.06 m/s) while its stiff
leg (9.3e6 N/m along its length, a static deflection of m g / k = 0.1 mm under
the 90 kg body) still drove it down, and threw the whole body off the ground
(both feet unloaded for 11-131 ms). Where no foot is planned on the ground
z relaxes to zero.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

__all__ = [
    "DEFAULT_LOAD_SHARING_RELEASE_S",
    "DEFAULT_LOAD_SHARING_SPEED_M_S",
    "MIN_TIME_CONSTANT_STEPS",
    "FootLift",
    "LoadSharePlan",
    "LoadSharing",
    "double_support_left_share",
    "load_sharing_damping_Ns_m",
    "planned_left_share",
]

FloatArray = NDArray[np.float64]

DEFAULT_LOAD_SHARING_SPEED_M_S = 0.05
"""Speed in [m/s] at which the feet's height difference closes while one planted foot
carries the whole weight of an equal share: iCub's front foot hovered 0.7-3.5 mm above the
ground in its 80-100 ms double supports; at 0.05 m/s the gap closes in 14-70 ms."""

DEFAULT_LOAD_SHARING_RELEASE_S = 0.2
"""Time constant T in [s] with which the feet's height difference z returns to zero."""

MIN_TIME_CONSTANT_STEPS = 5.0
"""Least time constant D / k of the loop on the ground, in control steps."""


def load_sharing_damping_Ns_m(
    weight_N: float, speed_m_s: float, leg_stiffness_N_m: float, dt_s: float
) -> float:
    """The gain D in [N·s/m] of the load-sharing loop (module docstring).

    Args:
        weight_N: The robot's weight m g in [N].
        speed_m_s: Speed in [m/s] at which a foot short of the whole weight is lowered, > 0.
        leg_stiffness_N_m: The leg's stiffness k along its length in [N/m], ≥ 0.
        dt_s: The control step in [s].
    """
    return float(max(weight_N / speed_m_s, leg_stiffness_N_m * MIN_TIME_CONSTANT_STEPS * dt_s))


def double_support_left_share(
    left_foot_xy_m: FloatArray,
    right_foot_xy_m: FloatArray,
    zmp_xy_m: FloatArray,
    contact_left: NDArray[np.bool_],
    contact_right: NDArray[np.bool_],
) -> FloatArray:
    """The left foot's planned share of the load in double support, NaN elsewhere, per sample.

    The share is where the planned ZMP lies on the segment from the right foot (0)
    to the left (1), clipped to [0, 1].

    Args:
        left_foot_xy_m: Planned left sole positions (N, 2) in [m], world.
        right_foot_xy_m: Planned right sole positions (N, 2) in [m], world.
        zmp_xy_m: Planned ZMP (N, 2) in [m], world.
        contact_left: Planned contact of the left foot (N,).
        contact_right: Planned contact of the right foot (N,).
    """
    span = left_foot_xy_m - right_foot_xy_m
    length_sq = np.einsum("ij,ij->i", span, span)
    along = np.einsum("ij,ij->i", zmp_xy_m - right_foot_xy_m, span)
    share = np.clip(along / np.where(length_sq > 0.0, length_sq, 1.0), 0.0, 1.0)
    both = np.asarray(contact_left, dtype=bool) & np.asarray(contact_right, dtype=bool)
    return np.where(both & (length_sq > 0.0), share, np.nan)


def planned_left_share(
    left_foot_xy_m: FloatArray,
    right_foot_xy_m: FloatArray,
    zmp_xy_m: FloatArray,
    contact_left: NDArray[np.bool_],
    contact_right: NDArray[np.bool_],
) -> FloatArray:
    """The left foot's planned share of the load in every phase, per sample.

    In double support :func:`double_support_left_share`; in single support the
    stance foot carries all of it (1 in left support, 0 in right support); NaN where
    no foot is planned on the ground.

    Args:
        left_foot_xy_m: Planned left sole positions (N, 2) in [m], world.
        right_foot_xy_m: Planned right sole positions (N, 2) in [m], world.
        zmp_xy_m: Planned ZMP (N, 2) in [m], world.
        contact_left: Planned contact of the left foot (N,).
        contact_right: Planned contact of the right foot (N,).
    """
    left = np.asarray(contact_left, dtype=bool)
    right = np.asarray(contact_right, dtype=bool)
    share = double_support_left_share(left_foot_xy_m, right_foot_xy_m, zmp_xy_m, left, right)
    share = np.where(left & ~right, 1.0, share)
    return np.where(right & ~left, 0.0, share)


@dataclass(frozen=True)
class LoadSharePlan:
    """The left foot's planned load share on a uniform time grid.

    Attributes:
        start_s: Time of the first sample in [s].
        period_s: Sample period in [s], > 0.
        left_share: The share (N,) in [0, 1]; NaN where the feet share nothing
            (:func:`planned_left_share`: no foot planned on the ground).
    """

    start_s: float
    period_s: float
    left_share: FloatArray

    def share_at(self, time_s: float) -> float:
        """The share at the sample nearest ``time_s`` (clamped to the grid); NaN: none."""
        k = round((time_s - self.start_s) / self.period_s)
        return float(self.left_share[min(max(k, 0), self.left_share.shape[0] - 1)])


@dataclass(frozen=True)
class FootLift:
    """What raising one sole relative to the trunk asks of its leg's joint PD.

    Attributes:
        joint_names: The leg's joints.
        stiffness_Nm_m: Per joint, k_p,j ∂θ_j/∂z in [N·m/m]: the torque per metre of
            sole lift (straight up, its orientation kept) the PD gives when its
            reference moves by the lift.
    """

    joint_names: tuple[str, ...]
    stiffness_Nm_m: tuple[float, ...]


class LoadSharing:
    """Foot-force difference control of a double support (module docstring).

    Args:
        plan: The left foot's planned share.
        lifts: The (left, right) legs' :class:`FootLift`.
        weight_N: The robot's weight m g in [N].
        leg_stiffness_N_m: The leg's stiffness along its length in [N/m].
        speed_m_s: :data:`DEFAULT_LOAD_SHARING_SPEED_M_S` or the spec's, > 0.
        release_s: T in [s], > 0.

    Raises:
        SimulationError: Two legs not given, or a size out of range.
    """

    def __init__(
        self,
        plan: LoadSharePlan,
        lifts: Sequence[FootLift],
        weight_N: float,
        leg_stiffness_N_m: float,
        speed_m_s: float = DEFAULT_LOAD_SHARING_SPEED_M_S,
        release_s: float = DEFAULT_LOAD_SHARING_RELEASE_S,
    ) -> None:
        if len(lifts) != 2:
            raise SimulationError(f"lifts: {len(lifts)} given; load sharing needs (left, right)")
        for name, value in (
            ("weight_N", weight_N),
            ("speed_m_s", speed_m_s),
            ("release_s", release_s),
            ("plan.period_s", plan.period_s),
        ):
            if not value > 0.0:
                raise SimulationError(f"load sharing: {name} = {value!r} must be > 0")
        if not leg_stiffness_N_m >= 0.0:
            raise SimulationError(f"load sharing: leg_stiffness_N_m = {leg_stiffness_N_m!r} < 0")
        self.plan = plan
        self.lifts = tuple(lifts)
        self.weight_N = weight_N
        self.leg_stiffness_N_m = leg_stiffness_N_m
        self.speed_m_s = speed_m_s
        self.release_s = release_s
        self.damping_Ns_m = 0.0
        self.height_difference_m = 0.0
        self._dt_s = 0.0
        self._columns: list[NDArray[np.intp]] = []
        self._stiffness: list[FloatArray] = []

    def reset(self, joint_names: Sequence[str], dt_s: float) -> None:
        """Zero z, derive D for the step ``dt_s`` and look up the legs' joint columns.

        Raises:
            SimulationError: A leg joint not among ``joint_names``.
        """
        names = list(joint_names)
        missing = [n for lift in self.lifts for n in lift.joint_names if n not in names]
        if missing:
            raise SimulationError(f"load-sharing joints {missing} are not among {names}")
        self._columns = [
            np.array([names.index(n) for n in lift.joint_names], dtype=np.intp)
            for lift in self.lifts
        ]
        self._stiffness = [np.asarray(lift.stiffness_Nm_m, dtype=float) for lift in self.lifts]
        self._dt_s = dt_s
        self.damping_Ns_m = load_sharing_damping_Ns_m(
            self.weight_N, self.speed_m_s, self.leg_stiffness_N_m, dt_s
        )
        self.height_difference_m = 0.0

    def add_torques(self, time_s: float, loads_N: tuple[float, float], tau: FloatArray) -> None:
        """Advance z by one step and add the legs' PD torques for ±z / 2 to ``tau`` (in place).

        Args:
            time_s: The step's time in [s].
            loads_N: Measured vertical (left, right) loads in [N], 0 off the ground.
            tau: Joint torques in [N·m], the references' joint order.
        """
        z = self.height_difference_m
        rate_m_s = -z / self.release_s
        share = self.plan.share_at(time_s)
        if not np.isnan(share):
            left_N, right_N = loads_N
            wanted_N = (2.0 * share - 1.0) * (left_N + right_N)
            rate_m_s += ((left_N - right_N) - wanted_N) / self.damping_Ns_m
        z += rate_m_s * self._dt_s
        self.height_difference_m = z
        for columns, stiffness, lift_m in zip(
            self._columns, self._stiffness, (0.5 * z, -0.5 * z), strict=True
        ):
            tau[columns] += stiffness * lift_m
