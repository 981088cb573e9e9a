"""The run log's two formats: Parquet by default, CSV on request, both read back the same."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from runpattern.analysis import read_log, read_run
from runpattern.cli import app
from runpattern.errors import ReportError
from runpattern.outputs import RUN_FOLDER, LogFormat, log_file, parquet_bytes, replace_folder

pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")

ROOT = Path(__file__).resolve().parents[1]
runner = CliRunner()
#: Largest difference between a CSV log read back and the full-precision Parquet one:
#: CSV holds 9 significant digits, so half a unit in the 9th digit, relative.
CSV_RELATIVE_TOLERANCE = 5e-9


def _spec(tmp_path: Path) -> Path:
    doc = yaml.safe_load((ROOT / "configs" / "hrp1_run.yaml").read_text())
    doc["robot"] = str(ROOT / "robots" / "hrp1" / "robot.yaml")
    doc["gait"]["speed"] = 0.0  # hopping in place
    doc["pattern"].update({"ramp_steps": 1, "hold_steps": 1})
    doc["sim"] = {"controller": "paper_pd", "duration": 0.2, "snapshots": 0, "gif_frames": 0}
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def _simulate(spec: Path, out: Path, *options: str) -> None:
    result = runner.invoke(app, ["simulate", str(spec), "--out", str(out), "-q", *options])
    assert result.exit_code == 0, result.output


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The same short hop simulated twice as Parquet and once as CSV."""
    folder = tmp_path_factory.mktemp("log_format")
    spec = _spec(folder)
    outs = {name: folder / name for name in ("parquet_a", "parquet_b", "csv")}
    _simulate(spec, outs["parquet_a"])
    _simulate(spec, outs["parquet_b"], "--log-format", "parquet")
    _simulate(spec, outs["csv"], "--log-format", "csv")
    return outs


def test_parquet_is_the_default_and_csv_on_request(runs: dict[str, Path]) -> None:
    assert (runs["parquet_a"] / "log.parquet").is_file()
    assert not (runs["parquet_a"] / "log.csv").exists()
    assert (runs["csv"] / "log.csv").is_file()
    assert not (runs["csv"] / "log.parquet").exists()


def test_same_spec_gives_byte_identical_parquet(runs: dict[str, Path]) -> None:
    a = (runs["parquet_a"] / "log.parquet").read_bytes()
    assert a[:4] == b"PAR1" and a == (runs["parquet_b"] / "log.parquet").read_bytes()


def test_both_formats_read_back_as_the_same_table(runs: dict[str, Path]) -> None:
    parquet, csv = read_log(runs["parquet_a"]), read_log(runs["csv"])
    assert list(parquet.columns) == list(csv.columns)
    # Parquet keeps the recorder's float64 everywhere; CSV reads all-zero columns as integers.
    numeric = [c for c in parquet.columns if pd.api.types.is_float_dtype(parquet[c])]
    assert len(numeric) == len(parquet.columns) - 3  # all but phase and the two contacts
    np.testing.assert_allclose(
        csv[numeric].to_numpy(float),
        parquet[numeric].to_numpy(),
        rtol=CSV_RELATIVE_TOLERANCE,
        atol=0,
    )
    for column in ("phase", "contact_left", "contact_right"):
        assert (parquet[column] == csv[column]).all(), column
    # The analysis reads both into the same run data: same rows, same summary.
    assert len(read_run(runs["parquet_a"], "run").log) == len(read_run(runs["csv"], "run").log)


def test_parquet_keeps_full_float_precision() -> None:
    frame = pd.DataFrame({"t": [0.0, 1e-3], "x": [np.pi, -1.0 / 3.0], "phase": ["flight", "x"]})
    frame["contact_left"] = [True, False]
    _, content = log_file(frame, LogFormat.PARQUET)
    assert content == parquet_bytes(frame.copy())  # deterministic, whatever the object
    back = pq.read_table(pa.BufferReader(content)).to_pandas()
    assert back["x"].tolist() == [np.pi, -1.0 / 3.0]  # bit for bit
    assert back["contact_left"].dtype == bool
    assert pq.read_metadata(pa.BufferReader(content)).metadata is None  # no pandas metadata


def test_rewrite_in_the_other_format_leaves_one_log(tmp_path: Path, runs: dict[str, Path]) -> None:
    out = tmp_path / "run"
    files = {p.name: p.read_bytes() for p in runs["csv"].iterdir() if p.is_file()}
    replace_folder(out, RUN_FOLDER, files)
    parquet = {p.name: p.read_bytes() for p in runs["parquet_a"].iterdir() if p.is_file()}
    replace_folder(out, RUN_FOLDER, parquet)
    assert sorted(p.name for p in out.iterdir() if p.name.startswith("log.")) == ["log.parquet"]


def test_a_folder_with_both_logs_is_refused(tmp_path: Path, runs: dict[str, Path]) -> None:
    out = tmp_path / "both"
    out.mkdir()
    for source, name in ((runs["csv"], "log.csv"), (runs["parquet_a"], "log.parquet")):
        (out / name).write_bytes((source / name).read_bytes())
    (out / "summary.json").write_bytes((runs["csv"] / "summary.json").read_bytes())
    with pytest.raises(ReportError, match=r"both log\.parquet and log\.csv"):
        read_run(out, "run")


@pytest.mark.parametrize(
    "damage",
    [
        lambda raw: raw[: len(raw) // 2],  # cut mid-file (an interrupted copy)
        lambda raw: b"",
        lambda raw: b"t,x\n0,1\n",  # CSV under the Parquet name
    ],
    ids=["cut", "empty", "not parquet"],
)
def test_a_damaged_parquet_log_is_one_line_naming_the_file(tmp_path, runs, damage) -> None:
    out = tmp_path / "damaged"
    out.mkdir()
    raw = (runs["parquet_a"] / "log.parquet").read_bytes()
    (out / "log.parquet").write_bytes(damage(raw))
    (out / "summary.json").write_bytes((runs["parquet_a"] / "summary.json").read_bytes())
    with pytest.raises(ReportError, match=r"log\.parquet") as error:
        read_run(out, "run")
    assert "\n" not in str(error.value)


def test_summary_counts_the_rows_of_either_log(runs: dict[str, Path]) -> None:
    for name in ("parquet_a", "csv"):
        summary = json.loads((runs[name] / "summary.json").read_text())
        assert summary["log_rows"] == len(read_log(runs[name]))


def test_unknown_log_format_is_bad_input(tmp_path: Path) -> None:
    out = tmp_path / "x"
    result = runner.invoke(
        app, ["simulate", str(_spec(tmp_path)), "--out", str(out), "--log-format", "xml"]
    )
    assert result.exit_code == 2
    assert "--log-format 'xml'" in result.stderr and "parquet, csv" in result.stderr
    assert not out.exists()
