"""Rich plans: the action sequence u~ = c(alpha_1) c(alpha_2) ... (Section 3).

A rich plan applies, at stage n, the action c(alpha_(offset + n)) where alpha is the
digit sequence of a number written in base b
(positions per convention 1 of docs/conventions.md) and c
is an :class:`~uniplan.plans.action_map.ActionMap`. A world with k actions reads base-k
digits unless the map says otherwise.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from uniplan.checks import check_int, check_offset
from uniplan.errors import InputError
from uniplan.plans.action_map import ActionMap

__all__ = ["DigitPlan", "RichPlan", "resolve_source"]


def resolve_source(source: Any) -> Any:
    """A digit source object from a name (``"pi"``, ``"random:seed=7"``, ...) or a source.

    Any object with ``name`` and ``digits(offset, count, base)`` is accepted as is.
    """
    if isinstance(source, str):
        from uniplan.digits import get_source

        return get_source(source)
    if not callable(getattr(source, "digits", None)):
        raise InputError(
            f"digit source: expected a source name or a DigitSource, got {type(source).__name__}"
        )
    return source


def source_name(source: Any) -> str:
    """The canonical name of a digit source (falls back to its type name)."""
    return str(getattr(source, "name", type(source).__name__))


class DigitPlan:
    """What every discrete digit plan shares: alpha (a digit source), the offset of its first
    digit and the map c : B -> U (subclasses: :class:`RichPlan`, the feedback plans).

    Parameters
    ----------
    source : DigitSource or str
        alpha, the digit sequence (e.g. ``"pi"``).
    offset : int
        Position of the first digit read (positions count from 0).
    action_map : ActionMap or sequence of int, optional
        c : B -> U. Default: digit d -> action d, base = number of actions.
    """

    __slots__ = ("_action_map", "_offset", "_source")

    kind = "digits"
    family = "discrete"
    digits_per_step: int | None = 1
    """Digits read per step (None: it depends on the run, as for the feedback plans)."""
    parameters: ClassVar[dict] = {"action_map": lambda value, name: _action_map_param(value, name)}

    def __init__(self, source: Any = "pi", offset: int = 0, action_map: Any = None):
        self._source = resolve_source(source)
        self._offset = check_offset(offset)
        if action_map is not None and not isinstance(action_map, ActionMap):
            action_map = ActionMap(action_map)
        self._action_map = action_map

    @property
    def source(self) -> Any:
        """The digit source alpha."""
        return self._source

    @property
    def source_name(self) -> str:
        """The canonical name of the digit source."""
        return source_name(self._source)

    @property
    def offset(self) -> int:
        """Position of the first digit read (u_1's digit for a rich plan)."""
        return self._offset

    @property
    def action_map(self) -> ActionMap | None:
        """The explicit map c, or None for the default identity map."""
        return self._action_map

    @property
    def description(self) -> str:
        """The plan description, e.g. ``"rich"`` or ``"bump-run:action_map=1,0,3,2"``."""
        if self._action_map is None:
            return self.kind
        return f"{self.kind}:action_map=" + ",".join(str(d) for d in self._action_map.to_json())

    def with_offset(self, offset: int):
        """The same plan reading its digits from another offset."""
        return type(self)(self._source, offset, self._action_map)

    def params(self) -> dict[str, Any]:
        """JSON-ready parameters: ``plan``, ``source`` and the action map (None: identity)."""
        amap = None if self._action_map is None else self._action_map.to_json()
        return {"plan": self.kind, "source": self.source_name, "action_map": amap}

    def map_for(self, n_actions: int) -> ActionMap:
        """The map c used for a world with ``n_actions`` actions (validated)."""
        if self._action_map is None:
            return ActionMap.identity(n_actions)
        self._action_map.check_world(n_actions)
        return self._action_map

    def to_json(self) -> dict[str, Any]:
        """The plan as ``{"plan", "source", "action_map", "offset"}``."""
        return {**self.params(), "offset": self._offset}

    def __repr__(self) -> str:
        extra = "" if self._action_map is None else f", action_map={self._action_map!r}"
        return f"{type(self).__name__}({self.source_name!r}, offset={self._offset}{extra})"


class RichPlan(DigitPlan):
    """The plan u~ read from a digit source: u_n = c(alpha_(offset + n - 1)).

    Parameters as :class:`DigitPlan`; ``offset`` is the position of the digit giving u_1.
    """

    __slots__ = ()

    kind = "rich"

    def iid_action_probabilities(self, n_actions: int) -> np.ndarray:
        """P(u_n = a) for every action a when the digits are i.i.d. uniform in base b.

        Under such digits this plan drives a Markov chain on the states (the law of
        :func:`uniplan.analysis.hitting.hitting_times`); the probability of action a is
        the share of digits d with c(d) = a (uniform for the identity map).
        """
        amap = self.map_for(n_actions)
        return np.bincount(amap.lut, minlength=n_actions) / float(amap.base)

    def digits(self, start: int, count: int, base: int) -> np.ndarray:
        """Digits alpha at positions ``offset + start .. offset + start + count - 1``."""
        start, count = _check_range(start, count)
        return np.asarray(
            self._source.digits(self._offset + start, count, base=base), dtype=np.uint8
        )

    def actions(self, start: int, count: int, n_actions: int) -> np.ndarray:
        """The actions u_(start+1) .. u_(start+count) as ``uint8`` in 0..n_actions-1."""
        amap = self.map_for(n_actions)
        digits = self.digits(start, count, amap.base)
        return digits if amap.is_identity else amap.apply(digits)


def _action_map_param(value: Any, name: str) -> ActionMap:
    if isinstance(value, ActionMap):
        return value
    if isinstance(value, str):
        return ActionMap.parse(value)
    try:
        return ActionMap(list(value))
    except TypeError:
        raise InputError(
            f"{name}: expected digits like '1032' or [1, 0, 3, 2], got {value!r}"
        ) from None


def _check_range(start: Any, count: Any) -> tuple[int, int]:
    return check_offset(start, "start"), check_int(count, "count", low=0)
