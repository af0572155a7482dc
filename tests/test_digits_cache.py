"""The on-disk cache: growth, atomic writes, concurrent fills, damage detection."""

from __future__ import annotations

import os
import subprocess
import sys
import threading

import numpy as np
import pytest

from naive_digits import mpmath_digits
from uniplan.digits import ConstantSource, DigitCache, get_source, progress
from uniplan.digits import cache as cache_module
from uniplan.digits.cache import BLOCK_SIZE, KIND_BITS, CacheFile, write_cache_file
from uniplan.errors import CacheError


def fresh(tmp_path, name="pi"):
    """A source with its own cache object (no process-wide memo of opened files)."""
    return ConstantSource(name, cache=DigitCache(tmp_path))


def test_cold_fill_then_warm_read(tmp_path):
    src = fresh(tmp_path)
    assert src.digit_string(0, 17, 4) == "30210033312222020"
    path = tmp_path / "pi-bits.udc"
    assert path.exists()
    again = fresh(tmp_path)  # a second process would see the same file
    assert again.digit_string(1000, 50, 4) == mpmath_digits("pi", 1000, 50, 4)
    assert not list(tmp_path.glob("*.tmp"))


def test_extends_geometrically_and_keeps_digits(tmp_path):
    src = fresh(tmp_path, "e")
    before = src.digits(0, 1000, 4)
    size0 = CacheFile.open(tmp_path / "e-bits.udc").size
    far = 4 * size0 + 10  # beyond the cache: bits 2 * far, bytes far / 4
    assert src.digit_string(far, 30, 4) == mpmath_digits("e", far, 30, 4)
    size1 = CacheFile.open(tmp_path / "e-bits.udc").size
    assert size1 >= 2 * size0
    np.testing.assert_array_equal(fresh(tmp_path, "e").digits(0, 1000, 4), before)


def test_radix_cache_for_base_ten(tmp_path):
    src = fresh(tmp_path, "sqrt2")
    assert src.digit_string(300_000, 25, 10) == mpmath_digits("sqrt2", 300_000, 25, 10)
    assert (tmp_path / "sqrt2-base10.udc").exists()
    info = {e.file: e for e in DigitCache(tmp_path).entries()}
    assert info["sqrt2-base10.udc"].fraction_digits >= 300_024
    assert info["sqrt2-base10.udc"].status == "ok" and info["sqrt2-base10.udc"].source == "sqrt2"


def _damage(path, how):
    data = bytearray(path.read_bytes())
    if how == "truncate":
        data = data[: len(data) - 1000]
    elif how == "payload":
        data[-5000] ^= 0x10
    elif how == "header":
        data[40] ^= 0x01
    elif how == "table":
        data[70] ^= 0x80
    path.write_bytes(bytes(data))


@pytest.mark.parametrize("how", ["truncate", "payload", "header", "table"])
def test_damage_is_detected_and_rebuilt(tmp_path, how):
    src = fresh(tmp_path)
    src.digits(0, 10, 4)
    path = tmp_path / "pi-bits.udc"
    size = CacheFile.open(path).size
    _damage(path, how)
    warnings = []
    with progress.listen(
        lambda phase, msg, s: warnings.append(msg) if phase == "warning" else None
    ):
        far = 4 * size - 2000  # base-4 digits near the end of the payload
        got = fresh(tmp_path).digit_string(far, 40, 4)
    assert got == mpmath_digits("pi", far, 40, 4)
    assert warnings and "rebuilding" in warnings[0]
    assert CacheFile.open(path).verify_all()


def test_damage_after_open_is_caught_on_read(tmp_path, monkeypatch):
    """A block is verified before its digits are first used, even in a file already open.

    (A block already verified in this process is trusted afterwards: the cache itself
    never rewrites a file in place, it replaces it.)
    """
    monkeypatch.setattr(cache_module, "BLOCK_SIZE", 4096)  # many small blocks
    src = fresh(tmp_path)
    src.digits(0, 10, 4)  # verifies block 0 only
    path = tmp_path / "pi-bits.udc"
    assert CacheFile.open(path).verified.size > 8
    data = bytearray(path.read_bytes())
    middle = len(data) - CacheFile.open(path).size + 5 * 4096 + 100  # inside block 5
    data[middle] ^= 0x04
    with open(path, "r+b") as f:  # in place: the open memmap sees the change
        f.write(bytes(data))
    position = 4 * (5 * 4096 + 100)  # base-4 digits of that byte
    assert src.digit_string(position, 40, 4) == mpmath_digits("pi", position, 40, 4)


