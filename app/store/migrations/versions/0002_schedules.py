"""The stored schedules: one row per content-addressed id, the result as binary.

Revision ID: 0002
Revises: 0001
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0002"
down_revision = "0001"
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        "schedules",
        sa.Column("id", sa.String(32), primary_key=True),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        sa.Column("label", sa.String(64), nullable=True),
        sa.Column("robot_name", sa.String(64), nullable=True),
        sa.Column("robot_revision", sa.Integer, nullable=True),
        sa.Column("robot_sha256", sa.String(64), nullable=False),
        sa.Column("library_version", sa.String(32), nullable=False),
        sa.Column("request", sa.Text, nullable=False),
        sa.Column("summary", sa.Text, nullable=False),
        sa.Column("meta", sa.Text, nullable=False),
        sa.Column("result", sa.LargeBinary, nullable=False),
        sa.Column("result_bytes", sa.Integer, nullable=False),
    )
    op.create_index("schedules_created", "schedules", ["created_at", "id"])
    op.create_index("schedules_robot", "schedules", ["robot_name", "created_at"])
    op.create_index("schedules_label", "schedules", ["label"])


def downgrade() -> None:
    op.drop_table("schedules")
