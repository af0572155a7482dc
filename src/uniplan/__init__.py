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

import importlib.machinery
import sys

from uniplan.errors import UniplanError

__version__ = "0.1.0"
__all__ = ["GYM_ENVS", "UniplanError", "__version__", "register_gym_envs"]

GYM_ENVS: tuple[tuple[str, str, int], ...] = (
    ("uniplan/Grid-v0", "uniplan.bridges.gym_env:GridEnv", 1_000_000),
    ("uniplan/Planar-v0", "uniplan.bridges.gym_env:ContinuousEnv", 100_000),
    ("uniplan/Spatial-v0", "uniplan.bridges.gym_env:ContinuousEnv", 100_000),
)
"""Gymnasium ids, entry points and ``max_episode_steps``, registered on ``import uniplan``
(as soon as gymnasium is imported, before or after uniplan; the env module itself loads
only on ``gymnasium.make``)."""


def register_gym_envs(gym: object) -> None:
    """Register :data:`GYM_ENVS` in the registry of the module ``gym`` (idempotent)."""
    for env_id, entry, steps in GYM_ENVS:
        if env_id not in gym.registry:  # type: ignore[attr-defined]
            gym.register(id=env_id, entry_point=entry, max_episode_steps=steps)  # type: ignore[attr-defined]


class _GymnasiumHook:
    """A meta path finder that registers :data:`GYM_ENVS` right after gymnasium's first
    import (no import of importlib.abc, which costs ~30 ms: ``import uniplan`` stays light
    and gymnasium optional)."""

    def find_spec(self, name, path=None, target=None):
        if name != "gymnasium":
            return None
        sys.meta_path.remove(self)
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        if spec is None or spec.loader is None:
            return spec
        run = spec.loader.exec_module

        def exec_module(module: object) -> None:
            run(module)
            register_gym_envs(module)

        spec.loader.exec_module = exec_module  # type: ignore[method-assign]
        return spec


if "gymnasium" in sys.modules:
    register_gym_envs(sys.modules["gymnasium"])
else:
    sys.meta_path.insert(0, _GymnasiumHook())
