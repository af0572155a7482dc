"""Universality certificates against every start simulated on its own."""

from __future__ import annotations

import numpy as np
import pytest

from naive_theory import ArrayPlan, TableWorld, grid_world, hit_and_cover, random_grid
from uniplan.analysis import CertificateOutcome, certify
from uniplan.errors import InputError, UnreachableGoalError


def _goal(n: int, *states: int) -> np.ndarray:
    mask = np.zeros(n, dtype=bool)
    mask[list(states)] = True
    return mask


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("length", [1, 7, 60, 2500])
def test_matches_brute_force_on_small_grids(seed, length):
    world = random_grid(7, 5, 0.25, seed)
    rng = np.random.default_rng(seed)
    goal = _goal(world.n_states, *rng.choice(world.n_states, size=1 + seed % 3, replace=False))
    actions = rng.integers(0, 4, length).astype(np.uint8)
    cert = certify(world, goal, ArrayPlan(actions), length)
    hit, cover = hit_and_cover(world.table, goal, actions)
    assert cert.hit.tolist() == hit.tolist()
    assert cert.cover.tolist() == cover.tolist()
    assert cert.universal == bool((hit >= 0).all())
    assert cert.covering == bool((cover >= 0).all())


@pytest.mark.parametrize("seed", range(4))
def test_matches_brute_force_on_random_automata(seed):
    rng = np.random.default_rng(100 + seed)
    n = 9
    table = rng.integers(0, n, size=(n, 3)).astype(np.uint32)
    table[np.arange(n), 0] = (np.arange(n) + 1) % n  # strongly connected
    world = TableWorld(table)
    actions = rng.integers(0, 3, 400).astype(np.uint8)
    cert = certify(world, _goal(n, 0), ArrayPlan(actions), 400)
    hit, cover = hit_and_cover(table, _goal(n, 0), actions)
    assert cert.hit.tolist() == hit.tolist() and cert.cover.tolist() == cover.tolist()


def test_chunked_actions_give_the_same_certificate(monkeypatch):
    from uniplan.analysis import _inputs

    world = random_grid(9, 7, 0.2, 3)
    actions = np.random.default_rng(3).integers(0, 4, 3000).astype(np.uint8)
    goal = _goal(world.n_states, 5)
    whole = certify(world, goal, ArrayPlan(actions), 3000)
    monkeypatch.setattr(_inputs, "CHUNK", 7)
    monkeypatch.setattr(_inputs.action_chunks, "__defaults__", (7,))
    pieces = certify(world, goal, ArrayPlan(actions), 3000)
    assert whole.hit.tolist() == pieces.hit.tolist()
    assert whole.cover.tolist() == pieces.cover.tolist()


def test_json_report():
    world = grid_world("...\n.#.\n...")
    actions = np.array([1, 1, 3, 3, 0, 0, 2, 2] * 4, dtype=np.uint8)
    cert = certify(world, (2, 2), ArrayPlan(actions, source="test"), actions.size)
    data = cert.to_json()
    hit, _ = hit_and_cover(world.table, _goal(world.n_states, world.state_of((2, 2))), actions)
    assert data["universal"] is True and cert.outcome is CertificateOutcome.UNIVERSAL
    assert data["worst_hit"] == int(hit.max())
    assert data["worst_start"] == list(world.cell_of(int(np.argmax(hit))))
    assert data["mean_hit"] == pytest.approx(hit.mean())
    assert data["source"] == "test"
    for key in ("cover_worst", "covering", "synchronized_at", "n_starts"):
        assert key in data


def test_not_universal_prefix():
    world = grid_world("....")
    cert = certify(world, (3, 0), ArrayPlan(np.zeros(5, dtype=np.uint8)), 5)
    assert not cert.universal and cert.outcome is CertificateOutcome.NOT_UNIVERSAL
    data = cert.to_json()
    assert data["worst_hit"] is None and data["n_reached"] == 1
    assert data["worst_start"] == [0, 0]


def test_start_in_goal_and_single_state():
    cert = certify(grid_world("."), (0, 0), ArrayPlan(np.zeros(3, dtype=np.uint8)), 3)
    assert cert.universal and cert.hit.tolist() == [0] and cert.cover.tolist() == [0]
    assert cert.steps_simulated == 0


