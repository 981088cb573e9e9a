"""The paper's faithful mode: joint PD on the IK references (eq. 23), landing modification."""

from .landing import LandingModification, LandingTable, landing_table
from .pd import PaperPDController

__all__ = ["LandingModification", "LandingTable", "PaperPDController", "landing_table"]
