"""The hardening figures in one run, printed (issue "hardening"): real servers on loopback.

1. PostgreSQL restarted (``pg_ctl restart -m fast``) between two of 100 requests by robot
   name under a two-worker server: how many fail; and while it is stopped: the answers,
   their ``Retry-After``, ``/readyz``, and the first request after it is back.
2. ``compute_limit`` = 0.2 s on a comparison of ~3 s: the first 504 right after ``/readyz``
   answers 200 and the later ones, on an idle machine and with both cores loaded (two
   spinning processes), from before the request is sent to its answer.
3. 3000 clients that disconnect mid-upload or right after sending (a warm-up burst of 1000,
   then two more): the worker's RSS against the warmed idle worker.

``--base DIR`` runs the same script in another checkout (e.g. ``git worktree add /tmp/old
<commit>``) first, copying these scripts and the test servers' helpers into it, and prints
both columns: the before and after of one run on one machine.

    python bench/bench_hardening.py [--base /tmp/old] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
#: What a base checkout needs of this one to run the script against its own server.
COPIED = (
    "bench/bench_hardening.py",
    "bench/db_fault_test.py",
    "bench/fault_test.py",
    "bench/load_test.py",
    "tests/_postgres.py",
    "tests/_server.py",
)


def measure() -> dict[str, Any]:
    sys.path.insert(0, str(HERE))
    import db_fault_test
    import fault_test

    out: dict[str, Any] = {}
    with db_fault_test.postgres_server() as pg:
        out["restart"] = db_fault_test.restart_fault(pg, 100)
        out["outage"] = db_fault_test.outage_fault(pg)
    for load in (False, True):
        out["compute_loaded" if load else "compute_idle"] = fault_test.compute_limit_fault(
            repeat=5, load=load
        )
    out["disconnect"] = fault_test.disconnect_fault(1000, 2)
    return out


def rows(m: dict[str, Any]) -> list[tuple[str, str]]:
    r, o, d = m["restart"], m["outage"], m["disconnect"]
    out = [
        ("PostgreSQL restart: failed of 100 by name", f"{r['failed']} {r['failures'] or ''}"),
        ("stopped: answers", json.dumps(o["while_down"])),
        ("stopped: Retry-After", ",".join(o["retry_after"])),
        ("stopped: /readyz", ",".join(map(str, o["readyz_while_down"]))),
        ("back: first request", o["first_after_back"]),
    ]
    for key, name in (("compute_idle", "idle"), ("compute_loaded", "both cores loaded")):
        c = m[key]
        later = c["later_answer_s"]
        out.append((f"504 at 0.2 s, {name}: first (s)", f"{c['first_answer_s']:.3f}"))
        out.append((f"504 at 0.2 s, {name}: later (s)", f"{later[0]:.3f}-{later[1]:.3f}"))
        out.append((f"   worker CPU in 2 s after (s), {name}", str(c["idle_cpu_s_in_2s_after"])))
    out += [
        ("disconnect: idle RSS (MB)", str(d["rss_idle_mb"])),
        ("disconnect: RSS after 3000 clients (MB)", str(d["rss_after_bursts_mb"][-1])),
        ("disconnect: growth over the idle (MB)", str(d["rss_growth_over_idle_mb"])),
        ("disconnect: /v1/schedule answers", json.dumps(d.get("statuses", "n/a"))),
    ]
    return out


def _base(base: Path) -> dict[str, Any]:
    for rel in COPIED:
        (base / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(REPO / rel, base / rel)
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        subprocess.run(
            [sys.executable, "bench/bench_hardening.py", "--json", f.name, "--quiet"],
            cwd=base,
            check=True,
        )
        return dict(json.loads(Path(f.name).read_text()))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--base", type=Path, help="a checkout to measure first, as 'before'")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    before = _base(args.base) if args.base else None
    after = measure()
    if args.json:
        args.json.write_text(json.dumps(after, indent=2))
    if args.quiet:
        return 0
    table = rows(after)
    old = dict(rows(before)) if before else {}
    width = max(len(k) for k, _ in table)
    head = f"{'':<{width}}  {'before':>28}  {'after':>28}" if before else ""
    if head:
        print(head)
    for k, v in table:
        print(f"{k:<{width}}  {old.get(k, ''):>28}  {v:>28}" if before else f"{k:<{width}}  {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
