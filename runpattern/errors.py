"""Exception tree of runpattern.

Every error a user can provoke with bad input derives from
:class:`RunpatternError`; its message names the offending field or object, the
value, and, where there is a finite set, the valid choices. Third-party errors
(pydantic, YAML, pinocchio, pybullet) are re-raised as one of these.
"""

from __future__ import annotations

import reprlib

__all__ = [
    "MAX_VALUE_CHARS",
    "ClusterError",
    "KinematicsError",
    "OutputError",
    "ParameterError",
    "PatternError",
    "ReachError",
    "ReportError",
    "RobotDescriptionError",
    "RunpatternError",
    "SimulationError",
    "SpecError",
    "bounded_repr",
    "reach_miss_text",
]

#: Longest text of a value an error message quotes, in [characters]; longer ones are cut.
MAX_VALUE_CHARS = 120


def bounded_repr(value: object, limit: int = MAX_VALUE_CHARS) -> str:
    """``repr(value)``, cut to ``limit`` characters (a message stays one short line).

    A huge value (a YAML alias bomb, a pasted array) must not turn an error
    message into hundreds of megabytes; the cut text says how long the whole was.
    """
    # reprlib never builds the whole text of a big container or string.
    short = reprlib.Repr()
    short.maxlevel, short.maxstring, short.maxother = 3, limit, limit
    short.maxdict = short.maxlist = short.maxtuple = short.maxset = 8
    text = " ".join(short.repr(value).split())  # one line
    return text if len(text) <= limit else f"{text[:limit]}…"


class RunpatternError(Exception):
    """Base class of every error raised by runpattern on bad input or an impossible request."""


class SpecError(RunpatternError):
    """A gait spec is malformed: unknown key, wrong type, out-of-range value.

    Attributes:
        field: Dotted path of the offending key in the spec, e.g. ``gait.support_time``.
        value: The offending value as read (``None`` when the key is missing).
    """

    def __init__(self, field: str, value: object, reason: str) -> None:
        self.field = field
        self.value = value
        self.reason = reason
        super().__init__(f"{field} = {bounded_repr(value)}: {reason}")


class PatternError(RunpatternError):
    """The requested pattern cannot be generated (unstable gain, unreachable offset, ...)."""


class ParameterError(PatternError):
    """A pattern parameter is out of range or breaks a condition between parameters.

    The pattern stage names its own parameters (the dataclass field, e.g.
    ``flight_time_s``), never a spec key; the spec layer translates it into the
    key the user wrote (:class:`SpecError`).

    Attributes:
        parameter: The offending parameter's field name; several joined by ``/``
            when a condition involves several (``speed_gain_m_per_m_s/step_eigenvalue``).
        value: The offending value, in the parameter's own unit.
        reason: What is wrong, without the name or the value.
    """

    def __init__(self, parameter: str, value: object, reason: str) -> None:
        self.parameter = parameter
        self.value = value
        self.reason = reason
        super().__init__(f"{parameter} = {bounded_repr(value)}: {reason}")

    @property
    def parameters(self) -> tuple[str, ...]:
        """Each parameter the error names, in order."""
        return tuple(self.parameter.split("/"))


class RobotDescriptionError(RunpatternError):
    """A robot description (robot.yaml, URDF, actuators.yaml) is missing or inconsistent."""


class KinematicsError(RunpatternError):
    """Inverse kinematics failed for a reason other than reach."""


class ReachError(KinematicsError):
    """A pattern asks a limb for a pose it cannot reach.

    Attributes:
        time_s: Time of the first unreachable sample, in [s].
        limb: Name of the limb, e.g. ``left_leg``.
        excess_m: How far the target lies beyond the limb's reach, in [m].
    """

    def __init__(self, time_s: float, limb: str, excess_m: float, detail: str = "") -> None:
        self.time_s = time_s
        self.limb = limb
        self.excess_m = excess_m
        extra = f" ({detail})" if detail else ""
        super().__init__(
            f"{limb} cannot reach its target at t = {time_s:.4f} s: "
            f"{reach_miss_text(excess_m)} out of reach{extra}"
        )


#: Below this miss [m] a reach error gives micrometres (0.1 mm would print as "0.0 mm").
_MICROMETRE_BELOW_M = 1e-4


def reach_miss_text(excess_m: float) -> str:
    """A reach miss with meaningful digits: ``2.3 mm``, or ``41.7 µm`` below 0.1 mm."""
    if abs(excess_m) >= _MICROMETRE_BELOW_M:
        return f"{excess_m * 1e3:.1f} mm"
    return f"{excess_m * 1e6:.3g} µm"


class SimulationError(RunpatternError):
    """The simulator could not be set up or stepped."""


class ReportError(RunpatternError):
    """Run directories given to the report are missing, incompatible or refused."""


class OutputError(RunpatternError):
    """An output path cannot be written.

    A file where a folder belongs, no write permission, a folder holding another
    kind of output, or another writer holding its lock.
    """


class ClusterError(RunpatternError):
    """A Dask cluster cannot be used: not installed, a malformed or unreachable scheduler."""
