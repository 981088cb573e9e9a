"""Parameter sweeps: many speeds and gaits, on one machine or a Dask cluster.

A sweep is a base spec document plus a grid of overrides (dotted keys such as
``gait.speed``); every case is validated before any work is submitted, then
each case is solved — and, if asked, simulated — independently, so the cases
map onto any executor: the built-in serial map, or a Dask client's
``map``/``gather`` (a local cluster or a remote scheduler); :func:`case_mapper`
owns the Dask cluster's life cycle. Each case returns one flat row; nothing
here writes files.
"""

from __future__ import annotations

import contextlib
import copy
import itertools
import math
import re
import socket
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from .errors import ClusterError, RunpatternError, SpecError
from .spec import GaitSpec, parse_spec, read_spec_document, read_spec_scalar, with_overrides

__all__ = [
    "MAX_LOCAL_WORKERS",
    "MAX_SWEEP_CASES",
    "SCHEDULER_CONNECT_TIMEOUT_S",
    "SWEEP_FLOAT_FORMAT",
    "CaseFunction",
    "Mapper",
    "SweepCase",
    "SweepPlan",
    "SweepProgress",
    "case_mapper",
    "check_cases",
    "check_executor",
    "expand_grid",
    "import_dask_distributed",
    "parse_value",
    "parse_vary",
    "plan_sweep",
    "run_case",
    "run_sweep",
    "serial_map",
    "sweep_rows",
    "sweep_table",
]

#: Float format of sweep.csv: 6 significant digits.
SWEEP_FLOAT_FORMAT = "%.6g"

#: How long to wait for a Dask scheduler to answer, in [s].
SCHEDULER_CONNECT_TIMEOUT_S = 5.0
#: Most cases of one sweep's grid (each is validated before any work).
MAX_SWEEP_CASES = 10_000
#: Most local Dask worker processes a sweep starts.
MAX_LOCAL_WORKERS = 256
#: A Dask scheduler address: PROTOCOL://HOST:PORT.
_SCHEDULER_ADDRESS = re.compile(
    r"^(?P<protocol>tcp|tls)://(?P<host>[^\s:/]+|\[[0-9a-fA-F:]+\]):(?P<port>\d{1,5})$"
)
#: Install hint for the optional Dask dependency.
CLUSTER_INSTALL_HINT = "pip install 'runpattern[cluster]'"

#: Summary fields a simulated case reports.
SIM_FIELDS = (
    "fell",
    "fall_time_s",
    "steps",
    "steps_after_target",
    "mean_speed_m_s",
    "heading_drift_deg",
    "mean_flight_time_s",
    "mean_support_time_s",
    "grf_mean_over_mg",
    "slip_m",
    "mode",
)
#: Solution fields a running case reports.
SOLVE_FIELDS = (
    "alpha_m",
    "omega_rad_s",
    "k_xdot",
    "step_eigenvalue",
    "steady_speed_m_s",
    "touchdown_x_m",
    "peak_force_over_mg",
)
#: Joint roles whose peaks a simulated case reports (the paper's Table 2).
PEAK_ROLES = ("hip_pitch", "knee", "ankle_pitch")


@dataclass(frozen=True)
class SweepCase:
    """One point of the grid.

    Attributes:
        overrides: Dotted spec key → value, e.g. ``{"gait.speed": 2.0}``.
    """

    overrides: tuple[tuple[str, object], ...]

    def label(self) -> str:
        """A readable name, e.g. ``gait.speed=2.0``."""
        return ",".join(f"{key}={value}" for key, value in self.overrides) or "base"

    def apply(self, document: Mapping[str, Any]) -> dict[str, Any]:
        """A copy of the spec document with the overrides set.

        Raises:
            SpecError: A key's parent is not a mapping.
        """
        return with_overrides(document, self.overrides)


def parse_vary(text: str) -> tuple[str, list[object]]:
    """``gait.speed=1,2,3.3`` → ("gait.speed", [1.0, 2.0, 3.3]) (numbers where they parse).

    Raises:
        SpecError: The text is not KEY=V1,V2,...
    """
    key, sep, values = text.partition("=")
    if not sep or not key or not values:
        raise SpecError("--vary", text, "expected KEY=VALUE[,VALUE...], e.g. gait.speed=1,2,3")
    return key.strip(), [parse_value(v.strip()) for v in values.split(",")]


def parse_value(text: str) -> object:
    """A command-line value as YAML would read it: 2 → int, 0.5 → float, true → bool.

    Raises:
        SpecError: The text is not a valid YAML scalar.
    """
    return read_spec_scalar(text)


def expand_grid(varies: Sequence[tuple[str, Sequence[object]]]) -> list[SweepCase]:
    """The cartesian product of the varied keys, in the order given."""
    if not varies:
        return [SweepCase(())]
    keys = [key for key, _ in varies]
    return [
        SweepCase(tuple(zip(keys, values, strict=True)))
        for values in itertools.product(*(values for _, values in varies))
    ]


