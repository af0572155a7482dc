"""The on-disk digit cache: checksummed, memory-mapped, atomically written files.

One file per expansion: ``<name>-bits.udc`` holds the fractional bits of a constant
(packed, most significant first) and ``<name>-base<b>.udc`` its fractional digits in a
base b that is not a power of two (one byte per digit). A file is

    header | table of SHA-256 digests, one per 1 MiB block of payload | header digest | payload

The header digest covers the header and the table, so a damaged header or table, and a
truncated or extended file, are caught when the file is opened; payload blocks are
verified lazily, the first time a read touches them in this process (reading 10^6
digits verifies at most two blocks, about 1 ms). A damaged file is rebuilt, never read
as digits. Files are written to a temporary file in the same folder and moved into
place with ``os.replace``, under an advisory lock so that two processes do not compute
the same expansion twice; readers never see a half-written file.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import struct
import tempfile
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from uniplan.digits import progress
from uniplan.errors import CacheError

__all__ = [
    "CacheEntry",
    "CacheFile",
    "DamagedCacheFile",
    "DigitCache",
    "default_cache_dir",
    "get_cache",
    "write_cache_file",
]

MAGIC = b"UNIPLDC\x00"
VERSION = 1
KIND_BITS, KIND_RADIX = 1, 2
BLOCK_SIZE = 1 << 20
SUFFIX = ".udc"
# magic, version, kind, base, payload bytes, block size, name
_HEADER = struct.Struct("<8sIII4xQQ24s")
_DIGEST = 32
_ANNOUNCE_BYTES = 1 << 24  # smaller writes take milliseconds: not worth a progress line


class DamagedCacheFile(Exception):
    """A cache file failed a size or checksum test (internal; triggers a rebuild)."""


def default_cache_dir() -> Path:
    """``$UNIPLAN_CACHE_DIR`` if set, else the user cache directory (platformdirs)."""
    env = os.environ.get("UNIPLAN_CACHE_DIR", "").strip()
    if env:
        return Path(env).expanduser()
    import platformdirs

    return Path(platformdirs.user_cache_dir("uniplan", appauthor=False)) / "digits"


def _sha(data: object) -> bytes:
    return hashlib.sha256(memoryview(data)).digest()  # type: ignore[arg-type]


def _block_digests(payload: np.ndarray) -> bytes:
    view = memoryview(payload)
    return b"".join(_sha(view[i : i + BLOCK_SIZE]) for i in range(0, len(view), BLOCK_SIZE))


def write_cache_file(path: Path, name: str, kind: int, base: int, payload: np.ndarray) -> None:
    """Write a cache file atomically: temporary file in the same folder, fsync, replace."""
    payload = np.ascontiguousarray(payload, dtype=np.uint8)
    header = _HEADER.pack(MAGIC, VERSION, kind, base, payload.size, BLOCK_SIZE, name.encode())
    table = _block_digests(payload)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as out:
            out.write(header + table + _sha(header + table))
            out.write(memoryview(payload))
            out.flush()
            os.fsync(out.fileno())
        os.chmod(tmp, 0o644)  # mkstemp makes 0600; the cache holds nothing private
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


@dataclass
class CacheFile:
    """An opened, memory-mapped cache file whose blocks are verified on first read."""

    path: Path
    name: str
    kind: int
    base: int
    payload: np.ndarray  # read-only memmap of uint8
    digests: bytes
    verified: np.ndarray  # bool per block
    offset: int = 0  # of the payload in the file
    fd: int | None = None  # a descriptor of the same file, for verification reads

    def __del__(self, _close=os.close) -> None:
        # ``_close`` is bound at definition: at interpreter exit the module globals
        # (os, contextlib) may already be None when this runs
        if self.fd is not None:
            try:
                _close(self.fd)
            except OSError:
                pass
            self.fd = None

    @property
    def size(self) -> int:
        """Payload length in bytes (bits / 8 for a bits file, digits for a radix file)."""
        return int(self.payload.size)

    @classmethod
    def open(cls, path: Path) -> CacheFile | None:
        """Open and check the header; None if absent, DamagedCacheFile if bad.

        Header, table and payload are read through one file descriptor, so a
        concurrent ``os.replace`` of the path cannot pair one file's header with
        another file's payload.
        """
        try:
            with open(path, "rb") as f:
                return cls._from_handle(path, f)
        except FileNotFoundError:
            return None
        except OSError as exc:
            raise CacheError(f"{path}: cannot read cache file: {exc}") from None

    @classmethod
    def _from_handle(cls, path: Path, f) -> CacheFile:
        head = f.read(_HEADER.size)
        if len(head) < _HEADER.size:
            raise DamagedCacheFile(f"{path}: truncated header")
        magic, version, kind, base, nbytes, block, raw_name = _HEADER.unpack(head)
        if magic != MAGIC or version != VERSION or block != BLOCK_SIZE:
            raise DamagedCacheFile(f"{path}: not a version-{VERSION} uniplan cache file")
        n_blocks = -(-nbytes // BLOCK_SIZE)
        table = f.read(n_blocks * _DIGEST)
        check = f.read(_DIGEST)
        offset = _HEADER.size + n_blocks * _DIGEST + _DIGEST
        file_size = os.fstat(f.fileno()).st_size
        if check != _sha(head + table) or file_size != offset + nbytes or nbytes == 0:
            raise DamagedCacheFile(f"{path}: damaged or truncated (size or header checksum)")
        payload = np.memmap(f, dtype=np.uint8, mode="r", offset=offset, shape=(nbytes,))
        name = raw_name.rstrip(b"\0").decode("ascii", "replace")
        verified = np.zeros(n_blocks, dtype=bool)
        fd = os.dup(f.fileno()) if hasattr(os, "pread") else None
        return cls(path, name, kind, base, payload, table, verified, offset, fd)

    def read(self, start: int, stop: int) -> np.ndarray:
        """Payload bytes [start, stop) as a read-only view, after checking their blocks."""
        first, last = start // BLOCK_SIZE, (stop - 1) // BLOCK_SIZE
        if stop > start and not self.verified[first : last + 1].all():
            for block in range(first, last + 1):
                self._verify(block)
        return self.payload[start:stop]

    def _verify(self, block: int) -> None:
        if self.verified[block]:
            return
        start = block * BLOCK_SIZE
        length = min(BLOCK_SIZE, self.size - start)
        if self.fd is not None:  # pread: far cheaper than first-touch faults of the map
            chunk = os.pread(self.fd, length, self.offset + start)
        else:
            chunk = self.payload[start : start + length]
        if _sha(chunk) != self.digests[block * _DIGEST : (block + 1) * _DIGEST]:
            raise DamagedCacheFile(f"{self.path}: checksum mismatch in block {block}")
        self.verified[block] = True

    def verify_all(self) -> bool:
        """Check every block; True if the whole payload is intact."""
        try:
            for block in range(self.verified.size):
                self._verify(block)
        except DamagedCacheFile:
            return False
        return True


@contextlib.contextmanager
def _file_lock(path: Path) -> Iterator[None]:
    """Exclusive advisory lock on ``<path>.lock`` (no-op where fcntl is missing)."""
    try:
        import fcntl
    except ImportError:  # Windows: atomic replace still keeps readers safe
        yield
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle = open(path.with_name(path.name + ".lock"), "a+b")
    except OSError as exc:
        raise CacheError(f"{path.parent}: cannot use this digit cache folder: {exc}") from None
    with handle:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle.fileno(), fcntl.LOCK_UN)


# builder(n) -> payload of exactly n bytes
Builder = Callable[[int], np.ndarray]


@dataclass(frozen=True)
class CacheEntry:
    """One file of the cache, as listed by ``uniplan cache info``."""

    file: str
    source: str
    base: int
    fraction_digits: int
    bytes: int
    status: str

    def to_json(self) -> dict:
        """Plain-dict form for JSON output."""
        return dict(self.__dict__)


class DigitCache:
    """The cache folder: ensures files are long enough, reads them, repairs damage.

    Parameters
    ----------
    root : path-like
        Folder of the cache files (created on first write).
    """

    def __init__(self, root: str | os.PathLike[str]) -> None:
        self.root = Path(root)
        self._files: dict[str, CacheFile] = {}
        self._lock = threading.RLock()

    def path_for(self, name: str, base: int) -> Path:
        """File of constant ``name``: its bits (base 2) or its digits in ``base``."""
        stem = f"{name}-bits" if base == 2 else f"{name}-base{base}"
        return self.root / (stem + SUFFIX)

    def read(
        self,
        name: str,
        base: int,
        start: int,
        stop: int,
        builder: Builder,
        limits: tuple[int, int],
        grow: bool = True,
    ) -> np.ndarray:
        """Payload bytes [start, stop) of the file (name, base), building it if needed.

        The file is (re)built with ``builder(n)`` when absent, too short or damaged.
        ``limits = (minimum, maximum)`` bound n; with ``grow`` a short file is replaced
        by one at least twice as long (geometric growth keeps repeated extension cheap).
        """
        for _ in range(3):
            cached = self._ensure(name, base, stop, builder, limits, grow)
            try:
                return cached.read(start, stop)
            except DamagedCacheFile as exc:
                progress.warn(f"{exc}; rebuilding")
                self._rebuild(cached, builder)
        raise CacheError(f"{self.path_for(name, base)}: still damaged after rebuilding")

    def _ensure(
        self, name: str, base: int, need: int, builder: Builder, limits: tuple, grow: bool
    ) -> CacheFile:
        key = self.path_for(name, base)
        cached = self._files.get(str(key))
        if cached is not None and cached.size >= need:
            return cached
        with self._lock:
            cached = self._load(key, quiet=True)
            if cached is not None and cached.size >= need:
                return cached
            with _file_lock(key):
                cached = self._load(key)  # another process may have filled it meanwhile
                if cached is not None and cached.size >= need:
                    return cached
                minimum, maximum = limits
                grown = 2 * cached.size if cached is not None and grow else 0
                self._write(key, name, base, builder(max(need, min(max(grown, minimum), maximum))))
                cached = self._load(key)
                if cached is None:
                    raise CacheError(f"{key}: file vanished or was damaged right after writing")
                return cached

    def _load(self, path: Path, quiet: bool = False) -> CacheFile | None:
        try:
            cached = CacheFile.open(path)
        except DamagedCacheFile as exc:
            if not quiet:  # the caller will look again under the lock, and warn then
                progress.warn(f"{exc}; rebuilding")
            cached = None
        if cached is None:
            self._files.pop(str(path), None)
        else:
            self._files[str(path)] = cached
        return cached

    def _write(self, path: Path, name: str, base: int, payload: np.ndarray) -> None:
        kind = KIND_BITS if base == 2 else KIND_RADIX
        announce = payload.size >= _ANNOUNCE_BYTES
        step = progress.task(f"writing {path.name} ({payload.size:,} bytes)")
        try:
            with step if announce else contextlib.nullcontext():
                write_cache_file(path, name, kind, base, payload)
        except OSError as exc:
            raise CacheError(f"{path}: cannot write cache file: {exc}") from None

    def _rebuild(self, damaged: CacheFile, builder: Builder) -> None:
        with self._lock, _file_lock(damaged.path):
            self._files.pop(str(damaged.path), None)
            current = self._load(damaged.path)
            if current is not None and current.verify_all():
                return  # someone else already replaced it
            self._write(damaged.path, damaged.name, damaged.base, builder(damaged.size))
            self._load(damaged.path)

    def _check_root(self) -> None:
        """A root that exists as a file would look like an empty cache: refuse it."""
        if self.root.exists() and not self.root.is_dir():
            raise CacheError(f"{self.root}: not a folder, cannot be the digit cache")

    def entries(self) -> list[CacheEntry]:
        """Every cache file in the folder with its source, length, size and status."""
        self._check_root()
        out = []
        for path in sorted(self.root.glob("*" + SUFFIX)):
            try:
                cached = CacheFile.open(path)
            except (DamagedCacheFile, CacheError):
                cached = None
            if cached is None:
                size = path.stat().st_size if path.exists() else 0
                out.append(CacheEntry(path.name, "?", 0, 0, size, "damaged"))
                continue
            digits = cached.size * 8 if cached.kind == KIND_BITS else cached.size
            status = "ok" if cached.verify_all() else "damaged"
            out.append(
                CacheEntry(path.name, cached.name, cached.base, digits, path.stat().st_size, status)
            )
        return out

    def clear(self) -> tuple[int, int]:
        """Remove the cache's files (and stray temporary/lock files); return (files, bytes)."""
        self._check_root()
        removed = freed = 0
        with self._lock:
            self._files.clear()
            for pattern in ("*" + SUFFIX, "*" + SUFFIX + ".*.tmp", "*" + SUFFIX + ".lock"):
                for path in self.root.glob(pattern):
                    with contextlib.suppress(OSError):
                        size = path.stat().st_size
                        path.unlink()
                        removed += 1
                        freed += size
        return removed, freed


_caches: dict[str, DigitCache] = {}


def get_cache(cache_dir: str | os.PathLike[str] | None = None) -> DigitCache:
    """The process-wide :class:`DigitCache` of ``cache_dir`` (default: see above)."""
    root = Path(cache_dir).expanduser() if cache_dir is not None else default_cache_dir()
    key = os.path.abspath(root)
    if key not in _caches:
        _caches[key] = DigitCache(root)
    return _caches[key]
