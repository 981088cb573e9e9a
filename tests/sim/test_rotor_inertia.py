from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from runpattern.errors import SimulationError
from runpattern.sim.backend import RobotLoadSpec, SimSettings
from runpattern.sim.controllers.base import Controller, JointReferences
from runpattern.sim.controllers.gains import PDGain
from runpattern.sim.controllers.paper import PaperPDController
from runpattern.sim.fake_backend import FakeBackend
from runpattern.sim.loop import InitialState, LoopOptions, simulate
from runpattern.sim.pybullet_backend import PybulletBackend
from runpattern.sim.rotor_inertia import (
    GearedRotor,
    check_rotor_joints,
    geared_rotors,
    reflected_inertia_kg_m2,
    rotor_urdf,
)

GEAR_RATIO = 100.0
ROTOR_KG_M2 = 2e-5
REFLECTED_KG_M2 = GEAR_RATIO**2 * ROTOR_KG_M2  # 0.2 kg·m², about twice the link's
TORQUE_NM = 1.5


def test_reflected_inertia_is_ratio_squared_times_rotor():
    rotors = geared_rotors(["a", "b", "c"], {"a": 100.0, "b": 160.0}, {"a": 2e-5, "b": 1.35e-5})
    assert [r.joint_name for r in rotors] == ["a", "b"]
    np.testing.assert_allclose(
        reflected_inertia_kg_m2(["a", "b", "c"], rotors), [0.2, 0.3456, 0.0], rtol=1e-12
    )


def test_gear_without_rotor_inertia_is_refused():
    with pytest.raises(SimulationError, match="'a'"):
        geared_rotors(["a"], {"a": 100.0}, {})
    with pytest.raises(SimulationError, match="gear ratio"):
        GearedRotor("a", -1.0, 1e-5)


def test_rotor_body_is_a_disk_on_one_z_axis_joint():
    root = ET.fromstring(rotor_urdf(GearedRotor("hinge", GEAR_RATIO, ROTOR_KG_M2)))
    (joint,) = root.findall("joint")
    assert joint.get("type") == "continuous"
    assert joint.find("axis").get("xyz") == "0 0 1"
    inertia = root.find(f"link[@name='{joint.find('child').get('link')}']/inertial/inertia")
    # Thin disk: I_rotor about the axis (z), half of it across.
    assert float(inertia.get("izz")) == pytest.approx(ROTOR_KG_M2)
    assert float(inertia.get("ixx")) == pytest.approx(ROTOR_KG_M2 / 2)
    assert root.find(".//collision") is None and root.find(".//visual") is None


def test_rotor_on_a_missing_or_fixed_joint_is_refused(pendulum_path: Path):
    text = pendulum_path.read_text()
    with pytest.raises(SimulationError, match="hinge"):
        check_rotor_joints(text, [GearedRotor("hing", 10.0, 1e-5)])
    with pytest.raises(SimulationError, match="'fixed'"):
        check_rotor_joints(
            text.replace('type="revolute"', 'type="fixed"'), [GearedRotor("hinge", 10.0, 1e-5)]
        )


def _accelerations(pendulum_path: Path, rotors: tuple[GearedRotor, ...], n_steps: int):
    """Angular acceleration per step under a constant torque, base fixed, no gravity."""
    backend = PybulletBackend(SimSettings(gravity_m_s2=0.0))
    try:
        spec = RobotLoadSpec(
            pendulum_path, ("hinge",), "arm", "arm", fixed_base=True, rotors=rotors
        )
        backend.load_robot(spec)
        backend.reset((0, 0, 1), (0, 0, 0, 1), np.array([0.3]))
        dq_prev = 0.0
        accelerations = []
        for _ in range(n_steps):
            backend.apply_torques(np.array([TORQUE_NM]))
            backend.step()
            dq = backend.joint_states()[1][0]
            accelerations.append((dq - dq_prev) / backend.dt_s)
            dq_prev = dq
        mass = backend.robot_mass_kg
    finally:
        backend.close()
    return np.array(accelerations), mass


