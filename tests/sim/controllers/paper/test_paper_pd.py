from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from runpattern.errors import SimulationError
from runpattern.sim.backend import ContactReading, FootContacts, SimSettings
from runpattern.sim.controllers.base import JointReferences
from runpattern.sim.controllers.gains import PDGain
from runpattern.sim.controllers.paper import PaperPDController
from runpattern.sim.loop import InitialState, simulate

NO_CONTACT = FootContacts(ContactReading(0.0, False), ContactReading(0.0, False))


def _references(q_ref, dq_ref, dt=1e-3):
    q_ref = np.asarray(q_ref, dtype=float)
    n = q_ref.shape[0]
    return JointReferences(
        time_s=np.arange(n) * dt,
        joint_names=("a", "b"),
        q_ref_rad=q_ref,
        dq_ref_rad_s=np.asarray(dq_ref, dtype=float),
        base_position_ref_in_world=np.zeros((n, 3)),
        base_velocity_ref_in_world=np.zeros((n, 3)),
        phase=np.zeros(n, dtype=np.int64),
    )


def test_torque_is_kp_error_plus_kv_rate_error():
    controller = PaperPDController({"a": PDGain(100.0, 2.0), "b": PDGain(50.0, 4.0)})
    refs = _references([[0.0, 0.0], [1.0, 2.0], [9.0, 9.0]], [[0, 0], [0.0, 1.0], [9, 9]])
    controller.reset(refs, 1e-3)
    tau = controller.torques(1e-3, np.array([0.5, 2.5]), np.array([1.0, 1.0]), None, NO_CONTACT)
    # Sample 1: a: 100·(1 − 0.5) + 2·(0 − 1) = 48; b: 50·(2 − 2.5) + 4·(1 − 1) = −25 (N·m).
    np.testing.assert_allclose(tau, [48.0, -25.0], rtol=1e-12)


def test_missing_gain_is_refused():
    controller = PaperPDController({"a": PDGain(1.0, 0.1)})
    with pytest.raises(SimulationError, match="'b'"):
        controller.reset(_references(np.zeros((2, 2)), np.zeros((2, 2))), 1e-3)


def test_pendulum_settles_where_pd_balances_gravity(make_pendulum, pendulum_inertia_kg_m2):
    # Step reference to 0.6 rad under gravity. kp = 50 N·m/rad, kv = 2 N·m·s/rad on
    # I = 0.107 kg·m²: ω = 21.6 rad/s, ζ = 0.43, settled well within 2 s. The rest
    # angle solves kp (0.6 − θ) = m g d sin θ (hand model: 2 kg, 0.2 m, g = 9.81).
    backend = make_pendulum(SimSettings(gravity_m_s2=9.81))
    refs = JointReferences.constant(("hinge",), np.array([0.6]), (0, 0, 1), 2.0, 1e-3)
    controller = PaperPDController({"hinge": PDGain(50.0, 2.0)})
    initial = InitialState((0, 0, 1), (0, 0, 0, 1), np.zeros(1), np.zeros(1))
    result = simulate(backend, controller, refs, initial=initial)
    mgd = 2.0 * 9.81 * 0.2
    rest = brentq(lambda th: 50.0 * (0.6 - th) - mgd * np.sin(th), 0.0, 0.6)
    assert result.log["q_hinge"].iloc[-1] == pytest.approx(rest, abs=1e-4)  # rad
    # The logged torque is the PD law on the logged state, row by row.
    log = result.log
    expected = 50.0 * (log["q_ref_hinge"] - log["q_hinge"]) + 2.0 * (
        log["dq_ref_hinge"] - log["dq_hinge"]
    )
    np.testing.assert_allclose(log["tau_hinge"], expected, rtol=1e-12, atol=1e-12)


def test_pendulum_tracks_a_sine_reference(make_pendulum):
    # Gravity off, q_ref = 0.3 sin(2t) with its rate fed forward: kp = 400, kv = 20
    # on I = 0.107 kg·m² (ω_n = 61 rad/s, ζ = 1.5). The error obeys
    # I ë + kv ė + kp e = I q̈_ref, so once the start transient has died its
    # amplitude is I·1.2 / |kp − 4 I + 2j kv| = 0.32 mrad; allow 0.4 mrad for the
    # 1 ms discretisation.
    backend = make_pendulum()
    dt = 1e-3
    t = np.arange(0.0, 2.0 + dt / 2, dt)
    refs = JointReferences(
        time_s=t,
        joint_names=("hinge",),
        q_ref_rad=(0.3 * np.sin(2 * t))[:, None],
        dq_ref_rad_s=(0.6 * np.cos(2 * t))[:, None],
        base_position_ref_in_world=np.tile([0.0, 0.0, 1.0], (t.size, 1)),  # hinge 1 m up
        base_velocity_ref_in_world=np.zeros((t.size, 3)),
        phase=np.zeros(t.size, dtype=np.int64),
    )
    controller = PaperPDController({"hinge": PDGain(400.0, 20.0)})
    log = simulate(backend, controller, refs).log
    late = log["t"] > 0.5
    error = (log["q_ref_hinge"] - log["q_hinge"])[late]
    assert np.max(np.abs(error)) < 4e-4
