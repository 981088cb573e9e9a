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
    geared_rotors,
    reflected_inertia_kg_m2,
    urdf_with_rotors,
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


def test_rotor_link_hangs_on_the_parent_with_the_joint_axis(pendulum_path: Path):
    text = urdf_with_rotors(
        pendulum_path.read_text(), [GearedRotor("hinge", GEAR_RATIO, ROTOR_KG_M2)], Path("/x")
    )
    root = ET.fromstring(text)
    joint = root.find("joint[@name='hinge__rotor']")
    assert joint is not None and joint.get("type") == "continuous"
    assert joint.find("parent").get("link") == "support"  # the stator side
    assert joint.find("axis").get("xyz") == "0.0 1.0 0.0"
    inertia = root.find("link[@name='hinge__rotor_link']/inertial/inertia")
    # Thin disk: I_rotor about the axis (y), half of it across.
    assert float(inertia.get("iyy")) == pytest.approx(ROTOR_KG_M2)
    assert float(inertia.get("ixx")) == pytest.approx(ROTOR_KG_M2 / 2)


def test_rotor_on_a_missing_joint_is_refused(pendulum_path: Path):
    with pytest.raises(SimulationError, match="hinge"):
        urdf_with_rotors(pendulum_path.read_text(), [GearedRotor("hing", 10.0, 1e-5)], Path("."))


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
