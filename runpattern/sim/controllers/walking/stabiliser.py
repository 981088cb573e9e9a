"""A switchable walking stabiliser on top of the paper's joint PD (eq. 23).

Selected by ``ControllerKind.STABILISED`` on a walk; ``PAPER_PD``
leaves the walk to eq. 23 alone. The inner controller tracks the IK
references, τ = k_p (θ_d − θ) + k_v (θ̇_d − θ̇), and four documented terms
are added on every foot that carries at least ``min_load_N``, a fifth in double
support:

1. **CoP bound on the stance ankles.** A flat foot can only transmit an ankle
   moment that keeps the centre of pressure on the sole: with the ground force
   (F_x, F_y, F_z) on the foot, the CoP p and the ankle a at height h above the
   ground, the foot's moment balance gives τ_pitch = (p_x − a_x) F_z + h F_x and
   τ_roll = −(p_y − a_y) F_z − h F_y (F_x, F_y the measured friction force in the
   foot's axes, taken as the trunk's yaw). The ankle pitch and roll torques are
   clipped to keep p at least ``cop_margin_m`` inside the sole rectangle. On
   TALOS (ankle 0.107 m above the sole) h F_x / F_z reached 25 mm: without the
   term the measured ZMP rode the heel edge while the torques implied 23 mm
   inside it. Under the PD alone the measured ZMP reaches the toe or heel
   edge for tens of milliseconds each step (the multibody ZMP of the walking
   pattern swings about ±7 cm about the cart-table ZMP, and the poorly damped
   rocking of term 3 adds to it): the foot rocks on its edge and, with softer
   gains, pivots in yaw and the robot falls.
2. **Trunk attitude feedback on the stance hips.** What the clipped ankles no
   longer give, the hips do: the trunk's measured roll φ and pitch θ (planned
   upright) add τ_hip_roll = s (k φ + d ω_x), τ_hip_pitch = s (k θ + d ω_y) on
   each loaded leg, s being that foot's share of the vertical load. A hip
   torque acts +τ on the thigh and −τ on the trunk about the joint axis, so the
   trunk feels −s (k φ + d ω_x): a restoring moment. With the foot flat this
   rights the whole body over the ankle, in parallel with the ankle's spring k_a:
   m h² θ̈ = −(k_a + k − m g h) θ. k is the spec's constant, or (unset) per axis
   k = max(m h² ω² + m g h − k_a, 0) with ω = ``stance_rocking_rad_s``
   (:func:`attitude_stiffness_for_rocking_Nm_rad`): an ankle barely stiffer than
   the toppling m g h (JVRC-1's) otherwise lets the body rock slower than a step.
3. **Stance ankle damping, on the body's rocking rate.** The whole body rocks
   about a stance ankle: with the ankle's kp = 1e5 N·m/rad and the body's
   75 kg·m² about it, that mode (about 36 rad/s) has a damping ratio under 0.04
   with the joint PD's kv = 200 N·m·s/rad; kv cannot be raised in the PD, since
   the swing foot's inertia (rotor included, about 0.15 kg·m²) bounds explicit
   damping to kv < 2 I/Δt ≈ 300 N·m·s/rad. A loaded ankle adds s·k_a·σ·ω on
   pitch and roll, ω the trunk's measured pitch (roll) rate in the foot's axes
   (taken as the trunk's yaw) and σ the joint's axis sign, applied before the CoP
   bound (so the bound still holds), with s = min(F_z / (m g), 1) the foot's load
   as a share of the weight. With the foot flat and the leg stiff, the ankle
   joint turns at −σ ω (the shank turns with the body, the foot not), a rate
   error of σ ω against the upright plan, so this is the rocking mode's
   damping; but it does not feed the ankle joint's own rate back, which on a
   foot the contact does not hold rigidly is the light foot's: damping that
   rate by k_a (TALOS: 497 N·m·s/rad against a discrete bound 2 I/Δt = 52 on
   its 0.026 kg·m² foot) rang the stance ankle pitch at the control rate (its
   torque jumping 129 N·m rms from step to step) and the stance load (676 N
   rms from step to step). k_a is the spec's constant, or (unset) derived from
   the inertia the loaded ankle drives, the body's m h² about it (h the CoM
   height above the ankle at the nominal stance): the inverted pendulum on the
   ankle spring, m h² θ̈ = −(k_p − m g h) θ, gets the damping ratio
   ζ = ``stance_ankle_damping_ratio`` from k_a = 2 ζ √((k_p − m g h) m h²)
   (:func:`loaded_ankle_damping_Nms_rad`).
4. **Heave damping on the stance knees.** The body bounces on its loaded knees'
   springs, k_p / r² along the leg (r = ∂l/∂θ_knee of the hip-to-ankle length l);
   a loaded knee adds τ = r s c (v_z,ref − v_z), v_z the base's measured vertical
   velocity, s = min(F_z / (m g), 1) and c = 2 ζ √(k_p m / r²)
   (:func:`leg_heave_damping_Ns_m`): the leg pushes the body with τ / r. It acts
   on the body's rate, not the knee joint's, so the light shank's inertia does not
   bound it (c Δt / m is 0.01-0.13 on HRP1, TALOS and JVRC-1); damping the knee's
   own rate by as much chattered. On JVRC-1's walk it stops the hopping.
5. **Load sharing in double support** (:mod:`.load_sharing`, on by default, before
   the CoP bound): the two planted feet's heights are moved apart by the difference
   of their loads from the share the planned ZMP gives each, so that a landing foot
   that hovers a millimetre above the ground is lowered onto it. On iCub's walk the
   front foot carried nothing through its double supports without it. In single
   support the stance foot's share is the whole load, so a swing foot that lands
   early is raised by its load instead of being driven into the ground.

What each term was worth on configs/hrp1_walk.yaml (24 steps each; smallest depth of
the measured ZMP inside the support polygon over single support, paper_pd's gains):
PD alone 0.0 mm (on the toe or heel edge in 35 % of the samples); damping alone
12.8 mm; all three 17.0 mm; without the damping 9.5 mm. The damping is the fix; the
bound and the attitude feedback add margin.

Angles are the base's fixed-axis roll and pitch; the hip axes are taken as the
world's x and y, which holds while the trunk's yaw and tilt stay small (a walk).
Every torque above is about +x (roll) or +y (pitch); a joint that turns about −x
or −y (iCub's hip pitches, its right hip and ankle rolls) gets it with its sign
flipped (:attr:`LegJoints.axis_signs`, from the joint's axis in the role table).
Each foot has its own sole rectangle about its ankle: an ankle off the sole's
centre (iCub's, 5 mm inside) leaves the CoP more room on the outer side.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

from ...backend import BaseState, ContactReading, FootContacts, SoleRectangle
from ..base import Controller, JointReferences
from .load_sharing import DEFAULT_LOAD_SHARING_SPEED_M_S, LoadSharing

__all__ = [
    "DEFAULT_STANCE_ANKLE_DAMPING_RATIO",
    "DEFAULT_STANCE_HEAVE_DAMPING_RATIO",
    "DEFAULT_STANCE_ROCKING_RAD_S",
    "LegJoints",
    "StanceBody",
    "WalkStabiliser",
    "WalkStabiliserSettings",
    "attitude_stiffness_for_rocking_Nm_rad",
    "cop_bounded_ankle_torques",
    "leg_heave_damping_Ns_m",
    "loaded_ankle_damping_Nms_rad",
]

DEFAULT_STANCE_ANKLE_DAMPING_RATIO = 0.2
"""Damping ratio ζ of the body rocking on a loaded ankle (dimensionless): HRP1's spec value
1000 N·m·s/rad gives 0.21 on its ankle pitch (kp 1e5 N·m/rad, 117 kg, h = 0.70 m)."""

DEFAULT_STANCE_HEAVE_DAMPING_RATIO = 0.2
"""Damping ratio ζ of the body bouncing on its loaded legs' knee springs (dimensionless):
JVRC-1's walk (spinning friction 0.057 m) stays up for 0.1-0.5 with airborne 4.0 %
(0.1) to 0.3 % (0.5), and falls at 0.7 and 1.0; 0.2, the ankle's ratio, sits inside."""

