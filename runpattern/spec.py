"""The gait spec: a YAML file read with a safe loader and validated strictly.

Every key is checked before any work: an unknown key, a wrong type, a
non-positive time or length, a non-finite number, a number outside its bounds
(the ``MIN_*``/``MAX_*`` constants below, each with its unit) each raise
:class:`~runpattern.errors.SpecError` naming the key and the value. The memory
the work will take is estimated from the spec before anything is allocated
(:meth:`RunSpec.memory_estimate_bytes`) and refused above
:data:`MEMORY_BUDGET_BYTES`. The file itself is bounded before it is parsed: at
most :data:`MAX_SPEC_BYTES`, UTF-8, and YAML aliases limited so that an alias
bomb is refused before it is expanded. Cross-field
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
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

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
from .sim.contact import FootContact
from .sim.controllers.gains import PDGain
from .sim.controllers.running.options import ArmSwingMode, StabilisedOptions
from .sim.controllers.walking.stabiliser import WalkStabiliserSettings
from .sim.settings import ControllerKind, ControllerSettings, RunSettings, SimulationSettings

__all__ = [
    "MEMORY_BUDGET_BYTES",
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

# ----------------------------------------------------------------------------- bounds
# Every number a spec takes is bounded, physically or practically, so that no
# value reaches the numerics where it would overflow, hang or exhaust memory.

#: Gravity range in [m/s²] (the Moon's 1.6 to about 5 g).
MIN_GRAVITY_M_S2 = 1.0
MAX_GRAVITY_M_S2 = 50.0
#: Largest desired speed in [m/s] (above any human sprint, 12.4 m/s).
MAX_SPEED_M_S = 15.0
#: Range of a support or flight time in [s].
MIN_PHASE_TIME_S = 0.01
MAX_PHASE_TIME_S = 2.0
#: Range of a leg length or a CoM height in [m].
MIN_LENGTH_M = 0.05
MAX_LENGTH_M = 3.0
#: Largest step width and swing-foot clearance in [m].
MAX_STEP_WIDTH_M = 2.0
MAX_SWING_HEIGHT_M = 1.0
#: Largest magnitude of the speed gain k_ẋ in [m/(m/s)] and of a step eigenvalue λ [-].
MAX_SPEED_GAIN_M_PER_M_S = 10.0
MAX_ABS_STEP_EIGENVALUE = 10.0
#: Largest magnitude of the arm swing gain k_arm of eq. 24 [-].
MAX_ABS_ARM_SWING_GAIN = 5.0
#: Largest number of steps of a ramp, a hold, or a walk [steps].
MAX_STEPS = 1000
#: Largest standstill time before the first step (and after a walk) in [s].
MAX_START_TIME_S = 60.0
#: Range of the pattern's sample rate in [Hz].
MIN_SAMPLE_RATE_HZ = 10.0
MAX_SAMPLE_RATE_HZ = 10_000.0
#: Samples a run's support or flight must span at the pattern's sample rate [samples].
MIN_SAMPLES_PER_RUN_PHASE = 4
#: Range of a walking step period in [s].
MIN_STEP_PERIOD_S = 0.1
MAX_STEP_PERIOD_S = 5.0
#: Longest preview horizon of the walk in [s].
MAX_PREVIEW_WINDOW_S = 10.0
#: Range of the preview controller's weights Qe [1/m²] and R [s⁶/m²].
MIN_PREVIEW_WEIGHT = 1e-12
MAX_PREVIEW_WEIGHT = 1e12
#: Simulation step range in [s] (1 ms: the notes' finding; 10 µs: far finer than needed).
MIN_SIM_DT_S = 1e-5
#: Largest ground friction coefficient [-].
MAX_FRICTION = 10.0
#: Largest torsional friction length of a foot in [m] (a sole's mean radius is ~0.07 m).
MAX_SPINNING_FRICTION_M = 1.0
#: Largest damping ratio (dimensionless) of a stabiliser term.
MAX_DAMPING_RATIO = 10.0
#: Largest number of pybullet constraint-solver iterations per step.
MAX_SOLVER_ITERATIONS = 1000
#: Largest log rate in [Hz] (a row per step at the finest step is 1e5; nobody needs it).
MAX_LOG_RATE_HZ = 10_000.0
#: Longest simulated time in [s] (ten minutes; the stabilised run steps ~0.7× real time).
MAX_SIM_DURATION_S = 600.0
#: Most PNG frames and GIF frames of a run.
MAX_SNAPSHOTS = 100
MAX_GIF_FRAMES = 400
#: Largest PD stiffness in [N·m/rad] and damping in [N·m·s/rad] (walking uses 2e5 / 2e3).
MAX_KP_NM_RAD = 1e8
MAX_KV_NMS_RAD = 1e6
#: Largest CoP margin of the walking stabiliser in [m] (a sole is ~0.2 m long).
MAX_COP_MARGIN_M = 0.1
#: Largest load-sharing speed of the walking stabiliser in [m/s] (a swing foot's own speed).
MAX_LOAD_SHARING_SPEED_M_S = 1.0
#: Longest swing-gain ramp of the stabilised controller in [s].
MAX_GAIN_RAMP_S = 1.0
#: Largest magnitude of the stabilised controller's arm-swing and speed scales [-].
MAX_ABS_SCALE = 10.0

# ----------------------------------------------------------------------------- memory
#: Memory the work of one spec may take, in [bytes] (4 GiB; fixed, so a spec's verdict
#: does not depend on the machine).
MEMORY_BUDGET_BYTES = 4 * 2**30
#: Columns counted per pattern sample: the pattern (~30), the whole-body joint
#: references (~80 for a 30-joint robot) and their tables, rounded up.
PATTERN_COLUMNS_ESTIMATE = 128
#: Columns counted per log row (HRP1 logs 194).
LOG_COLUMNS_ESTIMATE = 256
#: Bytes counted per table cell: the float (8), a copy of the table (8) and its CSV
#: text (~16 characters).
BYTES_PER_CELL = 32
#: Bytes of one snapshot kept in memory until written: 480 × 360 RGBA pixels.
SNAPSHOT_BYTES = 480 * 360 * 4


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
        value = error.value
        if error.parameters == ("sample_period_s",) and isinstance(value, float) and value > 0:
            value = 1.0 / value  # the spec gives the rate [Hz], the problem the period [s]
        raise SpecError(key, value, error.reason) from None


class _StrictModel(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


class GainSpec(_StrictModel):
    """PD gains of one joint role or joint (eq. 23)."""

    kp: float = Field(ge=0.0, le=MAX_KP_NM_RAD, description="stiffness [N·m/rad]")
    kv: float = Field(ge=0.0, le=MAX_KV_NMS_RAD, description="damping [N·m·s/rad]")

    def to_gain(self) -> PDGain:
        """The sim layer's gain."""
        return PDGain(self.kp, self.kv)


