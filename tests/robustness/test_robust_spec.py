"""Hostile spec files and numbers: refused before any work, one line naming key and value."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml
from typer.testing import Result

from runpattern import spec as spec_module
from runpattern.errors import MAX_VALUE_CHARS, SpecError
from runpattern.spec import (
    MAX_SPEC_ALIASES,
    MAX_SPEC_BYTES,
    MEMORY_BUDGET_BYTES,
    load_spec,
    memory_estimate_bytes,
    parse_spec,
)

Invoke = Callable[..., Result]
Refused = Callable[..., str]
#: Wall time a refusal may take at most, in [s]: refusals come before any work.
REFUSAL_TIME_S = 5.0

WALK_DOCUMENT = {"gait": {"kind": "walk", "com_height": 0.8}}


def test_non_utf8_spec(tmp_path: Path, cli: Invoke, refused: Refused) -> None:
    path = tmp_path / "latin1.yaml"
    path.write_bytes("gait:\n  speed: 3.3 # vitesse désirée\n".encode("latin-1"))
    refused(cli("solve", str(path)), 2, str(path), "not UTF-8", "0xe9")


def test_broken_yaml_is_one_line(tmp_path: Path, cli: Invoke, refused: Refused) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text("gait: {speed: 3.3\npattern: [\n")
    refused(cli("solve", str(path)), 2, str(path), "not valid YAML", "line")


def _alias_bomb(levels: int, width: int) -> str:
    lines = ["a0: &a0 [" + ", ".join(["x"] * width) + "]"]
    for i in range(1, levels + 1):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * width) + "]")
    return "\n".join(lines) + "\ngait: {speed: 1}\n"


def test_an_alias_bomb_is_refused_by_its_alias_count(
    tmp_path: Path, cli: Invoke, refused: Refused
) -> None:
    path = tmp_path / "bomb.yaml"
    path.write_text(_alias_bomb(levels=8, width=9))  # 9**9 nodes if expanded
    start = time.perf_counter()
    message = refused(cli("solve", str(path)), 2, str(path), "aliases", str(MAX_SPEC_ALIASES))
    assert time.perf_counter() - start < REFUSAL_TIME_S
    assert len(message) < 300


def test_an_alias_bomb_under_the_alias_count_is_refused_by_its_expanded_size(
    tmp_path: Path, cli: Invoke, refused: Refused
) -> None:
    path = tmp_path / "bomb.yaml"
    path.write_text(_alias_bomb(levels=5, width=12))  # 60 aliases, 12**6 nodes expanded
    start = time.perf_counter()
    refused(cli("solve", str(path)), 2, str(path), "expands to over")
    assert time.perf_counter() - start < REFUSAL_TIME_S


def test_a_recursive_alias_is_refused(tmp_path: Path, cli: Invoke, refused: Refused) -> None:
    path = tmp_path / "loop.yaml"
    path.write_text("a: &x [1, *x]\ngait: {speed: 1}\n")
    refused(cli("solve", str(path)), 2, str(path), "refers to itself")


def test_a_huge_file_is_refused_unread(tmp_path: Path, cli: Invoke, refused: Refused) -> None:
    path = tmp_path / "huge.yaml"
    path.write_text("# " + "x" * MAX_SPEC_BYTES + "\n")
    refused(cli("solve", str(path)), 2, str(path), "larger than")


def test_a_huge_value_is_cut_in_the_message(
    tmp_path: Path, cli: Invoke, refused: Refused, write_spec: Callable[..., Path]
) -> None:
    path = write_spec(**{"gait.speed": "9" * 500_000})  # a string where a number belongs
    message = refused(cli("solve", str(path)), 2, "gait.speed")
    assert len(message) < MAX_VALUE_CHARS + 200
    nested = write_spec(**{"gait.speed": [list(range(k, k + 100)) for k in range(50)]})
    message = refused(cli("solve", str(nested)), 2, "gait.speed")
    assert len(message) < MAX_VALUE_CHARS + 200


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("gait.support_time", 1e308),
        ("gait.support_time", 1e-9),
        ("gait.flight_time", 1e3),
        ("gait.speed", 1e308),
        ("gait.leg_length", 1e308),
        ("gait.speed_gain", 1e308),
        ("gait.arm_swing_gain", -1e308),
        ("gait.step_width", 1e9),
        ("gait.swing_height", 1e9),
        ("gravity", 1e308),
        ("gravity", 1e-300),
        ("pattern.sample_rate", 1e7),
        ("pattern.sample_rate", 1e-3),
        ("pattern.hold_steps", 1_000_000),
        ("pattern.ramp_steps", 1_000_000),
        ("pattern.start_time", 1e308),
        ("sim.duration", 1e12),
        ("sim.dt", 1e-12),
        ("sim.log_rate", 1e9),
        ("sim.friction", 1e308),
        ("sim.fall_tilt", 1e3),
        ("sim.snapshots", 10**9),
        ("sim.gif_frames", 10**9),
        ("sim.solver_iterations", 10**9),
        ("sim.walk_attitude_kp", 1e308),
        ("sim.stabilised.gain_ramp", 1e308),
        ("sim.stabilised.speed_scale", 1e308),
    ],
)
def test_every_number_is_bounded_before_any_work(
    key: str,
    value: float,
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
) -> None:
    out = tmp_path / "out"
    start = time.perf_counter()
    result = cli("solve", str(write_spec(**{key: value})), "--out", str(out))
    refused(result, 2, key, repr(value) if isinstance(value, float) else str(value))
    assert time.perf_counter() - start < REFUSAL_TIME_S
    assert not out.exists()


def test_gains_are_bounded(write_spec: Callable[..., Path], cli: Invoke, refused: Refused) -> None:
    path = write_spec(**{"sim.gains": {"knee": {"kp": 1e12, "kv": 10.0}}})
    refused(cli("solve", str(path)), 2, "sim.gains.knee.kp = 1000000000000.0", "must be ≤ 1e+08")


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("gait.step_period", 1e308),
        ("gait.steps", 10**9),
        ("gait.com_height", 1e308),
        ("preview.window", 1e6),
        ("preview.weight_jerk", 1e-300),
        ("preview.weight_zmp_error", 1e300),
        ("pattern.start_time", 1e9),
    ],
)
def test_walk_numbers_are_bounded(key: str, value: float) -> None:
    section, name = key.split(".")
    document = {**WALK_DOCUMENT, section: {**WALK_DOCUMENT.get(section, {}), name: value}}
    with pytest.raises(SpecError) as caught:
        parse_spec(document)
    assert caught.value.field == key and caught.value.value == value


def test_the_pattern_memory_is_estimated_and_refused_before_allocation(
    write_spec: Callable[..., Path], cli: Invoke, refused: Refused
) -> None:
    # Each value within its own bound; together 3e6 samples.
    path = write_spec(**{"pattern.sample_rate": 10_000.0, "pattern.hold_steps": 1000})
    message = refused(cli("solve", str(path)), 2, "pattern.sample_rate", "GiB", "memory budget")
    assert "samples" in message


def test_the_log_memory_is_estimated_and_refused_before_allocation(
    write_spec: Callable[..., Path], cli: Invoke, refused: Refused
) -> None:
    path = write_spec(**{"sim.duration": 600.0, "sim.log_rate": 10_000.0})
    refused(cli("solve", str(path)), 2, "sim.duration", "600.0", "GiB", "log of 6e+05 rows")


def test_the_estimate_counts_what_the_run_allocates() -> None:
    table1 = parse_spec({**WALK_DOCUMENT})
    estimate = memory_estimate_bytes(table1)
    samples = table1.pattern_duration_estimate_s() * table1.pattern.sample_rate
    pattern_bytes, _ = estimate["pattern.sample_rate"]
    assert pattern_bytes == pytest.approx(
        samples * spec_module.PATTERN_COLUMNS_ESTIMATE * spec_module.BYTES_PER_CELL
    )
    assert max(b for b, _ in estimate.values()) < MEMORY_BUDGET_BYTES


def test_the_pattern_length_estimate_bounds_the_real_one(tmp_path: Path) -> None:
    spec = load_spec(Path(__file__).resolve().parents[2] / "configs" / "hrp1_run.yaml")
    pattern = spec.solve_gait().pattern
    assert pattern.time_s[-1] <= spec.pattern_duration_estimate_s()
    assert spec.pattern_duration_estimate_s() < 1.1 * pattern.time_s[-1]


def test_a_phase_too_short_for_the_sampling_blames_the_phase(
    write_spec: Callable[..., Path], cli: Invoke, refused: Refused
) -> None:
    path = write_spec(**{"gait.support_time": 0.02, "pattern.sample_rate": 100.0})
    refused(cli("solve", str(path)), 2, "gait.support_time = 0.02", "pattern.sample_rate = 100")


def test_a_sampling_error_of_the_walk_gives_the_rate_the_user_wrote() -> None:
    document = {**WALK_DOCUMENT, "pattern": {"sample_rate": 10.0}}
    with pytest.raises(SpecError) as caught:
        parse_spec(document).check()
    assert caught.value.field == "pattern.sample_rate"
    assert caught.value.value == pytest.approx(10.0)  # the rate [Hz], not the period


def test_solve_takes_set_overrides(
    write_spec: Callable[..., Path], cli: Invoke, refused: Refused
) -> None:
    refused(cli("solve", str(write_spec()), "--set", "gait.speed=1e308"), 2, "gait.speed")
    assert cli("solve", str(write_spec()), "--set", "gait.speed=2", "--json").exit_code == 0


def test_the_shipped_specs_are_within_every_bound() -> None:
    configs = Path(__file__).resolve().parents[2] / "configs"
    for path in sorted(configs.glob("*.yaml")):
        load_spec(path)
        assert yaml.safe_load(path.read_text())  # and plain YAML
