import dataclasses
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from runpattern.errors import ParameterError, SpecError
from runpattern.pattern.running import RunningProblem
from runpattern.pattern.walking import WalkingParameters
from runpattern.spec import (
    RunSpec,
    WalkSpec,
    load_spec,
    parameter_errors_as_spec_errors,
    parse_override,
    parse_spec,
    with_overrides,
)

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


def _table1() -> dict:
    return yaml.safe_load((CONFIGS / "hrp1_run.yaml").read_text())


def test_committed_spec_is_table1() -> None:
    spec = load_spec(CONFIGS / "hrp1_run.yaml")
    g = spec.gait
    assert (g.speed, g.support_time, g.flight_time, g.leg_length, g.speed_gain) == (
        3.3,
        0.18,
        0.12,
        0.521,
        0.24,
    )
    assert g.arm_swing_gain == -0.6
    assert spec.gravity == 9.81


def test_gravity_defaults_to_9_81() -> None:
    doc = _table1()
    del doc["gravity"]
    assert parse_spec(doc).gravity == 9.81


def _error(doc: dict) -> SpecError:
    with pytest.raises(SpecError) as info:
        parse_spec(doc).check()
    return info.value


def test_unknown_key_is_named_with_the_valid_ones() -> None:
    doc = _table1()
    doc["gait"]["suport_time"] = doc["gait"].pop("support_time")
    error = _error(doc)
    assert error.field == "gait.suport_time"
    assert "support_time" in str(error) and "unknown key" in str(error)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("support_time", -0.18),
        ("flight_time", 0.0),
        ("leg_length", -1.0),
        ("support_time", float("nan")),
        ("speed", float("inf")),
        ("speed", -1.0),
        ("support_time", "0.18"),
        ("flight_time", True),
    ],
)
def test_bad_values_name_key_and_value(key: str, value: object) -> None:
    doc = _table1()
    doc["gait"][key] = value
    error = _error(doc)
    assert error.field == f"gait.{key}"
    assert repr(value) in str(error)


def test_both_or_neither_gain() -> None:
    doc = _table1()
    doc["gait"]["step_eigenvalue"] = 0.0
    assert "exactly one" in str(_error(doc))
    del doc["gait"]["step_eigenvalue"], doc["gait"]["speed_gain"]
    assert "exactly one" in str(_error(doc))


def test_eigenvalue_gives_the_gain() -> None:
    doc = _table1()
    del doc["gait"]["speed_gain"]
    doc["gait"]["step_eigenvalue"] = 0.0
    solution = parse_spec(doc).running_problem().solve()
    assert solution.sagittal.step_eigenvalue == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("gain", [0.5, -0.1])
def test_gain_outside_stable_range(gain: float) -> None:
    doc = _table1()
    doc["gait"]["speed_gain"] = gain
    error = _error(doc)
    assert error.field == "gait.speed_gain" and error.value == gain
    assert "stable speed-gain range" in str(error)


def test_unstable_eigenvalue() -> None:
    doc = _table1()
    del doc["gait"]["speed_gain"]
    doc["gait"]["step_eigenvalue"] = 1.2
    assert _error(doc).field == "gait.step_eigenvalue"


def test_touchdown_offset_beyond_leg_length() -> None:
    doc = _table1()
    doc["gait"]["speed"] = 8.0  # offset ≈ 0.33·8·0.97 ≈ 2 m > 0.521 m
    error = _error(doc)
    assert error.field == "gait.speed" and "leg length" in str(error)


def test_duplicate_key_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "dup.yaml"
    path.write_text((CONFIGS / "hrp1_run.yaml").read_text() + "gravity: 1.6\n")
    with pytest.raises(SpecError, match="duplicate key"):
        load_spec(path)


def test_unsafe_yaml_tag_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "evil.yaml"
    path.write_text("gait: !!python/object/apply:os.system ['true']\n")
    with pytest.raises(SpecError, match="not valid YAML"):
        load_spec(path)


def test_not_a_mapping() -> None:
    with pytest.raises(SpecError, match="mapping"):
        parse_spec([1, 2])


def _walk() -> dict:
    return yaml.safe_load((CONFIGS / "hrp1_walk.yaml").read_text())


def test_walk_spec_builds_checked_parameters() -> None:
    params = parse_spec(_walk()).walking_parameters()
    assert params.speed_m_s == 0.5 and params.n_steps == 24
    assert params.sample_period_s == pytest.approx(1e-3)


@pytest.mark.parametrize(
    ("section", "key", "value", "field"),
    [
        ("gait", "speed", -0.5, "gait.speed"),
        ("gait", "step_period", 0.0, "gait.step_period"),
        ("gait", "double_support_ratio", 1.5, "gait.double_support_ratio"),
        ("gait", "steps", 1, "gait.steps"),
        ("gait", "ramp_steps", 3, "gait.ramp_steps"),
        ("preview", "window", 0.3, "preview.window"),
        ("preview", "weight_jerk", float("nan"), "preview.weight_jerk"),
        ("pattern", "hold_steps", 5, "pattern.hold_steps"),
    ],
)
def test_walk_spec_bad_values(section: str, key: str, value: object, field: str) -> None:
    doc = _walk()
    doc[section][key] = value
    with pytest.raises(SpecError) as info:
        parse_spec(doc).walking_parameters()
    assert info.value.field == field


def test_unknown_gait_kind_lists_the_kinds() -> None:
    doc = _walk()
    doc["gait"]["kind"] = "hop"
    with pytest.raises(SpecError, match="valid kinds: run, walk"):
        parse_spec(doc)


