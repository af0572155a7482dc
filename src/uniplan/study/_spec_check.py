"""Validation of study specs: every key and type checked, errors naming key and line.

``tomllib`` reports no positions for a valid document, so the line of a key is found
by scanning the text for ``key =`` inside its ``[table]`` or n-th ``[[table]]``.
"""

from __future__ import annotations

import hashlib
import math
import re
from pathlib import Path
from typing import Any

from uniplan import checks as _checks
from uniplan.checks import COALESCE_MODES
from uniplan.errors import SpecError
from uniplan.limits import (
    DEFAULT_MAX_STEPS,
    DEFAULT_SPACING,
    DEFAULT_TRIALS,
    MAX_POSITION,
    MAX_TRIALS,
)
from uniplan.plans.registry import check_plan_params, plan_class
from uniplan.study.spec import (
    _NAME_RE,
    CORNERS,
    PLAN_KINDS,
    PlanSpec,
    StudySpec,
    WorldSpec,
)

__all__ = ["SpecChecker"]

_TOP_KEYS = {
    "name", "title", "description", "paper", "figure", "trials", "spacing",
    "first_offset", "max_steps", "batch", "coalesce", "sources", "worlds", "plans", "quick",
    "design",
}  # fmt: skip
_WORLD_KEYS = {"name", "spec", "start", "goal", "goal_radius"}
_PLAN_KEYS = {"kind", "name", "action_map", "w", "s0", "s", "collision", "depth"}
_IMAGE_SUFFIXES = (".png", ".gif", ".bmp", ".tif", ".tiff")
_QUICK_KEYS = {"trials", "max_steps", "spacing"}
DESIGNS = ("spaced", "back-to-back")


