"""Long exact digit computations in a child process, so that Ctrl-C stops them at once.

FLINT (the bits of pi, e, ln 2, square roots) and GMP (radix conversion) compute in C
while holding the GIL: in the calling process a SIGINT waits until the call returns,
minutes for 10^8 digits. Here a large computation runs in a fresh ("spawn") child
process; the parent waits on a pipe in short slices, so a KeyboardInterrupt arrives
within a fraction of a second, and then the child is terminated. Nothing reaches the
digit cache until the complete result is back (the cache writes atomically after the
builder returns), so an interrupted computation leaves the cache as it was. The
result is the same function's result, byte for byte (tested). Small computations, and
a platform where no child can be started, run in the calling process.
"""

from __future__ import annotations

import os
from typing import Any

__all__ = ["CHILD_MIN_BYTES", "fraction_bytes_interruptible", "radix_interruptible"]

#: Results of at least this many bytes (about 0.3 s of FLINT work) use a child process.
CHILD_MIN_BYTES = 1 << 18
_POLL_SECONDS = 0.1


def _work(conn: Any, kind: str, args: tuple) -> None:
    """Child side: compute, send the bytes (or b"" for "not settled"), exit."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides; no child traceback
    try:
        if kind == "bits":
            from uniplan.digits.constants import fraction_bytes

            data = fraction_bytes(*args)
        else:
            from uniplan.digits.radix import fraction_to_radix

            bits, nbits, base, ndigits = args
            out = fraction_to_radix(int.from_bytes(bits, "big"), nbits, base, ndigits)
            data = b"" if out is None else out.tobytes()
    except BaseException as exc:
        conn.send_bytes(b"E")
        conn.send_bytes(repr(exc).encode("utf-8", "replace"))
        conn.close()
        os._exit(1)
    conn.send_bytes(b"O")  # status first, then the payload (any bytes)
    conn.send_bytes(data)
    conn.close()


def _hold_sigint() -> Any:
    import signal

    if not hasattr(signal, "pthread_sigmask"):
        return None
    return signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})


def _release(held: Any) -> None:
    import signal

    if held is not None:
        signal.pthread_sigmask(signal.SIG_SETMASK, held)


def _in_child(kind: str, args: tuple) -> bytes | None:
    """The child's bytes, or None when no child could be started (then compute here)."""
    import multiprocessing

    ctx = multiprocessing.get_context("spawn")
    receive, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_work, args=(send, kind, args), daemon=True)
    held = _hold_sigint()  # the child starts with SIGINT blocked: a terminal's Ctrl-C
    try:  # reaches the whole process group, and the parent alone decides
        proc.start()
    except (OSError, RuntimeError):  # no processes here (sandbox, frozen app, ...)
        _release(held)
        return None
    finally:
        send.close()
    try:
        _release(held)  # a Ctrl-C that came meanwhile is raised here
        while not receive.poll(_POLL_SECONDS):
            if not proc.is_alive() and not receive.poll(0):
                raise RuntimeError(f"digit computation: child process died ({proc.exitcode})")
        status = receive.recv_bytes()
        data = receive.recv_bytes()
    except BaseException:  # KeyboardInterrupt above all: stop the child now
        proc.terminate()
        proc.join(5)
        raise
    finally:
        receive.close()
    proc.join(5)
    if status != b"O":
        raise RuntimeError(f"digit computation failed in the child process: {data.decode()}")
    return data


def fraction_bytes_interruptible(name: str, nbytes: int) -> bytes:
    """:func:`uniplan.digits.constants.fraction_bytes`, in a child process when large."""
    from uniplan.digits.constants import fraction_bytes

    if nbytes >= CHILD_MIN_BYTES:
        data = _in_child("bits", (name, nbytes))
        if data is not None:
            return data
    return fraction_bytes(name, nbytes)


def radix_interruptible(bits: bytes, nbits: int, base: int, ndigits: int):
    """:func:`uniplan.digits.radix.fraction_to_radix` of the packed ``bits``, in a child
    process when large; a uint8 array, or None when the bits do not settle the digits."""
    import numpy as np

    from uniplan.digits.radix import fraction_to_radix

    if ndigits >= CHILD_MIN_BYTES:
        data = _in_child("radix", (bits, nbits, base, ndigits))
        if data is not None:
            return np.frombuffer(data, dtype=np.uint8).copy() if data else None
    return fraction_to_radix(int.from_bytes(bits, "big"), nbits, base, ndigits)
