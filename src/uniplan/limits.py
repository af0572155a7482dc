"""The numbers every layer shares: default budget and the largest values the engines hold.

Stdlib only (the CLI imports this module at start-up).
"""

from __future__ import annotations

__all__ = [
    "DEFAULT_COVER_MAX_STEPS",
    "DEFAULT_MAX_STEPS",
    "DEFAULT_SPACING",
    "DEFAULT_TRIALS",
    "MAX_POSITION",
    "MAX_TRIALS",
]

DEFAULT_MAX_STEPS = 10_000_000
"""Default budget of one run or one trial: 10^7 actions (the paper's pi averages are
~2*10^5; Champernowne trials need up to ~1.8*10^8 and must raise it)."""

DEFAULT_COVER_MAX_STEPS = 10**8
"""Default budget of one cover-time trial (every state visited): 10^8 actions."""

DEFAULT_TRIALS = 1000
"""Trials of a study, as in the paper's Section 6."""

DEFAULT_SPACING = 100_000
"""Trial i reads its digits from (i - 1) * spacing (convention 5)."""

MAX_POSITION = 2**63 - 1
"""The engines hold digit positions and step counts as int64."""

MAX_TRIALS = 10**7
"""Trials of one study: every trial's offset and result are held in memory."""
