"""Digit sources against the paper, mpmath, published tables and their definitions."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from naive_digits import (
    bits_to_digits,
    champernowne_prefix,
    champernowne_start,
    int_to_base,
    mpmath_digits,
)
from uniplan.digits import SOURCE_NAMES, DigitSource, get_source, to_string
from uniplan.digits.radix import fraction_to_radix, unpack_bits
from uniplan.errors import DigitSourceError

CONSTANTS = ["pi", "e", "sqrt2", "ln2", "golden"]


def digit_str(name: str, offset: int, count: int, base: int) -> str:
    return get_source(name).digit_string(offset, count, base)


# -- the paper's printed prefixes and convention 1 --------------------------------------


def test_paper_prefixes():
    assert digit_str("pi", 0, 17, 4) == "30210033312222020"
    assert digit_str("champernowne", 0, 34, 4) == "0123101112132021222330313233100101"
    assert digit_str("pi", 0, 8, 2) == "11001001"
    assert digit_str("champernowne", 0, 14, 4) == "01231011121320"


def test_integer_parts_come_first():
    assert digit_str("ln2", 0, 6, 10) == "069314"  # integer part 0 is one digit
    assert digit_str("e", 0, 4, 2) == "1010"  # 10.1011...
    assert digit_str("pi", 0, 4, 3) == "1001"  # pi = 10.0102..._3
    assert digit_str("golden", 0, 6, 10) == "161803"
    assert digit_str("sqrt2", 0, 6, 10) == "141421"
    assert digit_str("pi", 0, 5, 36) == "353I5"  # 3.5I5... in base 36


def test_source_names_and_types():
    assert SOURCE_NAMES == ("pi", "e", "sqrt2", "ln2", "golden", "champernowne", "random")
    for name in SOURCE_NAMES:
        src = get_source(name)
        assert isinstance(src, DigitSource)
        assert get_source(src.name).name == src.name
        out = src.digits(5, 10, base=4)
        assert out.dtype == np.uint8 and out.shape == (10,)
    assert get_source("random", seed=7).name == "random:seed=7"
    assert get_source("phi").name == "golden"


# -- against mpmath at random offsets in bases 2, 3, 4, 10, 16 -----------------------


@pytest.mark.parametrize("name", CONSTANTS)
@pytest.mark.parametrize("base", [2, 3, 4, 10, 16])
def test_constants_match_mpmath(name, base):
    rng = np.random.default_rng(hash((name, base)) % 2**32)
    offsets = [0, 1, *rng.integers(2, 60_000, size=3).tolist()]
    for offset in offsets:
        assert digit_str(name, offset, 40, base) == mpmath_digits(name, offset, 40, base)


@pytest.mark.parametrize("base", [5, 7, 8, 32, 36])
def test_other_bases_match_mpmath(base):
    for name in ("pi", "ln2"):
        assert digit_str(name, 1234, 30, base) == mpmath_digits(name, 1234, 30, base)


def test_power_of_two_bases_agree_with_bits():
    src = get_source("e")
    bits = src.digits(2, 6000, base=2)  # fractional bits (e = 10.1011..._2)
    for k, base in [(2, 4), (3, 8), (4, 16), (5, 32)]:
        got = src.digits(1, 1000, base)  # the integer part is one digit in these bases
        packed = bits[: 1000 * k].reshape(1000, k) @ (1 << np.arange(k - 1, -1, -1))
        np.testing.assert_array_equal(got, packed)


def test_chunked_reads_equal_one_read():
    src = get_source("pi")
    whole = src.digits(0, 50_000, base=10)
    parts = np.concatenate([src.digits(o, 7_919, base=10) for o in range(0, 50_000, 7_919)])
    np.testing.assert_array_equal(parts[:50_000], whole)


# -- published references (shared data) ---------------------------------------------


_NAMES = {"pi": "pi", "e": "e", "sqrt2": "sqrt2", "ln2": "ln2", "phi": "golden"}


def _check_reference(name: str, base: int, integer: str, fraction: str) -> None:
    head = integer or "0"  # OEIS lists ln 2 from its first fractional digit
    got = digit_str(_NAMES[name], 0, len(head) + len(fraction), base)
    assert got == (head + fraction).upper(), (name, base)


def test_reference_digits_json(shared_data):
    refs = json.loads((shared_data / "digits" / "reference_digits.json").read_text())
    for entry in refs["oeis"].values():
        _check_reference(
            entry["constant"], entry["base"], entry["integer_part"], entry["fractional_digits"]
        )
    for key, entry in refs["mpmath_strings"].items():
        name, base = key.rsplit("_base", 1)
        head = int_to_base(int(entry["integer_part"]), int(base))
        _check_reference(name, int(base), head, entry["frac128"])
    word = refs["champernowne4"]["word_from_0_first128"]
    assert digit_str("champernowne", 0, len(word), 4) == word


def test_pi_hex_first_million(shared_data):
    text = (shared_data / "digits" / "pi_hex_1m.txt").read_text().strip().upper()
    text = text.removeprefix("3.")
    src = get_source("pi")
    assert src.digit_string(1, len(text), 16) == text
    # the same digits through the base-4 path: each hex digit is two base-4 digits
    quads = src.digits(1, 2 * len(text), 4).reshape(-1, 2)
    assert to_string(quads[:, 0] * 4 + quads[:, 1]) == text


def test_bbp_position_one_million():
    """Bailey's BBP table: hex digits of pi from 1-based position 10^6."""
    src = get_source("pi")
    assert src.digit_string(10**6, 14, 16) == "26C65E52CB4593"
    quads = src.digits(2 * 10**6 - 1, 28, 4).reshape(-1, 2)
    assert to_string(quads[:, 0] * 4 + quads[:, 1]) == "26C65E52CB4593"