DEFAULT_STANCE_ROCKING_RAD_S = 20.0
"""Rocking frequency ω in [rad/s] the derived trunk attitude stiffness gives the body over
a loaded foot, together with the ankle's: below what TALOS's ankle pitch gives alone
(3e4 N·m/rad, 90.3 kg, h = 0.764 m: 23.6 rad/s) and HRP1's (1e5, 117 kg, 0.70 m: 41.6),
so neither needs any; JVRC-1's ankle alone (558 N·m/rad against a toppling m g h of
369) rocks at 2.9 rad/s, slower than its 0.6 s step (10.5 rad/s)."""

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class WalkStabiliserSettings:
    """Gains and limits of the walking stabiliser.

    Attributes:
        cop_margin_m: Least distance in [m] kept between the CoP the ankle torques
            imply and the sole's border.
        attitude_kp_Nm_rad: Trunk attitude stiffness on the stance hips in [N·m/rad];
            None: derived per axis from the body over a loaded ankle
            (:func:`attitude_stiffness_for_rocking_Nm_rad`).
        attitude_kv_Nms_rad: Trunk attitude damping on the stance hips in [N·m·s/rad].
        stance_ankle_kv_Nms_rad: Extra damping of a stance ankle at full load in
            [N·m·s/rad] (the foot carrying the weight m g), scaled by its load / (m g);
            None: derived from the loaded inertia (:func:`loaded_ankle_damping_Nms_rad`).
        stance_ankle_damping_ratio: ζ of the derived stance-ankle damping (dimensionless).
        min_load_N: Foot load in [N] from which a foot counts as stance.
        stance_rocking_rad_s: ω in [rad/s] of the derived attitude stiffness.
        stance_heave_damping_ratio: ζ of the heave damping on the loaded knees
            (dimensionless; :func:`leg_heave_damping_Ns_m`); 0 turns it off.
        load_sharing_speed_m_s: Speed in [m/s] at which the double support's load
            sharing lowers a planted foot that carries none of the weight it should
            (:mod:`.load_sharing`); 0 turns load sharing off.
    """

    cop_margin_m: float = 0.02
    attitude_kp_Nm_rad: float | None = None
    attitude_kv_Nms_rad: float = 500.0
    stance_ankle_kv_Nms_rad: float | None = None
    stance_ankle_damping_ratio: float = DEFAULT_STANCE_ANKLE_DAMPING_RATIO
    min_load_N: float = 50.0
    stance_rocking_rad_s: float = DEFAULT_STANCE_ROCKING_RAD_S
    stance_heave_damping_ratio: float = DEFAULT_STANCE_HEAVE_DAMPING_RATIO
    load_sharing_speed_m_s: float = DEFAULT_LOAD_SHARING_SPEED_M_S


