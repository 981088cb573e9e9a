"""The fast CSV writer against pandas ``to_csv``: the same bytes for every table it is given."""

from __future__ import annotations

from pathlib import Path
from unittest import mock

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, seed, settings
from hypothesis import strategies as st

from runpattern import csv_writer
from runpattern.csv_writer import csv_text, pandas_csv_text
from runpattern.kinematics.table import JOINTS_CSV_FLOAT_FORMAT
from runpattern.pattern.table import PATTERN_CSV_FLOAT_FORMAT
from runpattern.report.assembly import REQUIREMENTS_FLOAT_FORMAT
from runpattern.sim.recorder import LOG_FLOAT_FORMAT
from runpattern.sweep import SWEEP_FLOAT_FORMAT

#: Every float format the package writes CSV with, and a few others the writer accepts.
FLOAT_FORMATS = sorted(
    {
        JOINTS_CSV_FLOAT_FORMAT,
        PATTERN_CSV_FLOAT_FORMAT,
        REQUIREMENTS_FLOAT_FORMAT,
        LOG_FLOAT_FORMAT,
        SWEEP_FLOAT_FORMAT,
        "%.17g",
        "%.3f",
        "%+.4e",
        "%#.6g",
    }
)

#: Floats that format in unusual ways: signed zero, tiny and huge magnitudes (exponent
#: form), subnormals, the rounding edges of %g, the non-finite values.
EDGE_FLOATS = [
    0.0,
    -0.0,
    1e-5,
    -1e-5,
    1e-4,
    0.0001234567891234,
    1e16,
    -1e16,
    1e17,
    123456.5,
    9.9999999995,
    0.5,
    2.5,
    5e-324,
    2.2250738585072014e-308,
    1.7976931348623157e308,
    float("inf"),
    float("-inf"),
    float("nan"),
]

floats = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.sampled_from(EDGE_FLOATS))
texts = st.text(
    alphabet=st.sampled_from(["a", "Z", "é", " ", ",", '"', "'", "\n", "\r", "\t", "%", "0", "-"]),
    max_size=6,
)
#: Values of an object column as the package's tables hold them (sweep: strings, bools,
#: numbers, None for a missing error or fall reason).
object_values = st.one_of(
    texts,
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    floats,
)


def _same_bytes(frame: pd.DataFrame, float_format: str) -> None:
    assert csv_text(frame, float_format).encode() == pandas_csv_text(frame, float_format).encode()


@st.composite
def tables(draw: st.DrawFn) -> pd.DataFrame:
    """A table of 2–6 columns of the kinds the package writes, with 1–30 rows."""
    n_rows = draw(st.integers(min_value=1, max_value=30))
    n_columns = draw(st.integers(min_value=2, max_value=6))
    kinds = st.sampled_from(["float64", "float32", "int", "bool", "object", "string"])
    columns: dict[str, object] = {}
    for j in range(n_columns):
        name = draw(texts) + f"c{j}"  # unique names, some needing quotes
        kind = draw(kinds)
        if kind == "float64":
            values = draw(st.lists(floats, min_size=n_rows, max_size=n_rows))
            columns[name] = np.array(values, dtype=np.float64)
        elif kind == "float32":
            values = draw(st.lists(st.floats(width=32), min_size=n_rows, max_size=n_rows))
            columns[name] = np.array(values, dtype=np.float32)
        elif kind == "int":
            values = draw(
                st.lists(
                    st.integers(min_value=-(2**63), max_value=2**63 - 1),
                    min_size=n_rows,
                    max_size=n_rows,
                )
            )
            columns[name] = np.array(values, dtype=np.int64)
        elif kind == "bool":
            values = draw(st.lists(st.booleans(), min_size=n_rows, max_size=n_rows))
            columns[name] = np.array(values, dtype=bool)
        elif kind == "object":
            values = draw(st.lists(object_values, min_size=n_rows, max_size=n_rows))
            array = np.empty(n_rows, dtype=object)
            array[:] = values
            columns[name] = array
        else:
            values = draw(st.lists(st.one_of(texts, st.none()), min_size=n_rows, max_size=n_rows))
            columns[name] = pd.array(values, dtype="string")
    return pd.DataFrame(columns)


@seed(20261215)
@settings(max_examples=400, deadline=None)
@given(
    frame=tables(),
    float_format=st.sampled_from(FLOAT_FORMATS),
    block_cells=st.sampled_from([1, 5, 64, csv_writer.BLOCK_CELLS]),
)
def test_random_tables_match_pandas(
    frame: pd.DataFrame, float_format: str, block_cells: int
) -> None:
    # Small blocks: the rows are formatted in several blocks, as a long table's are.
    with mock.patch.object(csv_writer, "BLOCK_CELLS", block_cells):
        _same_bytes(frame, float_format)


