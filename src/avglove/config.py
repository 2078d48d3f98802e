"""Reading parameter changes from the command line (``NAME=VALUE``) and TOML configuration files."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .core.hands import Hand
from .core.parameters import GEL_GLOVE, Parameters
from .errors import ConfigError, ParameterError
from .io import load_toml
from .limits import HAND_ARM_NAMES

__all__ = [
    "parse_assignments",
    "load_toml",
    "read_parameter_file",
    "OptimizeConfig",
    "read_optimize_config",
    "parameters_from",
    "hand_parameters_from",
    "hand_change",
    "as_typed",
]


def parse_assignments(items: Iterable[str], option: str = "--set") -> dict[str, float]:
    """Parse ``["m_g3=0.1302", "k_4=1000"]`` into ``{"m_g3": 0.1302, "k_4": 1000.0}``.

    Parameters
    ----------
    items : iterable of str
        ``NAME=VALUE`` strings.
    option : str, default "--set"
        The option that gave them, as messages give it.

    Returns
    -------
    dict of str to float
        The values by name.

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


def _numbers(table: Any, where: str) -> dict[str, float]:
    if not isinstance(table, dict):
        raise ConfigError(f"{where} must be a table of NAME = number")
    out: dict[str, float] = {}
    for name, value in table.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where}: {name} = {value!r} is not a number")
        out[name] = float(value)
    return out


def read_parameter_file(path: str | Path) -> dict[str, float]:
    """Read parameter values from a TOML file.

    The file holds ``NAME = number`` pairs at the top level or in a
    ``[parameters]`` table, with the thesis's symbols as names::

        [parameters]
        m_g3 = 0.1302
        k_4 = 1000

    Parameters
    ----------
    path : path
        The TOML file.

    Returns
    -------
    dict of str to float
        The values by name.

    Raises
    ------
    ConfigError
        If the file cannot be read or parsed, or holds anything else.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "glove.toml").write_text("[parameters]\\nm_g3 = 0.1302\\n")
    >>> read_parameter_file(folder / "glove.toml")
    {'m_g3': 0.1302}
    """
    data = load_toml(path)
    where = f"--config {str(path)!r}"
    if "parameters" in data:
        extra = sorted(k for k in data if k != "parameters")
        if extra:
            raise ConfigError(f"{where}: unknown keys {extra} beside [parameters]")
        return _numbers(data["parameters"], f"{where} [parameters]")
    return _numbers(data, where)


@dataclass(frozen=True)
class OptimizeConfig:
    """What an ``avglove optimize --config`` file may set (all optional).

    ``pop``, ``generations``, ``seed``, ``checkpoint_every``, ``stop_window`` (integers);
    ``stop_tolerance`` (a number);
    ``[parameters]`` (fixed parameters changed from the gel glove);
    ``[variables]`` (``NAME = [lower, upper]``, replacing the nine of Sec. 5.2);
    ``[ranges]`` (``NAME = [first_band, last_band]``, extra named ranges);
    ``[reference_points]`` (``NAME = [T_pw, T_fw]``, hypervolume reference per range).

    Attributes
    ----------
    settings : dict of str to int or float
        ``pop``, ``generations``, ``seed``, ``checkpoint_every``, ``stop_window``, ``stop_tolerance``
        as given.
    parameters : dict of str to float
        The fixed parameters changed from the gel glove.
    variables : dict of str to (float, float) or None
        The design variables and their bounds; ``None``: the nine of Sec. 5.2.
    ranges : dict of str to (int, int)
        Extra named band ranges.
    reference_points : dict of str to (float, float)
        Hypervolume reference points per range.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "run.toml").write_text("pop = 50\\n[parameters]\\nk_s = 1000\\n")
    >>> config = read_optimize_config(folder / "run.toml")
    >>> config.settings, config.parameters, config.variables
    ({'pop': 50}, {'k_s': 1000.0}, None)
    """

    settings: dict[str, int | float] = field(default_factory=dict)
    parameters: dict[str, float] = field(default_factory=dict)
    variables: dict[str, tuple[float, float]] | None = None
    ranges: dict[str, tuple[int, int]] = field(default_factory=dict)
    reference_points: dict[str, tuple[float, float]] = field(default_factory=dict)


