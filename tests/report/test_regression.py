from __future__ import annotations

import io
import math

import pandas as pd
import pytest

from runpattern.analysis import steady_state_window
from runpattern.errors import ReportError
from runpattern.report import compare_to_reference, requirements_table

RTOL = 0.01  # 1 % relative


@pytest.fixture
def table(make_run):
    run = make_run(scale=2.0)
    walk = make_run(gait="walk", name="baseline")
    return requirements_table(run, walk, steady_state_window(run), steady_state_window(walk))


def test_unchanged_table_is_ok(table):
    result = compare_to_reference(table, table.copy(), RTOL)
    assert result.ok
    assert (
        result.moved == () and result.missing_in_current == () and result.missing_in_reference == ()
    )
    assert result.describe().startswith("ok")


def test_csv_round_trip_is_ok(table):
    reference = pd.read_csv(io.StringIO(table.to_csv(index=False)))
    assert compare_to_reference(table, reference, 1e-12).ok


def test_a_moved_value_is_listed_alone(table):
    current = table.copy()
    index = current.index[(current["joint"] == "l_knee") & (current["quantity"] == "rms_torque_Nm")]
    current.loc[index, "value"] *= 1.02
    result = compare_to_reference(current, table, RTOL)
    assert not result.ok
    assert [moved.key for moved in result.moved] == [("l_knee", "left", "rms_torque_Nm")]
    assert result.moved[0].relative_change == pytest.approx(0.02, rel=1e-9)
    assert "l_knee/left/rms_torque_Nm" in result.describe()


def test_a_change_within_rtol_is_ok(table):
    current = table.copy()
    current["value"] *= 1.0 + 0.5 * RTOL
    assert compare_to_reference(current, table, RTOL).ok


def test_a_row_the_new_table_lacks_fails(table):
    dropped = table.drop(index=[0])
    key = tuple(table.loc[0, ["joint", "side", "quantity"]])
    result = compare_to_reference(dropped, table, RTOL)
    assert result.missing_in_current == (key,) and not result.ok
    assert f"missing in current: {'/'.join(key)}" in result.describe()


def test_a_new_row_is_listed_as_new_unless_strict(table):
    dropped = table.drop(index=[0])
    key = tuple(table.loc[0, ["joint", "side", "quantity"]])
    lenient = compare_to_reference(table, dropped, RTOL)
    assert lenient.ok and lenient.missing_in_reference == (key,)
    assert lenient.describe().splitlines() == [
        f"ok: every value within rtol = {RTOL:g} of the reference",
        f"new (not in the reference): {'/'.join(key)}",
    ]
    strict = compare_to_reference(table, dropped, RTOL, strict=True)
    assert not strict.ok
    assert strict.describe() == f"missing in reference: {'/'.join(key)}"


def test_a_new_row_does_not_hide_a_moved_one(table):
    current = table.copy()
    current.loc[1, "value"] *= 1.5
    result = compare_to_reference(current, table.drop(index=[0]), RTOL)
    assert not result.ok and len(result.moved) == 1
    assert result.describe().splitlines()[-1].startswith("new (not in the reference): ")


def test_nan_equals_nan_only():
    reference = pd.DataFrame(
        {"joint": ["a", "b"], "side": ["left"] * 2, "quantity": ["q"] * 2, "value": [math.nan, 0.0]}
    )
    assert compare_to_reference(reference, reference, 0.0).ok
    current = reference.assign(value=[1.0, 1.0])
    moved = compare_to_reference(current, reference, 0.5).moved
    assert [m.key[0] for m in moved] == ["a", "b"]
    assert math.isnan(moved[0].relative_change) and moved[1].relative_change == math.inf


def test_bad_inputs_are_refused(table):
    with pytest.raises(ReportError, match="rtol"):
        compare_to_reference(table, table, -0.1)
    with pytest.raises(ReportError, match="reference requirements table lacks the column"):
        compare_to_reference(table, table.drop(columns=["side"]), RTOL)
    with pytest.raises(ReportError, match="repeats the row"):
        compare_to_reference(pd.concat([table, table.iloc[:1]]), table, RTOL)
