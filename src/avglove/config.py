"""Reading parameter changes from the command line (``NAME=VALUE``) and from TOML files."""

from __future__ import annotations

import tomllib
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from .core.parameters import GEL_GLOVE, Parameters
from .errors import ConfigError

__all__ = ["parse_assignments", "read_parameter_file", "parameters_from"]


def parse_assignments(items: Iterable[str], option: str = "--set") -> dict[str, float]:
    """Parse ``["m_g3=0.1302", "k_4=1000"]`` into ``{"m_g3": 0.1302, "k_4": 1000.0}``.

    Raises
    ------
    ConfigError
        For an item without ``=``, a value that is not a number, or a name given twice.

    Examples
    --------
    >>> parse_assignments(["k_4=1000", "c_4=0.5"])
    {'k_4': 1000.0, 'c_4': 0.5}
    """
    out: dict[str, float] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ConfigError(f"{option} {item!r} is not NAME=VALUE (e.g. {option} k_4=1000)")
        try:
            value = float(text)
        except ValueError:
            raise ConfigError(f"{option} {name}={text!r}: {text!r} is not a number") from None
        if name in out:
            raise ConfigError(f"{option} names {name!r} twice")
        out[name] = value
    return out


def read_parameter_file(path: str | Path) -> dict[str, float]:
    """Read parameter values from a TOML file.

    The file holds ``NAME = number`` pairs at the top level or in a
    ``[parameters]`` table, with the thesis's symbols as names::

        [parameters]
        m_g3 = 0.1302
        k_4 = 1000

    Raises
    ------
    ConfigError
        If the file cannot be read or parsed, or holds anything else.
    """
    file = Path(path)
    try:
        with file.open("rb") as handle:
            data = tomllib.load(handle)
    except FileNotFoundError:
        raise ConfigError(f"--config {str(file)!r}: no such file") from None
    except IsADirectoryError:
        raise ConfigError(f"--config {str(file)!r} is a directory, not a TOML file") from None
    except OSError as error:
        raise ConfigError(f"--config {str(file)!r} cannot be read: {error.strerror}") from None
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"--config {str(file)!r} is not valid TOML: {error}") from None
    if "parameters" in data:
        extra = sorted(k for k in data if k != "parameters")
        if extra:
            raise ConfigError(f"--config {str(file)!r}: unknown keys {extra} beside [parameters]")
        data = data["parameters"]
        if not isinstance(data, dict):
            raise ConfigError(f"--config {str(file)!r}: 'parameters' must be a table")
    out: dict[str, float] = {}
    for name, value in data.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"--config {str(file)!r}: {name} = {value!r} is not a number")
        out[name] = float(value)
    return out


def parameters_from(
    assignments: Iterable[str] = (), config: str | Path | None = None, base: Parameters = GEL_GLOVE
) -> Parameters:
    """Return ``base`` changed by a TOML file, then by ``NAME=VALUE`` assignments.

    Only the named parameters change (no ties). Unknown names and values out
    of range raise :class:`~avglove.errors.ParameterError`.
    """
    changes: dict[str, Any] = {}
    if config is not None:
        changes.update(read_parameter_file(config))
    changes.update(parse_assignments(assignments))
    return base.replace(**changes)
