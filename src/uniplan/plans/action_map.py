"""The digit-to-action map c : B -> U of the paper (Section 3).

A rich plan reads the digits alpha_1 alpha_2 ... of a number in base b and applies the
action c(alpha_n) at stage n. For a world with k actions the default base is b = k and
c is the identity: digit d -> action d, which for a 2-D grid is the paper's order
0 -> v_l (left), 1 -> v_r (right), 2 -> v_u (up), 3 -> v_d (down)
(convention 2 of docs/conventions.md).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from uniplan.errors import InputError

__all__ = ["ActionMap"]


class ActionMap:
    """A map c from the digits {0, ..., b-1} of base b to the actions {0, ..., k-1}.

    Parameters
    ----------
    mapping : sequence of int
        ``mapping[d]`` is the action c(d) applied for digit d; its length is the base b.
        Every action 0..k-1 (k = ``max(mapping) + 1``, or ``n_actions`` when given) must
        be the image of at least one digit, otherwise some moves could never be applied
        and the plan could not be universal.
    n_actions : int, optional
        k, the number of actions of the world the map is meant for.

    Examples
    --------
    >>> c = ActionMap([1, 0, 3, 2])          # swap left/right and up/down
    >>> c.base, c.n_actions
    (4, 4)
    >>> c.apply(np.array([0, 1, 2, 3], dtype=np.uint8)).tolist()
    [1, 0, 3, 2]
    """

    __slots__ = ("_lut",)

    def __init__(self, mapping: Sequence[int] | np.ndarray, n_actions: int | None = None):
        values = _as_int_list(mapping)
        if len(values) < 2 or len(values) > 36:
            raise InputError(f"action map: expected 2..36 digits, got {len(values)}")
        k = max(values) + 1 if n_actions is None else int(n_actions)
        if k < 1 or k > 255:
            raise InputError(f"action map: expected 1..255 actions, got {k}")
        bad = [v for v in values if not 0 <= v < k]
        if bad:
            raise InputError(f"action map: expected actions in 0..{k - 1}, got {bad[0]}")
        missing = sorted(set(range(k)) - set(values))
        if missing:
            raise InputError(
                f"action map: every action 0..{k - 1} must be the image of a digit, "
                f"action {missing[0]} is never applied"
            )
        lut = np.asarray(values, dtype=np.uint8)
        lut.setflags(write=False)
        self._lut = lut

    @classmethod
    def identity(cls, n_actions: int) -> ActionMap:
        """The default map of convention 2 of docs/conventions.md: digit d -> action d, base k."""
        return cls(range(int(n_actions)), n_actions=n_actions)

    @classmethod
    def parse(cls, text: str, n_actions: int | None = None) -> ActionMap:
        """Parse ``"1,0,3,2"`` or ``"1032"`` (one character per digit) into a map."""
        parts = text.split(",") if "," in text else list(text.strip())
        try:
            values = [int(p, 36) for p in parts]
        except ValueError:
            raise InputError(f"action map {text!r}: expected digits like '0,1,2,3'") from None
        return cls(values, n_actions=n_actions)

    @property
    def base(self) -> int:
        """b, the base of the digits this map reads."""
        return int(self._lut.size)

    @property
    def n_actions(self) -> int:
        """k, the number of actions in the image."""
        return int(self._lut.max()) + 1

    @property
    def lut(self) -> np.ndarray:
        """The lookup table ``lut[d] = c(d)`` (read-only ``uint8``)."""
        return self._lut

    @property
    def is_identity(self) -> bool:
        """True for the default map d -> d."""
        return bool(np.array_equal(self._lut, np.arange(self.base)))

    def apply(self, digits: np.ndarray) -> np.ndarray:
        """Actions c(alpha_n) for an array of base-b digits (``uint8``)."""
        return self._lut[digits]

    def check_world(self, n_actions: int) -> None:
        """Raise InputError unless this map fits a world with ``n_actions`` actions."""
        if self.n_actions != n_actions:
            raise InputError(
                f"action map: the world has {n_actions} actions, the map produces {self.n_actions}"
            )

    def to_json(self) -> list[int]:
        """The lookup table as a list: entry d is c(d)."""
        return self._lut.tolist()

    def __eq__(self, other: object) -> bool:
        return isinstance(other, ActionMap) and np.array_equal(self._lut, other._lut)

    def __hash__(self) -> int:
        return hash(self._lut.tobytes())

    def __repr__(self) -> str:
        return f"ActionMap({self._lut.tolist()})"


def _as_int_list(mapping: Sequence[int] | np.ndarray) -> list[int]:
    try:
        values = [int(v) for v in mapping]
    except (TypeError, ValueError):
        raise InputError(f"action map: expected a sequence of ints, got {mapping!r}") from None
    if any(float(v) != float(orig) for v, orig in zip(values, mapping, strict=True)):
        raise InputError(f"action map: expected integers, got {list(mapping)!r}")
    return values
