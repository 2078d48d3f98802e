"""Hand-arm models as data: the thesis's and published ones, and a hand from a TOML file.

A :class:`Hand` is a lumped driving-point model of the hand and arm alone: free masses (DOFs) and
links between them, the ground (the trunk) and the two skin contacts, ``palm_skin`` and
``finger_skin``. The skin masses move with the handle, as in the driving-point models of Dong and
co-workers (and as the thesis's handle row ``m_tf + m_tp + m_H`` counts them), so a link to a skin
contact is a link to the handle.

From one hand three models are built, none typed by hand:

- :attr:`Hand.model`: the hand alone, its skin contacts moving with the prescribed handle (the
  base); its driving-point impedance is :func:`avglove.metrics.impedance.driving_point`.
- :attr:`Hand.ungloved`: the hand on the steering wheel's handle ``z_H`` (mass: the skin masses and
  ``m_H``), the handle on the column pad ``(k_s, c_s)``, excited by the base (Fig. 3.1a).
- :attr:`Hand.gloved`: the glove's layers between the skin and the handle, as the thesis puts them
  on its hand (Fig. 3.1b): the back layer's masses ``m_g1``, ``m_g2`` join the finger and palm masses,
  the skin contacts become the DOFs ``z_tp`` (``+ m_g4``) and ``z_tf`` (``+ m_g3``), the glove's links
  ``k_4`` (palm-fingers, beside the hand's own link), ``k_5`` (``z_tp - z_tf``), ``k_6``
  (``z_tf - z_H``) and ``k_7`` (``z_tp - z_H``) join them, and ``m_g5 + m_g6`` join the handle.

For the thesis's hand the two coupled models are :data:`~avglove.core.handarm.UNGLOVED` and
:data:`~avglove.core.handarm.GLOVED` themselves (a test checks that the builder gives them), so
every output on the thesis's hand is what it was. The outputs ``palm`` and ``finger`` read the
hand's palm and finger masses.

A hand file is TOML::

    name = "my-hand"
    axis = "z_h"                     # x_h, y_h or z_h
    palm = "z_1"                     # the palm-side free mass
    finger = "z_2"                   # the finger-side free mass
    palm_skin = ["M3"]               # the palm skin's mass symbols
    finger_skin = ["M4"]
    [values]                         # SI: kg, N/m, N s/m
    M1 = 1.4
    ...
    [[dofs]]
    name = "z_1"
    mass = ["M1"]
    [[links]]
    a = "ground"                     # a DOF, "ground", "palm_skin" or "finger_skin"
    b = "z_1"
    k = ["k1"]
    c = ["c1"]

The presets ship in ``data/hands`` (:data:`~avglove.limits.HANDS`), each with its citation.
"""

from __future__ import annotations

import dataclasses
import functools
import tomllib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from ..errors import ModelError, ParameterError
from ..io import load_toml
from ..limits import AXES, HANDS
from .handarm import GLOVED, UNGLOVED
from .model import BASE, GROUND, Dof, Model, SpringDamper
from .parameters import GEL_GLOVE, PARAMETER_NAMES, as_values, physical_value

__all__ = ["PALM_SKIN", "FINGER_SKIN", "Hand", "HandError", "hand_preset", "load_hand", "get_hand"]

PALM_SKIN = "palm_skin"
"""The palm skin's contact, as a link's end in a hand file: it moves with the handle."""
FINGER_SKIN = "finger_skin"
"""The finger skin's contact, as a link's end in a hand file: it moves with the handle."""

_HANDLE = "z_H"
_SKIN_DOFS = {PALM_SKIN: "z_tp", FINGER_SKIN: "z_tf"}
_GLOVE_SYMBOLS = frozenset(name for name in PARAMETER_NAMES if name.startswith("m_g")) | {
    f"{kind}_{i}" for kind in "kc" for i in (4, 5, 6, 7)
}
_WHEEL_SYMBOLS = frozenset({"m_H", "k_s", "c_s"})
_KEYS = {
    "name",
    "title",
    "citation",
    "provenance",
    "axis",
    "values_from",
    "palm",
    "finger",
    "palm_skin",
    "finger_skin",
    "values",
    "check",
    "dofs",
    "links",
}