def test_positional_checks_up_to_one_million(shared_data):
    checks = json.loads((shared_data / "digits" / "positional_checks.json").read_text())
    by_claim = {c["claim"]: c for c in checks}
    src = get_source("pi")
    sympy = by_claim["pi_hex_digits(10000) (index 0 = the integer 3)"]["expected"]
    assert src.digit_string(10000, len(sympy), 16) == sympy
    for n in (65536, 1000000):  # pihex prints the digits after position n (0-based)
        expected = by_claim[f"pihex {n} (0-based)"]["expected"]
        assert src.digit_string(n + 1, len(expected), 16) == expected


@pytest.mark.slow
def test_bbp_position_ten_million(shared_data):
    """Bailey's table at 10^7 and the OEIS comments on digit 10^7 (about 4e7 bits)."""
    src = get_source("pi")
    assert src.digit_string(10**7, 14, 16) == "17AF5863EFED8D"
    assert src.digits(10**7 - 1, 1, 4)[0] == 2  # A004603: a(1) = 3 is position 0
    assert src.digits(10**7 - 2, 1, 2)[0] == 0  # A004601: a(2), a(3) = 1, 1 are positions 0, 1


@pytest.mark.slow
@pytest.mark.skipif(
    not os.environ.get("UNIPLAN_TEST_HUGE"),
    reason="needs pi to 4e8 bits (2-3 min, 1.2 GB peak); set UNIPLAN_TEST_HUGE=1",
)
def test_bbp_position_hundred_million():
    assert get_source("pi").digit_string(10**8, 14, 16) == "ECB840E21926EC"


# -- Champernowne -------------------------------------------------------------------


@pytest.mark.parametrize("base", [2, 3, 4, 7, 10, 16, 36])
def test_champernowne_prefix_matches_definition(base):
    word = champernowne_prefix(base, 20_000)
    assert digit_str("champernowne", 0, len(word), base) == word
    for offset in (1, base - 1, base, 999, 7_777, 19_000):
        assert digit_str("champernowne", offset, 1000, base) == word[offset : offset + 1000]


@pytest.mark.parametrize("base", [2, 3, 10, 36])
def test_champernowne_far_offsets(base):
    for number in (base**5 - 1, 123_456_789, 10**11 + 7, base**9):
        start = champernowne_start(number, base)
        expected = int_to_base(number, base) + int_to_base(number + 1, base)
        assert digit_str("champernowne", start, len(expected), base) == expected


# -- pseudorandom ---------------------------------------------------------------------


def test_random_is_deterministic_and_random_access():
    src = get_source("random", seed=7)
    assert get_source("random:seed=7").digit_string(0, 500, 4) == src.digit_string(0, 500, 4)
    for base in (2, 3, 4, 8, 10, 16, 32, 36):
        whole = src.digits(0, 3000, base)
        for offset in (1, 31, 32, 63, 64, 65, 1000, 2047):
            np.testing.assert_array_equal(
                src.digits(offset, 900, base), whole[offset : offset + 900]
            )
        assert whole.max() == base - 1 and whole.min() == 0
    assert src.digit_string(0, 64, 4) != get_source("random", seed=8).digit_string(0, 64, 4)


def test_random_definition():
    words = np.random.PCG64(5).random_raw(4)
    src = get_source("random", seed=5)
    bits = "".join(f"{int(w):064b}" for w in words)
    assert src.digit_string(0, 256, 2) == bits
    assert src.digit_string(0, 128, 4) == to_string(
        bits_to_digits(int(bits, 2).to_bytes(32, "big"), 0, 128, 2)
    )
    expected = [(int(w) * 10) >> 64 for w in words]
    assert src.digits(0, 4, 10).tolist() == expected


