"""PID vs LQR vs LQR + velocity scheduling at 1-4 Hz: table and PNG plots (paper Fig. 8-9).

Usage: ``python scripts/sweep_control.py [--frequencies 1 2 3 4] [--plots DIR]``
(same as ``python -m pmc_core.control.sweep``).
"""

import sys

from pmc_core.control.sweep import main

if __name__ == "__main__":
    sys.exit(main())
