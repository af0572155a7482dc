"""MkDocs hook: the tutorial notebook as a page of the site, executed, pictures inline.

``docs/tutorial.ipynb`` is stored without outputs (``tests/test_tutorial.py`` executes
it). At build time this hook executes it in a fresh kernel (nbclient, with ``src`` on
the path) and writes it as ``tutorial.md``: Markdown cells as they are, code cells as
Python blocks, printed text as text blocks and figures as inline PNG images (data
URIs, so the page needs no extra files). A failing cell fails the build. Without
nbclient (a plain ``mkdocs`` install) or with ``UNIPLAN_DOCS_EXECUTE=0`` the page
holds the cells without their outputs and says so. Registered in mkdocs.yml
(``hooks:``); the page goes into the nav after the home page.
"""

from __future__ import annotations

import os
from pathlib import Path

from mkdocs.structure.files import File

DOCS = Path(__file__).resolve().parents[1]
NOTEBOOK = DOCS / "tutorial.ipynb"
SRC = DOCS.parent / "src"
PAGE = "tutorial.md"
TITLE = "Tutorial (notebook)"


def _execute(nb) -> bool:
    """Run the notebook in place; False when it cannot be run here (no nbclient)."""
    if os.environ.get("UNIPLAN_DOCS_EXECUTE", "1") == "0":
        return False
    try:
        import nbclient
    except ImportError:
        return False
    import tempfile

    old = os.environ.get("PYTHONPATH", "")
    os.environ["PYTHONPATH"] = str(SRC) + (os.pathsep + old if old else "")
    try:
        with tempfile.TemporaryDirectory() as folder:
            client = nbclient.NotebookClient(
                nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": folder}}
            )
            client.execute()
    finally:
        os.environ["PYTHONPATH"] = old
    return True


def _outputs(cell) -> list[str]:
    out = []
    for o in cell.get("outputs", []):
        data = o.get("data", {})
        if o.output_type == "stream":
            out.append("```text\n" + "".join(o.get("text", "")).rstrip("\n") + "\n```")
        elif "image/png" in data:
            png = "".join(data["image/png"]).replace("\n", "")
            out.append(f'<img alt="cell output" src="data:image/png;base64,{png}">')
        elif "text/plain" in data:
            out.append("```text\n" + "".join(data["text/plain"]).rstrip("\n") + "\n```")
    return out


def notebook_markdown(path: Path = NOTEBOOK, execute: bool = True) -> str:
    """The notebook as one Markdown page (executed first when ``execute`` and possible)."""
    import nbformat

    nb = nbformat.read(path, as_version=4)
    ran = _execute(nb) if execute else False
    parts = []
    if not ran:
        parts.append(
            "*This page shows the notebook's cells without their outputs (it was built "
            "without executing them); run `docs/tutorial.ipynb` in Jupyter to see them.*"
        )
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            parts.append(cell.source)
        elif cell.cell_type == "code":
            parts.append("```python\n" + cell.source.rstrip("\n") + "\n```")
            parts.extend(_outputs(cell))
    return "\n\n".join(parts) + "\n"


def on_config(config, **kwargs):
    """Put the tutorial page after the home page in the nav."""
    nav = config.get("nav")
    if nav is not None:
        nav.insert(1, {TITLE: PAGE})
    return config


def on_files(files, config, **kwargs):
    """Add the generated tutorial page to the site's files."""
    files.append(File.generated(config, PAGE, content=notebook_markdown()))
    return files
