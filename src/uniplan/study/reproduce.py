"""``uniplan reproduce``: every study of the paper's Section 6, run and reported.

The built-in specs live in ``uniplan/study/specs/*.toml`` (one per study of Section 6).
Each runs into its own results database under ``OUT/results/`` (so an interrupted
reproduction resumes where it stopped), then one report (HTML, Markdown, CSV) is written
to ``OUT``. ``quick=True`` uses each spec's ``[quick]`` table (fewer trials, capped
budgets): a few minutes on a 2-core machine.
"""

from __future__ import annotations

import json
import re
import time
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from uniplan.errors import InputError
from uniplan.study.execute import RunOutcome, StudyRun, run_study
from uniplan.study.progress import ProgressCallback
from uniplan.study.report import Figure, ReportPaths, StudyResult, write_report
from uniplan.study.spec import StudySpec, parse_spec
from uniplan.study.stats import condition_stats
from uniplan.study.store import ResultStore

__all__ = [
    "BUILTIN_ORDER",
    "INDEPENDENT_STUDIES",
    "Reproduction",
    "builtin_specs",
    "paper_studies",
    "reproduce",
    "study_result",
]

BUILTIN_ORDER = (
    "grid-a-pi", "grid-b-pi", "grid-a-random", "grid-a-champernowne", "grid-a-constants",
    "maze-pi", "discs-scale-free", "discs-dynamic",
    # the back-to-back design the claims rest on (disjoint digit windows: i.i.d. trials)
    "grid-a-pi-independent", "grid-b-pi-independent", "grid-a-random-independent",
    "grid-a-constants-independent", "grid-a-champernowne-independent", "maze-pi-independent",
    "balls3d-beyond",  # beyond the paper (issue 11): a 3-D ball field, clearly marked
)  # fmt: skip
INDEPENDENT_STUDIES = tuple(name for name in BUILTIN_ORDER if name.endswith("-independent"))
"""The back-to-back companions of the paper's studies (the same world and sources)."""
TRAJECTORY_CAP = 1_000_000  # longer typical runs are drawn as their first PREFIX steps
PREFIX = 50_000  # as the paper's Figure 5c: "the progress after 50000 steps is shown"


@dataclass(frozen=True)
class Reproduction:
    """What ``reproduce`` did: the runs of each study and the report's files."""

    runs: tuple[StudyRun, ...]
    report: ReportPaths | None
    seconds: float
    quick: bool
    ompl_json: Path | None = None

    @property
    def complete(self) -> bool:
        """True if every study's run stored all of its trials."""
        return all(r.outcome is RunOutcome.COMPLETE for r in self.runs)

    def summary(self) -> str:
        """One line: where the report was written, or how to resume an interrupted run."""
        r = self.report
        if not self.complete:
            return (
                f"interrupted: a partial report is in {r.folder}; run the same command "
                "again to resume (finished trials are kept)"
            )
        return (
            f"report written to {r.folder} ({r.html.name}, {r.markdown.name}, "
            f"{r.summary_csv.name}) in {self.seconds:.0f} s"
        )

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict: complete, quick, seconds, each study's run, report and OMPL paths."""
        return {
            "complete": self.complete,
            "quick": self.quick,
            "seconds": self.seconds,
            "runs": [r.to_json() for r in self.runs],
            "report": None if self.report is None else self.report.to_json(),
            "ompl_json": None if self.ompl_json is None else str(self.ompl_json),
        }


def builtin_specs(only: tuple[str, ...] | None = None) -> list[StudySpec]:
    """The built-in specs of Section 6, in the paper's order (``only``: a subset)."""
    folder = resources.files("uniplan.study") / "specs"
    specs = {}
    for name in BUILTIN_ORDER:
        text = (folder / f"{name}.toml").read_text(encoding="utf-8")
        specs[name] = parse_spec(text, origin=f"uniplan/study/specs/{name}.toml")
    if only:
        unknown = [n for n in only if n not in specs]
        if unknown:
            raise InputError(f"unknown study {unknown[0]!r}: expected one of {BUILTIN_ORDER}")
        return [specs[n] for n in only]
    return [specs[n] for n in BUILTIN_ORDER]


