"""The walking baseline's stabiliser around eq. 23 (``ControllerKind.STABILISED`` on a walk)."""

from .stabiliser import (
    DEFAULT_STANCE_ANKLE_DAMPING_RATIO,
    DEFAULT_STANCE_HEAVE_DAMPING_RATIO,
    DEFAULT_STANCE_ROCKING_RAD_S,
    LegJoints,
    StanceBody,
    WalkStabiliser,
    WalkStabiliserSettings,
    attitude_stiffness_for_rocking_Nm_rad,
    cop_bounded_ankle_torques,
    leg_heave_damping_Ns_m,
    loaded_ankle_damping_Nms_rad,
)

__all__ = [
    "DEFAULT_STANCE_ANKLE_DAMPING_RATIO",
    "DEFAULT_STANCE_HEAVE_DAMPING_RATIO",
    "DEFAULT_STANCE_ROCKING_RAD_S",
    "LegJoints",
    "StanceBody",
    "WalkStabiliser",
    "WalkStabiliserSettings",
    "attitude_stiffness_for_rocking_Nm_rad",
    "cop_bounded_ankle_torques",
    "leg_heave_damping_Ns_m",
    "loaded_ankle_damping_Nms_rad",
]
