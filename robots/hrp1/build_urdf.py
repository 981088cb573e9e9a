"""Generate the HRP1-class humanoid description: URDF, actuator table and robot.yaml.

Run ``python robots/hrp1/build_urdf.py`` to rewrite ``hrp1.urdf``, ``actuators.yaml``
and ``robot.yaml`` next to this file; ``--check`` only compares and exits with
status 1 when a committed file differs from what this script produces.

Every number of the model is a named constant below, with its unit. Each link is
an equivalent homogeneous solid (box or cylinder) of stated mass; its centre of
mass is the solid's centre and its inertia tensor is computed from the solid's
dimensions (never typed by hand). The same solid is the link's visual and
collision shape. Frame links (``l_sole``, ``r_sole``, ``l_wrist``, ``r_wrist``)
carry an explicit zero ``<inertial>`` so pinocchio and pybullet both see 0 kg.

The paper's robot (Kajita et al., section 3.1) is 1600 mm tall, 600 mm wide and
117 kg with batteries, with 12 leg DoF and 16 arm DoF including 1-DoF grippers.
Its nominal leg length l0 = 0.521 m (Table 1) is mapped onto this model as the
hip-pitch-axis-to-ankle distance; see :func:`nominal_stance`.

Uses only the standard library and numpy.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "ACTUATORS",
    "HAND_GAINS_BY_ROLE",
    "JOINTS",
    "LINKS",
    "RUNNING_ARM_GAINS_BY_ROLE",
    "RUNNING_ATTITUDE_GAINS",
    "RUNNING_HEIGHT_GAINS",
    "Actuator",
    "Box",
    "Cylinder",
    "Joint",
    "Link",
    "Motor",
    "NominalStance",
    "com_in_waist_m",
    "link_poses_in_waist",
    "main",
    "nominal_stance",
    "render_actuators_yaml",
    "render_files",
    "render_robot_yaml",
    "render_urdf",
]

FloatArray = NDArray[np.float64]
Vec3 = tuple[float, float, float]

ROBOT_NAME = "hrp1"
OUTPUT_DIR = Path(__file__).resolve().parent
URDF_FILE = "hrp1.urdf"
ACTUATORS_FILE = "actuators.yaml"
ROBOT_FILE = "robot.yaml"

# ---------------------------------------------------------------- pattern link
PATTERN_NEUTRAL_LEG_LENGTH_M = 0.521  # l0 of the paper's Table 1, in [m]

# ---------------------------------------------------------------- geometry [m]
THIGH_LENGTH_M = 0.36  # hip-pitch axis to knee axis (notes: 0.30/0.33 cannot reach)
SHANK_LENGTH_M = 0.36  # knee axis to ankle axes
ANKLE_HEIGHT_M = 0.09  # ankle axes above the sole
HIP_HALF_SPACING_M = 0.10  # hip centres either side of the sagittal plane
HIP_YAW_BELOW_WAIST_M = 0.04  # hip-yaw joint frame below the waist origin
HIP_CENTRE_BELOW_YAW_M = 0.08  # hip roll/pitch centre below the hip-yaw frame (on its axis)
WAIST_TO_CHEST_M = 0.08  # chest frame above the waist origin (top of the pelvis box)
CHEST_TO_NECK_M = 0.38  # neck (head frame) above the chest frame
SHOULDER_ABOVE_CHEST_M = 0.32  # shoulder centres above the chest frame
SHOULDER_HALF_SPACING_M = 0.24  # shoulder centres either side of the sagittal plane
UPPER_ARM_LENGTH_M = 0.25  # shoulder centre to elbow axis
FOREARM_LENGTH_M = 0.25  # elbow axis to wrist centre
GRIPPER_BELOW_WRIST_M = 0.08  # gripper (finger) axis below the wrist centre
GRIPPER_AHEAD_OF_WRIST_M = 0.03  # gripper axis ahead of the wrist centre

# ------------------------------------------------------------------ masses [kg]
WAIST_MASS_KG = 12.0  # pelvis frame, hip-yaw motors' mounts, IMU
CHEST_MASS_KG = 38.0  # trunk structure, computers, motor amplifiers
BATTERY_MASS_KG = 18.0  # NiZn-class pack in the trunk's back (about 1.2 kWh)
HEAD_MASS_KG = 4.0  # cameras and their housing
HIP_YAW_LINK_MASS_KG = 1.5  # hip-yaw motor and gear
HIP_ROLL_LINK_MASS_KG = 2.0  # hip roll/pitch cross with the roll drive
THIGH_MASS_KG = 7.0  # hip-pitch and knee drives, thigh structure
SHANK_MASS_KG = 4.0  # ankle drives, shank structure
ANKLE_LINK_MASS_KG = 0.5  # ankle cross
FOOT_MASS_KG = 2.0  # sole plate and 6-axis force sensor
SHOULDER_PITCH_LINK_MASS_KG = 0.6
SHOULDER_ROLL_LINK_MASS_KG = 0.5
UPPER_ARM_MASS_KG = 1.7
FOREARM_MASS_KG = 1.3
WRIST_YAW_LINK_MASS_KG = 0.3
WRIST_PITCH_LINK_MASS_KG = 0.3
HAND_MASS_KG = 0.6
FINGER_MASS_KG = 0.2
FRAME_LINK_MASS_KG = 0.0  # sole and wrist frame links: frames, not bodies

# ------------------------------------------------------------ shape sizes [m]
WAIST_BOX_M = (0.22, 0.30, 0.16)
CHEST_BOX_M = (0.26, 0.34, 0.38)
CHEST_AHEAD_M = 0.02  # chest box centre ahead of the waist axis
BATTERY_BOX_M = (0.10, 0.30, 0.30)
HEAD_BOX_M = (0.20, 0.20, 0.21)  # top of the head 1.60 m above the sole
HEAD_AHEAD_M = 0.01  # head box centre ahead of the neck
HIP_YAW_RADIUS_M = 0.05
HIP_ROLL_BOX_M = (0.12, 0.10, 0.10)
THIGH_RADIUS_M = 0.065
THIGH_CYLINDER_LENGTH_M = 0.30
THIGH_CENTRE_BELOW_HIP_M = 0.17  # drives sit high in the thigh (human: 0.43 of length)
SHANK_RADIUS_M = 0.055
SHANK_CYLINDER_LENGTH_M = 0.30
SHANK_CENTRE_BELOW_KNEE_M = 0.16
ANKLE_BOX_M = (0.06, 0.06, 0.06)
FOOT_BOX_M = (0.24, 0.14, 0.05)  # sole about 0.24 x 0.14 m, centred under the ankle
SHOULDER_PITCH_RADIUS_M = 0.055
SHOULDER_PITCH_LENGTH_M = 0.08
SHOULDER_ROLL_BOX_M = (0.08, 0.08, 0.06)
SHOULDER_ROLL_CENTRE_BELOW_M = 0.05
UPPER_ARM_RADIUS_M = 0.06  # sets the width: 2 (0.24 + 0.06) = 0.60 m
UPPER_ARM_CYLINDER_LENGTH_M = 0.17
UPPER_ARM_CENTRE_BELOW_M = 0.125
FOREARM_RADIUS_M = 0.05
FOREARM_CYLINDER_LENGTH_M = 0.17
FOREARM_CENTRE_BELOW_M = 0.12
WRIST_YAW_RADIUS_M = 0.035
WRIST_YAW_LENGTH_M = 0.04
WRIST_YAW_CENTRE_ABOVE_M = 0.02
WRIST_PITCH_BOX_M = (0.05, 0.05, 0.05)
HAND_BOX_M = (0.05, 0.09, 0.10)
HAND_CENTRE_BELOW_M = 0.06
FINGER_BOX_M = (0.02, 0.06, 0.06)
FINGER_CENTRE_BELOW_M = 0.03

# ------------------------------------------------------- joint ranges [rad]
# Convention: x forward, y left, z up; a positive angle turns the child about the
# joint axis by the right-hand rule. Positive hip pitch swings the leg backward,
# positive knee flexes it (foot goes behind the knee), positive ankle pitch
# turns the toes down, positive elbow swings the forearm backward. See README.md.
HIP_YAW_RANGE_RAD = (-0.8, 0.8)
HIP_ROLL_OUTWARD_RAD = 0.8  # abduction
HIP_ROLL_INWARD_RAD = 0.4  # adduction
HIP_PITCH_RANGE_RAD = (-2.0, 0.8)  # flexion (leg forward) is negative
KNEE_RANGE_RAD = (0.0, 2.6)  # flexion is positive
ANKLE_PITCH_RANGE_RAD = (-1.4, 1.0)
ANKLE_ROLL_RANGE_RAD = (-0.5, 0.5)
SHOULDER_PITCH_RANGE_RAD = (-3.0, 1.5)  # negative raises the arm forward
SHOULDER_ROLL_OUTWARD_RAD = 2.5
SHOULDER_ROLL_INWARD_RAD = 0.2
SHOULDER_YAW_RANGE_RAD = (-1.6, 1.6)
ELBOW_RANGE_RAD = (-2.5, 0.0)  # flexion (forearm forward) is negative
WRIST_YAW_RANGE_RAD = (-1.6, 1.6)
WRIST_PITCH_RANGE_RAD = (-1.2, 1.2)
WRIST_ROLL_RANGE_RAD = (-1.2, 1.2)
GRIPPER_RANGE_RAD = (0.0, 1.0)

# ------------------------------------------------------------- motors, gears
HARMONIC_DRIVE_EFFICIENCY = 0.8  # dimensionless, catalogue range 0.7-0.85 at rated load
RAD_S_PER_RPM = 2.0 * math.pi / 60.0


@dataclass(frozen=True)
class Motor:
    """A DC servomotor class (catalogue-like values).

    Attributes:
        name: Label used in README.md.
        rotor_inertia_kgm2: Rotor inertia in [kg m^2].
        peak_torque_Nm: Short-term torque at the amplifier's current limit, in [N m].
        max_speed_rpm: Highest speed at the supply voltage, in [rpm].
    """

    name: str
    rotor_inertia_kgm2: float
    peak_torque_Nm: float
    max_speed_rpm: float


MOTOR_150W = Motor("150 W DC", 1.35e-5, 2.5, 7600.0)
MOTOR_90W = Motor("90 W DC", 6.8e-6, 0.95, 7000.0)
MOTOR_60W = Motor("60 W DC", 3.3e-6, 0.5, 8000.0)
MOTOR_20W = Motor("20 W DC", 1.1e-6, 0.12, 10000.0)


@dataclass(frozen=True)
class Actuator:
    """A motor behind a harmonic drive of a given ratio.

    Attributes:
        motor: The motor class.
        gear_ratio: Reduction ratio, dimensionless (joint turns once per ``gear_ratio``).
    """

    motor: Motor
    gear_ratio: float

    @property
    def torque_limit_Nm(self) -> float:
        """Joint torque limit in [N m]: peak motor torque x ratio x drive efficiency."""
        return self.motor.peak_torque_Nm * self.gear_ratio * HARMONIC_DRIVE_EFFICIENCY

    @property
    def velocity_limit_rad_s(self) -> float:
        """Joint speed limit in [rad/s]: highest motor speed over the ratio."""
        return self.motor.max_speed_rpm * RAD_S_PER_RPM / self.gear_ratio


ACTUATOR_BY_JOINT_KIND: dict[str, Actuator] = {
    "hip_yaw": Actuator(MOTOR_90W, 120.0),
    "hip_roll": Actuator(MOTOR_150W, 160.0),
    "hip_pitch": Actuator(MOTOR_150W, 160.0),
    "knee": Actuator(MOTOR_150W, 160.0),
    "ankle_pitch": Actuator(MOTOR_150W, 100.0),
    "ankle_roll": Actuator(MOTOR_90W, 160.0),
    "shoulder_pitch": Actuator(MOTOR_60W, 160.0),
    "shoulder_roll": Actuator(MOTOR_60W, 160.0),
    "shoulder_yaw": Actuator(MOTOR_60W, 120.0),
    "elbow": Actuator(MOTOR_60W, 120.0),
    "wrist_yaw": Actuator(MOTOR_20W, 100.0),
    "wrist_pitch": Actuator(MOTOR_20W, 100.0),
    "wrist_roll": Actuator(MOTOR_20W, 100.0),
    "gripper": Actuator(MOTOR_20W, 100.0),
}

LEG_JOINT_KINDS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
ARM_JOINT_KINDS = (
    "shoulder_pitch",
    "shoulder_roll",
    "shoulder_yaw",
    "elbow",
    "wrist_yaw",
    "wrist_pitch",
    "wrist_roll",
    "gripper",
)
ARM_SWING_JOINT_KINDS = ("shoulder_pitch", "elbow")
SIDES = {"l": ("left", 1.0), "r": ("right", -1.0)}  # prefix -> (name, sign of y)


# ------------------------------------------------------------------- shapes
@dataclass(frozen=True)
class Box:
    """A homogeneous box aligned with its link frame.

    Attributes:
        size_m: Edge lengths along x, y, z in [m].
    """

    size_m: Vec3

    def inertia_kgm2(self, mass_kg: float) -> FloatArray:
        """Inertia about the centre, in [kg m^2], of a box of ``mass_kg`` in [kg]."""
        a, b, c = self.size_m
        return mass_kg / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])

    def half_extents_m(self) -> FloatArray:
        """Half the edge lengths in [m], along the link axes."""
        return 0.5 * np.array(self.size_m)

    def urdf_geometry(self) -> str:
        """The ``<geometry>`` body for URDF."""
        return '<box size="{} {} {}"/>'.format(*(_fmt(v) for v in self.size_m))

    def urdf_rpy(self) -> Vec3:
        """Orientation of the shape in the link frame, roll-pitch-yaw in [rad]."""
        return (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Cylinder:
    """A homogeneous cylinder whose axis is one of the link axes.

    Attributes:
        radius_m: Radius in [m].
        length_m: Length along the axis in [m].
        axis: ``"x"``, ``"y"`` or ``"z"``.
    """

    radius_m: float
    length_m: float
    axis: str = "z"

    def inertia_kgm2(self, mass_kg: float) -> FloatArray:
        """Inertia about the centre, in [kg m^2], of a cylinder of ``mass_kg`` in [kg]."""
        r, h = self.radius_m, self.length_m
        transverse = mass_kg * (3.0 * r * r + h * h) / 12.0
        diagonal = [transverse, transverse, transverse]
        diagonal["xyz".index(self.axis)] = 0.5 * mass_kg * r * r
        return np.diag(diagonal)

    def half_extents_m(self) -> FloatArray:
        """Half-extents of the bounding box in [m], along the link axes."""
        half = np.full(3, self.radius_m)
        half["xyz".index(self.axis)] = 0.5 * self.length_m
        return half

    def urdf_geometry(self) -> str:
        """The ``<geometry>`` body for URDF (URDF cylinders lie along z)."""
        return f'<cylinder radius="{_fmt(self.radius_m)}" length="{_fmt(self.length_m)}"/>'

    def urdf_rpy(self) -> Vec3:
        """Rotation turning URDF's z-aligned cylinder onto ``axis``, roll-pitch-yaw in [rad]."""
        return {"x": (0.0, math.pi / 2, 0.0), "y": (math.pi / 2, 0.0, 0.0), "z": (0.0, 0.0, 0.0)}[
            self.axis
        ]