def paper_studies() -> tuple[str, ...]:
    """The names of the built-in studies that reproduce the paper (those with a ``paper``
    reference, and their back-to-back companions), in the paper's order; the others go
    beyond it."""
    return tuple(s.name for s in builtin_specs() if s.paper or s.name in INDEPENDENT_STUDIES)


def reproduce(
    out: str | Path,
    quick: bool = False,
    only: tuple[str, ...] | None = None,
    scheduler: str | None = None,
    client: Any = None,
    progress: ProgressCallback | None = None,
) -> Reproduction:
    """Run the built-in studies (resuming stored results) and write the report to ``out``.

    The report ends with OMPL's RRT and RRTConnect beside the blind plans on the planar
    world(s) when ``ompl`` imports (:mod:`uniplan.study.ompl_section`, also written to
    ``out/ompl.json``), or a one-line note when it does not. ``progress`` receives the
    studies' :class:`~uniplan.study.progress.StudyProgress` events (the CLI draws them).
    """
    from uniplan.study.ompl_section import ompl_section

    out = Path(out)
    t0 = time.perf_counter()
    specs = [s.quick() if quick else s for s in builtin_specs(only)]
    dbs = {s.name: out / "results" / f"{s.name}{'-quick' if quick else ''}.sqlite" for s in specs}
    runs = _run_studies(specs, dbs, scheduler, client, progress)
    results, tables = _stored_results(specs, dbs)
    ompl = ompl_section([r.spec for r in results], quick, progress)
    ompl_json = None
    if ompl.ran:
        out.mkdir(parents=True, exist_ok=True)
        ompl_json = out / "ompl.json"
        ompl_json.write_text(json.dumps(ompl.table, indent=1) + "\n", encoding="utf-8")
    wall = time.perf_counter() - t0
    paths = write_report(out, results, quick=quick, wall_seconds=wall, trial_tables=tables,
                         extra_blocks=ompl.blocks)  # fmt: skip
    return Reproduction(tuple(runs), paths, time.perf_counter() - t0, quick, ompl_json)


def _run_studies(specs, dbs, scheduler, client, progress) -> list[StudyRun]:
    """Run (or resume) each study; stop at the first interrupted one."""
    runs = []
    # the heavy-tailed studies (budget >= 10^8 steps per trial) run last
    for spec in sorted(specs, key=lambda s: s.max_steps >= 10**8):
        run = run_study(spec, dbs[spec.name], scheduler=scheduler, client=client,
                        progress=progress)  # fmt: skip
        runs.append(run)
        if run.outcome is not RunOutcome.COMPLETE:
            break  # report what is stored; the next call resumes
    return runs


def _stored_results(specs, dbs) -> tuple[list[StudyResult], list[list[dict]]]:
    """Statistics, figures and trial tables of every study with stored trials."""
    results, tables = [], []
    for spec in specs:
        if not dbs[spec.name].exists():
            continue
        with ResultStore(dbs[spec.name], spec) as store:
            if store.count():
                results.append(study_result(store))
                tables.append(store.table())
    return results, tables


def study_result(store: ResultStore, figures: bool = True) -> StudyResult:
    """Statistics, timing and figures (typical run, ECDF; one of each per world) of a
    stored study."""
    spec = store.spec
    stats = condition_stats(store)
    result = StudyResult(spec, stats, store.timing(), str(store.path))
    if figures and stats:
        result.figures.extend(study_figures(store))
    return result


