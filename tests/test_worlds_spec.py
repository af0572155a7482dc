"""World specs: files by suffix, generator specs, errors naming the key."""

from __future__ import annotations

import pytest

from uniplan.errors import MapFormatError, SpecError
from uniplan.loading import load_world
from uniplan.worlds import GridWorld, maze, random_world
from uniplan.worlds.spec import parse_spec


def test_generator_specs():
    w = load_world("random:30x20:density=0.2:seed=5")
    assert w == random_world(30, 20, 0.2, 5) and w.name == "random:30x20:density=0.2:seed=5"
    assert load_world("maze:6x4:seed=2:braid=0.5:corridor=2:wall=1") == maze(
        6, 4, seed=2, braid=0.5, corridor=2
    )
    box = load_world("grid:3x4x5")
    assert box.size == (3, 4, 5) and box.n_actions == 6
    assert load_world("  grid:2x2 ").n_states == 4


def test_spec_defaults():
    assert parse_spec("random:10x10") == ("random", (10, 10), {"density": 0.29, "seed": 0})
    _, _, params = parse_spec("maze:3x3")
    assert params == {"seed": 0, "braid": 0.0, "corridor": 1, "wall": 1}


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("random:100x100:dens=0.2", "unknown key 'dens' .expected density, seed."),
        ("random:100x100:density=lots", "key 'density' expected a number, got 'lots'"),
        ("maze:5x5:seed=1.5", "key 'seed' expected an integer"),
        ("maze:5x5:braid", "expected key=value, got 'braid'"),
        ("random:100", "random expects 2 extents"),
        ("random:axb", "expected a size like 25x25"),
        ("grid:0x3", "extents must be >= 1"),
        ("grid:3x3:seed=1", "unknown key 'seed' .expected no keys."),
        ("random:10x10:density=1.5", "density"),
        ("maze:5x5:braid=2", "braid"),
        ("nothing-here", "no such file, and not a spec"),
        ("", "expected a file path or a spec"),
    ],
)
def test_bad_specs_name_the_key(spec, message):
    with pytest.raises(SpecError, match=message):
        load_world(spec)


def test_unknown_kind_names_the_kind():
    with pytest.raises(SpecError, match=r"unknown kind .randm. .expected one of random, maze"):
        load_world("randm:100x100")


def test_planar_specs_and_files_are_delegated(tmp_path):
    import uniplan.continuous as planar

    if not hasattr(planar, "load_continuous_world"):
        pytest.skip("uniplan.continuous.load_continuous_world not available")
    world = load_world("discs:n=3:seed=1")
    assert type(world).__name__ == "ContinuousWorld"
    path = tmp_path / "w.json"
    world.to_file(path)
    assert type(load_world(str(path))).__name__ == "ContinuousWorld"


def test_files_by_suffix(tmp_path, movingai_dir):
    text = tmp_path / "a.txt"
    text.write_text("S.\n.G\n")
    assert load_world(str(text)).start_cell == (0, 0)
    other = tmp_path / "arena"  # no suffix: a text map
    other.write_text("..\n")
    assert load_world(other).n_states == 2
    png = GridWorld.from_text("..#\n").to_png(tmp_path / "a.png")
    assert load_world(str(png)).n_states == 2
    assert load_world(str(movingai_dir / "maze-32-32-2.map")).name == "maze-32-32-2.map"


def test_missing_files_name_the_file(tmp_path):
    with pytest.raises(MapFormatError, match=r"missing\.map: no such file"):
        load_world(str(tmp_path / "missing.map"))
    with pytest.raises(MapFormatError, match=r"missing\.txt: no such file"):
        load_world(str(tmp_path / "missing.txt"))


def test_generated_worlds_are_cached():
    assert load_world("maze:9x9:seed=1") is load_world("maze:9x9:seed=1")