def test_constant_torque_sees_link_plus_reflected_inertia(pendulum_path, pendulum_inertia_kg_m2):
    rotor = GearedRotor("hinge", GEAR_RATIO, ROTOR_KG_M2)
    measured, mass = _accelerations(pendulum_path, (rotor,), 200)
    expected = TORQUE_NM / (pendulum_inertia_kg_m2 + REFLECTED_KG_M2)
    # Every step within 1 % of τ / (I_link + N² I_rotor) (in fact to 1e-9).
    np.testing.assert_allclose(measured, expected, rtol=0.01)
    np.testing.assert_allclose(measured, expected, rtol=1e-9)
    _, mass_without = _accelerations(pendulum_path, (), 1)
    assert mass == mass_without  # the rotor's stand-in mass is left out of the robot's


def test_without_rotor_only_link_inertia(pendulum_path, pendulum_inertia_kg_m2):
    measured, _ = _accelerations(pendulum_path, (), 50)
    np.testing.assert_allclose(measured, TORQUE_NM / pendulum_inertia_kg_m2, rtol=0.01)


def test_rotor_behind_an_x_axis_joint(tmp_path, pendulum_path, pendulum_inertia_kg_m2):
    # The same pendulum turned to swing about x (its box is symmetric in x and y):
    # the gear must follow the joint's own axis.
    path = tmp_path / "pendulum_x.urdf"
    path.write_text(
        pendulum_path.read_text().replace('<axis xyz="0 1 0"/>', '<axis xyz="1 0 0"/>')
        .replace('ixx="0.027"', f'ixx="{pendulum_inertia_kg_m2 - 2.0 * 0.2**2}"')
    )  # fmt: skip
    measured, _ = _accelerations(path, (GearedRotor("hinge", GEAR_RATIO, ROTOR_KG_M2),), 100)
    expected = TORQUE_NM / (pendulum_inertia_kg_m2 + REFLECTED_KG_M2)
    np.testing.assert_allclose(measured, expected, rtol=0.01)


class _ConstantTorque(Controller):
    name = "constant"

    def reset(self, references: JointReferences, dt_s: float) -> None:
        pass

    def torques(self, t, q, dq, base_state, contacts):
        return np.array([TORQUE_NM])


def _logged_torques(pendulum_path: Path, rotors: tuple[GearedRotor, ...]):
    backend = PybulletBackend(SimSettings(gravity_m_s2=0.0))
    try:
        backend.load_robot(
            RobotLoadSpec(pendulum_path, ("hinge",), "arm", "arm", fixed_base=True, rotors=rotors)
        )
        refs = JointReferences.constant(("hinge",), np.array([0.3]), (0, 0, 1), 0.2, 1e-3)
        log = simulate(backend, _ConstantTorque(), refs).log
    finally:
        backend.close()
    return log["tau_hinge"].to_numpy(), log["tau_gear_hinge"].to_numpy()


def test_gearbox_torque_is_the_motor_torque_less_the_rotor_share(
    pendulum_path, pendulum_inertia_kg_m2
):
    # Constant τ on link + rotor: q̈ = τ/(I_link + N²I_rotor), so the gearbox passes
    # τ_gear = τ − N²I_rotor·q̈ = τ·I_link/(I_link + N²I_rotor) to the link, every row
    # (the last one too), to 1e-6.
    tau, tau_gear = _logged_torques(pendulum_path, (GearedRotor("hinge", GEAR_RATIO, ROTOR_KG_M2),))
    np.testing.assert_array_equal(tau, TORQUE_NM)
    expected = TORQUE_NM * pendulum_inertia_kg_m2 / (pendulum_inertia_kg_m2 + REFLECTED_KG_M2)
    np.testing.assert_allclose(tau_gear, expected, rtol=1e-6)
    # Without a rotor the gearbox carries the motor torque.
    tau, tau_gear = _logged_torques(pendulum_path, ())
    np.testing.assert_array_equal(tau_gear, tau)


