"""Plan descriptions: one string names a plan in Python, on the command line and in specs.

A description is ``kind[:key=value]...``, for example ``"rich"``,
``"rich:action_map=1032"``, ``"scale-free:w=1"``, ``"scale-free:w=0.5:s0=0.25"``,
``"dynamic"``, ``"fixed:s=0.01"``. :func:`make_plan` turns a description (plus a digit
source and an offset) into a plan object; every plan kind validates its own parameters,
so an option that does not apply to a kind is refused with the same one-line message
wherever it was given.

A new plan kind is one class (attributes ``kind``, ``family``, ``parameters``; see
docs/architecture.md, "How to add a plan kind") plus one line in :data:`PLAN_CLASSES`.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import Any

from uniplan.errors import InputError

__all__ = [
    "PLAN_CLASSES",
    "check_plan_params",
    "describe_plan",
    "make_plan",
    "parse_plan",
    "plan_class",
    "plan_kinds",
]

PLAN_CLASSES: dict[str, str] = {
    "rich": "uniplan.plans.rich:RichPlan",
    "scale-free": "uniplan.continuous.plans:ScaleFreePlan",
    "dynamic": "uniplan.continuous.plans:DynamicStepPlan",
    "fixed": "uniplan.continuous.plans:FixedStepPlan",
    "bump-skip": "uniplan.plans.feedback:BumpSkipPlan",
    "bump-reflect": "uniplan.plans.feedback:BumpReflectPlan",
    "bump-run": "uniplan.plans.feedback:BumpRunPlan",
    "bump-halve": "uniplan.continuous.plans:BumpHalvePlan",
}
"""Plan kind -> ``"module:class"`` (imported on first use)."""


def plan_kinds(family: str | None = None) -> tuple[str, ...]:
    """The plan kinds, optionally only those of one world family."""
    kinds = tuple(PLAN_CLASSES)
    if family is None:
        return kinds
    return tuple(k for k in kinds if plan_class(k).family == family)


def plan_class(kind: str) -> type:
    """The class of a plan kind; InputError naming the known kinds otherwise."""
    entry = PLAN_CLASSES.get(kind) if isinstance(kind, str) else None
    if entry is None:
        raise InputError(f"plan: expected one of {', '.join(PLAN_CLASSES)}, got {kind!r}")
    module, _, name = entry.partition(":")
    return getattr(importlib.import_module(module), name)


def parse_plan(description: str) -> tuple[str, dict[str, str]]:
    """Split ``"kind:key=value:..."`` into the kind and its (unconverted) parameters."""
    if not isinstance(description, str) or not description.strip():
        raise InputError(f"plan: expected a description like 'scale-free:w=1', got {description!r}")
    kind, *pairs = description.strip().split(":")
    plan_class(kind)
    params: dict[str, str] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key or not value:
            raise InputError(f"plan {description!r}: expected key=value, got {pair!r}")
        if key in params:
            raise InputError(f"plan {description!r}: parameter {key!r} given twice")
        params[key] = value
    return kind, params


def check_plan_params(kind: str, params: Mapping[str, Any]) -> dict[str, Any]:
    """Validated, converted parameters of a plan kind (values may be text or numbers)."""
    cls = plan_class(kind)
    allowed: Mapping[str, Any] = cls.parameters
    out = {}
    for key, value in params.items():
        if key not in allowed:
            takes = ", ".join(allowed) or "no parameters"
            raise InputError(f"{key}: does not apply to a {kind} plan ({kind} takes {takes})")
        out[key] = allowed[key](value, key)
    return out


def describe_plan(kind: str, params: Mapping[str, Any]) -> str:
    """The canonical description of a kind and its given parameters (None values dropped)."""
    parts = [kind]
    for key, value in params.items():
        if value is not None:
            text = value.text() if hasattr(value, "text") else f"{value:g}"
            parts.append(f"{key}={text}")
    return ":".join(parts)


def make_plan(description: str = "rich", source: Any = "pi", offset: int = 0, **params: Any):
    """The plan named by ``description``, reading ``source`` from digit ``offset``.

    Parameters
    ----------
    description : str
        ``kind[:key=value]...`` (module docstring). Keyword ``params`` add to (and may
        not repeat) the description's parameters; None values are ignored.
    source : str or DigitSource
        alpha, e.g. ``"pi"`` or ``"random:seed=7"``.
    offset : int
        Digit position of the plan's first digit.
    """
    kind, given = parse_plan(description)
    for key, value in params.items():
        if value is None:
            continue
        if key in given:
            raise InputError(f"{key}: given twice (in the plan {description!r} and as an option)")
        given[key] = value
    return plan_class(kind)(source, offset, **check_plan_params(kind, given))
