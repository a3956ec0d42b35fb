"""``pmc``: the library from the shell (:mod:`.main` has the usage).

:mod:`.parser` builds the arguments, :mod:`.commands` runs them, :mod:`.inputs` reads
trajectories and critical points, :mod:`.common` holds what every command shares.
"""

from .commands import schedule_json
from .common import EXIT_FAILED, EXIT_OK, EXIT_USAGE, Progress
from .main import main

__all__ = ["EXIT_FAILED", "EXIT_OK", "EXIT_USAGE", "Progress", "main", "schedule_json"]
