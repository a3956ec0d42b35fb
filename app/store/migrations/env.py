"""Alembic's environment of the store: online only, on the connection
:func:`app.store.migrate.migrate` hands over (inside its transaction)."""

from __future__ import annotations

from alembic import context

from app.store.schema import metadata

connection = context.config.attributes["connection"]
context.configure(connection=connection, target_metadata=metadata, render_as_batch=True)
with context.begin_transaction():  # the caller's transaction: nothing of its own
    context.run_migrations()
