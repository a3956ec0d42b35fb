"""``python -m app``: run the service (what ``make run`` does), settings from ``PMC_*``."""

import sys

from .server import serve

if __name__ == "__main__":
    sys.exit(serve())