def test_cover_can_be_switched_off():
    world = random_grid(6, 6, 0.2, 1)
    actions = np.random.default_rng(1).integers(0, 4, 500).astype(np.uint8)
    cert = certify(world, (world.cell_of(0)), ArrayPlan(actions), 500, cover=False)
    assert cert.cover is None and cert.to_json()["cover_worst"] is None


def test_unreachable_goal_is_an_error():
    with pytest.raises(UnreachableGoalError, match="unreachable from 2 of 4"):
        certify(grid_world("..#.."), (0, 0), ArrayPlan(np.zeros(3, dtype=np.uint8)), 3)


@pytest.mark.parametrize("length", [0, -5, 10**12])
def test_bad_length(length):
    with pytest.raises(InputError, match=r"^length: "):
        certify(grid_world(".."), (0, 0), ArrayPlan(np.zeros(3, dtype=np.uint8)), length)


def test_real_world_and_pi(movingai_dir):
    from uniplan.plans import RichPlan
    from uniplan.worlds import GridWorld

    world = GridWorld.from_movingai(movingai_dir / "empty-8-8.map")
    plan = RichPlan("pi", offset=0)
    cert = certify(world, (7, 7), plan, 20_000)
    actions = plan.actions(0, 20_000, 4)
    hit, cover = hit_and_cover(world.table, _goal(world.n_states, world.state_of((7, 7))), actions)
    assert cert.hit.tolist() == hit.tolist() and cert.cover.tolist() == cover.tolist()
    assert cert.to_json()["source"] == "pi"


class _InterruptedPlan(ArrayPlan):
    """Raises KeyboardInterrupt when asked for actions beyond ``stop`` (a Ctrl-C)."""

    def __init__(self, actions, stop):
        super().__init__(actions)
        self.stop = stop

    def actions(self, start, count, n_actions):
        if start >= self.stop:
            raise KeyboardInterrupt
        return super().actions(start, count, n_actions)


def test_interrupt_keeps_an_exact_partial_certificate(monkeypatch):
    from uniplan.analysis import _inputs

    monkeypatch.setattr(_inputs.action_chunks, "__defaults__", (10,))
    world = random_grid(7, 5, 0.2, 2)
    actions = np.random.default_rng(2).integers(0, 4, 5000).astype(np.uint8)
    goal = _goal(world.n_states, world.n_states - 1)
    cert = certify(world, goal, _InterruptedPlan(actions, 30), 5000)
    assert cert.interrupted and cert.steps_simulated == 30
    hit, cover = hit_and_cover(world.table, goal, actions[:30])
    assert cert.hit.tolist() == hit.tolist() and cert.cover.tolist() == cover.tolist()
    if not cert.universal:
        assert cert.outcome is CertificateOutcome.INTERRUPTED
    assert cert.to_json()["interrupted"] is True


def test_merge_profile_counts_distinct_states():
    world = random_grid(8, 6, 0.2, 4)
    actions = np.random.default_rng(4).integers(0, 4, 600).astype(np.uint8)
    cert = certify(world, _goal(world.n_states, 0), ArrayPlan(actions), 600, cover=True)
    states = list(range(world.n_states))
    expected = {0: len(states)}
    for t, a in enumerate(actions[: cert.steps_simulated], start=1):
        states = [int(world.table[s, a]) for s in states]
        if t & (t - 1) == 0:
            expected[t] = len(set(states))
    assert cert.merge_profile == expected
    assert cert.to_json()["classes_at"]["1"] == expected[1]


@pytest.mark.parametrize("length", [150, 1500, 1600, 5300, 6000])
def test_cover_after_synchronization_matches_brute_force(length):
    """Covers the deferred cover times (root-only marking once all trajectories merged)."""
    world = random_grid(12, 10, 0.2, 8)
    actions = np.random.default_rng(8).integers(0, 4, length).astype(np.uint8)
    goal = _goal(world.n_states, world.n_states - 1)
    cert = certify(world, goal, ArrayPlan(actions), length)
    hit, cover = hit_and_cover(world.table, goal, actions)
    assert cert.hit.tolist() == hit.tolist() and cert.cover.tolist() == cover.tolist()


def test_synchronization_happens_in_the_deferred_cover_test():
    world = random_grid(12, 10, 0.2, 8)
    actions = np.random.default_rng(8).integers(0, 4, 6000).astype(np.uint8)
    cert = certify(world, _goal(world.n_states, world.n_states - 1), ArrayPlan(actions), 6000)
    assert cert.synchronized_at is not None and cert.synchronized_at < 1500
    assert (cert.cover > cert.synchronized_at).any()