def check_cases(document: Mapping[str, Any], cases: Iterable[SweepCase]) -> list[GaitSpec]:
    """Validate every case (keys, values, stability, reach) before any work.

    Raises:
        SpecError: Naming the case, the key and the value of the first bad one.
    """
    specs = []
    for case in cases:
        try:
            spec = parse_spec(case.apply(document))
            spec.check()
        except SpecError as error:
            raise SpecError(
                error.field, error.value, f"{error.reason} (case {case.label()})"
            ) from None
        specs.append(spec)
    return specs


def run_case(
    document: Mapping[str, Any],
    case: SweepCase,
    spec_path: Path,
    simulate: bool,
) -> dict[str, object]:
    """Solve (and optionally simulate) one case; errors become a row, not an exception.

    Runs in a worker: it imports what it needs and returns plain data.
    """
    row: dict[str, object] = {key: value for key, value in case.overrides}
    row["case"] = case.label()
    try:
        spec = parse_spec(case.apply(document))
        row |= _solve_fields(spec)
        if simulate:
            row |= _simulate_fields(spec, spec_path)
        row["error"] = ""
    except RunpatternError as error:
        row["error"] = str(error)
    return row


def _solve_fields(spec: GaitSpec) -> dict[str, object]:
    summary = spec.solve_gait().summary
    return {key: summary[key] for key in SOLVE_FIELDS if key in summary}


def _simulate_fields(spec: GaitSpec, spec_path: Path) -> dict[str, object]:
    from .analysis import RunData, joint_metrics, steady_state_window
    from .spec import resolve_robot_path
    from .workflow import plan_simulation, run_plan, summary_document

    plan = plan_simulation(spec, spec_path, resolve_robot_path(spec, spec_path))
    result = run_plan(plan)
    summary = summary_document(plan, result)
    fields: dict[str, object] = {key: summary.get(key) for key in SIM_FIELDS}
    try:
        run = RunData.from_frames(result.log, summary)
        metrics = joint_metrics(run, steady_state_window(run))
    except RunpatternError:
        return fields  # too short or fallen before a steady window: no peaks
    for role in PEAK_ROLES:
        of_role = [m for m in metrics if m.role == role]
        for quantity in ("peak_abs_speed_rad_s", "peak_abs_torque_Nm", "peak_abs_power_W"):
            values = [getattr(m, quantity) for m in of_role]
            fields[f"{role}_{quantity}"] = max(values) if values else math.nan
    return fields


CaseFunction = Callable[[SweepCase], dict[str, object]]
Mapper = Callable[[CaseFunction, Sequence[SweepCase]], list[dict[str, object]]]
#: Called with (cases done, cases in all) as cases finish.
SweepProgress = Callable[[float, float], None]


def import_dask_distributed() -> Any:
    """Import dask.distributed on first use.

    Raises:
        RunpatternError: It is not installed (with the install command).
    """
    try:
        import dask.distributed as distributed
    except ImportError:
        raise ClusterError(
            f"--workers/--scheduler: sweeps on Dask need dask.distributed: {CLUSTER_INSTALL_HINT}"
        ) from None
    return distributed


def _scheduler_host_port(scheduler: str) -> tuple[str, int]:
    """(host, port) of a ``tcp://HOST:PORT`` address.

    Raises:
        ClusterError: The address is malformed.
    """
    match = _SCHEDULER_ADDRESS.match(scheduler.strip())
    port = int(match["port"]) if match else 0
    if match is None or not 0 < port < 65536:
        raise ClusterError(
            f"--scheduler = {scheduler!r}: not a scheduler address; expected tcp://HOST:PORT, "
            "e.g. tcp://10.0.0.5:8786"
        )
    return match["host"].strip("[]"), port


def check_executor(scheduler: str | None, workers: int | None) -> None:
    """Check the executor options before any work: workers, the address, Dask, the scheduler.

    A scheduler must answer a TCP connection within SCHEDULER_CONNECT_TIMEOUT_S.

    Args:
        scheduler: ``--scheduler`` (tcp://HOST:PORT) or None.
        workers: ``--workers`` (local processes, ≥ 1) or None.

    Raises:
        ClusterError: Both given, a worker count out of range, a malformed or
            silent address, or dask.distributed not installed (with the install hint).
    """
    if scheduler is not None and workers is not None:
        raise ClusterError("--scheduler and --workers: give one (a cluster has its own workers)")
    if workers is not None and not 1 <= workers <= MAX_LOCAL_WORKERS:
        raise ClusterError(
            f"--workers = {workers}: must be 1 to {MAX_LOCAL_WORKERS} "
            "(leave it out for a serial sweep)"
        )
    if scheduler is None and workers is None:
        return
    host_port = _scheduler_host_port(scheduler) if scheduler is not None else None
    import_dask_distributed()
    if host_port is not None:
        try:
            with socket.create_connection(host_port, timeout=SCHEDULER_CONNECT_TIMEOUT_S):
                pass
        except OSError as error:
            reason = "no answer" if isinstance(error, TimeoutError) else error.strerror or error
            raise ClusterError(
                f"--scheduler = {scheduler!r}: no Dask scheduler reachable within "
                f"{SCHEDULER_CONNECT_TIMEOUT_S:g} s ({reason})"
            ) from None


