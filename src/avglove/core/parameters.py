"""The hand-arm, glove and steering-wheel parameters, named by the thesis's symbols.

A :class:`Parameters` is immutable. Each value is a float or an array; arrays
broadcast against one another and give the parameter set a *batch shape*
(for example ``(n_designs,)``), which every solver carries as leading axes.
Variants are made with :meth:`Parameters.replace`, which changes exactly the
named parameters, or :meth:`Parameters.replace_tied`, which also moves the
partners of the thesis's Sec. 4.1 ties (``m_g2 = m_g1`` ...).

Validation raises :class:`~avglove.errors.ParameterError`: masses must be
finite and > 0, stiffness and damping finite and >= 0, names must be known,
and no value may exceed :data:`PHYSICAL_MAX` (a ceiling far above any hand,
glove or wheel, below which every solve stays finite in double precision).
"""

from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ParameterError
from ..limits import HAND_ARM_NAMES
from ..thesis import thesis_values

__all__ = [
    "Parameters",
    "GEL_GLOVE",
    "TIES",
    "PARAMETER_NAMES",
    "HAND_ARM_NAMES",
    "GLOVE_NAMES",
    "parameter_kind",
    "parameter_unit",
    "PHYSICAL_MAX",
    "KIND_UNITS",
    "physical_value",
    "as_values",
]

KIND_UNITS = {
    "mass": "kg",
    "stiffness": "N/m",
    "damping": "N s/m",
    "inertance": "kg",
    "cubic stiffness": "N/m^3",
}
"""The SI unit of each kind of parameter."""

PHYSICAL_MAX = {"mass": 1e4, "stiffness": 1e15, "damping": 1e12, "inertance": 1e4, "cubic stiffness": 1e20}
"""The largest value of each kind accepted: 10 t, 1e15 N/m, 1e12 N s/m; an inerter's 10 t and a cubic
spring's 1e20 N/m^3 (its force stays finite to the last digit over any stroke the models reach)."""


def _p(kind: str, doc: str) -> Any:
    return field(metadata={"kind": kind, "unit": KIND_UNITS[kind], "doc": doc})


