"""The gait spec: a YAML file read with a safe loader and validated strictly.

Every key is checked before any work: an unknown key, a wrong type, a
non-positive time or length, a non-finite number each raise
:class:`~runpattern.errors.SpecError` naming the key and the value. Cross-field
conditions (exactly one of speed_gain / step_eigenvalue, a stable gain, a
reachable touchdown offset) are checked by the problem object the spec builds
(:meth:`~runpattern.pattern.running.RunningProblem.check_constraints`).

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

import dataclasses
import math
import re
from pathlib import Path
from types import MappingProxyType
from typing import Any, ClassVar, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from .errors import SpecError
from .pattern.horizontal import FootPlacementLaw
from .pattern.running import RunningProblem
from .pattern.walking import WalkingParameters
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
    "parse_spec",
    "read_spec_document",
    "read_spec_scalar",
    "resolve_robot_path",
]

#: Gravity used when the spec gives none, in [m/s²].
DEFAULT_GRAVITY_M_S2 = 9.81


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
    arm_swing_scale: float = Field(
        _STABILISED.arm_swing_scale, description="factor on gait.arm_swing_gain (eq. 24)"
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
            arm_swing_scale=switches.arm_swing_scale,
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
    arm_swing_gain: float = Field(-0.6, description="k_arm of eq. 24")
    foot_placement: Literal["raibert", "neutral"] = Field(
        "raibert", description="neutral-point term of eq. 14: T_support/2 or the exact one"
    )
    step_width: float = Field(0.2, gt=0.0, description="lateral distance between the feet [m]")
    lateral_step_eigenvalue: float = Field(0.0, gt=-1.0, lt=1.0, description="λ_y")
    swing_height: float = Field(0.1, gt=0.0, description="swing-foot clearance [m]")


class RunPatternSpec(_StrictModel):
    """``pattern:`` section of a running spec: timing and sampling."""

    ramp_steps: int = Field(10, ge=1, description="steps from standstill to ẋ_d")
    hold_steps: int = Field(40, ge=1, description="steps held at ẋ_d")
    start_time: float = Field(0.5, gt=0.0, description="standstill-to-first-support time [s]")
    sample_rate: float = Field(1000.0, gt=0.0, description="samples per second [Hz]")


class RunSpec(_StrictModel):
    """A running spec file."""

    sim: SimSpec = SimSpec()
    robot: str | None = Field(None, description="robot.yaml, relative to the spec's folder")
    gravity: float = Field(DEFAULT_GRAVITY_M_S2, gt=0.0, description="[m/s^2]")
    gait: RunGaitSpec
    pattern: RunPatternSpec = RunPatternSpec()

    @property
    def kind(self) -> str:
        """Gait kind, ``run``."""
        return self.gait.kind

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
    speed: float = Field(0.5, ge=0.0, description="walking speed [m/s]")
    step_period: float = Field(0.6, gt=0.0, description="one step, double + single support [s]")
    double_support_ratio: float = Field(0.2, gt=0.0, lt=1.0, description="share of a step")
    step_width: float = Field(0.2, gt=0.0, description="lateral distance between the feet [m]")
    swing_height: float = Field(0.05, gt=0.0, description="swing-foot clearance [m]")
    steps: int = Field(24, ge=2, description="number of steps, first and last half steps included")
    com_height: float = Field(gt=0.0, description="cart-table height = whole-body CoM height [m]")
    arm_swing_gain: float = Field(-0.6, description="k_arm of eq. 24")


class PreviewSpec(_StrictModel):
    """``preview:`` section of a walking spec."""

    window: float = Field(1.6, gt=0.0, description="preview horizon [s]")
    weight_zmp_error: float = Field(1.0, gt=0.0, description="Qe [1/m^2]")
    weight_jerk: float = Field(1e-6, gt=0.0, description="R [s^6/m^2]")


class WalkPatternSpec(_StrictModel):
    """``pattern:`` section of a walking spec."""

    start_time: float = Field(2.0, gt=0.0, description="standing before and after [s]")
    sample_rate: float = Field(1000.0, gt=0.0, description="samples per second [Hz]")


class WalkSpec(_StrictModel):
    """A walking spec file."""

    sim: SimSpec = SimSpec()
    robot: str | None = Field(None, description="robot.yaml, relative to the spec's folder")
    gravity: float = Field(DEFAULT_GRAVITY_M_S2, gt=0.0, description="[m/s^2]")
    gait: WalkGaitSpec
    preview: PreviewSpec = PreviewSpec()
    pattern: WalkPatternSpec = WalkPatternSpec()

    #: Spec key of each WalkingParameters field, so that errors name what the user wrote.
    SPEC_KEYS: ClassVar[dict[str, str]] = {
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

    def walking_parameters(self, height_offset_m: float = 0.0) -> WalkingParameters:
        """The walking problem, checked; errors name the spec key.

        Args:
            height_offset_m: Robot CoM height minus the pattern's mass height in [m].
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
        try:
            params.check()
        except SpecError as error:
            key = self.SPEC_KEYS.get(error.field, error.field)
            raise SpecError(key, error.value, error.reason) from None
        return params


#: Spec models by ``gait.kind``.
SPEC_KINDS: dict[str, type[RunSpec] | type[WalkSpec]] = {"run": RunSpec, "walk": WalkSpec}

GaitSpec = RunSpec | WalkSpec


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
    if not isinstance(document, dict):
        raise SpecError("<spec>", type(document).__name__, "the spec must be a YAML mapping")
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


def read_spec_document(path: Path) -> object:
    """Read a spec file as a plain YAML document (safe loader, duplicate keys refused).

    Raises:
        SpecError: If the file is missing or is not valid YAML.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise SpecError("<spec>", str(path), f"cannot read the file: {error.strerror}") from None
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)  # a SafeLoader subclass
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else "unknown line"
        raise SpecError("<spec>", str(path), f"not valid YAML ({where})") from None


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


def load_spec(path: Path) -> GaitSpec:
    """Read and validate a spec file with a safe YAML loader.

    Raises:
        SpecError: If the file is missing, is not valid YAML, or fails validation.
    """
    return parse_spec(read_spec_document(path))
