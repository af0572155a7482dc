"""Feedback plans for discrete worlds: rich plans that react to a bump sensor.

The robot learns one bit after every action: whether it was *blocked* (``f(x, u) = x``,
the state did not change; convention 11 of docs/conventions.md). A feedback plan keeps a
digit pointer p (starting at the plan's offset) into the digit sequence alpha and
decides its next action u from the digits and the bumps so far:

* ``bump-skip``: without a bump, u = c(alpha_p) and p advances by one. After a bump of
  action v, the digits naming v again are skipped (p advances over them, no action is
  applied for them) and u is the first c(alpha_q) != v, q >= p; then p = q + 1.
* ``bump-reflect``: after a bump of a digit-driven action v, u = opp(v) (no digit is
  read); otherwise (no bump, or the bumped action was itself a reflection)
  u = c(alpha_p), p advances by one. opp pairs the actions 2i <-> 2i+1 (on a grid the
  opposite move: left/right, up/down); an odd last action is its own opposite.
* ``bump-run``: a digit is read only at the start and after a bump; otherwise the last
  action is repeated ("run straight until blocked").

Steps count every applied action, blocked attempts included; skipped digits are not
steps (convention 4). Proofs and measurements: docs/feedback.md.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from uniplan.errors import InputError
from uniplan.plans.rich import DigitPlan

__all__ = [
    "FEEDBACK_KINDS",
    "BumpReflectPlan",
    "BumpRunPlan",
    "BumpSkipPlan",
    "FeedbackPlan",
    "feedback_plan",
    "opposite_actions",
]

FEEDBACK_KINDS: dict[str, int] = {"bump-skip": 0, "bump-reflect": 1, "bump-run": 2}
"""Discrete feedback plan kinds and their kernel codes."""


def opposite_actions(n_actions: int) -> np.ndarray:
    """opp(u) = u XOR 1 (2i <-> 2i+1), an odd last action mapping to itself (``uint8``)."""
    u = np.arange(n_actions, dtype=np.int64)
    opp = u ^ 1
    opp[opp >= n_actions] = u[opp >= n_actions]
    return opp.astype(np.uint8)


class FeedbackPlan(DigitPlan):
    """Base of the discrete feedback plans; use :class:`BumpSkipPlan`,
    :class:`BumpReflectPlan`, :class:`BumpRunPlan` or ``make_plan("bump-skip")``.

    Parameters as :class:`~uniplan.plans.rich.DigitPlan`: ``source`` (alpha), ``offset``
    (the position p_0 of the first digit read), ``action_map`` (c : B -> U).
    """

    __slots__ = ()

    kind = "feedback"
    digits_per_step = None  # a bump consumes digits of its own

    def __init__(self, source: Any = "pi", offset: int = 0, action_map: Any = None):
        if self.kind not in FEEDBACK_KINDS:
            raise InputError(
                f"plan: expected one of {', '.join(FEEDBACK_KINDS)}, got {self.kind!r}"
            )
        super().__init__(source, offset, action_map)

    @property
    def code(self) -> int:
        """The kernel's code of the kind (:data:`FEEDBACK_KINDS`)."""
        return FEEDBACK_KINDS[self.kind]


class BumpSkipPlan(FeedbackPlan):
    """``bump-skip``: after a bump of v, skip the digits naming v."""

    __slots__ = ()
    kind = "bump-skip"


class BumpReflectPlan(FeedbackPlan):
    """``bump-reflect``: after a bump of a digit's action v, apply opp(v) (no digit)."""

    __slots__ = ()
    kind = "bump-reflect"


class BumpRunPlan(FeedbackPlan):
    """``bump-run``: repeat the action until it bumps; read a digit only after a bump."""

    __slots__ = ()
    kind = "bump-run"


def feedback_plan(kind: str, source: Any = "pi", offset: int = 0, action_map: Any = None):
    """The feedback plan of ``kind`` (a convenience for :func:`uniplan.plans.make_plan`)."""
    classes = {c.kind: c for c in (BumpSkipPlan, BumpReflectPlan, BumpRunPlan)}
    if kind not in classes:
        raise InputError(f"plan: expected one of {', '.join(classes)}, got {kind!r}")
    return classes[kind](source, offset, action_map)
