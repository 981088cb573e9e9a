"""The physics-engine interface every simulator backend implements.

The simulate loop (:mod:`runpattern.sim.loop`) talks to a physics engine only
through :class:`Backend`: load a robot, reset its state, step, read the
actuated joints in one batch, write their torques in one batch, read the base
state and the contacts. Joint arrays are always in the fixed order of
``Backend.joint_names`` (the order given when the robot was loaded).

Frames: world x along the running direction, y to the left, z up; the ground
is the plane z = 0. The base pose is the pose of the base *link frame* (the
URDF link origin), not of its inertial frame.
"""

from __future__ import annotations

import abc
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from runpattern.robot.masses import (
    MASSLESS_LINK_INERTIA_KGM2,
    MASSLESS_LINK_MASS_KG,
    check_link_masses,
)
from runpattern.robot.model import body_rotation_in_root_link

from .contact import FootContact
from .rotor_inertia import GearedRotor, geared_rotors
from .urdf_prune import urdf_within_link_limit

if TYPE_CHECKING:
    from runpattern.robot.actuators import ActuatorTable
    from runpattern.robot.description import FrameSpec, RobotDescription

__all__ = [
    "MASSLESS_LINK_INERTIA_KGM2",
    "MASSLESS_LINK_MASS_KG",
    "Backend",
    "BaseState",
    "ContactPoint",
    "ContactReading",
    "FootContacts",
    "RobotLoadSpec",
    "SimSettings",
    "SoleRectangle",
    "links_left_out_of_simulation",
    "robot_load_spec",
]

FloatArray = NDArray[np.float64]

DEFAULT_DT_S = 1e-3
"""Default physics step in [s]; 1 ms: impacts drive the peaks (docs/controller.md)."""

MAX_DT_S = 1e-3
"""Largest physics step accepted in [s]."""

DEFAULT_LATERAL_FRICTION = 1.0
"""Default Coulomb friction coefficient of the ground plane (dimensionless)."""

DEFAULT_SOLVER_ITERATIONS = 50
"""Default constraint-solver iterations per step (the 3.3 m/s runs use 50, docs/controller.md)."""

STANDARD_GRAVITY_M_S2 = 9.81
"""Gravitational acceleration in [m/s^2]."""


@dataclass(frozen=True)
class SimSettings:
    """World settings of a simulation.

    Attributes:
        dt_s: Physics and control step in [s], at most 1 ms.
        lateral_friction: Friction coefficient of the ground plane (dimensionless).
        solver_iterations: Constraint-solver iterations per step.
        gravity_m_s2: Magnitude of gravity in [m/s^2], along −z.
        foot_contact: Contact parameters of the feet (:mod:`runpattern.sim.contact`).
    """

    dt_s: float = DEFAULT_DT_S
    lateral_friction: float = DEFAULT_LATERAL_FRICTION
    solver_iterations: int = DEFAULT_SOLVER_ITERATIONS
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2
    foot_contact: FootContact = field(default_factory=FootContact)


@dataclass(frozen=True)
class RobotLoadSpec:
    """What to load and which of its parts matter to the simulation.

    Attributes:
        urdf_path: The robot's URDF.
        joint_names: Actuated joints, in the order of every joint array.
        left_foot_link: Name of the left sole link.
        right_foot_link: Name of the right sole link.
        fixed_base: Weld the base to the world (tests, benches).
        rotors: Motor rotors to model behind geared joints (reflected inertia,
            see :mod:`runpattern.sim.rotor_inertia`); empty for none.
        massless_links: Non-root links without ``<inertial>``: loaded with
            :data:`MASSLESS_LINK_MASS_KG` (pybullet would give each 1 kg and 1 kg·m²).
        massless_root: The root link has no ``<inertial>``: it is loaded the same way.
        body_rotation_in_root_xyzw: Orientation (x, y, z, w) of the body frame in the
            root link's frame: the base pose is read and set in the body frame
            (identity when they coincide; see ``body_frame_rotation_rpy_rad``).
        package_dirs: Folders searched for ``package://`` mesh URIs (the description's).
    """

    urdf_path: Path
    joint_names: tuple[str, ...]
    left_foot_link: str
    right_foot_link: str
    fixed_base: bool = False
    rotors: tuple[GearedRotor, ...] = ()
    massless_links: tuple[str, ...] = ()
    massless_root: bool = False
    body_rotation_in_root_xyzw: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    package_dirs: tuple[Path, ...] = ()