Shape = Box | Cylinder


@dataclass(frozen=True)
class Link:
    """A rigid link: mass, shape and the shape's centre in the link frame.

    Attributes:
        name: URDF link name.
        mass_kg: Mass in [kg].
        shape: Homogeneous solid, or None for a frame link (mass must be 0).
        centre_in_link_m: Centre of the solid (= centre of mass) in the link frame, in [m].
    """

    name: str
    mass_kg: float
    shape: Shape | None
    centre_in_link_m: Vec3 = (0.0, 0.0, 0.0)

    def inertia_kgm2(self) -> FloatArray:
        """Inertia tensor about the centre of mass, link axes, in [kg m^2]."""
        if self.shape is None:
            return np.zeros((3, 3))
        return self.shape.inertia_kgm2(self.mass_kg)


@dataclass(frozen=True)
class Joint:
    """A URDF joint; ``axis`` is None for a fixed joint.

    Attributes:
        name: URDF joint name.
        parent: Parent link name.
        child: Child link name.
        origin_in_parent_m: Child frame origin in the parent frame, in [m] (no rotation).
        axis: Unit rotation axis in the child frame, or None for a fixed joint.
        lower_rad: Lower position limit in [rad].
        upper_rad: Upper position limit in [rad].
    """

    name: str
    parent: str
    child: str
    origin_in_parent_m: Vec3
    axis: Vec3 | None = None
    lower_rad: float = 0.0
    upper_rad: float = 0.0