_RUN = RunSettings()
_CONTROLLER = ControllerSettings()
_STABILISED = StabilisedOptions()
_WALK = WalkStabiliserSettings()
_FOOT_CONTACT = FootContact()


class FootContactSpec(_StrictModel):
    """``sim.foot_contact:`` contact parameters of the feet (runpattern.sim.contact)."""

    spinning_friction: float = Field(
        _FOOT_CONTACT.spinning_friction_m,
        ge=0.0,
        le=MAX_SPINNING_FRICTION_M,
        description="torsional friction length of each foot, the sole's mean radius [m]",
    )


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
        _STABILISED.gain_ramp_s,
        ge=0.0,
        le=MAX_GAIN_RAMP_S,
        description="swing gain ramp after liftoff [s]",
    )
    arm_swing: Literal["eq24", "hip_difference", "off"] = Field(
        _STABILISED.arm_swing.value, description="arm counter-swing law"
    )
    speed_scale: float = Field(
        _STABILISED.speed_scale,
        gt=0.0,
        le=MAX_ABS_SCALE,
        description="factor on the commanded speed",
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
    dt: float = Field(_RUN.dt_s, ge=MIN_SIM_DT_S, le=MAX_DT_S, description="step [s]")
    friction: float = Field(
        _RUN.friction, gt=0.0, le=MAX_FRICTION, description="ground lateral friction coefficient"
    )
    solver_iterations: int = Field(
        _RUN.solver_iterations,
        ge=1,
        le=MAX_SOLVER_ITERATIONS,
        description="pybullet constraint iterations",
    )
    rotor_inertia: bool = Field(_RUN.rotor_inertia, description="model gear_ratio² × rotor inertia")
    fall_tilt: float = Field(
        _RUN.fall_tilt_rad, gt=0.0, lt=3.14159, description="trunk tilt that is a fall [rad]"
    )
    log_rate: float = Field(
        _RUN.log_rate_hz, gt=0.0, le=MAX_LOG_RATE_HZ, description="log rows per second [Hz]"
    )
    duration: float | None = Field(
        _RUN.duration_s, gt=0.0, le=MAX_SIM_DURATION_S, description="[s]; default the pattern's"
    )
    snapshots: int = Field(
        _RUN.snapshots,
        ge=0,
        le=MAX_SNAPSHOTS,
        description="PNG frames spread over the run (Fig. 11)",
    )
    gif_frames: int = Field(
        _RUN.gif_frames, ge=0, le=MAX_GIF_FRAMES, description="frames of the animated GIF"
    )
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
    foot_contact: FootContactSpec = Field(
        default_factory=FootContactSpec, description="contact parameters of the feet"
    )
    # Walking stabiliser (controller: stabilised on a walk spec; runpattern.sim.controllers
    # .walking): CoP bound and damping on the stance ankles, trunk attitude on the hips.
    walk_cop_margin: float = Field(
        _WALK.cop_margin_m,
        ge=0.0,
        le=MAX_COP_MARGIN_M,
        description="stabilised walk: CoP kept this far inside the sole [m]",
    )
    walk_attitude_kp: float | None = Field(
        _WALK.attitude_kp_Nm_rad,
        ge=0.0,
        le=MAX_KP_NM_RAD,
        description="stabilised walk: trunk attitude stiffness, stance hips [N·m/rad]; "
        "unset: derived from the body over a loaded ankle",
    )
    walk_attitude_kv: float = Field(
        _WALK.attitude_kv_Nms_rad,
        ge=0.0,
        le=MAX_KV_NMS_RAD,
        description="stabilised walk: trunk attitude damping, stance hips [N·m·s/rad]",
    )
    walk_ankle_kv: float | None = Field(
        _WALK.stance_ankle_kv_Nms_rad,
        ge=0.0,
        le=MAX_KV_NMS_RAD,
        description="stabilised walk: extra stance-ankle damping at full load [N·m·s/rad]; "
        "unset: derived from the body's inertia about the loaded ankle",
    )
    walk_heave_damping_ratio: float = Field(
        _WALK.stance_heave_damping_ratio,
        ge=0.0,
        le=MAX_DAMPING_RATIO,
        description="stabilised walk: damping ratio of the body's bounce on the loaded "
        "knees (0: off)",
    )
    walk_load_sharing_speed: float = Field(
        _WALK.load_sharing_speed_m_s,
        ge=0.0,
        le=MAX_LOAD_SHARING_SPEED_M_S,
        description="stabilised walk: load sharing between the feet, the speed at which a "
        "foot short of its planned load is lowered [m/s] (0: off)",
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
            stance_heave_damping_ratio=self.walk_heave_damping_ratio,
            load_sharing_speed_m_s=self.walk_load_sharing_speed,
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
            foot_contact=FootContact(spinning_friction_m=self.foot_contact.spinning_friction),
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
    speed: float = Field(ge=0.0, le=MAX_SPEED_M_S, description="desired running speed ẋ_d [m/s]")
    support_time: float = Field(
        ge=MIN_PHASE_TIME_S, le=MAX_PHASE_TIME_S, description="T_support [s]"
    )
    flight_time: float = Field(ge=MIN_PHASE_TIME_S, le=MAX_PHASE_TIME_S, description="T_flight [s]")
    leg_length: float = Field(
        ge=MIN_LENGTH_M, le=MAX_LENGTH_M, description="neutral leg length l0 [m]"
    )
    speed_gain: float | None = Field(
        None,
        ge=-MAX_SPEED_GAIN_M_PER_M_S,
        le=MAX_SPEED_GAIN_M_PER_M_S,
        description="k_ẋ [m/(m/s)]",
    )
    step_eigenvalue: float | None = Field(
        None,
        ge=-MAX_ABS_STEP_EIGENVALUE,
        le=MAX_ABS_STEP_EIGENVALUE,
        description="desired λ of eq. 22",
    )
    arm_swing_gain: float = Field(
        DEFAULT_ARM_SWING_GAIN,
        ge=-MAX_ABS_ARM_SWING_GAIN,
        le=MAX_ABS_ARM_SWING_GAIN,
        description="k_arm of eq. 24",
    )
    foot_placement: Literal["raibert", "neutral"] = Field(
        "raibert", description="neutral-point term of eq. 14: T_support/2 or the exact one"
    )
    step_width: float = Field(
        DEFAULT_STEP_WIDTH_M,
        gt=0.0,
        le=MAX_STEP_WIDTH_M,
        description="lateral distance between the feet [m]",
    )
    lateral_step_eigenvalue: float = Field(
        DEFAULT_LATERAL_STEP_EIGENVALUE, gt=-1.0, lt=1.0, description="λ_y"
    )
    swing_height: float = Field(
        DEFAULT_SWING_HEIGHT_M,
        gt=0.0,
        le=MAX_SWING_HEIGHT_M,
        description="swing-foot clearance [m]",
    )


class RunPatternSpec(_StrictModel):
    """``pattern:`` section of a running spec: timing and sampling."""

    ramp_steps: int = Field(
        DEFAULT_RAMP_STEPS, ge=1, le=MAX_STEPS, description="steps from standstill to ẋ_d"
    )
    hold_steps: int = Field(DEFAULT_HOLD_STEPS, ge=1, le=MAX_STEPS, description="steps held at ẋ_d")
    start_time: float = Field(
        DEFAULT_START_TIME_S,
        gt=0.0,
        le=MAX_START_TIME_S,
        description="standstill-to-first-support time [s]",
    )
    sample_rate: float = Field(
        DEFAULT_SAMPLE_RATE_HZ,
        ge=MIN_SAMPLE_RATE_HZ,
        le=MAX_SAMPLE_RATE_HZ,
        description="samples per second [Hz]",
    )


class RunSpec(_StrictModel):
    """A running spec file."""

    sim: SimSpec = SimSpec()
    robot: str | None = Field(None, description="robot.yaml, relative to the spec's folder")
    gravity: float = Field(
        DEFAULT_GRAVITY_M_S2, ge=MIN_GRAVITY_M_S2, le=MAX_GRAVITY_M_S2, description="[m/s^2]"
    )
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

    @model_validator(mode="after")
    def _phases_sampled_and_memory_bounded(self) -> RunSpec:
        """Each support and flight spans enough samples; the work fits the memory budget."""
        rate_hz = self.pattern.sample_rate
        for key, time_s in (
            ("gait.support_time", self.gait.support_time),
            ("gait.flight_time", self.gait.flight_time),
        ):
            if time_s * rate_hz < MIN_SAMPLES_PER_RUN_PHASE:
                raise SpecError(
                    key,
                    time_s,
                    f"spans under {MIN_SAMPLES_PER_RUN_PHASE} samples at pattern.sample_rate = "
                    f"{rate_hz:g} Hz (needs ≥ {MIN_SAMPLES_PER_RUN_PHASE / rate_hz:g} s)",
                )
        check_memory(self)
        return self

    def pattern_duration_estimate_s(self) -> float:
        """An upper estimate of the pattern's length in [s], computed without solving it.

        The standstill, then one support and one flight per ramp and hold step,
        plus two for the first and the last.
        """
        g, pat = self.gait, self.pattern
        steps = pat.ramp_steps + pat.hold_steps + 2
        return pat.start_time + steps * (g.support_time + g.flight_time)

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
    speed: float = Field(
        DEFAULT_SPEED_M_S, ge=0.0, le=MAX_SPEED_M_S, description="walking speed [m/s]"
    )
    step_period: float = Field(
        DEFAULT_STEP_PERIOD_S,
        ge=MIN_STEP_PERIOD_S,
        le=MAX_STEP_PERIOD_S,
        description="one step, double + single support [s]",
    )
    double_support_ratio: float = Field(
        DEFAULT_DOUBLE_SUPPORT_RATIO, gt=0.0, lt=1.0, description="share of a step"
    )
    step_width: float = Field(
        DEFAULT_STEP_WIDTH_M,
        gt=0.0,
        le=MAX_STEP_WIDTH_M,
        description="lateral distance between the feet [m]",
    )
    swing_height: float = Field(
        DEFAULT_WALK_SWING_HEIGHT_M,
        gt=0.0,
        le=MAX_SWING_HEIGHT_M,
        description="swing-foot clearance [m]",
    )
    # The reproduction's baseline walk: 24 steps (the library's own default is shorter).
    steps: int = Field(
        24, ge=2, le=MAX_STEPS, description="number of steps, first and last half steps included"
    )
    com_height: float = Field(
        ge=MIN_LENGTH_M,
        le=MAX_LENGTH_M,
        description="cart-table height = whole-body CoM height [m]",
    )
    arm_swing_gain: float = Field(
        DEFAULT_ARM_SWING_GAIN,
        ge=-MAX_ABS_ARM_SWING_GAIN,
        le=MAX_ABS_ARM_SWING_GAIN,
        description="k_arm of eq. 24",
    )


class PreviewSpec(_StrictModel):
    """``preview:`` section of a walking spec."""

    window: float = Field(
        DEFAULT_PREVIEW_WINDOW_S, gt=0.0, le=MAX_PREVIEW_WINDOW_S, description="preview horizon [s]"
    )
    weight_zmp_error: float = Field(
        DEFAULT_WEIGHT_ZMP_ERROR,
        ge=MIN_PREVIEW_WEIGHT,
        le=MAX_PREVIEW_WEIGHT,
        description="Qe [1/m^2]",
    )
    weight_jerk: float = Field(
        DEFAULT_WEIGHT_JERK, ge=MIN_PREVIEW_WEIGHT, le=MAX_PREVIEW_WEIGHT, description="R [s^6/m^2]"
    )


class WalkPatternSpec(_StrictModel):
    """``pattern:`` section of a walking spec."""

    start_time: float = Field(
        DEFAULT_STAND_TIME_S,
        gt=0.0,
        le=MAX_START_TIME_S,
        description="standing before and after [s]",
    )
    # Finer than the library's 5 ms: the simulation steps at 1 ms on the pattern's grid.
    sample_rate: float = Field(
        DEFAULT_SAMPLE_RATE_HZ,
        ge=MIN_SAMPLE_RATE_HZ,
        le=MAX_SAMPLE_RATE_HZ,
        description="samples per second [Hz]",
    )


class WalkSpec(_StrictModel):
    """A walking spec file."""

    sim: SimSpec = SimSpec()
    robot: str | None = Field(None, description="robot.yaml, relative to the spec's folder")
    gravity: float = Field(
        DEFAULT_GRAVITY_M_S2, ge=MIN_GRAVITY_M_S2, le=MAX_GRAVITY_M_S2, description="[m/s^2]"
    )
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

    @model_validator(mode="after")
    def _memory_bounded(self) -> WalkSpec:
        """The work fits the memory budget."""
        check_memory(self)
        return self

    def pattern_duration_estimate_s(self) -> float:
        """An upper estimate of the pattern's length in [s]: standing, the steps, standing."""
        return 2.0 * self.pattern.start_time + (self.gait.steps + 1) * self.gait.step_period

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


def memory_estimate_bytes(spec: RunSpec | WalkSpec) -> dict[str, tuple[float, str]]:
    """The memory the spec's work will take, estimated before any of it is allocated.

    Returns:
        Spec key to blame → (estimate in [bytes], how it was counted), for the
        pattern (``pattern.sample_rate``: samples × PATTERN_COLUMNS_ESTIMATE ×
        BYTES_PER_CELL) and the simulation's log and snapshots (``sim.duration``:
        rows × LOG_COLUMNS_ESTIMATE × BYTES_PER_CELL + frames × SNAPSHOT_BYTES).
    """
    pattern_s = spec.pattern_duration_estimate_s()
    samples = pattern_s * spec.pattern.sample_rate
    sim = spec.sim
    sim_s = sim.duration if sim.duration is not None else pattern_s
    # One row every round(1/(log_rate·dt)) steps, at least every step.
    rows = sim_s / (sim.dt * max(1, round(1.0 / (sim.log_rate * sim.dt))))
    frames = sim.snapshots + sim.gif_frames
    return {
        "pattern.sample_rate": (
            samples * PATTERN_COLUMNS_ESTIMATE * BYTES_PER_CELL,
            f"{samples:.3g} samples ({pattern_s:.4g} s at {spec.pattern.sample_rate:g} Hz) × "
            f"{PATTERN_COLUMNS_ESTIMATE} columns × {BYTES_PER_CELL} B",
        ),
        "sim.duration": (
            rows * LOG_COLUMNS_ESTIMATE * BYTES_PER_CELL + frames * SNAPSHOT_BYTES,
            f"a log of {rows:.3g} rows ({sim_s:.4g} s at sim.log_rate = {sim.log_rate:g} Hz) × "
            f"{LOG_COLUMNS_ESTIMATE} columns × {BYTES_PER_CELL} B + {frames} snapshots",
        ),
    }


def check_memory(spec: RunSpec | WalkSpec) -> None:
    """Refuse a spec whose work would exceed :data:`MEMORY_BUDGET_BYTES`.

    Raises:
        SpecError: Naming the key to change, its value and the estimate.
    """
    for key, (estimate, counted) in memory_estimate_bytes(spec).items():
        if estimate > MEMORY_BUDGET_BYTES:
            section, name = key.split(".")
            value = getattr(getattr(spec, section), name)
            if value is None:
                value = f"{spec.pattern_duration_estimate_s():.4g} s (the pattern's)"
            raise SpecError(
                key,
                value,
                f"would take about {estimate / 2**30:.3g} GiB ({counted}), over the memory "
                f"budget of {MEMORY_BUDGET_BYTES / 2**30:g} GiB; shorten the pattern or lower "
                "the rate",
            )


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


#: Largest spec file, in [bytes] (the shipped specs are under 2 kB).
MAX_SPEC_BYTES = 1 << 20
#: Most YAML aliases (``*name``) a spec may use.
MAX_SPEC_ALIASES = 64
#: Most YAML nodes a spec may hold once its aliases are expanded.
MAX_SPEC_NODES = 10_000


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


#: pydantic's bound violations, as the message words them and the bound's context key.
_BOUND_WORDS = {
    "greater_than": (">", "gt"),
    "greater_than_equal": ("≥", "ge"),
    "less_than": ("<", "lt"),
    "less_than_equal": ("≤", "le"),
}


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
    bound = _BOUND_WORDS.get(first["type"])
    limit = first.get("ctx", {}).get(bound[1]) if bound is not None else None
    if bound is not None and isinstance(limit, int | float):
        return SpecError(field, value, f"must be {bound[0]} {limit:g}")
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


def _expanded_nodes(root: yaml.Node, path: Path) -> int:
    """Nodes of a composed YAML document once its aliases are expanded, counted unexpanded.

    A composed document shares an aliased node instead of copying it, so this
    count (memoised per node) costs the document's size, while expanding an
    alias bomb would cost its exponential expansion.

    Raises:
        SpecError: The count passes MAX_SPEC_NODES.
    """
    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        if id(node) in sizes:
            continue
        children: list[yaml.Node] = []
        if isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        elif isinstance(node, yaml.MappingNode):
            children = [part for pair in node.value for part in pair]
        if not children_done:
            if id(node) in open_nodes:
                raise SpecError("<spec>", str(path), "a YAML alias refers to itself; refused")
            open_nodes.add(id(node))
            stack.append((node, True))
            stack.extend((child, False) for child in children if id(child) not in sizes)
            continue
        sizes[id(node)] = 1 + sum(sizes.get(id(child), 1) for child in children)
        if sizes[id(node)] > MAX_SPEC_NODES:
            raise SpecError(
                "<spec>",
                str(path),
                f"expands to over {MAX_SPEC_NODES} YAML nodes (a spec has a few dozen); refused",
            )
    return sizes[id(root)]


def _yaml_error(error: yaml.YAMLError, path: Path) -> SpecError:
    mark = getattr(error, "problem_mark", None)
    where = f"line {mark.line + 1}" if mark is not None else "unknown line"
    problem = getattr(error, "problem", None)
    return SpecError(
        "<spec>", str(path), f"not valid YAML ({where}{': ' + problem if problem else ''})"
    )


def read_spec_document(path: Path) -> dict[str, Any]:
    """Read a spec file as a plain YAML mapping (safe loader, duplicate keys refused).

    The file is bounded before it is parsed (at most MAX_SPEC_BYTES, UTF-8), and
    the YAML is composed, its aliases counted (at most MAX_SPEC_ALIASES) and its
    expanded size measured (at most MAX_SPEC_NODES) before any value is built.

    Raises:
        SpecError: If the file is missing, too big, not UTF-8, not valid YAML,
            an alias bomb, or not a mapping.
    """
    try:
        with open(path, "rb") as handle:
            raw = handle.read(MAX_SPEC_BYTES + 1)
    except OSError as error:
        raise SpecError("<spec>", str(path), f"cannot read the file: {error.strerror}") from None
    if len(raw) > MAX_SPEC_BYTES:
        raise SpecError("<spec>", str(path), f"larger than {MAX_SPEC_BYTES} bytes; not a spec")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise SpecError(
            "<spec>",
            str(path),
            f"not UTF-8 text (byte 0x{raw[error.start]:02x} at offset {error.start})",
        ) from None
    loader = _UniqueKeyLoader(text)  # a SafeLoader subclass
    try:
        aliases = sum(isinstance(event, yaml.AliasEvent) for event in yaml.parse(text))
        if aliases > MAX_SPEC_ALIASES:
            raise SpecError(
                "<spec>",
                str(path),
                f"{aliases} YAML aliases; at most {MAX_SPEC_ALIASES} are accepted",
            )
        node = loader.get_single_node()
        if node is None:
            document: object = None
        else:
            _expanded_nodes(node, path)
            document = loader.construct_document(node)
    except yaml.YAMLError as error:
        raise _yaml_error(error, path) from None
    finally:
        loader.dispose()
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
