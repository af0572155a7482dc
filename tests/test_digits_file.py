"""The file: source: parsing, positions, and errors naming file, line and column."""

from __future__ import annotations

import pytest

from uniplan.digits import get_source
from uniplan.errors import DigitSourceError


def write(tmp_path, text, name="d.txt"):
    path = tmp_path / name
    path.write_bytes(text.encode() if isinstance(text, str) else text)
    return path


def test_reads_digits_ignoring_whitespace_and_point(tmp_path):
    path = write(tmp_path, "3.1415\n9265 35\r\n\t8979\n")
    src = get_source(f"file:{path}", base=10)
    assert src.name == f"file:{path}"
    assert src.digit_string(0, 15, 10) == "314159265358979"
    assert src.digit_string(5, 4, 10) == "9265"
    assert len(src) == 15


def test_letters_and_any_base_when_base_not_given(tmp_path):
    path = write(tmp_path, b"\xef\xbb\xbf0123\nabz\n")  # a BOM is skipped
    src = get_source(f"file:{path}")
    assert src.digit_string(0, 7, 36) == "0123ABZ"
    with pytest.raises(DigitSourceError, match=r"line 2, column 1: digit 10 is not a base-10"):
        src.digits(0, 7, 10)


def test_non_digit_names_line_and_column(tmp_path):
    path = write(tmp_path, "0123\n01-3\n")
    with pytest.raises(DigitSourceError, match=r"d.txt, line 2, column 3: expected a digit.*'-'"):
        get_source(f"file:{path}", base=4)
    path = write(tmp_path, "0123\n01x3\n")  # a letter is a digit (33), too large here
    with pytest.raises(DigitSourceError, match=r"line 2, column 3: digit 33 is not a base-4"):
        get_source(f"file:{path}", base=4)


def test_digit_too_large_for_declared_base(tmp_path):
    path = write(tmp_path, "0123\n\n  0124\n")
    with pytest.raises(DigitSourceError, match=r"line 3, column 6: digit 4 is not a base-4 digit"):
        get_source(f"file:{path}", base=4)


def test_wrong_base_and_past_the_end(tmp_path):
    src = get_source(f"file:{write(tmp_path, '0123012301')}", base=4)
    with pytest.raises(DigitSourceError, match="base-4 digits, cannot read them in base 10"):
        src.digits(0, 3, 10)
    with pytest.raises(DigitSourceError, match="holds 10 digits"):
        src.digits(5, 6, 4)
    assert src.digits(5, 5, 4).tolist() == [1, 2, 3, 0, 1]


@pytest.mark.parametrize(
    "text, message",
    [("", "no digits"), (" \n", "no digits"), ("1.2.3", "second radix point"), (b"12\xff", "0xff")],
)
def test_malformed_files(tmp_path, text, message):
    with pytest.raises(DigitSourceError, match=message):
        get_source(f"file:{write(tmp_path, text)}")


def test_missing_file(tmp_path):
    with pytest.raises(DigitSourceError, match="no such digit file"):
        get_source(f"file:{tmp_path / 'nope.txt'}")
