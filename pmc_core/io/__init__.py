"""Reading and writing: CSV trajectories (:mod:`.csv`, poses or motor axes), the one JSON
encoding of every result (:mod:`.json`), which the service and the CLI both answer with, and
the encodings of fixed-period setpoints (:mod:`.setpoints`: a JSON page, the cam-table CSV,
the per-axis limits). Waypoints as CSV (:mod:`.points`, ``x,y,z,phi``) are imported from their
module on use: they load the motions (scipy.special)."""

from .csv import (
    CSV_HEADER,
    MOTOR_CSV_HEADER,
    CsvError,
    csv_trajectory,
    motor_csv_trajectory,
    parse_csv,
    parse_motor_csv,
    read_csv,
    read_motor_csv,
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
from .setpoints import (
    DEFAULT_SETPOINT_FIELDS,
    SETPOINT_FIELDS,
    axis_limits_json,
    cam_columns,
    setpoints_json,
    to_cam_csv,
    write_cam_csv,
)

__all__ = [
    "DEFAULT_SETPOINT_FIELDS",
    "MOTOR_CSV_HEADER",
    "SETPOINT_FIELDS",
    "axis_limits_json",
    "cam_columns",
    "motor_csv_trajectory",
    "parse_motor_csv",
    "read_motor_csv",
    "setpoints_json",
    "to_cam_csv",
    "write_cam_csv",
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