@dataclass(frozen=True)
class StanceBody:
    """What a loaded ankle carries: the whole body as a pendulum on it.

    Attributes:
        mass_kg: Total mass m in [kg].
        gravity_m_s2: g in [m/s²].
        com_height_above_ankle_m: CoM height h above the ankle joint in [m] at the
            nominal stance.
        ankle_kp_Nm_rad: The joint PD's (ankle pitch, ankle roll) stiffness in [N·m/rad].
        knee_lever_m_rad: r = ∂l/∂θ_knee in [m/rad] of the leg length l (hip to ankle)
            at the nominal stance; 0: no heave damping.
        knee_kp_Nm_rad: The joint PD's knee stiffness in [N·m/rad].
    """

    mass_kg: float
    gravity_m_s2: float
    com_height_above_ankle_m: float
    ankle_kp_Nm_rad: tuple[float, float]
    knee_lever_m_rad: float = 0.0
    knee_kp_Nm_rad: float = 0.0

    @property
    def weight_N(self) -> float:
        """M g in [N]."""
        return self.mass_kg * self.gravity_m_s2


def loaded_ankle_damping_Nms_rad(
    kp_Nm_rad: float, mass_kg: float, gravity_m_s2: float, height_m: float, damping_ratio: float
) -> float:
    """Damping in [N·m·s/rad] that gives a body rocking on a loaded ankle the ratio ζ.

    The body is a point mass m at height h over the ankle spring k_p:
    m h² θ̈ = −(k_p − m g h) θ − k_v θ̇, so k_v = 2 ζ √((k_p − m g h) m h²).
    A spring no stiffer than the toppling m g h has no oscillation to damp: 0.

    Args:
        kp_Nm_rad: The ankle's stiffness in [N·m/rad].
        mass_kg: The body's mass m in [kg].
        gravity_m_s2: g in [m/s²].
        height_m: CoM height h above the ankle in [m].
        damping_ratio: ζ (dimensionless).
    """
    stiffness_Nm_rad = max(kp_Nm_rad - mass_kg * gravity_m_s2 * height_m, 0.0)
    return float(2.0 * damping_ratio * np.sqrt(stiffness_Nm_rad * mass_kg * height_m**2))


