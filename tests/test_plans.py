"""RichPlan and ActionMap: digits -> actions (DESIGN conventions 1-2)."""

from __future__ import annotations

import numpy as np
import pytest

from naive_engine import ArraySource
from uniplan.errors import InputError
from uniplan.plans import ActionMap, RichPlan


def test_identity_map_is_the_paper_order():
    c = ActionMap.identity(4)
    assert c.base == 4 and c.n_actions == 4 and c.is_identity
    assert c.apply(np.array([0, 1, 2, 3], dtype=np.uint8)).tolist() == [0, 1, 2, 3]


def test_permutation_and_many_to_one_maps():
    c = ActionMap([1, 0, 3, 2])
    assert not c.is_identity
    assert c.apply(np.array([3, 2, 1, 0], dtype=np.uint8)).tolist() == [2, 3, 0, 1]
    ten = ActionMap([d % 4 for d in range(10)])
    assert ten.base == 10 and ten.n_actions == 4


@pytest.mark.parametrize(
    ("mapping", "message"),
    [
        ([0, 1, 2, 2], "action 3 is never applied"),
        ([0, 1, -1, 3], "expected actions in"),
        ([0], "expected 2..36 digits"),
        ("xy", "expected a sequence of ints"),
        ([0, 1.5, 2, 3], "expected integers"),
    ],
)
def test_bad_maps_are_refused(mapping, message):
    with pytest.raises(InputError, match=message):
        ActionMap(mapping, n_actions=4)


def test_parse():
    assert ActionMap.parse("1,0,3,2") == ActionMap([1, 0, 3, 2])
    assert ActionMap.parse("1032") == ActionMap([1, 0, 3, 2])
    with pytest.raises(InputError):
        ActionMap.parse("1,x")


def test_map_must_fit_the_world():
    with pytest.raises(InputError, match="world has 6 actions"):
        RichPlan(ArraySource([0] * 10, 4), action_map=[0, 1, 2, 3]).actions(0, 3, 6)


def test_actions_read_from_offset():
    digits = np.array([3, 0, 2, 1, 0, 0, 3, 3, 3, 1], dtype=np.uint8)
    plan = RichPlan(ArraySource(digits, 4), offset=2)
    assert plan.actions(0, 4, 4).tolist() == [2, 1, 0, 0]  # u_1..u_4 = alpha_2..alpha_5
    assert plan.actions(3, 2, 4).tolist() == [0, 3]
    swapped = RichPlan(ArraySource(digits, 4), offset=0, action_map=[1, 0, 3, 2])
    assert swapped.actions(0, 4, 4).tolist() == [2, 1, 3, 0]


def test_pi_base4_default_plan():
    plan = RichPlan("pi")
    assert plan.source_name == "pi"
    # DESIGN convention 1: pi in base 4 is 3 0 2 1 0 0 3 3 3 1 2 2 2 2 0 2 0 ...
    assert plan.actions(0, 17, 4).tolist() == [3, 0, 2, 1, 0, 0, 3, 3, 3, 1, 2, 2, 2, 2, 0, 2, 0]


def test_a_six_action_world_reads_base_six():
    plan = RichPlan("pi", offset=0)
    assert plan.actions(0, 5, 6).tolist() == RichPlan("pi").digits(0, 5, 6).tolist()
    assert plan.actions(0, 1, 6).tolist() == [3]


@pytest.mark.parametrize("offset", [-1, 1.5, "3", True])
def test_bad_offsets(offset):
    with pytest.raises(InputError, match="offset"):
        RichPlan(ArraySource([0, 1], 4), offset=offset)


def test_bad_source():
    with pytest.raises(InputError, match="digit source"):
        RichPlan(object())


def test_to_json():
    plan = RichPlan(ArraySource([0, 1], 4, name="mine"), offset=7, action_map=[1, 0, 3, 2])
    assert plan.to_json() == {
        "plan": "rich",
        "source": "mine",
        "offset": 7,
        "action_map": [1, 0, 3, 2],
    }
