"""Parser fuzzing (issue 14 item 3): every input gives a valid world or a one-line error.

Each file parser gets seeded byte-level mutations of a corpus of valid files
(``fuzz_inputs.mutants``); every input must load as a valid world (or digit source, or
study spec) or raise a :class:`~uniplan.errors.UniplanError` with a one-line message:
never another exception, never a hang (``fuzz_inputs.PER_INPUT_SECONDS``).

Budget: ``FAST`` inputs per family run always; the ``slow`` part (which CI runs) brings
every family to ``TOTAL`` = 10^5 inputs. Replay one failure with the input printed in
its message. A new family is one ``_FAMILIES`` entry with its seeds and loader; the
``.mprim`` motion primitives (each parsed set also compiled into a lattice on a small
map) and automaton files joined in issue 22.
"""

from __future__ import annotations

import io
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fuzz_inputs import alarms, check_input, check_world, mutants, scratch_dir
from png_bytes import chunk, png

TOTAL = 100_000
FAST = 1_500

MAP = b"type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n.TGS\n"
SCEN = (
    b"version 1\n0\ttiny.map\t4\t3\t0\t0\t1\t0\t1\n"
    b"1\tmaps/dao/tiny.map\t4\t3\t0\t1\t3\t1\t4.82842712\n"
)
SCEN3 = b"version 1\nroom.3dmap\n0 0 0 3 2 0 3.8 1.1\n0 0 0 2 0 0 2 1.0\n"
VOXELS = b"voxel 4 3 2\n1 0 0\n1 1 0\n1 2 1\n3 2 1\n"
TEXT = b"S..#\n.##.\n...G\n"
PLANAR_JSON = json.dumps(
    {
        "bounds": [0, 0, 2, 1],
        "discs": [[0.5, 0.5, 0.1]],
        "rects": [[1.0, 0.1, 1.2, 0.3]],
        "polygons": [[[1.5, 0.5], [1.7, 0.5], [1.6, 0.7]]],
        "start": [0.1, 0.9],
        "goal": [1.9, 0.1],
        "goal_radius": 0.05,
    }
).encode()
SPATIAL_JSON = json.dumps(
    {
        "bounds": [0, 0, 0, 1, 1, 1],
        "balls": [[0.5, 0.5, 0.5, 0.1]],
        "boxes": [[0.1, 0.1, 0.6, 0.3, 0.3, 0.9]],
        "start": [0.05, 0.05, 0.05],
        "goal": [0.95, 0.95, 0.95],
        "goal_radius": 0.05,
    }
).encode()
SPATIAL_TOML = (
    b"bounds = [0, 0, 0, 0, 1, 1, 1, 1]\nballs = [[0.5, 0.5, 0.5, 0.5, 0.1]]\n"
    b"start = [0.1, 0.1, 0.1, 0.1]\ngoal = [0.9, 0.9, 0.9, 0.9]\ngoal_radius = 0.05\n"
    b"[voxels]\norigin = [0, 0, 0, 0.5]\nsize = 0.25\n"
    b"occupancy = [[[[0, 1], [0, 0]], [[0, 0], [1, 0]]], [[[0, 0], [0, 0]], [[0, 0], [0, 0]]]]\n"
)
PLANAR_TOML = (
    b"bounds = [0, 0, 2, 1]\ndiscs = [[0.5, 0.5, 0.1]]\nrects = [[1.0, 0.1, 1.2, 0.3]]\n"
    b"start = [0.1, 0.9]\ngoal = [1.9, 0.1]\ngoal_radius = 0.05\n"
)
SPEC = (
    b'name = "fz"\ntitle = "t"\ntrials = 20\nspacing = 1000\nfirst_offset = 5\n'
    b'max_steps = 100000\nbatch = 5\ncoalesce = "auto"\nsources = ["pi", "random:seed=3"]\n'
    b'[[worlds]]\nname = "a"\nspec = "random:20x20:density=0.2:seed=1"\n'
    b'start = "top-left"\ngoal = [19, 19]\n'
    b'[[worlds]]\nname = "p"\nspec = "discs:n=3:seed=1"\nstart = [0.05, 0.95]\n'
    b"goal_radius = 0.05\n"
    b'[[plans]]\nkind = "rich"\n[quick]\ntrials = 3\nmax_steps = 1000\n'
)
SPEC_PLANS = (
    b'name = "fz2"\nsources = ["e"]\nplans = ["rich", "scale-free:w=2"]\n'
    b'[[worlds]]\nspec = "grid:5x5"\n'
)
MPRIM = (
    b"resolution_m: 0.500000\nnumberofangles: 2\ntotalnumberofprimitives: 3\n"
    b"primID: 0\nstartangle_c: 0\nendpose_c: 1 0 0\nadditionalactioncostmult: 1\n"
    b"intermediateposes: 3\n0.0000 0.0000 0.0000\n0.2500 0.0000 0.0000\n0.5000 0.0000 0.0000\n"
    b"primID: 1\nstartangle_c: 0\nendpose_c: 2 1 1\nadditionalactioncostmult: 2\n"
    b"intermediateposes: 3\n0.0000 0.0000 0.0000\n0.6000 0.1000 0.7000\n1.0000 0.5000 3.1416\n"
    b"primID: 0\nstartangle_c: 1\nendpose_c: -1 0 1\nadditionalactioncostmult: 1\n"
    b"intermediateposes: 2\n0.0000 0.0000 3.1416\n-0.5000 0.0000 3.1416\n"
)
AUTOMATON_JSON = json.dumps(
    {"table": [[1, 0], [2, 0], [2, 1]], "names": ["a", "b", "c"], "start": 0, "goal": [2],
     "name": "chain"}
).encode()  # fmt: skip
AUTOMATON_TOML = (
    b'table = [[1, 0], [2, 0], [2, 1]]\nnames = ["a", "b", "c"]\nstart = "a"\ngoal = 2\n'
)
DIGITS = b"3.14159265358979323846\n26433 83279 50288\n"
DIGITS_HEX = b"\xef\xbb\xbf243F6A8885A308D3\n13198a2e03707344\n"


