"""Parameter sweeps: many speeds and gaits, on one machine or a Dask cluster, resumable.

A sweep is a base spec document plus a grid of overrides (dotted keys such as
``gait.speed``); every case is validated before any work is submitted, then
each case is solved — and, with ``simulate``, simulated — independently, so the
cases map onto any executor: the built-in serial map, or a Dask client's
``map`` (a local cluster or a remote scheduler); :func:`case_mapper` owns the
Dask cluster's life cycle.

A case returns its own files as bytes (:class:`CaseResult`: ``case.json``,
``summary.json`` and, for a simulated run, ``requirements.csv``), never writes
them: the caller (the CLI, in the process that holds the output's lock) writes
each case's folder ``cases/<case-id>/`` as a whole as soon as the case
finishes, so a worker needs no shared file system. ``case.json`` records the
case's complete spec (as a digest) and whether it was simulated; a later sweep
with the same spec skips that case (:func:`finished_case_ids`) and the table is
always rebuilt from the case folders (:func:`sweep_table`), so a resumed, a
serial and a Dask sweep give the same bytes.

A case's requirements are built by the report's own
:func:`~runpattern.report.requirements.requirements_table`, without a walking
baseline (``baseline`` and ``ratio`` empty). A run that fell is reported with
the fallen flag (``from_fallen_run`` true on its rows, as ``report
--allow-fallen`` does) over the window up to its fall; where no window exists
(it fell before the target speed) the case has no requirement rows and its
``error`` says why. A case that fails (an unreachable pose, any error) is one
row holding its reason; the sweep goes on.
"""

from __future__ import annotations

import contextlib
import copy
import hashlib
import io
import itertools
import json
import logging
import math
import re
import socket
from collections.abc import Callable, Collection, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from .errors import ClusterError, RunpatternError, SpecError
from .outputs import OutputKind, csv_bytes, json_bytes
from .spec import (
    GaitSpec,
    parse_override,
    parse_spec,
    read_spec_document,
    read_spec_scalar,
    with_overrides,
)

__all__ = [
    "CASES_FOLDER",
    "CASE_COLUMNS",
    "CASE_FILE",
    "CASE_FOLDER",
    "CLUSTER_INSTALL_HINT",
    "MAX_CASE_ID_CHARS",
    "MAX_LOCAL_WORKERS",
    "MAX_SWEEP_CASES",
    "ROW_COLUMNS",
    "SCHEDULER_CONNECT_TIMEOUT_S",
    "SOLVE_QUANTITY_UNITS",
    "SWEEP_FLOAT_FORMAT",
    "CaseFunction",
    "CaseResult",
    "Mapper",
    "SweepCase",
    "SweepPlan",
    "SweepProgress",
    "actuator_limits",
    "case_mapper",
    "check_cases",
    "check_executor",
    "expand_grid",
    "finished_case_ids",
    "import_dask_distributed",
    "inputs_fingerprint",
    "parse_value",
    "parse_vary",
    "plan_sweep",
    "run_case",
    "run_sweep",
    "serial_map",
    "sweep_table",
]

#: Float format of sweep.csv and of each case's requirements.csv: 6 significant digits.
SWEEP_FLOAT_FORMAT = "%.6g"

#: How long to wait for a Dask scheduler to answer, in [s].
SCHEDULER_CONNECT_TIMEOUT_S = 5.0
#: Most cases of one sweep's grid (each is validated before any work).
MAX_SWEEP_CASES = 10_000
#: Most local Dask worker processes a sweep starts.
MAX_LOCAL_WORKERS = 256
#: Longest case id (a folder name), in [characters]; a longer label is cut and hashed.
MAX_CASE_ID_CHARS = 120
#: A Dask scheduler address: PROTOCOL://HOST:PORT.
_SCHEDULER_ADDRESS = re.compile(
    r"^(?P<protocol>tcp|tls)://(?P<host>[^\s:/]+|\[[0-9a-fA-F:]+\]):(?P<port>\d{1,5})$"
)
#: Characters a case id keeps; every other one becomes ``_`` (and the id gains a hash).
_UNSAFE_ID_CHARACTERS = re.compile(r"[^A-Za-z0-9._=+-]")
#: Hex digits of the hash that keeps a cut or cleaned case id unique.
_ID_HASH_DIGITS = 10
#: Install hint for the optional Dask dependency.
CLUSTER_INSTALL_HINT = "pip install 'runpattern[cluster]'"

