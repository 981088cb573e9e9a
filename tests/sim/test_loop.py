from __future__ import annotations

import numpy as np
import pytest

from runpattern.errors import SimulationError
from runpattern.sim.controllers.base import JointReferences
from runpattern.sim.controllers.gains import PDGain, gains_by_role
from runpattern.sim.controllers.paper import PaperPDController
from runpattern.sim.loop import LoopOptions, simulate
from runpattern.sim.recorder import log_columns
from runpattern.sim.snapshots import CameraSettings

#: HRP1's hand gains by role (robots/hrp1/robot.yaml), for the test biped's joints.
HAND_GAINS = {
    "hip_yaw": PDGain(5e3, 10.0),
    "hip_roll": PDGain(1e4, 100.0),
    "hip_pitch": PDGain(1e4, 100.0),
    "knee": PDGain(1e4, 100.0),
    "ankle": PDGain(2e3, 4.0),
}


def _standing_refs(backend, crouch, duration_s):
    q, height = crouch()
    return JointReferences.constant(
        backend.joint_names, q, (0.0, 0.0, height + 1e-3), duration_s, 1e-3
    )


def test_biped_stands_under_pd_with_rotor_inertia(make_biped, crouch):
    # The default HRP1 gains (kv = 100) on this light biped's joints need the
    # rotors' inertia to stay stable (kv·dt/I < 2): the rotors make it stand.
    backend = make_biped(rotors=True)
    refs = _standing_refs(backend, crouch, 1.0)
    calls = []
    options = LoopOptions(snapshot_times_s=(0.0, 0.5), camera=CameraSettings(32, 24))
    result = simulate(
        backend,
        PaperPDController(gains_by_role({name: name for name in backend.joint_names}, HAND_GAINS)),
        refs,
        options=options,
        progress=lambda t, total: calls.append((t, total)),
    )
    log = result.log
    assert result.fall is None
    assert len(log) == 1000  # one row per 1 ms step over 1 s
    assert list(log.columns) == log_columns(backend.joint_names)
    assert log["contact_left"].all() and log["contact_right"].all()
    # Standing still on both feet: the feet carry m·g within 2 % at the end.
    weight = backend.robot_mass_kg * backend.gravity_m_s2
    assert (log["fz_left"] + log["fz_right"]).iloc[-100:].mean() == pytest.approx(weight, rel=0.02)
    assert abs(log["base_pitch"]).max() < 0.05  # rad
    assert len(result.snapshots) == 2
    assert calls[0] == (0.0, 1.0) and len(calls) == 10
    assert result.summary.steps == 0 and not result.summary.fell


def test_same_gains_without_rotors_shake_the_light_biped_down(make_biped, crouch):
    backend = make_biped()
    refs = _standing_refs(backend, crouch, 1.0)
    result = simulate(
        backend,
        PaperPDController(gains_by_role({name: name for name in backend.joint_names}, HAND_GAINS)),
        refs,
    )
    assert result.fall is not None


def test_record_every_thins_the_log(make_biped, crouch):
    backend = make_biped(rotors=True)  # these gains need the rotors to stand (above)
    refs = _standing_refs(backend, crouch, 0.1)
    controller = PaperPDController(
        gains_by_role({name: name for name in backend.joint_names}, HAND_GAINS)
    )
    result = simulate(backend, controller, refs, options=LoopOptions(record_every=10))
    assert len(result.log) == 10
    np.testing.assert_allclose(result.log["t"], np.arange(10) * 0.01, atol=1e-12)


def test_unpowered_biped_falls_and_the_run_stops(make_biped, crouch):
    backend = make_biped()
    refs = _standing_refs(backend, crouch, 3.0)
    controller = PaperPDController(
        gains_by_role({name: name for name in backend.joint_names}, {"": _zero_gain()})
    )
    result = simulate(backend, controller, refs)
    assert result.fall is not None
    assert result.summary.fell
    assert result.log["t"].iloc[-1] == pytest.approx(result.fall.time_s)
    assert result.info.sim_steps < 3000


def test_run_goes_on_after_a_fall_when_asked(make_biped, crouch):
    backend = make_biped()
    refs = _standing_refs(backend, crouch, 1.0)
    controller = PaperPDController(
        gains_by_role({name: name for name in backend.joint_names}, {"": _zero_gain()})
    )
    options = LoopOptions(stop_on_fall=False, record_every=100)
    result = simulate(backend, controller, refs, options=options)
    assert result.fall is not None and result.info.sim_steps == 1000
    assert len(result.log) == 11  # 10 rows at the logging rate plus the fall's own row
    assert result.fall.time_s in set(result.log["t"])


def _zero_gain():
    return PDGain(0.0, 0.0)


def test_references_for_other_joints_are_refused(make_biped, crouch):
    backend = make_biped()
    refs = JointReferences.constant(("x",), np.zeros(1), (0, 0, 1), 0.1, 1e-3)
    with pytest.raises(SimulationError, match="joints"):
        simulate(backend, PaperPDController({}), refs)
