"""The command-line entry point: instant help, version, and light imports."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from uniplan import __version__
from uniplan.cli.main import app

runner = CliRunner()


def test_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert __version__ in result.output


def test_help_lists_commands():
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0
    assert "Usage" in result.output


def test_version_and_help_are_plain_flags_in_help():
    """`--version` is listed as a flag, without a value type such as "<bool>"."""
    result = runner.invoke(app, ["--help"], terminal_width=100)
    lines = [line for line in result.output.splitlines() if "--version" in line]
    assert len(lines) == 1 and "Show the version" in lines[0], result.output
    assert "<bool>" not in lines[0]
    (help_line,) = [line for line in result.output.splitlines() if "--help " in line]
    assert "<bool>" not in help_line


def test_cli_import_stays_light():
    """`uniplan --help` must not import the heavy parts (numba, flint, matplotlib...)."""
    code = (
        "import sys, uniplan.cli.main\n"
        "heavy = [m for m in ('numba', 'flint', 'matplotlib', 'scipy', 'gymnasium', 'ompl',"
        " 'dask', 'numpy') if m in sys.modules]\n"
        "print(','.join(heavy))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"heavy modules imported by the CLI: {out.stdout.strip()}"


def test_core_import_stays_light():
    code = "import sys, uniplan\nprint('matplotlib' in sys.modules, 'numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False False"


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (["run", "--world", "maze:5x5:seed=1", "--offset", "-1"], "'--offset'"),
        (["trials", "--world", "maze:5x5:seed=1", "--n", "0"], "'--n'"),
        (["sync", "--world", "maze:5x5:seed=1", "--method", "fastest"], "'--method'"),
        (["digits", "pi", "--count", "many"], "'--count'"),
        (["run", "--world", "discs:n=3:seed=1", "--coalesce", "merge"], "--coalesce"),
        (["certify", "--goal", "1,1"], "'--world'"),
        (["study", "run"], "'spec_path'"),
        (["frobnicate"], "'frobnicate'"),
    ],
)
def test_usage_errors_are_one_line(args, option):
    """Click's own errors (bad values, unknown options or commands) follow the convention."""
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith("error: ") and option in result.stderr
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.output
    assert result.stdout == ""
    as_json = runner.invoke(app, [*args, "--json"])
    assert as_json.exit_code == 2 and option in json.loads(as_json.stdout)["error"]


def test_bare_group_still_shows_its_help():
    result = runner.invoke(app, ["study"])
    assert "Usage" in result.stdout and "validate" in result.stdout


def test_digits_help_names_every_source_get_source_knows():
    from uniplan.cli.digits_cmd import SOURCES_HELP
    from uniplan.digits import _EXPECTED

    assert SOURCES_HELP.rstrip(".") == _EXPECTED.removeprefix("expected ")
    result = runner.invoke(app, ["digits", "--help"], terminal_width=200)
    assert "biased[:p=P][:seed=N]" in result.output and "listing[:r=R]" in result.output