def _image_seeds() -> list[bytes]:
    out = []
    gray = np.array([[0, 127, 128, 255], [255, 0, 255, 0]], dtype=np.uint8)
    images = [
        (Image.fromarray(gray, "L"), "PNG"),
        (Image.fromarray(gray, "L").convert("1"), "PNG"),
        (Image.fromarray(np.stack([gray] * 3, axis=-1), "RGB"), "PNG"),
        (Image.fromarray(np.stack([gray] * 4, axis=-1), "RGBA"), "PNG"),
        (Image.fromarray(np.stack([gray, gray], axis=-1), "LA"), "PNG"),
        (Image.fromarray(gray, "L").convert("P"), "GIF"),
        (Image.fromarray(gray, "L").convert("RGB"), "BMP"),
        (Image.frombytes("I;16", (4, 2), (gray.astype("<u2") * 257).tobytes()), "PNG"),
        (Image.fromarray(gray.astype(np.float32) / 255, "F"), "TIFF"),
    ]
    for img, fmt in images:
        buf = io.BytesIO()
        img.save(buf, fmt)
        out.append(buf.getvalue())
    plte = chunk(b"PLTE", b"\x00\x00\x00\xff\xff\xff")
    pixels = b"".join(b"\x00" + b"\x00\x01\x00\x01" for _ in range(2))
    out.append(png(4, 2, color=3, before_idat=plte + chunk(b"tRNS", b"\x00"), pixels=pixels))
    out.append(png(8, 8, before_idat=chunk(b"tEXt", b"k\x00v")))
    return out


def _map_seeds() -> list[bytes]:
    seeds = [MAP, MAP.replace(b"\n", b"\r\n")]
    shared = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "maps" / "movingai"
    for name in ("empty-8-8.map", "maze-32-32-2.map", "room-32-32-4.map"):
        if (shared / name).is_file():
            seeds.append((shared / name).read_bytes())
    return seeds