X_AXIS: Vec3 = (1.0, 0.0, 0.0)
Y_AXIS: Vec3 = (0.0, 1.0, 0.0)
Z_AXIS: Vec3 = (0.0, 0.0, 1.0)


def _sided_range(outward_rad: float, inward_rad: float, sign: float) -> tuple[float, float]:
    """Roll range: positive roll moves a left limb outward and a right limb inward."""
    return (-inward_rad, outward_rad) if sign > 0 else (-outward_rad, inward_rad)


def _leg(prefix: str, sign: float) -> tuple[list[Link], list[Joint]]:
    """Links and joints of one leg; ``sign`` is +1 for the left leg, -1 for the right."""
    p = prefix
    links = [
        Link(f"{p}_hip_yaw_link", HIP_YAW_LINK_MASS_KG,
             Cylinder(HIP_YAW_RADIUS_M, HIP_CENTRE_BELOW_YAW_M),
             (0, 0, -HIP_CENTRE_BELOW_YAW_M / 2)),
        Link(f"{p}_hip_roll_link", HIP_ROLL_LINK_MASS_KG, Box(HIP_ROLL_BOX_M)),
        Link(f"{p}_thigh", THIGH_MASS_KG, Cylinder(THIGH_RADIUS_M, THIGH_CYLINDER_LENGTH_M),
             (0, 0, -THIGH_CENTRE_BELOW_HIP_M)),
        Link(f"{p}_shank", SHANK_MASS_KG, Cylinder(SHANK_RADIUS_M, SHANK_CYLINDER_LENGTH_M),
             (0, 0, -SHANK_CENTRE_BELOW_KNEE_M)),
        Link(f"{p}_ankle_link", ANKLE_LINK_MASS_KG, Box(ANKLE_BOX_M)),
        Link(f"{p}_foot", FOOT_MASS_KG, Box(FOOT_BOX_M),
             (0, 0, -ANKLE_HEIGHT_M + FOOT_BOX_M[2] / 2)),
        Link(f"{p}_sole", FRAME_LINK_MASS_KG, None),
    ]  # fmt: skip
    roll = _sided_range(HIP_ROLL_OUTWARD_RAD, HIP_ROLL_INWARD_RAD, sign)
    joints = [
        Joint(f"{p}_hip_yaw", "waist", links[0].name,
              (0, sign * HIP_HALF_SPACING_M, -HIP_YAW_BELOW_WAIST_M), Z_AXIS, *HIP_YAW_RANGE_RAD),
        Joint(f"{p}_hip_roll", links[0].name, links[1].name,
              (0, 0, -HIP_CENTRE_BELOW_YAW_M), X_AXIS, *roll),
        Joint(f"{p}_hip_pitch", links[1].name, links[2].name, (0, 0, 0), Y_AXIS,
              *HIP_PITCH_RANGE_RAD),
        Joint(f"{p}_knee", links[2].name, links[3].name, (0, 0, -THIGH_LENGTH_M), Y_AXIS,
              *KNEE_RANGE_RAD),
        Joint(f"{p}_ankle_pitch", links[3].name, links[4].name, (0, 0, -SHANK_LENGTH_M), Y_AXIS,
              *ANKLE_PITCH_RANGE_RAD),
        Joint(f"{p}_ankle_roll", links[4].name, links[5].name, (0, 0, 0), X_AXIS,
              *ANKLE_ROLL_RANGE_RAD),
        Joint(f"{p}_sole_fixed", links[5].name, links[6].name, (0, 0, -ANKLE_HEIGHT_M)),
    ]  # fmt: skip
    return links, joints


