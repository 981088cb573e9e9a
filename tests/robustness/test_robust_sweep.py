"""Sweep executors: bad worker counts, bad or silent schedulers, Dask missing; all exit 2 fast."""

from __future__ import annotations

import socket
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from typer.testing import Result

from runpattern.sweep import MAX_SWEEP_CASES, SCHEDULER_CONNECT_TIMEOUT_S

Invoke = Callable[..., Result]
Refused = Callable[..., str]


def _sweep(cli: Invoke, spec: Path, out: Path, *extra: str) -> Result:
    return cli("sweep", str(spec), "--vary", "gait.speed=1,2", "--out", str(out), "-q", *extra)


@pytest.mark.parametrize("workers", ["-1", "0", "100000"])
def test_a_bad_worker_count_is_refused(
    workers: str,
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
) -> None:
    out = tmp_path / "sweep"
    refused(_sweep(cli, write_spec(), out, "--workers", workers), 2, f"--workers = {workers}")
    assert not out.exists()


@pytest.mark.parametrize(
    "address", ["not an address", "tcp://", "tcp://host", "tcp://host:99999", "http://h:8786"]
)
def test_a_malformed_scheduler_is_refused(
    address: str,
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
) -> None:
    out = tmp_path / "sweep"
    refused(_sweep(cli, write_spec(), out, "--scheduler", address), 2, "--scheduler", "tcp://HOST")
    assert not out.exists()


def _silent_port() -> int:
    """A local port where nothing listens (bound, then released)."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def test_a_scheduler_where_nothing_listens_is_refused_within_the_timeout(
    tmp_path: Path, cli: Invoke, refused: Refused, write_spec: Callable[..., Path]
) -> None:
    pytest.importorskip("dask.distributed")
    out = tmp_path / "sweep"
    address = f"tcp://127.0.0.1:{_silent_port()}"
    start = time.perf_counter()
    refused(_sweep(cli, write_spec(), out, "--scheduler", address), 2, address, "reachable")
    assert time.perf_counter() - start < SCHEDULER_CONNECT_TIMEOUT_S + 2.0
    assert not out.exists()


def test_without_dask_the_install_hint(
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # None in sys.modules makes `import dask.distributed` raise ImportError.
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    out = tmp_path / "sweep"
    for extra in (("--workers", "2"), ("--scheduler", "tcp://127.0.0.1:8786")):
        refused(_sweep(cli, write_spec(), out, *extra), 2, "pip install 'runpattern[cluster]'")
    assert not out.exists()


def test_workers_and_scheduler_together_are_refused(
    tmp_path: Path, cli: Invoke, refused: Refused, write_spec: Callable[..., Path]
) -> None:
    extra = ("--workers", "2", "--scheduler", "tcp://127.0.0.1:8786")
    refused(_sweep(cli, write_spec(), tmp_path / "s", *extra), 2, "--scheduler and --workers")


def test_a_grid_too_big_is_refused_before_expanding(
    tmp_path: Path, cli: Invoke, refused: Refused, write_spec: Callable[..., Path]
) -> None:
    values = ",".join(str(1 + k / 1000) for k in range(200))
    args = ["sweep", str(write_spec()), "--out", str(tmp_path / "s")]
    args += ["--vary", f"gait.speed={values}", "--vary", f"gait.leg_length={values}"]
    refused(cli(*args), 2, "--vary", "40000 cases", str(MAX_SWEEP_CASES))


def test_a_bad_case_is_named_before_any_work(
    tmp_path: Path, cli: Invoke, refused: Refused, write_spec: Callable[..., Path]
) -> None:
    args = [
        "sweep",
        str(write_spec()),
        "--vary",
        "gait.speed=1,1e308",
        "--out",
        str(tmp_path / "s"),
    ]
    refused(cli(*args), 2, "gait.speed = 1e+308", "case gait.speed=1e+308")
    assert not (tmp_path / "s").exists()