def _digit_parse(path: Path) -> None:
    from uniplan.digits.filesource import FileSource

    src = FileSource(path)
    if len(src):
        digits = src.digits(0, min(len(src), 40), 36)
        assert digits.size == min(len(src), 40) and int(digits.max()) < 36


def _spec_worlds_small(data: bytes) -> bool:
    """A study spec whose generated grid worlds have at most 10^6 cells: the spec check
    builds a world to read its coordinates, and bigger ones are valid but slow to build
    (2065535 x 20 cells took 7 s), like a .3dmap of many voxels."""
    import re

    for w, h in re.findall(rb"(?:random|grid|maze):(\d{1,12})x(\d{1,12})", data):
        if int(w) * int(h) > 10**6:
            return False
    return True


def _spec_parse(path: Path) -> None:
    from uniplan.study import load_spec

    spec = load_spec(path)
    assert spec.conditions and spec.trials >= 1 and spec.spec_hash


def _mprim_parse(path: Path) -> None:
    """A primitive set, and its lattice on a small map (the table bounds every sweep)."""
    from uniplan.worlds.grid import GridWorld
    from uniplan.worlds.lattice import LatticeWorld
    from uniplan.worlds.mprim import read_mprim

    prims = read_mprim(path)
    assert len(prims) >= 1 and all(0 <= p.start_angle < prims.n_angles for p in prims)
    free = np.ones((5, 6), dtype=bool)
    free[2, 2:4] = False
    check_world(LatticeWorld(GridWorld(free), prims))


def _world_parse(path: Path) -> None:
    from uniplan.loading import load_world

    check_world(load_world(path))


def _scen_parse(path: Path) -> None:
    from uniplan.bridges.movingai_files import read_scen

    for row in read_scen(path):
        assert len(row.start) == len(row.goal) in (2, 3)


def _voxels_small(data: bytes) -> bool:
    """A .3dmap input declaring at most 10^5 voxels (bigger ones are valid but slow)."""
    first = data.split(b"\n", 1)[0].split()
    try:
        return int(np.prod([int(v) for v in first[1:4]], dtype=object)) <= 10**5
    except (ValueError, TypeError, UnicodeDecodeError):
        return True


def _image_small(data: bytes) -> bool:
    """An image declaring at most 10^5 pixels (bigger ones are valid but slow to decode)."""
    try:
        with Image.open(io.BytesIO(data)) as img:
            return img.size[0] * img.size[1] <= 10**5
    except Image.DecompressionBombError:  # declares more than Pillow's 179 M pixels
        return False
    except Exception:  # undecodable headers are fuzz inputs like any other
        return True


@dataclass(frozen=True)
class Family:
    """A parser family: its seed corpus, its file suffixes and its parse function."""

    seeds: Callable[[], list[bytes]]
    suffixes: tuple[str, ...]
    parse: Callable[[Path], None]
    keep: Callable[[bytes], bool] = field(default=lambda data: True)
    tolerated: tuple[type[BaseException], ...] = ()
    paired: bool = False  # seed j is a file of suffix j (else every suffix takes every seed)

    def groups(self) -> list[tuple[tuple[str, ...], list[bytes]]]:
        """(suffixes, seeds) groups: mutants of a group's seeds are written with its suffixes."""
        seeds = self.seeds()
        if not self.paired:
            return [(self.suffixes, seeds)]
        return [((suffix,), [seed]) for suffix, seed in zip(self.suffixes, seeds, strict=True)]