#: The folder of a sweep's finished cases, inside its output folder.
CASES_FOLDER = "cases"
#: The record of one finished case (what it was, how it ended); written with its folder.
CASE_FILE = "case.json"
#: A case's run summary (a simulated case) or solved parameters (a solve-only one).
CASE_SUMMARY_FILE = "summary.json"
#: A simulated case's requirements table (as ``report`` writes it, without a baseline).
CASE_REQUIREMENTS_FILE = "requirements.csv"
#: One case's folder ``cases/<case-id>/``, written as a whole.
CASE_FOLDER = OutputKind(
    "sweep case",
    markers=(CASE_FILE,),
    owned=(CASE_FILE, CASE_SUMMARY_FILE, CASE_REQUIREMENTS_FILE),
)

#: Solved parameters a solve-only case reports, with their units.
SOLVE_QUANTITY_UNITS = {
    "alpha_m": "m",
    "omega_rad_s": "rad/s",
    "k_xdot": "m/(m/s)",
    "step_eigenvalue": "",
    "steady_speed_m_s": "m/s",
    "touchdown_x_m": "m",
    "peak_force_over_mg": "",
}
#: Per-case columns of sweep.csv (after ``case`` and the varied keys).
CASE_COLUMNS = (
    "commanded_speed_m_s",
    "achieved_speed_m_s",
    "fell",
    "fall_time_s",
    "fall_reason",
    "steps_after_target",
    "error",
)
#: The numeric ones among them (the float format applies).
_NUMERIC_CASE_COLUMNS = (
    "commanded_speed_m_s",
    "achieved_speed_m_s",
    "fall_time_s",
    "steps_after_target",
)
#: Per-row columns of sweep.csv: one requirement (or solved parameter) of the case.
ROW_COLUMNS = ("joint", "role", "side", "quantity", "unit", "value", "from_fallen_run", "mode")


@dataclass(frozen=True)
class SweepCase:
    """One point of the grid.

    Attributes:
        overrides: Dotted spec key → value, e.g. ``{"gait.speed": 2.0}``.
    """

    overrides: tuple[tuple[str, object], ...]

    def label(self) -> str:
        """A readable name, e.g. ``gait.speed=2.0``."""
        return ",".join(f"{key}={_yaml_text(value)}" for key, value in self.overrides) or "base"

    def case_id(self) -> str:
        """The case's folder name: stable, readable, filesystem-safe.

        ``gait.speed=2.0__sim.torque_limits=true`` (YAML spelling of the values);
        a label with other characters, or longer than MAX_CASE_ID_CHARS, is cleaned
        or cut and gains a hash of the whole label, so ids stay unique.
        """
        if not self.overrides:
            return "base"
        text = "__".join(f"{key}={_yaml_text(value)}" for key, value in self.overrides)
        safe = _UNSAFE_ID_CHARACTERS.sub("_", text)
        if safe == text and len(text) <= MAX_CASE_ID_CHARS and not text.startswith("."):
            return text
        digest = hashlib.sha256(text.encode()).hexdigest()[:_ID_HASH_DIGITS]
        keep = MAX_CASE_ID_CHARS - _ID_HASH_DIGITS - 1
        return f"{safe.lstrip('.')[:keep]}-{digest}"

    def apply(self, document: Mapping[str, Any]) -> dict[str, Any]:
        """A copy of the spec document with the overrides set.

        Raises:
            SpecError: A key's parent is not a mapping.
        """
        return with_overrides(document, self.overrides)


