"""Joint PD gains derived for the robot at hand, and their discrete-time stability.

The rule: each joint is a rotor of inertia I [kg·m²] (the diagonal entry of the
joint-space inertia matrix at the nominal stance, from pinocchio's CRBA, plus
the reflected rotor inertia gear_ratio² × rotor_inertia where ``actuators.yaml``
gives one), closed by τ = kp (θ_d − θ) + kv (θ̇_d − θ̇) into a second-order
system of natural frequency ω_n [rad/s] and damping ratio ζ::

    kp = I · ω_n²          [N·m/rad]
    kv = 2 · ζ · I · ω_n   [N·m·s/rad]

with ω_n and ζ chosen per role (:data:`DEFAULT_GAIN_RULES`). ``robot.yaml``'s
``gains:`` (keyed by role or by joint name, the joint winning) replaces the
derived gains of the joints it names.

**Discrete-time stability.** pybullet integrates semi-implicit (symplectic)
Euler at the step dt: the torque from the state at step k gives
v_{k+1} = v_k + dt·τ_k/I, then x_{k+1} = x_k + dt·v_{k+1}. With the error
x = θ − θ_d of a joint alone, a = kp·dt²/I and b = kv·dt/I, the state
(x, dt·v) evolves by the matrix ``[[1 − a, 1 − b], [−a, 1 − b]]`` whose
characteristic polynomial is λ² − (2 − a − b)·λ + (1 − b). Jury's test puts both
eigenvalues inside the unit circle if and only if::

    a > 0,   0 < b < 2,   a + 2·b < 4

i.e. kv·dt/I < 2 and kp·dt²/I + 2·kv·dt/I < 4. The edges a = 0 (kp = 0: one
eigenvalue at 1, the joint drifts but does not diverge) and b = 0 (kv = 0: both
on the unit circle, undamped) are accepted as not divergent.
:func:`check_pd_stability` refuses a gain outside these bounds, naming the joint
and the numbers. A derived gain has a = (ω_n·dt)² and b = 2ζ·ω_n·dt,
independent of I, so the rule is stable for every joint as soon as ω_n·dt is
small (ω_n = 100 rad/s, ζ = 0.5 at dt = 1 ms: a = 0.01, b = 0.1).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import RobotDescriptionError

from .description import GainOverride
from .model import import_pinocchio

if TYPE_CHECKING:
    from .model import RobotModel
    from .roles import RoleTable

__all__ = [
    "ATTITUDE_GAIN_RULE",
    "COUPLED_DAMPING_TARGET",
    "DEFAULT_GAIN_RULES",
    "FALLBACK_GAIN_RULE",
    "GRAVITY_STIFFNESS_FACTOR",
    "HEIGHT_GAIN_RULE",
    "RULE_GRAVITY_M_S2",
    "YAW_GAIN_RULE",
    "BalanceGains",
    "DerivedGain",
    "GainRule",
    "GainTable",
    "centroidal_inertia_kgm2",
    "check_coupled_stability",
    "check_gain_stability",
    "check_pd_stability",
    "coupled_pd_numbers",
    "derive_balance_gains",
    "derive_gains",
    "discrete_pd_eigenvalues",
    "gain_source_text",
    "gains_from_inertia",
    "gravity_stiffness_floor",
    "joint_inertias_kgm2",
    "joint_space_inertia_kgm2",
    "nominal_stance_configuration",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class GainRule:
    """Closed-loop target of one role.

    Attributes:
        omega_n_rad_s: Natural frequency ω_n in [rad/s].
        damping_ratio: Damping ratio ζ (dimensionless).
    """

    omega_n_rad_s: float
    damping_ratio: float


#: ω_n and ζ per role. Legs: ω_n = 100 rad/s (16 Hz), four times the pattern's
#: ω = 24 rad/s support oscillation and between what HRP1's hand-tuned gains give
#: (69 rad/s at hip pitch, 104 at the knee, 114 at the ankles), with ζ = 0.5 (the
#: hand gains range from 0.09 at hip yaw to 0.52 at the knee). Arms and every
#: other joint: 40 rad/s, ζ = 0.5 (the hand gains give 38–51 rad/s at shoulder
#: and elbow). At dt = 1 ms: a = 0.01, b = 0.1 (legs), far inside the bounds.
DEFAULT_GAIN_RULES: Mapping[str, GainRule] = MappingProxyType(
    {
        "hip_yaw": GainRule(100.0, 0.5),
        "hip_roll": GainRule(100.0, 0.5),
        "hip_pitch": GainRule(100.0, 0.5),
        "knee": GainRule(100.0, 0.5),
        "ankle_pitch": GainRule(100.0, 0.5),
        "ankle_roll": GainRule(100.0, 0.5),
        "shoulder_pitch": GainRule(40.0, 0.5),
        "shoulder_roll": GainRule(40.0, 0.5),
        "shoulder_yaw": GainRule(40.0, 0.5),
        "elbow": GainRule(40.0, 0.5),
        "wrist_yaw": GainRule(40.0, 0.5),
        "wrist_pitch": GainRule(40.0, 0.5),
        "wrist_roll": GainRule(40.0, 0.5),
    }
)
#: Rule of a joint whose role has none (torso, neck, fingers).
FALLBACK_GAIN_RULE = GainRule(40.0, 0.5)
#: Upper bound of b = kv·dt/I for discrete stability (semi-implicit Euler).
_DAMPING_BOUND = 2.0
#: Upper bound of a + 2b = kp·dt²/I + 2·kv·dt/I for discrete stability.
_SUM_BOUND = 4.0


@dataclass(frozen=True)
class DerivedGain:
    """The PD gains of one joint and where they came from.

    Attributes:
        joint_name: The joint.
        role: Its role.
        inertia_kgm2: Joint-space inertia I at the nominal stance, rotor included, in [kg·m²].
        kp_Nm_rad: Stiffness in [N·m/rad].
        kv_Nms_rad: Damping in [N·m·s/rad].
        source: ``rule`` (kp = I·ω_n², kv = 2ζ·I·ω_n), ``robot.yaml role`` or
            ``robot.yaml joint`` (an override).
        omega_n_rad_s: The ω_n the gains give with this I, sqrt(kp/I), in [rad/s].
        damping_ratio: The ζ they give, kv / (2·sqrt(kp·I)); 0 when kp = 0.
    """

    joint_name: str
    role: str
    inertia_kgm2: float
    kp_Nm_rad: float
    kv_Nms_rad: float
    source: str
    omega_n_rad_s: float
    damping_ratio: float


@dataclass(frozen=True)
class GainTable:
    """Gains of every actuated joint, checked for discrete stability at dt.

    Attributes:
        gains: One entry per joint, in the robot's joint order.
        dt_s: Simulation step the gains were checked at, in [s].
    """

    gains: tuple[DerivedGain, ...]
    dt_s: float

    def __getitem__(self, joint_name: str) -> DerivedGain:
        """The gains of ``joint_name``."""
        for gain in self.gains:
            if gain.joint_name == joint_name:
                return gain
        raise RobotDescriptionError(f"no gains for joint {joint_name!r}")

    def as_dict(self) -> dict[str, tuple[float, float]]:
        """``{joint: (kp [N·m/rad], kv [N·m·s/rad])}``."""
        return {g.joint_name: (g.kp_Nm_rad, g.kv_Nms_rad) for g in self.gains}


def discrete_pd_eigenvalues(
    inertia_kgm2: float, kp_Nm_rad: float, kv_Nms_rad: float, dt_s: float
) -> NDArray[np.complex128]:
    """Eigenvalues of one PD-held joint stepped by semi-implicit Euler (module docstring).

    Args:
        inertia_kgm2: Joint inertia I in [kg·m²].
        kp_Nm_rad: Stiffness in [N·m/rad].
        kv_Nms_rad: Damping in [N·m·s/rad].
        dt_s: Step in [s].

    Returns:
        The two eigenvalues of the map (x, dt·v) → (x', dt·v').
    """
    a = kp_Nm_rad * dt_s**2 / inertia_kgm2
    b = kv_Nms_rad * dt_s / inertia_kgm2
    step = np.array([[1.0 - a, 1.0 - b], [-a, 1.0 - b]])
    return np.asarray(np.linalg.eigvals(step), dtype=np.complex128)


def check_pd_stability(
    joint_name: str, inertia_kgm2: float, kp_Nm_rad: float, kv_Nms_rad: float, dt_s: float
) -> None:
    """Refuse PD gains that diverge at the step dt (bounds in the module docstring).

    Args:
        joint_name: The joint, for the message.
        inertia_kgm2: Its inertia I in [kg·m²] (> 0).
        kp_Nm_rad: Stiffness in [N·m/rad].
        kv_Nms_rad: Damping in [N·m·s/rad].
        dt_s: Simulation step in [s].

    Raises:
        RobotDescriptionError: A negative gain, a non-positive inertia, kv·dt/I ≥ 2,
            or kp·dt²/I + 2·kv·dt/I ≥ 4; the message gives the joint, I, kp, kv, dt
            and the bound.
    """
    numbers = (
        f"I = {inertia_kgm2:.4g} kg·m², kp = {kp_Nm_rad:.4g} N·m/rad, "
        f"kv = {kv_Nms_rad:.4g} N·m·s/rad, dt = {dt_s:.4g} s"
    )
    if not inertia_kgm2 > 0.0:
        raise RobotDescriptionError(f"joint {joint_name!r}: no inertia to hold ({numbers})")
    if kp_Nm_rad < 0.0 or kv_Nms_rad < 0.0:
        raise RobotDescriptionError(f"joint {joint_name!r}: negative PD gain ({numbers})")
    a = kp_Nm_rad * dt_s**2 / inertia_kgm2
    b = kv_Nms_rad * dt_s / inertia_kgm2
    if b >= _DAMPING_BOUND:
        raise RobotDescriptionError(
            f"joint {joint_name!r}: PD unstable at this step: kv·dt/I = {b:.4g} ≥ 2 ({numbers}); "
            f"kv must stay below {_DAMPING_BOUND * inertia_kgm2 / dt_s:.4g} N·m·s/rad"
        )
    if a + 2.0 * b >= _SUM_BOUND:
        raise RobotDescriptionError(
            f"joint {joint_name!r}: PD unstable at this step: kp·dt²/I + 2·kv·dt/I = "
            f"{a + 2.0 * b:.4g} ≥ 4 ({numbers}); kp must stay below "
            f"{(_SUM_BOUND - 2.0 * b) * inertia_kgm2 / dt_s**2:.4g} N·m/rad"
        )


def _achieved(inertia: float, kp: float, kv: float) -> tuple[float, float]:
    if kp <= 0.0:
        return 0.0, 0.0
    return float(np.sqrt(kp / inertia)), float(kv / (2.0 * np.sqrt(kp * inertia)))


def gains_from_inertia(
    inertia_by_joint_kgm2: Mapping[str, float],
    role_by_joint: Mapping[str, str],
    dt_s: float,
    rules: Mapping[str, GainRule] = DEFAULT_GAIN_RULES,
    overrides: Mapping[str, GainOverride] | None = None,
    controller_overrides: Mapping[str, GainOverride] | None = None,
    kp_floor: Mapping[str, float] | None = None,
) -> GainTable:
    """Gains from per-joint inertias: the rule per role, then the overrides, then the check.

    Args:
        inertia_by_joint_kgm2: Joint → inertia I in [kg·m²], in the order wanted.
        role_by_joint: Joint → role.
        dt_s: Simulation step in [s].
        rules: Role → (ω_n, ζ); a role without a rule takes :data:`FALLBACK_GAIN_RULE`.
        overrides: Role or joint name → gains (a joint's own entry wins over its role's).
        controller_overrides: One controller's own gains (``stabilised_run.joint_gains``),
            over ``overrides``, keyed the same way.
        kp_floor: Joint → least kp of the rule in [N·m/rad] (:func:`gravity_stiffness_floor`).

    Returns:
        The checked gains.

    Raises:
        RobotDescriptionError: A gain is unstable at dt (joint and numbers named).
    """
    overrides = overrides or {}
    controller = controller_overrides or {}
    gains = []
    for joint, inertia in inertia_by_joint_kgm2.items():
        role = role_by_joint[joint]
        # robot.yaml's gains, most specific first: the stabilised run's, then gains:.
        given = next(
            (
                (table[key], source)
                for table, key, source in (
                    (controller, joint, "robot.yaml stabilised_run joint"),
                    (controller, role, "robot.yaml stabilised_run role"),
                    (overrides, joint, "robot.yaml joint"),
                    (overrides, role, "robot.yaml role"),
                )
                if key in table
            ),
            None,
        )
        if given is not None:
            kp, kv, source = given[0].kp_Nm_rad, given[0].kv_Nms_rad, given[1]
        else:
            rule = rules.get(role, FALLBACK_GAIN_RULE)
            kp = max(inertia * rule.omega_n_rad_s**2, (kp_floor or {}).get(joint, 0.0))
            kv = 2.0 * rule.damping_ratio * inertia * rule.omega_n_rad_s
            source = "rule"
        check_pd_stability(joint, inertia, kp, kv, dt_s)
        omega, zeta = _achieved(inertia, kp, kv)
        gains.append(DerivedGain(joint, role, inertia, kp, kv, source, omega, zeta))
    return GainTable(gains=tuple(gains), dt_s=dt_s)


def nominal_stance_configuration(robot: RobotModel, roles: RoleTable) -> FloatArray:
    """The zero pose with each knee at ``stance.knee_bend_rad`` (the IK's seed), base upright.

    Args:
        robot: The loaded robot.
        roles: Its joint roles (to find the knees).

    Returns:
        q of size nq.
    """
    angles = robot.neutral_joint_angles_rad()
    for leg in robot.description.legs:
        knee = robot.joint_index(roles.joint_of(leg.side, "knee"))
        angles[knee] = np.clip(
            robot.description.stance.knee_bend_rad,
            robot.lower_limits_rad[knee],
            robot.upper_limits_rad[knee],
        )
    return robot.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), angles)


def joint_inertias_kgm2(
    robot: RobotModel, q: FloatArray, with_rotors: bool = True
) -> dict[str, float]:
    """Each actuated joint's diagonal joint-space inertia at q, rotor included, in [kg·m²].

    The CRBA is computed on a copy of the model without armature; the reflected
    rotor inertia of ``actuators.yaml`` (gear_ratio² × rotor_inertia) is added
    explicitly, so the result does not depend on whether a pinocchio version's
    CRBA adds the armature itself.

    Args:
        robot: The loaded robot.
        q: Configuration (nq,).
        with_rotors: Add the reflected rotor inertia (False when the simulator
            does not model the rotors: the joint then holds its links only).

    Returns:
        Joint → inertia, in the robot's joint order.
    """
    pin = import_pinocchio()
    model = pin.Model(robot.model)
    model.armature[:] = 0.0
    data = model.createData()
    mass_matrix = np.asarray(pin.crba(model, data, q), dtype=float)
    rotor = robot.armature_kgm2 if with_rotors else np.zeros(robot.n_joints)
    return {
        name: float(mass_matrix[6 + i, 6 + i] + rotor[i])
        for i, name in enumerate(robot.joint_names)
    }


def derive_gains(
    robot: RobotModel,
    roles: RoleTable,
    dt_s: float,
    rules: Mapping[str, GainRule] = DEFAULT_GAIN_RULES,
    *,
    stabilised_run: bool = False,
    with_rotors: bool = True,
) -> GainTable:
    """The gains of every actuated joint of a robot, ``robot.yaml``'s ``gains:`` applied.

    Args:
        robot: The loaded robot (its armature set from ``actuators.yaml``, if any).
        roles: Its joint roles.
        dt_s: Simulation step in [s].
        rules: Role → (ω_n, ζ).
        stabilised_run: The gains of the stabilised running controller:
            ``robot.yaml``'s ``stabilised_run.joint_gains`` over ``gains:``.
        with_rotors: The simulated joints carry their reflected rotor inertia
            (False: I is the links' alone, for the rule and the check).

    Returns:
        The checked gains.

    Raises:
        RobotDescriptionError: A gain is unstable at dt (joint and numbers named).
    """
    q = nominal_stance_configuration(robot, roles)
    inertias = joint_inertias_kgm2(robot, q, with_rotors=with_rotors)
    role_by_joint = {name: roles.role_of(name) for name in robot.joint_names}
    description = robot.description
    table = gains_from_inertia(
        inertias,
        role_by_joint,
        dt_s,
        rules,
        description.gain_overrides,
        description.stabilised_run.joint_gains if stabilised_run else None,
        gravity_stiffness_floor(robot, roles, q),
    )
    mass_matrix = joint_space_inertia_kgm2(robot, q, with_rotors=with_rotors)
    return _within_coupled_bound(table, mass_matrix)


#: g of the gravity-stiffness floor, in [m/s²].
RULE_GRAVITY_M_S2 = 9.81
#: The floor's margin: a leg joint's kp holds GRAVITY_STIFFNESS_FACTOR times the
#: whole body's toppling stiffness M·g·h about it (one leg carries the body in
#: single support). HRP1's hand ankle gains give 2.5 (2000 N·m/rad against
#: 117 kg · 9.81 · 0.70 m).
GRAVITY_STIFFNESS_FACTOR = 2.0
#: Leg roles that carry the body's weight about a horizontal axis.
_LOAD_ROLES = ("hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")


def gravity_stiffness_floor(robot: RobotModel, roles: RoleTable, q: FloatArray) -> dict[str, float]:
    """Least kp [N·m/rad] of each load-carrying leg joint: factor · M·g·h.

    h is the height of the whole-body CoM above the joint's origin at q (the
    nominal stance), M the total mass: the body toppling about the joint by δ
    loads it with M·g·h·δ, so a PD softer than that cannot hold it up (the
    swing-inertia rule gave TALOS's ankle pitch 265 N·m/rad against
    M·g·h = 680 N·m/rad, and the robot fell over in double support).
    """
    com = robot.com_in_world(q)
    weight = robot.total_mass_kg * RULE_GRAVITY_M_S2
    floor = {}
    for name in robot.joint_names:
        if roles.role_of(name) not in _LOAD_ROLES:
            continue
        height = float(com[2] - robot.joint_axis(q, name).origin_in_world[2])
        floor[name] = GRAVITY_STIFFNESS_FACTOR * weight * max(height, 0.0)
    return floor


#: Largest coupled damping number λ_max(dt·M⁻¹·Kv) the derived gains may reach
#: (half the bound 2): HRP1's hand gains reach 0.19.
COUPLED_DAMPING_TARGET = 1.0
#: Share of a mode's weight (eigenvector entry squared) from which a joint takes
#: part in it and has its derived gains scaled down.
_MODE_SHARE = 0.02
#: Most rounds of scaling before giving up (then the check refuses the gains).
_MAX_SCALING_ROUNDS = 60


def joint_space_inertia_kgm2(
    robot: RobotModel, q: FloatArray, with_rotors: bool = True
) -> FloatArray:
    """The free-floating joint-space inertia matrix M(q), (nv, nv) in SI units.

    The base's six coordinates come first; the reflected rotor inertia is added
    on the diagonal where the simulated joints carry it.
    """
    pin = import_pinocchio()
    model = pin.Model(robot.model)
    model.armature[:] = 0.0
    data = model.createData()
    upper = np.asarray(pin.crba(model, data, q), dtype=float)
    matrix = np.triu(upper) + np.triu(upper, 1).T
    if with_rotors:
        matrix[6:, 6:] += np.diag(robot.armature_kgm2)
    return matrix


def coupled_pd_numbers(
    mass_matrix: FloatArray, kp_Nm_rad: FloatArray, kv_Nms_rad: FloatArray, dt_s: float
) -> tuple[float, float]:
    """(λ_max(dt²·M⁻¹·Kp), λ_max(dt·M⁻¹·Kv)) of all joint PDs together.

    The per-joint bounds (module docstring) hold a joint alone; joints that
    share a light link (JVRC-1's waist and hip pitches on its pelvis) form modes
    of a much smaller inertia. With Kp and Kv diagonal over the joints (0 on the
    free base), the eigenvalues of M⁻¹·K are those of K^½·M⁻¹·K^½ (symmetric),
    and the joints together are stable when these play the parts of a and b:
    b < 2 and a + 2b < 4 (exact for Kp ∝ Kv, as the rule gives per role).

    Args:
        mass_matrix: M (nv, nv), free base first.
        kp_Nm_rad: Stiffness of each actuated joint (nv − 6,).
        kv_Nms_rad: Damping of each actuated joint (nv − 6,).
        dt_s: Step in [s].
    """
    inverse = np.linalg.inv(mass_matrix)[6:, 6:]
    numbers = []
    for gains, scale in ((kp_Nm_rad, dt_s**2), (kv_Nms_rad, dt_s)):
        root = np.sqrt(np.asarray(gains, dtype=float))
        numbers.append(float(np.linalg.eigvalsh(root[:, None] * inverse * root[None, :])[-1]))
        numbers[-1] *= scale
    return numbers[0], numbers[1]


def _within_coupled_bound(table: GainTable, mass_matrix: FloatArray) -> GainTable:
    """Scale down the rule's gains of the joints in modes past :data:`COUPLED_DAMPING_TARGET`.

    Gains given in ``robot.yaml`` are kept as given (:func:`check_coupled_stability`
    then judges them). Each round takes the mode of largest λ(dt·M⁻¹·Kv) and
    scales kp and kv of its rule-derived joints by target/λ, keeping their ζ·ω_n
    ratio; the joints' own (diagonal) numbers only fall.
    """
    gains = list(table.gains)
    inverse = np.linalg.inv(mass_matrix)[6:, 6:]
    free = np.array([g.source == "rule" for g in gains])
    for _ in range(_MAX_SCALING_ROUNDS):
        kv = np.array([g.kv_Nms_rad for g in gains])
        root = np.sqrt(kv)
        values, vectors = np.linalg.eigh(root[:, None] * inverse * root[None, :])
        damping = float(values[-1]) * table.dt_s
        if damping <= COUPLED_DAMPING_TARGET:
            break
        share = vectors[:, -1] ** 2
        members = free & (share >= _MODE_SHARE * share.max())
        if not members.any():
            break
        factor = COUPLED_DAMPING_TARGET / damping
        for i in np.flatnonzero(members):
            g = gains[i]
            kp, kv_i = g.kp_Nm_rad * factor, g.kv_Nms_rad * factor
            omega, zeta = _achieved(g.inertia_kgm2, kp, kv_i)
            gains[i] = DerivedGain(
                g.joint_name, g.role, g.inertia_kgm2, kp, kv_i, "rule (coupled)", omega, zeta
            )
        free = np.array([g.source.startswith("rule") for g in gains])
    return GainTable(gains=tuple(gains), dt_s=table.dt_s)


def check_coupled_stability(
    joint_names: tuple[str, ...] | list[str],
    mass_matrix: FloatArray,
    kp_Nm_rad: FloatArray,
    kv_Nms_rad: FloatArray,
    dt_s: float,
    sources: tuple[str, ...] | list[str] | None = None,
) -> None:
    """Refuse joint PDs that diverge together (:func:`coupled_pd_numbers`).

    Args:
        joint_names: The actuated joints, in the order of the gains.
        mass_matrix: M (nv, nv), free base first.
        kp_Nm_rad: Stiffness of each joint.
        kv_Nms_rad: Damping of each joint.
        dt_s: Step in [s].
        sources: Where each joint's gain came from (:func:`gain_source_text`), for
            the message; None leaves it out.

    Raises:
        RobotDescriptionError: λ_max(dt·M⁻¹·Kv) ≥ 2 or λ_max(dt²·M⁻¹·Kp) + 2·λ_max(dt·M⁻¹·Kv)
            ≥ 4; the message names the joints that take the largest part in the mode
            (and where their gains came from).
    """
    a, b = coupled_pd_numbers(mass_matrix, kp_Nm_rad, kv_Nms_rad, dt_s)
    if b < _DAMPING_BOUND and a + 2.0 * b < _SUM_BOUND:
        return
    inverse = np.linalg.inv(mass_matrix)[6:, 6:]
    root = np.sqrt(np.asarray(kv_Nms_rad, dtype=float))
    vector = np.linalg.eigh(root[:, None] * inverse * root[None, :])[1][:, -1]
    order = np.argsort(-(vector**2))[:4]
    if sources is None:
        joints = [joint_names[i] for i in order]
    else:
        joints = [f"{joint_names[i]} (gain from {sources[i]})" for i in order]
    raise RobotDescriptionError(
        f"joints {', '.join(joints)}: PD unstable together at dt = {dt_s:.4g} s: "
        f"λ_max(dt·M⁻¹·Kv) = {b:.4g} (bound 2), λ_max(dt²·M⁻¹·Kp) + 2·λ_max(dt·M⁻¹·Kv) = "
        f"{a + 2.0 * b:.4g} (bound 4); lower their kv"
    )


#: What each :attr:`DerivedGain.source` means, for messages (user overrides are ``sim.gains``).
_SOURCE_TEXT = {
    "rule": "derived from the joint's inertia",
    "rule (coupled)": "derived from the joint's inertia, scaled to the coupled bound",
    "robot.yaml joint": "robot.yaml gains: (by joint name)",
    "robot.yaml role": "robot.yaml gains: (by role)",
    "robot.yaml stabilised_run joint": "robot.yaml stabilised_run.joint_gains (by joint name)",
    "robot.yaml stabilised_run role": "robot.yaml stabilised_run.joint_gains (by role)",
    "sim.gains": "the spec's sim.gains",
}


def gain_source_text(source: str) -> str:
    """Where a gain came from, in words (``rule`` → derived from the joint's inertia)."""
    return _SOURCE_TEXT.get(source, source)


def check_gain_stability(
    robot: RobotModel,
    roles: RoleTable,
    table: GainTable,
    chosen: Mapping[str, tuple[float, float, str]] | None = None,
    *,
    with_rotors: bool = True,
) -> None:
    """The stability checks ``simulate`` runs before any work, and ``robot check`` reports.

    Every joint alone (:func:`check_pd_stability`) and all joints together
    (:func:`check_coupled_stability`, on M at the nominal stance), at the table's
    step. ``robot check`` and the controller factory call this one function, so
    "checked stable" in the one means ``simulate`` accepts the same gains.

    Args:
        robot: The loaded robot.
        roles: Its joint roles.
        table: The robot's gains (derived, ``robot.yaml`` over them).
        chosen: Joint name → (kp [N·m/rad], kv [N·m·s/rad], source) over the
            table's entries (the spec's ``sim.gains``, source ``sim.gains``).
        with_rotors: The simulated joints carry their reflected rotor inertia.

    Raises:
        RobotDescriptionError: A joint, or a mode of joints, diverges at the step; the
            message names the joints, the numbers and where each gain came from.
    """
    entries = {g.joint_name: (g.kp_Nm_rad, g.kv_Nms_rad, g.source) for g in table.gains}
    entries.update(chosen or {})
    for name, (kp, kv, source) in entries.items():
        try:
            check_pd_stability(name, table[name].inertia_kgm2, kp, kv, table.dt_s)
        except RobotDescriptionError as error:
            raise RobotDescriptionError(
                f"{error}; the gain is from {gain_source_text(source)}"
            ) from None
    q = nominal_stance_configuration(robot, roles)
    mass_matrix = joint_space_inertia_kgm2(robot, q, with_rotors=with_rotors)
    names = robot.joint_names
    check_coupled_stability(
        names,
        mass_matrix,
        np.array([entries[n][0] for n in names]),
        np.array([entries[n][1] for n in names]),
        table.dt_s,
        [gain_source_text(entries[n][2]) for n in names],
    )


@dataclass(frozen=True)
class BalanceGains:
    """Whole-body gains of the stabilised running controller's stance.

    Attributes:
        height_kp_N_m: CoM height stiffness in [N/m].
        height_kv_Ns_m: CoM height damping in [N·s/m].
        attitude_kp_Nm_rad: Trunk roll, pitch, yaw stiffness (3,) in [N·m/rad].
        attitude_kv_Nms_rad: Trunk roll, pitch, yaw damping (3,) in [N·m·s/rad].
        source: ``rule`` or ``robot.yaml`` (per part: ``height``, ``attitude``).
    """

    height_kp_N_m: float
    height_kv_Ns_m: float
    attitude_kp_Nm_rad: tuple[float, float, float]
    attitude_kv_Nms_rad: tuple[float, float, float]
    source: str


#: CoM height loop in stance: the mass M on a spring of M·ω² (ω = 13 rad/s, about
#: half the pattern's support oscillation of 24 rad/s, Table 1) damped at ζ = 0.65;
#: HRP1's hand gains (2e4 N/m, 2e3 N·s/m on 117 kg) give 13.1 rad/s and 0.65.
HEIGHT_GAIN_RULE = GainRule(13.0, 0.65)
#: Trunk roll and pitch by stance-foot moments: the centroidal inertia about the
#: CoM at the nominal stance, closed at ω = 12.8 rad/s, ζ = 0.48 (HRP1's hand
#: gains, 2000 N·m/rad and 150 N·m·s/rad on 12.3 kg·m², give 12.8 and 0.48).
ATTITUDE_GAIN_RULE = GainRule(12.8, 0.48)
#: Yaw: HRP1's hand gains (400 N·m/rad, 40 N·m·s/rad on 3.3 kg·m²) give 11.0 rad/s, 0.55.
YAW_GAIN_RULE = GainRule(11.0, 0.55)


def centroidal_inertia_kgm2(robot: RobotModel, q: FloatArray) -> FloatArray:
    """Diagonal of the whole-body inertia about the CoM at q (x, y, z), (3,) in [kg·m²]."""
    pin = import_pinocchio()
    model = robot.model
    data = model.createData()
    pin.ccrba(model, data, q, np.zeros(model.nv))
    return np.asarray(np.diag(np.asarray(data.Ig.inertia, dtype=float)), dtype=float)


def derive_balance_gains(robot: RobotModel, roles: RoleTable) -> BalanceGains:
    """Height and attitude gains for the robot's mass and inertia, ``robot.yaml`` applied.

    kp = m·ω², kv = 2ζ·m·ω with m the total mass (height) or the centroidal
    inertia about each axis at the nominal stance (attitude), and ω, ζ from
    :data:`HEIGHT_GAIN_RULE`, :data:`ATTITUDE_GAIN_RULE` (roll, pitch) and
    :data:`YAW_GAIN_RULE`; ``stabilised_run.height`` / ``.attitude`` replace them.

    Args:
        robot: The loaded robot.
        roles: Its joint roles (for the nominal stance).

    Returns:
        The gains.
    """
    given = robot.description.stabilised_run
    mass = robot.total_mass_kg
    sources = []
    if given.height_kp_N_m is not None and given.height_kv_Ns_m is not None:
        height = (given.height_kp_N_m, given.height_kv_Ns_m)
        sources.append("height: robot.yaml")
    else:
        height = _rule_gain(mass, HEIGHT_GAIN_RULE)
        sources.append("height: rule")
    if given.attitude_kp_Nm_rad is not None and given.attitude_kv_Nms_rad is not None:
        kp, kv = given.attitude_kp_Nm_rad, given.attitude_kv_Nms_rad
        sources.append("attitude: robot.yaml")
    else:
        inertia = centroidal_inertia_kgm2(robot, nominal_stance_configuration(robot, roles))
        rules = (ATTITUDE_GAIN_RULE, ATTITUDE_GAIN_RULE, YAW_GAIN_RULE)
        pairs = [_rule_gain(float(i), rule) for i, rule in zip(inertia, rules, strict=True)]
        kp = (pairs[0][0], pairs[1][0], pairs[2][0])
        kv = (pairs[0][1], pairs[1][1], pairs[2][1])
        sources.append("attitude: rule")
    return BalanceGains(height[0], height[1], kp, kv, ", ".join(sources))


def _rule_gain(inertia: float, rule: GainRule) -> tuple[float, float]:
    return (
        inertia * rule.omega_n_rad_s**2,
        2.0 * rule.damping_ratio * inertia * rule.omega_n_rad_s,
    )
