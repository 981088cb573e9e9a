"""Walking baseline pattern: footstep plan + ZMP preview control on the cart-table model.

The paper judges running by its ratio to walking at 0.5 m/s on the same robot
(Table 3). That walk is generated here as in Kajita et al. 2003: a footstep
plan (:mod:`.footsteps`) gives a piecewise-linear ZMP reference, and ZMP
preview control of the cart-table model (:mod:`.preview`) turns it into a
horizontal CoM trajectory, x and y independently, at constant height.

Heights: the cart-table height is the robot's whole-body CoM height
``com_height_m``. The pattern stores, like the running generator, the pendulum
coordinate ``com_height_m − height_offset_m``; the robot description adds the
offset back.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError, PatternError
from .footsteps import (
    DEFAULT_DOUBLE_SUPPORT_RATIO,
    DEFAULT_N_STEPS,
    DEFAULT_SPEED_M_S,
    DEFAULT_STAND_TIME_S,
    DEFAULT_STEP_PERIOD_S,
    DEFAULT_STEP_WIDTH_M,
    EVENT_TIME_TOLERANCE_S,
    MIN_N_STEPS,
    FeetTrajectory,
    FootstepPlan,
    feet_trajectory,
    plan_straight_walk,
    zmp_reference_in_world,
)
from .preview import (
    STANDARD_GRAVITY_M_S2,
    PreviewController,
    cart_table_model,
    compute_preview_gains,
)
from .running import DEFAULT_ARM_SWING_GAIN
from .trajectory import GaitKind, Pattern, Phase

__all__ = [
    "WalkingParameters",
    "ZmpTracking",
    "correct_walking_pattern",
    "footstep_plan",
    "generate_walking_pattern",
    "zmp_tracking",
]

FloatArray = NDArray[np.float64]

#: Peak swing-foot height in [m].
DEFAULT_SWING_HEIGHT_M = 0.05
#: Whole-body CoM height, the cart-table height, in [m] (HRP-class robot).
DEFAULT_COM_HEIGHT_M = 0.8
#: Whole-body CoM height minus the pattern's stored height in [m].
DEFAULT_HEIGHT_OFFSET_M = 0.0
#: Preview horizon in [s] (Kajita 2003 uses 1.6 s).
DEFAULT_PREVIEW_WINDOW_S = 1.6
#: Qe, weight on the squared ZMP error in [1/m^2] (Kajita 2003).
DEFAULT_WEIGHT_ZMP_ERROR = 1.0
#: R, weight on the squared jerk increment in [s^6/m^2] (Kajita 2003).
DEFAULT_WEIGHT_JERK = 1.0e-6
#: Sampling period in [s] (Kajita 2003).
DEFAULT_SAMPLE_PERIOD_S = 0.005
#: Fewest samples a double- or single-support phase may span.
MIN_SAMPLES_PER_PHASE = 2


@dataclass(frozen=True)
class WalkingParameters:
    """Everything that defines a straight walking pattern (problem object; see :meth:`check`).

    Attributes:
        speed_m_s: Walking speed v in [m/s], ≥ 0; step length = v·step_period_s.
        step_period_s: Duration of one step (double + single support) in [s].
        double_support_ratio: Fraction of a step in double support, in (0, 1).
        step_width_m: Lateral distance between the sole centres in [m].
        swing_height_m: Peak sole height of a swing in [m].
        n_steps: Number of swings, first (half) and closing (half) included, ≥ 2.
        com_height_m: Cart-table height z_c = whole-body CoM height in [m].
        height_offset_m: com_height_m minus the height stored in the pattern in [m].
        preview_window_s: Preview horizon in [s], ≥ step_period_s.
        weight_zmp_error: Qe in [1/m^2].
        weight_jerk: R in [s^6/m^2].
        sample_period_s: Sampling period of the controller and the pattern in [s].
        stand_time_s: Standing time before the first and after the last step in [s].
        arm_swing_gain: k_arm of eq. 24 (wrist x = k_arm·(foot x − CoM x)).
        gravity_m_s2: Gravity g in [m/s^2].
    """

    speed_m_s: float = DEFAULT_SPEED_M_S
    step_period_s: float = DEFAULT_STEP_PERIOD_S
    double_support_ratio: float = DEFAULT_DOUBLE_SUPPORT_RATIO
    step_width_m: float = DEFAULT_STEP_WIDTH_M
    swing_height_m: float = DEFAULT_SWING_HEIGHT_M
    n_steps: int = DEFAULT_N_STEPS
    com_height_m: float = DEFAULT_COM_HEIGHT_M
    height_offset_m: float = DEFAULT_HEIGHT_OFFSET_M
    preview_window_s: float = DEFAULT_PREVIEW_WINDOW_S
    weight_zmp_error: float = DEFAULT_WEIGHT_ZMP_ERROR
    weight_jerk: float = DEFAULT_WEIGHT_JERK
    sample_period_s: float = DEFAULT_SAMPLE_PERIOD_S
    stand_time_s: float = DEFAULT_STAND_TIME_S
    arm_swing_gain: float = DEFAULT_ARM_SWING_GAIN
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2

    def check(self) -> None:
        """Validate every field.

        Raises:
            ParameterError: Naming the offending field, for a
                value that is not a finite number, a non-positive time, length,
                weight or gravity, a negative speed, a ratio outside (0, 1), a
                non-integer or too small ``n_steps``, a preview window shorter
                than a step, a support phase shorter than two samples, or an
                offset that leaves no positive pattern height.
        """
        for item in fields(self):
            _require_finite(item.name, getattr(self, item.name))
        self._check_signs()
        self._check_relations()

    def _check_signs(self) -> None:
        """Ranges of single fields."""
        positive = (
            "step_period_s",
            "step_width_m",
            "swing_height_m",
            "com_height_m",
            "preview_window_s",
            "weight_zmp_error",
            "weight_jerk",
            "sample_period_s",
            "stand_time_s",
            "gravity_m_s2",
        )
        for name in positive:
            if getattr(self, name) <= 0.0:
                raise ParameterError(name, getattr(self, name), "must be > 0")
        if self.speed_m_s < 0.0:
            raise ParameterError("speed_m_s", self.speed_m_s, "must be ≥ 0 (walking is along +x)")
        if not 0.0 < self.double_support_ratio < 1.0:
            raise ParameterError(
                "double_support_ratio", self.double_support_ratio, "must be in (0, 1)"
            )
        if not isinstance(self.n_steps, numbers.Integral) or self.n_steps < MIN_N_STEPS:
            raise ParameterError("n_steps", self.n_steps, f"must be an integer ≥ {MIN_N_STEPS}")

    def _check_relations(self) -> None:
        """Constraints between fields."""
        if self.preview_window_s < self.step_period_s:
            raise ParameterError(
                "preview_window_s",
                self.preview_window_s,
                f"must be ≥ step_period_s = {self.step_period_s} s",
            )
        shortest_phase_s = self.step_period_s * min(
            self.double_support_ratio, 1.0 - self.double_support_ratio
        )
        if shortest_phase_s < MIN_SAMPLES_PER_PHASE * self.sample_period_s:
            raise ParameterError(
                "sample_period_s",
                self.sample_period_s,
                f"must be ≤ 1/{MIN_SAMPLES_PER_PHASE} of the shortest support phase "
                f"({shortest_phase_s} s)",
            )
        if self.com_height_m - self.height_offset_m <= 0.0:
            raise ParameterError(
                "height_offset_m",
                self.height_offset_m,
                f"must be < com_height_m = {self.com_height_m} m",
            )

    @property
    def pattern_height_m(self) -> float:
        """Height stored in the pattern, com_height_m − height_offset_m, in [m]."""
        return self.com_height_m - self.height_offset_m


def _require_finite(name: str, value: object) -> None:
    """Raise ParameterError naming ``name`` unless ``value`` is a finite real (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(name, value, "must be a finite number")
    if not math.isfinite(value):
        raise ParameterError(name, value, "must be a finite number")


def footstep_plan(params: WalkingParameters) -> FootstepPlan:
    """Footstep plan of the walk described by ``params`` (checked first).

    Raises:
        ParameterError: If ``params`` is invalid.
    """
    params.check()
    return plan_straight_walk(
        speed_m_s=params.speed_m_s,
        step_period_s=params.step_period_s,
        double_support_ratio=params.double_support_ratio,
        step_width_m=params.step_width_m,
        n_steps=int(params.n_steps),
        stand_time_s=params.stand_time_s,
    )


def generate_walking_pattern(params: WalkingParameters) -> Pattern:
    """Generate the walking pattern by ZMP preview control (Kajita et al. 2003).

    Args:
        params: Walk description; checked first.

    Returns:
        A :class:`Pattern` of kind WALK with the ZMP reference filled in;
        ``target_speed_m_s`` is the walking speed from the start of the first
        double support to the end of the last one, 0 while standing.

    Raises:
        ParameterError: If ``params`` is invalid.
        PatternError: If the preview controller cannot be built.
    """
    plan = footstep_plan(params)
    n_samples = round(plan.duration_s / params.sample_period_s) + 1
    time_s = np.arange(n_samples, dtype=np.float64) * params.sample_period_s
    zmp_reference = zmp_reference_in_world(plan, time_s)
    cart = _preview_controller(params).track(zmp_reference)
    height = np.full((n_samples, 1), params.pattern_height_m)
    zeros = np.zeros((n_samples, 1))
    com_position = np.hstack((cart.position_m, height))
    feet = feet_trajectory(plan, time_s, params.swing_height_m)
    walking = (time_s >= plan.walk_start_time_s - EVENT_TIME_TOLERANCE_S) & (
        time_s <= plan.walk_end_time_s + EVENT_TIME_TOLERANCE_S
    )
    return Pattern(
        kind=GaitKind.WALK,
        time_s=time_s,
        mass_position_in_world=com_position,
        mass_velocity_in_world=np.hstack((cart.velocity_m_s, zeros)),
        mass_acceleration_in_world=np.hstack((cart.acceleration_m_s2, zeros)),
        left_foot_position_in_world=feet.left_position_in_world,
        right_foot_position_in_world=feet.right_position_in_world,
        left_foot_velocity_in_world=feet.left_velocity_in_world,
        right_foot_velocity_in_world=feet.right_velocity_in_world,
        contact_left=feet.contact_left,
        contact_right=feet.contact_right,
        phase=_phase(feet),
        # Eq. 24 with the CoM standing in for the waist along the walking direction.
        left_wrist_x_in_waist=params.arm_swing_gain
        * (feet.left_position_in_world[:, 0] - com_position[:, 0]),
        right_wrist_x_in_waist=params.arm_swing_gain
        * (feet.right_position_in_world[:, 0] - com_position[:, 0]),
        target_speed_m_s=np.where(walking, params.speed_m_s, 0.0),
        zmp_reference_in_world=zmp_reference,
    )


def _preview_controller(params: WalkingParameters) -> PreviewController:
    """The preview servo of the walk's cart table (its height, period, weights, window)."""
    model = cart_table_model(params.com_height_m, params.sample_period_s, params.gravity_m_s2)
    gains = compute_preview_gains(
        model, params.weight_zmp_error, params.weight_jerk, params.preview_window_s
    )
    return PreviewController(gains)


def correct_walking_pattern(
    pattern: Pattern, params: WalkingParameters, zmp_error_m: FloatArray
) -> Pattern:
    """Move the CoM so that a ZMP error of the pattern's realisation is taken out.

    Kajita et al. 2003's multibody correction: the whole robot following
    ``pattern`` puts its ZMP at p_mb, off the planned p_ref by the legs' and
    trunk's own momentum, which the cart table leaves out. Preview control of
    the same cart table on Δp = p_ref − p_mb gives a CoM displacement Δc whose
    cart-table ZMP follows Δp; adding Δc (position, velocity, acceleration) to
    the CoM moves the multibody ZMP by about Δp, onto the plan. The feet, arms,
    phases and the ZMP reference are kept.

    Args:
        pattern: A walking pattern generated from ``params``.
        params: Its walk description; checked first.
        zmp_error_m: Δp = p_ref − p_mb per sample (N, 2) in [m], x and y.

    Returns:
        The pattern with its CoM moved by Δc (horizontal only).

    Raises:
        ParameterError: If ``params`` is invalid.
        PatternError: If the error's shape does not match the pattern, or it is
            not finite.
    """
    params.check()
    error = np.asarray(zmp_error_m, dtype=float)
    if error.shape != (pattern.n_samples, 2):
        raise PatternError(
            f"zmp_error_m must have shape ({pattern.n_samples}, 2), got {error.shape}"
        )
    shift = _preview_controller(params).track(error)
    zeros = np.zeros((pattern.n_samples, 1))
    return dataclasses.replace(
        pattern,
        mass_position_in_world=pattern.mass_position_in_world
        + np.hstack((shift.position_m, zeros)),
        mass_velocity_in_world=pattern.mass_velocity_in_world
        + np.hstack((shift.velocity_m_s, zeros)),
        mass_acceleration_in_world=pattern.mass_acceleration_in_world
        + np.hstack((shift.acceleration_m_s2, zeros)),
    )


def _phase(feet: FeetTrajectory) -> NDArray[np.int64]:
    """Contact phase per sample from the contact flags (walking has no flight)."""
    phase = np.full(feet.contact_left.shape, int(Phase.DOUBLE_SUPPORT), dtype=np.int64)
    phase[feet.contact_left & ~feet.contact_right] = int(Phase.LEFT_SUPPORT)
    phase[feet.contact_right & ~feet.contact_left] = int(Phase.RIGHT_SUPPORT)
    return phase


@dataclass(frozen=True)
class ZmpTracking:
    """Cart-table ZMP of a generated CoM against the pattern's ZMP reference.

    Attributes:
        zmp_in_world: p = c − (z_c/g) c̈ of the pattern's CoM (N, 2) in [m].
        zmp_reference_in_world: The pattern's reference (N, 2) in [m].
    """

    zmp_in_world: FloatArray
    zmp_reference_in_world: FloatArray

    @property
    def error_m(self) -> FloatArray:
        """Horizontal distance |p − p_ref| per sample (N,) in [m]."""
        return np.asarray(
            np.linalg.norm(self.zmp_in_world - self.zmp_reference_in_world, axis=1), dtype=float
        )

    @property
    def max_error_m(self) -> float:
        """Largest tracking error in [m]."""
        return float(np.max(self.error_m))

    @property
    def rms_error_m(self) -> float:
        """Root-mean-square tracking error in [m]."""
        return float(np.sqrt(np.mean(self.error_m**2)))


def zmp_tracking(pattern: Pattern, params: WalkingParameters) -> ZmpTracking:
    """Compare the cart-table ZMP of ``pattern``'s CoM with its ZMP reference.

    The cart-table height is ``params.com_height_m`` (not the pattern's stored
    height, which is offset by ``height_offset_m``).

    Raises:
        PatternError: If the pattern carries no ZMP reference.
    """
    if pattern.zmp_reference_in_world is None:
        raise PatternError(f"pattern of kind {pattern.kind.value!r} has no ZMP reference")
    horizontal = pattern.mass_position_in_world[:, :2]
    acceleration = pattern.mass_acceleration_in_world[:, :2]
    zmp = horizontal - (params.com_height_m / params.gravity_m_s2) * acceleration
    return ZmpTracking(zmp, pattern.zmp_reference_in_world)
