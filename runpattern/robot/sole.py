"""The support rectangle of each foot, from its collision geometry or from robot.yaml.

The foot is every collision shape rigidly attached to the joint that moves the
sole frame (the leg's last joint), whatever its type: box, cylinder, sphere,
capsule, convex or mesh (meshes are read by pinocchio's geometry model, through
coal / hpp-fcl). Each shape is turned into points in its own frame (a box's 8
corners; a cylinder's or capsule's cap circles, :data:`CIRCLE_POINTS` each; a
sphere's points on three great circles; a mesh's vertices), placed in the
zero pose (every joint at 0 or its nearest limit, base upright, the pose the IK
keeps the sole in), and the points within :data:`LOWEST_POINTS_TOLERANCE_M` of
the lowest one (world z) are the contact patch. The rectangle is their bounding
box in the sole frame: fore-aft extents x, lateral extents y, and the sole plane
height z (their mean z in the sole frame; 0 when the sole frame lies on the
sole).

``robot.yaml``'s ``sole: {length_m, width_m}`` replaces it with a rectangle
centred on the sole frame at its height. Soles given as ``{parent, offset_m}``
frames work the same way (the frame is added to the model).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import RobotDescriptionError

from .model import import_pinocchio

if TYPE_CHECKING:
    from .model import RobotModel

__all__ = [
    "CIRCLE_POINTS",
    "LOWEST_POINTS_TOLERANCE_M",
    "SoleRectangle",
    "collision_geometry_model",
    "lowest_points_rectangle",
    "shape_points",
    "sole_rectangle",
    "sole_rectangles",
]

FloatArray = NDArray[np.float64]

#: Points within this height of the lowest foot point touch the ground, in [m].
LOWEST_POINTS_TOLERANCE_M = 1e-3
#: Points on each circle of a round shape (a multiple of 4, so the extremes are exact).
CIRCLE_POINTS = 64


@dataclass(frozen=True)
class SoleRectangle:
    """Support rectangle of one foot, in its sole frame.

    Attributes:
        side: ``left`` or ``right``.
        frame_name: The sole frame.
        x_min_m: Rear edge (x in the sole frame), in [m].
        x_max_m: Front edge, in [m].
        y_min_m: Right edge (y in the sole frame), in [m].
        y_max_m: Left edge, in [m].
        height_m: Height of the sole plane in the sole frame (z), in [m].
        source: ``collision geometry`` or ``robot.yaml``.
    """

    side: str
    frame_name: str
    x_min_m: float
    x_max_m: float
    y_min_m: float
    y_max_m: float
    height_m: float
    source: str

    @property
    def length_m(self) -> float:
        """Fore-aft length, in [m]."""
        return self.x_max_m - self.x_min_m

    @property
    def width_m(self) -> float:
        """Lateral width, in [m]."""
        return self.y_max_m - self.y_min_m

    @property
    def half_length_m(self) -> float:
        """Half the length, in [m]."""
        return 0.5 * self.length_m

    @property
    def half_width_m(self) -> float:
        """Half the width, in [m]."""
        return 0.5 * self.width_m

    @property
    def centre_in_sole_m(self) -> tuple[float, float]:
        """Rectangle centre (x, y) in the sole frame, in [m]."""
        return 0.5 * (self.x_min_m + self.x_max_m), 0.5 * (self.y_min_m + self.y_max_m)


def _circle(radius: float, z: float, axis: int = 2) -> FloatArray:
    angles = np.linspace(0.0, 2.0 * np.pi, CIRCLE_POINTS, endpoint=False)
    u, v = radius * np.cos(angles), radius * np.sin(angles)
    points = np.zeros((CIRCLE_POINTS, 3))
    others = [i for i in range(3) if i != axis]
    points[:, others[0]], points[:, others[1]], points[:, axis] = u, v, z
    return points


def shape_points(geometry: Any) -> FloatArray:
    """Points of a coal / hpp-fcl collision shape in its own frame, (k, 3) in [m].

    Args:
        geometry: A shape from a pinocchio ``GeometryObject.geometry``.

    Returns:
        Points whose lowest ones, once placed, lie on the shape's lowest face.

    Raises:
        RobotDescriptionError: A shape type this function does not know.
    """
    kind = type(geometry).__name__
    if kind == "Box":
        half = np.asarray(geometry.halfSide, dtype=float)
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        return np.asarray(signs * half, dtype=float)
    if kind in ("Cylinder", "Cone"):
        half_length = float(geometry.halfLength)
        top = _circle(0.0 if kind == "Cone" else float(geometry.radius), half_length)
        return np.vstack([top, _circle(float(geometry.radius), -half_length)])
    if kind == "Sphere":
        radius = float(geometry.radius)
        return np.vstack([_circle(radius, 0.0, axis) for axis in range(3)])
    if kind == "Capsule":
        radius, half_length = float(geometry.radius), float(geometry.halfLength)
        rings = [_circle(radius, z, 2) for z in (-half_length, half_length)]
        for z in (-half_length, half_length):
            for axis in (0, 1):
                ring = _circle(radius, 0.0, axis)
                ring[:, 2] += z
                rings.append(ring)
        return np.vstack(rings)
    for attribute in ("vertices", "points"):
        if hasattr(geometry, attribute):
            points = np.asarray(getattr(geometry, attribute)(), dtype=float)
            if points.ndim == 2 and points.shape[1] == 3 and len(points):
                return points
    raise RobotDescriptionError(
        f"collision shape {kind}: cannot read its points for the sole rectangle; give "
        "robot.yaml `sole: {length_m, width_m}`"
    )


def lowest_points_rectangle(
    points_in_world: FloatArray,
    sole_position_in_world: FloatArray,
    sole_rotation_in_world: FloatArray,
    tolerance_m: float = LOWEST_POINTS_TOLERANCE_M,
) -> tuple[float, float, float, float, float]:
    """Bounding rectangle, in the sole frame, of the points near the lowest one.

    Args:
        points_in_world: Foot points (k, 3) in [m].
        sole_position_in_world: Sole frame origin (3,) in [m].
        sole_rotation_in_world: Sole frame rotation (3, 3), frame to world.
        tolerance_m: Height above the lowest point still in contact, in [m].

    Returns:
        (x_min, x_max, y_min, y_max, height) in the sole frame, in [m].
    """
    points = np.asarray(points_in_world, dtype=float)
    lowest = points[points[:, 2] <= points[:, 2].min() + tolerance_m]
    in_sole = (lowest - sole_position_in_world) @ sole_rotation_in_world
    return (
        float(in_sole[:, 0].min()),
        float(in_sole[:, 0].max()),
        float(in_sole[:, 1].min()),
        float(in_sole[:, 1].max()),
        float(in_sole[:, 2].mean()),
    )


def collision_geometry_model(robot: RobotModel) -> Any:
    """The robot's pinocchio collision model (meshes resolved via its package folders).

    Raises:
        RobotDescriptionError: pinocchio cannot load the geometry.
    """
    pin = import_pinocchio()
    description = robot.description
    try:
        return pin.buildGeomFromUrdf(
            robot.model,
            str(description.urdf_path),
            pin.GeometryType.COLLISION,
            package_dirs=[str(d) for d in description.package_dirs],
        )
    except (RuntimeError, ValueError) as exc:
        raise RobotDescriptionError(
            f"{description.urdf_path}: pinocchio cannot load its collision geometry: {exc}"
        ) from exc


def sole_rectangles(robot: RobotModel) -> tuple[SoleRectangle, SoleRectangle]:
    """The support rectangle of both feet, left first.

    Args:
        robot: The loaded robot.

    Returns:
        The rectangles.

    Raises:
        RobotDescriptionError: A foot has no collision shape (give ``sole:`` in
            robot.yaml), or a shape cannot be read.
    """
    description = robot.description
    override = description.sole_override
    if override is not None:
        return (
            _override_rectangle(description.legs[0].side, description.legs[0].sole.name, override),
            _override_rectangle(description.legs[1].side, description.legs[1].sole.name, override),
        )
    geometry = collision_geometry_model(robot)
    left = sole_rectangle(robot, description.legs[0].side, geometry)
    right = sole_rectangle(robot, description.legs[1].side, geometry)
    return left, right


def _override_rectangle(side: str, frame: str, override: Any) -> SoleRectangle:
    return SoleRectangle(
        side=side,
        frame_name=frame,
        x_min_m=-0.5 * override.length_m,
        x_max_m=0.5 * override.length_m,
        y_min_m=-0.5 * override.width_m,
        y_max_m=0.5 * override.width_m,
        height_m=0.0,
        source="robot.yaml",
    )


def sole_rectangle(robot: RobotModel, side: str, geometry_model: Any = None) -> SoleRectangle:
    """The support rectangle of one foot from its collision geometry.

    Args:
        robot: The loaded robot.
        side: ``left`` or ``right``.
        geometry_model: Its pinocchio collision model; loaded from the URDF if None.

    Returns:
        The rectangle (``robot.yaml``'s ``sole:`` is not applied here).

    Raises:
        RobotDescriptionError: The foot has no collision shape, or one cannot be read.
    """
    pin = import_pinocchio()
    geometry = geometry_model if geometry_model is not None else collision_geometry_model(robot)
    leg = robot.leg(side)
    foot_joint = int(robot.model.frames[robot.frame_id(leg.sole.name)].parentJoint)
    q = robot.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), robot.neutral_joint_angles_rad())
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, q)
    pin.updateFramePlacements(robot.model, data)
    placed = []
    for obj in geometry.geometryObjects:
        if int(obj.parentJoint) != foot_joint:
            continue
        pose = data.oMi[foot_joint] * obj.placement
        points = shape_points(obj.geometry)
        placed.append(points @ np.asarray(pose.rotation).T + np.asarray(pose.translation))
    if not placed:
        raise RobotDescriptionError(
            f"legs.{side}.sole_frame: the foot moved by joint "
            f"{robot.model.names[foot_joint]!r} has no collision shape; give robot.yaml "
            "`sole: {length_m, width_m}`"
        )
    sole = data.oMf[robot.frame_id(leg.sole.name)]
    x_min, x_max, y_min, y_max, height = lowest_points_rectangle(
        np.vstack(placed), np.asarray(sole.translation), np.asarray(sole.rotation)
    )
    return SoleRectangle(
        side=side,
        frame_name=leg.sole.name,
        x_min_m=x_min,
        x_max_m=x_max,
        y_min_m=y_min,
        y_max_m=y_max,
        height_m=height,
        source="collision geometry",
    )
