"""The stabilised running controller (``ControllerKind.STABILISED`` on a run), by concern.

:mod:`.options` (switches, settings, gains), :mod:`.phases` (event-driven
stance and swing), :mod:`.estimate` (the measured state through pinocchio),
:mod:`.leg_events` (liftoffs and touchdowns), :mod:`.placement` (eq. 14 and
the lateral law at the predicted touchdown), :mod:`.stance` and
:mod:`.stance_force` (the stance wrench), :mod:`.landing` (the landed sole
held while the stance force ramps in), :mod:`.double_support` (both feet down
before the start time), :mod:`.swing` and :mod:`.swing_planner` (the swing
leg), :mod:`.arms` (eq. 24), and :mod:`.controller`, which puts them together.
"""

from .controller import StabilisedController
from .options import ArmSwingMode, StabilisedGains, StabilisedOptions
from .phases import LegMode

__all__ = [
    "ArmSwingMode",
    "LegMode",
    "StabilisedController",
    "StabilisedGains",
    "StabilisedOptions",
]
