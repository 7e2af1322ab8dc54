"""``python -m auvopt``: the command line of :mod:`auvopt.cli`."""

import sys

from auvopt.cli import main

if __name__ == "__main__":
    sys.exit(main())
