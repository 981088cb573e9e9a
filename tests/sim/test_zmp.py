from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from runpattern.errors import SimulationError
from runpattern.sim.backend import ContactPoint
from runpattern.sim.controllers.base import JointReferences
from runpattern.sim.controllers.gains import PDGain, gains_by_role
from runpattern.sim.controllers.paper import PaperPDController
from runpattern.sim.loop import simulate
from runpattern.sim.recorder import log_columns
from runpattern.sim.zmp import (
    ZMP_COLUMNS,
    ZMP_EDGE_MARGIN_M,
    ZmpReference,
    centre_of_pressure,
    depth_inside_m,
    measure_zmp,
    support_polygon,
    zmp_summary,
)

#: HRP1's hand gains by role (robots/hrp1/robot.yaml), for the test biped's joints.
HAND_GAINS = {
    "hip_yaw": PDGain(5e3, 10.0),
    "hip_roll": PDGain(1e4, 100.0),
    "hip_pitch": PDGain(1e4, 100.0),
    "knee": PDGain(1e4, 100.0),
    "ankle": PDGain(2e3, 4.0),
}

# A 0.24 × 0.14 m sole centred at (0.3, -0.1): its four corners.
SOLE_CORNERS = [(0.42, -0.03), (0.18, -0.03), (0.18, -0.17), (0.42, -0.17)]


def _points(xy_force: list[tuple[float, float, float]]) -> tuple[ContactPoint, ...]:
    return tuple(ContactPoint(np.array([x, y, 0.0]), f) for x, y, f in xy_force)


def test_centre_of_pressure_is_the_force_weighted_mean():
    # Hand case: 300 N at (0, 0) and 100 N at (0.2, 0.1) → (0.05, 0.025) m.
    p = centre_of_pressure(_points([(0.0, 0.0, 300.0), (0.2, 0.1, 100.0)]))
    np.testing.assert_allclose(p, [0.05, 0.025], atol=1e-15)  # m, exact arithmetic


def test_centre_of_pressure_is_undefined_without_load():
    assert np.isnan(centre_of_pressure(_points([(0.0, 0.0, 0.5)]))).all()
    assert np.isnan(centre_of_pressure(())).all()


def test_support_polygon_is_the_ccw_hull_of_loaded_points():
    inner = [(0.3, -0.1, 50.0), (0.25, -0.12, 10.0)]
    unloaded = [(1.0, 1.0, 0.0)]  # touching with no force: not support
    points = _points([(x, y, 100.0) for x, y in SOLE_CORNERS] + inner + unloaded)
    hull = support_polygon(points)
    assert sorted(map(tuple, hull)) == sorted(SOLE_CORNERS)
    edges = np.roll(hull, -1, axis=0) - hull
    # Counter-clockwise: positive signed area (shoelace), 0.24 × 0.14 m².
    area = 0.5 * float(
        np.sum(hull[:, 0] * np.roll(hull[:, 1], -1) - np.roll(hull[:, 0], -1) * hull[:, 1])
    )
    assert area == pytest.approx(0.24 * 0.14, abs=1e-12)  # m²
    assert edges.shape == (4, 2)


def test_depth_inside_a_rectangle_by_hand():
    hull = support_polygon(_points([(x, y, 1.0) for x, y in SOLE_CORNERS]))
    # Centre: 0.07 m from the long sides; 0.02 m behind the toe edge; 0.05 m outside it.
    assert depth_inside_m(hull, np.array([0.3, -0.1])) == pytest.approx(0.07, abs=1e-12)
    assert depth_inside_m(hull, np.array([0.40, -0.1])) == pytest.approx(0.02, abs=1e-12)
    assert depth_inside_m(hull, np.array([0.47, -0.1])) == pytest.approx(-0.05, abs=1e-12)
    # Beyond a corner: minus the distance to the corner, 3-4-5 triangle.
    assert depth_inside_m(hull, np.array([0.45, 0.01])) == pytest.approx(-0.05, abs=1e-12)


def test_a_foot_on_its_edge_has_no_inside():
    # Only the toe edge loaded: the hull is a segment and the CoP lies on it.
    points = _points([(0.42, -0.03, 400.0), (0.42, -0.17, 400.0)])
    zmp = measure_zmp(points, ())
    np.testing.assert_allclose(zmp.zmp_in_world, [0.42, -0.1], atol=1e-15)
    assert zmp.margin_m == pytest.approx(0.0, abs=1e-15)
    assert not zmp.is_inside()


def test_two_flat_feet_make_one_polygon():
    left = _points(
        [(0.12, 0.17, 200.0), (-0.12, 0.17, 200.0), (-0.12, 0.03, 200.0), (0.12, 0.03, 200.0)]
    )
    right = _points(
        [(0.12, -0.03, 200.0), (-0.12, -0.03, 200.0), (-0.12, -0.17, 200.0), (0.12, -0.17, 200.0)]
    )
    zmp = measure_zmp(left, right)
    np.testing.assert_allclose(zmp.zmp_in_world, [0.0, 0.0], atol=1e-15)
    # Between the feet, 0.12 m from the front and back edges of the 0.24 × 0.34 m hull.
    assert zmp.margin_m == pytest.approx(0.12, abs=1e-12)
    assert zmp.is_inside()


