"""Service settings, read from the environment (prefix ``PMC_``) by pydantic-settings."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Literal

from pydantic import AliasChoices, Field, SecretStr, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

__all__ = ["Settings", "get_settings"]


class Settings(BaseSettings):
    """Every knob of the service; each one is an environment variable ``PMC_<NAME>``.

    ``WORKERS`` (without prefix) is accepted too, the usual name in container images.
    """

    model_config = SettingsConfigDict(env_prefix="PMC_", extra="ignore", frozen=True)

    host: str = Field(default="127.0.0.1", description="interface uvicorn binds to")
    port: int = Field(default=8000, ge=0, le=65535, description="TCP port")
    workers: int = Field(
        default=1,
        ge=1,
        le=64,
        validation_alias=AliasChoices("PMC_WORKERS", "WORKERS"),
        description="uvicorn worker processes",
    )
    max_samples: int = Field(
        default=100_000, ge=5, description="most samples a trajectory may have"
    )
    max_body_bytes: int = Field(
        default=16 * 1024 * 1024,
        ge=1024,
        description="largest request body (bytes); larger gets 413",
    )
    cors_origins: str = Field(
        default="",
        description="allowed CORS origins, comma separated ('*' for any); empty: no CORS",
    )
    access_log: bool = Field(
        default=True, description="log one line per request (logger pmc.access)"
    )
    log_format: Literal["json", "text"] = Field(
        default="text",
        description="log lines: one JSON object per line (the Docker image's) or plain text",
    )
    telemetry: bool = Field(
        default=True,
        description="request ids, access log and metrics; off only to measure what they cost",
    )
    log_level: Literal["critical", "error", "warning", "info", "debug", "trace"] = "info"
    api_key: SecretStr | None = Field(
        default=None, description="when set, every /v1 route needs header X-API-Key with this value"
    )

    data_dir: Path = Field(
        default=Path("data"),
        description="directory of the default SQLite database (pmc.sqlite3); created on start",
    )
    database_url: str | None = Field(
        default=None,
        description="SQLAlchemy URL of the robot profile store, e.g. "
        "postgresql+psycopg://user:pw@host/db (several replicas share it); "
        "default: SQLite file data_dir/pmc.sqlite3",
    )

    schedule_max: int = Field(
        default=1000,
        ge=1,
        description="most stored schedules (POST /v1/schedules); beyond it the oldest "
        "unlabelled ones leave first",
    )
    schedule_ttl: float = Field(
        default=30 * 86400.0,
        ge=0.0,
        description="seconds an unlabelled stored schedule is kept (default 30 days; 0: "
        "until schedule_max pushes it out); labelled ones stay until deleted",
    )

    @field_validator("database_url", mode="after")
    @classmethod
    def _empty_url_is_none(cls, value: str | None) -> str | None:
        return value or None

    @field_validator("api_key", mode="after")
    @classmethod
    def _empty_key_is_none(cls, value: SecretStr | None) -> SecretStr | None:
        if value is not None and not value.get_secret_value():
            return None
        return value

    @property
    def cors_origin_list(self) -> list[str]:
        """``cors_origins`` split at commas."""
        return [v.strip() for v in self.cors_origins.split(",") if v.strip()]

    @property
    def database(self) -> str:
        """The store's URL: ``database_url``, or the SQLite file under ``data_dir``."""
        if self.database_url:
            return self.database_url
        return f"sqlite:///{(self.data_dir / 'pmc.sqlite3').as_posix()}"

    @property
    def docs_url(self) -> str:
        host = "127.0.0.1" if self.host in ("0.0.0.0", "::", "") else self.host
        return f"http://{host}:{self.port}/docs"


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    """The process's settings (cached; tests pass their own to ``create_app``)."""
    return Settings()