def _yaml_text(value: object) -> str:
    """A value as the spec would spell it: true/false for booleans, else str()."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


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
        SpecError: Naming the case, the key and the value of the first bad one;
            also two cases with the same case id (a value given twice).
    """
    specs = []
    seen: dict[str, SweepCase] = {}
    for case in cases:
        if case.case_id() in seen:
            raise SpecError(
                "--vary", case.label(), f"the same case as {seen[case.case_id()].label()}"
            )
        seen[case.case_id()] = case
        try:
            spec = parse_spec(case.apply(document))
            spec.check()
        except SpecError as error:
            raise SpecError(
                error.field, error.value, f"{error.reason} (case {case.label()})"
            ) from None
        specs.append(spec)
    return specs


@dataclass(frozen=True)
class CaseResult:
    """One finished case, as plain data a Dask worker sends back.

    Attributes:
        case_id: The case's folder name (:meth:`SweepCase.case_id`).
        files: File name → contents of its folder: ``case.json``, ``summary.json``
            and, for a simulated case with a statistics window, ``requirements.csv``.
    """

    case_id: str
    files: dict[str, bytes]


def _document_digest(document: Mapping[str, Any], simulate: bool, inputs: str = "") -> str:
    """A digest of a case's complete spec document, whether it is simulated, and its inputs.

    ``inputs`` is :func:`inputs_fingerprint`: a case finished with other code or
    another robot description is not the same case.
    """
    text = json.dumps(
        {"spec": document, "simulate": simulate, "inputs": inputs}, sort_keys=True, default=str
    )
    return hashlib.sha256(text.encode()).hexdigest()


def inputs_fingerprint(document: Mapping[str, Any], spec_path: Path) -> str:
    """A digest of what a case's result depends on beyond its spec document.

    The package's own source files (a rerun after an upgrade or a code change
    must not reuse old cases) and every file in the folder of the robot
    description the spec names (``robot.yaml``, its URDF and actuator table
    when they sit beside it, as the shipped robots' do). Contents only, in
    sorted relative-path order, so the digest is the same on every machine.
    """
    digest = hashlib.sha256()
    package = Path(__file__).resolve().parent
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode())
        digest.update(path.read_bytes())
    robot = document.get("robot")
    if isinstance(robot, str):
        folder = (spec_path.parent / robot).resolve().parent
        if folder.is_dir():
            for path in sorted(item for item in folder.iterdir() if item.is_file()):
                digest.update(path.name.encode())
                digest.update(path.read_bytes())
    return digest.hexdigest()


def _plain(document: Mapping[str, object]) -> object:
    """A summary with numpy scalars turned into plain JSON numbers."""
    return json.loads(json.dumps(document, default=float))


def run_case(
    document: Mapping[str, Any],
    case: SweepCase,
    spec_path: Path,
    simulate: bool,
    inputs: str = "",
) -> CaseResult:
    """Solve (and optionally simulate) one case; a failure becomes its record, not an exception.

    Runs in a worker: it imports what it needs and returns plain data. ``inputs``
    is the plan's :func:`inputs_fingerprint`, recorded in the case's digest.
    """
    case_document = case.apply(document)
    record: dict[str, object] = {
        "case": case.label(),
        "case_id": case.case_id(),
        "overrides": {key: value for key, value in case.overrides},
        "simulate": simulate,
        "digest": _document_digest(case_document, simulate, inputs),
        **dict.fromkeys(CASE_COLUMNS),
        "error": "",
        "solution": {},
    }
    files: dict[str, bytes] = {}
    try:
        spec = parse_spec(case_document)
        record["commanded_speed_m_s"] = float(spec.gait.speed)
        solution = spec.solve_gait().summary
        record["solution"] = {key: solution[key] for key in SOLVE_QUANTITY_UNITS if key in solution}
        if simulate:
            files |= _simulate_case(spec, spec_path, case, record)
        else:
            files[CASE_SUMMARY_FILE] = json_bytes(_plain(solution))
    except RunpatternError as error:
        record["error"] = str(error)
    except Exception as error:  # a bug in one case must not end the others: keep its reason
        record["error"] = f"internal error: {type(error).__name__}: {' '.join(str(error).split())}"
    return CaseResult(case.case_id(), {CASE_FILE: json_bytes(_plain(record)), **files})


