"""The simulation's parameters: plain frozen dataclasses, the one place each default lives.

:class:`RunSettings` says how the world is stepped, logged and filmed;
:class:`ControllerSettings` which controller drives the robot and how. The spec
layer maps its ``sim:`` section onto them (``SimSpec.to_settings``); nothing
in the sim layer knows a YAML key.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from .backend import (
    DEFAULT_DT_S,
    DEFAULT_LATERAL_FRICTION,
    DEFAULT_SOLVER_ITERATIONS,
    SimSettings,
)
from .contact import FootContact
from .controllers.gains import PDGain
from .controllers.running.options import StabilisedOptions
from .controllers.walking.stabiliser import WalkStabiliserSettings

__all__ = [
    "ControllerKind",
    "ControllerSettings",
    "RunSettings",
    "SimulationSettings",
]


class ControllerKind(enum.Enum):
    """Which controller drives the robot; its value is the mode named in every summary."""

    PAPER_PD = "paper_pd"
    """The paper's eq. 23 on the IK references (faithful mode), with the landing
    modification of Fig. 9 on a run when switched on."""
    STABILISED = "stabilised"
    """On a run the stabilised running controller; on a walk eq. 23 inside the
    walking stabiliser."""


@dataclass(frozen=True)
class RunSettings:
    """How a run is simulated, logged and filmed.

    Attributes:
        dt_s: Physics and control step in [s] (at most 1 ms).
        friction: Ground friction coefficient (dimensionless).
        solver_iterations: Constraint-solver iterations per step.
        rotor_inertia: Model each joint's reflected rotor inertia (gear ratio² × rotor).
        fall_tilt_rad: Trunk tilt in [rad] that counts as a fall.
        log_rate_hz: Log rows per second in [Hz].
        duration_s: Simulated time in [s]; None for the pattern's.
        snapshots: PNG frames spread over the run.
        gif_frames: Frames of the animated GIF over the run's last seconds.
        torque_limits: Clip every joint torque to its actuator's limit.
        foot_contact: Contact parameters of the feet.
    """

    dt_s: float = DEFAULT_DT_S
    friction: float = DEFAULT_LATERAL_FRICTION
    solver_iterations: int = DEFAULT_SOLVER_ITERATIONS
    rotor_inertia: bool = True
    fall_tilt_rad: float = 1.0
    log_rate_hz: float = 1000.0
    duration_s: float | None = None
    snapshots: int = 8
    gif_frames: int = 40
    torque_limits: bool = False
    foot_contact: FootContact = field(default_factory=FootContact)

    @property
    def record_every(self) -> int:
        """Steps between two log rows (at least 1)."""
        return max(1, round(1.0 / (self.log_rate_hz * self.dt_s)))

    def world(self, gravity_m_s2: float) -> SimSettings:
        """The backend's world settings for a gravity g in [m/s²]."""
        return SimSettings(
            dt_s=self.dt_s,
            lateral_friction=self.friction,
            solver_iterations=self.solver_iterations,
            gravity_m_s2=gravity_m_s2,
            foot_contact=self.foot_contact,
        )


@dataclass(frozen=True)
class ControllerSettings:
    """Which controller, and its parameters.

    Attributes:
        kind: The controller.
        gains: PD gains over the controller's role table, keyed by joint role (``knee``,
            ``ankle``: every joint whose role contains it) or by joint name; honoured
            by every controller (:func:`~runpattern.sim.controllers.gains.resolve_gains`).
        landing_modification: Paper mode on a run: re-plan the landing leg on the
            measured flight (Fig. 9).
        stabilised: The stabilised running controller's options (including the friction
            it assumes and the share of the rotor inertia it compensates).
        walk: The walking stabiliser's settings.
    """

    kind: ControllerKind = ControllerKind.PAPER_PD
    gains: Mapping[str, PDGain] = field(default_factory=lambda: MappingProxyType({}))
    landing_modification: bool = True
    stabilised: StabilisedOptions = field(default_factory=StabilisedOptions)
    walk: WalkStabiliserSettings = field(default_factory=WalkStabiliserSettings)


@dataclass(frozen=True)
class SimulationSettings:
    """Everything the sim layer is told about a run.

    Attributes:
        run: Stepping, logging and filming.
        controller: The controller and its parameters.
    """

    run: RunSettings = field(default_factory=RunSettings)
    controller: ControllerSettings = field(default_factory=ControllerSettings)