def leg_heave_damping_Ns_m(
    knee_kp_Nm_rad: float, lever_m_rad: float, mass_kg: float, damping_ratio: float
) -> float:
    """Vertical damping in [N·s/m] that gives the body bouncing on a loaded leg the ratio ζ.

    The knee spring k_p seen along the leg (length l, r = ∂l/∂θ_knee) is k = k_p / r²;
    the body m on it, m z̈ = −k z − c ż, gets ζ from c = 2 ζ √(k m). 0 when r = 0.

    Args:
        knee_kp_Nm_rad: The knee's stiffness in [N·m/rad].
        lever_m_rad: r in [m/rad].
        mass_kg: The body's mass m in [kg].
        damping_ratio: ζ (dimensionless).
    """
    if lever_m_rad == 0.0:
        return 0.0
    return float(2.0 * damping_ratio * np.sqrt(knee_kp_Nm_rad / lever_m_rad**2 * mass_kg))


def attitude_stiffness_for_rocking_Nm_rad(
    ankle_kp_Nm_rad: float,
    mass_kg: float,
    gravity_m_s2: float,
    height_m: float,
    rocking_rad_s: float,
) -> float:
    """Trunk attitude stiffness in [N·m/rad] that makes the body rock over a loaded foot at ω.

    The body is a point mass m at height h over the ankle. Tilted by θ with the foot
    flat, the ankle spring k_a and the attitude feedback k (the stance hips turn the
    trunk back by its measured tilt) restore it against the toppling m g h:
    m h² θ̈ = −(k_a + k − m g h) θ, so k = m h² ω² + m g h − k_a, and 0 where the
    ankle alone is stiff enough.

    Args:
        ankle_kp_Nm_rad: The joint PD's ankle stiffness k_a about the axis in [N·m/rad].
        mass_kg: The body's mass m in [kg].
        gravity_m_s2: g in [m/s²].
        height_m: CoM height h above the ankle in [m].
        rocking_rad_s: ω in [rad/s].
    """
    needed_Nm_rad = mass_kg * height_m**2 * rocking_rad_s**2 + mass_kg * gravity_m_s2 * height_m
    return float(max(needed_Nm_rad - ankle_kp_Nm_rad, 0.0))


@dataclass(frozen=True)
class LegJoints:
    """Names of the joints of one leg the stabiliser acts on.

    Attributes:
        hip_roll: Hip roll joint (axis ±x).
        hip_pitch: Hip pitch joint (axis ±y).
        ankle_pitch: Ankle pitch joint (axis ±y; about +y, positive is toes down).
        ankle_roll: Ankle roll joint (axis ±x).
        knee: Knee joint, or None (no heave damping).
        axis_signs: Sign (+1 or −1) of the (hip_roll, hip_pitch, ankle_pitch,
            ankle_roll) joint axes along the body's +x, +y, +y, +x in the zero pose:
            a torque about the body axis is the joint torque times the sign.
    """

    hip_roll: str
    hip_pitch: str
    ankle_pitch: str
    ankle_roll: str
    knee: str | None = None
    axis_signs: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)