def _arm(prefix: str, sign: float) -> tuple[list[Link], list[Joint]]:
    """Links and joints of one arm with its gripper; ``sign`` is +1 left, -1 right."""
    p = prefix
    links = [
        Link(f"{p}_shoulder_pitch_link", SHOULDER_PITCH_LINK_MASS_KG,
             Cylinder(SHOULDER_PITCH_RADIUS_M, SHOULDER_PITCH_LENGTH_M, "y")),
        Link(f"{p}_shoulder_roll_link", SHOULDER_ROLL_LINK_MASS_KG, Box(SHOULDER_ROLL_BOX_M),
             (0, 0, -SHOULDER_ROLL_CENTRE_BELOW_M)),
        Link(f"{p}_upper_arm", UPPER_ARM_MASS_KG,
             Cylinder(UPPER_ARM_RADIUS_M, UPPER_ARM_CYLINDER_LENGTH_M),
             (0, 0, -UPPER_ARM_CENTRE_BELOW_M)),
        Link(f"{p}_forearm", FOREARM_MASS_KG, Cylinder(FOREARM_RADIUS_M, FOREARM_CYLINDER_LENGTH_M),
             (0, 0, -FOREARM_CENTRE_BELOW_M)),
        Link(f"{p}_wrist_yaw_link", WRIST_YAW_LINK_MASS_KG,
             Cylinder(WRIST_YAW_RADIUS_M, WRIST_YAW_LENGTH_M), (0, 0, WRIST_YAW_CENTRE_ABOVE_M)),
        Link(f"{p}_wrist_pitch_link", WRIST_PITCH_LINK_MASS_KG, Box(WRIST_PITCH_BOX_M)),
        Link(f"{p}_hand", HAND_MASS_KG, Box(HAND_BOX_M), (0, 0, -HAND_CENTRE_BELOW_M)),
        Link(f"{p}_finger", FINGER_MASS_KG, Box(FINGER_BOX_M), (0, 0, -FINGER_CENTRE_BELOW_M)),
        Link(f"{p}_wrist", FRAME_LINK_MASS_KG, None),
    ]  # fmt: skip
    roll = _sided_range(SHOULDER_ROLL_OUTWARD_RAD, SHOULDER_ROLL_INWARD_RAD, sign)
    joints = [
        Joint(f"{p}_shoulder_pitch", "chest", links[0].name,
              (0, sign * SHOULDER_HALF_SPACING_M, SHOULDER_ABOVE_CHEST_M), Y_AXIS,
              *SHOULDER_PITCH_RANGE_RAD),
        Joint(f"{p}_shoulder_roll", links[0].name, links[1].name, (0, 0, 0), X_AXIS, *roll),
        Joint(f"{p}_shoulder_yaw", links[1].name, links[2].name, (0, 0, 0), Z_AXIS,
              *SHOULDER_YAW_RANGE_RAD),
        Joint(f"{p}_elbow", links[2].name, links[3].name, (0, 0, -UPPER_ARM_LENGTH_M), Y_AXIS,
              *ELBOW_RANGE_RAD),
        Joint(f"{p}_wrist_yaw", links[3].name, links[4].name, (0, 0, -FOREARM_LENGTH_M), Z_AXIS,
              *WRIST_YAW_RANGE_RAD),
        Joint(f"{p}_wrist_pitch", links[4].name, links[5].name, (0, 0, 0), Y_AXIS,
              *WRIST_PITCH_RANGE_RAD),
        Joint(f"{p}_wrist_roll", links[5].name, links[6].name, (0, 0, 0), X_AXIS,
              *WRIST_ROLL_RANGE_RAD),
        Joint(f"{p}_gripper", links[6].name, links[7].name,
              (GRIPPER_AHEAD_OF_WRIST_M, 0, -GRIPPER_BELOW_WRIST_M), Y_AXIS, *GRIPPER_RANGE_RAD),
        Joint(f"{p}_wrist_fixed", links[6].name, links[8].name, (0, 0, 0)),
    ]  # fmt: skip
    return links, joints