def _simulate_case(
    spec: GaitSpec, spec_path: Path, case: SweepCase, record: dict[str, object]
) -> dict[str, bytes]:
    """Simulate a case; fill its record; its summary.json and requirements.csv as bytes."""
    from .analysis import RunData, steady_state_window
    from .analysis.run_data import LOG_ROWS_KEY
    from .report.requirements import requirements_table
    from .spec import resolve_robot_path
    from .workflow import plan_simulation, run_plan, summary_document

    plan = plan_simulation(spec, spec_path, resolve_robot_path(spec, spec_path))
    result = run_plan(plan)
    summary = summary_document(plan, result) | {LOG_ROWS_KEY: len(result.log)}
    record |= {
        "achieved_speed_m_s": summary.get("mean_speed_m_s"),
        "fell": bool(summary.get("fell")),
        "fall_time_s": summary.get("fall_time_s"),
        "fall_reason": summary.get("fall_reason"),
        "steps_after_target": summary.get("steps_after_target"),
    }
    files = {CASE_SUMMARY_FILE: json_bytes(_plain(summary))}
    try:
        run = RunData.from_frames(result.log, summary, name=case.label())
        table = requirements_table(run, None, steady_state_window(run), None, allow_fallen=True)
    except RunpatternError as error:  # fell before a statistics window, or not a run
        record["error"] = f"no requirements: {error}"
        return files
    files[CASE_REQUIREMENTS_FILE] = csv_bytes(table, SWEEP_FLOAT_FORMAT)
    return files


CaseFunction = Callable[[SweepCase], CaseResult]
#: Runs the function over the cases and yields each result as it finishes (any order).
Mapper = Callable[[CaseFunction, Sequence[SweepCase]], Iterator[CaseResult]]
#: Called with (cases done, cases in all) as cases finish.
SweepProgress = Callable[[float, float], None]


