"""Scaling-study specs: a TOML/JSON file with ``kind = "scaling"`` run by ``uniplan scaling
--spec`` and ``uniplan study run``. Example::

    kind = "scaling"
    name = "scaling-laws"
    title = "Hitting and cover times against |X|"
    sources = ["pi", "random"]
    trials = 20                      # per source and size (a family may override)
    spacing = 100_000
    cover = true                     # also cover times and their bounds
    cover_max_steps = 100_000_000    # budget per cover trial
    matthews_max_states = 4096       # largest |X| for the Matthews bounds

    [[families]]
    family = "box2"                  # box2 | box3 | random | maze
    sizes = [4, 8, 16, 32, 64]
    trials = 30

Every key is checked before anything runs; an unknown key, a wrong type or a bad value
is one :class:`~uniplan.errors.SpecError` line naming the file, the line and the key
(the conventions of :mod:`uniplan.study.spec`). A ``.json`` file holds the same keys.
"""

from __future__ import annotations

import json
import tomllib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from uniplan import checks as _checks
from uniplan.errors import SpecError
from uniplan.limits import DEFAULT_COVER_MAX_STEPS, DEFAULT_SPACING
from uniplan.study._spec_check import SpecChecker
from uniplan.study.scaling import FAMILIES, ScalingResult
from uniplan.study.spec import _NAME_RE

__all__ = [
    "FamilySpec",
    "ScalingSpec",
    "load_scaling_spec",
    "markdown_table",
    "parse_scaling_spec",
    "spec_kind",
    "values_table",
    "write_scaling_run",
]

_TOP = {"kind", "name", "title", "description", "sources", "trials", "spacing", "cover",
        "cover_max_steps", "matthews_max_states", "families"}  # fmt: skip
_FAMILY = {"family", "sizes", "trials"}


@dataclass(frozen=True)
class FamilySpec:
    """One family of worlds and its size parameters n."""

    family: str
    sizes: tuple[int, ...]
    trials: int


@dataclass(frozen=True)
class ScalingSpec:
    """A validated scaling spec: families x sizes x sources."""

    name: str
    families: tuple[FamilySpec, ...]
    sources: tuple[str, ...]
    spacing: int = DEFAULT_SPACING
    cover: bool = True
    cover_max_steps: int = DEFAULT_COVER_MAX_STEPS
    matthews_max_states: int = 4096
    title: str = ""
    description: str = ""

    def run(self, progress: Callable[[int, int], None] | None = None) -> list[ScalingResult]:
        """Run every family (``progress(done, total)`` over all sizes)."""
        from uniplan.study.scaling import scaling_study

        total, done, out = sum(len(f.sizes) for f in self.families), 0, []
        for fam in self.families:
            tick = None if progress is None else (lambda i, _n, d=done: progress(d + i, total))
            out.append(scaling_study(
                fam.family, fam.sizes, self.sources, fam.trials, spacing=self.spacing,
                cover=self.cover, cover_max_steps=self.cover_max_steps,
                matthews_max_states=self.matthews_max_states, progress=tick,
            ))  # fmt: skip
            done += len(fam.sizes)
        return out


def _read(path: Path) -> tuple[str, dict[str, Any]]:
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(
            f"{path}: cannot read spec ({getattr(exc, 'strerror', None) or exc})"
        ) from None
    try:
        data = json.loads(text) if path.suffix.lower() == ".json" else tomllib.loads(text)
    except ValueError as exc:
        kind = "JSON" if path.suffix.lower() == ".json" else "TOML"
        raise SpecError(f"{path}: invalid {kind}: {' '.join(str(exc).split())}") from None
    if not isinstance(data, dict):
        raise SpecError(f"{path}: expected a table of keys at the top")
    return text, data


def spec_kind(path: str | Path) -> str:
    """``"scaling"`` when the file says ``kind = "scaling"``, else ``"trials"`` (the
    worlds x sources x plans studies of :mod:`uniplan.study.spec`, whose loader reports
    unreadable or invalid files in its own words)."""
    try:
        _, data = _read(Path(path))
    except SpecError:
        return "trials"
    return "scaling" if data.get("kind") == "scaling" else "trials"


def load_scaling_spec(path: str | Path) -> ScalingSpec:
    """Read and validate a scaling spec file (TOML, or JSON by its suffix)."""
    path = Path(path)
    text, data = _read(path)
    return _Checker(text if path.suffix.lower() != ".json" else "", str(path)).spec(data)


def parse_scaling_spec(text: str, origin: str = "<spec>") -> ScalingSpec:
    """Parse and validate the TOML text of a scaling spec."""
    try:
        data = tomllib.loads(text)
    except ValueError as exc:
        raise SpecError(f"{origin}: invalid TOML: {' '.join(str(exc).split())}") from None
    return _Checker(text, origin).spec(data)


