"""The pybullet implementation of :class:`~runpattern.sim.backend.Backend`.

Settings (docs/controller.md, "pybullet settings that matter"): DIRECT mode, a step of
at most 1 ms, inertia read from the URDF (``URDF_USE_INERTIA_FROM_FILE``, or
pybullet recomputes it from the collision shapes), zero linear and angular
damping on every link (the default damping slows the body in flight), the
default velocity motors disabled (``VELOCITY_CONTROL`` with force 0) so that
``TORQUE_CONTROL`` set before every step is the only actuation, and no joint
speed clip (pybullet clips every joint at 100 rad/s by default: a wrist bouncing
on its stop reached it, and the clip then threw the running robot over). In torque
control pybullet reports no applied torque: the caller logs what it commands.

The robot is loaded from a temporary copy of its URDF, removed right after
loading, in which the actuated joints have no position limits: pybullet would
enforce them with constraints whose torque it does not report, and the simulate
loop applies stops of its own instead (:mod:`runpattern.sim.joint_stops`); the
limits are read from the original file (:attr:`PybulletBackend.joint_position_limits`).
A URDF at pybullet's link limit also loses, in that copy only, the frame links
that carry nothing (:mod:`runpattern.sim.urdf_prune`).

Rotor inertia: when the load spec lists rotors, each rotor is a separate
fixed-base body of one degree of freedom (no shape: it touches and shows nothing),
tied to its joint by a ``JOINT_GEAR`` constraint (see
:mod:`runpattern.sim.rotor_inertia`); the robot itself is loaded unchanged.

Friction: Bullet combines the friction coefficients of two touching bodies
by multiplying them, so every robot link gets coefficient 1 and the plane the
requested one; the product is then the requested coefficient.

pybullet is imported lazily so that ``runpattern solve`` never needs it.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import importlib
import os
import sys
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

from .backend import (
    MASSLESS_LINK_INERTIA_KGM2,
    MASSLESS_LINK_MASS_KG,
    MAX_DT_S,
    Backend,
    BaseState,
    ContactPoint,
    ContactReading,
    FootContacts,
    RobotLoadSpec,
    SimSettings,
    SoleRectangle,
)
from .joint_stops import urdf_joint_limits, urdf_without_limits
from .rotor_inertia import (
    GearedRotor,
    check_rotor_joints,
    reflected_inertia_kg_m2,
    rotor_urdf,
    urdf_with_absolute_meshes,
)
from .urdf_prune import urdf_within_link_limit

__all__ = ["PybulletBackend", "import_pybullet"]

FloatArray = NDArray[np.float64]

BASE_LINK_INDEX = -1
"""pybullet's index of the base link."""

ROBOT_LINK_FRICTION = 1.0
"""Friction coefficient of every robot link; the plane's coefficient is then the contact's."""

PLANE_VISUAL_HALF_EXTENTS_M = (50.0, 50.0, 0.001)
"""Half sizes in [m] of the thin box that draws the ground (a plane shape does not render)."""

GEAR_MAX_FORCE = 1e6
"""Impulse bound of a rotor's gear constraint, in pybullet's force units; never reached."""

ROTOR_JOINT_INDEX = 0
"""pybullet's index of a rotor body's one joint (:func:`~.rotor_inertia.rotor_urdf`)."""

ROTOR_MAX_SPEED_RAD_S = 1e5
"""Speed limit of rotor joints in [rad/s] (pybullet's default 100 rad/s would clip
a rotor turning 160 times faster than a joint)."""

MAX_JOINT_SPEED_RAD_S = 1e5
"""Speed limit of the robot's joints in [rad/s]: far above any motion, so that
pybullet's default clip at 100 rad/s, which is no physics, never acts (a joint's
speed rating is the report's to compare with, not the engine's to enforce)."""

CAMERA_FOV_DEG = 60.0
"""Vertical field of view of the snapshot camera in [deg]."""

CAMERA_NEAR_M = 0.05
"""Near clipping distance of the snapshot camera in [m]."""

CAMERA_FAR_M = 30.0
"""Far clipping distance of the snapshot camera in [m]."""

INSTALL_HINT = "pybullet is needed for simulation: pip install 'pybullet>=3.2.6'"


def import_pybullet() -> ModuleType:
    """Import pybullet on first use.

    Raises:
        SimulationError: pybullet is not installed (with the install command).
    """
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    try:
        return importlib.import_module("pybullet")
    except ImportError as exc:
        raise SimulationError(INSTALL_HINT) from exc