def robot_load_spec(
    description: RobotDescription,
    actuators: ActuatorTable | None,
    joint_names: Sequence[str] | None = None,
    with_rotors: bool = True,
) -> RobotLoadSpec:
    """Load spec of a described robot: its URDF, joints, soles and (optionally) rotors.

    Args:
        description: The checked robot.yaml.
        actuators: Its actuator table (gear ratios, rotor inertias), or None for no rotors.
        joint_names: Actuated joints in array order; default every movable URDF joint.
            Pass the kinematics' joint order to simulate its trajectory.
        with_rotors: Model the rotor inertia of every joint with an actuator.
    """
    joints = tuple(joint_names or description.urdf_names.movable_joints)
    rotors: tuple[GearedRotor, ...] = ()
    if with_rotors and actuators is not None:
        rotors = geared_rotors(
            joints,
            {a.joint_name: a.gear_ratio for a in actuators.actuators},
            {a.joint_name: a.rotor_inertia_kgm2 for a in actuators.actuators},
        )
    left, right = description.legs
    masses = check_link_masses(description.urdf_path, description.source_path)
    return RobotLoadSpec(
        description.urdf_path,
        joints,
        _link_of(left.sole),
        _link_of(right.sole),
        rotors=rotors,
        massless_links=masses.massless_links,
        massless_root=masses.massless_root,
        body_rotation_in_root_xyzw=_quaternion_xyzw(body_rotation_in_root_link(description)),
        package_dirs=tuple(description.package_dirs),
    )


def links_left_out_of_simulation(description: RobotDescription) -> tuple[str, ...]:
    """Empty frame links the simulator's copy of the URDF leaves out (sorted).

    Non-empty only for a URDF at pybullet's link limit (see
    :mod:`runpattern.sim.urdf_prune`); the same rule the backend loads with.
    """
    left, right = description.legs
    text = description.urdf_path.read_text(encoding="utf-8")
    return urdf_within_link_limit(text, (_link_of(left.sole), _link_of(right.sole))).removed_links


def _link_of(frame: FrameSpec) -> str:
    """The URDF link a frame is fixed to: itself, or the parent of an offset frame.

    Contacts are per link in the simulator, and an offset frame (``{parent,
    offset_m}``) exists in the kinematics' model only; its parent link carries
    the foot's collision shapes.
    """
    return frame.parent_link if frame.parent_link is not None else frame.name


def _quaternion_xyzw(rotation: FloatArray) -> tuple[float, float, float, float]:
    """Unit quaternion (x, y, z, w) of a rotation matrix (Shepperd's method)."""
    m = np.asarray(rotation, dtype=float)
    trace = float(np.trace(m))
    if trace > 0.0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = (
            (m[2, 1] - m[1, 2]) / s,
            (m[0, 2] - m[2, 0]) / s,
            (m[1, 0] - m[0, 1]) / s,
            0.25 * s,
        )
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
        v = [0.0, 0.0, 0.0]
        v[i] = 0.25 * s
        v[j] = (m[j, i] + m[i, j]) / s
        v[k] = (m[k, i] + m[i, k]) / s
        q = (v[0], v[1], v[2], (m[k, j] - m[j, k]) / s)
    x, y, z, w = (float(c) for c in q)
    return (x, y, z, w)


