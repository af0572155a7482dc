"""The numbers and claims of the paper's Section 6 ("Simulations"), as printed.

Every value is copied from the paper's text (Timperi, LaValle & LaValle); the report
prints them beside ours. ``None`` means the paper gives no number.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "CHAMPERNOWNE_NOTE",
    "CLAIMS",
    "CLAIM_TOLERANCE",
    "COMPANIONS",
    "PAPER",
    "Claim",
    "PaperResult",
    "exact_relation",
]

CLAIM_TOLERANCE = 2.0
"""The ratio of means a claim of Section 6 is about. The smallest difference the paper
reports as a difference is the dynamic plan's mean, half the scale-free plan's (741.7
against 1,477.7: "more efficient"), so "comparable" means closer than a factor 2: the
equivalence margin of the TOST of :mod:`uniplan.study.stats`."""

COMPANIONS: dict[str, str] = {
    "grid-a-pi": "grid-a-pi-independent",
    "grid-b-pi": "grid-b-pi-independent",
    "grid-a-random": "grid-a-random-independent",
    "grid-a-constants": "grid-a-constants-independent",
    "grid-a-champernowne": "grid-a-champernowne-independent",
    "maze-pi": "maze-pi-independent",
}
"""Paper study -> its back-to-back companion (same world and sources, disjoint digit
windows). A claim rests on a side's companion when the report has it: the paper's
protocol (offsets 100000(i-1), windows overlapping) keeps the numbers set beside the
paper's, but its 1000 trials hold only about 10^8 / E[tau] independent ones."""


@dataclass(frozen=True)
class PaperResult:
    """One study of Section 6: 1000 trials at offsets 100000(i-1), steps to the goal."""

    key: str
    figure: str
    what: str
    mean: float | None
    min: float | None
    max: float | None
    printed: str
    caption: str


PAPER: dict[str, PaperResult] = {
    r.key: r
    for r in (
        PaperResult(
            "grid-a-pi", "5a", "100x100 grid world (7124 free states), digits of pi",
            194_399, 10_549, 997_595, "194,399 / 10,549 / 997,595",
            "Digits of pi applied to search a 100x100 grid; 5548 of 7124 states were "
            "visited in 47785 total steps.",
        ),
        PaperResult(
            "grid-b-pi", "5b", "a second 100x100 grid world (7128 free states), pi",
            79_448, 5_368, 463_764, "79,448 / 5,368 / 463,764",
            "Same plan as in (a); 5220 of 7128 states were visited in 48291 steps.",
        ),
        PaperResult(
            "grid-a-random", "5a", "world (a), pseudorandom actions",
            197_329, 10_495, 1_220_295, "197,329 / 10,495 / 1,220,295",
            "Pseudorandom actions on the world of (a): 'performance comparable to pi'.",
        ),
        PaperResult(
            "grid-a-champernowne", "5c", "world (a), Champernowne's number",
            107_870_540, 3_745, 179_099_807, "107,870,540 / 3,745 / 179,099,807",
            "Applying Champernowne's number results in 11903745 steps; the progress "
            "after 50000 steps is shown.",
        ),
        PaperResult(
            "grid-a-constants", "-", "world (a), e, ln 2, sqrt 2, golden ratio",
            None, None, None, "none (\"comparable to pi\")",
            "Other everyday irrationals: performance generally comparable to pi.",
        ),
        PaperResult(
            "maze-pi", "5d", "a classical maze, digits of pi",
            309_448, 28_460, 2_419_499, "309,448 / 28,460 / 2,419,499",
            "Using pi digits, starting at position 1200000, to search a maze in "
            "213675 steps.",
        ),
        PaperResult(
            "discs-scale-free", "5e", "planar, disc obstacles, scale-free plan w=1",
            1_477.7, 38, 65_809, "1,477.7 / 38 / 65,809",
            "Using pi digits starting at 12000000 to solve a continuous planning "
            "problem in 970 steps, using the proven method from Section 4.2.",
        ),
        PaperResult(
            "discs-dynamic", "5f", "planar, disc obstacles, dynamic step plan",
            741.7, 36, 4_166, "741.7 / 36 / 4,166",
            "An alternative method, which seems more efficient, but is not yet proven "
            "to be complete; digits of pi starting with 3400000 were used.",
        ),
    )
}  # fmt: skip


@dataclass(frozen=True)
class Claim:
    """A qualitative finding of Section 6 compared on our data.

    ``relation``: "comparable" (CIs should overlap), "worse" (A's steps clearly above
    B's) or "better" (A's steps clearly below B's). Conditions are (study, source).
    ``tolerance``: the ratio of means the claim is about; a verdict needs samples able
    to reveal it.
    """

    text: str
    a: tuple[str, str]
    b: tuple[str, str]
    relation: str
    tolerance: float = CLAIM_TOLERANCE


CLAIMS: tuple[Claim, ...] = (
    Claim("pi vs pseudorandom: comparable", ("grid-a-random", "random:seed=1"),
          ("grid-a-pi", "pi"), "comparable"),
    Claim("Champernowne much worse than pi", ("grid-a-champernowne", "champernowne"),
          ("grid-a-pi", "pi"), "worse"),
    Claim("e comparable to pi", ("grid-a-constants", "e"), ("grid-a-pi", "pi"), "comparable"),
    Claim("ln 2 comparable to pi", ("grid-a-constants", "ln2"), ("grid-a-pi", "pi"),
          "comparable"),
    Claim("sqrt 2 comparable to pi", ("grid-a-constants", "sqrt2"), ("grid-a-pi", "pi"),
          "comparable"),
    Claim("golden ratio comparable to pi", ("grid-a-constants", "golden"),
          ("grid-a-pi", "pi"), "comparable"),
    Claim("dynamic step plan more efficient than the scale-free plan",
          ("discs-dynamic", "pi"), ("discs-scale-free", "pi"), "better"),
)  # fmt: skip


def exact_relation(source: str) -> str:
    """The relation claimed between a source and the exact random walk of i.i.d. digits.

    The paper finds pi "comparable" to pseudorandom actions and the everyday irrationals
    comparable to pi, so each is claimed "comparable" to the exact random walk (as is the
    pseudorandom source itself, a check of the generator and the engine); Champernowne's
    number is "much worse" than pi, hence "worse" than the random walk.
    """
    return "worse" if source == "champernowne" else "comparable"


CHAMPERNOWNE_NOTE = (
    'The paper prints the Champernowne mean as "107,870.540"; this report writes it '
    "107,870,540 throughout, for this reason. Read literally (about "
    "107,871 steps) it is impossible: 1000 trials with a maximum of 179,099,807 and a "
    "minimum of 3,745 have a mean of at least (179,099,807 + 999 x 3,745) / 1000 = "
    "182,841. So the period must be a misplaced comma: 107,870,540 steps, about 10^8 per "
    "trial and 10^11 steps for the study, which is how we read it."
)