def cop_bounded_ankle_torques(
    ankle_pitch_Nm: float,
    ankle_roll_Nm: float,
    load_N: float,
    sole: SoleRectangle,
    margin_m: float,
    horizontal_force_N: tuple[float, float] = (0.0, 0.0),
    ankle_height_m: float = 0.0,
) -> tuple[float, float]:
    """Clip ankle torques so that the CoP they imply stays margin_m inside the sole.

    τ_pitch = (p_x − a_x) F_z + h F_x and τ_roll = −(p_y − a_y) F_z − h F_y (see the
    module docstring), so p_x − a_x ∈ [c_x − r_x, c_x + r_x] (r = half size − margin)
    bounds τ_pitch to [(c_x − r_x) F_z + h F_x, (c_x + r_x) F_z + h F_x], and likewise
    for roll.

    Args:
        ankle_pitch_Nm: Asked ankle pitch torque in [N·m] (positive toes down).
        ankle_roll_Nm: Asked ankle roll torque in [N·m].
        load_N: Vertical load of the foot F_z in [N], ≥ 0.
        sole: The sole rectangle relative to the ankle.
        margin_m: Margin in [m], below each half size.
        horizontal_force_N: Ground force (F_x, F_y) on the foot in [N], foot axes.
        ankle_height_m: Ankle height h above the ground in [m].

    Returns:
        The clipped (pitch, roll) torques in [N·m].
    """
    reach_x = max(sole.half_length_m - margin_m, 0.0)
    reach_y = max(sole.half_width_m - margin_m, 0.0)
    if load_N <= 0.0:
        return 0.0, 0.0
    lever_pitch_Nm = ankle_height_m * horizontal_force_N[0]
    lever_roll_Nm = -ankle_height_m * horizontal_force_N[1]
    pitch = np.clip(
        ankle_pitch_Nm,
        (sole.center_x_m - reach_x) * load_N + lever_pitch_Nm,
        (sole.center_x_m + reach_x) * load_N + lever_pitch_Nm,
    )
    roll = np.clip(
        ankle_roll_Nm,
        -(sole.center_y_m + reach_y) * load_N + lever_roll_Nm,
        -(sole.center_y_m - reach_y) * load_N + lever_roll_Nm,
    )
    return float(pitch), float(roll)


