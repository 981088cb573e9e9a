"""Steps per wall second: the simulate loop against bare pybullet stepping, same world.

HRP1 (robots/hrp1) first settles standing on the plane under the paper's PD
for 0.5 s. From that settled state both runs then hold the same constant
joint torques (the settled PD torques) for the same number of steps:

* bare:  ``setJointMotorControlArray(TORQUE_CONTROL)`` + ``stepSimulation()``
  (pybullet clears torques after every step, so the bare loop must set them);
* loop:  :func:`runpattern.sim.loop.simulate` with a constant-torque controller
  (batch reads, contacts, fall check, log row every step).

Both are run with and without the explicit geared rotors (rotor inertia). The
contact-point count at the end shows the contact state was the same. Run:
``.venv/bin/python benchmarks/bench_sim.py``.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pybullet as p

from runpattern.robot.actuators import load_actuator_table
from runpattern.robot.description import load_robot_description
from runpattern.sim.backend import robot_load_spec
from runpattern.sim.controllers.base import Controller, JointReferences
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

ROBOT_YAML = Path(__file__).resolve().parents[1] / "robots" / "hrp1" / "robot.yaml"
SETTLE_S = 0.5
N_STEPS = 500  # 0.5 s: under constant torques the robot stays upright about 1 s
REPEATS = 5
KNEE_BEND_RAD = 0.6


class ConstantTorque(Controller):
    """Returns the same torques every step."""

    name = "constant"

    def __init__(self, torque_Nm: np.ndarray) -> None:
        self.torque_Nm = torque_Nm

    def reset(self, references: JointReferences, dt_s: float) -> None:
        pass

    def torques(self, t, q, dq, base_state, contacts):
        return self.torque_Nm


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
    return capture_state(backend), tau


def capture_state(backend: PybulletBackend) -> InitialState:
    base = backend.base_state()
    q, dq = backend.joint_states()
    return InitialState(
        tuple(base.position_in_world),
        tuple(base.orientation_xyzw),
        q,
        dq,
        tuple(base.linear_velocity_in_world),
        tuple(base.angular_velocity_in_world),
    )


def reset_to(backend: PybulletBackend, state: InitialState) -> None:
    backend.reset(
        state.base_position_in_world,
        state.base_orientation_xyzw,
        state.q_rad,
        state.dq_rad_s,
        state.base_linear_velocity_in_world,
        state.base_angular_velocity_in_world,
    )


def n_contacts(backend: PybulletBackend) -> int:
    return len(p.getContactPoints(bodyA=backend.body_id, physicsClientId=backend.client_id))


def bare_steps_per_s(backend: PybulletBackend, state: InitialState, tau: np.ndarray) -> float:
    reset_to(backend, state)
    cid, body = backend.client_id, backend.body_id
    joints, forces = list(backend.joint_indices), tau.tolist()
    start = time.perf_counter()
    for _ in range(N_STEPS):
        p.setJointMotorControlArray(
            body, joints, p.TORQUE_CONTROL, forces=forces, physicsClientId=cid
        )
        p.stepSimulation(physicsClientId=cid)
    return N_STEPS / (time.perf_counter() - start)


def loop_steps_per_s(backend: PybulletBackend, state: InitialState, tau: np.ndarray) -> float:
    joints = backend.joint_names
    duration = N_STEPS * backend.dt_s
    refs = JointReferences.constant(
        joints, state.q_rad, state.base_position_in_world, duration, backend.dt_s
    )
    start = time.perf_counter()
    result = simulate(backend, ConstantTorque(tau), refs, initial=state)
    wall = time.perf_counter() - start
    if result.info.sim_steps != N_STEPS:
        raise SystemExit(f"loop stopped early: {result.fall}")
    return N_STEPS / wall


def main() -> None:
    print(f"HRP1 standing on the plane, constant settled torques, {N_STEPS} steps of 1 ms")
    state, tau = settle(make_backend(with_rotors=True))
    for with_rotors in (True, False):
        backend = make_backend(with_rotors)
        bare_runs, loop_runs = [], []
        for _ in range(REPEATS):  # interleaved, so drifts in machine load hit both
            bare_runs.append(bare_steps_per_s(backend, state, tau))
            contacts_bare = n_contacts(backend)
            loop_runs.append(loop_steps_per_s(backend, state, tau))
            contacts_loop = n_contacts(backend)
        bare, loop = float(np.median(bare_runs)), float(np.median(loop_runs))
        label = "with rotors   " if with_rotors else "without rotors"
        print(
            f"{label}: bare {bare:8.0f} steps/s, loop {loop:8.0f} steps/s, "
            f"loop/bare = {loop / bare:.2f} (median of {REPEATS}; contact points at end: "
            f"{contacts_bare} bare / {contacts_loop} loop)"
        )
        backend.close()


if __name__ == "__main__":
    main()
