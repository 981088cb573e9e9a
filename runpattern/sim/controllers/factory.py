"""The one place a controller is assembled: settings and a planned gait in, a controller out.

=============================  ===========================================
``ControllerKind`` on a gait   controller
=============================  ===========================================
``PAPER_PD`` on a run          eq. 23 (+ the landing modification, Fig. 9)
``PAPER_PD`` on a walk         eq. 23
``STABILISED`` on a run        :class:`~.running.StabilisedController`
``STABILISED`` on a walk       :class:`~.walking.WalkStabiliser` around eq. 23
=============================  ===========================================

Every controller's joint PD gains come from :func:`~.gains.resolve_gains` on its
role table with the settings' overrides. A new controller plugs in here: a
``ControllerKind`` member and a branch of :func:`build_controller`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from runpattern.errors import SimulationError
from runpattern.kinematics.leg_ik import make_leg_ik
from runpattern.pattern.running import RunningSolution
from runpattern.pattern.trajectory import GaitKind, Pattern
from runpattern.robot.description import RobotDescription
from runpattern.robot.model import RobotModel
from runpattern.side import SIDES

from ..backend import SoleRectangle
from ..joint_roles import LEG_ROLES
from ..settings import ControllerKind, ControllerSettings
from .base import Controller
from .gains import DEFAULT_GAINS_BY_ROLE, PDGain, resolve_gains
from .paper import PaperPDController
from .running import RUNNING_GAINS_BY_ROLE, StabilisedController
from .walking import LegJoints, WalkStabiliser

__all__ = [
    "ControllerInputs",
    "build_controller",
    "controller_gains",
    "overridden_joints",
    "uses_walk_stabiliser",
]


@dataclass(frozen=True)
class ControllerInputs:
    """What a controller is built on, besides its settings.

    Attributes:
        robot: The loaded robot model.
        pattern: The planned gait (every controller's required input).
        joint_roles: Actuated joint name → role (``l_knee`` → ``knee``), in the
            references' joint order.
        gravity_m_s2: g of the pattern in [m/s²].
        running: The running solution (pendulum and placement laws) of a run, else None.
        sole: The sole rectangle of the simulated feet (the walking stabiliser needs it).
    """

    robot: RobotModel
    pattern: Pattern
    joint_roles: Mapping[str, str]
    gravity_m_s2: float
    running: RunningSolution | None = None
    sole: SoleRectangle | None = None


def uses_walk_stabiliser(kind: ControllerKind, gait: GaitKind) -> bool:
    """Whether this controller on this gait is the walking stabiliser (it needs the sole)."""
    return kind is ControllerKind.STABILISED and gait is GaitKind.WALK


def controller_gains(
    settings: ControllerSettings, joint_roles: Mapping[str, str], gait: GaitKind
) -> dict[str, PDGain]:
    """Per-joint PD gains of the controller the settings select: its table, then overrides.

    Args:
        settings: The controller settings (kind and gain overrides).
        joint_roles: Actuated joint name → role.
        gait: The gait it will drive.

    Raises:
        SimulationError: An override key names no joint and no role.
    """
    running = settings.kind is ControllerKind.STABILISED and gait is GaitKind.RUN
    table = RUNNING_GAINS_BY_ROLE if running else DEFAULT_GAINS_BY_ROLE
    return resolve_gains(joint_roles, table, settings.gains)


def overridden_joints(
    joint_roles: Mapping[str, str],
    gains_by_role: Mapping[str, PDGain],
    overrides: Mapping[str, PDGain],
) -> frozenset[str]:
    """The joints whose gains an override decides in :func:`~.gains.resolve_gains`.

    A joint named by an override, or whose role's longest matching key (among the
    table's and the overrides') is an override's.
    """
    keys = sorted({*gains_by_role, *overrides}, key=len, reverse=True)
    chosen = set()
    for name, role in joint_roles.items():
        match = next((key for key in keys if key in role.lower()), None)
        if name in overrides or (match is not None and match in overrides):
            chosen.add(name)
    return frozenset(chosen)


def build_controller(settings: ControllerSettings, inputs: ControllerInputs) -> Controller:
    """The controller of the settings for the inputs' gait (see the module's table).

    Raises:
        SimulationError: A stabilised run without its running solution, a stabilised
            walk without the sole, or a gain override that names no joint and no role.
    """
    gait = inputs.pattern.kind
    gains = controller_gains(settings, inputs.joint_roles, gait)
    if settings.kind is ControllerKind.STABILISED and gait is GaitKind.RUN:
        if inputs.running is None:
            raise SimulationError("the stabilised running controller needs the running solution")
        return StabilisedController(
            inputs.robot,
            inputs.running,
            inputs.pattern,
            gains,
            settings.stabilised,
            fixed_gain_joints=overridden_joints(
                inputs.joint_roles, RUNNING_GAINS_BY_ROLE, settings.gains
            ),
        )
    legs = None
    if settings.landing_modification and gait is GaitKind.RUN:
        legs = [make_leg_ik(inputs.robot, side.value) for side in SIDES]
    paper_pd = PaperPDController(gains, landing_legs=legs, gravity_m_s2=inputs.gravity_m_s2)
    if not uses_walk_stabiliser(settings.kind, gait):
        return paper_pd
    if inputs.sole is None:
        raise SimulationError("the walking stabiliser needs the sole rectangle of the feet")
    return WalkStabiliser(
        paper_pd, _stabilised_legs(inputs.robot.description), inputs.sole, settings.walk
    )


def _stabilised_legs(description: RobotDescription) -> list[LegJoints]:
    """The (left, right) legs' hip roll, hip pitch, ankle pitch and ankle roll joints."""
    legs = []
    for leg in description.legs:
        role = dict(zip(LEG_ROLES, leg.joint_names, strict=True))
        legs.append(
            LegJoints(role["hip_roll"], role["hip_pitch"], role["ankle_pitch"], role["ankle_roll"])
        )
    return legs
