"""SIGINT and SIGTERM, sent to a real ``runpattern`` process, during the work and the write.

The process runs the real CLI (``main``); the only change is a hook that says
where it is (it touches a file) and then waits there, so the signal lands in a
known phase. Afterwards the output is the old folder, intact, or nothing, and no
temporary or lock is left beside it.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

#: How long the child may take to reach its phase, in [s] (imports included).
READY_TIMEOUT_S = 60.0
#: How long the child may take to exit after the signal, in [s].
EXIT_TIMEOUT_S = 20.0

#: The child: the real CLI, with a pause in one phase (``work`` or ``write``).
CHILD = """
import sys, time
from pathlib import Path
ready = Path(sys.argv[1])
phase = sys.argv[2]

def pause(*args, **kwargs):
    ready.write_text("ready")
    time.sleep(120)

if phase == "work":
    import runpattern.spec as spec
    spec.solve_problem = pause
else:
    import runpattern.outputs as outputs
    real_write = outputs._write_tree
    def slow_write(root, files):
        real_write(root, dict(list(files.items())[:1]))  # half the folder
        pause()
    outputs._write_tree = slow_write

from runpattern.cli import main
main(sys.argv[3:])
"""


def _run_until_ready(tmp_path: Path, phase: str, args: list[str]) -> subprocess.Popen[str]:
    ready = tmp_path / "ready"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(ready), phase, *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + READY_TIMEOUT_S
    while not ready.exists():
        if child.poll() is not None or time.monotonic() > deadline:
            child.kill()
            out, err = child.communicate()
            pytest.fail(f"child never reached {phase}: {out}{err}")
        time.sleep(0.05)
    return child


def _leftovers(out: Path) -> list[str]:
    return sorted(p.name for p in out.parent.iterdir() if p.name.startswith(f".{out.name}"))


@pytest.mark.parametrize(
    ("signum", "phase", "existing"),
    [
        (signal.SIGINT, "work", False),
        (signal.SIGTERM, "work", True),
        (signal.SIGINT, "write", True),
        (signal.SIGTERM, "write", True),
        (signal.SIGTERM, "write", False),
    ],
    ids=["INT-work-new", "TERM-work-old", "INT-write-old", "TERM-write-old", "TERM-write-new"],
)
def test_a_signal_leaves_the_old_folder_or_nothing(
    signum: int,
    phase: str,
    existing: bool,
    tmp_path: Path,
    write_spec: object,
) -> None:
    spec = write_spec()  # type: ignore[operator]
    out = tmp_path / "pattern"
    if existing:
        out.mkdir()
        (out / "pattern.csv").write_text("old\n")
        (out / "solution.json").write_text("{}\n")
    child = _run_until_ready(tmp_path, phase, ["solve", str(spec), "--out", str(out), "-q"])
    child.send_signal(signum)
    stdout, stderr = child.communicate(timeout=EXIT_TIMEOUT_S)
    assert child.returncode == 128 + signum, stderr
    assert "Traceback" not in stdout + stderr
    assert stderr.strip().splitlines() == [
        f"interrupted ({signal.Signals(signum).name}); no output half-written"
    ]
    if existing:
        assert sorted(p.name for p in out.iterdir()) == ["pattern.csv", "solution.json"]
        assert (out / "pattern.csv").read_text() == "old\n"
    else:
        assert not out.exists()
    assert _leftovers(out) == []
