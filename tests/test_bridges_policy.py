"""UniversalPlanPolicy: the rich plan read as a policy for any Discrete(k) environment."""

from __future__ import annotations

import numpy as np
import pytest

from uniplan.bridges.policy import (
    EpisodeOutcome,
    UniversalPlanPolicy,
    discrete_action_count,
    run_episode,
    run_episodes,
)
from uniplan.digits import get_source
from uniplan.errors import InputError

gym = pytest.importorskip("gymnasium")
spaces = gym.spaces


class _CountingEnv(gym.Env):
    """Discrete(k, start) env that records actions and terminates after `length` steps."""

    def __init__(self, k: int, start: int = 0, length: int = 10_000):
        self.action_space = spaces.Discrete(k, start=start)
        self.observation_space = spaces.Discrete(1)
        self.length, self.seen = length, []

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.seen = []
        return 0, {}

    def step(self, action):
        self.seen.append(int(action))
        done = len(self.seen) >= self.length
        return 0, float(done), done, False, {}


@pytest.mark.parametrize("k", [2, 3, 4, 7])
def test_actions_are_base_k_digits_from_offset(k):
    env = _CountingEnv(k, length=5000)  # crosses the 4096-action chunk boundary
    policy = UniversalPlanPolicy.for_env(env, "pi", offset=123)
    result = run_episode(env, policy, seed=0, max_steps=10_000)
    expected = get_source("pi").digits(123, 5000, base=k)
    assert result.steps == 5000 and result.reached
    assert env.seen == expected.astype(int).tolist()


def test_discrete_start_and_action_map():
    env = _CountingEnv(4, start=10, length=50)
    policy = UniversalPlanPolicy.for_env(env, "e", action_map=[3, 2, 1, 0])
    run_episode(env, policy, max_steps=50)
    digits = get_source("e").digits(0, 50, base=4).astype(int)
    assert env.seen == (10 + 3 - digits).tolist()


def test_not_discrete_space_names_the_space():
    box = spaces.Box(-1.0, 1.0, shape=(2,))
    with pytest.raises(InputError, match=r"expected a Discrete\(k\) action space, got Box"):
        discrete_action_count(box)
    with pytest.raises(InputError, match="MultiDiscrete"):
        discrete_action_count(spaces.MultiDiscrete([3, 3]))
    with pytest.raises(InputError, match="k >= 2"):
        discrete_action_count(spaces.Discrete(1))


def test_reproducible_and_offsets_differ():
    env = _CountingEnv(4, length=10**9)
    policy = UniversalPlanPolicy.for_env(env, "random:seed=7", offset=5)
    run_episode(env, policy, max_steps=300)
    first = list(env.seen)
    run_episode(env, policy, max_steps=300)
    assert env.seen == first  # reset() rewinds to the offset
    policy.reset(offset=6)
    run_episode(env, policy, max_steps=299)
    assert env.seen == first[1:]


def test_run_episodes_uses_trial_offsets():
    env = _CountingEnv(3, length=10**9)
    results = run_episodes(env, "pi", n=3, spacing=1000, max_steps=20)
    assert [r.offset for r in results] == [0, 1000, 2000]
    assert all(r.outcome is EpisodeOutcome.BUDGET_EXHAUSTED and not r.reached for r in results)
    assert results[0].to_json()["steps"] is None


def test_bad_arguments():
    with pytest.raises(InputError):
        UniversalPlanPolicy("pi", 1)
    with pytest.raises(InputError):
        UniversalPlanPolicy("pi", 4, offset=-1)
    with pytest.raises(InputError):
        UniversalPlanPolicy("no-such-source", 4)


def test_policy_ignores_observation():
    policy = UniversalPlanPolicy("pi", 4)
    a = [policy(np.zeros(3)) for _ in range(10)]
    policy.reset()
    b = [policy("anything") for _ in range(10)]
    # pi in base 4 (convention 1, docs/conventions.md)
    assert a == b == [3, 0, 2, 1, 0, 0, 3, 3, 3, 1]
