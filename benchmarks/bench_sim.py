"""What `runpattern simulate` costs against the physics engine's own stepping, in one process.

Two measurements, every number a ratio of times taken in this same process (the
machine's load cancels out of a ratio, not out of a time):

1. **The engine and the rotor model.** HRP1 (robots/hrp1) settles standing on
   the plane under the paper's PD for 0.5 s; from that state the bare engine
   (``setJointMotorControlArray`` + ``stepSimulation``, nothing else) steps it
   for ``ENGINE_STEPS`` steps: with the geared rotor bodies (the reflected
   inertia as the simulator models it), without rotors, and without rotors
   under pybullet's own position motors on every joint (one constraint row per
   joint: the engine's own price of a joint-space constraint per joint),
   interleaved ``REPEATS`` times, medians.
2. **The whole command.** ``runpattern simulate`` of the Table 1 run shortened
   to ``--set pattern.hold_steps=10`` (6.6 s of pattern), run in-process as a
   user runs it (spec, IK, simulation, summary, frames, the run folder written),
   with the time inside ``stepSimulation``, inside the controller, rendering the
   frames and computing the leg lengths clocked as it runs; then the same number
   of plain steps of the same URDF under position motors. The log it wrote is
   then encoded again as Parquet and as CSV (sizes and times).

Run: ``.venv/bin/python benchmarks/bench_sim.py`` (``make bench``).
"""

from __future__ import annotations

import functools
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pybullet as p

import runpattern.sim.loop as loop_module
import runpattern.workflow as workflow
from runpattern.analysis import read_log
from runpattern.cli import main as cli_main
from runpattern.outputs import LogFormat, log_file
from runpattern.robot.actuators import load_actuator_table
from runpattern.robot.description import load_robot_description
from runpattern.sim.backend import robot_load_spec
from runpattern.sim.controllers.base import JointReferences
from runpattern.sim.controllers.gains import PDGain, gains_by_role
from runpattern.sim.controllers.paper import PaperPDController
from runpattern.sim.loop import InitialState, simulate
from runpattern.sim.pybullet_backend import PybulletBackend

#: HRP1's hand gains by role (robots/hrp1/robot.yaml), for the test biped's joints.
HAND_GAINS = {
    "hip_yaw": PDGain(5e3, 10.0),
    "hip_roll": PDGain(1e4, 100.0),
    "hip_pitch": PDGain(1e4, 100.0),
    "knee": PDGain(1e4, 100.0),
    "ankle": PDGain(2e3, 4.0),
}

ROOT = Path(__file__).resolve().parents[1]
ROBOT_YAML = ROOT / "robots" / "hrp1" / "robot.yaml"
RUN_SPEC = ROOT / "configs" / "hrp1_run.yaml"
SHORTENED = ("--set", "pattern.hold_steps=10")
SETTLE_S = 0.5
ENGINE_STEPS = 500  # 0.5 s: under constant torques the robot stays upright about 1 s
REPEATS = 5
KNEE_BEND_RAD = 0.6
#: Force bound of pybullet's position motors in the comparison [N·m] (HRP1's largest rating).
POSITION_MOTOR_FORCE_NM = 320.0
#: Targets of issue 12: the command at most this many times its own stepSimulation time,
#: or at most this many times plain position-motor stepping of the same URDF.
TARGET_OVER_STEPPING = 1.5
TARGET_OVER_POSITION_MOTORS = 4.0


def make_backend(with_rotors: bool) -> PybulletBackend:
    description = load_robot_description(ROBOT_YAML)
    table = load_actuator_table(description.actuators_path, description.urdf_names.movable_joints)
    backend = PybulletBackend()
    backend.load_robot(robot_load_spec(description, table, with_rotors=with_rotors))
    return backend


