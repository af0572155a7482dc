"""The command-line entry point: instant help, version, and light imports."""

from __future__ import annotations

import subprocess
import sys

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