@dataclass(frozen=True, eq=False)
class Parameters:
    """Physical parameters of the hand-arm system, the glove and the steering wheel.

    All values are SI: masses in kg, stiffness in N/m, damping in N s/m.
    A value may be an array; all arrays broadcast to :attr:`batch_shape`.

    Parameters
    ----------
    m_0, m_p, m_f, m_tp, m_tf : float or array_like
        Arm (fore-arm and upper arm), palm-wrist, finger, palm tissue and
        finger tissue masses (kg).
    m_g1, m_g2, m_g3, m_g4, m_g5, m_g6 : float or array_like
        Glove masses (kg): ``m_g1`` on the finger side and ``m_g2`` on the palm
        side of the back layer, ``m_g3``/``m_g4`` at the finger/palm tissue,
        ``m_g5``/``m_g6`` on the handle.
    m_H : float or array_like
        Steering-wheel handle mass (kg).
    k_0, k_w, k_1, k_2, k_3, k_4, k_5, k_6, k_7, k_s : float or array_like
        Stiffnesses (N/m): shoulder-trunk, wrist-arm, hand-arm links ``k_1..k_3``,
        glove links ``k_4..k_7`` and the steering column's rubber pad ``k_s``.
    c_0, c_w, c_1, c_2, c_3, c_4, c_5, c_6, c_7, c_s : float or array_like
        Viscous damping coefficients (N s/m), paired with the stiffnesses.

    Raises
    ------
    ParameterError
        If a value is not finite, a mass is not > 0, a stiffness or damping is
        negative, or the array shapes do not broadcast.

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> GEL_GLOVE.k_6
    454779.0
    >>> stiffer = GEL_GLOVE.replace(k_6=1e6)
    >>> stiffer.k_6, stiffer.k_7
    (1000000.0, 454779.0)
    >>> GEL_GLOVE.replace(k_6=[1e5, 1e6]).batch_shape
    (2,)
    """

    m_0: Any = _p("mass", "lumped fore-arm and upper-arm mass")
    m_p: Any = _p("mass", "palm-wrist mass")
    m_f: Any = _p("mass", "finger mass")
    m_tp: Any = _p("mass", "palm tissue and skin mass")
    m_tf: Any = _p("mass", "finger tissue and skin mass")
    m_g1: Any = _p("mass", "glove mass at the finger, back layer")
    m_g2: Any = _p("mass", "glove mass at the palm, back layer")
    m_g3: Any = _p("mass", "glove mass at the finger tissue")
    m_g4: Any = _p("mass", "glove mass at the palm tissue")
    m_g5: Any = _p("mass", "glove mass on the handle, finger side")
    m_g6: Any = _p("mass", "glove mass on the handle, palm side")
    m_H: Any = _p("mass", "steering-wheel handle mass")
    k_0: Any = _p("stiffness", "trunk to arm")
    k_w: Any = _p("stiffness", "arm to palm-wrist")
    k_1: Any = _p("stiffness", "palm-wrist to fingers (carpal and metacarpal bones)")
    k_2: Any = _p("stiffness", "fingers to finger tissue")
    k_3: Any = _p("stiffness", "palm-wrist to palm tissue")
    k_4: Any = _p("stiffness", "glove back layer, palm to fingers")
    k_5: Any = _p("stiffness", "glove, palm tissue to finger tissue")
    k_6: Any = _p("stiffness", "glove, finger tissue to handle")
    k_7: Any = _p("stiffness", "glove, palm tissue to handle")
    k_s: Any = _p("stiffness", "steering-column rubber pad, handle to base")
    c_0: Any = _p("damping", "trunk to arm")
    c_w: Any = _p("damping", "arm to palm-wrist")
    c_1: Any = _p("damping", "palm-wrist to fingers")
    c_2: Any = _p("damping", "fingers to finger tissue")
    c_3: Any = _p("damping", "palm-wrist to palm tissue")
    c_4: Any = _p("damping", "glove back layer, palm to fingers")
    c_5: Any = _p("damping", "glove, palm tissue to finger tissue")
    c_6: Any = _p("damping", "glove, finger tissue to handle")
    c_7: Any = _p("damping", "glove, palm tissue to handle")
    c_s: Any = _p("damping", "steering-column rubber pad, handle to base")

    def __post_init__(self) -> None:
        shapes = []
        for f in dataclasses.fields(self):
            value = _checked_value(f.name, getattr(self, f.name))
            object.__setattr__(self, f.name, value)
            shapes.append(np.shape(value))
        try:
            np.broadcast_shapes(*shapes)
        except ValueError:
            described = ", ".join(
                f"{f.name}{np.shape(getattr(self, f.name))}"
                for f in dataclasses.fields(self)
                if np.ndim(getattr(self, f.name))
            )
            raise ParameterError(
                f"parameter arrays do not broadcast to one batch shape: {described}"
            ) from None

    # -- mapping-like access ---------------------------------------------------
    @classmethod
    def names(cls) -> tuple[str, ...]:
        """Return every parameter symbol, in the thesis's order."""
        return PARAMETER_NAMES

    def __getitem__(self, name: str) -> Any:
        _check_name(name)
        return getattr(self, name)

    def __iter__(self) -> Iterator[str]:
        return iter(PARAMETER_NAMES)

    def __len__(self) -> int:
        return len(PARAMETER_NAMES)

    def as_dict(self) -> dict[str, Any]:
        """Return ``{symbol: value}`` for every parameter."""
        return {name: getattr(self, name) for name in PARAMETER_NAMES}

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """The broadcast shape of all values; ``()`` for a single design."""
        return np.broadcast_shapes(*(np.shape(getattr(self, n)) for n in PARAMETER_NAMES))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Parameters):
            return NotImplemented
        return all(np.array_equal(getattr(self, n), getattr(other, n)) for n in PARAMETER_NAMES)

    __hash__ = None  # type: ignore[assignment]

    # -- variants --------------------------------------------------------------
    def replace(self, **changes: Any) -> Parameters:
        """Return a copy with exactly the named parameters changed.

        Parameters
        ----------
        **changes
            ``symbol=value`` pairs; values are floats or arrays.

        Raises
        ------
        ParameterError
            For an unknown symbol or a value outside its physical range.

        Examples
        --------
        >>> from avglove import GEL_GLOVE
        >>> GEL_GLOVE.replace(m_g3=0.1302).m_g4
        0.0651
        """
        for name in changes:
            _check_name(name)
        return dataclasses.replace(self, **changes)

    def replace_tied(self, **changes: Any) -> Parameters:
        """Return a copy with the named parameters and their tied partners changed.

        The ties are those of the thesis's Sec. 4.1 (:data:`TIES`):
        ``m_g2 = m_g1``, ``m_g4 = m_g3``, ``m_g6 = m_g5``, ``k_7 = k_6``,
        ``c_7 = c_6``. Naming either member of a pair sets both.

        Examples
        --------
        >>> from avglove import GEL_GLOVE
        >>> p = GEL_GLOVE.replace_tied(k_6=1e5)
        >>> p.k_6, p.k_7
        (100000.0, 100000.0)
        """
        for name in changes:
            _check_name(name)
        expanded = dict(changes)
        for name, value in changes.items():
            for member in _tie_group(name):
                expanded.setdefault(member, value)
        return self.replace(**expanded)

    # -- presets ---------------------------------------------------------------
    @classmethod
    def gel_glove(cls) -> Parameters:
        """Return the gel-filled glove of Table 4.1 with the Sec. 4.1 ties explicit."""
        values = thesis_values()
        table = {k: float(v) for k, v in values["table_4_1_gel_glove"].items()}
        for tied, source in values["table_4_1_ties"].items():
            table[tied] = table[source]
        return cls(**table)


