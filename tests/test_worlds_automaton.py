"""Automaton: validation, names, components; it is a DiscreteWorld."""

from __future__ import annotations

import numpy as np
import pytest

from uniplan.errors import InputError
from uniplan.problem import Problem
from uniplan.worlds import Automaton, is_discrete_world


def test_automaton_table_and_protocol():
    a = Automaton([[1, 0], [2, 1], [2, 2]], names=["a", "b", "c"])
    assert a.n_states == 3 and a.n_actions == 2
    assert a.table.dtype == np.uint32 and a.table.flags.c_contiguous
    assert is_discrete_world(a)
    assert a.state_of("b") == 1 and a.state_of(2) == 2 and a.state_of((0,)) == 0
    assert a.cell_of(1) == (1,)
    assert a.label(2) == "c"
    assert a.name == "automaton:3x2"


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ([1, 2, 3], "expected a 2-D array"),
        (np.zeros((0, 2), int), "at least one state"),
        ([[0, 3], [1, 1]], r"table\[0, 1\]: expected a state in 0..1, got 3"),
        ([[0, -1], [1, 1]], r"table\[0, 1\]: expected a state in 0..1, got -1"),
        ([[0.5, 0], [1, 1]], "expected integer entries"),
        ([["a", "b"]], "expected integer entries"),
    ],
)
def test_automaton_rejects_bad_tables(table, message):
    with pytest.raises(InputError, match=message):
        Automaton(table)


def test_automaton_rejects_bad_names_and_states():
    with pytest.raises(InputError, match="expected 2 names"):
        Automaton([[0], [1]], names=["x"])
    with pytest.raises(InputError, match="used twice"):
        Automaton([[0], [1]], names=["x", "x"])
    a = Automaton([[0], [1]], names=["x", "y"])
    with pytest.raises(InputError, match="no state of that name"):
        a.state_of("z")
    with pytest.raises(InputError, match=r"0\.\.1"):
        a.state_of(2)
    with pytest.raises(InputError, match=r"0\.\.1"):
        a.state_of(1.5)


def test_automaton_integral_float_table_accepted():
    assert Automaton(np.array([[0.0, 1.0], [1.0, 0.0]])).table.tolist() == [[0, 1], [1, 0]]


def test_automaton_components_and_problem():
    # 0 -> 1 -> 2 (sink), 3 isolated self-loop
    a = Automaton([[1, 0], [2, 1], [2, 2], [3, 3]])
    _, count = a.components()
    assert count == 4  # strongly connected: every state alone
    p = Problem(a, 0, 2)
    assert p.reachable and p.distance == 2
    assert not Problem(a, 2, 0).reachable
    assert not Problem(a, 0, 3).reachable


def test_automaton_goal_sets():
    a = Automaton([[1], [2], [3], [3]], names=["a", "b", "c", "d"])
    assert Problem(a, 0, [2, 3]).goal_states.tolist() == [2, 3]
    assert Problem(a, 0, np.array([1, 3])).goal_states.tolist() == [1, 3]
    assert Problem(a, 0, [(2,), (3,)]).distance == 2
    assert Problem(a, "a", "d").distance == 3
    assert Problem(a, (0,), (1,)).distance == 1
    with pytest.raises(InputError, match="goal 7"):
        Problem(a, 0, [1, 7])
