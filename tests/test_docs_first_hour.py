"""What a new user reads is true (issue 22 item 4): the README's study lines run as
written, and no path of a developer's machine appears in README.md or docs/."""

from __future__ import annotations

import pathlib
import re
import shlex

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app

ROOT = pathlib.Path(__file__).resolve().parents[1]
MACHINE_PATH = re.compile(r"(?<![\w.~$<>-])/(?:work|tmp|root|home|Users)/")


def _doc_files() -> list[pathlib.Path]:
    files = [ROOT / "README.md"]
    for path in sorted((ROOT / "docs").rglob("*")):
        if path.is_file() and path.suffix.lower() in (
            ".md",
            ".ipynb",
            ".json",
            ".toml",
            ".py",
            ".yml",
            ".yaml",
            ".txt",
            ".csv",
        ):
            files.append(path)  # fmt: skip
    return files


def test_no_machine_paths_in_readme_and_docs():
    found = []
    for path in _doc_files():
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if MACHINE_PATH.search(line):
                found.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()[:100]}")
    assert not found, "machine paths in the docs:\n" + "\n".join(found)


def test_the_pattern_finds_machine_paths():
    assert MACHINE_PATH.search("see /work/shared/data") and MACHINE_PATH.search("(/tmp/x)")
    assert not MACHINE_PATH.search("docs/figures/a.png and path/to/maps and ./work/x")


def _readme_study_lines() -> list[list[str]]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    lines = []
    for block in re.findall(r"^```bash\n(.*?)^```", text, re.M | re.S):
        for line in block.splitlines():
            if line.startswith("uniplan study "):
                lines.append(shlex.split(line.split("#", 1)[0])[1:])
    return lines


def test_readme_study_lines_run_as_written(tmp_path, monkeypatch):
    lines = _readme_study_lines()
    assert [a[:2] for a in lines] == [["study", "run"], ["study", "report"]], lines
    (tmp_path / "examples").symlink_to(ROOT / "examples")  # the checkout's root, as said
    monkeypatch.chdir(tmp_path)
    for args in lines:
        result = CliRunner().invoke(app, args)
        assert result.exit_code == 0, (args, result.output)
    assert (tmp_path / "first-study-report" / "report.html").is_file()


@pytest.mark.parametrize("page", ["README.md", "docs/index.md"])
def test_install_lines_name_no_package_index(page):
    text = (ROOT / page).read_text(encoding="utf-8")
    assert not re.search(r"pip install uniplan\b", text)
    assert "pip install -e ." in text


def test_readme_points_to_the_examples():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "examples/*.toml" in text
    for name in re.findall(r"examples/([\w-]+\.toml)", text):
        assert (ROOT / "examples" / name).is_file(), name


def test_readme_digit_statistics_line_warns_of_nothing():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    lines = [line for line in text.splitlines() if line.startswith("uniplan digits")]
    stats = [shlex.split(line.split("#", 1)[0])[1:] for line in lines if "--stats" in line]
    assert stats
    for args in stats:
        result = CliRunner().invoke(app, args)
        assert result.exit_code == 0, result.output
        assert "warning" not in result.stderr, result.stderr


def test_docs_home_links_the_rendered_tutorial():
    text = (ROOT / "docs" / "index.md").read_text(encoding="utf-8")
    assert "(tutorial.md)" in text and "(tutorial.ipynb)" not in text
