"""Runs and studies of discrete universal plans (numba kernels behind a checked API)."""

from uniplan.engine._common import DEFAULT_MAX_STEPS
from uniplan.engine.results import Outcome, RunResult, TrialSet
from uniplan.engine.run import run
from uniplan.engine.stats import TrialSummary, bootstrap_ci, summarize
from uniplan.engine.trials import TrialsInterrupted, trials

__all__ = [
    "DEFAULT_MAX_STEPS",
    "Outcome",
    "RunResult",
    "TrialSet",
    "TrialSummary",
    "TrialsInterrupted",
    "bootstrap_ci",
    "run",
    "summarize",
    "trials",
]
