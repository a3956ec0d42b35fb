"""``python -m pmc_core.cli``: the ``pmc`` command."""

import sys

from .main import main

if __name__ == "__main__":
    sys.exit(main())
