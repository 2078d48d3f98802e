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
    "CompileCacheWarning",
]


class AvgloveError(ValueError):
    """Base class of every error avglove raises for bad input.

    Examples
    --------
    >>> import avglove
    >>> try:
    ...     avglove.GEL_GLOVE.replace(k_6=-1.0)
    ... except avglove.AvgloveError as error:
    ...     isinstance(error, ValueError)
    True
    """


class ParameterError(AvgloveError):
    """A parameter name is unknown or its value is outside its physical range.

    Examples
    --------
    >>> import avglove
    >>> try:
    ...     avglove.GEL_GLOVE.replace(k_66=1.0)
    ... except avglove.ParameterError as error:
    ...     print(str(error).split(";")[0])
    unknown parameter 'k_66'
    """


class ModelError(AvgloveError):
    """A model definition (masses and links) is inconsistent.

    Examples
    --------
    >>> import avglove
    >>> try:
    ...     avglove.GLOVED.index("z_x")
    ... except avglove.ModelError as error:
    ...     print(str(error).split(";")[0])
    dof = 'z_x' is not a DOF or output of model 'gloved'
    """


class FrequencyError(AvgloveError):
    """A frequency, band number or band range is not allowed.

    Examples
    --------
    >>> import avglove
    >>> try:
    ...     avglove.band_numbers("mid")
    ... except avglove.FrequencyError:
    ...     print("refused")
    refused
    """


class SingularSystemError(AvgloveError):
    """The dynamic stiffness matrix is singular at a requested frequency.

    Examples
    --------
    An undamped oscillator on the moving base, excited at its natural frequency:

    >>> import numpy as np
    >>> import avglove
    >>> model = avglove.Model("1-DOF", [avglove.Dof("x", "m")], [avglove.SpringDamper(avglove.BASE, "x", k="k")])
    >>> system = model.assemble({"m": 1.0, "k": (2 * np.pi) ** 2})
    >>> try:
    ...     avglove.harmonic_response(system, [1.0])
    ... except avglove.SingularSystemError:
    ...     print("singular at 1 Hz")
    singular at 1 Hz
    """


class ConfigError(AvgloveError):
    """A configuration file cannot be read or holds something not allowed.

    Examples
    --------
    >>> import avglove
    >>> from avglove.io import read_csv_columns
    >>> try:
    ...     read_csv_columns("no-such-file.csv", ["frequency_hz"])
    ... except avglove.ConfigError as error:
    ...     print(error)
    CSV 'no-such-file.csv': no such file
    """


class CompileCacheWarning(RuntimeWarning):
    """numba found no folder to keep its compiled code in; avglove runs the same, compiling anew.

    Raised as a warning, once per process, where the home folder is missing or not writable and
    ``NUMBA_CACHE_DIR`` names no writable folder (a read-only install, a service account). The
    command line shows it as one line and goes on; setting ``NUMBA_CACHE_DIR`` to a writable folder
    silences it and keeps the compiled code between runs.

    Examples
    --------
    >>> import avglove
    >>> issubclass(avglove.CompileCacheWarning, RuntimeWarning)
    True
    """
