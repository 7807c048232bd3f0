"""``python -m asymdyn.cli``: the ``asymdyn`` command."""

from asymdyn.cli import main

main()
