"""The fixed paragraphs of the reports (:mod:`uniplan.study.report`).

Each explains a table or a rule of the report it appears in; the statistics they
describe live in :mod:`uniplan.study.stats` and :mod:`uniplan.study.baseline`.
"""

from __future__ import annotations

__all__ = [
    "BEYOND_NOTE",
    "CENSORED_NOTE",
    "CLUSTER_NOTE",
    "DISCLAIMER",
    "POWER_NOTE",
    "QUICK_NOTE",
    "TIMING_NOTE",
]

CENSORED_NOTE = (
    "“≥” marks conditions where some trials hit the budget: those trials count at the "
    "budget, so the mean and median are lower bounds and the true maximum is above it."
)


CLUSTER_NOTE = (
    "“hit positions” counts the distinct digit positions (offset + steps) at which the "
    "trials reached the goal. Trials from nearby offsets often funnel into the same walk "
    "(same state at the same digit position, hence the same future), so in grid worlds "
    "many trials end at the same digit: they are not independent, and the effective "
    "sample size is closer to the number of hit positions than to n. The 95% CI is "
    "therefore a cluster bootstrap that resamples hit positions, not single trials."
)


QUICK_NOTE = (
    "This is the quick run: the same protocol with fewer trials per condition (each "
    "study below states its own). With a dozen or two independent trials per grid "
    "condition a constant can look twice as good or bad as pi by chance, so those claims "
    "come out “inconclusive (too few independent trials)”. Run the full “uniplan "
    "reproduce” (1000 trials per condition) for them."
)


POWER_NOTE = (
    "“comparable” claims are an equivalence test: two one-sided 5% tests (TOST) on the "
    "ratio of means, with the 90% interval of mean_A / mean_B over independent cluster-"
    "bootstrap resamples of both sides (the exact law has none); “TOST margin” is the "
    "smallest factor t with that interval inside [1/t, t], and the claim is supported "
    "when t ≤ x2, contradicted when the interval lies outside [1/2, 2]. Overlapping CIs "
    "are no evidence of equivalence. “worse/better” claims are supported when the 95% "
    "CIs are apart in the claimed direction. The rows “... the exact random walk” put "
    "each paper study's source beside the exact law of uniform i.i.d. digits on its world "
    "(KS: all trials against the exact CDF at n_eff independent trials; see the section "
    "“Against the exact random walk”). A verdict needs samples able to reveal the "
    "difference a claim is about (a factor 2: the paper's dynamic plan needs half the "
    "scale-free plan's steps and is called “more efficient”). “independent trials” is "
    "Kish's effective "
    "sample size n²/Σc² over the hit-position clusters of sizes c; “detectable ratio” "
    "is the smallest ratio of means that non-overlapping 95% intervals would reveal "
    "with 80% power, exp(1.96(s_A + s_B) + 0.84√(s_A² + s_B²)) with s = max(cv, 1)/√n_eff "
    "the standard error of a log mean (cv: the coefficient of variation of the steps). "
    "Above x2 the verdict is “inconclusive (too few independent trials)”; "
    "docs/reproduction.md derives the rule."
)


DISCLAIMER = (
    "The paper's environments (its grid worlds, maze and disc field) are not published. "
    "Ours are re-creations of the same kind and size (100x100 random grids with the same "
    "number of free cells, a perfect maze, 20 random discs in the unit square), so the "
    "numbers cannot match exactly; what must match is the protocol (1000 trials, trial i "
    "at digit offset 100000(i-1), steps counted until the robot first stands in the goal) "
    "and the qualitative findings."
)


TIMING_NOTE = (
    "Trial-steps: the sum over trials of their steps (the budget for a trial that did not "
    "reach the goal). With exact coalescing the engine simulates fewer steps than that "
    "(trials that meet share one walk). Compute seconds include reading the digits and, "
    "the first time a constant is used at these positions, computing them, which "
    "dominates a first run."
)


BEYOND_NOTE = (
    "NOT IN THE PAPER. The studies of this section go past Section 6: they try the "
    "paper's claims where it makes them without simulations (e.g. its conclusion that "
    "the proofs apply in any finite dimension). Nothing here is compared with a number "
    "of the paper."
)