def _trunk() -> tuple[list[Link], list[Joint]]:
    """Waist (free-flyer root), chest, battery pack and head; rigidly fixed together."""
    links = [
        Link("waist", WAIST_MASS_KG, Box(WAIST_BOX_M)),  # CoM at the link origin (pybullet base)
        Link("chest", CHEST_MASS_KG, Box(CHEST_BOX_M), (CHEST_AHEAD_M, 0, CHEST_BOX_M[2] / 2)),
        Link("battery", BATTERY_MASS_KG, Box(BATTERY_BOX_M)),
        Link("head", HEAD_MASS_KG, Box(HEAD_BOX_M), (HEAD_AHEAD_M, 0, HEAD_BOX_M[2] / 2)),
    ]
    battery_x_m = CHEST_AHEAD_M - CHEST_BOX_M[0] / 2 - BATTERY_BOX_M[0] / 2  # on the back
    joints = [
        Joint("waist_to_chest", "waist", "chest", (0, 0, WAIST_TO_CHEST_M)),
        Joint("chest_to_battery", "chest", "battery", (battery_x_m, 0, CHEST_BOX_M[2] / 2)),
        Joint("chest_to_head", "chest", "head", (0, 0, CHEST_TO_NECK_M)),
    ]
    return links, joints


def _assemble() -> tuple[tuple[Link, ...], tuple[Joint, ...]]:
    """The whole tree in URDF order: waist, legs, rest of the trunk, arms; left first.

    pybullet numbers joints in file order and pinocchio depth-first; this order
    makes both list the actuated joints as legs (left, right) then arms (left, right).
    """
    links: list[Link] = []
    joints: list[Joint] = []
    for prefix, (_, sign) in SIDES.items():
        leg_links, leg_joints = _leg(prefix, sign)
        links += leg_links
        joints += leg_joints
    trunk_links, trunk_joints = _trunk()
    links = [trunk_links[0], *links, *trunk_links[1:]]
    joints += trunk_joints
    for prefix, (_, sign) in SIDES.items():
        arm_links, arm_joints = _arm(prefix, sign)
        links += arm_links
        joints += arm_joints
    return tuple(links), tuple(joints)


