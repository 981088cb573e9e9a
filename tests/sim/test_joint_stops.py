"""Joint stops: pybullet enforces no URDF limit, the loop's stop torque is known and logged."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runpattern.errors import SimulationError
from runpattern.robot.model import RobotModel, import_pinocchio
from runpattern.sim.backend import Backend, RobotLoadSpec, SimSettings, robot_load_spec
from runpattern.sim.controllers.base import Controller, JointReferences
from runpattern.sim.fake_backend import FakeBackend
from runpattern.sim.joint_stops import (
    STOP_DAMPING_RATIO,
    STOP_FREQUENCY_TIMES_STEP,
    JointStops,
    urdf_joint_limits,
    urdf_without_limits,
)
from runpattern.sim.loop import simulate
from runpattern.sim.pybullet_backend import PybulletBackend
from runpattern.sim.rotor_inertia import GearedRotor

ROOT = Path(__file__).resolve().parents[2]
LIMIT_RAD = 0.5  # the test pendulum's URDF limit, ±
PUSH_NM = 50.0  # constant torque driving the pendulum into its upper stop
DT_S = 1e-3


class ConstantTorque(Controller):
    """The same torque on every joint at every step."""

    name = "constant"

    def __init__(self, torque_Nm: float) -> None:
        self.torque_Nm = torque_Nm

    def reset(self, references: JointReferences, dt_s: float) -> None:
        self.n = len(references.joint_names)

    def torques(self, t, q, dq, base_state, contacts):
        return np.full(self.n, self.torque_Nm)


@pytest.fixture
def limited_pendulum(tmp_path: Path, pendulum_path: Path) -> Path:
    path = tmp_path / "limited.urdf"
    path.write_text(
        pendulum_path.read_text().replace(
            'lower="-3" upper="3"', f'lower="-{LIMIT_RAD}" upper="{LIMIT_RAD}"'
        )
    )
    return path


def _pendulum(path: Path, rotors: tuple[GearedRotor, ...] = ()) -> PybulletBackend:
    backend = PybulletBackend(SimSettings(dt_s=DT_S, gravity_m_s2=0.0))
    backend.load_robot(
        RobotLoadSpec(path, ("hinge",), "arm", "arm", fixed_base=True, rotors=rotors)
    )
    return backend


def _push(backend: Backend, duration_s: float):
    refs = JointReferences.constant(("hinge",), np.zeros(1), (0.0, 0.0, 1.0), duration_s, DT_S)
    return simulate(backend, ConstantTorque(PUSH_NM), refs)


def test_limits_are_read_from_the_urdf_and_removed_for_the_loader(limited_pendulum: Path):
    text = limited_pendulum.read_text()
    lower, upper = urdf_joint_limits(text, ["hinge"])
    assert (lower[0], upper[0]) == (-LIMIT_RAD, LIMIT_RAD)
    unlimited = urdf_without_limits(text, ["hinge"])
    lower, upper = urdf_joint_limits(unlimited, ["hinge"])
    assert lower[0] > upper[0]  # what makes pybullet's importer skip the limit constraint
    assert 'effort="1000"' in unlimited and 'velocity="100"' in unlimited
    continuous = text.replace('type="revolute"', 'type="continuous"')
    assert urdf_joint_limits(continuous, ["hinge"]) == (
        pytest.approx([-np.inf]),
        pytest.approx([np.inf]),
    )
    with pytest.raises(SimulationError, match="hing'"):
        urdf_joint_limits(text, ["hing"])


def test_pybullet_enforces_no_limit_on_the_loaded_joint(limited_pendulum: Path):
    # Torque straight to the engine, no loop and so no stop: the joint runs through
    # its URDF limit. (pybullet on the original file holds it at 0.5 rad.)
    backend = _pendulum(limited_pendulum)
    try:
        lower, upper = backend.joint_position_limits
        assert (lower[0], upper[0]) == (-LIMIT_RAD, LIMIT_RAD)
        backend.reset((0, 0, 1), (0, 0, 0, 1), np.zeros(1))
        for _ in range(200):
            backend.apply_torques(np.array([PUSH_NM]))
            backend.step()
        q, _ = backend.joint_states()
        # 0.2 s at τ/I = 467 rad/s² from rest: 0.5·467·0.2² = 9.3 rad (to 1 %).
        expected = 0.5 * PUSH_NM / backend.joint_inertia_kg_m2()[0] * 0.2**2
        assert q[0] > LIMIT_RAD and q[0] == pytest.approx(expected, rel=0.01)
    finally:
        backend.close()


@pytest.mark.parametrize("with_rotor", [False, True])
def test_a_joint_pushed_onto_its_stop_logs_the_push_as_stop_torque(
    limited_pendulum: Path, with_rotor: bool
):
    rotors = (GearedRotor("hinge", 100.0, 2e-5),) if with_rotor else ()
    backend = _pendulum(limited_pendulum, rotors)
    try:
        inertia = backend.joint_inertia_kg_m2()[0]
        result = _push(backend, 0.4)
    finally:
        backend.close()
    log = result.log
    steady = log[log["t"] >= 0.3]
    # The motor torque is the controller's; the stop holds it: τ_stop = −τ within 1 %.
    np.testing.assert_array_equal(log["tau_hinge"], PUSH_NM)
    np.testing.assert_allclose(steady["tau_stop_hinge"], -PUSH_NM, rtol=0.01)
    # Resting on the spring k = (w/Δt)²·I: penetration τ/k (a few mrad), within 1 %.
    stiffness = (STOP_FREQUENCY_TIMES_STEP / DT_S) ** 2 * inertia
    np.testing.assert_allclose(steady["q_hinge"] - LIMIT_RAD, PUSH_NM / stiffness, rtol=0.01)
    assert (log["tau_stop_hinge"] <= 0.0).all()  # the upper stop only pushes down
    # Before reaching the limit, no stop torque.
    assert (log.loc[log["q_hinge"] <= LIMIT_RAD, "tau_stop_hinge"] == 0.0).all()


def test_stop_torque_is_a_one_sided_spring_damper():
    stops = JointStops(
        lower_rad=np.array([-1.0, -1.0, -1.0, -np.inf]),
        upper_rad=np.array([1.0, 1.0, 1.0, np.inf]),
        stiffness_Nm_rad=np.full(4, 1000.0),
        damping_Nms_rad=np.full(4, 10.0),
    )
    q = np.array([0.5, 1.01, -1.02, 50.0])
    dq = np.array([3.0, 2.0, 1.0, 1.0])
    # Inside: 0. Above, moving in: −(1000·0.01 + 10·2) = −30. Below, moving out at
    # 1 rad/s: 1000·0.02 − 10·1 = 10. No limit: 0.
    np.testing.assert_allclose(stops.torques(q, dq), [0.0, -30.0, 10.0, 0.0], atol=1e-9)
    # Leaving the stop fast, the damper would pull: the stop gives 0 instead.
    assert stops.torques(np.array([1.001, 0.0, 0.0, 0.0]), np.array([-5.0, 0, 0, 0]))[0] == 0.0


def test_stops_from_inertia_meet_the_discrete_damping_bound():
    inertia = np.array([1e-3, 0.15, 1.6])  # kg·m²: a finger, an ankle, a hip roll
    stops = JointStops.from_inertia(-np.ones(3), np.ones(3), inertia, DT_S)
    omega = STOP_FREQUENCY_TIMES_STEP / DT_S
    np.testing.assert_allclose(stops.stiffness_Nm_rad, omega**2 * inertia, rtol=1e-12)
    np.testing.assert_allclose(
        stops.damping_Nms_rad, 2 * STOP_DAMPING_RATIO * omega * inertia, rtol=1e-12
    )
    assert np.all(stops.damping_Nms_rad * DT_S < 2.0 * inertia)
    with pytest.raises(SimulationError, match="positive inertias"):
        JointStops.from_inertia(-np.ones(1), np.ones(1), np.zeros(1), DT_S)


def _thrown_at_stop(inertia_kgm2: float, speed_rad_s: float):
    """Fake rotor from 0 rad at speed_rad_s towards a stop at 0.2 rad, no controller torque.

    The run lasts until 50 ms after the joint would reach the stop.
    """
    backend = FakeBackend(dt_s=DT_S, inertia_kgm2=inertia_kgm2, limits_rad=(-10.0, 0.2))
    backend.load_robot(RobotLoadSpec(Path("fake.urdf"), ("j",), "l", "r"))
    duration_s = 0.2 / speed_rad_s + 0.05
    refs = JointReferences.constant(("j",), np.zeros(1), (0.0, 0.0, 1.0), duration_s, DT_S)
    refs = JointReferences(
        refs.time_s, refs.joint_names, refs.q_ref_rad, np.full_like(refs.dq_ref_rad_s, speed_rad_s),
        refs.base_position_ref_in_world, refs.base_velocity_ref_in_world, refs.phase,
    )  # fmt: skip
    return simulate(backend, ConstantTorque(0.0), refs).log


@pytest.mark.parametrize("speed_rad_s", [3.0, 20.0])
def test_a_joint_thrown_at_its_stop_is_caught_and_released_slowly(speed_rad_s: float):
    light, heavy = _thrown_at_stop(1e-3, speed_rad_s), _thrown_at_stop(1.0, speed_rad_s)
    # Sized on each joint's inertia, the stop gives a finger and a leg the same motion.
    np.testing.assert_allclose(light["q_j"], heavy["q_j"], rtol=1e-9, atol=1e-12)
    q, dq = heavy["q_j"].to_numpy(), heavy["dq_j"].to_numpy()
    # Stable and dissipative: never faster than it came, and it leaves the stop at
    # most at w² = 0.25 of the impact speed (the restitution of a stop met within a
    # single step; e⁻² = 0.14 when the contact spans many steps); the stop only
    # pushes, so nothing pulls the joint back onto it.
    restitution = STOP_FREQUENCY_TIMES_STEP**2
    assert np.all(np.abs(dq) <= speed_rad_s + 1e-9)
    assert -restitution * speed_rad_s - 1e-9 <= dq[-1] < 0.0
    assert np.all(heavy["tau_stop_j"] <= 0.0)
    # A hard stop: the joint gets at most one step's travel past the limit.
    assert 0.0 < q.max() - 0.2 <= speed_rad_s * DT_S + 1e-12


def test_effective_joint_inertia_of_hrp1_matches_pinocchio():
    # pybullet's mass matrix reduced through the rotors' gears against pinocchio's
    # with the reflected inertia as armature: 1/(M⁻¹)ᵢᵢ, base free, within 1 %
    # (the rotors' order-N coupling to their parent link is in pybullet only).
    model = RobotModel.load(ROOT / "robots" / "hrp1" / "robot.yaml")
    backend = PybulletBackend()
    try:
        backend.load_robot(robot_load_spec(model.description, model.actuators, model.joint_names))
        # A pose away from zero, inside the limits: every joint bent by up to 0.4 rad.
        q = np.clip(
            0.4 * np.sin(np.arange(model.n_joints) + 1.0),
            model.lower_limits_rad,
            model.upper_limits_rad,
        )
        backend.reset((0, 0, 1), (0, 0, 0, 1), q)
        measured = backend.joint_inertia_kg_m2()
    finally:
        backend.close()
    pin = import_pinocchio()
    mass_matrix = pin.crba(
        model.model, model.data, model.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), q)
    )  # armature included
    mass_matrix = np.triu(mass_matrix) + np.triu(mass_matrix, 1).T
    expected = 1.0 / np.diag(np.linalg.inv(mass_matrix))[6:]
    np.testing.assert_allclose(measured, expected, rtol=0.01)
