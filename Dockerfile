# PMC trajectory service. Build and run:
#   docker build -t pmc-service .
#   docker run --rm -p 8000:8000 -e WORKERS=2 -v pmc-data:/data pmc-service
# Robot profiles: a SQLite file in the /data volume by default; several replicas share a
# PostgreSQL instead: -e PMC_DATABASE_URL=postgresql+psycopg://user:pw@host/db
# The install and start steps are docker/service.sh, which CI also runs in a fresh venv.
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    PMC_HOST=0.0.0.0 \
    PMC_PORT=8000 \
    WORKERS=2 \
    PMC_LOG_FORMAT=json \
    PMC_DATA_DIR=/data \
    MALLOC_ARENA_MAX=2

WORKDIR /src
COPY pyproject.toml README.md ./
COPY pmc_core ./pmc_core
COPY app ./app
COPY docker/service.sh /usr/local/bin/pmc-service

RUN pmc-service install /src \
    && rm -rf /src \
    && useradd --system --uid 10001 --user-group --no-create-home --shell /usr/sbin/nologin pmc \
    && mkdir -p /data && chown pmc:pmc /data

# the robot profile store (SQLite) lives here; owned by pmc before it becomes a volume
VOLUME ["/data"]

WORKDIR /tmp
USER pmc
EXPOSE 8000

HEALTHCHECK --interval=30s --timeout=5s --start-period=30s --retries=3 \
    CMD ["pmc-service", "healthcheck"]

CMD ["pmc-service", "start"]
