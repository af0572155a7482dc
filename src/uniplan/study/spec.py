"""Study specs: a TOML file naming worlds, digit sources, plans and the trial protocol.

A study is the cross product worlds x sources x plans; each element is a *condition*
that runs ``trials`` trials, trial i (i = 1..n) reading the digits from offset
``first_offset + (i - 1) * spacing`` (the paper's protocol, DESIGN convention 5), each
with a budget of ``max_steps`` steps. Example::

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

PLAN_KINDS = ("rich", "scale-free", "dynamic", "fixed")
COALESCE_MODES = ("auto", "merge", "sweep", "off")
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

    @property
    def label(self) -> str:
        """The name used in condition keys and reports."""
        if self.name:
            return self.name
        if self.kind == "scale-free":
            return f"scale-free:w={self.w:g}"
        if self.kind == "fixed" and self.s is not None:
            return f"fixed:s={self.s:g}"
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
        return f"{self.world.name}|{self.source}|{self.plan.label}"


@dataclass(frozen=True)
class StudySpec:
    """A validated study spec. ``spec_hash`` covers every field that changes results."""

    name: str
    worlds: tuple[WorldSpec, ...]
    sources: tuple[str, ...]
    plans: tuple[PlanSpec, ...]
    trials: int = 1000
    spacing: int = 100_000
    first_offset: int = 0
    max_steps: int = 10_000_000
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
        """Digit offset of trial i (1-based): first_offset + (i - 1) * spacing."""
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
            "plans": [dataclasses.asdict(p) for p in self.plans],
            "trials": self.trials,
            "spacing": self.spacing,
            "first_offset": self.first_offset,
            "max_steps": self.max_steps,
        }

    @property
    def spec_hash(self) -> str:
        text = json.dumps(self.identity(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def to_json(self) -> dict[str, Any]:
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
    except OSError as exc:
        raise SpecError(f"{path}: cannot read study spec ({exc.strerror})") from None
    return parse_spec(text, origin=str(path), base_dir=path.parent)


def parse_spec(text: str, origin: str = "<spec>", base_dir: Path | None = None) -> StudySpec:
    """Parse and validate the TOML text of a study spec."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{origin}: invalid TOML: {exc}") from None
    return _Validator(text, origin, base_dir).study(data)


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
    )


# --------------------------------------------------------------------------- validation

_TOP_KEYS = {
    "name", "title", "description", "paper", "figure", "trials", "spacing",
    "first_offset", "max_steps", "batch", "coalesce", "sources", "worlds", "plans", "quick",
}  # fmt: skip
_WORLD_KEYS = {"name", "spec", "start", "goal", "goal_radius"}
_PLAN_KEYS = {"kind", "name", "action_map", "w", "s0", "s", "collision"}
_QUICK_KEYS = {"trials", "max_steps", "spacing"}