@dataclass(frozen=True)
class BaseState:
    """Pose and twist of the base link frame in the world frame.

    Attributes:
        position_in_world: Link-frame origin (3,) in [m].
        orientation_xyzw: Orientation quaternion (x, y, z, w) (4,).
        rpy_rad: Roll, pitch, yaw (fixed-axis X-Y-Z) (3,) in [rad].
        linear_velocity_in_world: Velocity of the link-frame origin (3,) in [m/s].
        angular_velocity_in_world: Angular velocity (3,) in [rad/s].
    """

    position_in_world: FloatArray
    orientation_xyzw: FloatArray
    rpy_rad: FloatArray
    linear_velocity_in_world: FloatArray
    angular_velocity_in_world: FloatArray

    @property
    def tilt_rad(self) -> float:
        """Angle between the base's z axis and the world's z axis in [rad]."""
        x, y, _, _ = self.orientation_xyzw
        # R[2, 2] = 1 − 2(x² + y²) for a unit quaternion.
        cos_tilt = 1.0 - 2.0 * (x * x + y * y)
        return float(np.arccos(np.clip(cos_tilt, -1.0, 1.0)))


@dataclass(frozen=True)
class ContactReading:
    """Ground contact of one link (a foot: summed over the links welded to it).

    What a flat foot's moment balance about its ankle needs: with the ground
    force (F_x, F_y, F_z) on the foot acting at the centre of pressure p on the
    ground and the ankle a at height h above it, the ankle torques on the foot
    are τ_pitch = (p_x − a_x)·F_z + h·F_x and τ_roll = −(p_y − a_y)·F_z − h·F_y
    (docs/controller.md, "The walking stabiliser").

    Attributes:
        normal_force_N: Sum of the normal forces of its contact points in [N].
        in_contact: Whether the link touches the ground at all.
        horizontal_force_in_world_N: Sum of the friction forces (x, y) the ground
            exerts on the link in [N], world axes; (0, 0) without contact.
        ankle_height_m: Height in [m] above the ground plane of the joint that moves
            the link (a foot's ankle: the origin of the last leg joint); 0 when the
            backend does not report it.
    """

    normal_force_N: float
    in_contact: bool
    horizontal_force_in_world_N: tuple[float, float] = (0.0, 0.0)
    ankle_height_m: float = 0.0


@dataclass(frozen=True)
class ContactPoint:
    """One contact point between a foot and the ground, as the engine reports it.

    Attributes:
        position_in_world: The point on the ground (3,) in [m].
        normal_force_N: Normal force the ground exerts there in [N], ≥ 0.
    """

    position_in_world: FloatArray
    normal_force_N: float


@dataclass(frozen=True)
class SoleRectangle:
    """A foot's contact rectangle in its ankle link's frame (x forward, y left).

    Attributes:
        center_x_m: Rectangle centre ahead of the link origin (the ankle) in [m].
        center_y_m: Rectangle centre left of the link origin in [m].
        half_length_m: Half its length along x in [m].
        half_width_m: Half its width along y in [m].
    """

    center_x_m: float
    center_y_m: float
    half_length_m: float
    half_width_m: float


@dataclass(frozen=True)
class FootContacts:
    """Ground contact of both feet at one instant.

    Attributes:
        left: Left foot contact.
        right: Right foot contact.
    """

    left: ContactReading
    right: ContactReading