def _checked_value(name: str, value: Any) -> Any:
    return physical_value(name, value, _KINDS[name])


def as_values(values: Mapping[str, Any]) -> dict[str, Any]:
    """A parameter set or any mapping of symbols to values as a plain ``dict`` (a copy).

    :class:`Parameters` reads like a mapping (``params[name]``, ``for name in params``) but is not one that
    ``dict()`` takes; where values are added to a set (a design's variables, a hand's own values) this is the
    one way to copy it.

    Parameters
    ----------
    values : Parameters or mapping
        The values by symbol.

    Returns
    -------
    dict

    Examples
    --------
    >>> as_values(GEL_GLOVE)["k_s"] == GEL_GLOVE.k_s, as_values({"k": 1.0})
    (True, {'k': 1.0})
    """
    if isinstance(values, Parameters):
        return values.as_dict()
    return {name: values[name] for name in values}


def physical_value(
    name: str, value: Any, kind: str, *, positive: bool | None = None, infinite: str = ""
) -> Any:
    """``value`` checked against the physical range of its ``kind``: finite, ``> 0`` for a mass, ``>= 0``
    otherwise, and at most :data:`PHYSICAL_MAX`.

    Every parameter object checks its values here (the hand-arm model's, an absorber's, a tool's).

    Parameters
    ----------
    name : str
        The parameter's symbol, as the message names it.
    value : float or array_like
        Its value (an array: a batch of designs).
    kind : {"mass", "stiffness", "damping", "inertance", "cubic stiffness"}
        Its kind.
    positive : bool, optional
        Whether 0 is refused (default: for a mass only).
    infinite : str
        Where ``inf`` is allowed, what it means (``"a handle bolted on"``); empty: not allowed.

    Returns
    -------
    float or ndarray
        The value as a float, or a read-only float array.

    Raises
    ------
    ParameterError
        Naming the symbol, the value and the range of its kind.

    Examples
    --------
    >>> physical_value("k_a", 1e3, "stiffness")
    1000.0
    >>> physical_value("m_a", 0.0, "mass")
    Traceback (most recent call last):
    ...
    avglove.errors.ParameterError: m_a = 0.0 is outside its physical range: a mass must be > 0 and <= 10000 kg
    """
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} = {value!r} is not a number") from None
    bolted = bool(infinite) and array.ndim == 0 and array == np.inf
    if not bolted and not np.all(np.isfinite(array)):
        raise ParameterError(f"{name} = {_show(array)} is not finite; a {kind} must be finite")
    ceiling = PHYSICAL_MAX[kind]
    if kind == "mass" if positive is None else positive:
        bad = (array <= 0) | (array > ceiling)
        allowed = f"> 0 and <= {ceiling:g} {KIND_UNITS[kind]}"
    else:
        bad = (array < 0) | (array > ceiling)
        allowed = f">= 0 and <= {ceiling:g} {KIND_UNITS[kind]}"
    if np.any(bad) and not bolted:
        shown = _show(array[bad].flat[0]) if array.ndim else _show(array)
        or_inf = f" (or inf for {infinite})" if infinite else ""
        raise ParameterError(
            f"{name} = {shown} is outside its physical range: a {kind} must be {allowed}{or_inf}"
        )
    if array.ndim == 0:
        return float(array)
    array.setflags(write=False)
    return array