def test_cache_info_flags_damage(tmp_path):
    fresh(tmp_path, "ln2").digits(0, 10, 2)
    _damage(tmp_path / "ln2-bits.udc", "payload")
    (entry,) = DigitCache(tmp_path).entries()
    assert entry.status == "damaged"


def test_atomic_replace_never_exposes_partial_file(tmp_path):
    path = tmp_path / "x-bits.udc"
    payloads = [np.full(3 * BLOCK_SIZE + n, n, dtype=np.uint8) for n in range(1, 5)]
    write_cache_file(path, "x", KIND_BITS, 2, payloads[0])
    stop, seen, bad = threading.Event(), [], []

    def reader():
        while not stop.is_set():
            cached = CacheFile.open(path)
            (bad if not cached.verify_all() else seen).append(cached.size)

    def writer(i):
        for _ in range(5):
            write_cache_file(path, "x", KIND_BITS, 2, payloads[i])

    threads = [threading.Thread(target=reader)]
    threads += [threading.Thread(target=writer, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads[1:]:
        t.join()
    stop.set()
    threads[0].join()
    assert not bad and seen
    assert not list(tmp_path.glob("*.tmp"))


_FILL = """
import sys
from uniplan.digits import ConstantSource, DigitCache
src = ConstantSource("pi", cache=DigitCache(sys.argv[1]))
print(src.digit_string(int(sys.argv[2]), 40, 4))
"""


def test_two_processes_fill_at_once(tmp_path):
    offset = 600_000  # 1.2e6 bits: both processes start on an empty cache
    env = dict(os.environ, UNIPLAN_THREADS="1")
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", _FILL, str(tmp_path), str(offset)],
            stdout=subprocess.PIPE,
            text=True,
            env=env,
        )
        for _ in range(2)
    ]
    outs = [p.communicate(timeout=300)[0].strip() for p in procs]
    assert all(p.returncode == 0 for p in procs)
    assert outs[0] == outs[1] == mpmath_digits("pi", offset, 40, 4)
    assert CacheFile.open(tmp_path / "pi-bits.udc").verify_all()
    assert not list(tmp_path.glob("*.tmp"))


def test_failed_write_leaves_old_file_and_no_temp(tmp_path, monkeypatch):
    src = fresh(tmp_path, "golden")
    src.digits(0, 10, 4)
    path = tmp_path / "golden-bits.udc"
    old = path.read_bytes()

    def broken_fsync(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", broken_fsync)
    with pytest.raises(CacheError, match="cannot write"):
        fresh(tmp_path, "golden").digits(10**7, 10, 4)
    assert path.read_bytes() == old
    assert not list(tmp_path.glob("*.tmp"))


def test_clear(tmp_path):
    fresh(tmp_path, "e").digits(0, 10, 10)
    cache = DigitCache(tmp_path)
    assert {e.file for e in cache.entries()} == {"e-bits.udc", "e-base10.udc"}
    removed, freed = cache.clear()
    assert removed >= 2 and freed > 0
    assert cache.entries() == []


def test_cache_dir_keyword_and_environment(tmp_path, monkeypatch):
    get_source("sqrt2", cache_dir=tmp_path / "a").digits(0, 5)
    assert (tmp_path / "a" / "sqrt2-bits.udc").exists()
    monkeypatch.setenv("UNIPLAN_CACHE_DIR", str(tmp_path / "b"))
    get_source("sqrt2").digits(0, 5)
    assert (tmp_path / "b" / "sqrt2-bits.udc").exists()


def test_unusable_cache_folder_is_a_clear_error(tmp_path):
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("x")
    with pytest.raises(CacheError, match=r"cannot (read cache file|use this digit cache folder)"):
        get_source("pi", cache_dir=blocker).digits(0, 5)
