"""The documentation site builds in strict mode (every warning is an error).

``mkdocs build --strict`` renders the Markdown chapters in docs/ and the API reference
generated from the numpydoc docstrings (docs/api/_generate.py); a docstring griffe
cannot parse, a broken link or a missing page fails this test.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("mkdocs")
pytest.importorskip("mkdocstrings_handlers.python")

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_docs_build_strict(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    site = tmp_path / "site"
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-f", str(ROOT / "mkdocs.yml"),
         "-d", str(site)],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-4000:]
    # every Markdown page is a chapter, every public subpackage has a reference page
    for page in Path(ROOT / "docs").glob("*.md"):
        name = "" if page.stem == "index" else page.stem
        assert (site / name / "index.html").exists(), page.name
    engine = (site / "api" / "engine" / "index.html").read_text(encoding="utf-8")
    assert "uniplan.engine.run" in engine and "Parameters" in engine
    assert (site / "api" / "index.html").exists()
    # the tutorial notebook is a page of the site, executed, its pictures inline
    tutorial = (site / "tutorial" / "index.html").read_text(encoding="utf-8")
    assert "3021003331222202" in tutorial and tutorial.count("data:image/png;base64,") >= 6
    assert not (site / "api" / "cli").exists()