def _show(value: Any) -> str:
    array = np.asarray(value)
    if array.ndim == 0:
        return repr(float(array))
    return f"array of shape {array.shape}"


def _check_name(name: str) -> None:
    if name not in _KINDS:
        close = difflib.get_close_matches(name, PARAMETER_NAMES, n=3)
        hint = (
            f"; did you mean {', '.join(close)}?"
            if close
            else f"; the names are the thesis's symbols: {', '.join(PARAMETER_NAMES)} (avglove params lists "
            "them with units and bounds)"
        )
        raise ParameterError(f"unknown parameter {name!r}{hint}")


def parameter_kind(name: str) -> str:
    """Return ``"mass"``, ``"stiffness"`` or ``"damping"`` for a parameter symbol.

    Parameters
    ----------
    name : str
        A parameter symbol of :data:`PARAMETER_NAMES`.

    Returns
    -------
    str
        Its kind.

    Raises
    ------
    ParameterError
        For an unknown symbol.

    Examples
    --------
    >>> parameter_kind("c_7")
    'damping'
    """
    _check_name(name)
    return _KINDS[name]


def parameter_unit(name: str) -> str:
    """Return the SI unit of a parameter symbol: ``"kg"``, ``"N/m"`` or ``"N s/m"``.

    Parameters
    ----------
    name : str
        A parameter symbol (``m_*``, ``k_*``, ``c_*``).

    Returns
    -------
    str
        Its unit.

    Examples
    --------
    >>> parameter_unit("k_s")
    'N/m'
    """
    return KIND_UNITS[parameter_kind(name)]


def _tie_group(name: str) -> tuple[str, ...]:
    for source, tied in TIES.items():
        if name in (source, tied):
            return (source, tied)
    return (name,)


_FIELDS = dataclasses.fields(Parameters)
PARAMETER_NAMES: tuple[str, ...] = tuple(f.name for f in _FIELDS)
"""Every parameter symbol, in the thesis's order."""
_KINDS: Mapping[str, str] = {f.name: f.metadata["kind"] for f in _FIELDS}

TIES: Mapping[str, str] = {source: tied for tied, source in thesis_values()["table_4_1_ties"].items()}
"""The Sec. 4.1 ties as ``{source: tied}``: ``{"m_g1": "m_g2", ...}``."""

GLOVE_NAMES: tuple[str, ...] = tuple(
    n for n in PARAMETER_NAMES if n.startswith("m_g") or n in {f"{p}_{i}" for p in "kc" for i in (4, 5, 6, 7)}
)
"""The glove's own parameters: ``m_g1..m_g6``, ``k_4..k_7``, ``c_4..c_7``."""


GEL_GLOVE: Parameters = Parameters.gel_glove()
"""The gel-filled glove of Table 4.1, with ``m_g2, m_g4, m_g6, k_7, c_7`` explicit."""
