"""The gait spec: a YAML file read with a safe loader and validated strictly.

Every key is checked before any work: an unknown key, a wrong type, a
non-positive time or length, a non-finite number each raise
:class:`~runpattern.errors.SpecError` naming the key and the value. Cross-field
conditions (exactly one of speed_gain / step_eigenvalue, a stable gain, a
reachable touchdown offset) are checked by the problem object the spec builds
(:meth:`~runpattern.pattern.running.RunningProblem.check_constraints`).

This module is the one configuration boundary: only here do YAML keys meet
library parameters. Each gait's spec builds its typed problem and holds the one
mapping from the problem's parameter names to spec keys (``PARAMETER_KEYS``);
:func:`parameter_errors_as_spec_errors` turns the pattern stage's
:class:`~runpattern.errors.ParameterError` (``flight_time_s = 1e-09: ...``) into
the :class:`~runpattern.errors.SpecError` the user reads
(``gait.flight_time = 1e-09: ...``), for both gaits. ``KEY=VALUE`` overrides of
a spec document (``--set``, sweeps) are applied here too.

Example (the paper's Table 1)::

    gravity: 9.81            # [m/s^2], optional
    gait:
      speed: 3.3             # ẋ_d [m/s]
      support_time: 0.18     # T_support [s]
      flight_time: 0.12      # T_flight [s]
      leg_length: 0.521      # l0 [m]
      speed_gain: 0.24       # k_ẋ [m/(m/s)]  (or step_eigenvalue: λ)
      arm_swing_gain: -0.6   # k_arm (eq. 24)
    pattern:
      ramp_steps: 10
      hold_steps: 40
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import math
import re
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any, ClassVar, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from .errors import ParameterError, SpecError
from .pattern.footsteps import (
    DEFAULT_DOUBLE_SUPPORT_RATIO,
    DEFAULT_SPEED_M_S,
    DEFAULT_STAND_TIME_S,
    DEFAULT_STEP_PERIOD_S,
    DEFAULT_STEP_WIDTH_M,
)
from .pattern.gaits import GaitSolution, solve_problem
from .pattern.horizontal import FootPlacementLaw
from .pattern.running import (
    DEFAULT_ARM_SWING_GAIN,
    DEFAULT_GRAVITY_M_S2,
    DEFAULT_HOLD_STEPS,
    DEFAULT_LATERAL_STEP_EIGENVALUE,
    DEFAULT_RAMP_STEPS,
    DEFAULT_SAMPLE_PERIOD_S,
    DEFAULT_START_TIME_S,
    DEFAULT_SWING_HEIGHT_M,
    RunningProblem,
)
from .pattern.walking import (
    DEFAULT_PREVIEW_WINDOW_S,
    DEFAULT_WEIGHT_JERK,
    DEFAULT_WEIGHT_ZMP_ERROR,
    WalkingParameters,
)
from .pattern.walking import DEFAULT_SWING_HEIGHT_M as DEFAULT_WALK_SWING_HEIGHT_M
from .sim.backend import MAX_DT_S
from .sim.controllers.gains import PDGain
from .sim.controllers.running.options import ArmSwingMode, StabilisedOptions
from .sim.controllers.walking.stabiliser import WalkStabiliserSettings
from .sim.settings import ControllerKind, ControllerSettings, RunSettings, SimulationSettings

__all__ = [
    "GainSpec",
    "GaitSpec",
    "RunGaitSpec",
    "RunSpec",
    "SimSpec",
    "StabilisedSpec",
    "WalkGaitSpec",
    "WalkSpec",
    "load_spec",
    "parameter_errors_as_spec_errors",
    "parse_override",
    "parse_spec",
    "read_spec_document",
    "read_spec_scalar",
    "resolve_robot_path",
    "solve_gait",
    "with_overrides",
]

#: Samples per second of a pattern when the spec gives none, in [Hz].
DEFAULT_SAMPLE_RATE_HZ = 1.0 / DEFAULT_SAMPLE_PERIOD_S


@contextlib.contextmanager
def parameter_errors_as_spec_errors(keys: Mapping[str, str]) -> Iterator[None]:
    """Re-raise a pattern :class:`ParameterError` as the :class:`SpecError` of its spec key.

    The one place a library parameter name becomes a spec key. The value and
    the reason are kept (the value in the parameter's unit).

    Args:
        keys: Spec key of each parameter of the gait's problem (``PARAMETER_KEYS``).
    """
    try:
        yield
    except ParameterError as error:
        key = "/".join(keys.get(name, name) for name in error.parameters)
        raise SpecError(key, error.value, error.reason) from None


class _StrictModel(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


class GainSpec(_StrictModel):
    """PD gains of one joint role or joint (eq. 23)."""

    kp: float = Field(ge=0.0, description="stiffness [N·m/rad]")
    kv: float = Field(ge=0.0, description="damping [N·m·s/rad]")

    def to_gain(self) -> PDGain:
        """The sim layer's gain."""
        return PDGain(self.kp, self.kv)


_RUN = RunSettings()
_CONTROLLER = ControllerSettings()
_STABILISED = StabilisedOptions()
_WALK = WalkStabiliserSettings()


class StabilisedSpec(_StrictModel):
    """``sim.stabilised:`` switches of the stabilised running controller (ablations).

    Each part is on by default; see runpattern.sim.controllers.running.
    """

    trunk_moment: bool = Field(
        _STABILISED.trunk_moment, description="hold trunk attitude by stance-foot moments"
    )
    yaw_feedback: bool = Field(
        _STABILISED.yaw_feedback, description="include yaw in the trunk moment"
    )
    swing_relative_to_pelvis: bool = Field(
        _STABILISED.swing_relative_to_pelvis, description="plan the swing on the pelvis"
    )
    swing_velocity_matching: bool = Field(
        _STABILISED.swing_velocity_matching, description="swing starts at the foot's velocity"
    )
    gain_ramp: float = Field(
        _STABILISED.gain_ramp_s, ge=0.0, description="swing gain ramp after liftoff [s]"
    )
    arm_swing: Literal["eq24", "hip_difference", "off"] = Field(
        _STABILISED.arm_swing.value, description="arm counter-swing law"
    )
    speed_scale: float = Field(
        _STABILISED.speed_scale, gt=0.0, description="factor on the commanded speed"
    )

    @field_validator("arm_swing", mode="before")
    @classmethod
    def _off_is_not_false(cls, value: object) -> object:
        """YAML 1.1 reads a bare ``off`` as false: take it as the ``off`` law it meant."""
        return "off" if value is False else value


class SimSpec(_StrictModel):
    """``sim:`` section: the simulation of the pattern on the robot (runpattern simulate)."""

    controller: Literal["paper_pd", "stabilised"] = Field(
        _CONTROLLER.kind.value,
        description="paper_pd: eq. 23 on the IK references; stabilised: see README",
    )
    stabilised: StabilisedSpec = Field(
        default_factory=StabilisedSpec, description="switches of the stabilised run controller"
    )
    dt: float = Field(_RUN.dt_s, gt=0.0, le=MAX_DT_S, description="step [s]")
    friction: float = Field(_RUN.friction, gt=0.0, description="ground lateral friction")
    solver_iterations: int = Field(
        _RUN.solver_iterations, ge=1, description="pybullet constraint iterations"
    )
    rotor_inertia: bool = Field(_RUN.rotor_inertia, description="model gear_ratio² × rotor inertia")
    fall_tilt: float = Field(
        _RUN.fall_tilt_rad, gt=0.0, lt=3.14159, description="trunk tilt that is a fall [rad]"
    )
    log_rate: float = Field(_RUN.log_rate_hz, gt=0.0, description="log rows per second [Hz]")
    duration: float | None = Field(
        _RUN.duration_s, gt=0.0, description="[s]; default the pattern's"
    )
    snapshots: int = Field(
        _RUN.snapshots, ge=0, description="PNG frames spread over the run (Fig. 11)"
    )
    gif_frames: int = Field(_RUN.gif_frames, ge=0, description="frames of the animated GIF")
    gains: dict[str, GainSpec] = Field(
        default_factory=dict,
        description="PD gains by joint role or joint name, over the built-in ones",
    )
    landing_modification: bool = Field(
        _CONTROLLER.landing_modification,
        description="paper_pd: re-plan the landing leg on the measured flight (Fig. 9)",
    )
    torque_limits: bool = Field(
        _RUN.torque_limits, description="clip each joint's torque to actuators.yaml's torque limit"
    )
    # Walking stabiliser (controller: stabilised on a walk spec; runpattern.sim.controllers
    # .walking): CoP bound and damping on the stance ankles, trunk attitude on the hips.
    walk_cop_margin: float = Field(
        _WALK.cop_margin_m,
        ge=0.0,
        description="stabilised walk: CoP kept this far inside the sole [m]",
    )
    walk_attitude_kp: float = Field(
        _WALK.attitude_kp_Nm_rad,
        ge=0.0,
        description="stabilised walk: trunk attitude stiffness, stance hips [N·m/rad]",
    )
    walk_attitude_kv: float = Field(
        _WALK.attitude_kv_Nms_rad,
        ge=0.0,
        description="stabilised walk: trunk attitude damping, stance hips [N·m·s/rad]",
    )
    walk_ankle_kv: float = Field(
        _WALK.stance_ankle_kv_Nms_rad,
        ge=0.0,
        description="stabilised walk: extra stance-ankle damping [N·m·s/rad]",
    )

    def to_settings(self) -> SimulationSettings:
        """The sim layer's parameters for this section: the one mapping of its keys.

        The stabilised controller assumes the ground friction the world has, and
        compensates the rotor inertia only where the simulator models it.
        """
        switches = self.stabilised
        stabilised = dataclasses.replace(
            _STABILISED,
            trunk_moment=switches.trunk_moment,
            yaw_feedback=switches.yaw_feedback,
            swing_relative_to_pelvis=switches.swing_relative_to_pelvis,
            swing_velocity_matching=switches.swing_velocity_matching,
            gain_ramp_s=switches.gain_ramp,
            arm_swing=ArmSwingMode(switches.arm_swing),
            speed_scale=switches.speed_scale,
            friction_coefficient=self.friction,
            armature_scale=1.0 if self.rotor_inertia else 0.0,
        )
        walk = dataclasses.replace(
            _WALK,
            cop_margin_m=self.walk_cop_margin,
            attitude_kp_Nm_rad=self.walk_attitude_kp,
            attitude_kv_Nms_rad=self.walk_attitude_kv,
            stance_ankle_kv_Nms_rad=self.walk_ankle_kv,
        )
        run = RunSettings(
            dt_s=self.dt,
            friction=self.friction,
            solver_iterations=self.solver_iterations,
            rotor_inertia=self.rotor_inertia,
            fall_tilt_rad=self.fall_tilt,
            log_rate_hz=self.log_rate,
            duration_s=self.duration,
            snapshots=self.snapshots,
            gif_frames=self.gif_frames,
            torque_limits=self.torque_limits,
        )
        controller = ControllerSettings(
            kind=ControllerKind(self.controller),
            gains=MappingProxyType({key: gain.to_gain() for key, gain in self.gains.items()}),
            landing_modification=self.landing_modification,
            stabilised=stabilised,
            walk=walk,
        )
        return SimulationSettings(run=run, controller=controller)


class RunGaitSpec(_StrictModel):
    """``gait:`` section of a running spec (keys are the YAML contract)."""

    kind: Literal["run"] = "run"
    speed: float = Field(ge=0.0, description="desired running speed ẋ_d [m/s]")
    support_time: float = Field(gt=0.0, description="T_support [s]")
    flight_time: float = Field(gt=0.0, description="T_flight [s]")
    leg_length: float = Field(gt=0.0, description="neutral leg length l0 [m]")
    speed_gain: float | None = Field(None, description="k_ẋ [m/(m/s)]")
    step_eigenvalue: float | None = Field(None, description="desired λ of eq. 22")
    arm_swing_gain: float = Field(DEFAULT_ARM_SWING_GAIN, description="k_arm of eq. 24")
    foot_placement: Literal["raibert", "neutral"] = Field(
        "raibert", description="neutral-point term of eq. 14: T_support/2 or the exact one"
    )
    step_width: float = Field(
        DEFAULT_STEP_WIDTH_M, gt=0.0, description="lateral distance between the feet [m]"
    )
    lateral_step_eigenvalue: float = Field(
        DEFAULT_LATERAL_STEP_EIGENVALUE, gt=-1.0, lt=1.0, description="λ_y"
    )
    swing_height: float = Field(
        DEFAULT_SWING_HEIGHT_M, gt=0.0, description="swing-foot clearance [m]"
    )


class RunPatternSpec(_StrictModel):
    """``pattern:`` section of a running spec: timing and sampling."""

    ramp_steps: int = Field(DEFAULT_RAMP_STEPS, ge=1, description="steps from standstill to ẋ_d")
    hold_steps: int = Field(DEFAULT_HOLD_STEPS, ge=1, description="steps held at ẋ_d")
    start_time: float = Field(
        DEFAULT_START_TIME_S, gt=0.0, description="standstill-to-first-support time [s]"
    )
    sample_rate: float = Field(
        DEFAULT_SAMPLE_RATE_HZ, gt=0.0, description="samples per second [Hz]"
    )


class RunSpec(_StrictModel):
    """A running spec file."""

    sim: SimSpec = SimSpec()
    robot: str | None = Field(None, description="robot.yaml, relative to the spec's folder")
    gravity: float = Field(DEFAULT_GRAVITY_M_S2, gt=0.0, description="[m/s^2]")
    gait: RunGaitSpec
    pattern: RunPatternSpec = RunPatternSpec()

    #: Spec key of every RunningProblem parameter, so that errors name what the user wrote.
    PARAMETER_KEYS: ClassVar[Mapping[str, str]] = {
        "speed_m_s": "gait.speed",
        "support_time_s": "gait.support_time",
        "flight_time_s": "gait.flight_time",
        "leg_length_m": "gait.leg_length",
        "gravity_m_s2": "gravity",
        "speed_gain_m_per_m_s": "gait.speed_gain",
        "step_eigenvalue": "gait.step_eigenvalue",
        "arm_swing_gain": "gait.arm_swing_gain",
        "foot_placement": "gait.foot_placement",
        "step_width_m": "gait.step_width",
        "lateral_step_eigenvalue": "gait.lateral_step_eigenvalue",
        "swing_height_m": "gait.swing_height",
        "ramp_steps": "pattern.ramp_steps",
        "hold_steps": "pattern.hold_steps",
        "start_time_s": "pattern.start_time",
        "sample_period_s": "pattern.sample_rate",
    }

    @property
    def kind(self) -> str:
        """Gait kind, ``run``."""
        return self.gait.kind

    def check(self, height_offset_m: float = 0.0) -> None:
        """Check the cross-field conditions (gain choice, stability, reach) before any work.

        Args:
            height_offset_m: Unused by a run (its pattern stores the pendulum
                coordinate); accepted so that every gait spec checks alike.

        Raises:
            SpecError: Naming the spec key and the value of the first violation.
        """
        with parameter_errors_as_spec_errors(self.PARAMETER_KEYS):
            self.running_problem().check_constraints()

    def solve_gait(self, height_offset_m: float = 0.0) -> GaitSolution:
        """Solve the running problem and sample its pattern.

        Args:
            height_offset_m: Unused by a run (see :meth:`check`).

        Raises:
            SpecError: Naming the spec key and the value of the first violation.
        """
        with parameter_errors_as_spec_errors(self.PARAMETER_KEYS):
            return solve_problem(self.running_problem())

    def running_problem(self) -> RunningProblem:
        """The running problem this spec asks for (not yet checked)."""
        g, pat = self.gait, self.pattern
        return RunningProblem(
            speed_m_s=g.speed,
            support_time_s=g.support_time,
            flight_time_s=g.flight_time,
            leg_length_m=g.leg_length,
            gravity_m_s2=self.gravity,
            speed_gain_m_per_m_s=g.speed_gain,
            step_eigenvalue=g.step_eigenvalue,
            arm_swing_gain=g.arm_swing_gain,
            foot_placement=FootPlacementLaw(g.foot_placement),
            step_width_m=g.step_width,
            lateral_step_eigenvalue=g.lateral_step_eigenvalue,
            swing_height_m=g.swing_height,
            ramp_steps=pat.ramp_steps,
            hold_steps=pat.hold_steps,
            start_time_s=pat.start_time,
            sample_period_s=1.0 / pat.sample_rate,
        )


class WalkGaitSpec(_StrictModel):
    """``gait:`` section of a walking spec (ZMP preview control, Kajita et al. 2003)."""

    kind: Literal["walk"]
    speed: float = Field(DEFAULT_SPEED_M_S, ge=0.0, description="walking speed [m/s]")
    step_period: float = Field(
        DEFAULT_STEP_PERIOD_S, gt=0.0, description="one step, double + single support [s]"
    )
    double_support_ratio: float = Field(
        DEFAULT_DOUBLE_SUPPORT_RATIO, gt=0.0, lt=1.0, description="share of a step"
    )
    step_width: float = Field(
        DEFAULT_STEP_WIDTH_M, gt=0.0, description="lateral distance between the feet [m]"
    )
    swing_height: float = Field(
        DEFAULT_WALK_SWING_HEIGHT_M, gt=0.0, description="swing-foot clearance [m]"
    )
    # The reproduction's baseline walk: 24 steps (the library's own default is shorter).
    steps: int = Field(24, ge=2, description="number of steps, first and last half steps included")
    com_height: float = Field(gt=0.0, description="cart-table height = whole-body CoM height [m]")
    arm_swing_gain: float = Field(DEFAULT_ARM_SWING_GAIN, description="k_arm of eq. 24")


class PreviewSpec(_StrictModel):
    """``preview:`` section of a walking spec."""

    window: float = Field(DEFAULT_PREVIEW_WINDOW_S, gt=0.0, description="preview horizon [s]")
    weight_zmp_error: float = Field(DEFAULT_WEIGHT_ZMP_ERROR, gt=0.0, description="Qe [1/m^2]")
    weight_jerk: float = Field(DEFAULT_WEIGHT_JERK, gt=0.0, description="R [s^6/m^2]")


class WalkPatternSpec(_StrictModel):
    """``pattern:`` section of a walking spec."""

    start_time: float = Field(
        DEFAULT_STAND_TIME_S, gt=0.0, description="standing before and after [s]"
    )
    # Finer than the library's 5 ms: the simulation steps at 1 ms on the pattern's grid.
    sample_rate: float = Field(
        DEFAULT_SAMPLE_RATE_HZ, gt=0.0, description="samples per second [Hz]"
    )


class WalkSpec(_StrictModel):
    """A walking spec file."""

    sim: SimSpec = SimSpec()
    robot: str | None = Field(None, description="robot.yaml, relative to the spec's folder")
    gravity: float = Field(DEFAULT_GRAVITY_M_S2, gt=0.0, description="[m/s^2]")
    gait: WalkGaitSpec
    preview: PreviewSpec = PreviewSpec()
    pattern: WalkPatternSpec = WalkPatternSpec()

    #: Spec key of each WalkingParameters field, so that errors name what the user wrote.
    PARAMETER_KEYS: ClassVar[Mapping[str, str]] = {
        "speed_m_s": "gait.speed",
        "step_period_s": "gait.step_period",
        "double_support_ratio": "gait.double_support_ratio",
        "step_width_m": "gait.step_width",
        "swing_height_m": "gait.swing_height",
        "n_steps": "gait.steps",
        "com_height_m": "gait.com_height",
        "height_offset_m": "gait.com_height",
        "arm_swing_gain": "gait.arm_swing_gain",
        "preview_window_s": "preview.window",
        "weight_zmp_error": "preview.weight_zmp_error",
        "weight_jerk": "preview.weight_jerk",
        "stand_time_s": "pattern.start_time",
        "sample_period_s": "pattern.sample_rate",
        "gravity_m_s2": "gravity",
    }

    @property
    def kind(self) -> str:
        """Gait kind, ``walk``."""
        return self.gait.kind

    def check(self, height_offset_m: float = 0.0) -> None:
        """Check every walking parameter before any work.

        Args:
            height_offset_m: Robot CoM height minus the pattern's mass height in [m].

        Raises:
            SpecError: Naming the spec key and the value of the first violation.
        """
        self.walking_parameters(height_offset_m)

    def solve_gait(self, height_offset_m: float = 0.0) -> GaitSolution:
        """Solve the walk by ZMP preview control and sample its pattern.

        Args:
            height_offset_m: Robot CoM height minus the pattern's mass height in [m].

        Raises:
            SpecError: Naming the spec key and the value of the first violation.
        """
        params = self.walking_parameters(height_offset_m)
        with parameter_errors_as_spec_errors(self.PARAMETER_KEYS):
            return solve_problem(params)

    def walking_parameters(self, height_offset_m: float = 0.0) -> WalkingParameters:
        """The walking problem, checked; errors name the spec key.

        Args:
            height_offset_m: Robot CoM height minus the pattern's mass height in [m].

        Raises:
            SpecError: Naming the spec key and the value of the first violation.
        """
        g, pre, pat = self.gait, self.preview, self.pattern
        params = WalkingParameters(
            speed_m_s=g.speed,
            step_period_s=g.step_period,
            double_support_ratio=g.double_support_ratio,
            step_width_m=g.step_width,
            swing_height_m=g.swing_height,
            n_steps=g.steps,
            com_height_m=g.com_height,
            height_offset_m=height_offset_m,
            preview_window_s=pre.window,
            weight_zmp_error=pre.weight_zmp_error,
            weight_jerk=pre.weight_jerk,
            sample_period_s=1.0 / pat.sample_rate,
            stand_time_s=pat.start_time,
            arm_swing_gain=g.arm_swing_gain,
            gravity_m_s2=self.gravity,
        )
        with parameter_errors_as_spec_errors(self.PARAMETER_KEYS):
            params.check()
        return params


#: Spec models by ``gait.kind``.
SPEC_KINDS: dict[str, type[RunSpec] | type[WalkSpec]] = {"run": RunSpec, "walk": WalkSpec}

GaitSpec = RunSpec | WalkSpec


def solve_gait(spec: GaitSpec, height_offset_m: float = 0.0) -> GaitSolution:
    """Solve a validated spec's gait and sample its pattern (either gait kind).

    Args:
        spec: A validated spec.
        height_offset_m: Robot CoM height minus the pattern's mass height, in [m]
            (walking only: the cart-table height is the robot's CoM height).

    Raises:
        SpecError: A cross-field condition fails (stability, reach, timing),
            naming the spec key and the value.
    """
    return spec.solve_gait(height_offset_m)


class _UniqueKeyLoader(yaml.SafeLoader):
    """Safe loader that refuses duplicate keys (the last one would silently win)."""


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode) -> dict[Any, Any]:
    mapping: dict[Any, Any] = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node)
        if key in mapping:
            raise SpecError(str(key), None, f"duplicate key (line {key_node.start_mark.line + 1})")
        mapping[key] = loader.construct_object(value_node, deep=True)
    return mapping


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
# YAML 1.1 reads 1e4 (no dot) as a string; gains are naturally written that way.
_UniqueKeyLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def _valid_keys(model: type[BaseModel], location: tuple[Any, ...]) -> list[str]:
    """Keys the model accepts at ``location`` (the parent of an unknown key)."""
    for part in location:
        field = model.model_fields.get(str(part))
        annotation = getattr(field, "annotation", None)
        if not (isinstance(annotation, type) and issubclass(annotation, BaseModel)):
            return []
        model = annotation
    return sorted(model.model_fields)


