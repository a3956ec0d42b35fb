"""The PMC scheduling service: FastAPI over :mod:`pmc_core` (conversion and validation only)."""

__all__ = ["__version__"]

__version__ = "0.1.0"
