"""Study reports: self-contained HTML (figures embedded as base64), Markdown and CSV.

For each study the report puts the paper's numbers (when it has them) beside ours
(n, reached, mean with a 95% bootstrap CI, median, min, max), draws a typical run as in
the paper's Figure 5 with its caption, and judges each qualitative claim of Section 6
on our data. It says plainly that the paper's environments are not published and ours
are re-creations of the same kind and size.
"""

from __future__ import annotations

import csv
import datetime as _dt
import math
import platform
from dataclasses import dataclass, field
from pathlib import Path

from uniplan import __version__
from uniplan.study._notes import (
    BACK_TO_BACK_NOTE,
    BEYOND_NOTE,
    CENSORED_NOTE,
    CLUSTER_NOTE,
    DISCLAIMER,
    POWER_NOTE,
    QUICK_NOTE,
    TIMING_NOTE,
)
from uniplan.study._render import Figure, html_page, markdown
from uniplan.study.claims import claim_rows, judged_claims, summary_blocks
from uniplan.study.exact_section import exact_blocks, exact_records
from uniplan.study.paper import CHAMPERNOWNE_NOTE, PAPER
from uniplan.study.spec import StudySpec
from uniplan.study.stats import ConditionStats

__all__ = ["Figure", "ReportPaths", "StudyResult", "claim_rows", "write_report"]


@dataclass
class StudyResult:
    """One study's spec, statistics, timing and figures, ready to render."""

    spec: StudySpec
    stats: list[ConditionStats]
    timing: dict[str, float]
    db: str
    figures: list[Figure] = field(default_factory=list)


@dataclass(frozen=True)
class ReportPaths:
    """The files of a written report; ``trials_csv`` is None unless per-trial tables were given."""

    folder: Path
    html: Path
    markdown: Path
    summary_csv: Path
    trials_csv: Path | None

    def to_json(self) -> dict[str, str]:
        """The paths as strings, omitting ``trials_csv`` if None."""
        return {k: str(v) for k, v in self.__dict__.items() if v is not None}


def _fmt(x: float | None, digits: int = 0) -> str:
    if x is None:
        return "-"
    return f"{x:,.{digits}f}" if digits else f"{round(x):,}"


def _prec(spec: StudySpec) -> int:
    return 1 if spec.paper.startswith("discs") else 0


def _summary_rows(studies: list[StudyResult]) -> list[dict[str, str]]:
    rows = []
    for st in studies:
        paper = PAPER.get(st.spec.paper)
        d = _prec(st.spec)
        for s in st.stats:
            lb = "≥ " if s.censored else ""
            rows.append(
                {
                    "study": st.spec.name,
                    "world": s.world,
                    "source": s.source,
                    "plan": s.plan,
                    "paper mean / min / max": paper.printed if paper else "-",
                    "n (reached)": f"{s.n} ({s.n_reached})",
                    "hit positions": f"{s.n_clusters}",
                    "mean": f"{lb}{_fmt(s.mean, d)}",
                    "independent trials: k, mean [95% CI of E]": _independent(s, d),
                    "median": lb + _fmt(s.median),
                    "min": _fmt(s.min),
                    "max": (f"> {_fmt(s.max_steps)}" if s.censored else _fmt(s.max)),
                }
            )
    return rows


def _independent(s: ConditionStats, digits: int) -> str:
    """``k, m [lo, hi]`` of the trials with disjoint digit windows behind the interval."""
    if s.sample is None or s.sample.n == 0:
        return "-"
    if math.isnan(s.ci_low):
        return f"{s.sample.n}, {_fmt(s.sample.mean, digits)} [-]"
    m, lo, hi = (_fmt(v, digits) for v in (s.sample.mean, s.ci_low, s.ci_high))
    return f"{s.sample.n}, {m} [{lo}, {hi}]"


def _paper_rows(studies: list[StudyResult]) -> list[dict[str, str]]:
    """Our mean against the paper's, per study with paper numbers."""
    rows = []
    for st in studies:
        paper = PAPER.get(st.spec.paper)
        if paper is None or paper.mean is None or not st.stats:
            continue
        s = st.stats[0]
        inside = s.ci_low <= paper.mean <= s.ci_high
        rows.append(
            {
                "study": st.spec.name,
                "paper mean": _fmt(paper.mean, _prec(st.spec)),
                "our mean": ("≥ " if s.censored else "") + _fmt(s.mean, _prec(st.spec)),
                "ours / paper": f"{s.mean / paper.mean:.3g}",
                "paper's mean in our CI": "yes" if inside else "no",
            }
        )
    return rows


def _timing_rows(studies: list[StudyResult]) -> list[dict[str, str]]:
    rows = []
    for st in studies:
        t = st.timing
        rate = t["steps_executed"] / t["seconds"] if t["seconds"] > 0 else 0.0
        rows.append(
            {
                "study": st.spec.name,
                "trials": f"{sum(s.n for s in st.stats):,}",
                "trial-steps": f"{t['steps_executed']:,}",
                "compute seconds": f"{t['seconds']:.1f}",
                "M trial-steps/s": f"{rate / 1e6:,.2f}",
            }
        )
    return rows