_FAMILIES: dict[str, Family] = {
    "movingai-map": Family(_map_seeds, (".map",), _world_parse),
    "scen": Family(lambda: [SCEN, SCEN3], (".scen", ".3dscen"), _scen_parse, paired=True),
    "3dmap": Family(lambda: [VOXELS], (".3dmap",), _world_parse, keep=_voxels_small),
    "text-map": Family(lambda: [TEXT, TEXT.replace(b"\n", b"\r\n")], (".txt",), _world_parse),
    "image": Family(
        _image_seeds, (".png", ".gif", ".bmp", ".tif"), _world_parse, keep=_image_small
    ),
    "planar": Family(
        lambda: [PLANAR_JSON, PLANAR_TOML], (".json", ".toml"), _world_parse, paired=True
    ),
    "continuous-dd": Family(
        lambda: [SPATIAL_JSON, SPATIAL_TOML], (".json", ".toml"), _world_parse, paired=True
    ),
    "study-spec": Family(
        lambda: [SPEC, SPEC_PLANS], (".toml",), _spec_parse, keep=_spec_worlds_small
    ),
    "digit-file": Family(lambda: [DIGITS, DIGITS_HEX], (".txt",), _digit_parse),
    "mprim": Family(lambda: [MPRIM], (".mprim",), _mprim_parse),
    "automaton": Family(
        lambda: [AUTOMATON_JSON, AUTOMATON_TOML], (".json", ".toml"), _world_parse, paired=True
    ),
}


def _run_family(name: str, n: int, seed: int, tmp_path: Path) -> dict[str, int]:
    import shutil
    import warnings

    family = _FAMILIES[name]
    counts = {"ok": 0, "error": 0, "skipped": 0, "tolerated": 0}
    folder = Path(scratch_dir(tmp_path))
    groups = family.groups()
    try:
        with alarms(), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # Pillow's warnings on damaged files
            for g, (suffixes, seeds) in enumerate(groups):
                share = n // len(groups) + (g < n % len(groups))
                paths = [folder / f"fuzz-{name}-{g}{suffix}" for suffix in suffixes]
                _run_group(family, name, paths, mutants(seeds, share, seed * 7919 + g), counts)
    finally:
        if folder != tmp_path:
            shutil.rmtree(folder, ignore_errors=True)
    return counts


def _run_group(family: Family, name: str, paths: list[Path], inputs, counts: dict) -> None:
    import os

    fds = [os.open(p, os.O_RDWR | os.O_CREAT, 0o600) for p in paths]
    try:
        for i, data in enumerate(inputs):
            if not family.keep(data):
                counts["skipped"] += 1
                continue
            k = i % len(paths)
            os.ftruncate(fds[k], 0)
            os.pwrite(fds[k], data, 0)
            where = f"{name} ({paths[k].suffix})"
            try:
                counts[check_input(lambda _, p=paths[k]: family.parse(p), data, where)] += 1
            except AssertionError as exc:
                if not (family.tolerated and isinstance(exc.__cause__, family.tolerated)):
                    raise
                counts["tolerated"] += 1
    finally:
        for fd in fds:
            os.close(fd)


def test_seeds_are_valid(tmp_path):
    """Every seed of every family parses (so mutants start from real inputs)."""
    for name, family in _FAMILIES.items():
        for g, (suffixes, seeds) in enumerate(family.groups()):
            for k, data in enumerate(seeds):
                path = tmp_path / f"seed-{name}-{g}-{k}{suffixes[0]}"
                path.write_bytes(data)
                family.parse(path)


@pytest.mark.parametrize("name", sorted(_FAMILIES))
def test_fuzz_fast(name, tmp_path):
    counts = _run_family(name, FAST, seed=1, tmp_path=tmp_path)
    assert counts["ok"] + counts["error"] + counts["skipped"] + counts["tolerated"] == FAST
    assert counts["error"] > 0  # the mutations do reach the error paths


SLOW_PARTS = 2  # the slow inputs of a family in this many tests, so xdist spreads them


@pytest.mark.slow
@pytest.mark.parametrize("part", range(SLOW_PARTS))
@pytest.mark.parametrize("name", sorted(_FAMILIES))
def test_fuzz_slow(name, part, tmp_path):
    n = (TOTAL - FAST) // SLOW_PARTS + (part < (TOTAL - FAST) % SLOW_PARTS)
    counts = _run_family(name, n, seed=2 + part, tmp_path=tmp_path)
    assert sum(counts.values()) == n


def test_budget_reaches_the_target():
    parts = [
        (TOTAL - FAST) // SLOW_PARTS + (p < (TOTAL - FAST) % SLOW_PARTS) for p in range(SLOW_PARTS)
    ]
    assert FAST + sum(parts) == TOTAL >= 10**5