def settle(backend: PybulletBackend) -> tuple[InitialState, np.ndarray]:
    """Stand under PD; return the settled state and the last PD torques."""
    joints = backend.joint_names
    q = np.zeros(len(joints))
    for side in "lr":
        q[joints.index(f"{side}_hip_pitch")] = -KNEE_BEND_RAD / 2
        q[joints.index(f"{side}_knee")] = KNEE_BEND_RAD
        q[joints.index(f"{side}_ankle_pitch")] = -KNEE_BEND_RAD / 2
    backend.reset((0.0, 0.0, 1.0), (0, 0, 0, 1), q)
    height = 1.0 - float(backend.link_position_in_world("l_sole")[2]) + 1e-3
    refs = JointReferences.constant(joints, q, (0.0, 0.0, height), SETTLE_S, backend.dt_s)
    result = simulate(
        backend, PaperPDController(gains_by_role({name: name for name in joints}, HAND_GAINS)), refs
    )
    if result.fall is not None:
        raise SystemExit(f"settling failed: {result.fall}")
    tau = result.log[[f"tau_{j}" for j in joints]].iloc[-1].to_numpy()
    base = backend.base_state()
    q, dq = backend.joint_states()
    state = InitialState(
        tuple(base.position_in_world),
        tuple(base.orientation_xyzw),
        q,
        dq,
        tuple(base.linear_velocity_in_world),
        tuple(base.angular_velocity_in_world),
    )
    return state, tau


def reset_to(backend: PybulletBackend, state: InitialState) -> None:
    backend.reset(
        state.base_position_in_world,
        state.base_orientation_xyzw,
        state.q_rad,
        state.dq_rad_s,
        state.base_linear_velocity_in_world,
        state.base_angular_velocity_in_world,
    )


def bare_steps_s(
    backend: PybulletBackend,
    state: InitialState,
    tau: np.ndarray,
    n_steps: int,
    position_motors: bool = False,
) -> float:
    """Wall time [s] of n_steps bare engine steps from a state: torques, or position motors."""
    reset_to(backend, state)
    cid, body = backend.client_id, backend.body_id
    joints = list(backend.joint_indices)
    if position_motors:
        # Motors hold the settled angles; pybullet keeps them from step to step.
        p.setJointMotorControlArray(
            body,
            joints,
            p.POSITION_CONTROL,
            targetPositions=state.q_rad.tolist(),
            forces=[POSITION_MOTOR_FORCE_NM] * len(joints),
            physicsClientId=cid,
        )
        start = time.perf_counter()
        for _ in range(n_steps):
            p.stepSimulation(physicsClientId=cid)
        return time.perf_counter() - start
    forces = tau.tolist()
    start = time.perf_counter()
    for _ in range(n_steps):
        # pybullet clears torques after every step: the bare loop must set them.
        p.setJointMotorControlArray(
            body, joints, p.TORQUE_CONTROL, forces=forces, physicsClientId=cid
        )
        p.stepSimulation(physicsClientId=cid)
    return time.perf_counter() - start


def engine_comparison() -> tuple[InitialState, np.ndarray]:
    """Print bare steps/s with rotor bodies, without rotors, and with position motors."""
    print(f"1. the engine: HRP1 standing, {ENGINE_STEPS} bare steps of 1 ms, median of {REPEATS}")
    state, tau = settle(make_backend(with_rotors=True))
    cases: dict[str, tuple[PybulletBackend, bool]] = {
        "with geared rotor bodies": (make_backend(True), False),
        "without rotors": (make_backend(False), False),
        "without rotors, position motors": (make_backend(False), True),
    }
    times: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(REPEATS):  # interleaved, so drifts in machine load hit all of them
        for name, (backend, motors) in cases.items():
            times[name].append(bare_steps_s(backend, state, tau, ENGINE_STEPS, motors))
    rotors = statistics.median(times["with geared rotor bodies"])
    for name, (backend, _) in cases.items():
        median = statistics.median(times[name])
        print(
            f"   {name:32s} {ENGINE_STEPS / median:7.0f} steps/s   "
            f"rotor bodies / this = {rotors / median:4.2f}"
        )
        backend.close()
    return state, tau