def test_gearbox_torque_on_the_fake_rotor_every_logged_row():
    # Fake joint of 0.5 kg·m², 0.3 of it reflected rotor, under PD: τ_gear = τ·0.2/0.5
    # on every row, whatever the logging rate (the acceleration is the step's).
    backend = FakeBackend(inertia_kgm2=0.5, reflected_inertia_kgm2=0.3)
    backend.load_robot(RobotLoadSpec(Path("fake.urdf"), ("j",), "l", "r"))
    refs = JointReferences.constant(("j",), np.array([0.4]), (0, 0, 1), 0.1, 1e-3)
    initial = InitialState((0, 0, 1), (0, 0, 0, 1), np.zeros(1), np.zeros(1))
    log = simulate(
        backend, PaperPDController({"j": PDGain(100.0, 2.0)}), refs, initial=initial,
        options=LoopOptions(record_every=3),
    ).log  # fmt: skip
    np.testing.assert_allclose(log["tau_gear_j"], log["tau_j"] * 0.2 / 0.5, rtol=1e-9, atol=1e-12)


# -- the whole robot: logged torques against pinocchio's inverse dynamics -------------

HRP1_YAML = Path(__file__).resolve().parents[2] / "robots" / "hrp1" / "robot.yaml"
#: Largest swing of a joint about the middle of its range [rad] (at most half the way
#: to its limits) and the frequencies [Hz] drawn for it.
SWING_RAD = 0.3
SWING_HZ = (1.0, 3.0)
SWING_STEPS = 300
#: Bound on the rms, per joint, of logged torque − RNEA(q, q̇, q̈) with the armature
#: N²·I_rotor, in [N·m]: the geared rotor bodies are that armature, so only the
#: gear constraints' convergence is left (measured: 1.2e-3 N·m worst joint; rotor
#: links inside the robot, the formulation before, gave 0.24 N·m by their order-N
#: coupling to the stator link).
ARMATURE_RMS_BOUND_NM = 0.01
#: Without the armature in the inverse dynamics, the smallest worst-joint rms in [N·m]:
#: the reflected inertia is a large part of the torque (measured: 23.7 N·m, a knee).
NO_ARMATURE_RMS_FLOOR_NM = 1.0


