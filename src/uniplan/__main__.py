"""``python -m uniplan`` runs the command-line interface."""

from uniplan.cli.main import main

main()