class HandError(ModelError):
    """A hand's definition (a preset, a hand file, a change of its values) is not allowed.

    Examples
    --------
    >>> try:
    ...     get_hand("dong2099")
    ... except HandError as error:
    ...     print(str(error).split(" is not")[0])
    --hand 'dong2099'
    """


@dataclass(frozen=True)
class Hand:
    """A lumped hand-arm model: free masses, links, the palm and finger masses and the two skin contacts.

    Parameters
    ----------
    name : str
        A short name (a preset's name, as ``--hand`` takes it).
    axis : {"x_h", "y_h", "z_h"}
        The axis the model describes (ISO 5349-1's basicentric axes).
    dofs : tuple of Dof
        The free masses, in matrix order.
    links : tuple of SpringDamper
        Links between DOFs, :data:`~avglove.core.model.GROUND`, :data:`PALM_SKIN` and
        :data:`FINGER_SKIN`.
    palm, finger : str
        The DOFs the outputs ``palm`` and ``finger`` read; the glove's back layer joins them.
    palm_skin, finger_skin : tuple of str
        The mass symbols of the skin that moves with the handle.
    values : mapping of str to float, optional
        The hand's parameter values (SI). ``None``: the values are those of the parameter set the hand
        is used with (the thesis's hand: Table 4.1 symbols, changed by ``--set``).
    title, citation, provenance : str
        What the hand is and where its values come from.
    natural_frequencies_hz : tuple of float
        The source's natural frequencies with the handle fixed, undamped (Hz), where it gives them.
    tolerance : float
        The relative tolerance the source's frequencies are reproduced to.

    Examples
    --------
    >>> hand = hand_preset("dong2013-x")
    >>> hand.axis, hand.palm, hand.model.dof_names
    ('x_h', 'x_1', ('x_0', 'x_1', 'x_2'))
    >>> [round(f, 1) for f in hand.natural_frequencies()]
    [26.7, 90.8, 188.3]
    """

    name: str
    axis: str
    dofs: tuple[Dof, ...]
    links: tuple[SpringDamper, ...]
    palm: str
    finger: str
    palm_skin: tuple[str, ...]
    finger_skin: tuple[str, ...]
    values: Mapping[str, float] | None = None
    title: str = ""
    citation: str = ""
    provenance: str = ""
    natural_frequencies_hz: tuple[float, ...] = ()
    tolerance: float = 0.0

    def __post_init__(self) -> None:
        for name in ("dofs", "links", "palm_skin", "finger_skin", "natural_frequencies_hz"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        if self.values is not None:
            object.__setattr__(self, "values", dict(self.values))
        _check_hand(self)
        if self.values is not None:
            object.__setattr__(self, "values", MappingProxyType(self.values))

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        """Pickled by its fields, its values as a plain dict (a worker process or a Dask task gets the hand)."""
        state = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        if self.values is not None:
            state["values"] = dict(self.values)
        return (functools.partial(Hand, **state), ())

    @functools.cached_property
    def kinds(self) -> dict[str, str]:
        """Each symbol the hand reads and its kind (``"mass"``, ``"stiffness"``, ``"damping"``), in file order."""
        return dict(_uses(self))

    @property
    def symbols(self) -> tuple[str, ...]:
        """The hand's parameter symbols, in file order."""
        return tuple(self.kinds)

    @property
    def is_thesis(self) -> bool:
        """Whether this is the thesis's hand: its values the parameter set's, its coupled models ``UNGLOVED`` and
        ``GLOVED`` themselves. A study on it is the study it always was (no hand in its fingerprints).

        Examples
        --------
        >>> hand_preset("thesis").is_thesis, hand_preset("dong2013-x").is_thesis
        (True, False)
        """
        return self.values is None and self.gloved is GLOVED and self.ungloved is UNGLOVED

    @property
    def takes_parameter_set(self) -> bool:
        """Whether the hand's values are the parameter set's own (the thesis's hand)."""
        return self.values is None

    def parameter_values(self, params: Mapping[str, Any] = GEL_GLOVE) -> dict[str, Any]:
        """The values of the hand's symbols: its own, or (the thesis's hand) those of ``params``."""
        source = params if self.values is None else self.values
        return {name: source[name] for name in self.symbols}

    def values_for(self, params: Mapping[str, Any] = GEL_GLOVE) -> Mapping[str, Any]:
        """The values the coupled models assemble from: ``params`` (glove, wheel) with the hand's own values.

        For a hand whose values are the parameter set's own, ``params`` itself.

        Examples
        --------
        >>> from avglove import GEL_GLOVE
        >>> hand_preset("thesis").values_for(GEL_GLOVE) is GEL_GLOVE
        True
        >>> hand_preset("dong2007-grip").values_for(GEL_GLOVE)["M1"]
        1.4329
        """
        if self.values is None:
            return params
        merged = as_values(params)
        merged.update(self.values)
        return merged

    def replace(self, **values: Any) -> Hand:
        """A copy with some of the hand's values changed (each checked against its kind's physical range).

        Raises
        ------
        HandError
            For a hand whose values are the parameter set's own (change them there), or a name the hand
            does not read.
        ParameterError
            For a value outside its physical range.

        Examples
        --------
        >>> hand_preset("dong2013-x").replace(K0=2000.0).values["K0"]
        2000.0
        """
        if self.values is None:
            raise HandError(
                f"hand {self.name!r} takes its values from the parameter set: change them there "
                "(Parameters.replace, --set or --config)"
            )
        unknown = sorted(set(values) - set(self.symbols))
        if unknown:
            raise HandError(
                f"hand {self.name!r} has no parameter {unknown[0]!r}; its parameters: {', '.join(self.symbols)}"
            )
        changed = dict(self.values)
        for name, value in values.items():
            changed[name] = physical_value(name, value, self.kinds[name])
        return dataclasses.replace(self, values=changed)

    def _skin(self, end: str) -> tuple[str, ...]:
        return self.palm_skin if end == PALM_SKIN else self.finger_skin

    @functools.cached_property
    def model(self) -> Model:
        """The hand alone, its skin contacts moving with the handle (the base): the driving-point model."""
        links = tuple(
            SpringDamper(
                *(BASE if end in _SKIN_DOFS else end for end in (link.a, link.b)), k=link.k, c=link.c
            )
            for link in self.links
        )
        return Model(f"hand {self.name}", self.dofs, links, {"palm": self.palm, "finger": self.finger})

    @functools.cached_property
    def ungloved(self) -> Model:
        """The hand on the steering wheel without a glove (the thesis's hand: :data:`UNGLOVED` itself)."""
        links = tuple(
            SpringDamper(
                *(_HANDLE if end in _SKIN_DOFS else end for end in (link.a, link.b)), k=link.k, c=link.c
            )
            for link in self.links
        )
        handle = Dof(
            _HANDLE, self.finger_skin + self.palm_skin + ("m_H",), "handle with the finger and palm tissue"
        )
        model = Model(
            "ungloved",
            self.dofs + (handle,),
            links + (SpringDamper(BASE, _HANDLE, k="k_s", c="c_s"),),
            {"palm": self.palm, "finger": self.finger},
        )
        return UNGLOVED if model == UNGLOVED else model

    @functools.cached_property
    def gloved(self) -> Model:
        """The hand on the steering wheel with the glove's layers (the thesis's hand: :data:`GLOVED` itself)."""
        layer = {self.palm: "m_g2", self.finger: "m_g1"}
        dofs = tuple(
            Dof(d.name, d.mass + (layer[d.name],), f"{d.description} with the glove's back layer")
            if d.name in layer
            else d
            for d in self.dofs
        )
        dofs += (
            Dof("z_tp", self.palm_skin + ("m_g4",), "palm tissue with glove"),
            Dof("z_tf", self.finger_skin + ("m_g3",), "finger tissue with glove"),
            Dof(_HANDLE, ("m_g5", "m_g6", "m_H"), "handle with the glove's outer layer"),
        )
        pair = {self.palm, self.finger}
        links: list[SpringDamper] = []
        joined = False
        for link in self.links:
            ends = tuple(_SKIN_DOFS.get(end, end) for end in (link.a, link.b))
            if {link.a, link.b} == pair and not joined:
                links.append(SpringDamper(*ends, k=link.k + ("k_4",), c=link.c + ("c_4",)))
                joined = True
            else:
                links.append(SpringDamper(*ends, k=link.k, c=link.c))
        if not joined:
            links.append(SpringDamper(self.palm, self.finger, k="k_4", c="c_4"))
        links += [
            SpringDamper("z_tp", "z_tf", k="k_5", c="c_5"),
            SpringDamper("z_tf", _HANDLE, k="k_6", c="c_6"),
            SpringDamper("z_tp", _HANDLE, k="k_7", c="c_7"),
            SpringDamper(BASE, _HANDLE, k="k_s", c="c_s"),
        ]
        model = Model("gloved", dofs, links, {"palm": self.palm, "finger": self.finger})
        return GLOVED if model == GLOVED else model

    @property
    def on_wheel(self) -> dict[str, Model]:
        """``{"reference": ungloved, "model": gloved}``, as the metrics take the two coupled models."""
        return {"reference": self.ungloved, "model": self.gloved}

    @functools.cached_property
    def damper_groups(self) -> dict[str, tuple[str, ...]]:
        """The hand's dampers by substructure: ``fingers`` (a link at the finger mass or the finger skin),
        ``palm`` (at the palm skin) and ``arm`` (the rest, from the hand towards the trunk), the first two
        in file order.

        For the thesis's hand: ``c_1, c_2``; ``c_3``; ``c_w, c_0`` as the power study groups them.

        Examples
        --------
        >>> hand_preset("dong2007-grip").damper_groups
        {'fingers': ('c2', 'c4'), 'palm': ('c3',), 'arm': ('c1',)}
        """
        groups: dict[str, list[str]] = {"fingers": [], "palm": [], "arm": []}
        for link in self.links:
            ends = {link.a, link.b}
            name = "fingers" if ends & {self.finger, FINGER_SKIN} else "palm" if PALM_SKIN in ends else "arm"
            groups[name] += link.c
        groups["arm"].reverse()  # from the hand towards the trunk
        return {name: tuple(symbols) for name, symbols in groups.items() if symbols}

    def natural_frequencies(self, params: Mapping[str, Any] = GEL_GLOVE) -> list[float]:
        """The undamped natural frequencies with the handle fixed (Hz), lowest first.

        Parameters
        ----------
        params : Parameters or mapping, default GEL_GLOVE
            Where a hand that takes the parameter set's values reads them.

        Examples
        --------
        >>> [round(f) for f in hand_preset("dong2007-grip").natural_frequencies()]
        [28, 239]
        """
        from scipy.linalg import eigh

        system = self.model.assemble(self.parameter_values(params))
        eigenvalues = eigh(system.K, system.M, eigvals_only=True)
        return [float(np.sqrt(max(value, 0.0)) / (2 * np.pi)) for value in eigenvalues]

    def describe(self) -> dict[str, Any]:
        """What the hand is, as data: name, axis, title, citation, provenance, DOFs, links, contacts."""
        return {
            "name": self.name,
            "axis": self.axis,
            "title": self.title,
            "citation": self.citation,
            "provenance": self.provenance,
            "palm": self.palm,
            "finger": self.finger,
            "palm_skin": list(self.palm_skin),
            "finger_skin": list(self.finger_skin),
            "dofs": [{"name": d.name, "mass": list(d.mass), "description": d.description} for d in self.dofs],
            "links": [
                {"a": link.a, "b": link.b, "k": list(link.k), "c": list(link.c)} for link in self.links
            ],
        }

    def to_toml(self, params: Mapping[str, Any] = GEL_GLOVE) -> str:
        """The hand as a hand file (its values: its own, or those of ``params``), which :func:`load_hand` reads.

        Examples
        --------
        >>> text = hand_preset("dong2013-x").to_toml()
        >>> tomllib.loads(text)["values"]["K0"]
        1611.0
        """
        described = self.describe()

        def literal(value: Any) -> str:
            if isinstance(value, list):
                return "[" + ", ".join(literal(v) for v in value) + "]"
            if isinstance(value, str):
                return '"' + value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
            return repr(float(value))

        lines = [
            f"{key} = {literal(described[key])}"
            for key in (
                "name",
                "title",
                "citation",
                "provenance",
                "axis",
                "palm",
                "finger",
                "palm_skin",
                "finger_skin",
            )
        ]
        lines += ["", "[values]"] + [
            f"{k} = {literal(float(v))}" for k, v in self.parameter_values(params).items()
        ]
        for dof in described["dofs"]:
            lines += ["", "[[dofs]]"] + [f"{k} = {literal(v)}" for k, v in dof.items()]
        for link in described["links"]:
            lines += ["", "[[links]]"] + [f"{k} = {literal(v)}" for k, v in link.items() if v != []]
        return "\n".join(lines) + "\n"


def _uses(hand: Hand) -> Iterator[tuple[str, str]]:
    """Every use of a symbol in the hand and the kind it is used as, in file order: the masses, the skin, the
    links' stiffness and damping."""
    for dof in hand.dofs:
        yield from ((s, "mass") for s in dof.mass)
    yield from ((s, "mass") for s in hand.palm_skin + hand.finger_skin)
    for link in hand.links:
        yield from ((s, "stiffness") for s in link.k)
        yield from ((s, "damping") for s in link.c)


def _check_hand(hand: Hand) -> None:
    """Raise :class:`HandError` where the hand's parts do not fit together."""
    where = f"hand {hand.name!r}"
    if hand.axis not in AXES:
        raise HandError(f"{where}: axis = {hand.axis!r} is not allowed; allowed: {', '.join(AXES)}")
    names = [d.name for d in hand.dofs]
    reserved = sorted(set(names) & (set(_SKIN_DOFS.values()) | {_HANDLE, PALM_SKIN, FINGER_SKIN}))
    if reserved:
        raise HandError(f"{where}: DOF name {reserved[0]!r} is reserved for the glove and the handle")
    for role in ("palm", "finger"):
        if getattr(hand, role) not in names:
            raise HandError(
                f"{where}: {role} = {getattr(hand, role)!r} is not one of its DOFs ({', '.join(names)})"
            )
    if hand.palm == hand.finger:
        raise HandError(f"{where}: palm and finger are both {hand.palm!r}; give two DOFs")
    for end in (PALM_SKIN, FINGER_SKIN):
        if not hand._skin(end):
            raise HandError(f"{where}: {end} has no mass symbols; give at least one")
        if not any(end in (link.a, link.b) for link in hand.links):
            raise HandError(f"{where}: no link reaches {end}; link it to a DOF (the palm or the fingers)")
    for link in hand.links:
        if {link.a, link.b} <= {PALM_SKIN, FINGER_SKIN, GROUND}:
            raise HandError(f"{where}: link {link.a}-{link.b} joins no DOF")
        if not link.k and not link.c:
            raise HandError(f"{where}: link {link.a}-{link.b} has neither a stiffness k nor a damping c")
    kinds: dict[str, set[str]] = {}
    for symbol, kind in _uses(hand):
        kinds.setdefault(symbol, set()).add(kind)
    for symbol, used in kinds.items():
        if len(used) > 1:
            raise HandError(f"{where}: symbol {symbol!r} is used as {' and as '.join(sorted(used))}")
    clash = sorted(set(kinds) & (_GLOVE_SYMBOLS | _WHEEL_SYMBOLS))
    if clash:
        raise HandError(
            f"{where}: symbol {clash[0]!r} is the glove's or the steering wheel's; give the hand its own"
        )
    if hand.values is None:
        foreign = [s for s in kinds if s not in PARAMETER_NAMES]
        if foreign:
            raise HandError(
                f"{where}: values_from = 'Table 4.1', but {foreign[0]!r} is not a Table 4.1 symbol"
            )
        return
    missing = [s for s in kinds if s not in hand.values]
    if missing:
        raise HandError(
            f"{where}: no value for {missing[0]!r} (values must give every symbol its masses and links use)"
        )
    unused = sorted(set(hand.values) - set(kinds))
    if unused:
        raise HandError(f"{where}: values name {unused[0]!r}, which no mass or link uses")
    for symbol, value in hand.values.items():
        try:
            hand.values[symbol] = physical_value(symbol, value, next(iter(kinds[symbol])))
        except ParameterError as error:
            raise HandError(f"{where}: {error}") from None


def _strings(value: Any, where: str) -> tuple[str, ...]:
    items = [value] if isinstance(value, str) else value
    if not isinstance(items, list) or not items or not all(isinstance(v, str) and v for v in items):
        raise HandError(f"{where} must be a symbol or a list of symbols")
    return tuple(items)


def _text(data: Mapping[str, Any], key: str, where: str, default: str | None = None) -> str:
    value = data.get(key, default)
    if value is None:
        raise HandError(f"{where}: {key} is missing")
    if not isinstance(value, str):
        raise HandError(f"{where}: {key} = {value!r} is not a string")
    return value


def _tables(data: Mapping[str, Any], key: str, where: str) -> list[Mapping[str, Any]]:
    tables = data.get(key)
    if not isinstance(tables, list) or not tables or not all(isinstance(t, dict) for t in tables):
        raise HandError(f"{where}: give at least one [[{key}]] table")
    return tables


def _link(table: Mapping[str, Any], where: str) -> SpringDamper:
    unknown = sorted(set(table) - {"a", "b", "k", "c"})
    if unknown:
        raise HandError(f"{where}: unknown key {unknown[0]!r}; allowed: a, b, k, c")
    ends = (_text(table, "a", where), _text(table, "b", where))
    return SpringDamper(
        *ends,
        k=_strings(table["k"], f"{where}: k") if "k" in table else (),
        c=_strings(table["c"], f"{where}: c") if "c" in table else (),
    )


def hand_from_data(data: Mapping[str, Any], where: str, default_name: str = "hand") -> Hand:
    """A :class:`Hand` from a parsed hand file; every problem is a one-line :class:`HandError` naming ``where``.

    Examples
    --------
    >>> data = tomllib.loads(hand_preset("dong2013-x").to_toml())
    >>> hand_from_data(data, "example").values["M0"]
    0.344
    """
    unknown = sorted(set(data) - _KEYS)
    if unknown:
        raise HandError(f"{where}: unknown key {unknown[0]!r}; allowed: {', '.join(sorted(_KEYS))}")
    dofs = []
    for i, table in enumerate(_tables(data, "dofs", where)):
        here = f"{where}: dofs[{i}]"
        extra = sorted(set(table) - {"name", "mass", "description"})
        if extra:
            raise HandError(f"{here}: unknown key {extra[0]!r}; allowed: name, mass, description")
        if "mass" not in table:
            raise HandError(f"{here}: mass is missing")
        dofs.append(
            Dof(
                _text(table, "name", here),
                _strings(table["mass"], f"{here}: mass"),
                _text(table, "description", here, ""),
            )
        )
    links = [_link(table, f"{where}: links[{i}]") for i, table in enumerate(_tables(data, "links", where))]
    names = {d.name for d in dofs}
    for i, link in enumerate(links):
        for end in (link.a, link.b):
            if end not in names and end not in (GROUND, PALM_SKIN, FINGER_SKIN):
                raise HandError(
                    f"{where}: links[{i}] names {end!r}, which is not a DOF ({', '.join(sorted(names))}), "
                    f"{GROUND!r}, {PALM_SKIN!r} or {FINGER_SKIN!r}"
                )
    values: dict[str, float] | None = None
    if "values_from" in data:
        if _text(data, "values_from", where) != "Table 4.1" or "values" in data:
            raise HandError(f"{where}: values_from may only be 'Table 4.1', without a [values] table")
    else:
        table = data.get("values")
        if not isinstance(table, dict):
            raise HandError(f"{where}: give a [values] table of SYMBOL = number (SI units)")
        values = {}
        for symbol, value in table.items():
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise HandError(f"{where}: values: {symbol} = {value!r} is not a number")
            values[symbol] = float(value)
    check = data.get("check", {})
    if not isinstance(check, dict):
        raise HandError(f"{where}: check must be a table")
    name = _text(data, "name", where, default_name)
    try:
        return _built(data, where, name, dofs, links, values, check)
    except HandError as error:
        raise HandError(f"{where}: {str(error).removeprefix(f'hand {name!r}: ')}") from None


def _built(
    data: Mapping[str, Any],
    where: str,
    name: str,
    dofs: list[Dof],
    links: list[SpringDamper],
    values: dict[str, float] | None,
    check: Mapping[str, Any],
) -> Hand:
    return Hand(
        name=name,
        axis=_text(data, "axis", where),
        dofs=tuple(dofs),
        links=tuple(links),
        palm=_text(data, "palm", where),
        finger=_text(data, "finger", where),
        palm_skin=_strings(data.get(PALM_SKIN), f"{where}: {PALM_SKIN}"),
        finger_skin=_strings(data.get(FINGER_SKIN), f"{where}: {FINGER_SKIN}"),
        values=values,
        title=_text(data, "title", where, ""),
        citation=_text(data, "citation", where, ""),
        provenance=_text(data, "provenance", where, ""),
        natural_frequencies_hz=tuple(float(f) for f in check.get("natural_frequencies_hz", ())),
        tolerance=float(check.get("tolerance", 0.0)),
    )


@functools.cache
def hand_preset(name: str) -> Hand:
    """A published hand shipped with the package (:data:`~avglove.limits.HANDS`).

    Parameters
    ----------
    name : str
        ``"thesis"``, ``"dong2007-grip"``, ``"dong2007-grip-push"`` or ``"dong2013-x"``.

    Returns
    -------
    Hand

    Examples
    --------
    >>> hand_preset("thesis").gloved is GLOVED
    True
    """
    if name not in HANDS:
        raise HandError(f"hand {name!r} is not a preset; the presets: {', '.join(HANDS)}")
    text = resources.files("avglove").joinpath(f"data/hands/{name}.toml").read_text("utf-8")
    return hand_from_data(tomllib.loads(text), f"preset {name!r}", name)


def load_hand(path: str | Path, option: str = "--hand") -> Hand:
    """A hand from a TOML hand file (see the module's docstring); a malformed file gets one line naming it.

    Parameters
    ----------
    path : path
        The file.
    option : str, default "--hand"
        The option that named it, as messages give it.

    Returns
    -------
    Hand

    Examples
    --------
    >>> import tempfile, pathlib
    >>> file = pathlib.Path(tempfile.mkdtemp()) / "mine.toml"
    >>> _ = file.write_text(hand_preset("dong2007-grip").to_toml().replace('name = "dong2007-grip"', 'name = "mine"'))
    >>> load_hand(file).name
    'mine'
    """
    where = f"{option} {str(path)!r}"
    data = load_toml(path, option)
    try:
        hand = hand_from_data(data, where, Path(path).stem)
        hand.model.assemble(hand.parameter_values())
        hand.gloved.assemble(hand.values_for(GEL_GLOVE))
    except HandError:
        raise
    except ModelError as error:
        raise HandError(f"{where}: {error}") from None
    return hand


def get_hand(name_or_path: str | Hand, option: str = "--hand") -> Hand:
    """A preset by name, or a hand file by path (a name that is neither is refused in one line).

    Parameters
    ----------
    name_or_path : str or Hand
        A preset's name (:data:`~avglove.limits.HANDS`), a hand file's path, or a hand (returned as it is).
    option : str, default "--hand"
        The option that named it, as messages give it.

    Returns
    -------
    Hand

    Examples
    --------
    >>> get_hand("dong2007-grip-push").title
    'Dong, Dong, Wu & Rakheja (2007), 4-DOF, z_h, grip 50 N + push 50 N'
    """
    if isinstance(name_or_path, Hand):
        return name_or_path
    if name_or_path in HANDS:
        return hand_preset(name_or_path)
    if not name_or_path or not Path(name_or_path).suffix:
        raise HandError(
            f"{option} {name_or_path!r} is not a preset ({', '.join(HANDS)}) nor a hand file (a path ending .toml)"
        )
    return load_hand(name_or_path, option)
