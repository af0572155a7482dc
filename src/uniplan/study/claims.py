"""The paper's claims judged on our data, and the plain summary that opens a report.

Each claim of Section 6 compares two conditions (study, source). A side rests on its
back-to-back companion study when the report has it (:data:`uniplan.study.paper.COMPANIONS`:
trials with disjoint digit windows, i.i.d. under i.i.d. digits), else on the paper's
protocol; the row names the design, and gives the paper protocol's own verdict beside it.
Intervals and verdicts come from :mod:`uniplan.study.stats` (one estimator for every
interval: the trials with disjoint digit windows).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from uniplan.study.paper import CLAIM_TOLERANCE, CLAIMS, COMPANIONS, PAPER
from uniplan.study.stats import Comparison, ConditionStats, compare

__all__ = ["JudgedClaim", "claim_rows", "judged_claims", "summary_blocks"]

PAPER_DESIGN = "paper protocol"
BACK_TO_BACK = "back-to-back"


@dataclass(frozen=True)
class JudgedClaim:
    """One claim with the comparison its verdict rests on and the paper protocol's."""

    text: str
    ab: str
    relation: str
    tolerance: float
    comparison: Comparison
    design: str
    paper_comparison: Comparison | None = None
    ks: str = "–"

    @property
    def verdict(self) -> str:
        """The verdict of :attr:`comparison` (with a censoring note when it applies)."""
        return self.comparison.verdict(self.relation, self.tolerance) + _censoring_note(
            self.comparison.a, self.comparison.b
        )

    @property
    def paper_verdict(self) -> str:
        """The verdict on the paper's protocol alone ("–" when it is the design above)."""
        if self.paper_comparison is None:
            return "–"
        return self.paper_comparison.verdict(self.relation, self.tolerance)


def _side(index: dict, study: str, source: str) -> tuple[ConditionStats | None, str]:
    companion = index.get((COMPANIONS.get(study, ""), source))
    if companion is not None:
        return companion, BACK_TO_BACK
    return index.get((study, source)), PAPER_DESIGN


def _design(da: str, db: str) -> str:
    return da if da == db else f"A {da}, B {db}"


def judged_claims(studies: list, exact: list | None = None) -> list[JudgedClaim]:
    """Every claim whose conditions ran, then each paper source against the exact law."""
    from uniplan.study.exact_section import exact_claims

    index = {(st.spec.name, s.source): s for st in studies for s in st.stats}
    out = []
    for claim in CLAIMS:
        (a, da), (b, db) = _side(index, *claim.a), _side(index, *claim.b)
        if a is None or b is None:
            continue
        pa, pb = index.get(claim.a), index.get(claim.b)
        paper = compare(pa, pb) if pa and pb and (pa, pb) != (a, b) else None
        ab = f"{a.source} ({a.study}) vs {b.source} ({b.study})"
        out.append(JudgedClaim(claim.text, ab, claim.relation, claim.tolerance,
                               compare(a, b), _design(da, db), paper))  # fmt: skip
    names = tuple(st.spec.name for st in studies if st.spec.paper or st.spec.name in
                  COMPANIONS.values())  # fmt: skip
    rows = {(c.a.study, c.a.source): (t, ab, c, rel, ks)
            for t, ab, c, rel, ks in exact_claims(exact or [], names)}  # fmt: skip
    inverse = {v: k for k, v in COMPANIONS.items()}
    for (study, source), (text, ab, c, relation, ks) in rows.items():
        if study in inverse and (inverse[study], source) in rows:
            continue  # judged with its paper study's row
        own = rows.get((COMPANIONS.get(study, ""), source))
        main, paper = (own[2], c) if own else (c, None)
        design = BACK_TO_BACK if own else PAPER_DESIGN
        out.append(JudgedClaim(text, own[1] if own else ab, relation, CLAIM_TOLERANCE,
                               main, design, paper, own[4] if own else ks))  # fmt: skip
    return out


def claim_rows(studies: list, exact: list | None = None) -> list[dict[str, str]]:
    """The claims table: one row per claim (:func:`judged_claims`)."""
    return [_row(j) for j in judged_claims(studies, exact)]