class _Validator:
    """Checks keys and types; finds the line of a key by scanning the TOML text."""

    def __init__(self, text: str, origin: str, base_dir: Path | None) -> None:
        self.lines = text.splitlines()
        self.origin = origin
        self.base_dir = base_dir

    # -- locating keys (tomllib reports no positions for valid documents)
    def line_of(self, table: str | None, index: int | None, key: str | None) -> int | None:
        """1-based line of ``key`` in ``[table]`` / the index-th ``[[table]]``."""
        start, end = 0, len(self.lines)
        if table is not None:
            header = re.compile(rf"^\s*\[\[?\s*{re.escape(table)}\s*\]\]?\s*(#.*)?$")
            hits = [i for i, line in enumerate(self.lines) if header.match(line)]
            if index is not None and index < len(hits):
                start = hits[index]
            elif hits and index is None:
                start = hits[0]
            else:
                return self._top_key_line(table)
            if key is None:
                return start + 1
            start += 1
        for i in range(start, end):
            line = self.lines[i]
            if re.match(r"^\s*\[", line):
                break
            if key is not None and re.match(rf"^\s*[\"']?{re.escape(key)}[\"']?\s*=", line):
                return i + 1
        return self._top_key_line(table) if table is not None else None

    def _top_key_line(self, key: str) -> int | None:
        for i, line in enumerate(self.lines):
            if re.match(r"^\s*\[", line):
                return None
            if re.match(rf"^\s*{re.escape(key)}\s*=", line):
                return i + 1
        return None

    def error(self, where: tuple, message: str) -> SpecError:
        table, index, key = where
        line = self.line_of(table, index, key)
        dotted = ".".join(
            p for p in (table, None if index is None else f"[{index}]", key) if p is not None
        ).replace(".[", "[")
        place = f"{self.origin}, line {line}" if line else self.origin
        if not dotted:
            return SpecError(f"{place}: {message}")
        return SpecError(f"{place}: key '{dotted}': {message}")

    # -- typed getters
    def check_keys(self, data: dict, allowed: set[str], table: str | None, index=None) -> None:
        for key in data:
            if key not in allowed:
                hint = ", ".join(sorted(allowed))
                raise self.error((table, index, key), f"unknown key (expected one of: {hint})")

    def get(self, data, key, kinds, where, default=None, required=False):
        if key not in data:
            if required:
                table, index, _ = where
                raise self.error((table, index, None), f"missing required key '{key}'")
            return default
        value = data[key]
        if isinstance(value, bool) and bool not in kinds:
            ok = False
        else:
            ok = isinstance(value, kinds)
        if not ok:
            names = " or ".join(_type_name(k) for k in kinds)
            raise self.error(where, f"expected {names}, got {_type_name(type(value))} {value!r}")
        return value

    def positive_int(self, data, key, where, default, minimum=1):
        value = self.get(data, key, (int,), where, default)
        if value < minimum:
            raise self.error(where, f"expected an integer >= {minimum}, got {value}")
        return value

    # -- sections
    def study(self, data: dict) -> StudySpec:
        self.check_keys(data, _TOP_KEYS, None)
        top = lambda k: (None, None, k)  # noqa: E731
        name = self.get(data, "name", (str,), top("name"), required=True)
        if not _NAME_RE.match(name):
            raise self.error(top("name"), f"expected letters, digits, '_.+-', got {name!r}")
        sources = self.sources(data)
        worlds = self.worlds(data)
        plans = self.plans(data)
        quick = self.get(data, "quick", (dict,), top("quick"), {})
        self.check_keys(quick, _QUICK_KEYS, "quick")
        return StudySpec(
            name=name,
            worlds=worlds,
            sources=sources,
            plans=plans,
            trials=self.positive_int(data, "trials", top("trials"), 1000),
            spacing=self.positive_int(data, "spacing", top("spacing"), 100_000),
            first_offset=self.positive_int(data, "first_offset", top("first_offset"), 0, 0),
            max_steps=self.positive_int(data, "max_steps", top("max_steps"), 10_000_000),
            batch=self.positive_int(data, "batch", top("batch"), 50),
            coalesce=self.coalesce(data),
            title=self.get(data, "title", (str,), top("title"), ""),
            description=self.get(data, "description", (str,), top("description"), ""),
            paper=self.get(data, "paper", (str,), top("paper"), ""),
            figure=self.get(data, "figure", (bool,), top("figure"), True),
            quick_trials=self.positive_int(quick, "trials", ("quick", None, "trials"), None)
            if "trials" in quick
            else None,
            quick_max_steps=self.positive_int(quick, "max_steps", ("quick", None, "max_steps"), 1)
            if "max_steps" in quick
            else None,
            quick_spacing=self.positive_int(quick, "spacing", ("quick", None, "spacing"), 1)
            if "spacing" in quick
            else None,
            path=self.origin if self.base_dir is not None else None,
        )

    def coalesce(self, data: dict) -> str:
        """The engine's exact coalescing: auto (default), merge, sweep or off."""
        value = self.get(data, "coalesce", (bool, str), (None, None, "coalesce"), "auto")
        if isinstance(value, bool):
            return "merge" if value else "off"
        if value not in COALESCE_MODES:
            raise self.error(
                (None, None, "coalesce"), f"expected one of {COALESCE_MODES}, got {value!r}"
            )
        return value

    def sources(self, data: dict) -> tuple[str, ...]:
        where = (None, None, "sources")
        sources = self.get(data, "sources", (list,), where, required=True)
        if not sources:
            raise self.error(where, "expected at least one digit source, got []")
        for s in sources:
            if not isinstance(s, str) or not s:
                raise self.error(where, f"expected source names (strings), got {s!r}")
        if len(set(sources)) != len(sources):
            raise self.error(where, f"duplicate source in {sources!r}")
        return tuple(sources)

    def worlds(self, data: dict) -> tuple[WorldSpec, ...]:
        where = (None, None, "worlds")
        items = self.get(data, "worlds", (list,), where, required=True)
        if not items:
            raise self.error(where, "expected at least one [[worlds]] table")
        out = [self.world(item, i) for i, item in enumerate(items)]
        names = [w.name for w in out]
        for i, n in enumerate(names):
            if names.index(n) != i:
                raise self.error(("worlds", i, "name"), f"duplicate world name {n!r}")
        return tuple(out)

    def world(self, item: Any, i: int) -> WorldSpec:
        if not isinstance(item, dict):
            raise self.error((None, None, "worlds"), "expected [[worlds]] tables")
        self.check_keys(item, _WORLD_KEYS, "worlds", i)
        at = lambda k: ("worlds", i, k)  # noqa: E731
        spec = self.get(item, "spec", (str,), at("spec"), required=True)
        name = self.get(item, "name", (str,), at("name"), f"world{i + 1}")
        if not _NAME_RE.match(name):
            raise self.error(at("name"), f"expected letters, digits, '_.+-', got {name!r}")
        radius = self.get(item, "goal_radius", (int, float), at("goal_radius"))
        if radius is not None and not radius > 0:
            raise self.error(at("goal_radius"), f"expected a radius > 0, got {radius}")
        spec, digest = self.resolve_world_file(spec, at("spec"))
        return WorldSpec(
            name=name,
            spec=spec,
            start=self.place(item, "start", at("start")),
            goal=self.place(item, "goal", at("goal")),
            goal_radius=None if radius is None else float(radius),
            file_sha256=digest,
        )

    def resolve_world_file(self, spec: str, where) -> tuple[str, str | None]:
        """A spec naming an existing file becomes an absolute path plus a content hash."""
        if ":" in spec.split("/")[0] and not Path(spec).exists():
            return spec, None  # generator spec such as random:100x100:...
        path = Path(spec)
        if not path.is_absolute() and self.base_dir is not None:
            path = self.base_dir / path
        if not path.is_file():
            raise self.error(where, f"world file not found: {spec!r}")
        return str(path.resolve()), hashlib.sha256(path.read_bytes()).hexdigest()

    def place(self, item: dict, key: str, where) -> tuple[float, ...] | str | None:
        value = self.get(item, key, (list, str), where)
        if value is None:
            return None
        if isinstance(value, str):
            if value not in CORNERS:
                raise self.error(where, f"expected [x, y] or one of {CORNERS}, got {value!r}")
            return value
        if len(value) < 2 or not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in value
        ):
            raise self.error(where, f"expected [x, y] with numbers, got {value!r}")
        return tuple(value)

    def plans(self, data: dict) -> tuple[PlanSpec, ...]:
        items = self.get(data, "plans", (list,), (None, None, "plans"), [{"kind": "rich"}])
        out = []
        for i, item in enumerate(items):
            if not isinstance(item, dict):
                raise self.error((None, None, "plans"), "expected [[plans]] tables")
            out.append(self.plan(item, i))
        labels = [p.label for p in out]
        for i, label in enumerate(labels):
            if labels.index(label) != i:
                raise self.error(("plans", i, "name"), f"duplicate plan {label!r}: name it")
        return tuple(out)

    def plan(self, item: dict, i: int) -> PlanSpec:
        self.check_keys(item, _PLAN_KEYS, "plans", i)
        at = lambda k: ("plans", i, k)  # noqa: E731
        kind = self.get(item, "kind", (str,), at("kind"), "rich")
        if kind not in PLAN_KINDS:
            raise self.error(at("kind"), f"expected one of {PLAN_KINDS}, got {kind!r}")
        amap = self.get(item, "action_map", (list,), at("action_map"))
        if amap is not None and not all(isinstance(a, int) and a >= 0 for a in amap):
            raise self.error(at("action_map"), f"expected non-negative integers, got {amap!r}")
        w = float(self.get(item, "w", (int, float), at("w"), 1.0))
        if not w > 0:
            raise self.error(at("w"), f"expected w > 0, got {w}")
        s0 = self.get(item, "s0", (int, float), at("s0"))
        s = self.get(item, "s", (int, float), at("s"))
        for key, v in (("s0", s0), ("s", s)):
            if v is not None and not v > 0:
                raise self.error(at(key), f"expected a step > 0, got {v}")
        if kind == "fixed" and s is None:
            raise self.error(at("kind"), "a fixed plan needs a step size 's'")
        collision = self.get(item, "collision", (str,), at("collision"), "endpoint")
        if collision not in ("endpoint", "segment"):
            raise self.error(at("collision"), f"expected endpoint or segment, got {collision!r}")
        return PlanSpec(
            kind=kind,
            name=self.get(item, "name", (str,), at("name"), ""),
            action_map=None if amap is None else tuple(amap),
            w=w,
            s0=None if s0 is None else float(s0),
            s=None if s is None else float(s),
            collision=collision,
        )


def _type_name(kind: type) -> str:
    return {
        int: "an integer",
        float: "a number",
        str: "a string",
        bool: "a boolean",
        list: "an array",
        dict: "a table",
    }.get(kind, kind.__name__)
