"""The robot profiles: one row per name, one immutable row per revision.

Revision ID: 0001
Revises:
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0001"
down_revision = None
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        "robots",
        sa.Column("name", sa.String(64), primary_key=True),
        sa.Column("latest_revision", sa.Integer, nullable=False),
        sa.Column("deleted", sa.Boolean, nullable=False),
        sa.Column("updated_at", sa.DateTime(timezone=True), nullable=False),
    )
    op.create_table(
        "robot_revisions",
        sa.Column("name", sa.String(64), sa.ForeignKey("robots.name"), nullable=False),
        sa.Column("revision", sa.Integer, nullable=False),
        sa.Column("parameters", sa.Text, nullable=False),
        sa.Column("sha256", sa.String(64), nullable=False),
        sa.Column("description", sa.Text, nullable=False),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        sa.PrimaryKeyConstraint("name", "revision", name="robot_revisions_pk"),
    )


def downgrade() -> None:
    op.drop_table("robot_revisions")
    op.drop_table("robots")