@contextlib.contextmanager
def _quiet_c_output() -> Iterator[None]:
    """Point file descriptors 1 and 2 at /dev/null for the duration (C-level prints too).

    pybullet prints its build time when it is imported and connected; the
    command's stdout is for its own output (e.g. ``--json``), its stderr for errors.
    """
    sys.stdout.flush()
    sys.stderr.flush()
    saved = (os.dup(1), os.dup(2))
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 1)
            os.dup2(devnull.fileno(), 2)
            yield
            # The C library may buffer the banner: flush it while the fds are /dev/null.
            ctypes.CDLL(None).fflush(None)
    finally:
        for fd, copy in zip((1, 2), saved, strict=True):
            os.dup2(copy, fd)
            os.close(copy)


class PybulletBackend(Backend):
    """A pybullet world in DIRECT mode: a flat plane and one torque-controlled robot.

    Args:
        settings: Step, plane friction, solver iterations, gravity.

    Raises:
        SimulationError: pybullet is missing or a setting is out of range.
    """

    def __init__(self, settings: SimSettings | None = None) -> None:
        self._settings = settings or SimSettings()
        _check_settings(self._settings)
        with _quiet_c_output():
            self._p = import_pybullet()
            self._client = self._p.connect(self._p.DIRECT)
        self._robot = -1
        self._spec: RobotLoadSpec | None = None
        self._joint_indices: list[int] = []
        self._dof_joint_indices: list[int] = []
        self._joint_index_by_name: dict[str, int] = {}
        # (rotor body, its joint's index in the robot, gear ratio N) per rotor.
        self._rotor_pairs: list[tuple[int, int, float]] = []
        self._limits: tuple[FloatArray, FloatArray] = (np.zeros(0), np.zeros(0))
        self._removed_links: frozenset[str] = frozenset()
        self._reflected_kg_m2 = np.zeros(0)
        # Row/column of each actuated joint in pybullet's mass matrix.
        self._actuated_columns: list[int] = []
        self._link_index_by_name: dict[str, int] = {}
        self._foot_indices: tuple[int, int] = (0, 0)
        self._foot_groups: tuple[frozenset[int], frozenset[int]] = (frozenset(), frozenset())
        # (links, the one its moving joint carries) per foot: the ankle of the foot's group.
        self._ankle_links: tuple[int, int] = (0, 0)
        self._contact_cache: dict[int, tuple[float, float, float]] | None = None
        self._points_cache: tuple[Any, ...] | None = None
        self._mass_kg = 0.0
        self._base_inertial_position_in_link = np.zeros(3)
        self._base_inertial_orientation_xyzw = np.array([0.0, 0.0, 0.0, 1.0])
        self._inertial_to_link: tuple[Sequence[float], Sequence[float]] = ((0, 0, 0), (0, 0, 0, 1))
        self._base_inertial_at_origin = True
        self._plane = self._make_world()
        # The calls of every control step, bound to this client once (no per-call lookup).
        bound = {"physicsClientId": self._client}
        p = self._p
        self._step_simulation = functools.partial(p.stepSimulation, **bound)
        self._get_joint_states = functools.partial(p.getJointStates, **bound)
        self._set_joint_motor_control_array = functools.partial(
            p.setJointMotorControlArray, **bound
        )
        self._get_base_pose = functools.partial(p.getBasePositionAndOrientation, **bound)
        self._get_base_velocity = functools.partial(p.getBaseVelocity, **bound)
        self._euler_from_quaternion = functools.partial(p.getEulerFromQuaternion, **bound)
        self._get_contact_points = functools.partial(p.getContactPoints, **bound)

    # -- world -------------------------------------------------------------------------

    def _call(self, name: str, *args: Any, **kwargs: Any) -> Any:
        """Call a pybullet function on this client."""
        return getattr(self._p, name)(*args, physicsClientId=self._client, **kwargs)

    def _make_world(self) -> int:
        """Set gravity, step, solver iterations; add the ground plane; return its id."""
        s = self._settings
        self._call("setGravity", 0.0, 0.0, -s.gravity_m_s2)
        self._call(
            "setPhysicsEngineParameter",
            fixedTimeStep=s.dt_s,
            numSolverIterations=s.solver_iterations,
            numSubSteps=0,
        )
        collision = self._call("createCollisionShape", self._p.GEOM_PLANE)
        visual = self._call(
            "createVisualShape",
            self._p.GEOM_BOX,
            halfExtents=PLANE_VISUAL_HALF_EXTENTS_M,
            rgbaColor=(0.8, 0.8, 0.8, 1.0),
            visualFramePosition=(0.0, 0.0, -PLANE_VISUAL_HALF_EXTENTS_M[2]),
        )
        plane = int(self._call("createMultiBody", 0.0, collision, visual))
        self._call("changeDynamics", plane, BASE_LINK_INDEX, lateralFriction=s.lateral_friction)
        return plane

    # -- loading -----------------------------------------------------------------------

    def load_robot(self, spec: RobotLoadSpec) -> None:
        """Load the URDF (with rotors if any), index it, and switch to torque control."""
        if not spec.urdf_path.is_file():
            raise SimulationError(f"robot URDF {str(spec.urdf_path)!r} does not exist")
        self._robot = self._load_urdf(spec)
        self._spec = spec
        self._index_model(spec)
        self._configure_links()
        if dynamics := self._settings.foot_contact.dynamics():
            for link in sorted(self._foot_groups[0] | self._foot_groups[1]):
                self._call("changeDynamics", self._robot, link, **dynamics)
        self._disable_default_motors()
        self._gear_rotors(spec.rotors)
        base_dofs = 0 if spec.fixed_base else 6
        self._actuated_columns = [
            base_dofs + self._dof_joint_indices.index(index) for index in self._joint_indices
        ]

    def _load_urdf(self, spec: RobotLoadSpec) -> int:
        """Load a temporary copy of the URDF with the actuated joints unlimited."""
        original = spec.urdf_path.read_text(encoding="utf-8")
        self._limits = urdf_joint_limits(original, spec.joint_names)
        check_rotor_joints(original, spec.rotors)
        self._reflected_kg_m2 = reflected_inertia_kg_m2(spec.joint_names, spec.rotors)
        # Absolute mesh paths (relative, package://), so the copy loads from anywhere.
        pruned = urdf_within_link_limit(
            urdf_without_limits(original, spec.joint_names),
            (spec.left_foot_link, spec.right_foot_link),
        )
        self._removed_links = frozenset(pruned.removed_links)
        text = urdf_with_absolute_meshes(pruned.text, spec.urdf_path.parent, spec.package_dirs)
        # pybullet loads only from files: an internal copy, removed right after loading.
        with tempfile.TemporaryDirectory(prefix="runpattern-urdf-") as folder:
            path = Path(folder) / spec.urdf_path.name
            path.write_text(text, encoding="utf-8")
            self._call("setAdditionalSearchPath", str(spec.urdf_path.parent))
            return self._load_urdf_file(path, spec.fixed_base, spec.urdf_path)

    def _load_urdf_file(self, path: Path, fixed_base: bool, original: Path) -> int:
        """Load one URDF file with the inertia from the file (errors name the original).

        pybullet's own warnings (one per link without ``<inertial>``, which the
        load spec's ``massless_links`` fix and ``summary.json`` lists) are silenced.
        """
        try:
            with _quiet_c_output():
                return int(
                    self._call(
                        "loadURDF",
                        str(path),
                        flags=self._p.URDF_USE_INERTIA_FROM_FILE,
                        useFixedBase=fixed_base,
                    )
                )
        except self._p.error as exc:
            raise SimulationError(f"pybullet cannot load {str(original)!r}: {exc}") from exc

    def _gear_rotors(self, rotors: tuple[GearedRotor, ...]) -> None:
        """Load one rotor body per rotor, geared to its joint: rotor speed = −N × joint speed."""
        self._rotor_pairs = []
        if not rotors:
            return
        with tempfile.TemporaryDirectory(prefix="runpattern-rotors-") as folder:
            for rotor in rotors:
                path = Path(folder) / f"{rotor.joint_name}_rotor.urdf"
                path.write_text(rotor_urdf(rotor), encoding="utf-8")
                body = self._load_urdf_file(path, True, path)
                self._gear_rotor(body, rotor)

    def _gear_rotor(self, body: int, rotor: GearedRotor) -> None:
        """Free a loaded rotor body's joint and tie it to the robot's joint (JOINT_GEAR)."""
        self._call(
            "setJointMotorControl2", body, ROTOR_JOINT_INDEX, self._p.VELOCITY_CONTROL, force=0.0
        )
        self._call(
            "changeDynamics",
            body,
            ROTOR_JOINT_INDEX,
            linearDamping=0.0,
            angularDamping=0.0,
            jointDamping=0.0,
            maxJointVelocity=ROTOR_MAX_SPEED_RAD_S,
        )
        joint_index = self._joint_index_by_name[rotor.joint_name]
        # JOINT_GEAR enforces q̇_A + ratio · q̇_B = 0 with A the rotor, B the joint; the
        # row acts on the two joint coordinates only (it is a joint-space constraint).
        constraint = self._call(
            "createConstraint",
            body,
            ROTOR_JOINT_INDEX,
            self._robot,
            joint_index,
            jointType=self._p.JOINT_GEAR,
            jointAxis=(0.0, 0.0, 1.0),
            parentFramePosition=(0.0, 0.0, 0.0),
            childFramePosition=(0.0, 0.0, 0.0),
        )
        self._call(
            "changeConstraint",
            constraint,
            gearRatio=rotor.gear_ratio,
            maxForce=GEAR_MAX_FORCE,
            erp=0.0,
        )
        self._rotor_pairs.append((body, joint_index, rotor.gear_ratio))

    def _index_model(self, spec: RobotLoadSpec) -> None:
        """Map joint and link names to pybullet indices; check the spec's names."""
        joint_index_by_name = self._joint_index_by_name
        joint_index_by_name.clear()
        base_name = self._call("getBodyInfo", self._robot)[0].decode()
        self._link_index_by_name = {base_name: BASE_LINK_INDEX}
        self._dof_joint_indices = []
        for index in range(self._call("getNumJoints", self._robot)):
            info = self._call("getJointInfo", self._robot, index)
            joint_index_by_name[info[1].decode()] = index
            self._link_index_by_name[info[12].decode()] = index
            if info[2] != self._p.JOINT_FIXED:
                self._dof_joint_indices.append(index)
        unknown = [name for name in spec.joint_names if name not in joint_index_by_name]
        if unknown:
            raise SimulationError(
                f"joints {unknown} are not in {spec.urdf_path.name}; "
                f"valid choices: {sorted(joint_index_by_name)}"
            )
        self._joint_indices = [joint_index_by_name[name] for name in spec.joint_names]
        self._foot_indices = (
            self._link_index(spec.left_foot_link),
            self._link_index(spec.right_foot_link),
        )
        self._foot_groups = (
            self._rigid_group(self._foot_indices[0]),
            self._rigid_group(self._foot_indices[1]),
        )
        self._ankle_links = (
            self._moving_link(self._foot_groups[0]),
            self._moving_link(self._foot_groups[1]),
        )

    def _moving_link(self, group: frozenset[int]) -> int:
        """The link of a welded group whose parent joint moves: its frame is on that joint.

        A URDF link's frame is its parent joint's origin, so this link's frame
        origin is the foot's ankle (the leg's last joint).
        """
        for index in sorted(group):
            if index == BASE_LINK_INDEX:
                return index  # a foot welded to the root: the root's frame
            if self._call("getJointInfo", self._robot, index)[2] != self._p.JOINT_FIXED:
                return index
        return min(group)

    def _rigid_group(self, link_index: int) -> frozenset[int]:
        """The link and every link welded to it by fixed joints (a sole frame and its foot).

        A sole frame is often a massless, shapeless link fixed to the foot that
        carries the collision box; contacts are summed over the whole group.
        """
        parent_of: dict[int, int] = {}
        fixed: set[int] = set()
        for index in range(self._call("getNumJoints", self._robot)):
            info = self._call("getJointInfo", self._robot, index)
            parent_of[index] = int(info[16])
            if info[2] == self._p.JOINT_FIXED:
                fixed.add(index)
        group = {link_index}
        changed = True
        while changed:
            changed = False
            for child in fixed:
                # A fixed joint welds child and parent: grow the group across it.
                if (child in group) != (parent_of[child] in group):
                    group |= {child, parent_of[child]}
                    changed = True
        return frozenset(group)

    def _link_index(self, link_name: str) -> int:
        """Index pybullet gives a link, by name."""
        try:
            return self._link_index_by_name[link_name]
        except KeyError:
            raise SimulationError(
                f"link {link_name!r} is not in the robot; "
                f"valid choices: {sorted(self._link_index_by_name)}"
            ) from None

    def _zero_massless_links(self, spec: RobotLoadSpec) -> None:
        """Load links without ``<inertial>`` as nearly massless (pybullet: 1 kg, 1 kg·m²).

        Each gets :data:`MASSLESS_LINK_MASS_KG` and :data:`MASSLESS_LINK_INERTIA_KGM2`:
        pybullet fixes a base of mass 0 in the world, and links of mass and inertia
        0 made JVRC-1 blow up within 10 ms (base speed ±11 m/s, even under plain PD).
        """
        links = [
            self._link_index(name)
            for name in spec.massless_links
            if name not in self._removed_links  # left out of pybullet's copy: nothing to fix
        ]
        if spec.massless_root:
            links.append(BASE_LINK_INDEX)
        for link in links:
            self._call(
                "changeDynamics",
                self._robot,
                link,
                mass=MASSLESS_LINK_MASS_KG,
                localInertiaDiagonal=(MASSLESS_LINK_INERTIA_KGM2,) * 3,
            )

    def _configure_links(self) -> None:
        """Zero damping and unit friction on all links; read masses and the base inertial frame."""
        self._mass_kg = 0.0
        spec = self._require_robot()
        self._zero_massless_links(spec)
        for link in [BASE_LINK_INDEX, *range(self._call("getNumJoints", self._robot))]:
            self._call(
                "changeDynamics",
                self._robot,
                link,
                linearDamping=0.0,
                angularDamping=0.0,
                jointDamping=0.0,
                lateralFriction=ROBOT_LINK_FRICTION,
                maxJointVelocity=MAX_JOINT_SPEED_RAD_S,
            )
            self._mass_kg += float(self._call("getDynamicsInfo", self._robot, link)[0])
        info = self._call("getDynamicsInfo", self._robot, BASE_LINK_INDEX)
        # The base pose is spoken of in the body frame B = root link L rotated by
        # body_rotation_in_root_xyzw: the inertial frame's pose in B is B⁻¹L · (in L).
        body_in_root = spec.body_rotation_in_root_xyzw
        root_in_body = self._call("invertTransform", (0.0, 0.0, 0.0), body_in_root)
        position, orientation = self._call(
            "multiplyTransforms", root_in_body[0], root_in_body[1], info[3], info[4]
        )
        if tuple(body_in_root) == (0.0, 0.0, 0.0, 1.0):
            position, orientation = info[3], info[4]
        self._base_inertial_position_in_link = np.asarray(position, dtype=float)
        self._base_inertial_orientation_xyzw = np.asarray(orientation, dtype=float)
        self._inertial_to_link = self._call(
            "invertTransform",
            self._base_inertial_position_in_link.tolist(),
            self._base_inertial_orientation_xyzw.tolist(),
        )
        self._base_inertial_at_origin = bool(
            np.all(self._base_inertial_position_in_link == 0.0)
            and np.all(self._base_inertial_orientation_xyzw == (0.0, 0.0, 0.0, 1.0))
        )

    def _disable_default_motors(self) -> None:
        """Turn off pybullet's default velocity motors, which would fight the torques."""
        n = len(self._dof_joint_indices)
        self._call(
            "setJointMotorControlArray",
            self._robot,
            self._dof_joint_indices,
            self._p.VELOCITY_CONTROL,
            targetVelocities=[0.0] * n,
            forces=[0.0] * n,
        )

    def _require_robot(self) -> RobotLoadSpec:
        """The load spec, or an error when no robot is loaded yet."""
        if self._spec is None:
            raise SimulationError("no robot loaded: call load_robot() first")
        return self._spec

    # -- properties --------------------------------------------------------------------

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Actuated joints, in the order of every joint array."""
        return self._require_robot().joint_names

    @property
    def foot_link_names(self) -> tuple[str, str]:
        """Names of the (left, right) sole links."""
        spec = self._require_robot()
        return spec.left_foot_link, spec.right_foot_link

    @property
    def dt_s(self) -> float:
        """Physics step in [s]."""
        return self._settings.dt_s

    @property
    def robot_mass_kg(self) -> float:
        """Total mass of the loaded robot in [kg], as pybullet sees it."""
        self._require_robot()
        return self._mass_kg

    @property
    def gravity_m_s2(self) -> float:
        """Magnitude of gravity in [m/s^2]."""
        return self._settings.gravity_m_s2

    @property
    def joint_position_limits(self) -> tuple[FloatArray, FloatArray]:
        """(lower, upper) limits (n,) in [rad] from the URDF, which pybullet does not enforce."""
        self._require_robot()
        return self._limits[0].copy(), self._limits[1].copy()

    @property
    def reflected_inertia_kg_m2(self) -> FloatArray:
        """N²·I_rotor (n,) in [kg·m²] of the rotors in the load spec; 0 for joints without."""
        self._require_robot()
        return self._reflected_kg_m2.copy()

    def joint_inertia_kg_m2(self) -> FloatArray:
        """Effective inertia 1/(M⁻¹)ᵢᵢ (n,) in [kg·m²] of each actuated joint, rotors included.

        M is pybullet's mass matrix (``calculateMassMatrix``) of the robot at the
        current joint positions with each joint's reflected inertia N²·I_rotor
        added on its diagonal (what the geared rotor bodies add): the base and
        every other joint free.
        """
        self._require_robot()
        positions = [
            state[0] for state in self._call("getJointStates", self._robot, self._dof_joint_indices)
        ]
        with _quiet_c_output():  # Bullet's warning for each URDF axis not of unit length
            mass_matrix = np.array(self._call("calculateMassMatrix", self._robot, positions))
        columns = self._actuated_columns
        if mass_matrix.shape[0] <= max(columns, default=-1):
            raise SimulationError(
                f"pybullet's mass matrix has {mass_matrix.shape[0]} DoFs; "
                f"expected more than {max(columns)}"
            )
        mass_matrix[columns, columns] += self._reflected_kg_m2
        inverse_diagonal = np.diag(np.linalg.inv(mass_matrix))
        return np.asarray(1.0 / inverse_diagonal[columns], dtype=float)

    @property
    def body_id(self) -> int:
        """Body id of the robot in pybullet (benchmarks, tests)."""
        self._require_robot()
        return self._robot

    @property
    def client_id(self) -> int:
        """Physics client id in pybullet (benchmarks, tests)."""
        return int(self._client)

    @property
    def joint_indices(self) -> tuple[int, ...]:
        """Joint indices in pybullet of the actuated joints, in array order."""
        self._require_robot()
        return tuple(self._joint_indices)

    # -- state -------------------------------------------------------------------------

    def reset(
        self,
        base_position_in_world: Sequence[float],
        base_orientation_xyzw: Sequence[float],
        q_rad: FloatArray,
        dq_rad_s: FloatArray | None = None,
        base_linear_velocity_in_world: Sequence[float] = (0.0, 0.0, 0.0),
        base_angular_velocity_in_world: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> None:
        """Teleport the robot to a base link pose and twist and joint state."""
        self._require_robot()
        q = np.asarray(q_rad, dtype=float)
        dq = np.zeros_like(q) if dq_rad_s is None else np.asarray(dq_rad_s, dtype=float)
        self._check_joint_array(q, "q_rad")
        self._check_joint_array(dq, "dq_rad_s")
        for index, q_j, dq_j in zip(self._joint_indices, q, dq, strict=True):
            self._call("resetJointState", self._robot, index, float(q_j), float(dq_j))
        self._reset_rotors()
        position, orientation = self._link_to_inertial_pose(
            np.asarray(base_position_in_world, dtype=float),
            np.asarray(base_orientation_xyzw, dtype=float),
        )
        self._call("resetBasePositionAndOrientation", self._robot, position, orientation)
        omega = np.asarray(base_angular_velocity_in_world, dtype=float)
        # The inertial origin in the base frame, rotated by the base frame's orientation.
        offset = self._rotate(
            np.asarray(base_orientation_xyzw, dtype=float).tolist(),
            -self._base_inertial_position_in_link,
        )
        # v_com = v_link + ω × (com − link origin); offset is (link origin − com).
        v_com = np.asarray(base_linear_velocity_in_world, dtype=float) - _cross(omega, offset)
        self._call("resetBaseVelocity", self._robot, v_com.tolist(), omega.tolist())
        self._call("performCollisionDetection")
        self._contact_cache = None
        self._points_cache = None

    def _reset_rotors(self) -> None:
        """Put each rotor at −N times its joint's angle and speed (the gear's constraint)."""
        for body, joint_index, ratio in self._rotor_pairs:
            angle, speed = self._call("getJointState", self._robot, joint_index)[:2]
            self._call("resetJointState", body, ROTOR_JOINT_INDEX, -ratio * angle, -ratio * speed)

    def _check_joint_array(self, values: FloatArray, name: str) -> None:
        """Raise when a joint array does not have one entry per actuated joint."""
        n = len(self._joint_indices)
        if values.shape != (n,):
            raise SimulationError(
                f"{name} has shape {values.shape}; expected ({n},) for joints {self.joint_names}"
            )

    def _rotate(self, orientation_xyzw: Sequence[float], vector: FloatArray) -> FloatArray:
        """Rotate a vector by a quaternion."""
        matrix = np.asarray(self._call("getMatrixFromQuaternion", orientation_xyzw)).reshape(3, 3)
        return matrix @ vector

    def _link_to_inertial_pose(
        self, position: FloatArray, orientation_xyzw: FloatArray
    ) -> tuple[list[float], list[float]]:
        """Base inertial-frame pose from the base link-frame pose (pybullet resets the former)."""
        pos, orn = self._call(
            "multiplyTransforms",
            position.tolist(),
            orientation_xyzw.tolist(),
            self._base_inertial_position_in_link.tolist(),
            self._base_inertial_orientation_xyzw.tolist(),
        )
        return list(pos), list(orn)

    def step(self) -> None:
        """Advance the world by one step."""
        self._step_simulation()
        self._contact_cache = None
        self._points_cache = None

    def joint_states(self) -> tuple[FloatArray, FloatArray]:
        """Positions [rad] and velocities [rad/s] of the actuated joints in one call."""
        states = self._get_joint_states(self._robot, self._joint_indices)
        q = np.array([s[0] for s in states], dtype=float)
        dq = np.array([s[1] for s in states], dtype=float)
        return q, dq

    def apply_torques(self, torque_Nm: FloatArray) -> None:
        """Set the actuated joints' torques [N·m] for the next step in one call."""
        tau = np.asarray(torque_Nm, dtype=float)
        self._check_joint_array(tau, "torque_Nm")
        self._set_joint_motor_control_array(
            self._robot, self._joint_indices, self._p.TORQUE_CONTROL, forces=tau.tolist()
        )

    def base_state(self) -> BaseState:
        """Pose and twist of the base link frame (converted from pybullet's inertial frame)."""
        com, orn_com = self._get_base_pose(self._robot)
        v_com, omega = self._get_base_velocity(self._robot)
        omega_arr = np.array(omega, dtype=float)
        velocity = np.array(v_com, dtype=float)
        if self._base_inertial_at_origin:
            position, orientation = com, orn_com
        else:
            inv_pos, inv_orn = self._inertial_to_link
            position, orientation = self._call("multiplyTransforms", com, orn_com, inv_pos, inv_orn)
            velocity += _cross(omega_arr, np.subtract(position, com))
        return BaseState(
            position_in_world=np.array(position, dtype=float),
            orientation_xyzw=np.array(orientation, dtype=float),
            rpy_rad=np.array(self._euler_from_quaternion(orientation), dtype=float),
            linear_velocity_in_world=velocity,
            angular_velocity_in_world=omega_arr,
        )

    # -- contacts ----------------------------------------------------------------------

    def _contact_points(self) -> tuple[Any, ...]:
        """The robot-plane contact points as pybullet reports them, queried once per step."""
        if self._points_cache is None:
            points = self._get_contact_points(bodyA=self._robot, bodyB=self._plane)
            self._points_cache = tuple(points)
        return self._points_cache

    def _normal_force_by_link(self) -> dict[int, tuple[float, float, float]]:
        """(normal, friction x, friction y) force sums [N] per robot link touching the plane.

        Queried once per step. With the robot as body A, pybullet's lateral friction
        forces along their directions (fields 10–13) are the forces on the robot
        (a box pushed by 10 N sideways reads −10 N, checked in the tests).
        """
        if self._contact_cache is None:
            forces: dict[int, tuple[float, float, float]] = {}
            for point in self._contact_points():
                # Fields 3 and 9: link index on body A and normal force [N].
                normal, fx, fy = forces.get(point[3], (0.0, 0.0, 0.0))
                f1, d1, f2, d2 = point[10], point[11], point[12], point[13]
                forces[point[3]] = (
                    normal + float(point[9]),
                    fx + f1 * d1[0] + f2 * d2[0],
                    fy + f1 * d1[1] + f2 * d2[1],
                )
            self._contact_cache = forces
        return self._contact_cache

    def _reading(self, links: frozenset[int], ankle_link: int) -> ContactReading:
        """Contact reading summed over a set of link indices, the ankle at ``ankle_link``."""
        forces = self._normal_force_by_link()
        touching = links & forces.keys()
        if not touching:
            return ContactReading(normal_force_N=0.0, in_contact=False)
        sums = [forces[i] for i in sorted(touching)]
        return ContactReading(
            normal_force_N=sum(f[0] for f in sums),
            in_contact=True,
            horizontal_force_in_world_N=(sum(f[1] for f in sums), sum(f[2] for f in sums)),
            ankle_height_m=float(self._link_frame_position(ankle_link)[2]),
        )

    def _link_frame_position(self, index: int) -> FloatArray:
        """Origin of a link's frame (3,) in [m], by pybullet index."""
        if index == BASE_LINK_INDEX:
            return self.base_state().position_in_world
        state = self._call("getLinkState", self._robot, index, computeForwardKinematics=True)
        return np.asarray(state[4], dtype=float)

    def contact(self, link_name: str) -> ContactReading:
        """Ground contact of the named link (ankle height: its own frame's)."""
        self._require_robot()
        index = self._link_index(link_name)
        return self._reading(frozenset({index}), index)

    def foot_contacts(self) -> FootContacts:
        """Ground contact of both feet, each with its ankle's height."""
        self._require_robot()
        left, right = self._foot_groups
        left_ankle, right_ankle = self._ankle_links
        return FootContacts(
            left=self._reading(left, left_ankle), right=self._reading(right, right_ankle)
        )

    def foot_contact_points(self) -> tuple[tuple[ContactPoint, ...], tuple[ContactPoint, ...]]:
        """Ground contact points of the (left, right) foot and the links welded to it."""
        self._require_robot()
        left: list[ContactPoint] = []
        right: list[ContactPoint] = []
        for point in self._contact_points():
            # Fields 3, 6 and 9: link index on body A, position on B (the plane), normal force.
            link = point[3]
            target = left if link in self._foot_groups[0] else right
            if link in self._foot_groups[0] or link in self._foot_groups[1]:
                target.append(ContactPoint(np.asarray(point[6], dtype=float), float(point[9])))
        return tuple(left), tuple(right)

    def sole_rectangle(self, foot: int = 0) -> SoleRectangle:
        """The box collision shape of foot 0 (left) or 1 (right) as a sole rectangle.

        The rectangle is given in the frame of the link that carries the box (the
        ankle link for a foot box hung below the ankle); the box is taken unrotated
        in that frame, as in a sole that is flat at zero ankle angles.

        Raises:
            SimulationError: No link of the foot has a box collision shape.
        """
        self._require_robot()
        for link in sorted(self._foot_groups[foot]):
            for shape in self._call("getCollisionShapeData", self._robot, link):
                if shape[2] != self._p.GEOM_BOX:
                    continue
                # Fields 3 and 5: full box sizes and the box centre in the link's inertial frame.
                inertial = self._call("getDynamicsInfo", self._robot, link)[3]
                size, local = shape[3], shape[5]
                return SoleRectangle(
                    center_x_m=float(inertial[0] + local[0]),
                    center_y_m=float(inertial[1] + local[1]),
                    half_length_m=float(size[0]) / 2.0,
                    half_width_m=float(size[1]) / 2.0,
                )
        raise SimulationError(f"foot {self.foot_link_names[foot]!r} has no box collision shape")

    def non_foot_link_on_ground(self) -> str | None:
        """Name of a non-foot link touching the plane, or None."""
        self._require_robot()
        others = set(self._normal_force_by_link()) - self._foot_groups[0] - self._foot_groups[1]
        if not others:
            return None
        name_by_index = {index: name for name, index in self._link_index_by_name.items()}
        return name_by_index[min(others)]

    def link_position_in_world(self, link_name: str) -> FloatArray:
        """Origin of the named link's frame (3,) in [m]."""
        self._require_robot()
        return self._link_frame_position(self._link_index(link_name))

    # -- rendering ---------------------------------------------------------------------

    def render_rgb(
        self,
        width_px: int,
        height_px: int,
        target_in_world: Sequence[float],
        distance_m: float,
        yaw_deg: float,
        pitch_deg: float,
    ) -> NDArray[np.uint8]:
        """Render with TinyRenderer (CPU, works in DIRECT mode) as (height, width, 3) RGB."""
        view = self._call(
            "computeViewMatrixFromYawPitchRoll",
            cameraTargetPosition=list(target_in_world),
            distance=distance_m,
            yaw=yaw_deg,
            pitch=pitch_deg,
            roll=0.0,
            upAxisIndex=2,
        )
        projection = self._call(
            "computeProjectionMatrixFOV",
            fov=CAMERA_FOV_DEG,
            aspect=width_px / height_px,
            nearVal=CAMERA_NEAR_M,
            farVal=CAMERA_FAR_M,
        )
        image = self._call(
            "getCameraImage",
            width_px,
            height_px,
            viewMatrix=view,
            projectionMatrix=projection,
            renderer=self._p.ER_TINY_RENDERER,
        )
        rgba = np.asarray(image[2], dtype=np.uint8).reshape(height_px, width_px, 4)
        return np.ascontiguousarray(rgba[:, :, :3])

    def close(self) -> None:
        """Disconnect from the physics server."""
        if self._client >= 0:
            self._p.disconnect(physicsClientId=self._client)
            self._client = -1


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Cross product of two 3-vectors (np.cross costs tens of µs per call)."""
    return np.array(
        (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    )


def _check_settings(settings: SimSettings) -> None:
    """Raise when a world setting is out of range."""
    if not 0.0 < settings.dt_s <= MAX_DT_S:
        raise SimulationError(f"dt_s = {settings.dt_s!r}: must lie in (0, {MAX_DT_S}] s")
    if settings.lateral_friction < 0.0:
        raise SimulationError(
            f"lateral_friction = {settings.lateral_friction!r}: must be non-negative"
        )
    if settings.solver_iterations < 1:
        raise SimulationError(
            f"solver_iterations = {settings.solver_iterations!r}: must be at least 1"
        )
