"""Prometheus text metrics per route, kept per app instance (no global state).

``pmc_http_requests_total{method, route, status}``, the latency histogram
``pmc_http_request_duration_seconds{method, route}`` and ``pmc_http_requests_in_progress``.
``route`` is the route's path template (``/v1/schedule``), or ``unmatched`` for unknown
paths so that scanners cannot blow up the label set. With several workers, each process
keeps its own counters (the usual Prometheus multi-process caveat). The middleware that
feeds them is :class:`app.core.middleware.MetricsMiddleware`.
"""

from __future__ import annotations

import threading
from bisect import bisect_left
from collections import defaultdict

from starlette.types import Scope

__all__ = ["BUCKETS", "Metrics", "route_label"]

#: Upper bounds of the latency histogram (s).
BUCKETS: tuple[float, ...] = (
    0.001,
    0.0025,
    0.005,
    0.01,
    0.025,
    0.05,
    0.1,
    0.25,
    0.5,
    1.0,
    2.5,
    5.0,
    10.0,
)


def _esc(value: str) -> str:
    return value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def _fmt(x: float) -> str:
    return "+Inf" if x == float("inf") else repr(float(x))


class Metrics:
    """Counters and histograms, safe to update from several threads."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._count: dict[tuple[str, str, str], int] = defaultdict(int)
        self._hist: dict[tuple[str, str], list[int]] = {}
        self._sum: dict[tuple[str, str], float] = defaultdict(float)
        self.in_progress = 0

    def observe(self, method: str, route: str, status: int, seconds: float) -> None:
        with self._lock:
            self._count[(method, route, str(status))] += 1
            h = self._hist.get((method, route))
            if h is None:
                h = self._hist[(method, route)] = [0] * (len(BUCKETS) + 1)
            h[bisect_left(BUCKETS, seconds)] += 1
            self._sum[(method, route)] += seconds

    def render(self) -> str:
        with self._lock:
            lines = [
                "# HELP pmc_http_requests_total HTTP requests by method, route and status.",
                "# TYPE pmc_http_requests_total counter",
            ]
            for (m, r, s), n in sorted(self._count.items()):
                lines.append(
                    f'pmc_http_requests_total{{method="{_esc(m)}",route="{_esc(r)}",'
                    f'status="{s}"}} {n}'
                )
            lines += [
                "# HELP pmc_http_request_duration_seconds HTTP request latency by route.",
                "# TYPE pmc_http_request_duration_seconds histogram",
            ]
            for (m, r), h in sorted(self._hist.items()):
                labels = f'method="{_esc(m)}",route="{_esc(r)}"'
                acc = 0
                for le, n in zip((*BUCKETS, float("inf")), h, strict=True):
                    acc += n
                    bucket = f'{labels},le="{_fmt(le)}"'
                    lines.append(f"pmc_http_request_duration_seconds_bucket{{{bucket}}} {acc}")
                lines.append(
                    f"pmc_http_request_duration_seconds_sum{{{labels}}} {_fmt(self._sum[(m, r)])}"
                )
                lines.append(f"pmc_http_request_duration_seconds_count{{{labels}}} {acc}")
            lines += [
                "# HELP pmc_http_requests_in_progress HTTP requests being served.",
                "# TYPE pmc_http_requests_in_progress gauge",
                f"pmc_http_requests_in_progress {self.in_progress}",
            ]
        return "\n".join(lines) + "\n"


def route_label(scope: Scope) -> str:
    """The ``route`` label: the matched path (this service's routes have no path
    parameters, so the label set stays bounded), ``static`` for mounted files, else
    ``unmatched``."""
    route = scope.get("route")
    if route is not None:
        template = str(getattr(route, "path", ""))
        return template if "{" in template else str(scope.get("path", template))
    if "app_root_path" in scope:  # set by a Mount
        return "static"
    return "unmatched"