def test_random_digits_are_balanced():
    digits = get_source("random", seed=1).digits(10**9, 400_000, 4)
    freq = np.bincount(digits, minlength=4) / digits.size
    assert np.all(np.abs(freq - 0.25) < 0.005)


# -- kernels against naive references -------------------------------------------------


@pytest.mark.parametrize("k", [1, 2, 3, 4, 5, 8])
def test_unpack_bits_matches_naive(k):
    data = np.random.default_rng(k).integers(0, 256, 64, dtype=np.uint8)
    for start in (0, 1, 3, 7, 8, 13):
        count = (64 * 8 - start) // k
        got = unpack_bits(data, start, count, k)
        assert got.tolist() == bits_to_digits(data.tobytes(), start, count, k)


def test_fraction_to_radix_refuses_unsettled_digits():
    # 0.0111..._2 with 4 bits cannot decide the first decimal digit of [7/16, 8/16)
    assert fraction_to_radix(0b0111, 4, 10, 1).tolist() == [4]
    assert fraction_to_radix(0b0111, 4, 10, 2) is None


# -- validation ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, message",
    [
        ((0, 5, 1), "base"),
        ((0, 5, 37), "base"),
        ((0, 5, True), "base"),
        ((0, 5, 4.0), "base"),
        ((-1, 5, 4), "offset"),
        ((0, -5, 4), "count"),
        ((0.5, 5, 4), "offset"),
    ],
)
def test_bad_arguments(args, message):
    with pytest.raises(DigitSourceError, match=message):
        get_source("pi").digits(*args)


def test_bad_names_and_options():
    for name in ("tau", "", "random:7", "random:seed=x"):
        with pytest.raises(DigitSourceError):
            get_source(name)
    with pytest.raises(DigitSourceError, match="seed"):
        get_source("pi", seed=3)
    with pytest.raises(DigitSourceError, match="contradicts"):
        get_source("random:seed=3", seed=4)
    with pytest.raises(DigitSourceError, match="seed"):
        get_source("random", seed=-1)


def test_count_zero_and_numpy_ints():
    src = get_source("pi")
    assert src.digits(10, 0).size == 0
    np.testing.assert_array_equal(src.digits(np.int64(3), np.int32(5)), src.digits(3, 5))


def test_offsets_beyond_the_cache_limit_are_refused_before_computing():
    with pytest.raises(DigitSourceError, match="more than the limit"):
        get_source("pi").digits(10**10, 5, base=4)
    with pytest.raises(DigitSourceError, match="more than the limit"):
        get_source("e").digits(2 * 10**9, 5, base=10)


def test_an_uncertain_ball_is_never_floored():
    """Bits are accepted only when the whole arb ball has one floor (guard bits checked)."""
    from flint import arb

    from uniplan.digits.constants import _arb_fraction

    assert _arb_fraction(lambda: arb(0.75, 1e-30), 0, 1) == 1  # [0.75 +/- eps] * 2 -> 1
    with pytest.raises(ArithmeticError, match="certify"):
        _arb_fraction(lambda: arb(0.5, 1e-30), 0, 1)  # 1 +/- 2e-30 straddles 1


@pytest.mark.parametrize("base", [2, 4, 8, 16, 32])
@pytest.mark.parametrize("name", ["pi", "sqrt2", "champernowne", "random:seed=3"])
def test_packed_unpacks_to_digits(name, base):
    """``packed()`` holds exactly ``digits()`` (integer part, fraction, odd offsets)."""
    src = get_source(name)
    for offset, count in ((0, 1), (0, 37), (1, 5), (2, 1000), (997, 4093), (100_003, 11)):
        packed = src.packed(offset, count, base)
        assert (packed.count, packed.base, len(packed)) == (count, base, count)
        assert not packed.data.flags.writeable
        bits = np.unpackbits(packed.data)[packed.bit_offset :][: count * packed.bits_per_digit]
        by_hand = bits.reshape(count, -1) @ (1 << np.arange(packed.bits_per_digit)[::-1])
        expected = src.digits(offset, count, base)
        np.testing.assert_array_equal(by_hand, expected)
        np.testing.assert_array_equal(packed.unpack(), expected)
    assert src.packed(5, 0, base).unpack().size == 0


def test_packed_refuses_other_bases():
    with pytest.raises(DigitSourceError, match="power of two"):
        get_source("pi").packed(0, 10, base=10)
