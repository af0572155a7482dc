"""Continuous plans: scale-free, dynamic step, fixed step and the feedback plan ``bump-halve``.

Every plan reads base-2d digits alpha from a digit source starting at ``offset`` and maps
digit 0 -> -x, 1 -> +x, 2k -> +e_k, 2k + 1 -> -e_k (convention 9; in the plane 0, 1, 2, 3
are left, right, up, down). Step sizes are always s0 * 2^-e for an integer exponent
e >= 0, so positions stay on the exact lattice x_I + p * s0 * 2^-M (see
:mod:`uniplan.continuous.run`). ``walk`` names the kernel family that executes a plan
(the runner's table).

* :class:`ScaleFreePlan` (paper Section 4.2, convention 6): stage n uses the digit
  alpha_n and the step s0 * 2^-phi(eta_w(n)); proven universal for GCGR regions.
* :class:`DynamicStepPlan` (paper Section 6, Fig. 5f, convention 7): iteration k reads
  alpha_(2k) for the direction and alpha_(2k+1) to update the size (0, 1, 2 double it up
  to s0, 3 halves it). One iteration is one step. Not proven universal.
* :class:`FixedStepPlan`: a rich plan at one resolution, step s.
* :class:`BumpHalvePlan` (convention 11, docs/feedback.md): one digit per step for the
  direction; a blocked move halves the step, a free move doubles it (never above s0).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from uniplan.checks import check_int, check_offset, nonnegative_int_param, positive_real_param
from uniplan.continuous.schedules import segment_table, validate_w
from uniplan.plans.registry import describe_plan
from uniplan.plans.rich import resolve_source, source_name

__all__ = [
    "BumpHalvePlan",
    "ContinuousPlan",
    "DynamicStepPlan",
    "FixedStepPlan",
    "ScaleFreePlan",
    "resolve_source",
]


def _check_length(value, what: str) -> float | None:
    return None if value is None else positive_real_param(value, what)


@dataclass(frozen=True)
class ContinuousPlan:
    """Common part of the continuous plans: the digit source, the offset, the unit step s0."""

    source: object
    offset: int = 0
    s0: float | None = None

    kind = "abstract"
    family = "continuous"
    walk = "schedule"
    digits_per_step = 1
    parameters: ClassVar[dict] = {"s0": positive_real_param}

    def __post_init__(self) -> None:
        object.__setattr__(self, "offset", check_offset(self.offset))
        object.__setattr__(self, "s0", _check_length(self.s0, "s0"))

    def unit_step(self, world) -> float:
        """s0: the given unit step, else half the width of the world's bounding box."""
        return self.s0 if self.s0 is not None else world.width / 2

    def with_offset(self, offset: int) -> ContinuousPlan:
        """The same plan reading its digits from another offset."""
        return replace(self, offset=offset)

    @property
    def name(self) -> str:
        """A label ``"kind(source@offset)"``, e.g. ``"scale-free(pi@0)"``."""
        return f"{self.kind}({source_name(self.source)}@{self.offset})"

    @property
    def description(self) -> str:
        """The plan description, e.g. ``"scale-free:w=1"`` or ``"fixed:s=0.01"``."""
        return describe_plan(self.kind, {k: getattr(self, k) for k in self.parameters})

    def params(self) -> dict:
        """JSON-ready parameters of the plan."""
        return {"plan": self.kind, "source": source_name(self.source), "s0": self.s0}


@dataclass(frozen=True)
class ScaleFreePlan(ContinuousPlan):
    """The scale-free plan gamma_{alpha,w}(n) = s0 * 2^-phi(eta_w(n)) * c(alpha_n).

    Parameters
    ----------
    source : str or DigitSource
        The digit sequence alpha (base 4).
    offset : int
        Digit position of alpha_1.
    w : float
        Segment weight w > 0 (the paper's simulations use w = 1).
    s0 : float, optional
        Unit step (step 2^0); default half the width of the world's box.
    """

    w: float = 1.0
    kind = "scale-free"
    parameters: ClassVar[dict] = {"w": positive_real_param, "s0": positive_real_param}

    def __post_init__(self) -> None:
        super().__post_init__()
        validate_w(self.w)
        object.__setattr__(self, "w", float(self.w))

    def schedule(self, max_steps: int) -> tuple[np.ndarray, np.ndarray]:
        """(first stage, exponent) of every segment up to stage max_steps."""
        return segment_table(self.w, max(1, max_steps))

    def params(self) -> dict:
        """JSON-ready parameters of the plan, including w."""
        return {**super().params(), "w": self.w}


@dataclass(frozen=True)
class FixedStepPlan(ContinuousPlan):
    """A rich plan at one resolution: every stage n moves s * c(alpha_n).

    ``s`` is the step; when omitted it is s0 / 32 (s0 defaulting to half the box width).
    """

    s: float | None = None
    kind = "fixed"
    parameters: ClassVar[dict] = {"s": positive_real_param, "s0": positive_real_param}

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "s", _check_length(self.s, "s"))

    def unit_step(self, world) -> float:
        """The step s: as given, else s0 / 32 (s0 defaulting to half the box width)."""
        if self.s is not None:
            return self.s
        return super().unit_step(world) / 32

    def schedule(self, max_steps: int) -> tuple[np.ndarray, np.ndarray]:
        """(first stage, exponent) of the single segment: stage 1, exponent 0."""
        return np.ones(1, dtype=np.int64), np.zeros(1, dtype=np.int64)

    def params(self) -> dict:
        """JSON-ready parameters of the plan, including s."""
        return {**super().params(), "s": self.s}


@dataclass(frozen=True)
class DynamicStepPlan(ContinuousPlan):
    """The dynamic step plan of Section 6 (two digits per step, convention 7).

    Parameters
    ----------
    source, offset, s0
        As for every continuous plan.
    depth : int, optional
        The cap M of ``dynamic:depth=M`` (convention 14): the size never goes below
        s0 * 2^-M, a halving at depth M keeps it. Without it the plan is the paper's,
        and a run that asks for a step finer than the lattice stops with ``DEPTH_LIMIT``.
    """

    depth: int | None = None
    kind = "dynamic"
    walk = "dynamic"
    digits_per_step = 2
    parameters: ClassVar[dict] = {"s0": positive_real_param, "depth": nonnegative_int_param}

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.depth is not None:
            object.__setattr__(self, "depth", check_int(self.depth, "depth", low=0, high=50))

    def params(self) -> dict:
        """JSON-ready parameters of the plan; a capped plan adds ``depth_cap`` = M (not
        ``depth``, which a run's JSON uses for the lattice depth)."""
        out = super().params()
        return out if self.depth is None else {**out, "depth_cap": self.depth}


@dataclass(frozen=True)
class BumpHalvePlan(ContinuousPlan):
    """``bump-halve``: one digit per step for the direction; halve on a bump, double
    after a free move (never above s0)."""

    kind = "bump-halve"
    walk = "bump"