def _spec_error(error: ValidationError, model: type[BaseModel]) -> SpecError:
    errors = error.errors()
    # A misspelt key also makes the intended key "missing": report the unknown one.
    unknown = [e for e in errors if e["type"] == "extra_forbidden"]
    first = (unknown or errors)[0]
    location = tuple(first["loc"])
    field = ".".join(str(part) for part in location) or "<spec>"
    value = first.get("input")
    if first["type"] == "extra_forbidden":
        valid = ", ".join(_valid_keys(model, location[:-1]))
        return SpecError(field, value, f"unknown key; valid keys here: {valid}")
    if first["type"] == "missing":
        return SpecError(field, None, "required key is missing")
    if isinstance(value, float) and not math.isfinite(value):
        return SpecError(field, value, "must be a finite number")
    return SpecError(field, value, first["msg"])


def parse_spec(document: object) -> GaitSpec:
    """Validate a parsed YAML document into a :class:`GaitSpec`.

    Raises:
        SpecError: Naming the first offending key and its value.
    """
    document = _require_mapping(document)
    gait = document.get("gait")
    kind = gait.get("kind", "run") if isinstance(gait, dict) else "run"
    model = SPEC_KINDS.get(kind) if isinstance(kind, str) else None
    if model is None:
        raise SpecError(
            "gait.kind", kind, f"unknown gait kind; valid kinds: {', '.join(SPEC_KINDS)}"
        )
    try:
        return model.model_validate(document)
    except ValidationError as error:
        raise _spec_error(error, model) from None


