"""The package's version, below every other module so that any of them may say it."""

__version__ = "0.1.0"
