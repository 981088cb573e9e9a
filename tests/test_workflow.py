"""The spec → settings boundary and the workflow's checks before any physics."""

from __future__ import annotations

from pathlib import Path

import pytest

from runpattern.errors import SpecError
from runpattern.sim.controllers.gains import PDGain
from runpattern.sim.controllers.running import ArmSwingMode, StabilisedOptions
from runpattern.sim.controllers.walking import WalkStabiliserSettings
from runpattern.sim.settings import ControllerKind, SimulationSettings
from runpattern.spec import SimSpec, load_spec

ROOT = Path(__file__).resolve().parents[1]


def test_the_spec_defaults_are_the_library_defaults() -> None:
    settings = SimSpec().to_settings()
    assert settings == SimulationSettings()
    assert settings.controller.stabilised == StabilisedOptions()
    assert settings.controller.walk == WalkStabiliserSettings()


def test_spec_switches_reach_the_controller_settings() -> None:
    sim = SimSpec.model_validate(
        {
            "controller": "stabilised",
            "friction": 0.7,
            "dt": 5e-4,
            "log_rate": 500.0,
            "gains": {"knee": {"kp": 3e4, "kv": 300.0}, "l_hip_pitch": {"kp": 1.0, "kv": 0.1}},
            "stabilised": {"yaw_feedback": False, "arm_swing": "off", "gain_ramp": 0.0},
            "walk_cop_margin": 0.03,
        }
    )
    settings = sim.to_settings()
    controller, run = settings.controller, settings.run
    assert controller.kind is ControllerKind.STABILISED
    assert dict(controller.gains) == {"knee": PDGain(3e4, 300.0), "l_hip_pitch": PDGain(1.0, 0.1)}
    options = controller.stabilised
    assert options.yaw_feedback is False and options.trunk_moment is True
    assert options.arm_swing is ArmSwingMode.OFF
    assert options.gain_ramp_s == 0.0
    # The controller assumes the world's friction and compensates the modelled rotors.
    assert options.friction_coefficient == 0.7 == run.friction
    assert options.armature_scale == 1.0
    assert controller.walk.cop_margin_m == 0.03
    assert run.dt_s == 5e-4 and run.record_every == 4  # 500 rows/s at 2 kHz
    without_rotors = SimSpec.model_validate({"rotor_inertia": False}).to_settings()
    assert without_rotors.controller.stabilised.armature_scale == 0.0
    assert without_rotors.run.rotor_inertia is False


def test_a_bare_off_in_yaml_means_the_off_law(tmp_path: Path) -> None:
    """YAML 1.1 reads `arm_swing: off` as false; the spec takes the law it meant."""
    path = tmp_path / "spec.yaml"
    gait = (
        "gait: {speed: 1, support_time: 0.18, flight_time: 0.12, leg_length: 0.5, speed_gain: 0.2}"
    )
    path.write_text(gait + "\nsim:\n  controller: stabilised\n  stabilised:\n    arm_swing: off\n")
    settings = load_spec(path).sim.to_settings()
    assert settings.controller.stabilised.arm_swing is ArmSwingMode.OFF


def test_a_gain_key_naming_no_joint_is_refused_before_the_ik(tmp_path: Path) -> None:
    from runpattern.workflow import plan_simulation

    robot = ROOT / "robots" / "hrp1" / "robot.yaml"
    path = tmp_path / "spec.yaml"
    path.write_text(
        "gait: {speed: 1, support_time: 0.18, flight_time: 0.12, leg_length: 0.521,"
        " speed_gain: 0.2}\nsim:\n  gains: {tail: {kp: 1.0, kv: 0.1}}\n"
    )
    calls = []
    with pytest.raises(SpecError, match=r"^sim\.gains = \['tail'\]: gain key 'tail'"):
        plan_simulation(load_spec(path), path, robot, progress=lambda *a: calls.append(a))
    assert not calls  # refused before the inverse kinematics started


def test_a_walks_multibody_zmp_correction_is_applied_and_recorded() -> None:
    """HRP1's walk: both corrections kept; the references' multibody ZMP nears the plan."""
    from runpattern.spec import resolve_robot_path
    from runpattern.workflow import MULTIBODY_ZMP_ITERATIONS, plan_simulation

    path = ROOT / "configs" / "hrp1_walk.yaml"
    spec = load_spec(path, ["gait.steps=6"])
    plan = plan_simulation(spec, path, resolve_robot_path(spec, path))
    record = plan.zmp_correction
    assert record is not None
    assert record.asked == record.applied == MULTIBODY_ZMP_ITERATIONS
    # The uncorrected references of this deep-kneed robot miss the plan by centimetres;
    # the corrected ones by at most 10 mm (measured 3.5 mm on TALOS's whole walk).
    assert record.largest_error_before_m > 0.02
    assert record.largest_error_after_m < 0.01
    assert record.largest_error_after_m < record.largest_error_before_m / 4