def _row(j: JudgedClaim) -> dict[str, str]:
    c = j.comparison
    b_trials = "exact" if math.isinf(c.b.n_effective) else f"{c.b.n_effective:.0f}"
    comparable = j.relation == "comparable"
    lo, hi = c.ratio_low, c.ratio_high
    ratio = "–" if math.isnan(lo) else f"{c.a.sample.mean / _centre(c):.3g} [{lo:.3g}, {hi:.3g}]"
    return {
        "claim": j.text,
        "design": j.design,
        "A vs B": j.ab,
        "means differ by": f"{c.diff_percent:+.1f}%",
        "independent trials (A, B)": f"{c.a.n_effective:.0f}, {b_trials}",
        "ratio of E [95% CI]": ratio,
        "TOST margin": _fmt_ratio(c.smallest_margin) if comparable else "–",
        "KS p": j.ks,
        "verdict": j.verdict,
        "paper protocol alone": j.paper_verdict,
    }


def _centre(c: Comparison) -> float:
    return c.b.mean if c.b.sample is None else c.b.sample.mean


def _fmt_ratio(x: float) -> str:
    return f"x{x:.2f}" if x < 100 else ("> x100" if math.isfinite(x) else "–")


def _censoring_note(a: ConditionStats, b: ConditionStats) -> str:
    """' (A censored: ...)' when trials of A and/or B hit their budget, else ''."""
    which = [name for name, st in (("A", a), ("B", b)) if st.censored]
    if not which:
        return ""
    what = "its mean is a lower bound" if len(which) == 1 else "their means are lower bounds"
    return f" ({' and '.join(which)} censored: {what})"


def summary_blocks(studies: list, claims: list[JudgedClaim], quick: bool) -> list[tuple]:
    """The report's opening: goal reached, our means against the paper's, each verdict."""
    blocks: list[tuple[str, Any]] = [("h2", "Summary")]
    every = [st.spec.name for st in studies if st.stats and all(not s.censored for s in st.stats)]
    some = [st.spec.name for st in studies if any(s.censored for s in st.stats)]
    text = "Every trial reached the goal in: " + (", ".join(every) or "none") + "."
    if some:
        text += " Some trials hit their budget in: " + ", ".join(some) + "."
    blocks.append(("p", text))
    lines = [_mean_line(st, quick) for st in studies if PAPER.get(st.spec.paper)]
    lines = [line for line in lines if line]
    if lines:
        blocks.append(("p", "Our means against the paper's (paper protocol):"))
        blocks.append(("list", lines))
    if claims:
        blocks.append(("p", "The paper's claims on our data:"))
        blocks.append(("list", [_claim_sentence(j) for j in claims]))
    return blocks


def _mean_line(st, quick: bool) -> str:
    paper = PAPER[st.spec.paper]
    if paper.mean is None or not st.stats:
        return ""
    digits = 1 if paper.mean < 10_000 else 0
    parts = []
    for s in st.stats:
        lb = "at least " if s.censored else ""
        parts.append(f"{s.source} {lb}{s.mean:,.{digits}f} (x{s.mean / paper.mean:.3g})")
    settings = ""
    if quick and st.spec.spacing != 100_000:
        settings = (f"; quick run: {st.spec.trials} trials at spacing {st.spec.spacing:,}, "
                    f"budget {st.spec.max_steps:,} steps")  # fmt: skip
    return (f"{st.spec.title or st.spec.name}: ours {', '.join(parts)} against the paper's "
            f"{paper.mean:,.{digits}f}{settings}.")  # fmt: skip


def _claim_sentence(j: JudgedClaim) -> str:
    c = j.comparison
    if c.b.sample is None:
        trials = f"{c.a.n_effective:.0f} independent trials against the exact law"
    else:
        trials = f"{c.a.n_effective:.0f} and {c.b.n_effective:.0f} independent trials"
    lo, hi = c.ratio_low, c.ratio_high
    interval = "" if math.isnan(lo) else f"; ratio of expected steps 95% CI {lo:.3g}..{hi:.3g}"
    return f"{j.text}: {j.verdict} ({j.design}, {trials}{interval})."
