"""Reading and writing grid maps: text maps, Moving AI ``.map`` files, PNG images.

Every malformed input raises :class:`~uniplan.errors.MapFormatError` with a one-line
message naming the file, the line (1-based) and, where it applies, the column (1-based).
"""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np

from uniplan.checks import is_int, text_int
from uniplan.errors import MapFormatError
from uniplan.worlds.generators import MAX_CELLS
from uniplan.worlds.grid import GridWorld

__all__ = [
    "MAX_IMAGE_PIXELS",
    "MOVINGAI_BLOCKED",
    "MOVINGAI_PASSABLE",
    "PNG_THRESHOLD",
    "TEXT_BLOCKED",
    "TEXT_FREE",
    "image_size",
    "load_movingai",
    "load_png",
    "load_text",
    "save_png",
]

TEXT_FREE = ".SG"
TEXT_BLOCKED = "#@"
MOVINGAI_PASSABLE = ".GS"  # ground, ground, swamp (in .map files S and G are terrain)
MOVINGAI_BLOCKED = "@OTW"  # out of bounds, out of bounds, trees, water
PNG_THRESHOLD = 128
#: Most pixels of an image world: the generators' world-size cap (one cell per pixel).
MAX_IMAGE_PIXELS = MAX_CELLS


def _read(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MapFormatError(f"{path}: no such file") from None
    except UnicodeDecodeError as exc:
        raise MapFormatError(f"{path}: not a text file ({exc.reason})") from None
    except OSError as exc:
        raise MapFormatError(f"{path}: cannot read ({exc.strerror})") from None


def _looks_like_path(text: str) -> bool:
    return "\n" not in text and not set(text) <= set(TEXT_FREE + TEXT_BLOCKED)


def load_text(text_or_path: str | Path, name: str | None = None) -> GridWorld:
    """Parse a text map: ``.`` free, ``#`` or ``@`` blocked, ``S`` start, ``G`` goal.

    Parameters
    ----------
    text_or_path : str or Path
        The map itself (a string with newlines) or the path of a file holding it.
        Blank lines before and after the map are ignored; every other line must have
        the same length. Trailing ``\\r`` (Windows line ends) is dropped.
    name : str, optional
        Name of the world (default: the file name, or ``"text"``).

    Returns
    -------
    GridWorld
        With ``start_cell`` (one ``S`` at most) and ``goal_cells`` (every ``G``) set, or
        None when the map has no such marks.
    """
    if isinstance(text_or_path, Path) or _looks_like_path(str(text_or_path)):
        path = Path(text_or_path)
        text, where = _read(path), str(path)
        name = name or path.name
    else:
        text, where = str(text_or_path), "text map"
        name = name or "text"
    lines = [line.rstrip("\r") for line in text.split("\n")]
    numbered = [(i + 1, line) for i, line in enumerate(lines)]
    while numbered and not numbered[0][1].strip():
        numbered.pop(0)
    while numbered and not numbered[-1][1].strip():
        numbered.pop()
    if not numbered:
        raise MapFormatError(f"{where}: empty map")
    free, marks = _parse_rows(numbered, where, TEXT_FREE, TEXT_BLOCKED)
    starts, goals = marks.get("S", []), marks.get("G", [])
    if len(starts) > 1:
        (x0, y0), (x1, y1) = starts[:2]
        raise MapFormatError(
            f"{where}: expected at most one S mark, got {len(starts)} "
            f"(at ({x0},{y0}) and ({x1},{y1}))"
        )
    if not free.any():
        raise MapFormatError(f"{where}: the map has no free cell")
    return GridWorld(
        free,
        name=name,
        start_cell=starts[0] if starts else None,
        goal_cells=goals or None,
    )


def _parse_rows(
    numbered: list[tuple[int, str]], where: str, passable: str, blocked: str
) -> tuple[np.ndarray, dict[str, list[tuple[int, int]]]]:
    """Rows of characters -> free[row, col] and the cells of the S/G characters."""
    width = len(numbered[0][1])
    first_line = numbered[0][0]
    free = np.zeros((len(numbered), width), dtype=bool)
    marks: dict[str, list[tuple[int, int]]] = {}
    allowed = set(passable) | set(blocked)
    lookup = np.zeros(256, dtype=bool)  # byte -> passable
    lookup[np.frombuffer(passable.encode("ascii"), dtype=np.uint8)] = True
    for row, (lineno, line) in enumerate(numbered):
        if len(line) != width:
            raise MapFormatError(
                f"{where}, line {lineno}: expected {width} columns "
                f"(as on line {first_line}), got {len(line)}"
            )
        bad = set(line) - allowed
        if bad:
            col = min(line.index(ch) for ch in bad)
            raise MapFormatError(
                f"{where}, line {lineno}, column {col + 1}: unknown character "
                f"{line[col]!r} (expected one of {' '.join(sorted(allowed))})"
            )
        free[row] = lookup[np.frombuffer(line.encode("ascii"), dtype=np.uint8)]
        for mark in "SG":
            if mark in line:
                marks.setdefault(mark, []).extend(
                    (col, row) for col, ch in enumerate(line) if ch == mark
                )
    return free, marks


def _header_value(lines: list[str], index: int, key: str, where: str) -> str:
    if index >= len(lines):
        raise MapFormatError(f"{where}, line {index + 1}: expected '{key} ...', got end of file")
    parts = lines[index].split()
    if not parts or parts[0].lower() != key:
        raise MapFormatError(
            f"{where}, line {index + 1}: expected '{key} ...', got {lines[index]!r}"
        )
    if key == "map":
        return ""
    if len(parts) != 2:
        raise MapFormatError(
            f"{where}, line {index + 1}: expected '{key} <value>', got {lines[index]!r}"
        )
    return parts[1]


def _header_int(lines: list[str], index: int, key: str, where: str) -> int:
    value = _header_value(lines, index, key, where)
    try:
        number = text_int(value)
    except ValueError:
        raise MapFormatError(
            f"{where}, line {index + 1}: expected an integer {key}, got {value!r}"
        ) from None
    if number <= 0:
        raise MapFormatError(f"{where}, line {index + 1}: expected a positive {key}, got {number}")
    return number


def load_movingai(path: str | Path) -> GridWorld:
    """Read a Moving AI benchmark map (Sturtevant 2012).

    Format: the four header lines ``type octile``, ``height H``, ``width W``, ``map``,
    then H rows of W characters. Passable: ``.`` and ``G`` (ground), ``S`` (swamp).
    Blocked: ``@`` and ``O`` (out of bounds), ``T`` (trees), ``W`` (water). ``S`` and
    ``G`` are terrain here, not start/goal marks, so the world carries no marks.
    """
    path = Path(path)
    where = str(path)
    lines = [line.rstrip("\r") for line in _read(path).split("\n")]
    while lines and not lines[-1].strip():
        lines.pop()
    _header_value(lines, 0, "type", where)
    height = _header_int(lines, 1, "height", where)
    width = _header_int(lines, 2, "width", where)
    _header_value(lines, 3, "map", where)
    body = lines[4:]
    if len(body) != height:
        raise MapFormatError(
            f"{where}: expected {height} map rows (height {height}), got {len(body)}"
        )
    numbered = [(5 + i, line) for i, line in enumerate(body)]
    if len(numbered[0][1]) != width:
        raise MapFormatError(
            f"{where}, line 5: expected {width} columns (width {width}), got {len(numbered[0][1])}"
        )
    free, _ = _parse_rows(numbered, where, MOVINGAI_PASSABLE, MOVINGAI_BLOCKED)
    if not free.any():
        raise MapFormatError(f"{where}: the map has no passable cell")
    return GridWorld(free, name=path.name)


def refuse_scenario_file(path: str | Path) -> GridWorld:
    """A Moving AI ``.scen``/``.3dscen`` file is many problems, not a world: say how to run one."""
    raise MapFormatError(
        f"{path}: a Moving AI scenario file, not a map: run one of its scenarios with "
        "--scenario K (0-based; in Python uniplan.bridges.scenario_problem(path, K)), or "
        "all of them with 'uniplan bench movingai FOLDER'"
    )


def load_png(path: str | Path, threshold: int = PNG_THRESHOLD) -> GridWorld:
    """Read an image as a grid: one pixel per cell, dark pixels are blocked.

    The rule for every Pillow image mode (docs/worlds.md, "Images"): a pixel is free
    when its lightness is at least ``threshold`` (default 128) on the 8-bit scale.

    * ``1``: black blocked, white free (any threshold);
    * ``L``: the gray value itself;
    * ``RGB`` and other colour modes: ITU-R 601-2 luminance
      L = 0.299 R + 0.587 G + 0.114 B (Pillow's conversion to ``L``);
    * ``LA``, ``RGBA``, ``PA`` and ``P``/``L``/``RGB`` with a transparency entry:
      composited on white first (a transparent pixel is free);
    * ``I;16`` (16-bit gray, any byte order) and ``I`` (32-bit integer, as 16-bit PNGs
      and TIFFs open): the value v on the 16-bit scale, free when v >= 257 * threshold;
      a pixel equal to the transparency value is free;
    * ``F`` (32-bit float): the value on the scale 0.0 to 1.0, free when
      v >= threshold / 255; NaN is blocked.
    """
    path = Path(path)
    if not 0 < threshold <= 255:
        raise MapFormatError(f"{path}: threshold expected in 1..255, got {threshold}")
    free = _read_image(path, threshold)
    if not free.any():
        raise MapFormatError(f"{path}: the image has no light (free) pixel")
    return GridWorld(free, name=path.name)


def _read_image(path: Path, threshold: int) -> np.ndarray:
    """free[row, col] of the image at ``path`` (see :func:`load_png` for the rule)."""
    try:
        with _open_image(path) as img:
            img.load()
            return _free_pixels(img, threshold)
    except MapFormatError:
        raise
    except FileNotFoundError:
        raise MapFormatError(f"{path}: no such file") from None
    except MemoryError:
        raise
    except Exception as exc:
        # Pillow's decoders raise OSError, SyntaxError, ValueError, struct.error,
        # zlib.error, EOFError, ... on damaged files: all mean "not a readable image"
        text = " ".join(str(exc).split()) or type(exc).__name__
        raise MapFormatError(f"{path}: not a readable image ({text})") from None


def image_size(path: str | Path) -> tuple[int, int]:
    """(width, height) an image file declares, checked against :data:`MAX_IMAGE_PIXELS`.

    Reads the header only (no pixels), so a study spec can be validated cheaply.
    """
    path = Path(path)
    try:
        with _open_image(path) as img:
            return img.size
    except MapFormatError:
        raise
    except FileNotFoundError:
        raise MapFormatError(f"{path}: no such file") from None
    except Exception as exc:
        text = " ".join(str(exc).split()) or type(exc).__name__
        raise MapFormatError(f"{path}: not a readable image ({text})") from None


_PIL_LIMIT_LOCK = threading.Lock()


def _open_image(path: Path):
    """Image.open with the size the header declares checked before any pixel is read.

    Pillow's own decompression-bomb limit (about 179 M pixels, an error) is replaced,
    for this call only, by uniplan's world-size cap :data:`MAX_IMAGE_PIXELS`.
    """
    import warnings

    from PIL import Image

    with _PIL_LIMIT_LOCK, warnings.catch_warnings():
        warnings.simplefilter("ignore", Image.DecompressionBombWarning)
        saved = Image.MAX_IMAGE_PIXELS
        Image.MAX_IMAGE_PIXELS = MAX_IMAGE_PIXELS
        try:
            img = Image.open(path)
        except Image.DecompressionBombError:
            raise MapFormatError(
                f"{path}: the image declares more than {2 * MAX_IMAGE_PIXELS:,} pixels, "
                f"more than the world-size limit of {MAX_IMAGE_PIXELS:,} cells"
            ) from None
        finally:
            Image.MAX_IMAGE_PIXELS = saved
    width, height = img.size
    if width * height > MAX_IMAGE_PIXELS:
        img.close()
        raise MapFormatError(
            f"{path}: the image declares {width}x{height} = {width * height:,} pixels, "
            f"more than the world-size limit of {MAX_IMAGE_PIXELS:,} cells"
        )
    return img


def _free_pixels(img, threshold: int) -> np.ndarray:
    from PIL import Image

    mode = img.mode
    if mode == "1":
        return np.asarray(img, dtype=bool).copy()
    if mode.startswith("I;16") or mode == "I":
        values = np.asarray(img).astype(np.int64)
        free = values >= 257 * threshold
        transparent = img.info.get("transparency")
        if is_int(transparent):
            free |= values == transparent
        return free
    if mode == "F":
        values = np.asarray(img, dtype=np.float64)
        return values >= threshold / 255.0  # NaN compares False: blocked
    if mode in ("RGBA", "LA", "PA", "La", "RGBa") or "transparency" in img.info:
        rgba = img.convert("RGBA")
        white = Image.new("RGBA", rgba.size, (255, 255, 255, 255))
        img = Image.alpha_composite(white, rgba)
    return np.asarray(img.convert("L"), dtype=np.uint8) >= threshold


def save_png(world: GridWorld, path: str | Path, scale: int = 1) -> Path:
    """Write a 2-D world as a black (blocked) / white (free) PNG, ``scale`` pixels per cell."""
    from PIL import Image

    if world.ndim != 2:
        raise MapFormatError(f"{path}: only 2-D worlds can be written as PNG, got {world.ndim}-D")
    if scale < 1:
        raise MapFormatError(f"{path}: scale expected >= 1, got {scale}")
    pixels = np.where(world.free, 255, 0).astype(np.uint8)
    if scale > 1:
        pixels = np.kron(pixels, np.ones((scale, scale), dtype=np.uint8))
    path = Path(path)
    Image.fromarray(pixels).save(path)
    return path
