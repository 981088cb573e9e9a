"""A small generated biped: box left foot, STL-mesh right foot, a link without <inertial>."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

#: Foot box [m]: length, width, height; its centre in the foot link frame.
FOOT_SIZE_M = (0.20, 0.10, 0.04)
FOOT_CENTRE_M = (0.03, 0.0, -0.03)
THIGH_M = SHANK_M = 0.30
HIP_Y_M = 0.1


def _inertial(mass: float) -> str:
    return (
        f'<inertial><origin xyz="0 0 0"/><mass value="{mass}"/>'
        '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
    )


def _box_stl(size, centre) -> str:
    half = np.asarray(size) / 2.0
    c = np.asarray(centre)
    corners = {
        (sx, sy, sz): c + half * (sx, sy, sz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)
    }
    faces = []
    for axis in range(3):
        for sign in (-1, 1):
            quad = [k for k in corners if k[axis] == sign]
            quad.sort(key=lambda k: np.arctan2(*[k[i] for i in range(3) if i != axis]))
            faces += [(quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])]
    lines = ["solid foot"]
    for tri in faces:
        lines.append("facet normal 0 0 0\nouter loop")
        lines += [f"vertex {' '.join(f'{v:.6f}' for v in corners[k])}" for k in tri]
        lines.append("endloop\nendfacet")
    lines.append("endsolid foot")
    return "\n".join(lines) + "\n"


def _leg(prefix: str, side_sign: float, foot_geometry: str) -> str:
    joints = [
        ("hip_yaw", "0 0 1", f"0 {side_sign * HIP_Y_M} -0.05"),
        ("hip_roll", "1 0 0", "0 0 0"),
        ("hip_pitch", "0 1 0", "0 0 0"),
        ("knee", "0 1 0", f"0 0 {-THIGH_M}"),
        ("ankle_pitch", "0 1 0", f"0 0 {-SHANK_M}"),
        ("ankle_roll", "1 0 0", "0 0 0"),
    ]
    parent, text = "pelvis", ""
    for name, axis, xyz in joints:
        child = f"{prefix}{name}_link" if name != "ankle_roll" else f"{prefix}foot"
        lower, upper = ("0", "2.5") if name == "knee" else ("-1.5", "1.5")
        geometry = foot_geometry if name == "ankle_roll" else ""
        text += (
            f'<link name="{child}">{_inertial(1.0)}{geometry}</link>'
            f'<joint name="{prefix}{name}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}"/><axis xyz="{axis}"/>'
            f'<limit lower="{lower}" upper="{upper}" effort="100" velocity="10"/></joint>'
        )
        parent = child
    return text


@pytest.fixture()
def biped(tmp_path: Path) -> Path:
    """robot.yaml of the biped; soles as offset frames on the feet, at the foot's bottom."""
    (tmp_path / "foot.stl").write_text(_box_stl(FOOT_SIZE_M, FOOT_CENTRE_M))
    centre = " ".join(str(c) for c in FOOT_CENTRE_M)
    size = " ".join(str(s) for s in FOOT_SIZE_M)
    box = (
        f'<collision><origin xyz="{centre}"/><geometry><box size="{size}"/></geometry></collision>'
    )
    mesh = f'<collision><geometry><mesh filename="{tmp_path / "foot.stl"}"/></geometry></collision>'
    urdf = (
        '<?xml version="1.0"?><robot name="biped">'
        f'<link name="pelvis">{_inertial(10.0)}'
        '<collision><geometry><box size="0.2 0.3 0.1"/></geometry></collision></link>'
        f"{_leg('l_', 1.0, box)}{_leg('r_', -1.0, mesh)}"
        '<link name="imu"/>'
        '<joint name="imu_fixed" type="fixed"><parent link="pelvis"/><child link="imu"/>'
        '<origin xyz="0 0 0.05"/></joint></robot>'
    )
    (tmp_path / "biped.urdf").write_text(urdf)
    bottom = FOOT_CENTRE_M[2] - FOOT_SIZE_M[2] / 2
    legs = {}
    for side, p in (("left", "l_"), ("right", "r_")):
        legs[side] = {
            "joints": [f"{p}{j}" for j in ("hip_yaw", "hip_roll", "hip_pitch", "knee")]
            + [f"{p}ankle_pitch", f"{p}ankle_roll"],
            "sole_frame": {"parent": f"{p}foot", "offset_m": [FOOT_CENTRE_M[0], 0.0, bottom]},
        }
    doc = {
        "name": "biped",
        "urdf": "biped.urdf",
        "body_frame": "pelvis",
        "legs": legs,
        "stance": {"foot_spacing_m": 2 * HIP_Y_M, "knee_bend_rad": 1.0},
        "pendulum": {"height_offset_m": 0.1},
    }
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path
