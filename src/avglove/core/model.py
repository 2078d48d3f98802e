"""Lumped models as data: named masses (DOFs) and the links between them.

A :class:`Model` is a list of :class:`Dof` (a coordinate and the parameter
symbols whose sum is its mass) and a list of links. A link joins two DOFs, a
DOF and the fixed ground (:data:`GROUND`), or a DOF and the moving base
(:data:`BASE`, the excited steering-column base ``z(t)``). Each link says which
matrix its coefficients enter (``"K"``, ``"C"``, or ``"M"`` for an inerter),
so :meth:`Model.assemble` needs no knowledge of link types: it stamps

- between DOFs ``i`` and ``j``: ``+v`` on ``(i, i)`` and ``(j, j)``, ``-v`` on
  ``(i, j)`` and ``(j, i)``;
- between DOF ``i`` and ground or base: ``+v`` on ``(i, i)``;
- between DOF ``i`` and base, also ``+v`` on entry ``i`` of the base vector of
  that matrix, so that the equations of motion read

  ``M x'' + C x' + K x = m_b z'' + c_b z' + k_b z``.

Values come from any mapping of symbol to value (a
:class:`~avglove.core.parameters.Parameters` or a plain ``dict``); array values
give the assembled matrices leading batch axes. A model only reads the
symbols it uses, so a model that uses no varying symbol assembles once.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from ..errors import ModelError, ParameterError

__all__ = [
    "GROUND",
    "BASE",
    "Dof",
    "Link",
    "SpringDamper",
    "Inerter",
    "CubicSpring",
    "Model",
    "LinearSystem",
    "Stamp",
]

GROUND = "ground"
"""The fixed end of a link (the body/trunk)."""
BASE = "base"
"""The moving end of a link: the excited base ``z(t)``."""

_MATRICES = ("M", "C", "K")


def _symbols(value: str | Sequence[str]) -> tuple[str, ...]:
    if isinstance(value, str):
        return (value,)
    return tuple(value)


@dataclass(frozen=True)
class Stamp:
    """One entry of the assembly program: ``sign * sum(symbols)`` added to ``matrix[row, col]``.

    ``col = None`` targets entry ``row`` of the matrix's base-forcing vector.

    Attributes
    ----------
    matrix : {"M", "C", "K"}
        The matrix the entry goes into.
    row : int
        Its row (a DOF index).
    col : int or None
        Its column; ``None`` for the base-forcing vector.
    sign : float
        +1 or -1.
    symbols : tuple of str
        The parameter symbols whose values are summed.

    Examples
    --------
    >>> from avglove import GLOVED
    >>> GLOVED.stamps[0]
    Stamp(matrix='M', row=0, col=0, sign=1.0, symbols=('m_0',))
    """

    matrix: str
    row: int
    col: int | None
    sign: float
    symbols: tuple[str, ...]


@dataclass(frozen=True)
class Dof:
    """A degree of freedom: a named coordinate carrying a lumped mass.

    Parameters
    ----------
    name : str
        Coordinate name, e.g. ``"z_p"``.
    mass : str or sequence of str
        Parameter symbols whose values add up to the mass of this coordinate,
        e.g. ``("m_p", "m_g2")``.
    description : str, optional
        What the coordinate is.

    Examples
    --------
    >>> Dof("z_H", ("m_g5", "m_g6", "m_H")).mass
    ('m_g5', 'm_g6', 'm_H')
    """

    name: str
    mass: tuple[str, ...]
    description: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", _symbols(self.mass))
        if not self.mass:
            raise ModelError(f"Dof {self.name!r} has no mass symbols; give at least one")


class Link(Protocol):
    """What assembly needs of a link: its two ends and its matrix coefficients.

    Attributes
    ----------
    a, b : str
        The ends: DOF names or :data:`BASE` / :data:`GROUND`.

    Examples
    --------
    >>> SpringDamper("z_p", BASE, k="k_3").coefficients()
    {'K': ('k_3',), 'C': ()}
    """

    a: str
    b: str

    def coefficients(self) -> Mapping[str, tuple[str, ...]]:
        """Return ``{"K" | "C" | "M": parameter symbols}``; summed values are stamped."""
        ...  # pragma: no cover


@dataclass(frozen=True)
class SpringDamper:
    """A linear spring and viscous damper in parallel between two ends.

    Parameters
    ----------
    a, b : str
        The ends: DOF names, or :data:`GROUND` / :data:`BASE` for one of them.
    k, c : str or sequence of str
        Parameter symbols of the stiffness (N/m) and damping (N s/m); several
        symbols act in parallel (their values add).

    Examples
    --------
    >>> SpringDamper("z_p", "z_f", k=("k_1", "k_4"), c=("c_1", "c_4")).coefficients()["K"]
    ('k_1', 'k_4')
    """

    a: str
    b: str
    k: tuple[str, ...] = ()
    c: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "k", _symbols(self.k))
        object.__setattr__(self, "c", _symbols(self.c))

    def coefficients(self) -> Mapping[str, tuple[str, ...]]:
        return {"K": self.k, "C": self.c}


@dataclass(frozen=True)
class Inerter:
    """An inerter between two ends: force ``b (x_i'' - x_j'')``, inertance ``b`` in kg.

    It stamps the mass matrix like a spring stamps the stiffness matrix; to the
    moving base it adds ``b z''`` to the forcing.

    Attributes
    ----------
    a, b : str
        The ends: DOF names or :data:`BASE` / :data:`GROUND`.
    inertance : tuple of str
        The inertance symbols (kg), summed.

    Examples
    --------
    >>> Inerter("z_a", "z_H", inertance="b_a").coefficients()
    {'M': ('b_a',)}
    """

    a: str
    b: str
    inertance: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "inertance", _symbols(self.inertance))

    def coefficients(self) -> Mapping[str, tuple[str, ...]]:
        return {"M": self.inertance}


@dataclass(frozen=True)
class CubicSpring:
    """A cubic (hardening for ``k_nl > 0``) spring: force ``k_nl (x_i - x_j)^3`` (N/m^3).

    Nonlinear: linear assembly ignores it; harmonic balance and time
    integration (:mod:`avglove.solvers.balance`) include it.

    Attributes
    ----------
    a, b : str
        The ends: DOF names or :data:`BASE` / :data:`GROUND`.
    k_nl : tuple of str
        The cubic stiffness symbols (N/m^3), summed.

    Examples
    --------
    >>> CubicSpring("z_a", "z_H", k_nl="k_nl").coefficients()
    {}
    >>> CubicSpring("z_a", "z_H", k_nl="k_nl").k_nl
    ('k_nl',)
    """

    a: str
    b: str
    k_nl: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "k_nl", _symbols(self.k_nl))

    def coefficients(self) -> Mapping[str, tuple[str, ...]]:
        return {}


@dataclass(frozen=True)
class Model:
    """A lumped linear model: DOFs, links and the named outputs.

    Parameters
    ----------
    name : str
        A short name, used in messages.
    dofs : sequence of Dof
        The coordinates, in the order of the assembled matrices.
    links : sequence of Link
        The connections (e.g. :class:`SpringDamper`).
    outputs : mapping of str to str, optional
        Named outputs and the DOF each reads, e.g. ``{"palm": "z_p"}``.
    free : bool, default False
        A free body (a tool no hand holds): its DOFs need not be tied to ground, so it has rigid-body
        modes and a response to a force only at frequencies > 0.

    Examples
    --------
    A base-excited 1-DOF oscillator:

    >>> one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    >>> system = one.assemble({"m": 2.0, "k": 800.0, "c": 4.0})
    >>> system.M, system.k_base
    (array([[2.]]), array([800.]))
    """

    name: str
    dofs: tuple[Dof, ...]
    links: tuple[Any, ...]
    outputs: Mapping[str, str] = field(default_factory=dict)
    free: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "dofs", tuple(self.dofs))
        object.__setattr__(self, "links", tuple(self.links))
        object.__setattr__(self, "outputs", dict(self.outputs))
        names = [d.name for d in self.dofs]
        if not names:
            raise ModelError(f"model {self.name!r} has no DOFs")
        duplicated = sorted({n for n in names if names.count(n) > 1})
        if duplicated:
            raise ModelError(f"model {self.name!r} repeats DOF names {duplicated}")
        for reserved in (GROUND, BASE):
            if reserved in names:
                raise ModelError(f"model {self.name!r}: {reserved!r} is reserved and cannot name a DOF")
        known = set(names)
        for link in self.links:
            ends = (link.a, link.b)
            for end in ends:
                if end not in known and end not in (GROUND, BASE):
                    raise ModelError(
                        f"model {self.name!r}: link {link!r} names {end!r}, which is not a DOF, "
                        f"{GROUND!r} or {BASE!r}"
                    )
            if sum(end in known for end in ends) == 0:
                raise ModelError(f"model {self.name!r}: link {link!r} joins no DOF")
            if link.a == link.b:
                raise ModelError(f"model {self.name!r}: link {link!r} joins {link.a!r} to itself")
            for matrix in link.coefficients():
                if matrix not in _MATRICES:
                    raise ModelError(
                        f"model {self.name!r}: link {link!r} stamps matrix {matrix!r}; allowed: M, C, K"
                    )
        for output, dof in self.outputs.items():
            if dof not in known:
                raise ModelError(f"model {self.name!r}: output {output!r} reads {dof!r}, which is not a DOF")

    @property
    def dof_names(self) -> tuple[str, ...]:
        """The coordinate names, in matrix order."""
        return tuple(d.name for d in self.dofs)

    @property
    def n_dof(self) -> int:
        """The number of degrees of freedom."""
        return len(self.dofs)

    def index(self, dof: str) -> int:
        """Return the matrix index of a DOF or of a named output."""
        target = self.outputs.get(dof, dof)
        try:
            return self.dof_names.index(target)
        except ValueError:
            raise ModelError(
                f"dof = {dof!r} is not a DOF or output of model {self.name!r}; "
                f"allowed: {', '.join(self.dof_names + tuple(self.outputs))}"
            ) from None

    @functools.cached_property
    def symbols(self) -> frozenset[str]:
        """Every parameter symbol the linear model reads (nonlinear links excluded)."""
        used = {s for d in self.dofs for s in d.mass}
        for link in self.links:
            for syms in link.coefficients().values():
                used.update(syms)
        return frozenset(used)

    @property
    def nonlinear_links(self) -> tuple[CubicSpring, ...]:
        """The cubic springs of the model."""
        return tuple(link for link in self.links if isinstance(link, CubicSpring))

    @property
    def is_linear(self) -> bool:
        return not self.nonlinear_links

    @functools.cached_property
    def stamps(self) -> tuple[Stamp, ...]:
        """Where each parameter sum enters the matrices: the model's assembly program.

        A DOF's mass is ``+m`` on ``M[i, i]``. A link's coefficient ``v`` between
        DOFs ``i`` and ``j`` is ``+v`` on ``(i, i)`` and ``(j, j)`` and ``-v`` on
        ``(i, j)`` and ``(j, i)``; between DOF ``i`` and ground or base it is
        ``+v`` on ``(i, i)``, and to the base also ``+v`` on entry ``i`` of the
        base vector (``col = None``).
        """
        names = self.dof_names
        out = [Stamp("M", i, i, 1.0, dof.mass) for i, dof in enumerate(self.dofs)]
        for link in self.links:
            ends = [names.index(e) for e in (link.a, link.b) if e in names]
            for matrix, symbols in link.coefficients().items():
                if not symbols:
                    continue
                out += [Stamp(matrix, i, i, 1.0, symbols) for i in ends]
                if len(ends) == 2:
                    i, j = ends
                    out += [Stamp(matrix, i, j, -1.0, symbols), Stamp(matrix, j, i, -1.0, symbols)]
                elif BASE in (link.a, link.b):
                    out.append(Stamp(matrix, ends[0], None, 1.0, symbols))
        return tuple(out)

    def _check_connected(self, total: Any, batch: tuple[int, ...]) -> None:
        """Raise :class:`ModelError` where the links with a non-zero coefficient leave a part loose.

        Every DOF must be tied to ground or the base; where the model has a
        link to the base, every output DOF must be tied to the base. An output
        the moving base cannot reach has no response: its transmissibility
        would be 0 (a glove with every stiffness and damping 0 would "pass"
        a screening), so it is refused.
        """
        names = self.dof_names
        n = len(names)
        node = {name: i for i, name in enumerate(names)}
        node[BASE], node[GROUND] = n, n + 1
        adjacency = np.zeros(batch + (n + 2, n + 2), dtype=bool)
        excited = False
        for link in self.links:
            carries = np.zeros(batch, dtype=bool)
            for symbols in link.coefficients().values():
                if symbols:
                    carries = carries | (total(symbols) != 0)
            i, j = node[link.a], node[link.b]
            adjacency[..., i, j] |= carries
            adjacency[..., j, i] |= carries
            excited |= BASE in (link.a, link.b)

        def reached(*sources: int) -> np.ndarray:
            reach = np.zeros(batch + (n + 2,), dtype=bool)
            reach[..., list(sources)] = True
            for _ in range(n):
                grown = reach | np.any(adjacency & reach[..., None, :], axis=-1)
                if np.array_equal(grown, reach):
                    break
                reach = grown
            return reach

        for reach, required, what in (
            (None if self.free else reached(n, n + 1), list(range(n)), "ground or the base"),
            (
                reached(n) if excited else None,
                sorted({node[d] for d in self.outputs.values() if d in node}),
                "the base",
            ),
        ):
            if reach is None or np.all(reach[..., required]):
                continue
            where = np.argwhere(~reach[..., required])[0]
            element = tuple(int(i) for i in where[:-1])
            tied = reach[element]
            free = [name for name in names if not tied[node[name]]]
            cut = sorted(
                {
                    " + ".join(symbols)
                    for link in self.links
                    if tied[node[link.a]] != tied[node[link.b]] and (link.a in free or link.b in free)
                    for symbols in link.coefficients().values()
                    if symbols
                }
            )
            design = f" for design {element}" if element else ""
            raise ModelError(
                f"model {self.name!r}: {', '.join(free)} {'is' if len(free) == 1 else 'are'} not tied to {what}"
                f"{design}: every link between them and it has coefficient 0 ({', '.join(cut) or 'no link'}); "
                "give one a stiffness or damping > 0"
            )

    def state_space(self, values: Mapping[str, Any], inputs: Any, outputs: Any) -> Any:
        """The model as a continuous state-space system with named inputs and outputs (one design).

        Parameters
        ----------
        values : mapping of str to float
            A value for every symbol (scalars: one design).
        inputs : sequence of str
            ``base_displacement``, ``base_velocity`` or ``base_acceleration`` (one at most) and any
            ``force:DOF``.
        outputs : sequence of str
            ``displacement:NAME``, ``velocity:NAME``, ``acceleration:NAME`` of a DOF or named output, or
            ``base_force``.

        Returns
        -------
        StateSpace
            :class:`avglove.core.state_space.StateSpace`: ``A``, ``B``, ``C``, ``D`` with the names and units.

        Examples
        --------
        >>> from avglove import GEL_GLOVE, GLOVED
        >>> ss = GLOVED.state_space(GEL_GLOVE, ["base_acceleration"], ["acceleration:palm", "acceleration:finger"])
        >>> ss.B.shape, ss.outputs
        ((14, 1), ('acceleration:palm', 'acceleration:finger'))
        """
        from .state_space import state_space

        return state_space(self.assemble(values), inputs, outputs)

    def assemble(self, values: Mapping[str, Any]) -> LinearSystem:
        """Assemble M, C, K and the base vectors from parameter values.

        Parameters
        ----------
        values : mapping of str to float or array_like
            A value for every symbol in :attr:`symbols` (extra keys are
            ignored, so a full :class:`~avglove.core.parameters.Parameters` can
            serve several models). Arrays broadcast to the batch shape.

        Returns
        -------
        LinearSystem

        Raises
        ------
        ParameterError
            If a symbol has no value, a value is not finite, a DOF's mass is
            not > 0, or a link coefficient is negative.
        ModelError
            If a DOF is not tied to the base through links with a non-zero
            coefficient (its response would be identically 0).
        """
        read: dict[str, np.ndarray] = {}
        for symbol in sorted(self.symbols):
            try:
                raw = values[symbol]
            except KeyError:
                raise ParameterError(
                    f"model {self.name!r} needs parameter {symbol!r}, which is not given"
                ) from None
            array = np.asarray(raw, dtype=float)
            if not np.all(np.isfinite(array)):
                raise ParameterError(f"{symbol} = {raw!r} is not finite")
            read[symbol] = array
        batch = np.broadcast_shapes(*(a.shape for a in read.values()))
        n = self.n_dof
        totals: dict[tuple[str, ...], np.ndarray] = {}

        def total(symbols: tuple[str, ...]) -> np.ndarray:
            if symbols not in totals:
                out = np.zeros(batch)
                for s in symbols:
                    out = out + read[s]
                totals[symbols] = out
            return totals[symbols]

        for dof in self.dofs:
            mass = total(dof.mass)
            if np.any(mass <= 0):
                raise ParameterError(
                    f"mass of {dof.name} ({' + '.join(dof.mass)}) must be > 0 kg; got {np.min(mass)!r}"
                )
        for link in self.links:
            for symbols in link.coefficients().values():
                if symbols and np.any(total(symbols) < 0):
                    raise ParameterError(
                        f"{' + '.join(symbols)} of link {link.a}-{link.b} must be >= 0; got {np.min(total(symbols))!r}"
                    )
        self._check_connected(total, batch)
        matrices = {m: np.zeros(batch + (n, n)) for m in _MATRICES}
        base = {m: np.zeros(batch + (n,)) for m in _MATRICES}
        for stamp in self.stamps:
            value = stamp.sign * total(stamp.symbols)
            if stamp.col is None:
                base[stamp.matrix][..., stamp.row] += value
            else:
                matrices[stamp.matrix][..., stamp.row, stamp.col] += value
        return LinearSystem(
            model=self,
            M=matrices["M"],
            C=matrices["C"],
            K=matrices["K"],
            m_base=base["M"],
            c_base=base["C"],
            k_base=base["K"],
        )


@dataclass(frozen=True, eq=False)
class LinearSystem:
    """Assembled equations of motion ``M x'' + C x' + K x = m_b z'' + c_b z' + k_b z``.

    Attributes
    ----------
    model : Model
        The model this system was assembled from.
    M, C, K : ndarray, shape (..., n, n)
        Mass (kg), damping (N s/m) and stiffness (N/m) matrices; leading axes
        are the batch (designs).
    m_base, c_base, k_base : ndarray, shape (..., n)
        Base-forcing vectors multiplying the base acceleration, velocity and
        displacement.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> system = GLOVED.assemble(GEL_GLOVE)
    >>> system.M.shape, float(system.k_base[GLOVED.index("z_H")]) == GEL_GLOVE.k_s
    ((6, 6), True)
    """

    model: Model
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    m_base: np.ndarray
    c_base: np.ndarray
    k_base: np.ndarray

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Leading batch axes (designs)."""
        return self.M.shape[:-2]

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom."""
        return self.M.shape[-1]

    def dynamic_stiffness(self, omega_rad_s: np.ndarray) -> np.ndarray:
        """Return ``K - omega^2 M + i omega C``, shape ``batch + (F, n, n)``.

        ``omega_rad_s`` is (F,), the same frequencies for every design, or
        ``batch + (F,)``, each design's own.
        """
        w = np.asarray(omega_rad_s, dtype=float)[..., None, None]
        return self.K[..., None, :, :] - w**2 * self.M[..., None, :, :] + 1j * w * self.C[..., None, :, :]

    def base_force(self, omega_rad_s: np.ndarray) -> np.ndarray:
        """Return the complex force per unit base displacement, shape ``batch + (F, n)``.

        For ``z = Re(Z_0 e^{i omega t})`` the force is
        ``(k_b + i omega c_b - omega^2 m_b) Z_0``. ``omega_rad_s`` is (F,) or
        ``batch + (F,)``, as for :meth:`dynamic_stiffness`.
        """
        w = np.asarray(omega_rad_s, dtype=float)[..., None]
        return (
            self.k_base[..., None, :] + 1j * w * self.c_base[..., None, :] - w**2 * self.m_base[..., None, :]
        )
