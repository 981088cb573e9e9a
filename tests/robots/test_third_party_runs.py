"""Short simulated runs of the third-party humanoids (URDFs unmodified, robot.yaml + specs only).

Each run is about 1 s of simulated time (the pattern starts at 0.5 s, so a few
steps): enough to load the robot (offset-frame soles, links without
``<inertial>``), build every controller part from the robot layer (roles, derived
gains, the sole) and run the stabilised controller into its first strides. The
long runs are ``make run-robots``.
"""

from __future__ import annotations

import functools
from pathlib import Path

import pytest

from runpattern.spec import load_spec, resolve_robot_path
from runpattern.workflow import plan_simulation, run_plan, summary_document

ROOT = Path(__file__).resolve().parents[2]
#: Simulated time of each short run in [s]: 0.5 s standing, then about 3 steps.
SHORT_RUN_S = 1.1
#: Mass given by the backend to each link without <inertial>, in [kg] (pinocchio: 0).
NEARLY_MASSLESS_KG = 1e-3


@functools.cache
def _short_run(name: str) -> dict[str, object]:
    path = ROOT / "configs" / f"{name}_run.yaml"
    spec = load_spec(path, [f"sim.duration={SHORT_RUN_S}", "sim.snapshots=0", "sim.gif_frames=0"])
    plan = plan_simulation(spec, path, resolve_robot_path(spec, path))
    return summary_document(plan, run_plan(plan))


@pytest.mark.parametrize("name", ["talos", "jvrc1"])
def test_a_third_party_robot_runs_its_first_steps_without_falling(name: str) -> None:
    summary = _short_run(name)
    assert summary["fell"] is False
    assert summary["steps"] >= 2  # touchdowns after the start
    # pybullet's mass equals pinocchio's but for 1 g per link without <inertial>.
    extra = NEARLY_MASSLESS_KG * len(summary["massless_links"])
    assert summary["robot_mass_kg"] == pytest.approx(
        summary["robot_mass_pinocchio_kg"] + extra, abs=1e-9
    )
    # No actuator table: the rotor model was asked for and is said not to be there.
    assert summary["rotor_inertia"] is True
    assert summary["rotor_inertia_modelled"] is False


def test_jvrc1s_offset_frame_soles_and_roles_from_its_axes_reach_the_summary() -> None:
    # JVRC-1's soles are {parent, offset_m} frames: pybullet reads the parent link.
    summary = _short_run("jvrc1")
    roles = summary["joint_roles"]
    assert roles["L_HIP_P"] == {"role": "hip_pitch", "side": "left"}
    assert roles["R_ANKLE_R"] == {"role": "ankle_roll", "side": "right"}
    assert "base_link" in summary["massless_links"]  # its root link has no <inertial>


def test_g1_runs_its_first_steps_with_the_rotors_of_its_actuator_table() -> None:
    # G1 names actuators.yaml (the URDF carries no rotor inertia; without it it fell).
    summary = _short_run("g1")
    assert summary["fell"] is False
    assert summary["steps"] >= 2  # touchdowns after the start
    extra = NEARLY_MASSLESS_KG * len(summary["massless_links"])
    assert summary["robot_mass_kg"] == pytest.approx(
        summary["robot_mass_pinocchio_kg"] + extra, abs=1e-9
    )
    assert summary["rotor_inertia"] is True
    assert summary["rotor_inertia_modelled"] is True
    assert str(summary["actuators"]).endswith("robots/g1/actuators.yaml")
