"""A switchable walking stabiliser on top of the paper's joint PD (eq. 23).

Selected by ``ControllerKind.STABILISED`` on a walk; ``PAPER_PD``
leaves the walk to eq. 23 alone. The inner controller tracks the IK
references, τ = k_p (θ_d − θ) + k_v (θ̇_d − θ̇), and three documented terms
are added on every foot that carries at least ``min_load_N``:

1. **CoP bound on the stance ankles.** A flat foot can only transmit an ankle
   moment that keeps the centre of pressure on the sole: with the ground force
   F_z and the CoP p relative to the ankle, the foot's moment balance gives
   τ_pitch = (p_x − a_x) F_z and τ_roll = −(p_y − a_y) F_z (the small terms of
   the horizontal force times the ankle height are neglected). The ankle pitch
   and roll torques are clipped to keep p at least ``cop_margin_m`` inside the
   sole rectangle. Under the PD alone the measured ZMP reaches the toe or heel
   edge for tens of milliseconds each step (the multibody ZMP of the walking
   pattern swings about ±7 cm about the cart-table ZMP, and the poorly damped
   rocking of term 3 adds to it): the foot rocks on its edge and, with softer
   gains, pivots in yaw and the robot falls.
2. **Trunk attitude feedback on the stance hips.** What the clipped ankles no
   longer give, the hips do: the trunk's measured roll φ and pitch θ (planned
   upright) add τ_hip_roll = s (k φ + d ω_x), τ_hip_pitch = s (k θ + d ω_y) on
   each loaded leg, s being that foot's share of the vertical load. A hip
   torque acts +τ on the thigh and −τ on the trunk about the joint axis, so the
   trunk feels −s (k φ + d ω_x): a restoring moment.
3. **Stance ankle damping.** The whole body rocks about a stance ankle: with
   the ankle's kp = 1e5 N·m/rad and the body's 75 kg·m² about it, that mode
   (about 36 rad/s) has a damping ratio under 0.04 with the joint PD's
   kv = 200 N·m·s/rad; kv cannot be raised in the PD, since the swing foot's
   inertia (rotor included, about 0.15 kg·m²) bounds explicit damping to
   kv < 2 I/Δt ≈ 300 N·m·s/rad. A loaded ankle adds s·k_a (θ̇_d − θ̇) on pitch
   and roll, applied before the CoP bound (so the bound still holds).

What each term was worth on configs/hrp1_walk.yaml (24 steps each; smallest depth of
the measured ZMP inside the support polygon over single support, paper_pd's gains):
PD alone 0.0 mm (on the toe or heel edge in 35 % of the samples); damping alone
12.8 mm; all three 17.0 mm; without the damping 9.5 mm. The damping is the fix; the
bound and the attitude feedback add margin.

Angles are the base's fixed-axis roll and pitch; the hip axes are taken as the
world's x and y, which holds while the trunk's yaw and tilt stay small (a walk).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

from ...backend import BaseState, ContactReading, FootContacts, SoleRectangle
from ..base import Controller, JointReferences

__all__ = [
    "LegJoints",
    "WalkStabiliser",
    "WalkStabiliserSettings",
    "cop_bounded_ankle_torques",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class WalkStabiliserSettings:
    """Gains and limits of the walking stabiliser.

    Attributes:
        cop_margin_m: Least distance in [m] kept between the CoP the ankle torques
            imply and the sole's border.
        attitude_kp_Nm_rad: Trunk attitude stiffness on the stance hips in [N·m/rad].
        attitude_kv_Nms_rad: Trunk attitude damping on the stance hips in [N·m·s/rad].
        stance_ankle_kv_Nms_rad: Extra damping of a stance ankle at full load in
            [N·m·s/rad], scaled by the foot's share of the load.
        min_load_N: Foot load in [N] from which a foot counts as stance.
    """

    cop_margin_m: float = 0.02
    attitude_kp_Nm_rad: float = 5.0e3
    attitude_kv_Nms_rad: float = 500.0
    stance_ankle_kv_Nms_rad: float = 1.0e3
    min_load_N: float = 50.0


@dataclass(frozen=True)
class LegJoints:
    """Names of the joints of one leg the stabiliser acts on.

    Attributes:
        hip_roll: Hip roll joint (axis x).
        hip_pitch: Hip pitch joint (axis y).
        ankle_pitch: Ankle pitch joint (axis y, positive toes down).
        ankle_roll: Ankle roll joint (axis x).
    """

    hip_roll: str
    hip_pitch: str
    ankle_pitch: str
    ankle_roll: str


def cop_bounded_ankle_torques(
    ankle_pitch_Nm: float,
    ankle_roll_Nm: float,
    load_N: float,
    sole: SoleRectangle,
    margin_m: float,
) -> tuple[float, float]:
    """Clip ankle torques so that the CoP they imply stays margin_m inside the sole.

    τ_pitch = (p_x − a_x) F_z and τ_roll = −(p_y − a_y) F_z (see the module docstring),
    so p_x − a_x ∈ [c_x − h_x + m, c_x + h_x − m] bounds τ_pitch, and likewise for roll.

    Args:
        ankle_pitch_Nm: Asked ankle pitch torque in [N·m] (positive toes down).
        ankle_roll_Nm: Asked ankle roll torque in [N·m].
        load_N: Vertical load of the foot in [N], ≥ 0.
        sole: The sole rectangle relative to the ankle.
        margin_m: Margin in [m], below each half size.

    Returns:
        The clipped (pitch, roll) torques in [N·m].
    """
    reach_x = max(sole.half_length_m - margin_m, 0.0)
    reach_y = max(sole.half_width_m - margin_m, 0.0)
    pitch = np.clip(
        ankle_pitch_Nm, (sole.center_x_m - reach_x) * load_N, (sole.center_x_m + reach_x) * load_N
    )
    roll = np.clip(
        ankle_roll_Nm, -(sole.center_y_m + reach_y) * load_N, -(sole.center_y_m - reach_y) * load_N
    )
    return float(pitch), float(roll)


class WalkStabiliser(Controller):
    """The inner joint PD plus, on stance legs, ankle damping, a CoP bound and trunk feedback.

    Args:
        inner: The reference-tracking controller (the paper's PD, eq. 23).
        legs: Joints of the (left, right) legs.
        sole: The sole rectangle of both feet (mirror-symmetric feet share it).
        settings: Gains and limits.

    Raises:
        SimulationError: Settings out of range (on construction), or a leg joint the
            references do not have (on reset).
    """

    name = "walk_stabiliser"

    def __init__(
        self,
        inner: Controller,
        legs: Sequence[LegJoints],
        sole: SoleRectangle,
        settings: WalkStabiliserSettings | None = None,
    ) -> None:
        self.inner = inner
        self.legs = tuple(legs)
        self.sole = sole
        self.settings = settings or WalkStabiliserSettings()
        _check(self.legs, sole, self.settings)
        self._indices: list[tuple[int, int, int, int]] = []
        self._dq_ref = np.zeros((0, 0))
        self._dt_s = 0.0

    def reset(self, references: JointReferences, dt_s: float) -> None:
        """Reset the inner controller and look up the leg joints' columns."""
        self.inner.reset(references, dt_s)
        self._dq_ref = references.dq_ref_rad_s
        self._dt_s = dt_s
        names = list(references.joint_names)
        self._indices = []
        for leg in self.legs:
            joints = (leg.hip_roll, leg.hip_pitch, leg.ankle_pitch, leg.ankle_roll)
            missing = [name for name in joints if name not in names]
            if missing:
                raise SimulationError(
                    f"stabiliser joints {missing} are not among the references' joints {names}"
                )
            hip_roll, hip_pitch, ankle_pitch, ankle_roll = (names.index(n) for n in joints)
            self._indices.append((hip_roll, hip_pitch, ankle_pitch, ankle_roll))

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
        loads = (_load_N(contacts.left), _load_N(contacts.right))
        attitude = self._attitude_torques_Nm(base_state)
        k = min(round(t / self._dt_s), self._dq_ref.shape[0] - 1)
        rate_error = self._dq_ref[k] - dq
        for joints, load_N in zip(self._indices, loads, strict=True):
            if load_N >= self.settings.min_load_N:
                share = load_N / sum(loads)
                self._stance_leg(tau, joints, load_N, share, attitude, rate_error)
        return tau

    def _attitude_torques_Nm(self, base_state: BaseState) -> FloatArray:
        """(roll, pitch) hip torques in [N·m] of the trunk attitude feedback, before sharing."""
        s = self.settings
        tilt_rad = base_state.rpy_rad[:2]
        rate_rad_s = base_state.angular_velocity_in_world[:2]
        # +τ on the thigh is −τ on the trunk: a restoring moment for positive gains.
        return np.asarray(s.attitude_kp_Nm_rad * tilt_rad + s.attitude_kv_Nms_rad * rate_rad_s)

    def _stance_leg(
        self,
        tau: FloatArray,
        joints: tuple[int, int, int, int],
        load_N: float,
        share: float,
        attitude_Nm: FloatArray,
        rate_error_rad_s: FloatArray,
    ) -> None:
        """Damp and clip a loaded leg's ankles; add its share of the attitude feedback."""
        hip_roll, hip_pitch, ankle_pitch, ankle_roll = joints
        damping = share * self.settings.stance_ankle_kv_Nms_rad
        pitch_Nm = tau[ankle_pitch] + damping * rate_error_rad_s[ankle_pitch]
        roll_Nm = tau[ankle_roll] + damping * rate_error_rad_s[ankle_roll]
        tau[ankle_pitch], tau[ankle_roll] = cop_bounded_ankle_torques(
            pitch_Nm, roll_Nm, load_N, self.sole, self.settings.cop_margin_m
        )
        tau[hip_roll] += share * attitude_Nm[0]
        tau[hip_pitch] += share * attitude_Nm[1]


def _load_N(reading: ContactReading) -> float:
    """Vertical load of a foot in [N], 0 when it does not touch."""
    return reading.normal_force_N if reading.in_contact else 0.0


def _check(legs: tuple[LegJoints, ...], sole: SoleRectangle, s: WalkStabiliserSettings) -> None:
    """Raise SimulationError naming the first setting out of range."""
    if len(legs) != 2:
        raise SimulationError(f"legs: {len(legs)} given; the stabiliser needs (left, right)")
    checks = {
        "sole.half_length_m": (sole.half_length_m, sole.half_length_m > 0.0),
        "sole.half_width_m": (sole.half_width_m, sole.half_width_m > 0.0),
        "cop_margin_m": (s.cop_margin_m, s.cop_margin_m >= 0.0),
        "attitude_kp_Nm_rad": (s.attitude_kp_Nm_rad, s.attitude_kp_Nm_rad >= 0.0),
        "attitude_kv_Nms_rad": (s.attitude_kv_Nms_rad, s.attitude_kv_Nms_rad >= 0.0),
        "stance_ankle_kv_Nms_rad": (s.stance_ankle_kv_Nms_rad, s.stance_ankle_kv_Nms_rad >= 0.0),
        "min_load_N": (s.min_load_N, s.min_load_N > 0.0),
    }
    for name, (value, valid) in checks.items():
        if not valid:
            raise SimulationError(f"{name} = {value!r}: out of range (sizes > 0, gains ≥ 0)")
