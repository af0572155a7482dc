"""uniplan: universal plans from the digits of normal numbers.

One fixed action sequence, the base-b digits of a normal number such as pi read as
moves, solves every finite connected grid search problem (Timperi, LaValle & LaValle,
"Universal Plans: One Action Sequence to Solve Them All!"). With a scale-free step-size
schedule it also solves every planar planning problem with a regular boundary.

The top level is deliberately light: importing :mod:`uniplan` does not import numba,
python-flint or matplotlib. Import the subpackages you need::

    from uniplan.digits import get_source
    from uniplan.worlds import GridWorld
    from uniplan.problem import Problem
    from uniplan.plans import RichPlan
    from uniplan.engine import run, trials
"""

from __future__ import annotations

from uniplan.errors import UniplanError

__version__ = "0.1.0"
__all__ = ["UniplanError", "__version__"]