class _SwingEveryJoint(Controller):
    """PD towards a sinusoid on every joint (fixed base), with the built-in role gains."""

    name = "swing"

    def __init__(self, joint_names, q0, swing_rad, kp, kv) -> None:
        rng = np.random.default_rng(0)
        self.q0, self.swing, self.kp, self.kv = q0, swing_rad, kp, kv
        self.omega = 2 * np.pi * rng.uniform(*SWING_HZ, len(joint_names))
        self.phase = rng.uniform(0.0, 2 * np.pi, len(joint_names))

    def reset(self, references: JointReferences, dt_s: float) -> None:
        pass

    def reference(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        angle = self.omega * t + self.phase
        return self.q0 + self.swing * np.sin(angle), self.swing * self.omega * np.cos(angle)

    def torques(self, t, q, dq, base_state, contacts):
        q_ref, dq_ref = self.reference(t)
        return self.kp * (q_ref - q) + self.kv * (dq_ref - dq)


@pytest.fixture(scope="module")
def hrp1_swing_log():
    """HRP1 hung by its base, every joint swinging for 0.3 s, with its geared rotors."""
    import dataclasses

    from runpattern.robot.actuators import load_actuator_table
    from runpattern.robot.description import load_robot_description
    from runpattern.robot.model import RobotModel
    from runpattern.robot.roles import find_joint_roles
    from runpattern.sim.backend import robot_load_spec
    from runpattern.sim.controllers.gains import PDGain, gains_by_role
    from runpattern.sim.joint_roles import role_of_each_joint

    description = load_robot_description(HRP1_YAML)
    table = load_actuator_table(description.actuators_path, description.urdf_names.movable_joints)
    spec = dataclasses.replace(robot_load_spec(description, table), fixed_base=True)
    backend = PybulletBackend()
    try:
        backend.load_robot(spec)
        names = backend.joint_names
        lower, upper = backend.joint_position_limits
        q0 = (lower + upper) / 2.0
        swing = np.minimum(SWING_RAD, (upper - lower) / 4.0)
        # HRP1's own gains (robot.yaml gains:, by role) on every joint.
        roles = role_of_each_joint(find_joint_roles(RobotModel.load(HRP1_YAML)), names)
        table = {
            key: PDGain(g.kp_Nm_rad, g.kv_Nms_rad) for key, g in description.gain_overrides.items()
        }
        gains = gains_by_role(roles, table)
        kp = np.array([gains[name].kp_Nm_rad for name in names])
        kv = np.array([gains[name].kv_Nms_rad for name in names])
        refs = JointReferences.constant(names, q0, (0.0, 0.0, 2.0), SWING_STEPS * 1e-3, 1e-3)
        controller = _SwingEveryJoint(names, q0, swing, kp, kv)
        initial = InitialState((0.0, 0.0, 2.0), (0, 0, 0, 1), *controller.reference(0.0))
        log = simulate(backend, controller, refs, initial=initial).log
        dt = backend.dt_s
    finally:
        backend.close()
    return names, log, dt, len(spec.rotors)


def _inverse_dynamics_rms_Nm(names, log, dt, with_armature: bool) -> np.ndarray:
    """Per joint rms of (τ + τ_stop) − RNEA(q, q̇, q̈), q̈ from the next row's q̇, in [N·m]."""
    import pinocchio as pin

    from runpattern.robot.model import BASE_NV, RobotModel

    robot = RobotModel.load(HRP1_YAML)
    model = robot.model.copy()
    if not with_armature:
        model.armature[:] = 0.0
    data = model.createData()
    columns = np.array([robot.joint_index(name) for name in names])
    q = log[[f"q_{n}" for n in names]].to_numpy()
    dq = log[[f"dq_{n}" for n in names]].to_numpy()
    applied = log[[f"tau_{n}" for n in names]].to_numpy()
    applied = applied + log[[f"tau_stop_{n}" for n in names]].to_numpy()
    # The engine's semi-implicit step: q̇ₖ₊₁ = q̇ₖ + q̈ₖ·Δt exactly.
    ddq = np.diff(dq, axis=0) / dt
    configuration = robot.zero_configuration()
    v, a = np.zeros(model.nv), np.zeros(model.nv)  # the base is fixed: no base motion
    errors = []
    for k in range(len(ddq)):
        configuration[7 + columns] = q[k]
        v[BASE_NV + columns] = dq[k]
        a[BASE_NV + columns] = ddq[k]
        tau = pin.rnea(model, data, configuration, v, a)[BASE_NV + columns]
        errors.append(applied[k] - tau)
    return np.sqrt(np.mean(np.square(errors), axis=0))


def test_hrp1_torques_match_inverse_dynamics_with_the_armature(hrp1_swing_log):
    names, log, dt, n_rotors = hrp1_swing_log
    assert n_rotors == len(names) and len(log) == SWING_STEPS
    # A clean case: no joint on its stop (the stops are torques, but keep them out).
    assert not log[[f"tau_stop_{n}" for n in names]].to_numpy().any()
    rms = _inverse_dynamics_rms_Nm(names, log, dt, with_armature=True)
    assert rms.max() < ARMATURE_RMS_BOUND_NM, dict(zip(names, rms.round(4), strict=True))


def test_hrp1_torques_do_not_match_inverse_dynamics_without_it(hrp1_swing_log):
    names, log, dt, _ = hrp1_swing_log
    rms = _inverse_dynamics_rms_Nm(names, log, dt, with_armature=False)
    assert rms.max() > NO_ARMATURE_RMS_FLOOR_NM
