"""Options and gains of the stabilised running controller (every part switchable).

The defaults are the ones measured on the HRP1-class model at 3.3 m/s (1 ms,
friction 1); docs/controller.md, "The stabilised running controller", gives
what each part was measured to be worth.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from ...backend import DEFAULT_LATERAL_FRICTION
from .stance_force import SoleLimits
from .swing import SwingSettings

__all__ = [
    "ArmSwingMode",
    "StabilisedGains",
    "StabilisedOptions",
]


class ArmSwingMode(enum.Enum):
    """How the arms counter-swing."""

    EQ24 = "eq24"
    """Wrist x = k_arm · foot x, both relative to the waist (the paper, eq. 24)."""
    HIP_DIFFERENCE = "hip_difference"
    """Shoulder pitch = gain × (other hip pitch − own hip pitch) (docs/controller.md)."""
    OFF = "off"
    """Arms held at their starting pose."""


@dataclass(frozen=True)
class StabilisedGains:
    """Height and attitude gains of the stabilised controller.

    The factory derives them for the robot at hand (mass and centroidal inertia,
    :func:`runpattern.robot.gains.derive_balance_gains`) or takes them from its
    ``robot.yaml`` (``stabilised_run:``); the defaults are HRP1's.

    Attributes:
        height_kp_N_m: CoM height stiffness in stance in [N/m].
        height_kv_Ns_m: CoM height damping in stance in [N·s/m].
        attitude_kp_Nm_rad: Trunk roll, pitch, yaw stiffness (3,) in [N·m/rad].
        attitude_kv_Nms_rad: Trunk roll, pitch, yaw damping (3,) in [N·m·s/rad].
        arm_hip_gain: Shoulder pitch per hip-pitch difference for
            :attr:`ArmSwingMode.HIP_DIFFERENCE` (dimensionless).
    """

    height_kp_N_m: float = 2.0e4
    height_kv_Ns_m: float = 2.0e3
    attitude_kp_Nm_rad: tuple[float, float, float] = (2000.0, 2000.0, 400.0)
    attitude_kv_Nms_rad: tuple[float, float, float] = (150.0, 150.0, 40.0)
    arm_hip_gain: float = 1.5


@dataclass(frozen=True)
class StabilisedOptions:
    """Switches and settings of the stabilised controller (every part on by default).

    Attributes:
        trunk_moment: Hold the trunk attitude with stance-foot moments.
        tilt_remainder: Make what the sole cannot carry by tilting the force.
        yaw_feedback: Include yaw in the trunk moment (else only roll and pitch).
        swing_relative_to_pelvis: Plan the swing relative to the measured pelvis (else world).
        swing_velocity_matching: Start the swing at the measured foot velocity and end it
            moving backward relative to the body (else rest to rest).
        gain_ramp_s: Swing gain ramp after liftoff in [s] (0 for none).
        arm_swing: Arm counter-swing law.
        friction_coefficient: Ground friction the controller assumes (dimensionless).
        friction_margin: Share of it the controller uses (dimensionless, ≤ 1).
        sole_margin: Share of the sole's half sizes the centre of pressure may use.
        sole_half_length_m: Half length of the sole in [m], about the sole frame
            (the factory sets it from the robot's feet; the default is HRP1's).
        sole_half_width_m: Half width of the sole in [m], likewise.
        torsion_radius_m: Torsional friction lever in [m].
        speed_scale: Factor on the commanded speed, making up eq. 14's steady-state
            shortfall (3.3 m/s commanded ran at 2.97 m/s with 1.0, 3.15 with 1.06).
        lateral_feedback_sign: +1 as derived; −1 flips the lateral velocity feedback.
        touchdown_relative_speed_ratio: Swing-foot horizontal velocity relative to
            the pelvis at touchdown, as a multiple of the CoM velocity (−1: at rest in
            the world, matched to the ground; −0.5 left the foot at about 2 m/s
            forward at 3 m/s running and every landing bounced).
        touchdown_vertical_speed_m_s: Downward swing-foot speed at touchdown in [m/s].
        touchdown_approach_s: Time before the predicted touchdown in [s] from which the
            swing foot descends straight at the touchdown speed.
        swing_descent_s: Time before touchdown at which the swing foot starts down in [s].
        swing_clearance_m: Swing-foot rise in [m]; None takes the pattern's swing height.
        min_swing_horizon_s: Shortest swing re-planning horizon in [s].
        lift_speed_m_s: Least upward swing-foot speed at liftoff in [m/s].
        swing_yaw_from_liftoff: Turn the swing sole's yaw from its measured yaw at
            liftoff to the touchdown yaw along the swing (else the touchdown yaw at once).
        liftoff_lead_s: How long before the end of T_support the stance leg is lifted,
            in [s]: the planned force is small there, and the sole needs a few
            milliseconds to leave the ground.
        touchdown_window_s: A swing foot's contact counts as its touchdown only when
            its predicted touchdown is at most this far ahead, in [s] (earlier
            contacts are scuffs).
        stance_rotor_feedforward: Add the rotors' torque armature·q̈ to the stance leg,
            q̈ from the planted sole and the base's wanted acceleration.
        swing_rotor_feedforward: Add armature·q̈_ref to the swing leg's PD, q̈_ref
            from the swing path's acceleration.
        armature_scale: Share of the model's reflected rotor inertia
            (``robot.armature_kgm2``) the simulated joints carry: 1 with the rotors
            modelled (``RunSettings.rotor_inertia``), 0 without them (which turns the
            two rotor feedforwards off; the slip damping then scales on the links).
        stance_force_ramp_s: Time in [s] over which the stance force and the slip
            damping rise from 0 at the (confirmed) touchdown to their full value
            (0: a step).
        landing_hold: During that ramp, blend out the swing PD holding the sole
            where it touched down (pressed into the ground), so the landing leg is
            never left without stiffness while its force is small.
        stance_slip_damping_rate_1_s: Stance-leg damping towards the planted rates,
            per unit of joint inertia, in [1/s]: D = rate·I in [N·m·s/rad], I each leg
            joint's free-floating inertia, links and simulated rotors
            (:func:`.stance.free_floating_joint_inertias_kgm2`), so D·dt/I = rate·dt
            (must stay below 2). 0 turns it off.
    """

    trunk_moment: bool = True
    tilt_remainder: bool = True
    yaw_feedback: bool = True
    swing_relative_to_pelvis: bool = True
    swing_velocity_matching: bool = True
    gain_ramp_s: float = 0.02
    arm_swing: ArmSwingMode = ArmSwingMode.EQ24
    friction_coefficient: float = DEFAULT_LATERAL_FRICTION
    friction_margin: float = 0.8
    sole_margin: float = 0.8
    sole_half_length_m: float = 0.12
    sole_half_width_m: float = 0.07
    torsion_radius_m: float = 0.05
    speed_scale: float = 1.06
    lateral_feedback_sign: float = 1.0
    touchdown_relative_speed_ratio: float = -1.0
    touchdown_vertical_speed_m_s: float = 0.2
    touchdown_approach_s: float = 0.03
    swing_descent_s: float = 0.15
    swing_clearance_m: float | None = None
    min_swing_horizon_s: float = 0.02
    lift_speed_m_s: float = 1.0
    swing_yaw_from_liftoff: bool = True
    liftoff_lead_s: float = 0.01
    touchdown_window_s: float = 0.1
    stance_rotor_feedforward: bool = True
    swing_rotor_feedforward: bool = True
    armature_scale: float = 1.0
    stance_slip_damping_rate_1_s: float = 250.0
    stance_force_ramp_s: float = 0.02
    landing_hold: bool = True

    def sole_limits(self) -> SoleLimits:
        """The sole limits the stance wrench is clipped to."""
        return SoleLimits(
            half_length_m=self.sole_margin * self.sole_half_length_m,
            half_width_m=self.sole_margin * self.sole_half_width_m,
            friction_coefficient=self.friction_margin * self.friction_coefficient,
            torsion_radius_m=self.torsion_radius_m,
        )

    def swing_settings(self, swing_height_m: float) -> SwingSettings:
        """The swing legs' settings; ``swing_height_m`` [m] is the clearance when unset."""
        clearance = self.swing_clearance_m
        if clearance is None:
            clearance = swing_height_m
        return SwingSettings(
            clearance_m=clearance,
            descent_s=self.swing_descent_s,
            approach_s=self.touchdown_approach_s,
            touchdown_vertical_speed_m_s=self.touchdown_vertical_speed_m_s,
            min_horizon_s=self.min_swing_horizon_s,
            relative_to_pelvis=self.swing_relative_to_pelvis,
            match_velocity=self.swing_velocity_matching,
            gain_ramp_s=self.gain_ramp_s,
            lift_speed_m_s=self.lift_speed_m_s,
            yaw_from_liftoff=self.swing_yaw_from_liftoff,
        )
