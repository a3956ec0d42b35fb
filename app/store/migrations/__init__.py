"""Alembic's scripts of the store's schema (:mod:`app.store.migrate` runs them)."""