@pytest.mark.parametrize("float_format", FLOAT_FORMATS)
def test_edge_floats_match_pandas(float_format: str) -> None:
    values = np.array(EDGE_FLOATS)
    frame = pd.DataFrame({"x": values, "minus_x": -values, "n": np.arange(len(values))})
    _same_bytes(frame, float_format)


def test_float_column_formatting_is_the_format_itself() -> None:
    # What the pandas comparison relies on, spelled out: %g of each value, NaN empty.
    frame = pd.DataFrame({"a": [0.0, -0.0, 1e-5, 1e16, np.nan, np.inf], "b": [1, 2, 3, 4, 5, 6]})
    assert csv_text(frame, "%.10g") == "a,b\n0,1\n-0,2\n1e-05,3\n1e+16,4\n,5\ninf,6\n"


def test_text_needing_quotes_is_quoted_as_csv_quotes_it() -> None:
    frame = pd.DataFrame({"name, quoted": ["a,b", 'say "hi"', "two\nlines", "", None], "v": 1.5})
    assert csv_text(frame, "%.6g") == (
        '"name, quoted",v\n"a,b",1.5\n"say ""hi""",1.5\n"two\nlines",1.5\n,1.5\n,1.5\n'
    )


def test_package_tables_take_the_fast_path(monkeypatch: pytest.MonkeyPatch) -> None:
    # float64, int64, bool, string and str/None/bool object columns, as the writers make them.
    def refuse(frame: pd.DataFrame, float_format: str) -> str:
        raise AssertionError("fell back to pandas")

    monkeypatch.setattr(csv_writer, "pandas_csv_text", refuse)
    fell = np.empty(3, dtype=object)
    fell[:] = [None, "pitch", None]
    frame = pd.DataFrame(
        {
            "t": [0.0, 0.001, 0.002],
            "phase": pd.array(["flight", "support", "flight"], dtype="string"),
            "contact_left": np.array([0, 1, 0]),
            "fell": [False, True, False],
            "fall_reason": fell,
        }
    )
    assert csv_text(frame, "%.9g") == (
        "t,phase,contact_left,fell,fall_reason\n"
        "0,flight,0,False,\n0.001,support,1,True,pitch\n0.002,flight,0,False,\n"
    )


@pytest.mark.parametrize(
    "frame",
    [
        pd.DataFrame({"only": [1.0, np.nan]}),  # one column: a lone empty field is ""
        pd.DataFrame({"a": [], "b": []}),  # no rows
        pd.DataFrame({"a": pd.to_datetime(["2026-01-01"]), "b": [1.0]}),  # another dtype
        pd.DataFrame({"a": pd.array([1, None], dtype="Int64"), "b": [1.0, 2.0]}),
        pd.DataFrame({0: [1.0], 1: [2.0]}),  # names that are not text
        pd.DataFrame({"a": [np.float64(1.5), object()], "b": [1.0, 2.0]}),  # other objects
    ],
)
def test_other_tables_are_written_by_pandas(frame: pd.DataFrame) -> None:
    _same_bytes(frame, "%.6g")


@pytest.mark.parametrize("float_format", ["%.6g%%", "x%.6g", "%.6g,", "%s", "%d"])
def test_other_float_formats_are_left_to_pandas(float_format: str) -> None:
    frame = pd.DataFrame({"a": [1.5, -2.25], "b": [3.0, 4.0]})
    _same_bytes(frame, float_format)


ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize(
    ("spec_name", "overrides"),
    [("hrp1_run.yaml", ["pattern.hold_steps=2"]), ("hrp1_walk.yaml", ["gait.steps=4"])],
)
def test_solve_outputs_are_pandas_bytes_by_the_fast_path(
    spec_name: str, overrides: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    # pattern.csv and joints.csv as `solve --out` renders them, from the package's own tables.
    from runpattern.kinematics.table import joints_frame
    from runpattern.outputs import pattern_files
    from runpattern.pattern.table import pattern_frame
    from runpattern.spec import load_spec, resolve_robot_path
    from runpattern.workflow import plan_simulation

    spec_path = ROOT / "configs" / spec_name
    spec = load_spec(spec_path, overrides)
    plan = plan_simulation(spec, spec_path, resolve_robot_path(spec, spec_path))

    def refuse(frame: pd.DataFrame, float_format: str) -> str:
        raise AssertionError("fell back to pandas")

    monkeypatch.setattr(csv_writer, "pandas_csv_text", refuse)
    files = pattern_files(plan.solution, spec_name, plan.trajectory)
    monkeypatch.undo()
    expected = {
        "pattern.csv": pandas_csv_text(
            pattern_frame(plan.solution.pattern), PATTERN_CSV_FLOAT_FORMAT
        ),
        "joints.csv": pandas_csv_text(joints_frame(plan.trajectory), JOINTS_CSV_FLOAT_FORMAT),
    }
    for name, text in expected.items():
        assert files[name] == text.encode(), name
