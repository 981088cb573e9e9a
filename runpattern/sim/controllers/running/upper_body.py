"""The stabilised controller's upper body: the arms' counter-swing and every held joint.

Every joint outside the legs is held at the references' first pose (clamped
off its stops) or, for the arms' swing joints, driven by eq. 24
(:mod:`.arms`). Each gets τ = kp (θ_d − θ) + kv (θ̇_d − θ̇) + I·θ̈_d + g(q):
the target's rate and acceleration and the joint's gravity are fed forward, so
the PD only corrects (through PD alone the shoulder chased the target: 13.3 rad/s
and 1734 W at the HRP1 shoulder pitch, docs/controller.md, "Arms"). It also
records the realised k_arm for :meth:`UpperBody.diagnostics`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.kinematics.arm_swing import ArmSwing, ArmSwingTable
from runpattern.pattern.running import RunningProblem
from runpattern.robot.model import RobotModel
from runpattern.side import SIDES

from .arm_gains import (
    ARM_BANDWIDTH_PER_STRIDE,
    arm_gains,
    arm_inertias_kgm2,
    stride_angular_frequency_rad_s,
)
from .arms import ARM_ACCELERATION_FILTER_S, ArmCounterSwing
from .estimate import MeasuredState, StateEstimator
from .options import ArmSwingMode, StabilisedOptions

__all__ = ["UpperBody", "UpperBodyLimits", "build_upper_body"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class UpperBodyLimits:
    """Held pose and target bounds of every joint, in the controller's joint order.

    Attributes:
        posture_rad: Held target (n,) in [rad], already off the stops.
        lower_rad: Least target (n,) in [rad].
        upper_rad: Greatest target (n,) in [rad].
    """

    posture_rad: FloatArray
    lower_rad: FloatArray
    upper_rad: FloatArray


class UpperBody:
    """Targets and torques of the joints outside the legs (mutable: a filter and a record).

    Args:
        estimator: The controller's state estimator (joint order, frames).
        joints: Indices of the upper-body joints in the controller's joint order.
        posture_rad: Held target of every joint (n,) in [rad], already off the stops.
        lower_rad: Least target (n,) in [rad].
        upper_rad: Greatest target (n,) in [rad].
        inertia_kgm2: Inertia fed forward per joint (n,) in [kg·m²] (0: none).
        arms: The arms' counter-swing, or None.
        wrist_frames: Pinocchio frame ids of the (left, right) wrists (empty without arms).
        dt_s: Control step in [s].
    """

    def __init__(
        self,
        estimator: StateEstimator,
        joints: NDArray[np.int64],
        posture_rad: FloatArray,
        lower_rad: FloatArray,
        upper_rad: FloatArray,
        inertia_kgm2: FloatArray,
        arms: ArmCounterSwing | None,
        wrist_frames: tuple[int, ...],
        dt_s: float,
    ) -> None:
        self._estimator = estimator
        self._joints = joints
        self._posture = posture_rad
        self._lower, self._upper = lower_rad, upper_rad
        self._inertia = inertia_kgm2
        self.arms = arms
        self._wrist_frames = wrist_frames
        self._dt_s = dt_s
        self._rate = np.zeros(len(posture_rad))
        self._acceleration = np.zeros(len(posture_rad))
        self._record: list[tuple[float, float, float, float, float]] = []

    def torques(
        self,
        t: float,
        state: MeasuredState,
        q: FloatArray,
        dq: FloatArray,
        legs: tuple[NDArray[np.int64], ...],
        kp_Nm_rad: FloatArray,
        kv_Nms_rad: FloatArray,
        swinging: bool,
    ) -> FloatArray:
        """The upper-body joints' torques (len(joints),) in [N·m], in their order.

        Args:
            t: Now in [s].
            state: The measured state.
            q: Joint positions (n,) in [rad].
            dq: Joint rates (n,) in [rad/s].
            legs: Joint indices of the (left, right) leg.
            kp_Nm_rad: Stiffness of every joint (n,) in [N·m/rad].
            kv_Nms_rad: Damping of every joint (n,) in [N·m·s/rad].
            swinging: Whether the arms counter-swing (the running has begun).
        """
        target = self._posture.copy()
        rate = np.zeros(len(target))
        if self.arms is not None and swinging:
            for arm in self.arms.targets(state, q, dq, legs):
                target[arm.joint], rate[arm.joint] = arm.angle_rad, arm.rate_rad_s
            self._record_arm_swing(t, state)
        clamped = np.clip(target, self._lower, self._upper)
        rate[clamped != target] = 0.0
        # θ̈_d by a filtered difference of θ̇_d (the measured foot motion is not smooth).
        raw = (rate - self._rate) / self._dt_s
        share = self._dt_s / (ARM_ACCELERATION_FILTER_S + self._dt_s)
        self._acceleration += share * (raw - self._acceleration)
        self._rate = rate
        j = self._joints
        return np.asarray(
            kp_Nm_rad[j] * (clamped[j] - q[j])
            + kv_Nms_rad[j] * (rate[j] - dq[j])
            + self._inertia[j] * self._acceleration[j]
            + state.gravity_torques_Nm[j],
            dtype=float,
        )

    def _record_arm_swing(self, t: float, state: MeasuredState) -> None:
        """Foot and wrist x relative to the waist, both sides, for the realised k_arm."""
        base_x = float(state.base_position_in_world[0])
        wrists = [
            self._estimator.frame_position_in_world(frame)[0] - base_x
            for frame in self._wrist_frames
        ]
        feet = state.sole_position_in_world[:, 0] - base_x
        self._record.append((t, feet[0], wrists[0], feet[1], wrists[1]))

    def diagnostics(self, since_s: float = 0.0) -> dict[str, float]:
        """Eq. 24's gain as commanded and as realised from ``since_s`` [s] on.

        Realised: the least-squares slope of the measured wrist x on the measured
        foot x, both relative to the waist (eq. 24's definition), per side and
        their mean (dimensionless). Empty without eq. 24 arms or samples.
        """
        if self.arms is None or self.arms.mode is not ArmSwingMode.EQ24:
            return {}
        record = np.array([r for r in self._record if r[0] >= since_s])
        if record.shape[0] < 2:
            return {}
        slopes = [float(np.polyfit(record[:, c], record[:, c + 1], 1)[0]) for c in (1, 3)]
        return {
            "arm_swing_gain_commanded": self.arms.k_arm,
            "arm_swing_gain_realised": float(np.mean(slopes)),
            **{
                f"arm_swing_gain_realised_{side.value}": slope
                for side, slope in zip(SIDES, slopes, strict=True)
            },
        }


def build_upper_body(
    robot: RobotModel,
    estimator: StateEstimator,
    joints: NDArray[np.int64],
    limits: UpperBodyLimits,
    problem: RunningProblem,
    options: StabilisedOptions,
    hip_gain: float,
    fixed_gain_joints: frozenset[str],
    dt_s: float,
    kp_Nm_rad: FloatArray,
    kv_Nms_rad: FloatArray,
) -> UpperBody:
    """The upper body of a run; the arm joints' gains in ``kp``/``kv`` set from inertia.

    Arm joints not in ``fixed_gain_joints`` (the user's ``sim.gains``) get the gains
    of :func:`.arm_gains.arm_gains` at ω_n = ARM_BANDWIDTH_PER_STRIDE × the stride
    angular frequency, for the inertia the simulator has (``options.armature_scale``
    of the rotors); ``kp_Nm_rad`` and ``kv_Nms_rad`` (n,) are changed in place.

    Raises:
        SimulationError: A derived gain diverges at dt.
    """
    names = estimator.joint_names
    posture = limits.posture_rad[estimator.to_model.argsort()]  # the robot's joint order
    inertia = np.zeros(len(names))
    arm_specs = robot.description.arms
    if arm_specs is not None:
        arm_joints = [n for arm in arm_specs for n in arm.joint_names if n in names]
        inertias = arm_inertias_kgm2(robot, posture, arm_joints, options.armature_scale)
        omega = ARM_BANDWIDTH_PER_STRIDE * stride_angular_frequency_rad_s(
            problem.support_time_s, problem.flight_time_s
        )
        for name, gain in arm_gains(inertias, omega, dt_s).items():
            i = names.index(name)
            inertia[i] = inertias[name]
            if name not in fixed_gain_joints:
                kp_Nm_rad[i], kv_Nms_rad[i] = gain.kp_Nm_rad, gain.kv_Nms_rad
    arms = None
    if arm_specs is not None and options.arm_swing is not ArmSwingMode.OFF:
        to_array = {int(m): i for i, m in enumerate(estimator.to_model)}
        swings = [ArmSwing.from_robot(robot, side.value, posture) for side in SIDES]
        arms = ArmCounterSwing(
            options.arm_swing,
            tuple(to_array[arm.joint_index] for arm in swings),
            tuple(ArmSwingTable.from_arm(arm) for arm in swings),
            problem.arm_swing_gain,
            hip_gain,
        )
    wrists = tuple(robot.frame_id(robot.wrist_frame(side.value)) for side in SIDES)
    return UpperBody(
        estimator,
        joints,
        limits.posture_rad,
        limits.lower_rad,
        limits.upper_rad,
        inertia,
        arms,
        wrists if arms is not None else (),
        dt_s,
    )
