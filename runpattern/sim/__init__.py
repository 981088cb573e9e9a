"""Torque-level simulation of a humanoid running on a generated pattern.

:class:`~runpattern.sim.backend.Backend` hides the physics engine (pybullet in
:mod:`runpattern.sim.pybullet_backend`, imported lazily); controllers in
:mod:`runpattern.sim.controllers` turn references into torques;
:func:`~runpattern.sim.loop.simulate` runs them and returns the log, the
summary and snapshot frames; :mod:`runpattern.sim.settings` holds the plain
parameters the spec layer maps its ``sim:`` section onto. Nothing here writes
files (pybullet's loader gets a temporary URDF copy, without the actuated
joints' position limits and with the rotor links, removed right after loading).
"""

from .backend import (
    Backend,
    BaseState,
    ContactReading,
    FootContacts,
    RobotLoadSpec,
    SimSettings,
    robot_load_spec,
)
from .falls import Fall, FallDetector, FallReason
from .loop import InitialState, LoopOptions, SimulationResult, simulate
from .recorder import Recorder, log_columns
from .rotor_inertia import GearedRotor, geared_rotors, reflected_inertia_kg_m2
from .summary import RunInfo, RunSummary, summarize

__all__ = [
    "Backend",
    "BaseState",
    "ContactReading",
    "ControllerKind",
    "ControllerSettings",
    "Fall",
    "FallDetector",
    "FallReason",
    "FootContacts",
    "GearedRotor",
    "InitialState",
    "LoopOptions",
    "Recorder",
    "RobotLoadSpec",
    "RunInfo",
    "RunSettings",
    "RunSummary",
    "SimSettings",
    "SimulationResult",
    "SimulationSettings",
    "geared_rotors",
    "log_columns",
    "reflected_inertia_kg_m2",
    "robot_load_spec",
    "simulate",
    "summarize",
]