class WalkStabiliser(Controller):
    """The inner joint PD plus, on stance legs, ankle and knee damping, a CoP bound, trunk feedback.

    Args:
        inner: The reference-tracking controller (the paper's PD, eq. 23).
        legs: Joints of the (left, right) legs.
        soles: The (left, right) feet's sole rectangles, each about its own ankle.
        body: The body a loaded ankle carries (mass, CoM height, the ankles' stiffness).
        settings: Gains and limits.
        load_sharing: The double support's foot-force difference control (term 5), or
            None.

    Raises:
        SimulationError: Settings out of range (on construction), or a leg joint the
            references do not have (on reset).
    """

    name = "walk_stabiliser"

    def __init__(
        self,
        inner: Controller,
        legs: Sequence[LegJoints],
        soles: Sequence[SoleRectangle],
        body: StanceBody,
        settings: WalkStabiliserSettings | None = None,
        load_sharing: LoadSharing | None = None,
    ) -> None:
        self.inner = inner
        self.load_sharing = load_sharing
        self.legs = tuple(legs)
        self.soles = tuple(soles)
        self.body = body
        self.settings = settings or WalkStabiliserSettings()
        _check(self.legs, self.soles, body, self.settings)
        self.stance_ankle_kv_Nms_rad = self._stance_ankle_kv(self.settings, body)
        self.attitude_kp_Nm_rad = self._attitude_kp(self.settings, body)
        self.stance_heave_kv_Ns_m = leg_heave_damping_Ns_m(
            body.knee_kp_Nm_rad, body.knee_lever_m_rad, body.mass_kg,
            self.settings.stance_heave_damping_ratio,
        )  # fmt: skip
        self._indices: list[tuple[int, int, int, int]] = []
        self._knees: list[int | None] = []
        self._vz_ref_m_s = np.zeros(0)
        self._dt_s = 0.0

    @staticmethod
    def _stance_ankle_kv(s: WalkStabiliserSettings, body: StanceBody) -> tuple[float, float]:
        """(pitch, roll) stance-ankle damping at full load in [N·m·s/rad]: given or derived."""
        if s.stance_ankle_kv_Nms_rad is not None:
            return s.stance_ankle_kv_Nms_rad, s.stance_ankle_kv_Nms_rad
        pitch, roll = (
            loaded_ankle_damping_Nms_rad(
                kp,
                body.mass_kg,
                body.gravity_m_s2,
                body.com_height_above_ankle_m,
                s.stance_ankle_damping_ratio,
            )
            for kp in body.ankle_kp_Nm_rad
        )
        return pitch, roll

    @staticmethod
    def _attitude_kp(s: WalkStabiliserSettings, body: StanceBody) -> tuple[float, float]:
        """(roll, pitch) trunk attitude stiffness in [N·m/rad]: given or derived."""
        if s.attitude_kp_Nm_rad is not None:
            return s.attitude_kp_Nm_rad, s.attitude_kp_Nm_rad
        pitch, roll = (
            attitude_stiffness_for_rocking_Nm_rad(
                kp,
                body.mass_kg,
                body.gravity_m_s2,
                body.com_height_above_ankle_m,
                s.stance_rocking_rad_s,
            )
            for kp in body.ankle_kp_Nm_rad
        )
        return roll, pitch

    def reset(self, references: JointReferences, dt_s: float) -> None:
        """Reset the inner controller and look up the leg joints' columns."""
        self.inner.reset(references, dt_s)
        if self.load_sharing is not None:
            self.load_sharing.reset(references.joint_names, dt_s)
        self._vz_ref_m_s = references.base_velocity_ref_in_world[:, 2]
        self._dt_s = dt_s
        names = list(references.joint_names)
        self._indices = []
        self._knees = []
        for leg in self.legs:
            joints: tuple[str, ...] = (leg.hip_roll, leg.hip_pitch, leg.ankle_pitch, leg.ankle_roll)
            joints += (leg.knee,) if leg.knee is not None else ()
            missing = [name for name in joints if name not in names]
            if missing:
                raise SimulationError(
                    f"stabiliser joints {missing} are not among the references' joints {names}"
                )
            hip_roll, hip_pitch, ankle_pitch, ankle_roll = (names.index(n) for n in joints[:4])
            self._indices.append((hip_roll, hip_pitch, ankle_pitch, ankle_roll))
            self._knees.append(names.index(leg.knee) if leg.knee is not None else None)

    def torques(
        self,
        t: float,
        q: FloatArray,
        dq: FloatArray,
        base_state: BaseState,
        contacts: FootContacts,
    ) -> FloatArray:
        """Inner torques; on loaded legs ankle damping, the CoP bound and attitude feedback."""
        tau = np.array(self.inner.torques(t, q, dq, base_state, contacts), dtype=float)
        readings = (contacts.left, contacts.right)
        loads = (_load_N(contacts.left), _load_N(contacts.right))
        if self.load_sharing is not None:
            # Before the CoP bound, which then clips the ankles' share of it too.
            self.load_sharing.add_torques(t, loads, tau)
        attitude = self._attitude_torques_Nm(base_state)
        # World → foot axes, the feet taken to point as the trunk does.
        cos_yaw, sin_yaw = np.cos(base_state.rpy_rad[2]), np.sin(base_state.rpy_rad[2])
        k = min(round(t / self._dt_s), self._vz_ref_m_s.shape[0] - 1)
        # The body's rocking rate [rad/s] about the feet's (roll, pitch) axes.
        rate_x, rate_y = base_state.angular_velocity_in_world[:2]
        rocking_rad_s = (cos_yaw * rate_x + sin_yaw * rate_y, -sin_yaw * rate_x + cos_yaw * rate_y)
        # The body's heave error [m/s]: planned less measured vertical velocity of the base.
        heave_error_m_s = float(self._vz_ref_m_s[k] - base_state.linear_velocity_in_world[2])
        legs = zip(self.legs, self.soles, self._indices, self._knees, loads, readings, strict=True)
        for leg, sole, joints, knee, load_N, reading in legs:
            if load_N >= self.settings.min_load_N:
                if knee is not None:
                    tau[knee] += self._heave_torque_Nm(load_N, heave_error_m_s)
                share = load_N / sum(loads)
                fx, fy = reading.horizontal_force_in_world_N
                force_in_foot_N = (cos_yaw * fx + sin_yaw * fy, -sin_yaw * fx + cos_yaw * fy)
                self._stance_leg(
                    tau, joints, leg.axis_signs, sole, load_N, share, attitude, rocking_rad_s,
                    force_in_foot_N, reading.ankle_height_m,
                )  # fmt: skip
        return tau

    def _heave_torque_Nm(self, load_N: float, heave_error_m_s: float) -> float:
        """Knee torque in [N·m] of a loaded leg's share of the heave damping.

        The leg pushes the body with F = τ / r (virtual work, l̇ = r θ̇), so the
        force min(F_z / (m g), 1) · c · (v_z,ref − v_z) asks τ = r · F.
        """
        carried = min(load_N / self.body.weight_N, 1.0)
        force_N = carried * self.stance_heave_kv_Ns_m * heave_error_m_s
        return float(self.body.knee_lever_m_rad * force_N)

    def _attitude_torques_Nm(self, base_state: BaseState) -> FloatArray:
        """(roll, pitch) torques in [N·m] about +x, +y of the trunk attitude feedback, unshared."""
        s = self.settings
        tilt_rad = base_state.rpy_rad[:2]
        rate_rad_s = base_state.angular_velocity_in_world[:2]
        # +τ on the thigh is −τ on the trunk: a restoring moment for positive gains.
        kp = np.asarray(self.attitude_kp_Nm_rad)
        return np.asarray(kp * tilt_rad + s.attitude_kv_Nms_rad * rate_rad_s)

    def _stance_leg(
        self,
        tau: FloatArray,
        joints: tuple[int, int, int, int],
        axis_signs: tuple[float, float, float, float],
        sole: SoleRectangle,
        load_N: float,
        share: float,
        attitude_Nm: FloatArray,
        rocking_rad_s: tuple[float, float],
        force_in_foot_N: tuple[float, float],
        ankle_height_m: float,
    ) -> None:
        """Damp and clip a loaded leg's ankles; add its share of the attitude feedback.

        The damping acts on the body's (roll, pitch) rocking rate ``rocking_rad_s``
        in [rad/s] about the foot's +x / +y, as do the CoP bound and the attitude
        feedback, turned into joint torques by the axis signs.
        """
        hip_roll, hip_pitch, ankle_pitch, ankle_roll = joints
        hip_roll_sign, hip_pitch_sign, ankle_pitch_sign, ankle_roll_sign = axis_signs
        carried = min(load_N / self.body.weight_N, 1.0)
        kv_pitch, kv_roll = self.stance_ankle_kv_Nms_rad
        # The ankle joint's rate error of a flat foot under a rigid leg rocking at ω.
        pitch_Nm = tau[ankle_pitch] + carried * kv_pitch * ankle_pitch_sign * rocking_rad_s[1]
        roll_Nm = tau[ankle_roll] + carried * kv_roll * ankle_roll_sign * rocking_rad_s[0]
        pitch_about_y_Nm, roll_about_x_Nm = cop_bounded_ankle_torques(
            ankle_pitch_sign * pitch_Nm,
            ankle_roll_sign * roll_Nm,
            load_N,
            sole,
            self.settings.cop_margin_m,
            force_in_foot_N,
            ankle_height_m,
        )
        tau[ankle_pitch] = ankle_pitch_sign * pitch_about_y_Nm
        tau[ankle_roll] = ankle_roll_sign * roll_about_x_Nm
        tau[hip_roll] += hip_roll_sign * share * attitude_Nm[0]
        tau[hip_pitch] += hip_pitch_sign * share * attitude_Nm[1]