def import_dask_distributed() -> Any:
    """Import dask.distributed on first use.

    Raises:
        ClusterError: It is not installed (with the install command).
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


def serial_map(function: CaseFunction, cases: Sequence[SweepCase]) -> Iterator[CaseResult]:
    """Run the cases one after the other in this process, yielding each result."""
    for case in cases:
        yield function(case)


def case_mapper(scheduler: str | None = None, workers: int | None = None) -> Mapper:
    """Serial map in this process, or Dask: a remote scheduler or a local cluster.

    A local cluster (``workers`` processes, one thread each, no dashboard) is
    started for the map and shut down after it (also on an interrupt); a remote
    scheduler's client is closed after it. Results come back as cases finish.

    Args:
        scheduler: Address of a Dask scheduler (``tcp://host:8786``), or None.
        workers: Local Dask worker processes when no scheduler is given; None (or 0): no Dask.
    """
    if scheduler is None and not workers:
        return serial_map

    def on_dask(function: CaseFunction, cases: Sequence[SweepCase]) -> Iterator[CaseResult]:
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
                    distributed.LocalCluster(
                        n_workers=workers,
                        threads_per_worker=1,
                        dashboard_address=None,
                        silence_logs=logging.ERROR,
                    )
                )
                client = stack.enter_context(distributed.Client(cluster))
            futures = client.map(function, list(cases), pure=False)
            for future in distributed.as_completed(futures):
                yield future.result()

    return on_dask


@dataclass(frozen=True)
class SweepPlan:
    """A sweep checked before any work: the base spec document and every case.

    Attributes:
        document: The base spec document (a plain YAML mapping).
        cases: The grid's cases, in order.
        spec_path: Where the base spec was read from (robot paths are relative to it).
        keys: The varied keys, in the order given (the first is the figures' x axis).
        inputs: :func:`inputs_fingerprint` of the code and robot files the cases use.
    """

    document: Mapping[str, Any]
    cases: tuple[SweepCase, ...]
    spec_path: Path
    keys: tuple[str, ...] = ()
    inputs: str = ""


def plan_sweep(spec_path: Path, varies: Sequence[str], overrides: Sequence[str] = ()) -> SweepPlan:
    """Read the base spec, set ``overrides``, expand the ``KEY=V1,V2,...`` grid, check every case.

    Args:
        spec_path: The base spec file.
        varies: ``--vary`` texts, ``KEY=V1,V2,...``; their product is the grid.
        overrides: ``--set`` texts, ``KEY=VALUE``, set on the base spec of every case.

    Raises:
        SpecError: The spec, a ``--set`` or ``--vary`` text or a case is bad (naming the case).
    """
    document = with_overrides(
        read_spec_document(spec_path), [parse_override(text) for text in overrides]
    )
    grid = [parse_vary(text) for text in varies]
    keys = [key for key, _ in grid]
    if len(set(keys)) != len(keys):
        raise SpecError("--vary", " ".join(varies), "a key is varied twice")
    count = math.prod(len(values) for _, values in grid)
    if count > MAX_SWEEP_CASES:
        raise SpecError(
            "--vary", " ".join(varies), f"{count} cases; at most {MAX_SWEEP_CASES} per sweep"
        )
    cases = expand_grid(grid)
    check_cases(document, cases)
    return SweepPlan(
        copy.deepcopy(document),
        tuple(cases),
        spec_path,
        tuple(keys),
        inputs_fingerprint(document, spec_path),
    )


def _read_record(folder: Path) -> dict[str, Any] | None:
    """A case folder's ``case.json``, or None when it is missing or unreadable."""
    try:
        record = json.loads((folder / CASE_FILE).read_text())
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) else None


def finished_case_ids(plan: SweepPlan, simulate: bool, cases_dir: Path) -> set[str]:
    """Ids of the plan's cases already finished in ``cases_dir`` with this very spec.

    A case counts as finished when its folder's ``case.json`` holds the digest
    of the case's complete spec document, ``simulate`` and the plan's inputs (a
    changed base spec, ``--simulate`` added, changed code or robot files run it
    again) and every file it lists is there.
    Case folders are written whole (a temporary folder renamed into place), so
    an interrupted case leaves no folder at all.
    """
    done = set()
    for case in plan.cases:
        folder = cases_dir / case.case_id()
        record = _read_record(folder)
        if record is None:
            continue
        digest = _document_digest(case.apply(plan.document), simulate, plan.inputs)
        if record.get("digest") == digest:
            done.add(case.case_id())
    return done


def run_sweep(
    plan: SweepPlan,
    simulate: bool,
    on_result: Callable[[CaseResult], None],
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    skip: Collection[str] = (),
    progress: SweepProgress | None = None,
) -> int:
    """Run every case of the plan not in ``skip``; hand each result to ``on_result``.

    ``on_result`` runs in this process as each case finishes (in the order they
    finish), so the caller can write the case before the next one ends.

    Args:
        plan: From :func:`plan_sweep`.
        simulate: Also simulate each case (its spec must name a robot).
        on_result: Called with each finished case (e.g. to write its folder).
        scheduler: Dask scheduler address, or None.
        workers: Local Dask worker processes when no scheduler is given; None: serial.
        skip: Case ids already finished (:func:`finished_case_ids`).
        progress: Called with (cases done, cases in all), the skipped ones counted done.

    Returns:
        The number of cases run.

    Raises:
        ClusterError: The executor options are bad (:func:`check_executor`).
    """
    check_executor(scheduler, workers)
    todo = [case for case in plan.cases if case.case_id() not in skip]
    total = len(plan.cases)
    done = total - len(todo)
    if progress is not None:
        progress(done, total)
    if not todo:
        return 0
    frozen = copy.deepcopy(dict(plan.document))
    spec_path = plan.spec_path
    inputs = plan.inputs

    def one(case: SweepCase) -> CaseResult:
        return run_case(frozen, case, spec_path, simulate, inputs)

    for result in case_mapper(scheduler, workers)(one, todo):
        on_result(result)
        done += 1
        if progress is not None:
            progress(done, total)
    return len(todo)


def sweep_table(plan: SweepPlan, cases_dir: Path) -> pd.DataFrame:
    """The tidy ``sweep.csv`` table, read back from the finished case folders.

    One row per case × joint × quantity (a simulated case: its
    ``requirements.csv`` rows; a solve-only case: its solved parameters, joint
    empty); a case without rows (an error, a fall before any statistics window)
    is one row with its ``error``. Columns: ``case``, the varied keys,
    :data:`CASE_COLUMNS`, :data:`ROW_COLUMNS`. Cases in grid order.

    Raises:
        RunpatternError: A case of the plan has no finished folder.
    """
    frames = []
    for case in plan.cases:
        folder = cases_dir / case.case_id()
        record = _read_record(folder)
        if record is None:
            raise RunpatternError(f"sweep: case {case.label()} has no finished folder {folder}")
        frames.append(_case_rows(plan, case, record, folder))
    columns = ["case", *plan.keys, *CASE_COLUMNS, *ROW_COLUMNS]
    table = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=columns)
    for column in _NUMERIC_CASE_COLUMNS:  # None where undefined: NaN, written empty
        table[column] = pd.to_numeric(table[column], errors="coerce").astype(float)
    return table[columns]