class Clock:
    """Accumulated wall time of the calls of the functions it wraps."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}

    def wrap(self, name: str, function: Callable[..., Any]) -> Callable[..., Any]:
        self.seconds.setdefault(name, 0.0)

        @functools.wraps(function)
        def timed(*args: Any, **kwargs: Any) -> Any:
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                self.seconds[name] += time.perf_counter() - start

        return timed


def instrumented_simulate(out: Path) -> tuple[float, Clock, int]:
    """Run the shortened reproduction in-process; return its wall time, the clock, steps."""
    clock = Clock()
    original_step = PybulletBackend.step
    original_controller = workflow.build_plan_controller
    original_capture = loop_module.capture
    original_legs = workflow._with_leg_lengths

    def build_controller(*args: Any, **kwargs: Any) -> Any:
        controller = original_controller(*args, **kwargs)
        controller.torques = clock.wrap("controller", controller.torques)  # type: ignore[method-assign]
        return controller

    PybulletBackend.step = clock.wrap("stepSimulation", original_step)  # type: ignore[method-assign]
    workflow.build_plan_controller = build_controller
    loop_module.capture = clock.wrap("rendering frames", original_capture)
    workflow._with_leg_lengths = clock.wrap("leg lengths (after the loop)", original_legs)
    try:
        start = time.perf_counter()
        try:
            cli_main(["simulate", str(RUN_SPEC), *SHORTENED, "--out", str(out), "--quiet"])
        except SystemExit as exit_:
            if exit_.code not in (0, None):
                raise SystemExit(f"simulate exited {exit_.code}") from None
        wall_s = time.perf_counter() - start
    finally:
        PybulletBackend.step = original_step  # type: ignore[method-assign]
        workflow.build_plan_controller = original_controller
        loop_module.capture = original_capture
        workflow._with_leg_lengths = original_legs
    steps = len(read_log(out))
    return wall_s, clock, steps


def log_formats(log: pd.DataFrame) -> None:
    """Print size and encoding time of the log in both formats (median of 3)."""
    for log_format in LogFormat:
        times, size = [], 0
        for _ in range(3):
            start = time.perf_counter()
            size = len(log_file(log, log_format)[1])
            times.append(time.perf_counter() - start)
        print(
            f"   log.{log_format.value:8s} {size / 1e6:6.1f} MB, written in "
            f"{statistics.median(times):5.2f} s ({len(log)} rows x {log.shape[1]} columns)"
        )


def main() -> None:
    """Measure and print."""
    state, tau = engine_comparison()
    with tempfile.TemporaryDirectory(prefix="bench-sim-") as folder:
        out = Path(folder) / "run"
        wall_s, clock, steps = instrumented_simulate(out)
        backend = make_backend(with_rotors=False)
        plain_s = statistics.median(
            bare_steps_s(backend, state, tau, steps, position_motors=True) for _ in range(3)
        )
        backend.close()
        stepping_s = clock.seconds["stepSimulation"]
        print(
            f"2. runpattern simulate {RUN_SPEC.name} {' '.join(SHORTENED)} ({steps} steps), "
            "in-process:"
        )
        print(f"   whole command {wall_s:6.2f} s; of which")
        for name, seconds in clock.seconds.items():
            print(f"     {name:30s} {seconds:6.2f} s ({seconds / wall_s:5.1%})")
        rest = wall_s - sum(clock.seconds.values())
        print(f"     {'the rest (IK, loop, outputs)':30s} {rest:6.2f} s ({rest / wall_s:5.1%})")
        print(
            f"   command / its stepSimulation = {wall_s / stepping_s:4.2f} "
            f"(target <= {TARGET_OVER_STEPPING})"
        )
        print(
            f"   command / plain position-motor stepping of the same URDF, {steps} steps "
            f"({plain_s:.2f} s) = {wall_s / plain_s:4.2f} (target <= {TARGET_OVER_POSITION_MOTORS})"
        )
        log_formats(read_log(out))


if __name__ == "__main__":
    main()
