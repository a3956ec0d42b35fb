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

__all__ = [
    "CSV_HEADER",
    "CsvError",
    "csv_trajectory",
    "parse_csv",
    "read_csv",
    "rows_trajectory",
    "to_csv",
    "write_csv",
]