def _case_rows(
    plan: SweepPlan, case: SweepCase, record: Mapping[str, Any], folder: Path
) -> pd.DataFrame:
    """The rows of one finished case."""
    requirements = folder / CASE_REQUIREMENTS_FILE
    if record.get("simulate") and requirements.is_file():
        rows = pd.read_csv(io.StringIO(requirements.read_text()))
        rows = rows[[column for column in ROW_COLUMNS if column in rows.columns]]
    elif not record.get("simulate") and record.get("solution"):
        solution = record["solution"]
        rows = pd.DataFrame(
            {
                "quantity": list(solution),
                "unit": [SOLVE_QUANTITY_UNITS.get(key, "") for key in solution],
                "value": [float(value) for value in solution.values()],
            }
        )
    else:
        rows = pd.DataFrame({"value": [math.nan]})
    for column in ROW_COLUMNS:
        if column not in rows.columns:
            rows[column] = "" if column != "value" else math.nan
    overrides = dict(case.overrides)
    head: dict[str, object] = {"case": case.label()}
    head |= {key: overrides.get(key) for key in plan.keys}
    head |= {column: record.get(column) for column in CASE_COLUMNS}
    for column, value in reversed(list(head.items())):
        rows.insert(0, column, [value] * len(rows))
    return rows


def actuator_limits(plan: SweepPlan, cases_dir: Path) -> dict[str, tuple[float, float]]:
    """Velocity [rad/s] and torque [N·m] limit per joint, from the first case's actuators.yaml.

    Returns:
        Joint name → (velocity limit, torque limit); empty when no finished case
        names an actuator table (a solve-only sweep, a robot without one).

    Raises:
        RobotDescriptionError: The table a case names is missing or malformed.
    """
    for case in plan.cases:
        try:
            summary = json.loads((cases_dir / case.case_id() / CASE_SUMMARY_FILE).read_text())
        except (OSError, ValueError):
            continue
        if isinstance(summary, dict) and summary.get("actuators") and summary.get("joint_roles"):
            from .robot.actuators import load_actuator_table

            table = load_actuator_table(Path(summary["actuators"]), list(summary["joint_roles"]))
            return {
                a.joint_name: (a.velocity_limit_rad_s, a.torque_limit_Nm) for a in table.actuators
            }
    return {}
