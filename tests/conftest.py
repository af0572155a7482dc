"""Shared fixtures.

* ``shared_data``: the folder of real maps and digit references written by others
  (``../shared/data`` beside the checkout, or ``$UNIPLAN_SHARED_DATA``); tests that use
  it skip when it is absent, as in a user's fresh clone.
* First-use announcements on stderr are off (``UNIPLAN_ANNOUNCE=0``) except where tested.
* The digit cache is redirected to one temporary folder per test session, so tests never
  touch the user's cache and the (expensive) constants are computed once per session.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]


def _shared_data_dir() -> Path:
    env = os.environ.get("UNIPLAN_SHARED_DATA")
    if env:
        return Path(env)
    return REPO_ROOT.parent / "shared" / "data"


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """Path of ../shared/data; skips the test when the folder is absent."""
    path = _shared_data_dir()
    if not path.is_dir():
        pytest.skip(f"shared test data not found at {path}")
    return path


@pytest.fixture(scope="session")
def movingai_dir(shared_data: Path) -> Path:
    """Folder of real Moving AI .map/.scen files."""
    path = shared_data / "maps" / "movingai"
    if not path.is_dir():
        pytest.skip(f"Moving AI maps not found at {path}")
    return path


@pytest.fixture(scope="session", autouse=True)
def _no_first_use_announcements():
    """Commands announce first-time digits and compiling on stderr; which test comes
    first decides who sees it, so the suite silences it (tests/test_announce.py turns
    it on where it is tested)."""
    old = os.environ.get("UNIPLAN_ANNOUNCE")
    os.environ["UNIPLAN_ANNOUNCE"] = "0"
    yield
    if old is None:
        os.environ.pop("UNIPLAN_ANNOUNCE", None)
    else:
        os.environ["UNIPLAN_ANNOUNCE"] = old


@pytest.fixture(scope="session", autouse=True)
def _session_digit_cache(tmp_path_factory: pytest.TempPathFactory):
    """Point the digit cache at a per-session temporary folder."""
    old = os.environ.get("UNIPLAN_CACHE_DIR")
    # getbasetemp().parent is shared by pytest-xdist workers: constants are computed
    # once per session, and concurrent fills exercise the cache's atomic writes.
    shared = tmp_path_factory.getbasetemp().parent / "uniplan-digit-cache"
    shared.mkdir(parents=True, exist_ok=True)
    os.environ["UNIPLAN_CACHE_DIR"] = os.environ.get("UNIPLAN_TEST_CACHE_DIR", str(shared))
    yield
    if old is None:
        os.environ.pop("UNIPLAN_CACHE_DIR", None)
    else:
        os.environ["UNIPLAN_CACHE_DIR"] = old