@settings(max_examples=25, deadline=None)
@given(
    speed=st.floats(0.0, 3.0),
    support=st.floats(0.1, 0.4),
    flight=st.floats(0.04, 0.2),
    leg=st.floats(0.45, 1.0),
    eigenvalue=st.floats(-0.9, 0.9),
)
def test_property_random_valid_specs_solve_consistently(
    speed: float, support: float, flight: float, leg: float, eigenvalue: float
) -> None:
    doc = {
        "gait": {
            "speed": speed,
            "support_time": support,
            "flight_time": flight,
            "leg_length": leg,
            "step_eigenvalue": eigenvalue,
        },
        "pattern": {"ramp_steps": 2, "hold_steps": 2},
    }
    spec = parse_spec(doc)
    try:
        spec.check()
    except SpecError as error:  # only the reach check may refuse a valid-looking spec
        assert error.field == "gait.speed"
        return
    assert isinstance(spec, RunSpec)
    solution = spec.running_problem().solve()
    for name, residual in solution.vertical.residuals().items():
        assert abs(residual) < 1e-10, name
    assert solution.sagittal.step_eigenvalue == pytest.approx(eigenvalue, abs=1e-9)
    low, high = solution.stable_gain_range_m_per_m_s
    assert low < solution.sagittal.speed_gain_m_per_m_s < high
    assert abs(solution.sagittal.touchdown_offset_m) < leg


def test_exponent_without_a_dot_is_a_number(tmp_path: Path) -> None:
    """YAML 1.1 would read 1e4 as a string; gains are written that way."""
    path = tmp_path / "gains.yaml"
    gait = (
        "gait: {speed: 1, support_time: 0.18, flight_time: 0.12, leg_length: 0.5, speed_gain: 0.2}"
    )
    path.write_text(gait + "\nsim:\n  gains: {knee: {kp: 1e4, kv: 1E2}}\n")
    gain = load_spec(path).sim.gains["knee"]
    assert (gain.kp, gain.kv) == (1e4, 100.0)


def _spec_field_exists(model: type, dotted: str) -> bool:
    """Whether a dotted spec key names a field of the spec model (sections followed)."""
    for part in dotted.split("."):
        field = model.model_fields.get(part)  # type: ignore[attr-defined]
        if field is None:
            return False
        model = field.annotation
    return True


@pytest.mark.parametrize(
    ("spec_model", "parameters"), [(RunSpec, RunningProblem), (WalkSpec, WalkingParameters)]
)
def test_every_parameter_has_one_spec_key(spec_model: type, parameters: type) -> None:
    keys = spec_model.PARAMETER_KEYS  # type: ignore[attr-defined]
    assert set(keys) == {f.name for f in dataclasses.fields(parameters)}
    for parameter, key in keys.items():
        assert _spec_field_exists(spec_model, key), (parameter, key)


def test_a_parameter_error_becomes_the_key_value_message() -> None:
    with pytest.raises(SpecError) as info, parameter_errors_as_spec_errors(RunSpec.PARAMETER_KEYS):
        raise ParameterError("flight_time_s", 1e-09, "must be a positive finite number")
    assert str(info.value) == "gait.flight_time = 1e-09: must be a positive finite number"
    assert (info.value.field, info.value.value) == ("gait.flight_time", 1e-09)


def test_the_running_spec_translates_the_pattern_error() -> None:
    doc = _table1()
    doc["gait"]["speed_gain"] = 0.5
    with pytest.raises(ParameterError) as library:
        parse_spec(doc).running_problem().check_constraints()  # type: ignore[union-attr]
    assert library.value.parameter == "speed_gain_m_per_m_s"
    with pytest.raises(SpecError) as translated:
        parse_spec(doc).solve_gait()
    assert str(translated.value) == f"gait.speed_gain = 0.5: {library.value.reason}"
    doc["gait"]["step_eigenvalue"] = 0.0
    assert _error(doc).field == "gait.speed_gain/gait.step_eigenvalue"


def test_the_walking_spec_translates_the_pattern_error() -> None:
    doc = _walk()
    doc["preview"]["window"] = 0.3
    spec = parse_spec(doc)
    assert isinstance(spec, WalkSpec)
    with pytest.raises(ParameterError) as library:  # the library's default step is 0.6 s too
        WalkingParameters(preview_window_s=0.3).check()
    assert library.value.parameter == "preview_window_s"
    with pytest.raises(SpecError) as translated:
        spec.solve_gait()
    assert str(translated.value) == f"preview.window = 0.3: {library.value.reason}"


def test_overrides_set_dotted_keys_on_a_copy() -> None:
    doc = _table1()
    changed = with_overrides(doc, [parse_override("sim.friction=0.7"), ("gait.speed", 2.0)])
    assert changed["sim"]["friction"] == 0.7 and changed["gait"]["speed"] == 2.0
    assert doc["gait"]["speed"] == 3.3
    with pytest.raises(SpecError, match="KEY=VALUE"):
        parse_override("sim.friction")
    with pytest.raises(SpecError, match="not a section"):
        with_overrides(doc, [("gait.speed.x", 1.0)])


def test_load_spec_applies_overrides(tmp_path: Path) -> None:
    spec = load_spec(CONFIGS / "hrp1_run.yaml", ["gait.speed=2", "sim.friction=0.7"])
    assert spec.gait.speed == 2 and spec.sim.friction == 0.7
    path = tmp_path / "list.yaml"
    path.write_text("- 1\n- 2\n")
    with pytest.raises(SpecError, match="the spec must be a YAML mapping"):
        load_spec(path)