class Backend(abc.ABC):
    """A physics engine holding one robot on a flat ground plane."""

    @abc.abstractmethod
    def load_robot(self, spec: RobotLoadSpec) -> None:
        """Load the robot and prepare torque control of its actuated joints.

        Raises:
            SimulationError: The URDF cannot be loaded or names an unknown joint/link.
        """

    @property
    @abc.abstractmethod
    def joint_names(self) -> tuple[str, ...]:
        """Actuated joints, in the order of every joint array."""

    @property
    @abc.abstractmethod
    def foot_link_names(self) -> tuple[str, str]:
        """Names of the (left, right) sole links."""

    @property
    @abc.abstractmethod
    def dt_s(self) -> float:
        """Physics step in [s]."""

    @property
    @abc.abstractmethod
    def robot_mass_kg(self) -> float:
        """Total mass of the loaded robot in [kg]."""

    @property
    @abc.abstractmethod
    def gravity_m_s2(self) -> float:
        """Magnitude of gravity in [m/s^2]."""

    @property
    @abc.abstractmethod
    def joint_position_limits(self) -> tuple[FloatArray, FloatArray]:
        """(lower, upper) position limits (n,) each in [rad] of the actuated joints.

        ±inf where a joint has no limit. The engine does not enforce them: the
        simulate loop applies its own stops there
        (:class:`~runpattern.sim.joint_stops.JointStops`), whose torque it logs.
        """

    @property
    @abc.abstractmethod
    def reflected_inertia_kg_m2(self) -> FloatArray:
        """Reflected rotor inertia N²·I_rotor (n,) in [kg·m²] of the modelled rotors; 0 if none."""

    @abc.abstractmethod
    def joint_inertia_kg_m2(self) -> FloatArray:
        """Effective inertia (n,) in [kg·m²] each actuated joint feels in the current pose.

        1 / (M⁻¹)ᵢᵢ of the joint-space inertia M with the base and every other
        joint free and the rotors included: the smallest inertia the joint can
        feel (contacts and stiff neighbours only add to it).
        """

    @abc.abstractmethod
    def reset(
        self,
        base_position_in_world: Sequence[float],
        base_orientation_xyzw: Sequence[float],
        q_rad: FloatArray,
        dq_rad_s: FloatArray | None = None,
        base_linear_velocity_in_world: Sequence[float] = (0.0, 0.0, 0.0),
        base_angular_velocity_in_world: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> None:
        """Teleport the robot: base link pose and twist, joint positions and velocities."""

    @abc.abstractmethod
    def step(self) -> None:
        """Advance the world by one step, applying the torques last set."""

    @abc.abstractmethod
    def joint_states(self) -> tuple[FloatArray, FloatArray]:
        """Positions in [rad] and velocities in [rad/s] of the actuated joints, (n,) each."""

    @abc.abstractmethod
    def apply_torques(self, torque_Nm: FloatArray) -> None:
        """Set the torques in [N·m] the actuated joints feel during the next step, (n,)."""

    @abc.abstractmethod
    def base_state(self) -> BaseState:
        """Pose and twist of the base link frame."""

    @abc.abstractmethod
    def contact(self, link_name: str) -> ContactReading:
        """Ground contact of the named link."""

    @abc.abstractmethod
    def foot_contacts(self) -> FootContacts:
        """Ground contact of both feet, each summed over its link and links welded to it."""

    def foot_contact_points(self) -> tuple[tuple[ContactPoint, ...], tuple[ContactPoint, ...]]:
        """Ground contact points of the (left, right) foot, for the measured ZMP.

        A backend that cannot report points returns none for either foot (the
        measured ZMP is then undefined, NaN in the log).
        """
        return (), ()

    @abc.abstractmethod
    def non_foot_link_on_ground(self) -> str | None:
        """Name of a link other than a foot touching the ground, or None."""

    @abc.abstractmethod
    def link_position_in_world(self, link_name: str) -> FloatArray:
        """Origin of the named link's frame (3,) in [m]."""

    @abc.abstractmethod
    def render_rgb(
        self,
        width_px: int,
        height_px: int,
        target_in_world: Sequence[float],
        distance_m: float,
        yaw_deg: float,
        pitch_deg: float,
    ) -> NDArray[np.uint8]:
        """Render the scene from an orbit camera as an (height, width, 3) RGB image."""

    @abc.abstractmethod
    def close(self) -> None:
        """Release the engine."""
