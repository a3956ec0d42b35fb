"""Reading and writing: CSV trajectories (:mod:`.csv`) and the one JSON encoding of every
result (:mod:`.json`), which the service and the CLI both answer with."""

from .csv import (
    CSV_HEADER,
    CsvError,
    csv_trajectory,
    parse_csv,
    read_csv,
    rows_trajectory,
    to_csv,
    write_csv,
)
from .json import (
    comparison_json,
    cycle_time_json,
    plain,
    schedule_json,
    simulation_json,
)

__all__ = [
    "comparison_json",
    "cycle_time_json",
    "plain",
    "schedule_json",
    "simulation_json",
    "CSV_HEADER",
    "CsvError",
    "csv_trajectory",
    "parse_csv",
    "read_csv",
    "rows_trajectory",
    "to_csv",
    "write_csv",
]