def test_zmp_reference_on_grid_interpolates_and_holds():
    ref = ZmpReference(np.array([0.0, 0.01]), np.array([[0.0, 0.0], [0.1, -0.2]]))
    grid = ref.on_grid(0.005, 4)
    np.testing.assert_allclose(
        grid, [[0.0, 0.0], [0.05, -0.1], [0.1, -0.2], [0.1, -0.2]], atol=1e-15
    )
    with pytest.raises(SimulationError, match="zmp_in_world"):
        ZmpReference(np.zeros(3), np.zeros((2, 2)))


def _log(contact_left, contact_right, margin, zmp_x) -> pd.DataFrame:
    n = len(margin)
    return pd.DataFrame(
        {
            "contact_left": contact_left,
            "contact_right": contact_right,
            "zmp_x": zmp_x,
            "zmp_y": np.zeros(n),
            "zmp_x_ref": np.zeros(n),
            "zmp_y_ref": np.zeros(n),
            "zmp_margin": margin,
        }
    )


def test_zmp_summary_counts_single_support_rows_only():
    # Rows: double support (margin ignored), then 4 single-support rows of which one
    # is 1 mm inside (< 5 mm: outside) and one unloaded (NaN: outside).
    log = _log(
        [True, True, True, False, False],
        [True, False, False, True, True],
        [-1.0, 0.02, 0.001, 0.03, math.nan],
        [9.0, 0.03, 0.0, 0.04, math.nan],
    )
    summary = zmp_summary(log)
    assert summary["zmp_inside_fraction_single_support"] == pytest.approx(2 / 4, abs=1e-15)
    assert summary["zmp_min_margin_single_support_m"] == pytest.approx(0.001, abs=1e-15)
    # RMS of 0.03, 0, 0.04 m (the NaN row left out): sqrt(0.0025/3).
    assert summary["zmp_rms_error_single_support_m"] == pytest.approx(
        math.sqrt(0.0025 / 3), abs=1e-15
    )
    assert ZMP_EDGE_MARGIN_M == 0.005


def test_zmp_summary_of_a_log_without_zmp_is_undefined():
    summary = zmp_summary(pd.DataFrame({"contact_left": [True], "contact_right": [False]}))
    assert all(math.isnan(value) for value in summary.values())


def _whole_body_com_xy(backend) -> np.ndarray:
    p, body, client = backend._p, backend.body_id, backend.client_id
    masses, positions = [], []
    for link in range(-1, p.getNumJoints(body, physicsClientId=client)):
        mass = p.getDynamicsInfo(body, link, physicsClientId=client)[0]
        if link == -1:
            position = p.getBasePositionAndOrientation(body, physicsClientId=client)[0]
        else:
            position = p.getLinkState(body, link, physicsClientId=client)[0]
        masses.append(mass)
        positions.append(position)
    return np.average(np.array(positions)[:, :2], axis=0, weights=masses)


def test_standing_biped_zmp_is_under_its_centre_of_mass(make_biped, crouch):
    # Physics: ZMP = CoM projection − (z/g)·CoM acceleration for this near-still body;
    # it sways (the ZMP swings ±6 mm while the CoM moves < 0.5 mm), so the ZMP's mean
    # over a second, where the mean acceleration vanishes, is the CoM's projection.
    backend = make_biped(rotors=True)
    q, height = crouch()
    refs = JointReferences.constant(backend.joint_names, q, (0.0, 0.0, height + 1e-3), 2.0, 1e-3)
    planned = ZmpReference(np.array([0.0, 2.0]), np.array([[0.01, 0.0], [0.01, 0.0]]))
    controller = PaperPDController(
        gains_by_role({name: name for name in backend.joint_names}, HAND_GAINS)
    )
    result = simulate(backend, controller, refs, zmp_reference=planned)
    log = result.log
    assert list(log.columns) == log_columns(backend.joint_names, with_zmp=True)
    assert list(log.columns[-len(ZMP_COLUMNS) :]) == list(ZMP_COLUMNS)
    com_xy = _whole_body_com_xy(backend)
    last_second = log.iloc[-1000:]
    # Within 1 mm of the CoM projection (what is left of the sway over the window).
    assert last_second["zmp_x"].mean() == pytest.approx(com_xy[0], abs=1e-3)
    assert last_second["zmp_y"].mean() == pytest.approx(com_xy[1], abs=1e-3)
    assert (log["zmp_x_ref"] == 0.01).all()
    # The two 0.2 × 0.1 m soles at y = ±0.1 span x ∈ [−0.1, 0.1]: depth 0.1 − |x| m.
    depth = 0.1 - last_second["zmp_x"].abs()
    np.testing.assert_allclose(last_second["zmp_margin"], depth, atol=1e-6)  # m, contact round-off


def test_running_logs_keep_their_columns(make_biped, crouch):
    backend = make_biped(rotors=True)
    q, height = crouch()
    refs = JointReferences.constant(backend.joint_names, q, (0.0, 0.0, height + 1e-3), 0.01, 1e-3)
    controller = PaperPDController(
        gains_by_role({name: name for name in backend.joint_names}, HAND_GAINS)
    )
    log = simulate(backend, controller, refs).log
    assert list(log.columns) == log_columns(backend.joint_names)
    assert not set(ZMP_COLUMNS) & set(log.columns)
