"""Any finite deterministic automaton as a world (the paper's DFA view, Section 3).

The paper identifies automaton states Q with X, inputs Sigma with U and the
transition function with f; its results about rich plans hold there too.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from uniplan.checks import is_int
from uniplan.errors import InputError, MapFormatError
from uniplan.worlds.base import DiscreteWorldBase

__all__ = ["Automaton", "load_automaton_file"]


class Automaton(DiscreteWorldBase):
    """A finite deterministic automaton given by its transition table.

    Parameters
    ----------
    table : array_like of int, shape (n_states, n_actions)
        ``table[x, u] = f(x, u)``; every entry must be a state index in 0..n_states-1.
    names : sequence of str, optional
        Distinct state names; states can then be given by name as well as by index.
    name : str, optional
        Name of the world (default ``"automaton:<n>x<k>"``).

    Notes
    -----
    A "cell" of an automaton is its state index (or a 1-tuple holding it, or a name);
    :meth:`cell_of` returns the 1-tuple ``(state,)``.
    """

    def __init__(
        self, table: Any, names: Sequence[str] | None = None, name: str | None = None
    ) -> None:
        arr = np.asarray(table)
        if arr.ndim != 2:
            raise InputError(f"automaton table: expected a 2-D array, got {arr.ndim}-D")
        n, k = arr.shape
        if n < 1 or k < 1:
            raise InputError(
                "automaton table: expected at least one state and one action, "
                f"got shape {arr.shape}"
            )
        if arr.dtype.kind not in "iu":
            if arr.dtype.kind == "f" and np.all(np.isfinite(arr)) and np.all(arr == np.round(arr)):
                arr = arr.astype(np.int64)
            else:
                raise InputError(
                    f"automaton table: expected integer entries, got dtype {arr.dtype}"
                )
        bad = np.argwhere((arr < 0) | (arr >= n))
        if bad.size:
            x, u = (int(v) for v in bad[0])
            raise InputError(
                f"automaton table[{x}, {u}]: expected a state in 0..{n - 1}, got {int(arr[x, u])}"
            )
        if n > np.iinfo(np.uint32).max:
            raise InputError(f"automaton table: too many states ({n})")
        self.table = np.ascontiguousarray(arr, dtype=np.uint32)
        self.table.setflags(write=False)
        self.n_states, self.n_actions = int(n), int(k)
        self.names: tuple[str, ...] | None = None
        if names is not None:
            names = tuple(str(s) for s in names)
            if len(names) != n:
                raise InputError(f"automaton names: expected {n} names, got {len(names)}")
            if len(set(names)) != n:
                dup = next(s for s in names if names.count(s) > 1)
                raise InputError(f"automaton names: name {dup!r} is used twice")
            self.names = names
        self._index = {s: i for i, s in enumerate(self.names or ())}
        self.name = name or f"automaton:{n}x{k}"
        self.start_cell = None
        self.goal_cells = None

    def state_of(self, cell: Any, what: str = "state") -> int:
        """State index of ``cell`` (an index, a 1-tuple of it, or a state name)."""
        if isinstance(cell, str):
            if cell in self._index:
                return self._index[cell]
            raise InputError(f"{what} {cell!r}: no state of that name")
        if isinstance(cell, tuple | list | np.ndarray) and len(cell) == 1:
            cell = cell[0]
        try:
            state = int(cell)
            exact = state == cell
        except (TypeError, ValueError):
            raise InputError(f"{what} {cell!r}: expected a state index or name") from None
        if not exact or not 0 <= state < self.n_states:
            raise InputError(f"{what} {cell!r}: expected a state index in 0..{self.n_states - 1}")
        return state

    def parse_place(self, text: str, what: str = "state") -> Any:
        """A state from text: an index (``"3"``) or a state name."""
        text = text.strip()
        return (int(text),) if text.isdigit() else text

    def cell_of(self, state: int) -> tuple[int]:
        """The 1-tuple ``(state,)`` (inverse of :meth:`state_of`)."""
        s = int(state)
        if not 0 <= s < self.n_states:
            raise InputError(f"state {state}: expected 0 <= state < {self.n_states}")
        return (s,)

    def label(self, state: int) -> str:
        """The name of a state (its index as text when the automaton has no names)."""
        return self.names[state] if self.names else str(int(state))

    def components(self) -> tuple[np.ndarray, int]:
        """Strongly connected components (labels per state, count)."""
        from scipy.sparse import csr_matrix
        from scipy.sparse.csgraph import connected_components

        rows = np.repeat(np.arange(self.n_states), self.n_actions)
        graph = csr_matrix(
            (np.ones(rows.size, dtype=np.int8), (rows, self.table.ravel().astype(np.int64))),
            shape=(self.n_states, self.n_states),
        )
        count, labels = connected_components(graph, directed=True, connection="strong")
        return labels.astype(np.int64), int(count)

    def info(self) -> dict[str, Any]:
        """A JSON-ready description."""
        return {
            "name": self.name,
            "kind": "automaton",
            "n_states": self.n_states,
            "n_actions": self.n_actions,
            "components": self.components()[1],
            "names": list(self.names) if self.names else None,
        }

    def __repr__(self) -> str:
        return f"Automaton({self.name!r}, n_states={self.n_states}, n_actions={self.n_actions})"


AUTOMATON_KEYS = ("table", "names", "start", "goal", "name")


def _file_state(where: str, key: str, value: Any, world: Automaton) -> Any:
    if not (is_int(value) or isinstance(value, str)):
        raise MapFormatError(f"{where}: key {key!r} expected a state index or name, got {value!r}")
    try:
        return world.cell_of(world.state_of(value, key))
    except InputError as exc:
        raise MapFormatError(f"{where}: key {key!r}: {exc}") from None


def _file_table(where: str, table: Any) -> list[list[int]]:
    if not isinstance(table, list) or not table:
        raise MapFormatError(f"{where}: key 'table' expected a list of rows, got {table!r:.40}")
    width = None
    for i, row in enumerate(table):
        if not isinstance(row, list) or not row:
            raise MapFormatError(f"{where}: key 'table', row {i}: expected a list of states")
        if width is not None and len(row) != width:
            raise MapFormatError(
                f"{where}: key 'table', row {i}: expected {width} entries (ragged rows), "
                f"got {len(row)}"
            )
        width = len(row)
        for u, v in enumerate(row):
            if not is_int(v) or not 0 <= v < len(table):
                raise MapFormatError(
                    f"{where}: key 'table', row {i}, column {u}: expected a state in "
                    f"0..{len(table) - 1}, got {v!r}"
                )
    return table


def load_automaton_file(path: str | Path) -> Automaton:
    """An :class:`Automaton` from a JSON/TOML file with keys ``table`` (rows of states),
    optional ``names``, ``start`` (a state) and ``goal`` (a list of states).

    Raises MapFormatError naming the file, key and row on malformed input.
    """
    from uniplan.worlds.lattice_files import read_keyed_file

    path = Path(path)
    where = str(path)
    data = read_keyed_file(path)
    unknown = [k for k in data if k not in AUTOMATON_KEYS]
    if unknown:
        raise MapFormatError(
            f"{where}: unknown key {unknown[0]!r} (expected {', '.join(AUTOMATON_KEYS)})"
        )
    table = _file_table(where, data.get("table"))
    names = data.get("names")
    if names is not None and (
        not isinstance(names, list) or not all(isinstance(s, str) for s in names)
    ):
        raise MapFormatError(f"{where}: key 'names' expected a list of strings")
    try:
        world = Automaton(table, names=names, name=str(data.get("name") or path.name))
    except InputError as exc:
        raise MapFormatError(f"{where}: {exc}") from None
    if "start" in data:
        world.start_cell = _file_state(where, "start", data["start"], world)
    if "goal" in data:
        goal = data["goal"]
        goal = goal if isinstance(goal, list) else [goal]
        if not goal:
            raise MapFormatError(f"{where}: key 'goal' expected at least one state")
        # a list, not a tuple: Problem reads a 1-tuple as one automaton cell
        world.goal_cells = [_file_state(where, "goal", g, world) for g in goal]
    return world
