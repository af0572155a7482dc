"""Study specs: a TOML file naming worlds, digit sources, plans and the trial protocol.

A study is the cross product worlds x sources x plans; each element is a *condition*
that runs ``trials`` trials, trial i (i = 1..n) reading the digits from offset
``first_offset + (i - 1) * spacing`` (the paper's protocol, docs/conventions.md item
5), each with a budget of ``max_steps`` steps. Example::

    name = "grid-pi"
    title = "100x100 grid world, digits of pi"
    trials = 1000
    spacing = 100_000
    max_steps = 10_000_000
    batch = 50                       # trials per task; does not change results
    coalesce = "auto"                # engine's exact coalescing; does not change results
    sources = ["pi", "random:seed=7"]

    [[worlds]]
    name = "grid-a"
    spec = "random:100x100:density=0.29:seed=1"
    start = "top-left"               # or [x, y]; nearest free cell to that corner
    goal = "bottom-right"

    [[plans]]
    kind = "rich"                    # rich | scale-free | dynamic | fixed
    # or, as in Python and on the command line: plans = ["rich", "scale-free:w=1"]

    design = "spaced"                # or "back-to-back": each trial starts where the
                                     # previous one stopped (no spacing)
    [quick]                          # used by --quick (keys: trials, max_steps, spacing)
    trials = 100
    max_steps = 1_000_000

Every key is checked before anything runs: an unknown key or a wrong type raises
:class:`~uniplan.errors.SpecError` naming the file, the line and the key.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from uniplan.errors import SpecError
from uniplan.limits import DEFAULT_MAX_STEPS, DEFAULT_SPACING, DEFAULT_TRIALS
from uniplan.plans.registry import PLAN_CLASSES

__all__ = [
    "CORNERS",
    "PLAN_KINDS",
    "Condition",
    "PlanSpec",
    "StudySpec",
    "WorldSpec",
    "load_spec",
    "parse_spec",
    "spec_from_json",
]

PLAN_KINDS = tuple(PLAN_CLASSES)

CORNERS = ("top-left", "top-right", "bottom-left", "bottom-right")
_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")


@dataclass(frozen=True)
class WorldSpec:
    """One world of a study: a file path or generator spec, a start and a goal.

    ``start``/``goal`` are a cell ``(x, y)`` (discrete), a point (planar), a corner name
    (the free state nearest that corner) or None (the world's own marks).
    """

    name: str
    spec: str
    start: tuple[float, ...] | str | None = None
    goal: tuple[float, ...] | str | None = None
    goal_radius: float | None = None
    file_sha256: str | None = None  # content hash when ``spec`` is a file


@dataclass(frozen=True)
class PlanSpec:
    """A plan kind and its parameters (paper: u~, gamma_{alpha,w}, the dynamic rule)."""

    kind: str = "rich"
    name: str = ""
    action_map: tuple[int, ...] | None = None
    w: float = 1.0
    s0: float | None = None
    s: float | None = None
    collision: str = "endpoint"
    depth: int | None = None

    def identity(self) -> dict[str, Any]:
        """The fields as a dict; ``depth`` (the cap of ``dynamic:depth=M``) only when set,
        so that stored studies keep their hash."""
        out = dataclasses.asdict(self)
        if out["depth"] is None:
            del out["depth"]
        return out

    @property
    def label(self) -> str:
        """The name used in condition keys and reports."""
        if self.name:
            return self.name
        if self.kind == "scale-free":
            return f"scale-free:w={self.w:g}"
        if self.kind == "fixed" and self.s is not None:
            return f"fixed:s={self.s:g}"
        if self.kind == "dynamic" and self.depth is not None:
            return f"dynamic:depth={self.depth}"
        return self.kind


@dataclass(frozen=True)
class Condition:
    """One element of worlds x sources x plans; its ``key`` identifies it in the store."""

    index: int
    world: WorldSpec
    source: str
    plan: PlanSpec

    @property
    def key(self) -> str:
        """The store key ``"world|source|plan"`` (world name, source, plan label)."""
        return f"{self.world.name}|{self.source}|{self.plan.label}"


@dataclass(frozen=True)
class StudySpec:
    """A validated study spec. ``spec_hash`` covers every field that changes results."""

    name: str
    worlds: tuple[WorldSpec, ...]
    sources: tuple[str, ...]
    plans: tuple[PlanSpec, ...]
    trials: int = DEFAULT_TRIALS
    spacing: int = DEFAULT_SPACING
    first_offset: int = 0
    max_steps: int = DEFAULT_MAX_STEPS
    batch: int = 50
    coalesce: str = "auto"
    title: str = ""
    description: str = ""
    paper: str = ""
    figure: bool = True
    quick_trials: int | None = None
    quick_max_steps: int | None = None
    quick_spacing: int | None = None
    path: str | None = None
    design: str = "spaced"
    """``"spaced"``: trial i at ``first_offset + (i - 1) spacing`` (the paper's protocol);
    ``"back-to-back"``: trial 1 at ``first_offset``, each next trial from the digit after
    the last one its predecessor read (disjoint windows: i.i.d. trials under i.i.d.
    digits)."""

    @property
    def conditions(self) -> tuple[Condition, ...]:
        """worlds x sources x plans, in that nesting order."""
        out = []
        for world in self.worlds:
            for source in self.sources:
                for plan in self.plans:
                    out.append(Condition(len(out), world, source, plan))
        return tuple(out)

    def offset_of(self, trial: int) -> int:
        """Digit offset of trial i (1-based) of the spaced design: first_offset + (i - 1)
        * spacing (a back-to-back trial's offset is known once its predecessor ran)."""
        return self.first_offset + (trial - 1) * self.spacing

    def quick(self) -> StudySpec:
        """The reduced version used by ``--quick`` (fewer trials, capped budget)."""
        trials = self.quick_trials if self.quick_trials is not None else min(self.trials, 50)
        budget = self.max_steps if self.quick_max_steps is None else self.quick_max_steps
        spacing = self.spacing if self.quick_spacing is None else self.quick_spacing
        return dataclasses.replace(
            self,
            trials=min(trials, self.trials),
            max_steps=min(budget, self.max_steps),
            spacing=spacing,
        )

    def identity(self) -> dict[str, Any]:
        """The result-relevant content (what ``spec_hash`` hashes)."""
        return {
            "worlds": [dataclasses.asdict(w) for w in self.worlds],
            "sources": list(self.sources),
            "plans": [p.identity() for p in self.plans],
            "trials": self.trials,
            "spacing": self.spacing,
            "first_offset": self.first_offset,
            "max_steps": self.max_steps,
            # the default design is left out, so stored studies keep their hash
            **({"design": self.design} if self.design != "spaced" else {}),
        }

    @property
    def spec_hash(self) -> str:
        """First 16 hex digits of the SHA-256 of :meth:`identity` as canonical JSON."""
        text = json.dumps(self.identity(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def to_json(self) -> dict[str, Any]:
        """The spec as a JSON-ready dict: :meth:`identity`, ``spec_hash`` and the other fields."""
        return {
            "name": self.name,
            "title": self.title,
            "description": self.description,
            "figure": self.figure,
            "spec_hash": self.spec_hash,
            "batch": self.batch,
            "coalesce": self.coalesce,
            "paper": self.paper,
            **self.identity(),
        }


def load_spec(path: str | Path) -> StudySpec:
    """Read and validate a study spec file (TOML); raise SpecError on any problem."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        reason = f"byte {exc.start}: {exc.reason}"
        raise SpecError(f"{path}: not a UTF-8 study spec ({reason})") from None
    except OSError as exc:
        raise SpecError(f"{path}: cannot read study spec ({exc.strerror})") from None
    return parse_spec(text, origin=str(path), base_dir=path.parent)


def parse_spec(text: str, origin: str = "<spec>", base_dir: Path | None = None) -> StudySpec:
    """Parse and validate the TOML text of a study spec."""
    try:
        data = tomllib.loads(text)
    except ValueError as exc:  # TOMLDecodeError, or an integer of more than 4300 digits
        raise SpecError(f"{origin}: invalid TOML: {' '.join(str(exc).split())}") from None
    except RecursionError:  # tomllib recurses once per level of nested arrays
        raise SpecError(f"{origin}: invalid TOML: arrays nested too deeply") from None
    from uniplan.study._spec_check import SpecChecker

    return SpecChecker(text, origin, base_dir).study(data)


def spec_from_json(data: dict[str, Any]) -> StudySpec:
    """Rebuild a spec from :meth:`StudySpec.to_json` (as stored in a results database)."""

    def place(v):
        return tuple(v) if isinstance(v, list) else v

    worlds = tuple(
        WorldSpec(**{**w, "start": place(w["start"]), "goal": place(w["goal"])})
        for w in data["worlds"]
    )
    plans = tuple(
        PlanSpec(**{**p, "action_map": None if p["action_map"] is None else tuple(p["action_map"])})
        for p in data["plans"]
    )
    return StudySpec(
        name=data["name"],
        worlds=worlds,
        sources=tuple(data["sources"]),
        plans=plans,
        trials=data["trials"],
        spacing=data["spacing"],
        first_offset=data["first_offset"],
        max_steps=data["max_steps"],
        batch=data.get("batch", 50),
        coalesce=data.get("coalesce", "auto"),
        title=data.get("title", ""),
        description=data.get("description", ""),
        figure=data.get("figure", True),
        paper=data.get("paper", ""),
        design=data.get("design", "spaced"),
    )
