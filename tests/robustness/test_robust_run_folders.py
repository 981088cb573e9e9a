"""Run folders, references and options of ``report`` and ``figure8``, corrupted every way.

Each case is refused with one line naming the file (and the column, key or
value), exit 2, before any report file is written: ``--out`` is never created.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import Result

from runpattern.analysis import RunData, read_run

Invoke = Callable[..., Result]
Refused = Callable[..., str]


def _report(cli: Invoke, run: Path, walk: Path, out: Path, *extra: str) -> Result:
    return cli("report", str(run), "--baseline", str(walk), "--out", str(out), *extra)


def _cut_mid_row(log: Path) -> None:
    data = log.read_bytes()
    log.write_bytes(data[: len(data) - 40])


def _cut_at_a_row(log: Path) -> None:
    lines = log.read_text().splitlines(keepends=True)
    log.write_text("".join(lines[: len(lines) // 2]))


def _set_cell(column: str, value: str) -> Callable[[Path], None]:
    def corrupt(log: Path) -> None:
        table = pd.read_csv(log)
        table[column] = table[column].astype(object)
        table.loc[17, column] = value
        table.to_csv(log, index=False, lineterminator="\n")

    return corrupt


LOG_CORRUPTIONS: dict[str, tuple[Callable[[Path], None], tuple[str, ...]]] = {
    "cut mid-row": (_cut_mid_row, ("log.csv", "cut mid-row")),
    "cut at a row": (_cut_at_a_row, ("log.csv", "log_rows", "cut")),
    "NaN torque": (_set_cell("tau_l_knee", "nan"), ("tau_l_knee", "nan", "row 18")),
    "text torque": (_set_cell("tau_l_knee", "oops"), ("tau_l_knee", "'oops'", "row 18")),
    "text time": (_set_cell("t", "later"), ("column t", "'later'")),
    "inf speed": (_set_cell("dq_r_hip_pitch", "inf"), ("dq_r_hip_pitch", "not a finite number")),
    "empty": (lambda log: log.write_text(""), ("log.csv", "is empty")),
    "header only": (
        lambda log: log.write_text(log.read_text().partition("\n")[0] + "\n"),
        ("log.csv", "0 row(s)"),
    ),
    "short row": (
        lambda log: log.write_text(log.read_text().replace("\n", "\n1,2\n", 3)),
        ("log.csv", "line 2 has 2 fields, the header"),
    ),
    "too many fields": (
        lambda log: log.write_text(log.read_text().replace("\n", ",1,2,3\n", 5)),
        ("log.csv", "fields, the header"),
    ),
    "binary": (lambda log: log.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe"), ("not UTF-8",)),
    "a folder": (
        lambda log: (log.unlink(), log.mkdir()),  # type: ignore[func-returns-value]
        ("log.csv not found",),
    ),
}


@pytest.mark.parametrize("case", list(LOG_CORRUPTIONS))
@pytest.mark.parametrize("which", ["run", "baseline"])
def test_a_corrupted_log_is_refused_before_any_report_file(
    case: str,
    which: str,
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    run_dirs: tuple[Path, Path],
) -> None:
    corrupt, needles = LOG_CORRUPTIONS[case]
    run, walk = run_dirs
    corrupt((run if which == "run" else walk) / "log.csv")
    out = tmp_path / "report"
    refused(_report(cli, run, walk, out), 2, which, *needles)
    assert not out.exists()


SUMMARY_CORRUPTIONS: dict[str, tuple[Callable[[dict], object], tuple[str, ...]]] = {
    "null": (lambda doc: None, ("summary.json", "null", "not a JSON object")),
    "a list": (lambda doc: [doc], ("summary.json", "list", "not a JSON object")),
    "missing keys": (lambda doc: {"gait": "run"}, ("lacks the key(s)", "fell")),
    "fell a string": (lambda doc: {**doc, "fell": "no"}, ("fell = 'no'", "true or false")),
    "mass a string": (lambda doc: {**doc, "robot_mass_kg": "heavy"}, ("robot_mass_kg",)),
    "mass negative": (lambda doc: {**doc, "robot_mass_kg": -1}, ("robot_mass_kg = -1.0",)),
    "speed a list": (lambda doc: {**doc, "mean_speed_m_s": [1]}, ("mean_speed_m_s = [1]",)),
    "roles null": (lambda doc: {**doc, "joint_roles": None}, ("joint_roles",)),
    "rows lie": (lambda doc: {**doc, "log_rows": 10**6}, ("log_rows = 1000000", "cut")),
    "rows negative": (lambda doc: {**doc, "log_rows": -3}, ("log_rows = -3", "not a count")),
}


@pytest.mark.parametrize("case", list(SUMMARY_CORRUPTIONS))
def test_a_corrupted_summary_is_refused(
    case: str, tmp_path: Path, cli: Invoke, refused: Refused, run_dirs: tuple[Path, Path]
) -> None:
    change, needles = SUMMARY_CORRUPTIONS[case]
    run, walk = run_dirs
    summary = run / "summary.json"
    summary.write_text(json.dumps(change(json.loads(summary.read_text()))))
    out = tmp_path / "report"
    refused(_report(cli, run, walk, out), 2, "run", *needles)
    assert not out.exists()


def test_invalid_json_names_the_line(
    tmp_path: Path, cli: Invoke, refused: Refused, run_dirs: tuple[Path, Path]
) -> None:
    run, walk = run_dirs
    (run / "summary.json").write_text('{\n"fell": false,\n')
    refused(_report(cli, run, walk, tmp_path / "r"), 2, "summary.json", "not valid JSON", "line")
    (run / "summary.json").write_text("[" * 100_000)
    refused(_report(cli, run, walk, tmp_path / "r"), 2, "summary.json")


def test_an_older_run_without_log_rows_is_checked_by_its_steps(
    tmp_path: Path, make_run: Callable[..., RunData]
) -> None:
    """A run folder written before log_rows: its log must hold the steps its summary counts."""
    run = make_run(gait="run")
    log = run.log.copy()
    phase_time = (log["t"] % 0.5).to_numpy()
    log["contact_left"] = phase_time < 0.2
    log["contact_right"] = (phase_time >= 0.25) & (phase_time < 0.45)
    steps = int((log["contact_left"] & ~log["contact_left"].shift(fill_value=False)).sum()) + int(
        (log["contact_right"] & ~log["contact_right"].shift(fill_value=False)).sum()
    )
    folder = tmp_path / "old"
    folder.mkdir()
    summary = {**dict(run.summary), "steps": steps - 1}  # the first touchdown is at t = 0
    (folder / "summary.json").write_text(json.dumps(summary))
    log.to_csv(folder / "log.csv", index=False, lineterminator="\n")
    assert len(read_run(folder, "run").log) == len(log)
    half = log.iloc[: len(log) // 2]
    half.to_csv(folder / "log.csv", index=False, lineterminator="\n")
    with pytest.raises(Exception, match=r"touchdowns but summary\.json says steps"):
        read_run(folder, "run")


@pytest.mark.parametrize("rtol", ["-0.05", "nan", "inf", "-inf"])
def test_a_bad_rtol_is_refused_before_any_work(
    rtol: str, tmp_path: Path, cli: Invoke, refused: Refused, run_dirs: tuple[Path, Path]
) -> None:
    out = tmp_path / "report"
    reference = tmp_path / "ref.csv"
    reference.write_text("joint,side,quantity,value\nl_knee,left,peak_abs_torque_Nm,1.0\n")
    result = _report(cli, *run_dirs, out, "--check", str(reference), "--rtol", rtol)
    refused(result, 2, "--rtol", rtol.replace("-", "-"))
    assert not out.exists()


@pytest.mark.parametrize(
    ("content", "needles"),
    [
        (b"", ("not a requirements table",)),
        (b"a,b\n1,2\n", ("lacks the column(s)", "joint")),
        (b"joint,side,quantity,value\nl_knee,left,peak,abc\n", ("value = 'abc'", "row 2")),
        (b'joint,side\n"unclosed\n', ("not a requirements table",)),
        (b"\xff\xfe\x00binary", ("not a requirements table",)),
    ],
    ids=["empty", "wrong columns", "text value", "bad quoting", "binary"],
)
def test_a_malformed_reference_is_refused_before_any_report_file(
    content: bytes,
    needles: tuple[str, ...],
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    run_dirs: tuple[Path, Path],
) -> None:
    reference = tmp_path / "ref.csv"
    reference.write_bytes(content)
    out = tmp_path / "report"
    refused(_report(cli, *run_dirs, out, "--check", str(reference)), 2, "--check", *needles)
    assert not out.exists()


@pytest.mark.parametrize(
    ("extra", "needles"),
    [
        (("--window-start", "nan"), ("--window-start = nan",)),
        (("--window-end", "-1"), ("--window-end = -1.0",)),
        (("--window-start", "2", "--window-end", "1"), ("--window-end = 1.0", "after")),
    ],
)
def test_a_bad_window_is_refused(
    extra: tuple[str, ...],
    needles: tuple[str, ...],
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    run_dirs: tuple[Path, Path],
) -> None:
    out = tmp_path / "report"
    refused(_report(cli, *run_dirs, out, *extra), 2, *needles)
    assert not out.exists()


def test_a_fallen_run_names_the_flag_as_typed(
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    make_run: Callable[..., RunData],
    write_run: Callable[..., Path],
) -> None:
    write_run_directory = write_run
    run = write_run_directory(make_run(gait="run", fell=True, fall_time_s=2.0), tmp_path / "f")
    walk = write_run_directory(make_run(gait="walk", speed_m_s=0.5), tmp_path / "w")
    out = tmp_path / "report"
    refused(_report(cli, run, walk, out), 2, "--allow-fallen", "fell at t = 2.000 s")
    assert not out.exists()


def test_a_report_rewrite_replaces_its_files_and_keeps_the_figure8(
    tmp_path: Path, cli: Invoke, run_dirs: tuple[Path, Path]
) -> None:
    out = tmp_path / "report"
    out.mkdir()
    (out / "figure8.png").write_bytes(b"figure 8")
    (out / "speed.png").write_bytes(b"stale")
    result = _report(cli, *run_dirs, out)
    assert result.exit_code == 0, result.output
    assert (out / "figure8.png").read_bytes() == b"figure 8"
    assert (out / "speed.png").read_bytes()[:4] == b"\x89PNG"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".report")]


@pytest.mark.parametrize("case", ["cut mid-row", "empty", "binary", "text time"])
def test_figure8_refuses_a_corrupted_log(
    case: str, tmp_path: Path, cli: Invoke, refused: Refused, run_dirs: tuple[Path, Path]
) -> None:
    corrupt, _ = LOG_CORRUPTIONS[case]
    run, walk = run_dirs
    corrupt(run / "log.csv")
    out = tmp_path / "fig8.png"
    refused(cli("figure8", str(run), str(walk), "--out", str(out)), 2, "log.csv")
    assert not out.exists()
