"""Runs and studies of universal plans: :func:`run` and :func:`trials` for every kind of
problem (numba kernels behind a checked API; each problem names its runner)."""

from uniplan.engine.dispatch import run, trials
from uniplan.engine.results import Outcome, RunCore, RunResult, TrialSet
from uniplan.engine.rich_trials import TrialsInterrupted
from uniplan.engine.stats import TrialSummary, summarize
from uniplan.limits import DEFAULT_MAX_STEPS

__all__ = [
    "DEFAULT_MAX_STEPS",
    "Outcome",
    "RunCore",
    "RunResult",
    "TrialSet",
    "TrialSummary",
    "TrialsInterrupted",
    "run",
    "summarize",
    "trials",
]
