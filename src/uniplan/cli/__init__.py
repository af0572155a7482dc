"""The ``uniplan`` command-line interface (typer app in :mod:`uniplan.cli.main`)."""