class _Checker(SpecChecker):
    def __init__(self, text: str, origin: str) -> None:
        super().__init__(text, origin, None)

    def spec(self, data: dict) -> ScalingSpec:
        self.check_keys(data, _TOP, None)
        top = lambda k: (None, None, k)  # noqa: E731
        if data.get("kind") != "scaling":
            raise self.error(top("kind"), f"expected 'scaling', got {data.get('kind')!r}")
        name = self.get(data, "name", (str,), top("name"), required=True)
        if not _NAME_RE.match(name):
            raise self.error(top("name"), f"expected letters, digits, '_.+-', got {name!r}")
        sources = self.sources(data)
        trials = self.positive_int(data, "trials", top("trials"), 20, maximum=10**6)
        items = self.get(data, "families", (list,), top("families"), required=True)
        if not items:
            raise self.error(top("families"), "expected at least one [[families]] table")
        families = tuple(self.family(item, i, trials) for i, item in enumerate(items))
        return ScalingSpec(
            name=name, families=families, sources=sources,
            spacing=self.positive_int(data, "spacing", top("spacing"), DEFAULT_SPACING),
            cover=self.get(data, "cover", (bool,), top("cover"), True),
            cover_max_steps=self.positive_int(data, "cover_max_steps", top("cover_max_steps"),
                                              DEFAULT_COVER_MAX_STEPS, maximum=10**12),
            matthews_max_states=self.positive_int(
                data, "matthews_max_states", top("matthews_max_states"), 4096, maximum=20_000),
            title=self.get(data, "title", (str,), top("title"), ""),
            description=self.get(data, "description", (str,), top("description"), ""),
        )  # fmt: skip

    def family(self, item: Any, i: int, trials: int) -> FamilySpec:
        if not isinstance(item, dict):
            raise self.error((None, None, "families"), "expected [[families]] tables")
        self.check_keys(item, _FAMILY, "families", i)
        at = lambda k: ("families", i, k)  # noqa: E731
        family = self.get(item, "family", (str,), at("family"), required=True)
        if family not in FAMILIES:
            raise self.error(at("family"), f"expected one of {', '.join(FAMILIES)}, got {family!r}")
        sizes = self.get(item, "sizes", (list,), at("sizes"), required=True)
        if not all(_checks.is_int(s) and 2 <= s <= 4096 for s in sizes):
            raise self.error(at("sizes"), f"expected integers in [2, 4096], got {sizes!r}")
        if len(set(sizes)) < 3:
            raise self.error(at("sizes"), f"expected at least 3 distinct sizes, got {sizes!r}")
        n = self.positive_int(item, "trials", at("trials"), trials, maximum=10**6)
        return FamilySpec(family, tuple(sorted(set(sizes))), n)


def markdown_table(results: list[ScalingResult]) -> str:
    """The table of fitted exponents (hitting and cover) of a scaling run, in Markdown."""
    lines = ["| family | \\|X\\| | series | exponent a | 95% CI |", "|---|---|---|---|---|"]
    for r in results:
        rows = [(f"hit: {k}", f, r.n_states) for k, f in r.fits.items()]
        for k, f in r.cover_fits.items():
            ns = r.n_states
            if k.startswith("matthews"):  # computed on the smaller worlds only
                ns = [n for n, v in zip(ns, r.bound_series(k), strict=True) if v is not None]
            rows.append((f"cover: {k}", f, ns))
        for label, fit, ns in rows:
            head = (
                f"| {r.family} | {ns[0]:,} - {ns[-1]:,} | {label} |"
                if ns
                else f"| {r.family} | - | {label} |"
            )
            if fit is None:
                lines.append(f"{head} no fit (censored or < 3 sizes) | |")
            else:
                lines.append(f"{head} {fit.exponent:.3f} | [{fit.low:.3f}, {fit.high:.3f}] |")
    return "\n".join(lines) + "\n"


def values_table(results: list[ScalingResult]) -> str:
    """Per size: |X|, the exact E[tau], sampled hitting and cover means, cover bounds."""
    out = []
    for r in results:
        srcs = list(r.sampled)
        head = ["n", "\\|X\\|", "exact E[tau]", *(f"hit {s}" for s in srcs),
                *(f"cover {s}" for s in r.cover), "Matthews lower", "Matthews upper",
                "Aleliunas"]  # fmt: skip
        out += [f"**{r.family}** ({r.n_trials} trials per source)", "",
                "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]  # fmt: skip
        for j, n in enumerate(r.sizes):
            b = r.bounds[j] if r.bounds else None
            cells = [str(n), f"{r.n_states[j]:,}", _fmt(r.exact[j]),
                     *(_fmt(r.sampled[s][j]) for s in srcs),
                     *(_fmt(v[j]) for v in r.cover.values()),
                     *(_fmt(getattr(b, k, None)) for k in ("matthews_lower", "matthews_upper",
                                                          "aleliunas"))]  # fmt: skip
            out.append("| " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out)


def _fmt(v: float | None) -> str:
    if v is None or v != v:
        return "-"
    return f"{v:,.0f}" if abs(v) >= 100 else f"{v:.1f}"


def write_scaling_run(
    spec: ScalingSpec, folder: str | Path, progress: Callable[[int, int], None] | None = None
) -> dict[str, Any]:
    """Run ``spec`` and write ``<name>.json``, ``<name>.md`` (tables) and one figure per
    family (``scaling_<family>.png``) into ``folder``; returns the JSON written."""
    from uniplan.figures.scaling import scaling_png

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    results = spec.run(progress)
    figures = [str(scaling_png(r, folder / f"scaling_{r.family}.png")) for r in results]
    md = folder / f"{spec.name}.md"
    md.write_text("# " + (spec.title or spec.name) + "\n\n" + markdown_table(results) + "\n"
                  + values_table(results), encoding="utf-8")  # fmt: skip
    data = {"kind": "scaling", "name": spec.name, "results": [r.to_json() for r in results],
            "figures": figures, "tables": str(md)}  # fmt: skip
    text = json.dumps(data, default=lambda o: None if o != o else o)
    (folder / f"{spec.name}.json").write_text(text, encoding="utf-8")
    return data