LINKS, JOINTS = _assemble()
ACTUATORS: dict[str, Actuator] = {
    f"{prefix}_{kind}": ACTUATOR_BY_JOINT_KIND[kind]
    for kinds in (LEG_JOINT_KINDS, ARM_JOINT_KINDS)
    for prefix in SIDES
    for kind in kinds
}


# ------------------------------------------------------------------ gains
#: Joint PD gains (kp [N·m/rad], kv [N·m·s/rad]) by role, written into robot.yaml's
#: `gains:` over the derived ones: the gains that held this 117 kg robot standing,
#: hopping and walking (docs/controller.md, "Gains"; next to the derived rule in
#: docs/robots.md). They are stable here only with the rotors modelled.
HAND_GAINS_BY_ROLE: dict[str, tuple[float, float]] = {
    "hip_yaw": (5e3, 10.0),
    "hip_roll": (1e4, 100.0),
    "hip_pitch": (1e4, 100.0),
    "knee": (1e4, 100.0),
    "ankle_pitch": (2e3, 4.0),
    "ankle_roll": (2e3, 4.0),
    "shoulder_pitch": (1e3, 10.0),
    "shoulder_roll": (1e3, 10.0),
    "shoulder_yaw": (1e3, 10.0),
    "elbow": (5e2, 5.0),
    "wrist_yaw": (1e2, 1.0),
    "wrist_pitch": (1e2, 1.0),
    "wrist_roll": (1e2, 1.0),
    "gripper": (5e1, 0.5),
}
#: The stabilised running controller's lighter arm gains (kv·dt well under the
#: joint's own inertia: about 5e-3 kg·m² about the upper arm's axis, 5e-4 to 4e-3
#: about the wrist axes, 2.5e-4 about the finger), `stabilised_run.joint_gains`.
RUNNING_ARM_GAINS_BY_ROLE: dict[str, tuple[float, float]] = {
    "shoulder_yaw": (50.0, 0.5),
    "wrist_yaw": (5.0, 0.05),
    "wrist_pitch": (5.0, 0.05),
    "wrist_roll": (5.0, 0.05),
    "gripper": (2.0, 0.02),
}
#: Stance CoM height PD of the stabilised run: kp [N/m], kv [N·s/m].
RUNNING_HEIGHT_GAINS = (2.0e4, 2.0e3)
#: Trunk roll, pitch, yaw PD of the stabilised run: kp [N·m/rad], kv [N·m·s/rad].
RUNNING_ATTITUDE_GAINS = ((2000.0, 2000.0, 400.0), (150.0, 150.0, 40.0))


def _gain_lines(gains: dict[str, tuple[float, float]], indent: str) -> list[str]:
    return [
        f"{indent}{role}: {{kp: {_fmt(kp)}, kv: {_fmt(kv)}}}" for role, (kp, kv) in gains.items()
    ]


# ------------------------------------------------------------------ rendering
def _fmt(value: float) -> str:
    """Shortest round-trip text of a float (17 significant digits at most)."""
    return repr(float(value)) if value != 0 else "0"


def _vec(values: Vec3 | FloatArray) -> str:
    return " ".join(_fmt(v) for v in values)


def _urdf_link(link: Link) -> str:
    inertia = link.inertia_kgm2()
    lines = [
        f'  <link name="{link.name}">',
        "    <inertial>",
        f'      <origin xyz="{_vec(link.centre_in_link_m)}" rpy="0 0 0"/>',
        f'      <mass value="{_fmt(link.mass_kg)}"/>',
        f'      <inertia ixx="{_fmt(inertia[0, 0])}" ixy="0" ixz="0"'
        f' iyy="{_fmt(inertia[1, 1])}" iyz="0" izz="{_fmt(inertia[2, 2])}"/>',
        "    </inertial>",
    ]
    if link.shape is not None:
        origin = (
            f'<origin xyz="{_vec(link.centre_in_link_m)}" rpy="{_vec(link.shape.urdf_rpy())}"/>'
        )
        geometry = f"<geometry>{link.shape.urdf_geometry()}</geometry>"
        lines.append(f'    <visual>{origin}{geometry}<material name="grey"/></visual>')
        lines.append(f"    <collision>{origin}{geometry}</collision>")
    lines.append("  </link>")
    return "\n".join(lines)