def serial_map(function: CaseFunction, cases: Sequence[SweepCase]) -> list[dict[str, object]]:
    """Run the cases one after the other in this process."""
    return [function(case) for case in cases]


def sweep_rows(
    document: Mapping[str, Any],
    cases: Sequence[SweepCase],
    spec_path: Path,
    simulate: bool,
    mapper: Mapper = serial_map,
) -> list[dict[str, object]]:
    """Every case's row, in case order, computed by ``mapper`` (serial or Dask)."""
    check_cases(document, cases)
    frozen = copy.deepcopy(dict(document))

    def one(case: SweepCase) -> dict[str, object]:
        return run_case(frozen, case, spec_path, simulate)

    return mapper(one, cases)


def _no_progress(done: float, total: float) -> None:
    """Progress callback that reports nothing."""


def case_mapper(
    scheduler: str | None = None,
    workers: int | None = None,
    progress: SweepProgress = _no_progress,
) -> Mapper:
    """Serial map in this process, or Dask: a remote scheduler or a local cluster.

    A local cluster (``workers`` processes, one thread each) is started for the
    map and shut down after it; a remote scheduler's client is closed after it.

    Args:
        scheduler: Address of a Dask scheduler (``tcp://host:8786``), or None.
        workers: Local Dask worker processes when no scheduler is given; None (or 0): no Dask.
        progress: Called with (cases done, cases in all) as cases finish.
    """
    if scheduler is None and not workers:

        def serial(function: CaseFunction, cases: Sequence[SweepCase]) -> list[dict[str, object]]:
            rows = []
            for k, case in enumerate(cases):
                rows.append(function(case))
                progress(k + 1, len(cases))
            return rows

        return serial

    def on_dask(function: CaseFunction, cases: Sequence[SweepCase]) -> list[dict[str, object]]:
        distributed = import_dask_distributed()
        with contextlib.ExitStack() as stack:
            if scheduler is not None:
                try:
                    client = distributed.Client(scheduler, timeout=SCHEDULER_CONNECT_TIMEOUT_S)
                except (OSError, TimeoutError) as error:
                    raise ClusterError(
                        f"--scheduler = {scheduler!r}: no Dask scheduler answered within "
                        f"{SCHEDULER_CONNECT_TIMEOUT_S:g} s ({error})"
                    ) from None
                stack.enter_context(client)
            else:
                cluster = stack.enter_context(
                    distributed.LocalCluster(n_workers=workers, threads_per_worker=1)
                )
                client = stack.enter_context(distributed.Client(cluster))
            futures = client.map(function, list(cases), pure=False)
            for done, _ in enumerate(distributed.as_completed(futures), start=1):
                progress(done, len(cases))
            return list(client.gather(futures))

    return on_dask


@dataclass(frozen=True)
class SweepPlan:
    """A sweep checked before any work: the base spec document and every case.

    Attributes:
        document: The base spec document (a plain YAML mapping).
        cases: The grid's cases, in order.
        spec_path: Where the base spec was read from (robot paths are relative to it).
    """

    document: Mapping[str, Any]
    cases: tuple[SweepCase, ...]
    spec_path: Path


def plan_sweep(spec_path: Path, varies: Sequence[str]) -> SweepPlan:
    """Read the base spec, expand the ``KEY=V1,V2,...`` grid and check every case.

    Raises:
        SpecError: The spec, a ``--vary`` text or a case is bad (naming the case).
    """
    document = read_spec_document(spec_path)
    grid = [parse_vary(text) for text in varies]
    count = math.prod(len(values) for _, values in grid)
    if count > MAX_SWEEP_CASES:
        raise SpecError(
            "--vary", " ".join(varies), f"{count} cases; at most {MAX_SWEEP_CASES} per sweep"
        )
    cases = expand_grid(grid)
    check_cases(document, cases)
    return SweepPlan(document, tuple(cases), spec_path)


def run_sweep(
    plan: SweepPlan,
    simulate: bool,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: SweepProgress = _no_progress,
) -> list[dict[str, object]]:
    """Every case's row, in case order: serially, on a local Dask cluster or a scheduler.

    Args:
        plan: From :func:`plan_sweep`.
        simulate: Also simulate each case (its spec must name a robot).
        scheduler: Dask scheduler address, or None.
        workers: Local Dask worker processes when no scheduler is given; None: serial.
        progress: Called with (cases done, cases in all).

    Raises:
        ClusterError: The executor options are bad (:func:`check_executor`).
    """
    check_executor(scheduler, workers)
    mapper = case_mapper(scheduler, workers, progress)
    return sweep_rows(plan.document, plan.cases, plan.spec_path, simulate, mapper)


def sweep_table(rows: Sequence[Mapping[str, object]]) -> pd.DataFrame:
    """The rows as the ``sweep.csv`` table, one row per case."""
    return pd.DataFrame(list(rows))
