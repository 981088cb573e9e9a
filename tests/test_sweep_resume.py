"""An interrupted sweep resumes: a real process stopped by SIGINT mid-sweep, then rerun.

The grid is solve-only with one slow case (a 600-step pattern takes seconds to
sample), so the interrupt lands while that case runs, after the two fast ones
before it have been written.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml
from typer.testing import CliRunner

from runpattern.cli import EXIT_SIGINT, app
from runpattern.sweep import CASE_FILE, CASES_FOLDER

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "configs" / "hrp1_run.yaml"
#: The grid: two fast cases, one slow (600 held steps), one fast after it.
VARY = "pattern.hold_steps=2,3,600,4"
FAST_DONE = ("pattern.hold_steps=2", "pattern.hold_steps=3")
#: Longest wait for the fast cases to be written, in [s] (imports included).
WAIT_S = 60.0
POLL_S = 0.05

runner = CliRunner()


def _spec(tmp_path: Path) -> Path:
    doc = yaml.safe_load(SPEC.read_text())
    doc.pop("robot")
    doc["pattern"]["ramp_steps"] = 2
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(doc))
    return spec


def _finished(cases: Path) -> list[str]:
    if not cases.is_dir():
        return []
    return sorted(p.name for p in cases.iterdir() if (p / CASE_FILE).is_file())


def test_sigint_mid_sweep_then_rerun_resumes_and_gives_the_uninterrupted_table(
    tmp_path: Path,
) -> None:
    spec = _spec(tmp_path)
    out = tmp_path / "sweep"
    command = [sys.executable, "-c", "from runpattern.cli import main; main()"]
    args = ["sweep", str(spec), "--vary", VARY, "--quiet", "--out"]
    process = subprocess.Popen(
        [*command, *args, str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    deadline = time.monotonic() + WAIT_S
    while set(_finished(out / CASES_FOLDER)) < set(FAST_DONE):
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "the fast cases were never written"
        time.sleep(POLL_S)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=WAIT_S)
    assert process.returncode == EXIT_SIGINT, stderr
    assert "interrupted (SIGINT)" in stderr and "Traceback" not in stderr

    # No half-written case: only whole folders, no temporaries, no table yet.
    cases = out / CASES_FOLDER
    assert sorted(p.name for p in cases.iterdir()) == list(FAST_DONE)
    assert not (out / "sweep.csv").exists()
    for name in FAST_DONE:
        record = json.loads((cases / name / CASE_FILE).read_text())
        assert record["case_id"] == name and record["error"] == ""
    before = {name: os.stat(cases / name / CASE_FILE).st_mtime_ns for name in FAST_DONE}

    resumed = runner.invoke(app, [*args, str(out)])
    assert resumed.exit_code == 0, resumed.output
    after = {name: os.stat(cases / name / CASE_FILE).st_mtime_ns for name in FAST_DONE}
    assert after == before  # the finished cases were not run again
    assert len(_finished(cases)) == 4

    fresh = tmp_path / "fresh"
    uninterrupted = runner.invoke(app, [*args, str(fresh)])
    assert uninterrupted.exit_code == 0, uninterrupted.output
    assert (out / "sweep.csv").read_bytes() == (fresh / "sweep.csv").read_bytes()