def _urdf_joint(joint: Joint) -> str:
    kind = "fixed" if joint.axis is None else "revolute"
    lines = [
        f'  <joint name="{joint.name}" type="{kind}">',
        f'    <parent link="{joint.parent}"/>',
        f'    <child link="{joint.child}"/>',
        f'    <origin xyz="{_vec(joint.origin_in_parent_m)}" rpy="0 0 0"/>',
    ]
    if joint.axis is not None:
        actuator = ACTUATORS[joint.name]
        lines.append(f'    <axis xyz="{_vec(joint.axis)}"/>')
        lines.append(
            f'    <limit lower="{_fmt(joint.lower_rad)}" upper="{_fmt(joint.upper_rad)}"'
            f' effort="{_fmt(actuator.torque_limit_Nm)}"'
            f' velocity="{_fmt(actuator.velocity_limit_rad_s)}"/>'
        )
    lines.append("  </joint>")
    return "\n".join(lines)


def render_urdf() -> str:
    """The URDF text of the model."""
    header = [
        '<?xml version="1.0"?>',
        f"<!-- Generated by robots/hrp1/build_urdf.py; do not edit. Total mass"
        f" {_fmt(round(sum(link.mass_kg for link in LINKS), 9))} kg. -->",
        f'<robot name="{ROBOT_NAME}">',
        '  <material name="grey"><color rgba="0.7 0.7 0.75 1"/></material>',
    ]
    by_child = {joint.child: joint for joint in JOINTS}
    body = [_urdf_link(LINKS[0])]
    for link in LINKS[1:]:
        body.append(_urdf_joint(by_child[link.name]))
        body.append(_urdf_link(link))
    return "\n".join([*header, *body, "</robot>", ""])


def render_actuators_yaml() -> str:
    """The actuator table: one entry per actuated joint, in URDF order."""
    lines = [
        "# Generated by robots/hrp1/build_urdf.py; do not edit. Derivation: README.md.",
        "# reflected rotor inertia at the joint = gear_ratio**2 * rotor_inertia_kgm2",
    ]
    for joint in JOINTS:
        if joint.axis is None:
            continue
        actuator = ACTUATORS[joint.name]
        lines += [
            f"{joint.name}:",
            f"  gear_ratio: {_fmt(actuator.gear_ratio)}",
            f"  rotor_inertia_kgm2: {_fmt(actuator.motor.rotor_inertia_kgm2)}",
            f"  velocity_limit_rad_s: {_fmt(actuator.velocity_limit_rad_s)}",
            f"  torque_limit_Nm: {_fmt(actuator.torque_limit_Nm)}",
        ]
    return "\n".join([*lines, ""])


# ------------------------------------------------------ kinematics (numpy only)
def _rotation(axis: Vec3, angle_rad: float) -> FloatArray:
    """Rotation matrix about a unit ``axis`` by ``angle_rad`` (Rodrigues)."""
    k = np.array(axis, dtype=float)
    skew = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle_rad) * skew + (1.0 - math.cos(angle_rad)) * skew @ skew


def link_poses_in_waist(
    angles_rad: dict[str, float],
) -> dict[str, tuple[FloatArray, FloatArray]]:
    """Forward kinematics of every link frame relative to the waist frame.

    Args:
        angles_rad: Joint angles in [rad] by joint name; missing joints are at 0.

    Returns:
        Link name -> (rotation (3, 3), origin (3,) in [m]) in the waist frame.
    """
    poses = {"waist": (np.eye(3), np.zeros(3))}
    for joint in JOINTS:  # parents precede children in JOINTS
        rotation, origin = poses[joint.parent]
        child_origin = origin + rotation @ np.array(joint.origin_in_parent_m)
        if joint.axis is not None:
            rotation = rotation @ _rotation(joint.axis, angles_rad.get(joint.name, 0.0))
        poses[joint.child] = (rotation, child_origin)
    return poses


def com_in_waist_m(angles_rad: dict[str, float]) -> FloatArray:
    """Whole-body centre of mass in the waist frame, in [m], at the given joint angles."""
    poses = link_poses_in_waist(angles_rad)
    weighted = np.zeros(3)
    for link in LINKS:
        rotation, origin = poses[link.name]
        weighted += link.mass_kg * (origin + rotation @ np.array(link.centre_in_link_m))
    return weighted / sum(link.mass_kg for link in LINKS)


@dataclass(frozen=True)
class NominalStance:
    """The stance that maps the pattern's l0 onto the robot.

    Attributes:
        joint_angles_rad: Leg joint angles in [rad] by name (arms and yaw/roll at 0).
        knee_bend_rad: Knee angle in [rad] making hip-pitch-axis-to-ankle = l0.
        waist_height_m: Waist origin above the ground in [m].
        com_height_m: Whole-body CoM above the ground in [m].
        height_offset_m: ``com_height_m - l0`` in [m].
        foot_spacing_m: Lateral distance between the sole centres in [m].
    """

    joint_angles_rad: dict[str, float]
    knee_bend_rad: float
    waist_height_m: float
    com_height_m: float
    height_offset_m: float
    foot_spacing_m: float


