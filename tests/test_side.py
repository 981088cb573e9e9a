import pytest

from runpattern.side import SIDES, Side


def test_sides_are_left_first_and_indexed_consistently():
    assert SIDES == (Side.LEFT, Side.RIGHT)
    for k, side in enumerate(SIDES):
        assert side.index == k
        assert Side.from_index(k) is side


@pytest.mark.parametrize("side", list(Side))
def test_other_and_sign_are_involutions(side):
    assert side.other.other is side
    assert side.other.lateral_sign == -side.lateral_sign
    assert Side(side.value) is side


def test_left_is_positive_y():
    assert Side.LEFT.lateral_sign == 1.0
    assert Side.RIGHT.lateral_sign == -1.0
