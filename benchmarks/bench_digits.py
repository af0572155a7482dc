"""Benchmark of the digit streams (issue 2, item 6). Not a test: it prints figures.

Measures, in one run and on this machine:

1. cold time for N + 2*10^6 base-4 digits of pi (empty cache: compute, certify,
   write; the extra digits let step 2 read at offset N without extending the cache)
   against the raw python-flint call ``arb.pi()`` at the same precision and thread
   count, each in a fresh process (FLINT caches constants inside a process);
2. warm time to read 10^6 digits at offset N (first read in a fresh process, which
   opens the file and verifies one checksum block, and repeated reads);
3. digits/s against mpmath computing the same kind of digits from scratch;
4. the two big-integer radix conversions available (gmpy2 ``digits`` and python-flint
   ``fmpz.str``) on the same integer.

Usage::

    python benchmarks/bench_digits.py                  # N = 10^8 (about 2 minutes)
    python benchmarks/bench_digits.py --digits 1000000 # smoke run
    python benchmarks/bench_digits.py --json           # one JSON object on stdout
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

WARM_COUNT = 10**6

_RAW = """
import sys, time
from flint import arb, ctx
bits, threads = int(sys.argv[1]), int(sys.argv[2])
ctx.threads = threads
ctx.prec = bits + 64 + 2
t = time.perf_counter(); arb.pi(); print(time.perf_counter() - t)
"""

_COLD = """
import dataclasses, json, sys, time
from flint import arb
from uniplan.digits import constants, get_source, progress
count, cache = int(sys.argv[1]), sys.argv[2]
inner = {"pi": 0.0}
def timed_pi():  # the same arb.pi() call, timed inside the cold run
    t = time.perf_counter(); x = arb.pi(); inner["pi"] += time.perf_counter() - t
    return x
constants.CONSTANTS["pi"] = dataclasses.replace(
    constants.CONSTANTS["pi"], fraction_bits=lambda n: constants._arb_fraction(timed_pi, 3, n)
)
phases = {}
def listener(phase, message, seconds):
    if phase == "end":
        phases[message.split(" ")[0]] = phases.get(message.split(" ")[0], 0.0) + seconds
src = get_source("pi", cache_dir=cache)
with progress.listen(listener):
    t = time.perf_counter(); d = src.digits(0, count, 4); cold = time.perf_counter() - t
head = "".join(map(str, d[:17]))
print(json.dumps({"cold": cold, "inner_pi": inner["pi"], "phases": phases, "head": head}))
"""

_WARM = """
import json, sys, time
from uniplan.digits import get_source
offset, count, cache = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
src = get_source("pi", cache_dir=cache)
t = time.perf_counter(); src.digits(offset, count, 4); first = time.perf_counter() - t
times = []
for i in range(50):
    t = time.perf_counter(); src.digits(offset + 1000 * i, count, 4)
    times.append(time.perf_counter() - t)
