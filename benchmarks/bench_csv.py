"""A run's log as CSV (``simulate --log-format csv``): pandas ``to_csv`` against the fast writer.

Reads the log of a run directory (``runs/hrp1_run`` by default, which ``make
run`` writes; or the folder given as the first argument), writes it as CSV
with both writers in this process, alternately, and prints the best time of
each, their ratio, the size and whether the bytes are the same. Skipped, with a
note, when the run directory is missing.
Run: ``.venv/bin/python benchmarks/bench_csv.py [RUN_DIR]`` (``make bench``).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from runpattern.analysis.run_directory import read_log
from runpattern.csv_writer import csv_text, pandas_csv_text
from runpattern.sim.recorder import LOG_FLOAT_FORMAT

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_RUN = ROOT / "runs" / "hrp1_run"
#: Writes per writer (alternated, so both see the same machine load).
REPEATS = 3


def main() -> None:
    """Read, write, time and print."""
    run = Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_RUN
    if not run.is_dir():
        print(f"log as CSV: skipped, no run directory {run} (make run writes it)")
        return
    log = read_log(run)
    seconds: dict[str, float] = {}
    texts: dict[str, bytes] = {}
    for _ in range(REPEATS):
        for writer in (pandas_csv_text, csv_text):
            start = time.perf_counter()
            texts[writer.__name__] = writer(log, LOG_FLOAT_FORMAT).encode()
            elapsed = time.perf_counter() - start
            seconds[writer.__name__] = min(seconds.get(writer.__name__, elapsed), elapsed)
    slow, fast = seconds["pandas_csv_text"], seconds["csv_text"]
    size_mb = len(texts["csv_text"]) / 1e6
    print(
        f"log as CSV ({log.shape[0]} rows x {log.shape[1]} columns, {size_mb:.1f} MB): "
        f"pandas {slow:.2f} s, fast {fast:.2f} s, {slow / fast:.1f}x; "
        f"byte-identical: {texts['csv_text'] == texts['pandas_csv_text']}"
    )


if __name__ == "__main__":
    main()
