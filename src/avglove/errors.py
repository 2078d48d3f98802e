"""Exceptions raised by avglove.

Every error a user can cause is an :class:`AvgloveError`, a subclass of
:class:`ValueError`, whose message is one line naming the argument, the value
and what is allowed.
"""

from __future__ import annotations

__all__ = [
    "AvgloveError",
    "ParameterError",
    "ModelError",
    "FrequencyError",
    "SingularSystemError",
    "ConfigError",
]


class AvgloveError(ValueError):
    """Base class of every error avglove raises for bad input."""


class ParameterError(AvgloveError):
    """A parameter name is unknown or its value is outside its physical range."""


class ModelError(AvgloveError):
    """A model definition (masses and links) is inconsistent."""


class FrequencyError(AvgloveError):
    """A frequency, band number or band range is not allowed."""


class SingularSystemError(AvgloveError):
    """The dynamic stiffness matrix is singular at a requested frequency."""


class ConfigError(AvgloveError):
    """A configuration file cannot be read or holds something not allowed."""