def resolve_robot_path(spec: GaitSpec, spec_path: Path) -> Path | None:
    """The robot description a spec names, or None when it names none.

    A relative path is looked up in the spec file's folder first, then in the
    current folder (so ``robot: robots/hrp1/robot.yaml`` works from the project root).

    Raises:
        SpecError: If the file exists in neither place.
    """
    if spec.robot is None:
        return None
    given = Path(spec.robot)
    candidates = [given] if given.is_absolute() else [spec_path.parent / given, Path.cwd() / given]
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    looked = ", ".join(str(c) for c in candidates)
    raise SpecError("robot", spec.robot, f"robot description not found (looked at {looked})")


def _require_mapping(document: object) -> dict[str, Any]:
    """The document itself if it is a mapping (what every spec is).

    Raises:
        SpecError: It is not a mapping.
    """
    if not isinstance(document, dict):
        raise SpecError("<spec>", type(document).__name__, "the spec must be a YAML mapping")
    return document


def read_spec_document(path: Path) -> dict[str, Any]:
    """Read a spec file as a plain YAML mapping (safe loader, duplicate keys refused).

    Raises:
        SpecError: If the file is missing, is not valid YAML, or is not a mapping.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise SpecError("<spec>", str(path), f"cannot read the file: {error.strerror}") from None
    try:
        document = yaml.load(text, Loader=_UniqueKeyLoader)  # a SafeLoader subclass
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else "unknown line"
        raise SpecError("<spec>", str(path), f"not valid YAML ({where})") from None
    return _require_mapping(document)


def read_spec_scalar(text: str) -> object:
    """One value read as the spec loader reads it (1e4 → float, true → bool, off → false).

    Raises:
        SpecError: The text is not a YAML scalar.
    """
    try:
        value = yaml.load(text, Loader=_UniqueKeyLoader)
    except yaml.YAMLError:
        raise SpecError("<value>", text, "not a valid YAML value") from None
    if isinstance(value, dict | list):
        raise SpecError("<value>", text, "expected a single value, not a mapping or list")
    return value


def parse_override(text: str) -> tuple[str, object]:
    """``sim.friction=0.7`` → ("sim.friction", 0.7), the value read as the spec loader reads it.

    Raises:
        SpecError: The text is not KEY=VALUE, or the value is not a YAML scalar.
    """
    key, sep, value = text.partition("=")
    if not sep or not key:
        raise SpecError("--set", text, "expected KEY=VALUE, e.g. sim.friction=0.7")
    return key.strip(), read_spec_scalar(value.strip())


def with_overrides(
    document: Mapping[str, Any], overrides: Iterable[tuple[str, object]]
) -> dict[str, Any]:
    """A copy of a spec document with each dotted key set to its value (sections created).

    Raises:
        SpecError: A key's parent is not a section of the spec.
    """
    result: dict[str, Any] = copy.deepcopy(dict(document))
    for dotted, value in overrides:
        *parents, leaf = dotted.split(".")
        node = result
        for part in parents:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise SpecError(dotted, value, f"{part} is not a section of the spec")
            node = child
        node[leaf] = value
    return result


def load_spec(path: Path, overrides: Iterable[str] = ()) -> GaitSpec:
    """Read and validate a spec file with a safe YAML loader, ``KEY=VALUE`` overrides applied.

    Args:
        path: The spec file.
        overrides: ``KEY=VALUE`` texts (``--set``), applied before validation.

    Raises:
        SpecError: If the file is missing, is not valid YAML, an override is
            malformed, or the result fails validation.
    """
    document = read_spec_document(path)
    pairs = [parse_override(text) for text in overrides]
    return parse_spec(with_overrides(document, pairs) if pairs else document)
