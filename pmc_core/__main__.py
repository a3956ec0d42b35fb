"""``python -m pmc_core``: a summary of the library on the reference cycle (the service is
``python -m app``)."""

from __future__ import annotations

import sys

from . import adept_cycle, schedule


def summary() -> str:
    """Schedule of the default Adept cycle at 1 Hz, as text."""
    tr = adept_cycle()
    lines = [f"Adept cycle, 1 Hz, N = {len(tr)}"]
    for basis in ("torque", "acceleration"):  # torque is schedule()'s default basis
        r = schedule(tr, basis=basis)
        pk = r.peaks[basis]
        lines.append(
            f"  basis {basis}: peak {pk.original.max():.4g} -> {pk.scheduled.max():.4g} "
            f"({100 * pk.reduction:.1f} % lower), cycle time {r.times[-1] - r.times[0]:.12g} s, "
            f"{len(r.critical_points)} critical points"
        )
    return "\n".join(lines)


def main() -> int:
    print(summary())
    print("The HTTP service: python -m app (or make run); the command line: pmc --help")
    return 0


if __name__ == "__main__":
    sys.exit(main())
