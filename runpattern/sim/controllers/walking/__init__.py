"""The walking baseline's stabiliser around eq. 23 (``ControllerKind.STABILISED`` on a walk)."""

from .stabiliser import LegJoints, WalkStabiliser, WalkStabiliserSettings, cop_bounded_ankle_torques

__all__ = ["LegJoints", "WalkStabiliser", "WalkStabiliserSettings", "cop_bounded_ankle_torques"]