def _load_N(reading: ContactReading) -> float:
    """Vertical load of a foot in [N], 0 when it does not touch."""
    return reading.normal_force_N if reading.in_contact else 0.0


def _check(
    legs: tuple[LegJoints, ...],
    soles: tuple[SoleRectangle, ...],
    body: StanceBody,
    s: WalkStabiliserSettings,
) -> None:
    """Raise SimulationError naming the first setting out of range."""
    if len(legs) != 2:
        raise SimulationError(f"legs: {len(legs)} given; the stabiliser needs (left, right)")
    if len(soles) != 2:
        raise SimulationError(f"soles: {len(soles)} given; the stabiliser needs (left, right)")
    for leg in legs:
        if any(sign not in (1.0, -1.0) for sign in leg.axis_signs):
            raise SimulationError(f"axis_signs = {leg.axis_signs!r}: each must be +1 or -1")
    ankle_kv = s.stance_ankle_kv_Nms_rad
    checks = {
        "body.mass_kg": (body.mass_kg, body.mass_kg > 0.0),
        "body.gravity_m_s2": (body.gravity_m_s2, body.gravity_m_s2 > 0.0),
        "body.com_height_above_ankle_m": (
            body.com_height_above_ankle_m,
            body.com_height_above_ankle_m > 0.0,
        ),
        "body.ankle_kp_Nm_rad": (body.ankle_kp_Nm_rad, min(body.ankle_kp_Nm_rad) >= 0.0),
        "stance_ankle_damping_ratio": (
            s.stance_ankle_damping_ratio,
            s.stance_ankle_damping_ratio >= 0.0,
        ),
        "sole.half_length_m": (
            min(sole.half_length_m for sole in soles),
            min(sole.half_length_m for sole in soles) > 0.0,
        ),
        "sole.half_width_m": (
            min(sole.half_width_m for sole in soles),
            min(sole.half_width_m for sole in soles) > 0.0,
        ),
        "cop_margin_m": (s.cop_margin_m, s.cop_margin_m >= 0.0),
        "attitude_kp_Nm_rad": (
            s.attitude_kp_Nm_rad,
            s.attitude_kp_Nm_rad is None or s.attitude_kp_Nm_rad >= 0.0,
        ),
        "stance_rocking_rad_s": (s.stance_rocking_rad_s, s.stance_rocking_rad_s >= 0.0),
        "stance_heave_damping_ratio": (
            s.stance_heave_damping_ratio,
            s.stance_heave_damping_ratio >= 0.0,
        ),
        "body.knee_kp_Nm_rad": (body.knee_kp_Nm_rad, body.knee_kp_Nm_rad >= 0.0),
        "body.knee_lever_m_rad": (body.knee_lever_m_rad, bool(np.isfinite(body.knee_lever_m_rad))),
        "attitude_kv_Nms_rad": (s.attitude_kv_Nms_rad, s.attitude_kv_Nms_rad >= 0.0),
        "stance_ankle_kv_Nms_rad": (ankle_kv, ankle_kv is None or ankle_kv >= 0.0),
        "min_load_N": (s.min_load_N, s.min_load_N > 0.0),
    }
    for name, (value, valid) in checks.items():
        if not valid:
            raise SimulationError(f"{name} = {value!r}: out of range (sizes > 0, gains ≥ 0)")