times.sort()
print(json.dumps({"first": first, "median": times[len(times) // 2], "min": times[0]}))
"""

_MPMATH = """
import sys, time
import mpmath
count = int(sys.argv[1])
t = time.perf_counter()
mpmath.mp.prec = 2 * count + 64
frac = mpmath.mp.pi - 3
bits = int(mpmath.floor(frac * mpmath.mpf(2) ** (2 * count)))
digits = [(bits >> (2 * (count - 1 - i))) & 3 for i in range(0, count, max(1, count // 1000))]
print(time.perf_counter() - t)
"""


def _python(code: str, *args: object, env: dict | None = None) -> str:
    out = subprocess.run(
        [sys.executable, "-c", code, *map(str, args)],
        capture_output=True,
        text=True,
        check=True,
        env=env,
    )
    return out.stdout.strip().splitlines()[-1]


def _radix_conversion(ndigits: int) -> dict:
    """gmpy2.digits vs flint fmpz.str on the same ~ndigits-digit integer (base 10)."""
    import gmpy2
    from flint import fmpz

    value = gmpy2.mpz(7) ** int(ndigits / 0.845098)  # log10(7) = 0.845...
    t = time.perf_counter()
    a = value.digits(10)
    gmpy2_s = time.perf_counter() - t
    as_fmpz = fmpz(int(value))
    t = time.perf_counter()
    b = as_fmpz.str()
    flint_s = time.perf_counter() - t
    assert a == b
    return {"digits": len(a), "gmpy2_s": gmpy2_s, "flint_s": flint_s}


def _raw_and_cold(filled: int, bits: int, threads: int, repeat: int, cache: str) -> dict:
    """Alternate raw and cold runs (ABBA order, against drift); keep every time."""
    env = dict(os.environ, UNIPLAN_THREADS=str(threads))
    raws, colds, inner, phases = [], [], [], {}
    for i in range(repeat):
        for step in ("raw", "cold") if i % 2 == 0 else ("cold", "raw"):
            if step == "raw":
                raws.append(float(_python(_RAW, bits, threads, env=env)))
                continue
            for name in os.listdir(cache):  # empty cache for every cold run
                os.unlink(os.path.join(cache, name))
            cold = json.loads(_python(_COLD, filled, cache, env=env))
            assert cold["head"] == "30210033312222020", cold["head"]
            colds.append(cold["cold"])
            inner.append(cold["inner_pi"])
            phases = cold["phases"]
    return {
        "raw_flint_s": min(raws),
        "cold_s": min(colds),
        "raw_all_s": raws,
        "cold_all_s": colds,
        "cold_phases": phases,
        "cold_ratio": min(colds) / min(raws),
        "pair_ratios": [c / r for c, r in zip(colds, raws, strict=True)],
        "inner_pi_all_s": inner,
        # our whole cold path / the arb.pi() call inside it: the overhead, free of the
        # run-to-run noise of a shared machine
        "cold_overhead_ratio": min(c / i for c, i in zip(colds, inner, strict=True)),
    }


def run(count: int, threads: int, mpmath_count: int, repeat: int) -> dict:
    """All measurements; times in seconds."""
    env = dict(os.environ, UNIPLAN_THREADS=str(threads))
    filled = count + 2 * WARM_COUNT
    bits = 2 * (filled - 1)  # base-4 digits after the integer digit 3
    result: dict = {"count": count, "filled": filled, "threads": threads, "bits": bits}
    with tempfile.TemporaryDirectory(prefix="uniplan-bench-") as cache:
        result.update(_raw_and_cold(filled, bits, threads, repeat, cache))
        warm = json.loads(_python(_WARM, count, WARM_COUNT, cache, env=env))
        result.update({f"warm_{k}_s": v for k, v in warm.items()})
    mp_s = float(_python(_MPMATH, mpmath_count))
    with tempfile.TemporaryDirectory(prefix="uniplan-bench-") as cache:
        ours = json.loads(_python(_COLD, mpmath_count, cache, env=env))["cold"]
    result.update(
        mpmath_count=mpmath_count,
        mpmath_digits_per_s=mpmath_count / mp_s,
        uniplan_cold_digits_per_s=mpmath_count / ours,
        uniplan_warm_digits_per_s=WARM_COUNT / result["warm_median_s"],
    )
    result["radix_conversion"] = _radix_conversion(min(count, 10**7))
    result["load_average"] = os.getloadavg()[0]
    return result


def report(r: dict) -> str:
    """Human-readable lines."""
    rc = r["radix_conversion"]
    phases = ", ".join(f"{k} {v:.2f} s" for k, v in r["cold_phases"].items())
    return "\n".join(
        [
            f"pi, base 4, N = {r['count']:,}; cold fill {r['filled']:,} digits "
            f"({r['bits']:,} bits), {r['threads']} thread(s)",
            f"  raw python-flint arb.pi()     {r['raw_flint_s']:8.2f} s   (min of "
            f"{', '.join(f'{t:.1f}' for t in r['raw_all_s'])})",
            f"  uniplan cold (empty cache)    {r['cold_s']:8.2f} s   (min of "
            f"{', '.join(f'{t:.1f}' for t in r['cold_all_s'])})",
            f"  cold / raw (separate runs)    {r['cold_ratio']:8.3f}     (goal <= 1.1; per pair "
            f"{', '.join(f'{x:.2f}' for x in r['pair_ratios'])})",
            f"  cold / its own arb.pi() call  {r['cold_overhead_ratio']:8.3f}     "
            f"(arb.pi() inside: {', '.join(f'{t:.1f}' for t in r['inner_pi_all_s'])} s; "
            f"last cold run: {phases})",
            f"  warm read 10^6 at offset N    first {r['warm_first_s'] * 1e3:.2f} ms, "
            f"median {r['warm_median_s'] * 1e3:.3f} ms, min {r['warm_min_s'] * 1e3:.3f} ms"
            "  (goal <= 5 ms)",
            f"  digits/s, {r['mpmath_count']:,} digits from scratch: mpmath "
            f"{r['mpmath_digits_per_s']:.3g}, uniplan cold {r['uniplan_cold_digits_per_s']:.3g} "
            f"({r['uniplan_cold_digits_per_s'] / r['mpmath_digits_per_s']:.1f}x); "
            f"uniplan warm {r['uniplan_warm_digits_per_s']:.3g} "
            f"({r['uniplan_warm_digits_per_s'] / r['mpmath_digits_per_s']:.0f}x)",
            f"  radix conversion of a {rc['digits']:,}-digit integer to base 10: "
            f"gmpy2 {rc['gmpy2_s']:.2f} s, python-flint {rc['flint_s']:.2f} s",
            f"  (1-minute load average at the end: {r['load_average']:.1f} on "
            f"{os.cpu_count()} cores)",
        ]
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--digits", type=int, default=10**8, help="N (default 10^8)")
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--mpmath-digits", type=int, default=10**7)
    parser.add_argument("--repeat", type=int, default=2, help="raw/cold pairs (min is kept)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    result = run(args.digits, args.threads, min(args.mpmath_digits, args.digits), args.repeat)
    print(json.dumps(result) if args.json else report(result))


if __name__ == "__main__":
    main()