def _intro(studies: list[StudyResult], quick: bool, wall_seconds: float | None) -> str:
    """Version, date, mode, compute and wall time, machine; INCOMPLETE if trials lack."""
    mode = (
        "quick (fewer trials per condition; each study below states its trials and budget)"
        if quick
        else "full (the paper's protocol)"
    )
    total = sum(st.timing["seconds"] for st in studies)
    when = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    machine = f"{platform.machine()}, {platform.python_implementation()} "
    machine += platform.python_version()
    intro = (
        f"uniplan {__version__}, generated {when}; mode: {mode}. Compute time of the "
        f"stored trials: {total:,.1f} s"
        + (f"; wall time of this run: {wall_seconds:,.1f} s" if wall_seconds else "")
        + f" ({machine})."
    )
    missing = [
        f"{st.spec.name} ({sum(s.n for s in st.stats)} of "
        f"{st.spec.trials * len(st.spec.conditions)} trials)"
        for st in studies
        if sum(s.n for s in st.stats) < st.spec.trials * len(st.spec.conditions)
    ]
    if missing:
        intro += " INCOMPLETE: this report shows the trials stored so far for "
        intro += ", ".join(missing) + "; run the same command again to resume."
    return intro


def _sections(
    studies: list[StudyResult],
    quick: bool,
    wall_seconds: float | None,
    title: str | None,
    extra: list[tuple[str, object]] = (),
):
    """The report as a list of (kind, payload) blocks shared by Markdown and HTML.

    ``title=None`` is the reproduction of Section 6 (paper comparison, claims); a title
    gives a plain study report (the paper's numbers only for studies that name them).
    ``extra`` blocks go after the studies, before the compute time.
    """
    exact = exact_records(studies)
    tail = [*_study_blocks(studies, beyond=title is None), *exact_blocks(exact), *extra,
            ("h2", "Compute time"), ("table", _timing_rows(studies)),
            ("p", TIMING_NOTE)]  # fmt: skip
    intro = _intro(studies, quick, wall_seconds)
    if title is not None:
        blocks: list[tuple[str, object]] = [
            ("h1", title), ("p", intro), ("h2", "Steps to the goal"),
            ("table", _summary_rows(studies)), ("p", CLUSTER_NOTE),
        ]  # fmt: skip
        return [(k, _without_idle_columns(v) if k == "table" else v) for k, v in blocks + tail]
    blocks = [
        ("h1", "Reproduction of Section 6 of “Universal Plans: One Action Sequence to Solve "
               "Them All!”"),
        ("p", intro),
        *summary_blocks(studies, judged_claims(studies, exact), quick),
        ("p", DISCLAIMER),
        ("h2", "Steps to the goal: the paper and us"),
        ("table", _summary_rows(studies)),
        ("p", CENSORED_NOTE if any(s.censored for st in studies for s in st.stats)
              else "No trial reached its budget: every number is exact."),
        ("p", CLUSTER_NOTE),
        ("h2", "Our means against the paper's"),
        ("table", _paper_rows(studies)),
        ("h2", "The paper's claims on our data"),
        ("table", claim_rows(studies, exact)),
        ("p", POWER_NOTE),
        *([("p", QUICK_NOTE)] if quick else []),
        ("h2", "The Champernowne mean"),
        ("p", CHAMPERNOWNE_NOTE),
    ]  # fmt: skip
    return blocks + tail


#: Columns a plain study report leaves out when they say nothing: one study's name on
#: every row, or no paper reference on any row.
_IDLE_COLUMNS = {"study": None, "paper mean / min / max": "-", "paper mean": "-"}


def _without_idle_columns(rows: object) -> object:
    """``rows`` without the :data:`_IDLE_COLUMNS` that hold one value (or only "-")."""
    if not isinstance(rows, list) or not rows or not isinstance(rows[0], dict):
        return rows
    idle = []
    for key, empty in _IDLE_COLUMNS.items():
        values = {r.get(key) for r in rows}
        if key in rows[0] and (values == {empty} if empty else len(values) == 1):
            idle.append(key)
    return [{k: v for k, v in r.items() if k not in idle} for r in rows] if idle else rows


def _study_blocks(studies: list[StudyResult], beyond: bool = False) -> list[tuple[str, object]]:
    """Each study's heading, description, protocol and figures; with ``beyond`` the studies
    without a paper reference go last, under a heading "Beyond the paper"."""
    if not beyond:
        return [block for st in studies for block in _one_study(st, "h2")]
    blocks = [block for st in studies if st.spec.paper for block in _one_study(st, "h2")]
    independent = [st for st in studies if not st.spec.paper and st.spec.design != "spaced"]
    if independent:
        blocks += [("h2", "Back-to-back trials"), ("p", BACK_TO_BACK_NOTE)]
        blocks += [block for st in independent for block in _one_study(st, "h3")]
    others = [st for st in studies if not st.spec.paper and st.spec.design == "spaced"]
    if others:
        blocks += [("h2", "Beyond the paper"), ("p", BEYOND_NOTE)]
        blocks += [block for st in others for block in _one_study(st, "h3")]
    return blocks


