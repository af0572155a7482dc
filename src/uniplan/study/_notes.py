"""The fixed paragraphs of the reports (:mod:`uniplan.study.report`).

Each explains a table or a rule of the report it appears in; the statistics they
describe live in :mod:`uniplan.study.stats` and :mod:`uniplan.study.baseline`.
"""

from __future__ import annotations

__all__ = [
    "BACK_TO_BACK_NOTE",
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
    "“hit positions” counts the distinct digit positions at which the trials reached the "
    "goal: trials from nearby offsets often funnel into the same walk and end at the same "
    "digit. Even trials that never meet read the same digits where their digit windows "
    "overlap, so they are not independent either. The 95% CI of the expected steps is "
    "therefore taken over the trials whose digit windows do not overlap (walking in "
    "offset order, a trial is kept when it starts after the last kept one stopped): under "
    "i.i.d. digits those are exactly independent draws of the hitting time, and the "
    "log-scale t interval over them covers the exact E in 93-97% of replicate studies "
    "(docs/baselines.md, “Calibration”). The mean is over all trials, as in the paper."
)


QUICK_NOTE = (
    "This is the quick run: fewer trials per condition (each study below states its own). "
    "The paper's protocol holds about one independent trial per E[tau] digits (about 28 "
    "in 10^7 digits on world (a)), so the claims rest on back-to-back trials read from "
    "the same digits where they exist; claims whose samples still cannot decide stay "
    "“inconclusive”. The full “uniplan reproduce” (1000 trials per condition) decides "
    "every claim."
)


POWER_NOTE = (
    "“design”: the trials a verdict rests on. “back-to-back”: each trial starts at the "
    "digit after the last one its predecessor read, so the trials are independent draws "
    "under i.i.d. digits (their own section below); “paper protocol”: trial i at offset "
    "100000(i-1), of which only the trials with disjoint digit windows enter the "
    "intervals; “paper protocol alone” gives that protocol's verdict beside it. "
    "“comparable” claims are an equivalence test: two one-sided 2.5% tests (TOST) on the "
    "ratio of expected steps E_A / E_B, with its 95% log-scale Welch interval over the "
    "independent trials of both sides (the exact law has no sampling error); “TOST "
    "margin” is the smallest factor t with that interval inside [1/t, t], and the claim is "
    "supported when t ≤ x2, contradicted when the interval lies outside [1/2, 2]. The "
    "paper calls a difference what is at least a factor 2 apart, so “worse” claims are "
    "supported when the 95% interval lies above 2 and contradicted when it lies below 2 "
    "(“better”: below and above 1/2): one-sided 2.5% tests at the boundary, like the TOST "
    "(2.5%, not 5%: the interval's upper side errs more often than nominal for skewed "
    "hitting times). "
    "All were calibrated by "
    "simulation with i.i.d. digits (docs/baselines.md): coverage 93-97%, a false "
    "“comparable” at a true ratio of 2 in at most 5% of studies. An inconclusive verdict "
    "names the smallest ratio these samples would reveal with 80% power. The rows “... the "
    "exact random walk” put each paper study's source beside the exact law of uniform "
    "i.i.d. digits on its world (KS: the independent trials against the exact CDF, "
    "calibrated; see the section “Against the exact random walk”); docs/reproduction.md "
    "derives the rules."
)


BACK_TO_BACK_NOTE = (
    "The paper's protocol spaces its trials 100,000 digits apart, less than a third of "
    "E[tau] on the grid worlds, so their digit windows overlap and 1000 trials hold only "
    "about 250 independent ones (28 in the quick run). The studies of this section read "
    "the same kind of digits back to back: trial 1 from offset 0, each next trial from the "
    "digit after the last one its predecessor read. Their windows are disjoint, so under "
    "i.i.d. digits the trials are independent draws of the hitting time (the start of "
    "each is a stopping time of the digits); the claims rest on them."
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
