"""The paper's faithful controller: independent joint PD on the IK references (eq. 23).

τ = k_p (θ_d − θ) + k_v (θ̇_d − θ̇), per joint, with (θ_d, θ̇_d) from inverse
kinematics of the pattern. The gains come per joint from
:func:`~runpattern.sim.controllers.gains.resolve_gains` (by role, see
docs/controller.md, "Gains").
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

from ...backend import BaseState, FootContacts
from ..base import Controller, JointReferences
from ..gains import PDGain
from .landing import LandingModification, landing_table

if TYPE_CHECKING:
    from runpattern.kinematics.leg_ik import LegIK

__all__ = ["PaperPDController"]

FloatArray = NDArray[np.float64]


class PaperPDController(Controller):
    """Joint PD tracking of precomputed references, eq. 23.

    Args:
        gains: Gains per joint name; every actuated joint needs one.
        landing_legs: Leg IK (left, right) to apply the paper's landing modification
            (Figure 9, :mod:`.landing`); None tracks the plan unmodified.
        gravity_m_s2: g in [m/s²] for the landing modification's flight prediction.
    """

    name = "paper_pd"

    def __init__(
        self,
        gains: Mapping[str, PDGain],
        landing_legs: Sequence[LegIK] | None = None,
        gravity_m_s2: float = 9.81,
    ) -> None:
        self._gains = dict(gains)
        self._landing_legs = tuple(landing_legs) if landing_legs is not None else None
        self._gravity_m_s2 = gravity_m_s2
        self.landing: LandingModification | None = None
        self.kp_Nm_rad = np.zeros(0)
        self.kv_Nms_rad = np.zeros(0)
        self._q_ref = np.zeros((0, 0))
        self._dq_ref = np.zeros((0, 0))
        self._dt_s = 0.0

    def reset(self, references: JointReferences, dt_s: float) -> None:
        """Take the references (on the dt_s grid) and order the gains like the joints."""
        missing = [name for name in references.joint_names if name not in self._gains]
        if missing:
            raise SimulationError(f"no PD gains for joints {missing}; given: {sorted(self._gains)}")
        if abs(references.dt_s - dt_s) > 1e-12:
            raise SimulationError(
                f"references sampled every {references.dt_s} s, controller steps {dt_s} s: "
                "resample them first"
            )
        names = references.joint_names
        self.kp_Nm_rad = np.array([self._gains[n].kp_Nm_rad for n in names])
        self.kv_Nms_rad = np.array([self._gains[n].kv_Nms_rad for n in names])
        self._q_ref = references.q_ref_rad
        self._dq_ref = references.dq_ref_rad_s
        self._dt_s = dt_s
        if self._landing_legs is not None:
            table = landing_table(references, self._landing_legs)
            self.landing = LandingModification(table, self._landing_legs, dt_s, self._gravity_m_s2)

    def torques(
        self,
        t: float,
        q: FloatArray,
        dq: FloatArray,
        base_state: BaseState,
        contacts: FootContacts,
    ) -> FloatArray:
        """τ = kp·(q_ref − q) + kv·(dq_ref − dq) at the step nearest t (eq. 23)."""
        k = min(round(t / self._dt_s), self._q_ref.shape[0] - 1)
        q_ref, dq_ref = self._q_ref[k], self._dq_ref[k]
        if self.landing is not None:
            q_ref, dq_ref = self.landing.modify(k, t, base_state, contacts, q_ref, dq_ref)
        return self.kp_Nm_rad * (q_ref - q) + self.kv_Nms_rad * (dq_ref - dq)
