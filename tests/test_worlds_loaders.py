"""Loaders: text maps, real Moving AI maps, PNG images; malformed input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from naive_worlds import naive_components
from uniplan.errors import MapFormatError
from uniplan.worlds import GridWorld
from uniplan.worlds.loaders import MOVINGAI_PASSABLE

# --- text maps ----------------------------------------------------------------


def test_text_map_marks_and_blocked_chars():
    world = GridWorld.from_text("S.@\n#.G\n..G\n")
    assert world.free.tolist() == [[True, True, False], [False, True, True], [True, True, True]]
    assert world.start_cell == (0, 0)
    assert world.goal_cells == ((2, 1), (2, 2))
    assert world.name == "text"


def test_text_map_without_marks():
    world = GridWorld.from_text("...\n...")
    assert world.start_cell is None and world.goal_cells is None


def test_text_map_from_file_ignores_outer_blank_lines_and_crlf(tmp_path):
    path = tmp_path / "arena.txt"
    path.write_bytes(b"\r\n..S\r\n#.G\r\n\r\n")
    world = GridWorld.from_text(path)
    assert world.name == "arena.txt"
    assert world.shape == (2, 3)
    assert world.start_cell == (2, 0)
    assert GridWorld.from_text(str(path)) == world


def test_text_map_ragged_rows_name_file_and_line(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text("....\n...\n....\n")
    with pytest.raises(MapFormatError, match=r"bad.txt, line 2: expected 4 columns .*got 3"):
        GridWorld.from_text(path)


def test_text_map_unknown_character_names_line_and_column(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text("....\n..x.\n")
    with pytest.raises(MapFormatError, match=r"bad.txt, line 2, column 3: unknown character 'x'"):
        GridWorld.from_text(path)


def test_text_map_other_errors(tmp_path):
    with pytest.raises(MapFormatError, match="at most one S"):
        GridWorld.from_text("S.\n.S\n")
    with pytest.raises(MapFormatError, match="empty map"):
        GridWorld.from_text("\n\n")
    with pytest.raises(MapFormatError, match="no free cell"):
        GridWorld.from_text("##\n@@\n")
    with pytest.raises(MapFormatError, match="no such file"):
        GridWorld.from_text(tmp_path / "missing.txt")
    with pytest.raises(MapFormatError, match="line 3: expected 2 columns"):
        GridWorld.from_text("..\n..\n\n..\n")


# --- Moving AI maps -------------------------------------------------------------


def _count_passable(path: Path) -> tuple[int, int, int]:
    lines = path.read_text().splitlines()
    height, width = int(lines[1].split()[1]), int(lines[2].split()[1])
    rows = lines[4 : 4 + height]
    return height, width, sum(sum(ch in MOVINGAI_PASSABLE for ch in row) for row in rows)


def test_every_movingai_map_loads_with_the_right_free_count(movingai_dir):
    maps = sorted(movingai_dir.glob("*.map"))
    assert maps, "no .map files"
    for path in maps:
        world = GridWorld.from_movingai(path)
        height, width, passable = _count_passable(path)
        assert world.shape == (height, width), path.name
        assert world.n_states == passable, path.name
        assert world.start_cell is None and world.goal_cells is None


def test_movingai_components(movingai_dir):
    room = GridWorld.from_movingai(movingai_dir / "room-64-64-16.map")
    assert room.components()[1] == 2
    assert room.components()[1] == naive_components(room.free.tolist())
    empty = GridWorld.from_movingai(movingai_dir / "empty-8-8.map")
    assert empty.n_states == 64 and empty.components()[1] == 1


def test_movingai_trees_are_blocked(movingai_dir):
    path = movingai_dir / "random-32-32-20.map"
    rows = path.read_text().splitlines()[4:]
    y = next(i for i, row in enumerate(rows) if "T" in row)
    x = rows[y].index("T")
    assert not GridWorld.from_movingai(path).is_free((x, y))


def _write_map(tmp_path, text):
    path = tmp_path / "m.map"
    path.write_text(text)
    return path


def test_movingai_swamp_and_ground_are_passable_not_marks(tmp_path):
    world = GridWorld.from_movingai(
        _write_map(tmp_path, "type octile\nheight 2\nwidth 3\nmap\nSG.\n@TW\n")
    )
    assert world.free.tolist() == [[True, True, True], [False, False, False]]
    assert world.start_cell is None and world.goal_cells is None


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("typo octile\nheight 1\nwidth 1\nmap\n.\n", r"line 1: expected 'type \.\.\.'"),
        ("type octile\nheight x\nwidth 1\nmap\n.\n", "line 2: expected an integer height"),
        ("type octile\nheight 1\nwidth 0\nmap\n.\n", "line 3: expected a positive width"),
        ("type octile\nheight 1\nwidth 1\nmaps\n.\n", r"line 4: expected 'map \.\.\.'"),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n", "expected 2 map rows"),
        ("type octile\nheight 1\nwidth 3\nmap\n..\n", "line 5: expected 3 columns"),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n.\n", "line 6: expected 2 columns"),
        ("type octile\nheight 1\nwidth 2\nmap\n.#\n", "line 5, column 2: unknown character '#'"),
        ("type octile\nheight 1\n", "line 3: expected 'width ...', got end of file"),
    ],
)
def test_movingai_bad_header_or_body_names_line(tmp_path, text, message):
    with pytest.raises(MapFormatError, match=message):
        GridWorld.from_movingai(_write_map(tmp_path, text))


# --- PNG ------------------------------------------------------------------------


def test_png_round_trip(tmp_path):
    rng = np.random.default_rng(5)
    free = rng.random((13, 17)) > 0.3
    free[0, 0] = True
    world = GridWorld(free)
    path = world.to_png(tmp_path / "w.png")
    back = GridWorld.from_png(path)
    assert back == world
    assert back.name == "w.png"


def test_png_threshold_and_colours(tmp_path):
    from PIL import Image

    pixels = np.array([[[0, 0, 0], [127, 127, 127]], [[128, 128, 128], [255, 0, 0]]], np.uint8)
    path = tmp_path / "c.png"
    Image.fromarray(pixels).save(path)
    world = GridWorld.from_png(path)
    # pure red has luminance 0.299 * 255 = 76 < 128: blocked
    assert world.free.tolist() == [[False, False], [True, False]]
    assert GridWorld.from_png(path, threshold=60).free.tolist() == [[False, True], [True, True]]


def test_png_transparent_pixels_are_free(tmp_path):
    from PIL import Image

    rgba = np.zeros((1, 2, 4), np.uint8)
    rgba[0, 1, 3] = 255  # opaque black; pixel 0 fully transparent black
    path = tmp_path / "t.png"
    Image.fromarray(rgba, "RGBA").save(path)
    assert GridWorld.from_png(path).free.tolist() == [[True, False]]


def test_png_errors(tmp_path):
    bad = tmp_path / "bad.png"
    bad.write_text("not an image")
    with pytest.raises(MapFormatError, match=r"bad\.png: not a readable image"):
        GridWorld.from_png(bad)
    with pytest.raises(MapFormatError, match="no such file"):
        GridWorld.from_png(tmp_path / "none.png")


def test_png_scaled_output(tmp_path):
    from PIL import Image

    world = GridWorld.from_text(".#\n..\n")
    path = world.to_png(tmp_path / "s.png", scale=3)
    assert Image.open(path).size == (6, 6)
