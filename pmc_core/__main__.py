"""``python -m pmc_core``: start the service when it is installed, else print a summary."""

from __future__ import annotations

import sys


def summary() -> str:
    """Schedule of the default Adept cycle at 1 Hz, as text."""
    from . import adept_cycle, schedule

    tr = adept_cycle()
    lines = [f"Adept cycle, 1 Hz, N = {len(tr)}"]
    for basis in ("torque", "acceleration"):  # torque is schedule()'s default basis
        r = schedule(tr, "auto", basis=basis)
        pk = r.peaks[basis]
        lines.append(
            f"  basis {basis}: peak {pk['original'].max():.4g} -> {pk['scheduled'].max():.4g} "
            f"({100 * pk['reduction']:.1f} % lower), cycle time {r.times[-1] - r.times[0]:.12g} s, "
            f"{len(r.critical_points)} critical points"
        )
    return "\n".join(lines)


def main() -> int:
    try:
        from app.server import serve  # the service, once it exists
    except ImportError:
        print(summary())
        return 0
    return serve()


if __name__ == "__main__":
    sys.exit(main())
