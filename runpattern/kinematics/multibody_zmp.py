"""The multibody ZMP of a joint trajectory: where the whole robot's motion asks the ground to push.

The walking pattern plans the ZMP of a cart-table model, a point mass at
constant height. A robot whose legs are heavy moves more than its CoM: the
swing leg's angular momentum about the CoM shifts the ZMP the ground must
provide. On flat ground at height z_0, with c the whole-body CoM, m the mass,
L the centroidal angular momentum (about the CoM, world axes) and g gravity,
the moment balance about the ZMP p gives::

    p_x = c_x − ((c_z − z_0)·c̈_x + L̇_y/m) / (c̈_z + g)
    p_y = c_y − ((c_z − z_0)·c̈_y − L̇_x/m) / (c̈_z + g)

c and L come from pinocchio's centroidal momentum of each sample's
configuration and velocity (the trajectory's base velocity, no base rotation,
its joint rates); c̈ and L̇ are second-order finite differences on the
trajectory's uniform time grid (``numpy.gradient``). A pose at rest has
c̈ = 0 and L̇ = 0: its multibody ZMP is the CoM's ground projection.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import KinematicsError
from runpattern.robot.model import RobotModel, import_pinocchio

from .whole_body import JointTrajectory

__all__ = ["MultibodyMotion", "multibody_motion", "multibody_zmp_in_world"]

FloatArray = NDArray[np.float64]

#: Size of the free-flyer's velocity (linear, angular) in pinocchio's v.
BASE_NV = 6


@dataclass(frozen=True)
class MultibodyMotion:
    """Whole-body CoM and centroidal angular momentum of a trajectory, per sample.

    Attributes:
        time_s: Sample times (N,) in [s].
        mass_kg: The robot's mass m in [kg].
        com_in_world: Whole-body CoM c (N, 3) in [m].
        angular_momentum_kg_m2_s: Centroidal angular momentum L about the CoM,
            world axes (N, 3) in [kg·m²/s].
    """

    time_s: FloatArray
    mass_kg: float
    com_in_world: FloatArray
    angular_momentum_kg_m2_s: FloatArray

    def zmp_in_world(self, gravity_m_s2: float, ground_height_m: float = 0.0) -> FloatArray:
        """Multibody ZMP (N, 2) in [m] on the plane z = ``ground_height_m`` (module docstring).

        Raises:
            KinematicsError: Fewer than 3 samples, or a non-uniform time grid.
        """
        period_s = _uniform_period_s(self.time_s)
        c = self.com_in_world
        dc = np.gradient(c, period_s, axis=0, edge_order=2)
        ddc = np.gradient(dc, period_s, axis=0, edge_order=2)
        dl = np.gradient(self.angular_momentum_kg_m2_s, period_s, axis=0, edge_order=2)
        vertical = ddc[:, 2] + gravity_m_s2
        height = c[:, 2] - ground_height_m
        m = self.mass_kg
        zmp_x = c[:, 0] - (height * ddc[:, 0] + dl[:, 1] / m) / vertical
        zmp_y = c[:, 1] - (height * ddc[:, 1] - dl[:, 0] / m) / vertical
        return np.column_stack((zmp_x, zmp_y))


def multibody_motion(robot: RobotModel, trajectory: JointTrajectory) -> MultibodyMotion:
    """CoM and centroidal angular momentum of every sample of ``trajectory``.

    The base's angular velocity is zero (the whole-body IK keeps the trunk
    unrotated); its linear velocity and the joint rates are the trajectory's.
    """
    pin = import_pinocchio()
    model, data = robot.model, robot.data
    n_samples = trajectory.time_s.shape[0]
    com = np.empty((n_samples, 3))
    momentum = np.empty((n_samples, 3))
    velocity = np.zeros(model.nv)
    for k in range(n_samples):
        velocity[:3] = trajectory.base_velocity_in_world[k]
        velocity[BASE_NV:] = trajectory.dq_ref_rad_s[k]
        pin.computeCentroidalMomentum(model, data, trajectory.configuration(k), velocity)
        com[k] = data.com[0]
        momentum[k] = data.hg.angular
    return MultibodyMotion(trajectory.time_s, robot.total_mass_kg, com, momentum)


def multibody_zmp_in_world(
    robot: RobotModel,
    trajectory: JointTrajectory,
    gravity_m_s2: float,
    ground_height_m: float = 0.0,
) -> FloatArray:
    """Multibody ZMP (N, 2) in [m] of ``trajectory`` on ``robot`` (module docstring).

    Raises:
        KinematicsError: Fewer than 3 samples, or a non-uniform time grid.
    """
    return multibody_motion(robot, trajectory).zmp_in_world(gravity_m_s2, ground_height_m)


#: Relative spread of the sample periods accepted as a uniform grid.
UNIFORM_GRID_RTOL = 1e-6


def _uniform_period_s(time_s: FloatArray) -> float:
    """The grid's sample period in [s]; raises unless the grid is uniform with ≥ 3 samples."""
    if time_s.shape[0] < 3:
        raise KinematicsError(f"multibody ZMP needs ≥ 3 samples, got {time_s.shape[0]}")
    steps = np.diff(time_s)
    period_s = float(np.mean(steps))
    if period_s <= 0.0 or np.max(np.abs(steps - period_s)) > UNIFORM_GRID_RTOL * period_s:
        raise KinematicsError("multibody ZMP needs a uniform, increasing time grid")
    return period_s