def _one_study(st: StudyResult, heading: str) -> list[tuple[str, object]]:
    paper = PAPER.get(st.spec.paper)
    blocks: list[tuple[str, object]] = [(heading, st.spec.title or st.spec.name)]
    if st.spec.description:
        blocks.append(("p", st.spec.description))
    worlds = ", ".join(f"{w.name} = {w.spec}" for w in st.spec.worlds)
    blocks.append(("p", f"World: {worlds}. {_protocol(st.spec)}"))
    if paper is not None:
        where = f" (Figure {paper.figure})" if paper.figure != "-" else ""
        blocks.append(("p", f"Paper{where}: {paper.caption}"))
    blocks.extend(("figure", fig) for fig in st.figures)
    return blocks


def _protocol(spec: StudySpec) -> str:
    """The trial design in one sentence."""
    budget = f"budget {spec.max_steps:,} steps per trial"
    if spec.design == "back-to-back":
        return (
            f"Trials: {spec.trials} back-to-back from offset {spec.first_offset:,} (each "
            f"starts at the digit after the last one its predecessor read), {budget}."
        )
    start = f"{spec.first_offset:,} + " if spec.first_offset else ""
    return f"Trials: {spec.trials} at offsets {start}{spec.spacing:,}(i-1), {budget}."


def write_report(
    folder: str | Path,
    studies: list[StudyResult],
    quick: bool = False,
    wall_seconds: float | None = None,
    trial_tables: list[list[dict]] | None = None,
    title: str | None = None,
    extra_blocks: list[tuple[str, object]] = (),
) -> ReportPaths:
    """Write report.html, report.md, summary.csv (and trials.csv) into ``folder``.

    ``title=None`` writes the reproduction report of Section 6; otherwise a study report.
    ``extra_blocks``: further ``(kind, payload)`` blocks (kinds ``h2``, ``p``, ``table``:
    a list of row dicts, ``figure``: a :class:`Figure`) placed after the studies.
    """
    folder = Path(folder)
    blocks = _sections(studies, quick, wall_seconds, title, list(extra_blocks))
    _write_figures(folder / "figures", [p for kind, p in blocks if kind == "figure"])
    md = folder / "report.md"
    md.write_text(markdown(blocks), encoding="utf-8")
    page = folder / "report.html"
    page.write_text(html_page(blocks), encoding="utf-8")
    summary = folder / "summary.csv"
    _write_summary_csv(summary, studies)
    trials_csv = None
    if trial_tables is not None:
        trials_csv = folder / "trials.csv"
        _write_trials_csv(trials_csv, studies, trial_tables)
    return ReportPaths(folder, page, md, summary, trials_csv)


_MANIFEST = ".uniplan-figures"


def _write_figures(where: Path, figures: list[Figure]) -> None:
    """Write the figures' PNGs and delete those an earlier report wrote there and this
    one does not (listed in a manifest: files of anyone else are never touched), so
    report.md never sits beside figures of another run."""
    where.mkdir(parents=True, exist_ok=True)
    manifest = where / _MANIFEST
    try:
        old = set(manifest.read_text(encoding="utf-8").split())
    except (OSError, UnicodeDecodeError):
        old = set()
    names = [f"{fig.stem}.png" for fig in figures]
    for fig, name in zip(figures, names, strict=True):
        (where / name).write_bytes(fig.png)
    for name in sorted(old - set(names)):
        if "/" not in name and "\\" not in name and name.endswith(".png"):
            (where / name).unlink(missing_ok=True)
    manifest.write_text("\n".join(names) + "\n", encoding="utf-8")


_SUMMARY_FIELDS = (
    "study", "world", "source", "plan", "n", "n_reached", "max_steps", "mean", "ci_low",
    "ci_high", "median", "min", "max", "censored", "mean_visited", "n_clusters", "paper_mean",
    "paper_min", "paper_max", "compute_seconds",
)  # fmt: skip


def _write_summary_csv(path: Path, studies: list[StudyResult]) -> None:
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=_SUMMARY_FIELDS)
        writer.writeheader()
        for st in studies:
            paper = PAPER.get(st.spec.paper)
            for s in st.stats:
                row = {k: v for k, v in s.to_json().items() if k in _SUMMARY_FIELDS}
                row["paper_mean"] = "" if paper is None or paper.mean is None else paper.mean
                row["paper_min"] = "" if paper is None or paper.min is None else paper.min
                row["paper_max"] = "" if paper is None or paper.max is None else paper.max
                row["compute_seconds"] = round(st.timing["seconds"], 3)
                writer.writerow(row)


def _write_trials_csv(path: Path, studies: list[StudyResult], tables: list[list[dict]]) -> None:
    fields = ("study", "world", "source", "plan", "trial", "offset", "steps", "reached",
              "visited")  # fmt: skip
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        for st, table in zip(studies, tables, strict=True):
            for row in table:
                steps = "" if row["steps"] is None else row["steps"]
                writer.writerow({"study": st.spec.name, **row, "steps": steps})
