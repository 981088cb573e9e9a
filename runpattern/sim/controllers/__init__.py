"""Controllers: measured state and precomputed references in, joint torques out.

:mod:`.base` is the interface; :mod:`.paper` the paper's eq. 23 (with the
landing modification of Fig. 9); :mod:`.running` the stabilised running
controller; :mod:`.walking` the walking baseline's stabiliser around eq. 23;
:mod:`.gains` the one gain resolver and its stability check; :mod:`.factory` the
one place a controller is built from settings.
"""

from .base import Controller, JointReferences
from .factory import ControllerInputs, build_controller, controller_gains, uses_walk_stabiliser
from .gains import PDGain, resolve_gains
from .paper import LandingModification, PaperPDController, landing_table
from .running import ArmSwingMode, StabilisedController, StabilisedGains, StabilisedOptions
from .walking import WalkStabiliser, WalkStabiliserSettings

__all__ = [
    "ArmSwingMode",
    "Controller",
    "ControllerInputs",
    "JointReferences",
    "LandingModification",
    "PDGain",
    "PaperPDController",
    "StabilisedController",
    "StabilisedGains",
    "StabilisedOptions",
    "WalkStabiliser",
    "WalkStabiliserSettings",
    "build_controller",
    "controller_gains",
    "landing_table",
    "resolve_gains",
    "uses_walk_stabiliser",
]
