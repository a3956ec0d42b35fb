"""Prometheus metrics of the service, by ``prometheus_client``; summed over the workers.

- ``pmc_http_requests_total{method, route, status}``: requests answered;
- ``pmc_http_request_duration_seconds{method, route}``: latency histogram (:data:`BUCKETS`);
- ``pmc_http_requests_in_progress``: requests being served now (summed over live workers);
- ``pmc_http_request_samples{route}``: trajectory samples per request (histogram);
- ``pmc_build_info{service_version, library_version}``: 1.

``route`` is the route's path template (``/v1/schedule``, ``/v1/robots/{name}``), ``static``
for the docs assets or ``unmatched``, so that scanners cannot blow up the label set.

With several workers each process has its own counters, and a scrape reaches one of them. So
when ``PROMETHEUS_MULTIPROC_DIR`` names a directory (:func:`app.server.serve` makes one for
``WORKERS`` > 1), every worker writes its values there (prometheus_client's multiprocess
mode) and ``/metrics`` of any worker renders the sum over all of them. Without it (one
process, and every app built in a test) the metrics are this app's own registry.
"""

from __future__ import annotations

import os
from typing import Any

import prometheus_client
from prometheus_client import (
    CollectorRegistry,
    Counter,
    Gauge,
    Histogram,
    generate_latest,
    multiprocess,
)
from starlette.types import Scope

__all__ = [
    "BUCKETS",
    "CONTENT_TYPE",
    "SAMPLE_BUCKETS",
    "Metrics",
    "multiprocess_dir",
    "route_label",
]

#: Upper bounds of the latency histogram (s).
BUCKETS: tuple[float, ...] = (
    0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0,
)  # fmt: skip
#: Upper bounds of the samples-per-request histogram.
SAMPLE_BUCKETS: tuple[float, ...] = (10, 100, 1_000, 3_000, 10_000, 30_000, 100_000)
CONTENT_TYPE = prometheus_client.CONTENT_TYPE_LATEST

# No `_created` series: they double the exposition and nobody here graphs them.
prometheus_client.disable_created_metrics()


def multiprocess_dir() -> str | None:
    """The shared directory of the workers' values, when the service runs several."""
    return os.environ.get("PROMETHEUS_MULTIPROC_DIR") or None


class Metrics:
    """The service's metrics: in the shared directory with several workers, else in a
    registry of this instance's own (so that many apps in one test process do not clash)."""

    def __init__(self, service_version: str, library_version: str) -> None:
        self.multiprocess = multiprocess_dir() is not None
        self._registry = None if self.multiprocess else CollectorRegistry()
        kw: dict[str, Any] = {"registry": self._registry}
        self.requests = Counter(
            "pmc_http_requests",
            "HTTP requests by method, route and status.",
            ["method", "route", "status"],
            **kw,
        )
        self.duration = Histogram(
            "pmc_http_request_duration_seconds",
            "HTTP request latency by route.",
            ["method", "route"],
            buckets=BUCKETS,
            **kw,
        )
        self.in_progress = Gauge(
            "pmc_http_requests_in_progress",
            "HTTP requests being served.",
            multiprocess_mode="livesum",
            **kw,
        )
        self.samples = Histogram(
            "pmc_http_request_samples",
            "Trajectory samples per request, by route.",
            ["route"],
            buckets=SAMPLE_BUCKETS,
            **kw,
        )
        self.build = Gauge(
            "pmc_build_info",
            "Versions of the service and of the library it runs.",
            ["service_version", "library_version"],
            multiprocess_mode="max",
            **kw,
        )
        self.build.labels(service_version, library_version).set(1)
        #: the children of each (method, route, status): 26 -> 14 us a request with workers
        self._children: dict[tuple[str, str, int], tuple[Any, Any]] = {}
        self._samples: dict[str, Any] = {}

    def observe(
        self, method: str, route: str, status: int, seconds: float, samples: int | None = None
    ) -> None:
        key = (method, route, status)
        children = self._children.get(key)
        if children is None:  # labels() checks and looks up its labels on every call
            children = (
                self.requests.labels(method, route, str(status)),
                self.duration.labels(method, route),
            )
            if len(self._children) < 4096:  # the label set is bounded (route_label)
                self._children[key] = children
        children[0].inc()
        children[1].observe(seconds)
        if samples is not None:
            child = self._samples.get(route)
            if child is None:  # only routes that note samples have the series
                child = self._samples[route] = self.samples.labels(route)
            child.observe(samples)

    def render(self) -> bytes:
        """The exposition text: this process's, or every worker's summed."""
        if self._registry is not None:
            return generate_latest(self._registry)
        registry = CollectorRegistry()
        multiprocess.MultiProcessCollector(registry)
        return generate_latest(registry)

    @staticmethod
    def worker_exit() -> None:
        """A worker stops: its live gauges leave the sum (its counters stay in it)."""
        if multiprocess_dir() is not None:
            multiprocess.mark_process_dead(os.getpid())


def route_label(scope: Scope) -> str:
    """The ``route`` label: the matched path template with its router prefix
    (``/v1/robots/{name}``), ``static`` for mounted files, else ``unmatched``."""
    route = scope.get("route")
    path = str(scope.get("path", ""))
    if route is not None:
        # an included router's route knows its template without the prefix: put it back
        template = str(getattr(route, "path", "") or path)
        try:
            rendered = template.format(**scope.get("path_params", {}))
        except (KeyError, IndexError, ValueError):
            return template
        return path[: len(path) - len(rendered)] + template if path.endswith(rendered) else template
    if "app_root_path" in scope:  # set by a Mount
        return "static"
    return "unmatched"