def study_figures(store: ResultStore) -> list[Figure]:
    """A typical run and an ECDF per world, in spec order. With one world they carry the
    study's own names (``NAME-typical``, ``NAME-ecdf``); with several, each figure's file
    name and caption name its world (``NAME-WORLD-typical``, ...)."""
    spec = store.spec
    worlds = list(dict.fromkeys(c.world.name for c in spec.conditions))
    out = []
    for name in worlds:
        conds = [c for c in spec.conditions if c.world.name == name]
        if len(worlds) == 1:
            tag, where = spec.name, ""
        else:
            tag, where = f"{spec.name}-{_slug(name)}", f" on world {name} ({conds[0].world.spec})"
        fig = typical_run_figure(store, conds[0], tag, where) if spec.figure else None
        if fig is not None:
            out.append(fig)
        if any(store.rows(c.index) for c in conds):
            out.append(_ecdf_figure(store, conds, tag, where))
    return out


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", text).strip("-.") or "world"


def _ecdf_figure(store: ResultStore, conds=None, tag: str = "", where: str = "") -> Figure:
    from uniplan.figures.study import steps_ecdf_png
    from uniplan.study.exact_section import study_law
    from uniplan.study.paper import PAPER

    spec = store.spec
    conds = spec.conditions if conds is None else conds
    groups = []
    for cond in conds:
        rows = store.rows(cond.index)
        if rows:
            steps = np.array([r.steps for r in rows if r.reached])
            groups.append((f"{cond.source}, {cond.plan.label}", steps, len(rows)))
    paper = PAPER.get(spec.paper)
    law = study_law(spec, conds)
    curve, mean, with_law = None, None, ""
    if law is not None:
        ht, dist = law
        mean = ht.expected_steps
        top = max([1.0] + [float(np.max(s)) for _, s, _ in groups if np.size(s)])
        low = min([top] + [float(np.min(s)) for _, s, _ in groups if np.size(s)])
        ts = np.unique(np.geomspace(max(1.0, low / 4), top, 400).astype(np.int64))
        curve = None if dist.exhausted else (ts, dist.cdf(ts))
        with_law = (
            "; in black the exact law of uniform i.i.d. digits on the same problem (its "
            "mean dotted" + (", its distribution not resolved within the work budget)"
                             if curve is None else ")")
        )  # fmt: skip
    title = (spec.title or spec.name) + (f": {conds[0].world.name}" if where else "")
    png = steps_ecdf_png(groups, paper.mean if paper else None, title,
                         exact=curve, exact_mean=mean)  # fmt: skip
    caption = (
        f"{spec.title or spec.name}{where}: empirical distribution of steps to the goal over "
        "the trials (log scale); each curve ends at the share of trials that reached the "
        f"goal within budget, and the legend gives their mean and how many missed it{with_law}."
    )
    return Figure(f"{tag or spec.name}-ecdf", png, caption)


def typical_run_figure(
    store: ResultStore, cond=None, tag: str = "", where: str = ""
) -> Figure | None:
    """Re-run the median trial of a condition (default the first) with its trajectory,
    and draw it; ``where`` (e.g. " on world maze (maze:10x10:seed=1)") joins the caption."""
    from uniplan.figures.study import run_png
    from uniplan.study.tasks import typical_run

    spec = store.spec
    cond = spec.conditions[0] if cond is None else cond
    rows = [r for r in store.rows(cond.index) if r.reached]
    if not rows:
        return None
    rows.sort(key=lambda r: (r.steps, r.trial))
    row = rows[(len(rows) - 1) // 2]
    drawn = row.steps if row.steps <= TRAJECTORY_CAP else PREFIX
    problem, result = typical_run(cond, row.offset, drawn)
    shown = "" if drawn == row.steps else f"; the progress after the first {drawn:,} is shown"
    head = (
        f"{spec.title or spec.name}{where}, median trial {row.trial} ({cond.source} digits "
        f"from offset {row.offset:,})"
    )
    reached = f"reached the goal in {row.steps:,} steps, {row.visited:,} visited"
    caption = f"{head}: {reached}{shown}; {RUN_KEY}."
    title = f"{cond.source}: {row.steps:,} steps, {row.visited:,} visited"
    if where:
        title = f"{cond.world.name}, {title}"
    return Figure(f"{tag or spec.name}-typical", run_png(problem, result, title), caption)


RUN_KEY = "start x_I red, goal X_G green"