_OPTIMIZE_INTEGERS = ("pop", "generations", "seed", "checkpoint_every", "stop_window")
_OPTIMIZE_NUMBERS = ("stop_tolerance",)
_OPTIMIZE_TABLES = ("parameters", "variables", "ranges", "reference_points")


def read_optimize_config(path: str | Path) -> OptimizeConfig:
    """Read an ``avglove optimize`` configuration file (see :class:`OptimizeConfig`).

    Parameters
    ----------
    path : path
        The TOML file.

    Returns
    -------
    OptimizeConfig
        What it sets.

    Raises
    ------
    ConfigError
        If the file cannot be read or parsed, or holds an unknown key or a bad value.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "run.toml").write_text("[ranges]\\nbelow_low = [3, 6]\\n")
    >>> read_optimize_config(folder / "run.toml").ranges
    {'below_low': (3, 6)}
    """
    data = load_toml(path)
    where = f"--config {str(path)!r}"
    unknown = sorted(set(data) - set(_OPTIMIZE_INTEGERS) - set(_OPTIMIZE_NUMBERS) - set(_OPTIMIZE_TABLES))
    if unknown:
        allowed = ", ".join(_OPTIMIZE_INTEGERS + _OPTIMIZE_NUMBERS + _OPTIMIZE_TABLES)
        raise ConfigError(f"{where}: unknown keys {unknown}; allowed: {allowed}")
    settings = {}
    for key in _OPTIMIZE_INTEGERS:
        if key in data:
            value = data[key]
            if isinstance(value, bool) or not isinstance(value, int):
                raise ConfigError(f"{where}: {key} = {value!r} is not an integer")
            settings[key] = value
    for key in _OPTIMIZE_NUMBERS:
        if key in data:
            value = data[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ConfigError(f"{where}: {key} = {value!r} is not a finite number")
            settings[key] = float(value)

    def pairs(key: str, kind: type) -> dict[str, tuple[Any, Any]]:
        table = data.get(key, {})
        if not isinstance(table, dict):
            raise ConfigError(f"{where}: {key} must be a table")
        out = {}
        for name, pair in table.items():
            ok = (
                isinstance(pair, list)
                and len(pair) == 2
                and all(
                    isinstance(v, kind if kind is int else (int, float)) and not isinstance(v, bool)
                    for v in pair
                )
            )
            if not ok:
                what = "two integers" if kind is int else "two numbers"
                raise ConfigError(f"{where} [{key}]: {name} = {pair!r} must be {what} [a, b]")
            out[name] = (kind(pair[0]), kind(pair[1]))
        return out

    return OptimizeConfig(
        settings=settings,
        parameters=_numbers(data.get("parameters", {}), f"{where} [parameters]"),
        variables=pairs("variables", float) if "variables" in data else None,
        ranges=pairs("ranges", int),
        reference_points=pairs("reference_points", float),
    )


def parameters_from(
    assignments: Iterable[str] = (), config: str | Path | None = None, base: Parameters = GEL_GLOVE
) -> Parameters:
    """Return ``base`` changed by a TOML file, then by ``NAME=VALUE`` assignments.

    Only the named parameters change (no ties). Unknown names and values out
    of range raise :class:`~avglove.errors.ParameterError`.

    Parameters
    ----------
    assignments : iterable of str
        ``NAME=VALUE`` items (``--set``), applied last.
    config : path, optional
        A TOML parameter file (``--config``, :func:`read_parameter_file`).
    base : Parameters, default GEL_GLOVE
        The set changed.

    Returns
    -------
    Parameters
        The changed set.

    Examples
    --------
    >>> parameters_from(["k_4=1000"]).k_4
    1000.0
    """
    params = base
    if config is not None:
        try:
            params = params.replace(**read_parameter_file(config))
        except ParameterError as error:
            raise ParameterError(f"--config {str(config)!r}: {error}") from None
    items = list(assignments)
    typed = as_typed(items)
    for name, value in parse_assignments(items).items():
        try:
            params = params.replace(**{name: value})
        except ParameterError as error:
            raise ParameterError(f"{typed[name]}: {error}") from None
    return params


def as_typed(items: Iterable[str], option: str = "--set") -> dict[str, str]:
    """Each ``NAME=VALUE`` item by its name, as a message gives it back: the option and the item as typed.

    Parameters
    ----------
    items : iterable of str
        ``NAME=VALUE`` items.
    option : str, default "--set"
        The option that gave them.

    Returns
    -------
    dict of str to str

    Examples
    --------
    >>> as_typed([" k_4=1e3"])
    {'k_4': '--set k_4=1e3'}
    """
    return {item.partition("=")[0].strip(): f"{option} {item.strip()}" for item in items}


def hand_parameters_from(
    hand: Hand,
    assignments: Iterable[str] = (),
    config: str | Path | None = None,
    base: Parameters = GEL_GLOVE,
) -> tuple[Hand, Parameters]:
    """The hand and the parameter set, each changed by the TOML file and the ``NAME=VALUE`` assignments.

    A name the hand reads changes the hand (:meth:`~avglove.core.hands.Hand.replace`); any other
    changes the parameter set (the glove's and the steering wheel's symbols). A hand that takes the
    parameter set's values (the thesis's) is returned as it is, with :func:`parameters_from`'s set.
    A hand-arm symbol of the thesis's hand that this hand does not read is refused, not ignored.

    Parameters
    ----------
    hand : Hand
        The hand changed.
    assignments : iterable of str
        ``NAME=VALUE`` items (``--set``), applied last.
    config : path, optional
        A TOML parameter file (``--config``).
    base : Parameters, default GEL_GLOVE
        The parameter set changed.

    Returns
    -------
    (Hand, Parameters)

    Examples
    --------
    >>> from avglove.core.hands import hand_preset
    >>> hand, params = hand_parameters_from(hand_preset("dong2013-x"), ["K0=2000", "k_4=900"])
    >>> hand.values["K0"], params.k_4
    (2000.0, 900.0)
    """
    if hand.takes_parameter_set:
        return hand, parameters_from(assignments, config, base)
    items = list(assignments)
    typed = as_typed(items)
    changes: list[tuple[str, float, str]] = []
    if config is not None:
        where = f"--config {str(config)!r}"
        changes += [(name, value, where) for name, value in read_parameter_file(config).items()]
    changes += [(name, value, typed[name]) for name, value in parse_assignments(items).items()]
    params = base
    for name, value, where in changes:
        try:
            hand, params = hand_change(hand, params, name, value)
        except ParameterError as error:
            raise ParameterError(f"{where}: {error}") from None
    return hand, params


def hand_change(hand: Hand, params: Parameters, name: str, value: float) -> tuple[Hand, Parameters]:
    """One ``NAME = value`` applied where it belongs: to the hand if it reads ``name``, else to the set.

    A hand that takes the parameter set's values (the thesis's) leaves every name to the set; for another
    hand, a symbol of the thesis's hand it does not read is refused (:class:`ParameterError`).

    Parameters
    ----------
    hand : Hand
    params : Parameters
    name : str
    value : float

    Returns
    -------
    (Hand, Parameters)

    Examples
    --------
    >>> from avglove.core.hands import hand_preset
    >>> hand, params = hand_change(hand_preset("dong2007-grip"), GEL_GLOVE, "k1", 4000.0)
    >>> hand.values["k1"], params is GEL_GLOVE
    (4000.0, True)
    """
    if hand.takes_parameter_set:
        return hand, params.replace(**{name: value})
    if name in hand.symbols:
        return hand.replace(**{name: value}), params
    if name in HAND_ARM_NAMES:
        raise ParameterError(
            f"hand {hand.name!r} does not use {name!r} (a symbol of the thesis's hand); "
            f"its parameters: {', '.join(hand.symbols)}"
        )
    return hand, params.replace(**{name: value})
