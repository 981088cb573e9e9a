"""One entry point from typed gait parameters to a solved pattern, whatever the gait kind."""

from __future__ import annotations

from dataclasses import dataclass

from .footsteps import FootstepPlan
from .running import RunningProblem, RunningSolution, generate_running_pattern
from .trajectory import Pattern
from .walking import WalkingParameters, footstep_plan, generate_walking_pattern, zmp_tracking

__all__ = ["GaitProblem", "GaitSolution", "solve_problem"]

#: What a gait is solved from: a running problem or the walking parameters.
GaitProblem = RunningProblem | WalkingParameters


@dataclass(frozen=True)
class GaitSolution:
    """A solved gait: its pattern and the solved parameters.

    Attributes:
        pattern: The sampled pattern.
        summary: Solved parameters, JSON-ready, units in the keys.
        gravity_m_s2: g used, in [m/s²].
        running: The running solution (pendulum, placement laws) of a run, else None.
    """

    pattern: Pattern
    summary: dict[str, object]
    gravity_m_s2: float
    running: RunningSolution | None = None


def _walking_summary(
    plan: FootstepPlan, max_zmp_error_m: float, rms_zmp_error_m: float
) -> dict[str, object]:
    return {
        "gait": "walk",
        "step_length_m": plan.step_length_m,
        "step_period_s": plan.step_period_s,
        "double_support_time_s": plan.double_support_time_s,
        "single_support_time_s": plan.single_support_time_s,
        "steps": len(plan.swing_side),
        "duration_s": plan.duration_s,
        "zmp_tracking_max_error_m": max_zmp_error_m,
        "zmp_tracking_rms_error_m": rms_zmp_error_m,
    }


def solve_problem(problem: GaitProblem) -> GaitSolution:
    """Solve a gait and sample its pattern.

    Args:
        problem: A running problem, or walking parameters (their height offset
            already set to the robot's CoM height minus the pattern's mass height).

    Raises:
        ParameterError: A parameter is out of range or a condition between
            parameters fails (stability, reach, timing); it names the parameter.
        PatternError: The pattern cannot be generated for another reason.
    """
    if isinstance(problem, RunningProblem):
        solution = problem.solve()
        summary = {"gait": "run", **solution.summary()}
        pattern = generate_running_pattern(solution)
        return GaitSolution(pattern, summary, problem.gravity_m_s2, solution)
    pattern = generate_walking_pattern(problem)
    tracking = zmp_tracking(pattern, problem)
    summary = _walking_summary(footstep_plan(problem), tracking.max_error_m, tracking.rms_error_m)
    return GaitSolution(pattern, summary, problem.gravity_m_s2)