def nominal_stance(leg_length_m: float = PATTERN_NEUTRAL_LEG_LENGTH_M) -> NominalStance:
    """Feet under the hips, soles flat, trunk upright, arms hanging, hip-to-ankle = l.

    The paper's mass height l (eq. 1) is the length of a telescopic leg; here it is
    the distance from the hip-pitch axis to the ankle axes, so the knee angle
    follows from the law of cosines and the hip and ankle pitch keep the ankle
    vertically under the hip and the sole flat.

    Args:
        leg_length_m: Hip-to-ankle distance in [m]; default l0 of Table 1.

    Returns:
        The stance and the CoM height offset of the l -> CoM mapping.
    """
    a, b, d = THIGH_LENGTH_M, SHANK_LENGTH_M, leg_length_m
    knee_rad = math.pi - math.acos((a * a + b * b - d * d) / (2.0 * a * b))
    hip_rad = -math.asin(b * math.sin(knee_rad) / d)  # thigh forward of the hip-ankle line
    angles = {}
    for prefix in SIDES:
        angles[f"{prefix}_hip_pitch"] = hip_rad
        angles[f"{prefix}_knee"] = knee_rad
        angles[f"{prefix}_ankle_pitch"] = -hip_rad - knee_rad  # sole parallel to the waist
    poses = link_poses_in_waist(angles)
    waist_height_m = -float(poses["l_sole"][1][2])
    com_height_m = waist_height_m + float(com_in_waist_m(angles)[2])
    spacing_m = float(poses["l_sole"][1][1] - poses["r_sole"][1][1])
    return NominalStance(
        angles, knee_rad, waist_height_m, com_height_m, com_height_m - d, spacing_m
    )


def render_robot_yaml() -> str:
    """The robot description read by runpattern (schema of the kinematics module)."""
    stance = nominal_stance()

    def names(prefix: str, kinds: tuple[str, ...]) -> str:
        return ", ".join(f"{prefix}_{kind}" for kind in kinds)

    lines = [
        "# Generated by robots/hrp1/build_urdf.py; do not edit. See README.md.",
        f"name: {ROBOT_NAME}",
        f"urdf: {URDF_FILE}                # relative to this file",
        "package_dirs: []               # folders for package:// URIs (none here)",
        f"actuators: {ACTUATORS_FILE}",
        "body_frame: waist              # link that carries the pendulum mass (free-flyer root)",
        "legs:",
    ]
    for prefix, (side, _) in SIDES.items():
        lines.append(
            f"  {side}: {{joints: [{names(prefix, LEG_JOINT_KINDS)}], sole_frame: {prefix}_sole}}"
        )
    lines.append("arms:")
    for prefix, (side, _) in SIDES.items():
        lines.append(
            f"  {side}: {{joints: [{names(prefix, ARM_JOINT_KINDS)}],"
            f" swing_joints: [{names(prefix, ARM_SWING_JOINT_KINDS)}],"
            f" wrist_frame: {prefix}_wrist}}"
        )
    lines += [
        "stance:",
        f"  foot_spacing_m: {_fmt(stance.foot_spacing_m)}",
        f"  knee_bend_rad: {_fmt(stance.knee_bend_rad)}",
        "pendulum:",
        f"  height_offset_m: {_fmt(stance.height_offset_m)}"
        f"  # CoM height {_fmt(round(stance.com_height_m, 6))} m at l0 ="
        f" {_fmt(PATTERN_NEUTRAL_LEG_LENGTH_M)} m",
        "gains:                         # by role, over the derived gains (HAND_GAINS_BY_ROLE)",
        *_gain_lines(HAND_GAINS_BY_ROLE, "  "),
        "stabilised_run:                # the stabilised running controller's own gains",
        "  joint_gains:                 # over gains: (RUNNING_ARM_GAINS_BY_ROLE)",
        *_gain_lines(RUNNING_ARM_GAINS_BY_ROLE, "    "),
        f"  height: {{kp: {_fmt(RUNNING_HEIGHT_GAINS[0])}, kv: {_fmt(RUNNING_HEIGHT_GAINS[1])}}}",
        "  attitude: {kp: [" + ", ".join(_fmt(v) for v in RUNNING_ATTITUDE_GAINS[0]) + "],"
        " kv: [" + ", ".join(_fmt(v) for v in RUNNING_ATTITUDE_GAINS[1]) + "]}",
        "",
    ]
    return "\n".join(lines)


def render_files() -> dict[str, str]:
    """File name -> text of every generated file."""
    return {
        URDF_FILE: render_urdf(),
        ACTUATORS_FILE: render_actuators_yaml(),
        ROBOT_FILE: render_robot_yaml(),
    }


def main(argv: list[str] | None = None) -> int:
    """Write (or with ``--check`` compare) the generated files; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare, do not write")
    args = parser.parse_args(argv)
    stale = []
    for name, text in render_files().items():
        path = OUTPUT_DIR / name
        if args.check:
            if not path.exists() or path.read_text(encoding="utf-8") != text:
                stale.append(name)
        else:
            path.write_text(text, encoding="utf-8")
    for name in stale:
        print(f"{name} differs from the generator output; run build_urdf.py", file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
