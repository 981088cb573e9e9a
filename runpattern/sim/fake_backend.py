"""A pure-numpy :class:`~runpattern.sim.backend.Backend`: the loop and controllers without pybullet.

Each actuated joint is an independent rotor of inertia ``inertia_kgm2`` driven
by its torque alone (no gravity, no coupling), stepped semi-implicitly:
q̇ₖ₊₁ = q̇ₖ + τₖ/I·Δt, qₖ₊₁ = qₖ + q̇ₖ₊₁·Δt. Of that inertia,
``reflected_inertia_kgm2`` is reported as a geared rotor's; the position limits
it reports (default none) are not enforced, as in the pybullet backend: the
loop's stops do that. The base stays where it was put, turned by a scripted
roll; the foot contacts and a non-foot contact are scripted functions of time.
Every torque applied is kept (:attr:`torques_Nm`).
It is a test double, not a physics engine: use it to check what the loop
records, when it stops, and what a controller commands.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

from .backend import Backend, BaseState, ContactReading, FootContacts, RobotLoadSpec

__all__ = ["FakeBackend", "both_feet_down"]

FloatArray = NDArray[np.float64]

FOOT_Y_M = 0.1
"""Lateral place of each fake foot, ±y in [m] (left +)."""


def both_feet_down(
    weight_N: float,
    horizontal_force_in_world_N: tuple[float, float] = (0.0, 0.0),
    ankle_height_m: float = 0.0,
) -> Callable[[float], FootContacts]:
    """Contact script: both feet on the ground at every time, each carrying half the weight.

    Args:
        weight_N: The weight both feet carry together in [N].
        horizontal_force_in_world_N: Ground friction force (x, y) on each foot in [N].
        ankle_height_m: Each ankle's height above the ground in [m].
    """
    reading = ContactReading(0.5 * weight_N, True, horizontal_force_in_world_N, ankle_height_m)
    contacts = FootContacts(reading, reading)
    return lambda t_s: contacts


class FakeBackend(Backend):
    """Independent joint rotors, a base held in place, scripted contacts.

    Args:
        dt_s: Step in [s].
        inertia_kgm2: Inertia of every joint's rotor in [kg·m²].
        mass_kg: Robot mass reported to the loop in [kg].
        gravity_m_s2: Gravity reported to the loop in [m/s²].
        contacts: Foot contacts as a function of time [s]; default both feet down.
        base_roll_rad: Base roll as a function of time [s] (a tilt for fall tests);
            default upright.
        non_foot_contact_s: From this time in [s] a link other than a foot touches the
            ground (``"trunk"``); None for never.
        reflected_inertia_kgm2: The part of ``inertia_kgm2`` reported as reflected rotor
            inertia N²·I_rotor in [kg·m²], every joint.
        limits_rad: (lower, upper) position limits in [rad], one value for every joint;
            default (−inf, +inf).
    """

    def __init__(
        self,
        dt_s: float = 1e-3,
        inertia_kgm2: float = 1.0,
        mass_kg: float = 10.0,
        gravity_m_s2: float = 9.81,
        contacts: Callable[[float], FootContacts] | None = None,
        base_roll_rad: Callable[[float], float] | None = None,
        non_foot_contact_s: float | None = None,
        reflected_inertia_kgm2: float = 0.0,
        limits_rad: tuple[float, float] = (-np.inf, np.inf),
    ) -> None:
        if dt_s <= 0.0 or inertia_kgm2 <= 0.0:
            raise SimulationError(
                f"dt_s = {dt_s!r}, inertia_kgm2 = {inertia_kgm2!r}: both must be positive"
            )
        if not 0.0 <= reflected_inertia_kgm2 < inertia_kgm2:
            raise SimulationError(
                f"reflected_inertia_kgm2 = {reflected_inertia_kgm2!r}: must lie in "
                f"[0, inertia_kgm2 = {inertia_kgm2!r})"
            )
        self.reflected_inertia_kgm2 = reflected_inertia_kgm2
        self.limits_rad = limits_rad
        self._dt_s = dt_s
        self.inertia_kgm2 = inertia_kgm2
        self._mass_kg = mass_kg
        self._gravity_m_s2 = gravity_m_s2
        self._contacts = contacts or both_feet_down(mass_kg * gravity_m_s2)
        self._roll = base_roll_rad or (lambda t_s: 0.0)
        self._non_foot_contact_s = non_foot_contact_s
        self._spec: RobotLoadSpec | None = None
        self._q = np.zeros(0)
        self._dq = np.zeros(0)
        self._tau = np.zeros(0)
        self._base = np.zeros(3)
        self._steps = 0
        self.torques_Nm: list[FloatArray] = []
        """Every torque vector applied, in order (n,) in [N·m]."""

    @property
    def time_s(self) -> float:
        """Simulated time in [s]: steps taken × dt."""
        return self._steps * self._dt_s

    def load_robot(self, spec: RobotLoadSpec) -> None:
        """Take the joint and foot names; the URDF is not read."""
        self._spec = spec
        n = len(spec.joint_names)
        self._q, self._dq, self._tau = np.zeros(n), np.zeros(n), np.zeros(n)

    def _loaded(self) -> RobotLoadSpec:
        if self._spec is None:
            raise SimulationError("no robot loaded: call load_robot first")
        return self._spec

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Actuated joints, in the order of every joint array."""
        return tuple(self._loaded().joint_names)

    @property
    def foot_link_names(self) -> tuple[str, str]:
        """Names of the (left, right) sole links."""
        spec = self._loaded()
        return spec.left_foot_link, spec.right_foot_link

    @property
    def dt_s(self) -> float:
        """Step in [s]."""
        return self._dt_s

    @property
    def robot_mass_kg(self) -> float:
        """The mass given at construction in [kg]."""
        return self._mass_kg

    @property
    def gravity_m_s2(self) -> float:
        """The gravity given at construction in [m/s²]."""
        return self._gravity_m_s2

    @property
    def joint_position_limits(self) -> tuple[FloatArray, FloatArray]:
        """The limits given at construction, (n,) each in [rad]."""
        n = len(self._loaded().joint_names)
        return np.full(n, float(self.limits_rad[0])), np.full(n, float(self.limits_rad[1]))

    @property
    def reflected_inertia_kg_m2(self) -> FloatArray:
        """The reflected inertia given at construction, (n,) in [kg·m²]."""
        return np.full(len(self._loaded().joint_names), self.reflected_inertia_kgm2)

    def joint_inertia_kg_m2(self) -> FloatArray:
        """Every joint's rotor inertia ``inertia_kgm2``, (n,) in [kg·m²]."""
        return np.full(len(self._loaded().joint_names), self.inertia_kgm2)

    def reset(
        self,
        base_position_in_world: Sequence[float],
        base_orientation_xyzw: Sequence[float],
        q_rad: FloatArray,
        dq_rad_s: FloatArray | None = None,
        base_linear_velocity_in_world: Sequence[float] = (0.0, 0.0, 0.0),
        base_angular_velocity_in_world: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> None:
        """Put the joints and the base; the base's orientation and twist are ignored."""
        self._loaded()
        self._base = np.asarray(base_position_in_world, dtype=float).copy()
        self._q = np.asarray(q_rad, dtype=float).copy()
        self._dq = np.zeros_like(self._q) if dq_rad_s is None else np.array(dq_rad_s, float)
        self._steps = 0
        self.torques_Nm = []

    def step(self) -> None:
        """q̇ += τ/I·dt, then q += q̇·dt."""
        self._dq = self._dq + self._tau / self.inertia_kgm2 * self._dt_s
        self._q = self._q + self._dq * self._dt_s
        self._steps += 1

    def joint_states(self) -> tuple[FloatArray, FloatArray]:
        """Joint positions in [rad] and velocities in [rad/s] (copies)."""
        return self._q.copy(), self._dq.copy()

    def apply_torques(self, torque_Nm: FloatArray) -> None:
        """Hold these torques over the next step, and keep them in :attr:`torques_Nm`."""
        self._tau = np.asarray(torque_Nm, dtype=float).copy()
        self.torques_Nm.append(self._tau)

    def base_state(self) -> BaseState:
        """The base where it was put, rolled by the scripted angle, at rest."""
        roll = float(self._roll(self.time_s))
        orientation = np.array([np.sin(0.5 * roll), 0.0, 0.0, np.cos(0.5 * roll)])
        return BaseState(
            position_in_world=self._base.copy(),
            orientation_xyzw=orientation,
            rpy_rad=np.array([roll, 0.0, 0.0]),
            linear_velocity_in_world=np.zeros(3),
            angular_velocity_in_world=np.zeros(3),
        )

    def contact(self, link_name: str) -> ContactReading:
        """The scripted contact of a foot link; no contact for any other link."""
        left, right = self.foot_link_names
        contacts = self._contacts(self.time_s)
        if link_name == left:
            return contacts.left
        if link_name == right:
            return contacts.right
        return ContactReading(0.0, False)

    def foot_contacts(self) -> FootContacts:
        """The scripted contacts of both feet now."""
        return self._contacts(self.time_s)

    def non_foot_link_on_ground(self) -> str | None:
        """``"trunk"`` from ``non_foot_contact_s`` on, else None."""
        start = self._non_foot_contact_s
        return "trunk" if start is not None and self.time_s >= start - 1e-12 else None

    def link_position_in_world(self, link_name: str) -> FloatArray:
        """The feet at ±FOOT_Y_M beside the base on the ground; any other link at the base."""
        left, right = self.foot_link_names
        if link_name in (left, right):
            y = FOOT_Y_M if link_name == left else -FOOT_Y_M
            return np.array([self._base[0], self._base[1] + y, 0.0])
        return self._base.copy()

    def render_rgb(
        self,
        width_px: int,
        height_px: int,
        target_in_world: Sequence[float],
        distance_m: float,
        yaw_deg: float,
        pitch_deg: float,
    ) -> NDArray[np.uint8]:
        """A black frame of the asked size."""
        return np.zeros((height_px, width_px, 3), dtype=np.uint8)

    def close(self) -> None:
        """Nothing to release."""
