"""The simulate loop on the pure-numpy fake backend: what it records, when it stops."""

from pathlib import Path

import numpy as np
import pytest

from runpattern.sim.backend import RobotLoadSpec
from runpattern.sim.controllers.base import JointReferences
from runpattern.sim.controllers.gains import PDGain
from runpattern.sim.controllers.paper import PaperPDController
from runpattern.sim.fake_backend import FakeBackend, both_feet_down
from runpattern.sim.falls import FallDetector, FallReason
from runpattern.sim.loop import LoopOptions, simulate

JOINTS = ("l_knee", "r_knee")
DT_S = 1e-3
INERTIA_KGM2 = 0.5
GAINS = {"l_knee": PDGain(200.0, 5.0), "r_knee": PDGain(50.0, 2.0)}


def _backend(**kwargs) -> FakeBackend:
    backend = FakeBackend(dt_s=DT_S, inertia_kgm2=INERTIA_KGM2, **kwargs)
    backend.load_robot(RobotLoadSpec(Path("fake.urdf"), JOINTS, "l_sole", "r_sole"))
    return backend


def _step_references(duration_s: float) -> JointReferences:
    """Hold 0 rad, then from the second sample ask 0.3 rad (left) and −0.2 rad (right)."""
    refs = JointReferences.constant(JOINTS, np.zeros(2), (0.0, 0.0, 0.8), duration_s, DT_S)
    q_ref = refs.q_ref_rad.copy()
    q_ref[1:] = [0.3, -0.2]
    return JointReferences(
        refs.time_s, JOINTS, q_ref, refs.dq_ref_rad_s, refs.base_position_ref_in_world,
        refs.base_velocity_ref_in_world, refs.phase,
    )  # fmt: skip


def test_the_log_is_the_pd_law_on_the_rotor_dynamics() -> None:
    backend = _backend()
    refs = _step_references(0.2)
    result = simulate(backend, PaperPDController(GAINS), refs)
    log = result.log
    q = log[[f"q_{j}" for j in JOINTS]].to_numpy()
    dq = log[[f"dq_{j}" for j in JOINTS]].to_numpy()
    tau = log[[f"tau_{j}" for j in JOINTS]].to_numpy()
    kp = np.array([GAINS[j].kp_Nm_rad for j in JOINTS])
    kv = np.array([GAINS[j].kv_Nms_rad for j in JOINTS])
    n = len(log)
    assert n == round(0.2 / DT_S)  # one row per step
    # Row k: the state at t_k and the torque eq. 23 gives for it, held over the step.
    np.testing.assert_allclose(tau, kp * (refs.q_ref_rad[:n] - q) - kv * dq, rtol=0, atol=1e-12)
    np.testing.assert_allclose(tau, np.array(backend.torques_Nm), rtol=0, atol=0)
    # The rotor integrates that torque: q̇ₖ₊₁ = q̇ₖ + τₖ/I·dt, qₖ₊₁ = qₖ + q̇ₖ₊₁·dt.
    np.testing.assert_allclose(dq[1:], dq[:-1] + tau[:-1] / INERTIA_KGM2 * DT_S, atol=1e-12)
    np.testing.assert_allclose(q[1:], q[:-1] + dq[1:] * DT_S, atol=1e-12)
    # Against the continuous damped oscillator I·q̈ = kp(0.3 − q) − kv·q̇ stepped at t = dt
    # (ω = √(kp/I) = 20 rad/s, ζ = kv/(2√(kp·I)) = 0.25): the first-order integrator's
    # error stays below ω·dt × the 0.3 rad step = 6 mrad.
    kp0, kv0 = GAINS["l_knee"].kp_Nm_rad, GAINS["l_knee"].kv_Nms_rad
    omega = np.sqrt(kp0 / INERTIA_KGM2)
    zeta = kv0 / (2.0 * np.sqrt(kp0 * INERTIA_KGM2))
    omega_d = omega * np.sqrt(1.0 - zeta**2)
    s = np.clip(log["t"].to_numpy() - DT_S, 0.0, None)
    decay = np.exp(-zeta * omega * s)
    exact = 0.3 * (
        1.0 - decay * (np.cos(omega_d * s) + zeta / np.sqrt(1 - zeta**2) * np.sin(omega_d * s))
    )
    np.testing.assert_allclose(q[:, 0], exact, rtol=0, atol=omega * DT_S * 0.3)
    assert result.fall is None and result.info.sim_steps == n


def test_rows_at_the_log_rate_and_the_power_column() -> None:
    result = simulate(
        _backend(), PaperPDController(GAINS), _step_references(0.1),
        options=LoopOptions(record_every=4),
    )  # fmt: skip
    log = result.log
    np.testing.assert_allclose(np.diff(log["t"].to_numpy()), 4 * DT_S, rtol=1e-9)
    np.testing.assert_allclose(log["power_l_knee"], log["tau_l_knee"] * log["dq_l_knee"])
    assert log["contact_left"].all() and log["contact_right"].all()


def test_a_non_foot_contact_ends_the_run_and_its_row_is_logged() -> None:
    backend = _backend(non_foot_contact_s=0.05)
    result = simulate(
        backend, PaperPDController(GAINS), _step_references(0.2),
        options=LoopOptions(record_every=7),
    )  # fmt: skip
    fall = result.fall
    assert fall is not None and fall.reason is FallReason.NON_FOOT_CONTACT
    assert fall.time_s == pytest.approx(0.05, abs=1e-12)
    assert "trunk" in fall.detail
    # The fall's own row is logged whatever the rate, and it is the last one.
    assert result.log["t"].iloc[-1] == pytest.approx(0.05, abs=1e-12)
    assert result.summary.fell


def test_a_trunk_tilt_past_the_limit_is_a_fall_unless_the_run_goes_on() -> None:
    def roll(t_s: float) -> float:
        return 2.0 * t_s  # [rad/s]: past 0.1 rad at 0.05 s

    detector = FallDetector(max_tilt_rad=0.1)
    result = simulate(
        _backend(base_roll_rad=roll), PaperPDController(GAINS), _step_references(0.1),
        fall_detector=detector,
    )  # fmt: skip
    assert result.fall is not None and result.fall.reason is FallReason.TRUNK_TILT
    assert result.fall.time_s == pytest.approx(0.051, abs=1e-12)  # first step with roll > 0.1
    kept = simulate(
        _backend(base_roll_rad=roll), PaperPDController(GAINS), _step_references(0.1),
        fall_detector=detector, options=LoopOptions(stop_on_fall=False),
    )  # fmt: skip
    assert kept.fall is not None and len(kept.log) == round(0.1 / DT_S)


def test_scripted_contacts_carry_the_friction_force_and_the_ankle_height() -> None:
    # What the walking stabiliser's CoP bound reads: 98.1 N on each foot of a 20 kg robot,
    # a 5 N backward friction force and the ankle 0.08 m above the ground, as scripted.
    backend = FakeBackend(mass_kg=20.0, contacts=both_feet_down(196.2, (-5.0, 0.0), 0.08))
    contacts = backend.foot_contacts()
    for reading in (contacts.left, contacts.right):
        assert reading.in_contact
        assert reading.normal_force_N == pytest.approx(98.1, abs=1e-12)  # N
        assert reading.horizontal_force_in_world_N == (-5.0, 0.0)  # N
        assert reading.ankle_height_m == 0.08  # m
    # The default script: no friction, the ankle height unknown (0).
    default = FakeBackend(mass_kg=20.0).foot_contacts().left
    assert default.horizontal_force_in_world_N == (0.0, 0.0) and default.ankle_height_m == 0.0