class SpecChecker:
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

    def positive_int(self, data, key, where, default, minimum=1, maximum=MAX_POSITION):
        value = self.get(data, key, (int,), where, default)
        if value is None:
            return value
        if value < minimum:
            raise self.error(where, f"expected an integer >= {minimum}, got {value}")
        if value > maximum:
            why = "2^63 - 1, digit positions are 64-bit" if maximum == MAX_POSITION else "limit"
            raise self.error(where, f"expected at most {maximum:,} ({why}), got {value:,}")
        return value

    def real(self, data, key, where, default=None):
        """A finite number (int or float) or ``default`` when the key is absent."""
        value = self.get(data, key, (int, float), where, default)
        if value is not None and not math.isfinite(value):
            raise self.error(where, f"expected a finite number, got {value!r}")
        return value

    def last_position(self, spec: StudySpec, table: str | None = None) -> None:
        """Refuse a protocol whose last trial would read past digit position 2^63 - 1."""
        if spec.design == "back-to-back":  # every trial may read its whole budget (x2 a step)
            key, last = "max_steps", spec.first_offset + 2 * spec.trials * spec.max_steps
            what = (f"first_offset {spec.first_offset:,} + 2 x trials x max_steps "
                    f"{spec.max_steps:,}: back-to-back trials could read")  # fmt: skip
        else:
            key = "spacing"
            last = spec.first_offset + (spec.trials - 1) * spec.spacing + spec.max_steps
            what = (f"first_offset {spec.first_offset:,} + (trials - 1) x spacing "
                    f"{spec.spacing:,} + max_steps {spec.max_steps:,}: the last trial would "
                    "read")  # fmt: skip
        if last > MAX_POSITION:
            raise self.error(
                (table, None, key),
                f"{what} digit position {last:,}, beyond 2^63 - 1 (positions are 64-bit integers)",
            )

    # -- sections
    def study(self, data: dict) -> StudySpec:
        """The validated spec of the parsed TOML ``data`` (keys, types and ranges)."""
        spec = self._study(data)
        self.last_position(spec)
        self.last_position(spec.quick(), "quick")
        return spec

    def _study(self, data: dict) -> StudySpec:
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
            trials=self.positive_int(
                data, "trials", top("trials"), DEFAULT_TRIALS, maximum=MAX_TRIALS
            ),
            spacing=self.positive_int(data, "spacing", top("spacing"), DEFAULT_SPACING),
            first_offset=self.positive_int(data, "first_offset", top("first_offset"), 0, 0),
            max_steps=self.positive_int(data, "max_steps", top("max_steps"), DEFAULT_MAX_STEPS),
            batch=self.positive_int(data, "batch", top("batch"), 50),
            coalesce=self.coalesce(data),
            title=self.get(data, "title", (str,), top("title"), ""),
            description=self.get(data, "description", (str,), top("description"), ""),
            paper=self.get(data, "paper", (str,), top("paper"), ""),
            figure=self.get(data, "figure", (bool,), top("figure"), True),
            quick_trials=self.positive_int(
                quick, "trials", ("quick", None, "trials"), None, maximum=MAX_TRIALS
            )
            if "trials" in quick
            else None,
            quick_max_steps=self.positive_int(quick, "max_steps", ("quick", None, "max_steps"), 1)
            if "max_steps" in quick
            else None,
            quick_spacing=self.positive_int(quick, "spacing", ("quick", None, "spacing"), 1)
            if "spacing" in quick
            else None,
            path=self.origin if self.base_dir is not None else None,
            design=self.design(data),
        )

    def design(self, data: dict) -> str:
        """The trial design: spaced (default, the paper's) or back-to-back (no spacing)."""
        value = self.get(data, "design", (str,), (None, None, "design"), "spaced")
        if value not in DESIGNS:
            raise self.error((None, None, "design"), f"expected one of {DESIGNS}, got {value!r}")
        if value == "back-to-back" and "spacing" in data:
            raise self.error(
                (None, None, "spacing"),
                "a back-to-back design has no spacing (each trial starts where the previous "
                "one stopped); remove the key",
            )
        return value

    def coalesce(self, data: dict) -> str:
        """The engine's exact coalescing: auto (default), merge or off."""
        value = self.get(data, "coalesce", (str,), (None, None, "coalesce"), "auto")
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
        for s in sources:
            if not s.startswith("file:"):  # a digit file is read (and checked) at run time
                self.known_source(s, where)
        return tuple(sources)

    def known_source(self, name: str, where) -> None:
        """Refuse an unknown digit source name now, naming the key and its line."""
        from uniplan.digits import get_source
        from uniplan.errors import DigitSourceError

        try:
            get_source(name)  # lazy: computes and opens nothing
        except DigitSourceError as exc:
            raise self.error(where, str(exc)) from None

    def worlds(self, data: dict) -> tuple[WorldSpec, ...]:
        where = (None, None, "worlds")
        items = self.get(data, "worlds", (list,), where, required=True)
        if not items:
            raise self.error(where, "expected at least one [[worlds]] table")
        out = [self.world(item, i) for i, item in enumerate(items)]
        i = _first_repeat([w.name for w in out])
        if i is not None:
            raise self.error(("worlds", i, "name"), f"duplicate world name {out[i].name!r}")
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
        radius = self.real(item, "goal_radius", at("goal_radius"))
        if radius is not None and not radius > 0:
            raise self.error(at("goal_radius"), f"expected a radius > 0, got {radius}")
        spec, digest = self.resolve_world_file(spec, at("spec"))
        places = {key: self.place(item, key, at(key)) for key in ("start", "goal")}
        self.ask_world(spec, places, at)
        return WorldSpec(
            name=name,
            spec=spec,
            start=places["start"],
            goal=places["goal"],
            goal_radius=None if radius is None else float(radius),
            file_sha256=digest,
        )

    def ask_world(self, spec: str, places: dict, at) -> None:
        """Coordinates are checked by the world itself (``world.parse_place``: integers of a
        grid cell, d reals of a continuous point, a lattice pose, ...), loaded only when a
        place is given as coordinates (corner names are resolved at run time). The world
        is built here once, in the study's cache, so the run does not build it again; a
        huge generated world makes this check as slow as building it."""
        given = {key: value for key, value in places.items() if isinstance(value, tuple)}
        if not given:
            return
        from uniplan.errors import InputError
        from uniplan.study.tasks import load_study_world  # the run reuses this world

        try:
            world = load_study_world(spec)
        except InputError as exc:
            raise self.error(at("spec"), str(exc)) from None
        for key, value in given.items():
            try:
                world.parse_place(",".join(_number_text(v) for v in value), key)
            except InputError as exc:
                raise self.error(at(key), str(exc)) from None

    def resolve_world_file(self, spec: str, where) -> tuple[str, str | None]:
        """A spec naming an existing file becomes an absolute path plus a content hash."""
        if ":" in spec.split("/")[0] and not _checks.path_exists(spec):
            return spec, None  # generator spec such as random:100x100:...
        path = Path(spec)
        if not path.is_absolute() and self.base_dir is not None:
            path = self.base_dir / path
        if not _checks.path_is_file(path):
            reason = _checks.path_os_error(path)
            raise self.error(
                where, f"world file not found: {spec!r}" + (f" ({reason})" if reason else "")
            )
        if path.suffix.lower() in _IMAGE_SUFFIXES:  # a bomb must fail here, not in `run`
            from uniplan.errors import MapFormatError
            from uniplan.worlds.loaders import image_size

            try:
                image_size(path)
            except MapFormatError as exc:
                raise self.error(where, str(exc)) from None
        return str(path.resolve()), hashlib.sha256(path.read_bytes()).hexdigest()

    def place(self, item: dict, key: str, where) -> tuple[float, ...] | str | None:
        """A start or goal: a corner name, or finite coordinates (which the world checks)."""
        value = self.get(item, key, (list, str), where)
        if value is None:
            return None
        if isinstance(value, str):
            if value not in CORNERS:
                raise self.error(where, f"expected [x, y] or one of {CORNERS}, got {value!r}")
            return value
        if len(value) < 2 or not all(_checks.is_real(v) for v in value):
            raise self.error(where, f"expected [x, y] with numbers, got {value!r}")
        if not all(math.isfinite(v) for v in value):
            raise self.error(where, f"expected finite coordinates, got {value!r}")
        return tuple(value)

    def plans(self, data: dict) -> tuple[PlanSpec, ...]:
        items = self.get(data, "plans", (list,), (None, None, "plans"), [{"kind": "rich"}])
        out = []
        for i, item in enumerate(items):
            if isinstance(item, str):
                item = self.described_plan(item)
            if not isinstance(item, dict):
                raise self.error((None, None, "plans"), "expected [[plans]] tables or descriptions")
            out.append(self.plan(item, i))
        i = _first_repeat([p.label for p in out])
        if i is not None:
            raise self.error(("plans", i, "name"), f"duplicate plan {out[i].label!r}: name it")
        return tuple(out)

    def described_plan(self, description: str) -> dict:
        """The [[plans]] table of a plan description such as ``"scale-free:w=2"``."""
        from uniplan.errors import InputError
        from uniplan.plans import parse_plan

        try:
            kind, params = parse_plan(description)
        except InputError as exc:
            raise self.error((None, None, "plans"), str(exc)) from None
        return {"kind": kind, **params}

    def plan(self, item: dict, i: int) -> PlanSpec:
        self.check_keys(item, _PLAN_KEYS, "plans", i)
        at = lambda k: ("plans", i, k)  # noqa: E731
        kind = self.get(item, "kind", (str,), at("kind"), "rich")
        if kind not in PLAN_KINDS:
            raise self.error(at("kind"), f"expected one of {PLAN_KINDS}, got {kind!r}")
        params = self.plan_params(kind, item, at)
        collision = self.get(item, "collision", (str,), at("collision"), "endpoint")
        if collision not in ("endpoint", "segment"):
            raise self.error(at("collision"), f"expected endpoint or segment, got {collision!r}")
        if "collision" in item and plan_class(kind).family != "continuous":
            message = f"collision: applies to continuous worlds only, not to a {kind} plan"
            raise self.error(at("collision"), message)
        amap = params.get("action_map")
        return PlanSpec(
            kind=kind,
            name=self.get(item, "name", (str,), at("name"), ""),
            action_map=None if amap is None else tuple(amap.to_json()),
            w=float(params.get("w", 1.0)),
            s0=params.get("s0"),
            s=params.get("s"),
            collision=collision,
            depth=params.get("depth"),
        )

    def plan_params(self, kind: str, item: dict, at) -> dict:
        """The plan's parameters, checked by the plan kind itself (as in Python and the CLI)."""
        from uniplan.errors import InputError

        given = {k: v for k, v in item.items() if k not in ("kind", "name", "collision")}
        for key, value in given.items():
            if not (_checks.is_real(value) or isinstance(value, list | str)):
                raise self.error(at(key), f"expected a number or a list, got {value!r}")
        try:
            return check_plan_params(kind, given)
        except InputError as exc:
            key = str(exc).split(":", 1)[0].strip().replace(" ", "_")  # "action map" too
            raise self.error(at(key if key in given else "kind"), str(exc)) from None


def _number_text(value: float) -> str:
    """A TOML number as the text a world parses: an integral value as an integer (the
    TOML float ``1.0`` is the cell coordinate 1), any other exactly (``repr``)."""
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return repr(value)


def _first_repeat(values: list) -> int | None:
    """Index of the first value equal to an earlier one, None if all are distinct."""
    seen = set()
    for i, value in enumerate(values):
        if value in seen:
            return i
        seen.add(value)
    return None


def _type_name(kind: type) -> str:
    return {
        int: "an integer",
        float: "a number",
        str: "a string",
        bool: "a boolean",
        list: "an array",
        dict: "a table",
    }.get(kind, kind.__name__)
