"""PID vs LQR vs LQR + velocity scheduling at 1-4 Hz: table and Fig. 8 (paper section 5.1).

Usage: ``python scripts/sweep_control.py [--frequencies 1 2 3 4] [--plot fig8.png]``,
the same as ``pmc sweep``; ``pmc figures DIR`` writes Fig. 9 too.
"""

import sys

from pmc_core.cli import main

if __name__ == "__main__":
    sys.exit(main(["sweep", *sys.argv[1:]]))
