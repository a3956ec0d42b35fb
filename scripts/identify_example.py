"""Write ``app/schemas/identify_example.py``: the example motor log of
``POST /v1/robots/{name}/identify`` ("Try it out" in /docs posts it).

A 2 s excitation motion (:func:`pmc_core.excitation_trajectory`) at a 5 ms period, its motor
angles and the default robot's motor torques along it (:func:`pmc_core.motor_torques`),
rounded to what a drive logs (1e-7 rad, 1e-6 N m). Computing it takes about a second, so it
is committed as CSV text rather than made at import time. Run: ``python
scripts/identify_example.py``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pmc_core import excitation_trajectory, motor_torques
from pmc_core.io.csv import LOG_CSV_HEADER

OUT = Path(__file__).resolve().parent.parent / "app" / "schemas" / "identify_example.py"
DURATION, PERIOD = 2.0, 0.005

HEAD = '''"""The example motor log of ``POST /v1/robots/{{name}}/identify``, written by
``scripts/identify_example.py`` (do not edit): a {duration:g} s excitation motion at a
{period_ms:g} ms period, the default robot's motor torques along it."""

__all__ = ["EXAMPLE_LOG_CSV"]

#: ``t,psi1..psi4 (rad),tau1..tau4 (N m)``, {n} samples.
EXAMPLE_LOG_CSV = """\\
'''


def main() -> None:
    tr = excitation_trajectory(DURATION, period=PERIOD)
    psi, tau = tr.joints.psi, motor_torques(tr)
    lines = [",".join(LOG_CSV_HEADER)]
    for t, q, m in zip(tr.times, psi, tau, strict=True):
        cells = [f"{t:.3f}", *(f"{v:.7f}" for v in q), *(f"{v:.6f}" for v in m)]
        lines.append(",".join(cells))
    head = HEAD.format(duration=DURATION, period_ms=PERIOD * 1e3, n=len(tr.times))
    OUT.write_text(head + "\n".join(lines) + '\n"""\n', encoding="utf-8")
    print(f"wrote {OUT}: {len(tr.times)} samples, peak torque {np.abs(tau).max():.3g} N m")


if __name__ == "__main__":
    main()
