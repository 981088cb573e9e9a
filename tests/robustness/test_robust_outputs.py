"""``--out`` of every writing command: checked before any work, locked, written as a whole."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import pytest
from typer.testing import Result

import runpattern.spec
from runpattern import outputs
from runpattern.errors import OutputError, ParameterError
from runpattern.outputs import (
    PATTERN_FOLDER,
    RUN_FOLDER,
    check_output_folder,
    output_lock,
    replace_folder,
)

Invoke = Callable[..., Result]
Refused = Callable[..., str]


def _siblings(folder: Path) -> list[str]:
    """Hidden temporaries or locks left beside ``folder`` (there must be none)."""
    return sorted(p.name for p in folder.parent.iterdir() if p.name.startswith(f".{folder.name}"))


def _commands(spec: Path, run_dirs: tuple[Path, Path], out: Path) -> dict[str, list[str]]:
    run, walk = run_dirs
    return {
        "solve": ["solve", str(spec), "--out", str(out)],
        "simulate": ["simulate", str(spec), "--out", str(out)],
        "report": ["report", str(run), "--baseline", str(walk), "--out", str(out)],
        "sweep": ["sweep", str(spec), "--vary", "gait.speed=1,2", "--out", str(out)],
    }


@pytest.mark.parametrize("command", ["solve", "simulate", "report", "sweep"])
def test_an_out_that_is_a_file_is_refused_before_any_work(
    command: str,
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
    run_dirs: tuple[Path, Path],
) -> None:
    out = tmp_path / "taken"
    out.write_text("mine\n")
    result = cli(*_commands(write_spec(), run_dirs, out)[command])
    refused(result, 2, "--out", str(out), "not a folder")
    assert out.read_text() == "mine\n"
    assert _siblings(out) == []


@pytest.mark.parametrize("command", ["solve", "simulate", "report", "sweep"])
def test_an_out_below_a_file_is_refused(
    command: str,
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
    run_dirs: tuple[Path, Path],
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    out = blocker / "sub" / "out"
    result = cli(*_commands(write_spec(), run_dirs, out)[command])
    refused(result, 2, "--out", "is a file, not a folder")


def test_figure8_out_checked_first(
    tmp_path: Path, cli: Invoke, refused: Refused, run_dirs: tuple[Path, Path]
) -> None:
    run, walk = run_dirs
    result = cli("figure8", str(run), str(walk), "--out", str(tmp_path))
    refused(result, 2, "--out", "is a folder")
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = cli("figure8", str(run), str(walk), "--out", str(blocker / "fig.png"))
    refused(result, 2, "--out", "is a file, not a folder")


def test_an_unwritable_place_is_refused(
    tmp_path: Path, cli: Invoke, refused: Refused, write_spec: Callable[..., Path]
) -> None:
    # /proc refuses new entries even to root, which chmod cannot show.
    result = cli("solve", str(write_spec()), "--out", "/proc/runpattern-test/out")
    refused(result, 2, "--out", "cannot write in /proc")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_folder_is_refused(
    tmp_path: Path, cli: Invoke, refused: Refused, write_spec: Callable[..., Path]
) -> None:
    locked = tmp_path / "ro"
    locked.mkdir(mode=0o555)
    result = cli("solve", str(write_spec()), "--out", str(locked / "out"))
    refused(result, 2, "--out", "cannot write")


@pytest.mark.parametrize(
    ("marker", "kind", "command"),
    [
        ("summary.json", "run", "solve"),
        ("requirements.csv", "report", "simulate"),
        ("pattern.csv", "pattern", "report"),
        ("sweep.csv", "sweep", "solve"),
        ("log.csv", "run", "sweep"),
    ],
)
def test_a_folder_of_another_kind_is_refused(
    marker: str,
    kind: str,
    command: str,
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
    run_dirs: tuple[Path, Path],
) -> None:
    out = tmp_path / "other"
    out.mkdir()
    (out / marker).write_text("theirs\n")
    result = cli(*_commands(write_spec(), run_dirs, out)[command])
    refused(result, 2, "--out", f"holds a {kind}", marker)
    assert [p.name for p in out.iterdir()] == [marker]
    assert (out / marker).read_text() == "theirs\n"


def test_a_second_writer_fails_fast_naming_the_holder(
    tmp_path: Path, cli: Invoke, refused: Refused, write_spec: Callable[..., Path]
) -> None:
    out = tmp_path / "pattern"
    with output_lock(out, "runpattern solve (test holder)"):
        result = cli("solve", str(write_spec()), "--out", str(out))
        refused(result, 2, "--out", "being written by another process", f"pid {os.getpid()}")
    assert not out.exists()
    assert _siblings(out) == []  # the lock file goes with its holder
    assert cli("solve", str(write_spec()), "--out", str(out), "-q").exit_code == 0


def test_rewriting_a_folder_drops_the_old_files_and_keeps_foreign_ones(tmp_path: Path) -> None:
    out = tmp_path / "run"
    with output_lock(out, "test"):
        replace_folder(out, RUN_FOLDER, {"log.csv": b"old\n", "frames/frame_00.png": b"old"})
    (out / "notes.txt").write_text("keep me\n")
    with output_lock(out, "test"):
        replace_folder(out, RUN_FOLDER, {"log.csv": b"new\n", "summary.json": b"{}\n"})
    assert sorted(p.name for p in out.iterdir()) == ["log.csv", "notes.txt", "summary.json"]
    assert (out / "log.csv").read_bytes() == b"new\n"
    assert (out / "notes.txt").read_text() == "keep me\n"
    assert _siblings(out) == []


def test_an_interrupt_while_writing_leaves_the_old_folder_whole(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "run"
    replace_folder(out, RUN_FOLDER, {"log.csv": b"old\n", "summary.json": b"{}\n"})
    real_write = outputs._write_tree

    def interrupted(root: Path, files: dict[str, bytes]) -> list[Path]:
        real_write(root, dict(list(files.items())[:1]))
        raise KeyboardInterrupt

    monkeypatch.setattr(outputs, "_write_tree", interrupted)
    with pytest.raises(KeyboardInterrupt):
        replace_folder(out, RUN_FOLDER, {"log.csv": b"new\n", "summary.json": b'{"a": 1}\n'})
    assert (out / "log.csv").read_bytes() == b"old\n"
    assert (out / "summary.json").read_bytes() == b"{}\n"
    assert _siblings(out) == []


def test_the_next_writer_undoes_what_a_killed_one_left(tmp_path: Path) -> None:
    out = tmp_path / "run"
    # Killed (SIGKILL) between the two renames of a swap: the old folder is aside,
    # the new one half-written.
    (tmp_path / ".run.old-abc").mkdir()
    (tmp_path / ".run.old-abc" / "log.csv").write_bytes(b"old\n")
    (tmp_path / ".run.tmp-def").mkdir()
    with output_lock(out, "test"):
        outputs._recover(out)
    assert (out / "log.csv").read_bytes() == b"old\n"
    assert _siblings(out) == []


def test_a_symlink_loop_out_is_one_line(
    tmp_path: Path, cli: Invoke, refused: Refused, write_spec: Callable[..., Path]
) -> None:
    loop = tmp_path / "loop"
    loop.symlink_to(loop)
    refused(cli("solve", str(write_spec()), "--out", str(loop)), 2, "--out")


def test_check_output_folder_accepts_new_empty_and_same_kind(tmp_path: Path) -> None:
    check_output_folder(tmp_path / "new" / "deeper", PATTERN_FOLDER)
    assert not (tmp_path / "new").exists()  # checking creates nothing
    (tmp_path / "empty").mkdir()
    check_output_folder(tmp_path / "empty", PATTERN_FOLDER)
    (tmp_path / "empty" / "pattern.csv").write_text("t\n")
    check_output_folder(tmp_path / "empty", PATTERN_FOLDER)
    with pytest.raises(OutputError, match="holds a pattern"):
        check_output_folder(tmp_path / "empty", RUN_FOLDER)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty"]  # no probe left


def test_a_failure_after_the_lock_leaves_no_folder_behind(
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def unreachable(problem: object) -> object:
        raise ParameterError("speed_m_s", 3.3, "touchdown offset exceeds the leg length")

    monkeypatch.setattr(runpattern.spec, "solve_problem", unreachable)
    out = tmp_path / "new" / "deeper" / "out"
    refused(cli("solve", str(write_spec()), "--out", str(out)), 2, "gait.speed = 3.3")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["spec.yaml"]
