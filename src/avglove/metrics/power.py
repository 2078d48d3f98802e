"""Vibration power absorption (VPA): where the vibration energy goes, damper by damper.

In the harmonic steady state a viscous damper ``c`` between coordinates ``a``
and ``b`` dissipates the mean power ``0.5 c omega^2 |X_a - X_b|^2``; springs,
masses and inerters store energy but dissipate none, so the mean power the
moving base delivers equals the sum over the dampers (a check that the tests
make to 1e-10). Following Dong et al. (Vibration 4(1), 2021) the dampers are
grouped into the substructures of the hand-arm system, and the ratio of the
gloved to the ungloved power of a substructure is a VPA-based glove
transmissibility.

Conventions
-----------
- Every power is **per unit base acceleration amplitude**: the base moves as
  ``Re{A e^(i omega t)} / (-omega^2)`` with ``A = 1 m/s^2``, so the unit is
  W per (m/s^2)^2. A band of rms acceleration ``a`` (amplitude ``sqrt(2) a``)
  delivers ``2 a^2`` times it.
- :data:`DEFAULT_GROUPS`: ``fingers`` = ``c_1, c_2``; ``palm`` = ``c_3``;
  ``arm`` = ``c_w, c_0``; ``glove`` = ``c_4 ... c_7``; ``pad`` = ``c_s``;
  ``absorber`` = ``c_a`` (where the model has one). A link that carries two
  coefficients in parallel (``z_p - z_f`` carries ``c_1 + c_4``) splits its
  power in proportion to them: each symbol dissipates ``0.5 c_sym omega^2
  |dX|^2``.
- The input power is computed independently, from the force of the base's
  links and the base velocity: ``0.5 Re{F conj(i omega Z)}``.
- Over a band range, with a band spectrum ``a_b`` (rms, m/s^2): the power is
  ``sum_b 2 a_b^2 P(f_b)`` at the band centres, and the VPA-based
  transmissibility of a substructure is the gloved power over the ungloved
  one. ``"flat"`` is 1 m/s^2 rms in every band; ``"wh"`` is that spectrum
  W_h-weighted (``a_b = W_h(f_b)``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.handarm import GLOVED, UNGLOVED
from ..core.model import BASE, GROUND, Model
from ..core.parameters import GEL_GLOVE, as_values
from ..errors import AvgloveError, ModelError
from ..limits import MIN_FREQUENCY_HZ, SPECTRA
from ..results import TabularResult
from .weighting import band_centre_hz, band_numbers, wh_weighting

__all__ = [
    "DEFAULT_GROUPS",
    "SPECTRA",
    "spectrum_in_bands",
    "MIN_FREQUENCY_HZ",
    "DamperPower",
    "damper_power",
    "harmonic_power",
    "VPAResult",
    "vibration_power",
    "band_spectrum",
    "measured_band_spectrum",
    "vpa_transmissibility",
    "power_conventions",
    "hand_groups",
    "FLAT_BAND_RMS_M_S2",
    "BALANCE_RTOL",
]

DEFAULT_GROUPS: dict[str, tuple[str, ...]] = {
    "fingers": ("c_1", "c_2"),
    "palm": ("c_3",),
    "arm": ("c_w", "c_0"),
    "glove": ("c_4", "c_5", "c_6", "c_7"),
    "pad": ("c_s",),
    "absorber": ("c_a",),
}
"""The substructures and the damping symbols whose power each sums."""


FLAT_BAND_RMS_M_S2 = 1.0
"""The band rms acceleration of the ``"flat"`` spectrum (m/s^2)."""

BALANCE_RTOL = 1e-10
"""Relative tolerance to which the tests hold the input power equal to the dampers' sum."""


def _dampers(model: Model, *, cubic: bool = False) -> list[tuple[str, str, str]]:
    """``(symbol, a, b)`` of every damping coefficient of ``model``'s links (cubic springs refused unless ``cubic``)."""
    if not (model.is_linear or cubic):
        raise ModelError(
            f"model {model.name!r} has cubic springs: the power of a nonlinear model depends on the "
            "excitation level and is not computed here; use a linear variant"
        )
    return [(symbol, link.a, link.b) for link in model.links for symbol in link.coefficients().get("C", ())]


@dataclass(frozen=True, eq=False)
class DamperPower(TabularResult):
    """Mean power dissipated in each damper of one model, per unit base acceleration amplitude.

    Attributes
    ----------
    model : str
        The model's name.
    frequency_hz : ndarray, shape (F,)
    dampers : dict of str to ndarray, shape (N, F)
        Power of each damping symbol, W per (m/s^2)^2.
    input : ndarray, shape (N, F)
        Power delivered by the base, W per (m/s^2)^2.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> p = damper_power(GEL_GLOVE.as_dict(), [16.0, 250.0], GLOVED)
    >>> p.input.shape, bool(np.allclose(sum(p.dampers.values()), p.input, rtol=1e-10))
    ((1, 2), True)
    """

    model: str
    frequency_hz: np.ndarray
    dampers: dict[str, np.ndarray]
    input: np.ndarray

    def of(self, symbols: Sequence[str]) -> np.ndarray | None:
        """The summed power of ``symbols`` that this model has, (N, F); None where it has none of them."""
        present = [self.dampers[s] for s in symbols if s in self.dampers]
        return np.sum(present, axis=0) if present else None

    @property
    def dissipated(self) -> np.ndarray:
        """The sum over every damper, (N, F): equal to :attr:`input`."""
        return np.sum(list(self.dampers.values()), axis=0)

    def columns(self) -> dict[str, np.ndarray]:
        return {
            "frequency_hz": self.frequency_hz,
            "input": self.input[0],
            **{symbol: power[0] for symbol, power in self.dampers.items()},
        }


def damper_power(
    values: Mapping[str, Any],
    f_hz: Any,
    model: Model = GLOVED,
    *,
    n_designs: int = 1,
    force_on: str | None = None,
) -> DamperPower:
    """The mean power of every damper of ``model`` and the input power, per unit base acceleration amplitude.

    With ``force_on`` the model is driven by a harmonic force of unit amplitude (1 N) on that DOF
    instead (a tool body), and every power is per unit force amplitude, W per N^2; the input is
    ``0.5 Re{F conj(i omega X)}`` at that DOF.

    The motion is solved twice from the same matrix: absolute, and relative
    to the base, ``y = x - z`` (``M y'' + C y' + K y = -(masses) z'' -
    (ground links) z``, built from the model's masses and ground links, so no
    row sum cancels). The motion across each damper is taken from the frame
    in which its two ends move less, so it keeps its digits where it is a
    small part of the motion: across the pad at low frequency (relative
    frame), across the arm's ground link at high frequency (absolute).

    Parameters
    ----------
    values : mapping
        Parameter values: scalars, or arrays of shape (N,) for N designs.
    f_hz : array_like, shape (F,)
        Frequencies (Hz), >= :data:`MIN_FREQUENCY_HZ`.
    model : Model
        A linear model (absorber variants included; cubic springs are refused).
    n_designs : int
        N.
    force_on : str, optional
        The DOF or output a unit harmonic force drives (the base stays still).

    Returns
    -------
    DamperPower
        The power of each damping symbol and the input power, shape (N, F).

    Examples
    --------
    A 1-DOF oscillator on the base at its natural frequency: ``|X - Z| = |Z| / (2 zeta)``.

    >>> from avglove.core.model import BASE, Dof, Model, SpringDamper
    >>> one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    >>> m, k, c = 1.0, 4e4, 20.0
    >>> f_n = np.sqrt(k / m) / (2 * np.pi)
    >>> p = damper_power({"m": m, "k": k, "c": c}, [f_n], one)
    >>> omega, zeta = 2 * np.pi * f_n, c / (2 * np.sqrt(k * m))
    >>> bool(np.isclose(p.dampers["c"][0, 0], 0.5 * c * omega**2 * (1 / omega**2 / (2 * zeta)) ** 2))
    True
    """
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    if f.ndim != 1 or not np.all(np.isfinite(f) & (f >= MIN_FREQUENCY_HZ)):
        raise AvgloveError(f"f_hz must be a 1-D array of finite frequencies >= {MIN_FREQUENCY_HZ:g} Hz")
    dampers = _dampers(model)
    omega = 2 * np.pi * f
    names = model.dof_names
    n = int(n_designs)
    system = model.assemble(values)  # checks the values, and that every part is tied
    batch = (n,)

    def value(symbol: str) -> np.ndarray:
        """A symbol's value as (N, 1), to broadcast over frequencies."""
        return np.broadcast_to(np.asarray(values[symbol], dtype=float), batch)[:, None]

    if force_on is not None:
        return _forced_power(system, dampers, value, f, force_on, batch)

    def impedance(link: Any) -> np.ndarray:
        coefficients = link.coefficients()
        total = np.zeros(batch + f.shape, dtype=complex)
        for matrix, factor in (("K", 1.0), ("C", 1j * omega), ("M", -(omega**2))):
            for symbol in coefficients.get(matrix, ()):
                total = total + factor * value(symbol)
        return total

    rhs = np.zeros(batch + f.shape + (len(names), 2), dtype=complex)  # per unit base displacement
    for i, dof in enumerate(model.dofs):  # column 0: y = x - z
        rhs[..., i, 0] += omega**2 * sum(value(s) for s in dof.mass)
    for link in model.links:
        if GROUND in (link.a, link.b):
            rhs[..., names.index(link.b if link.a == GROUND else link.a), 0] -= impedance(link)
    rhs[..., 1] = system.base_force(omega)  # column 1: x
    A = np.broadcast_to(system.dynamic_stiffness(omega), batch + f.shape + (len(names),) * 2)
    Z = -1.0 / omega**2  # base displacement per unit base acceleration amplitude
    solved = np.linalg.solve(A, rhs) * Z[:, None, None]  # per unit base acceleration
    Y, X = solved[..., 0], solved[..., 1]

    def motion(end: str) -> tuple[Any, Any]:
        """The motion of ``end`` relative to the base and absolute."""
        if end == BASE:
            return 0.0, Z
        if end == GROUND:
            return -Z, 0.0
        i = names.index(end)
        return Y[..., i], X[..., i]

    def across(a: str, b: str) -> np.ndarray:
        """``x_a - x_b``, from the frame in which both are the smaller (the difference cancels less)."""
        (ra, xa), (rb, xb) = motion(a), motion(b)
        use_relative = np.abs(ra) + np.abs(rb) <= np.abs(xa) + np.abs(xb)
        return np.where(use_relative, ra - rb, xa - xb)

    power: dict[str, np.ndarray] = {}
    for symbol, a, b in dampers:
        dissipated = 0.5 * value(symbol) * omega**2 * np.abs(across(a, b)) ** 2
        power[symbol] = power.get(symbol, 0.0) + dissipated
    force = np.zeros(batch + f.shape, dtype=complex)  # on the system, through the base's links
    for link in model.links:
        if BASE in (link.a, link.b):
            force = force - impedance(link) * motion(link.b if link.a == BASE else link.a)[0]
    supplied = 0.5 * np.real(force * np.conj(1j * omega * Z))
    return DamperPower(model.name, f, {s: np.array(p) for s, p in power.items()}, supplied)


def _forced_power(
    system: Any, dampers: list[tuple[str, str, str]], value: Any, f: np.ndarray, dof: str, batch: tuple
) -> DamperPower:
    """:func:`damper_power` for a unit harmonic force on ``dof`` (W per N^2)."""
    model = system.model
    omega = 2 * np.pi * f
    unit = np.zeros(model.n_dof, dtype=complex)
    unit[model.index(dof)] = 1.0
    shape = batch + omega.shape + (model.n_dof,)
    A = np.broadcast_to(system.dynamic_stiffness(omega), shape + (model.n_dof,))
    X = np.linalg.solve(A, np.broadcast_to(unit, shape)[..., None])[..., 0]
    return _motion_power(model, dampers, value, f, X, dof, np.ones(f.shape))


def _motion_power(
    model: Model,
    dampers: list[tuple[str, str, str]],
    value: Any,
    f: np.ndarray,
    X: np.ndarray,
    dof: str,
    force: np.ndarray,
) -> DamperPower:
    """Each damper's mean power ``0.5 c omega^2 |X_a - X_b|^2`` and the input ``0.5 Re{F conj(i omega X)}``."""
    omega = 2 * np.pi * f
    names = model.dof_names

    def motion(end: str) -> Any:
        return X[..., names.index(end)] if end in names else 0.0  # the ground does not move

    power: dict[str, np.ndarray] = {}
    for symbol, a, b in dampers:
        dissipated = 0.5 * value(symbol) * omega**2 * np.abs(motion(a) - motion(b)) ** 2
        power[symbol] = power.get(symbol, 0.0) + dissipated
    supplied = 0.5 * np.real(force * np.conj(1j * omega * X[..., model.index(dof)]))
    return DamperPower(model.name, f, {s: np.array(p) for s, p in power.items()}, supplied)


def harmonic_power(
    model: Model, values: Mapping[str, Any], f_hz: Any, X: np.ndarray, force_on: str, force: Any
) -> DamperPower:
    """The dampers' and the force's mean power of a given periodic motion, harmonic by harmonic (W).

    For a model with cubic springs solved by harmonic balance: the springs, the masses and the cubic
    springs store energy and dissipate none over a period, so the force's power equals the dampers'
    sum where the motion balances the force (to the balance's truncation).

    Parameters
    ----------
    model : Model
        The model (cubic springs allowed).
    values : mapping
        Its scalar parameter values.
    f_hz : array_like, shape (K,)
        The harmonics' frequencies (Hz).
    X : ndarray, complex, shape (K, n)
        The motion's complex amplitudes at each (m).
    force_on : str
        The DOF or output the force acts on.
    force : array_like, complex, shape (K,)
        The force's amplitudes (N).

    Returns
    -------
    DamperPower
        Shapes (1, K): each harmonic's power (W); sum over the harmonics for the total.

    Examples
    --------
    >>> from avglove.core.model import GROUND, Dof, Model, SpringDamper
    >>> one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(GROUND, "x", k="k", c="c")])
    >>> X = np.array([[1e-3j]])  # 1 mm at 1 Hz, a quarter period ahead of the 2 N force
    >>> p = harmonic_power(one, {"m": 1.0, "k": 10.0, "c": 3.0}, [1.0], X, "x", [2.0])
    >>> float(p.dampers["c"][0, 0]) == 0.5 * 3.0 * (2 * np.pi) ** 2 * 1e-6
    True
    """
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    dampers = [
        (s, a, b)
        for link in model.links
        for s in link.coefficients().get("C", ())
        for a, b in [(link.a, link.b)]
    ]

    def value(symbol: str) -> np.ndarray:
        return np.full((1, 1), float(values[symbol]))

    X = np.asarray(X, dtype=complex)[None]
    return _motion_power(model, dampers, value, f, X, force_on, np.asarray(force, dtype=complex)[None])


def _check_groups(groups: Mapping[str, Sequence[str]], *models: Model) -> dict[str, tuple[str, ...]]:
    known = {s for model in models for s, _, _ in _dampers(model)}
    out = {}
    for name, symbols in groups.items():
        symbols = tuple(symbols)
        if not symbols:
            raise AvgloveError(f"group {name!r} has no damping symbols")
        out[name] = symbols
    unknown = sorted(
        {s for symbols in out.values() for s in symbols} - known - set(DEFAULT_GROUPS["absorber"])
    )
    if unknown:
        raise AvgloveError(
            f"groups name {unknown}, which are not damping coefficients of the models; "
            f"allowed: {', '.join(sorted(known))}"
        )
    return out


@dataclass(frozen=True, eq=False)
class VPAResult(TabularResult):
    """The power of each substructure with and without the glove, and their ratio.

    Attributes
    ----------
    frequency_hz : ndarray, shape (F,)
    ungloved, gloved : DamperPower
    groups : dict of str to tuple of str

    Examples
    --------
    >>> r = vibration_power(bands="low")
    >>> r.frequency_hz.size, sorted(r.groups)[:2]
    (9, ['absorber', 'arm'])
    """

    frequency_hz: np.ndarray
    ungloved: DamperPower
    gloved: DamperPower
    groups: dict[str, tuple[str, ...]]

    def group(self, name: str) -> dict[str, np.ndarray | None]:
        """``{"ungloved", "gloved", "ratio"}`` of group ``name`` (first design), None where a model lacks it."""
        if name not in self.groups:
            raise AvgloveError(f"group = {name!r} is not allowed; allowed: {', '.join(self.groups)}")
        ungloved, gloved = self.ungloved.of(self.groups[name]), self.gloved.of(self.groups[name])
        ratio = None if ungloved is None or gloved is None else gloved / ungloved
        return {
            "ungloved": None if ungloved is None else ungloved[0],
            "gloved": None if gloved is None else gloved[0],
            "ratio": None if ratio is None else ratio[0],
        }

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (lists; a group the ungloved model lacks has no ungloved value and no ratio)."""
        groups = {}
        for name in self.groups:
            g = self.group(name)
            if g["gloved"] is None and g["ungloved"] is None:
                continue
            groups[name] = {key: value.tolist() for key, value in g.items() if value is not None}
        return {
            "frequency_hz": self.frequency_hz.tolist(),
            "input": {"ungloved": self.ungloved.input[0].tolist(), "gloved": self.gloved.input[0].tolist()},
            "groups": groups,
        }

    def columns(self) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {
            "frequency_hz": self.frequency_hz,
            "input_ungloved": self.ungloved.input[0],
            "input_gloved": self.gloved.input[0],
        }
        for name in self.groups:
            for key, value in self.group(name).items():
                if value is not None:
                    out[f"{name}_{key}"] = value
        return out


def vibration_power(
    params: Mapping[str, Any] = GEL_GLOVE,
    f_hz: Any = None,
    *,
    model: Model = GLOVED,
    reference: Model = UNGLOVED,
    groups: Mapping[str, Sequence[str]] = DEFAULT_GROUPS,
    bands: Any = None,
) -> VPAResult:
    """The VPA of each substructure, ungloved (``reference``) and gloved (``model``), per unit base acceleration.

    Parameters
    ----------
    params : mapping
        Parameter values (a :class:`~avglove.core.parameters.Parameters`, or a
        mapping that also holds an absorber's symbols).
    f_hz : array_like, optional
        Frequencies (Hz); or give ``bands``.
    bands : str or (int, int), optional
        A range: the band centres of ``"low"``, ``"medium"``, ``"high"`` or band numbers.
    groups : mapping of str to sequence of str
        Substructures (default :data:`DEFAULT_GROUPS`).
    model : Model, default GLOVED
        The gloved model.
    reference : Model, default UNGLOVED
        The bare hand.

    Returns
    -------
    VPAResult
        Both models' damper powers and the groups.

    Examples
    --------
    >>> r = vibration_power(f_hz=[16.0, 250.0])
    >>> g = r.group("palm")
    >>> bool(np.all(g["ratio"] > 0)), r.group("glove")["ungloved"] is None
    (True, True)
    """
    if (f_hz is None) == (bands is None):
        raise AvgloveError("give f_hz or bands, not both and not neither")
    f = band_centre_hz(band_numbers(bands)) if bands is not None else np.asarray(f_hz, dtype=float)
    checked = _check_groups(groups, model, reference)
    values = as_values(params)
    return VPAResult(
        np.atleast_1d(f), damper_power(values, f, reference), damper_power(values, f, model), checked
    )


def band_spectrum(spectrum: Any, bands: Any) -> np.ndarray:
    """Band rms accelerations (m/s^2) of ``"flat"``, ``"wh"`` or given values, over ``bands``.

    Parameters
    ----------
    spectrum : {"flat", "wh"} or array_like
        A named spectrum (:data:`SPECTRA`) or one r.m.s. value per band (m/s^2).
    bands : str or (int, int)
        The range.

    Returns
    -------
    ndarray
        The band r.m.s. accelerations (m/s^2).

    Examples
    --------
    >>> band_spectrum("flat", "high").tolist() == [1.0] * 9
    True
    """
    numbers = band_numbers(bands)
    if isinstance(spectrum, str):
        if spectrum == "flat":
            return np.full(numbers.size, FLAT_BAND_RMS_M_S2)
        if spectrum == "wh":
            return wh_weighting(band_centre_hz(numbers))
        raise AvgloveError(
            f"spectrum = {spectrum!r} is not allowed; allowed: {', '.join(SPECTRA)} or band values"
        )
    a = np.asarray(spectrum, dtype=float)
    if a.shape != numbers.shape or not np.all(np.isfinite(a) & (a >= 0)) or not np.any(a > 0):
        raise AvgloveError(
            f"a band spectrum needs {numbers.size} finite values >= 0, not all 0; got shape {a.shape}"
        )
    return a


BAND_MATCH = 0.02
"""How far (relative) a measured spectrum's frequency may lie from a band's exact centre (nominal 25 Hz: 0.5%)."""


def spectrum_in_bands(f_hz: Any, a_rms: Any, bands: Any) -> np.ndarray:
    """The rows of a measured one-third-octave spectrum that are the bands of a range, in band order.

    Each band must have exactly one row within :data:`BAND_MATCH` of its exact centre.

    Parameters
    ----------
    f_hz : array_like
        The measured band centres (Hz, nominal or exact).
    a_rms : array_like
        Their r.m.s. accelerations (m/s^2).
    bands : str or (int, int)
        The range.

    Returns
    -------
    ndarray
        One value per band of the range.

    Examples
    --------
    >>> from avglove.metrics.weighting import nominal_band_centre_hz
    >>> spectrum_in_bands(nominal_band_centre_hz([24, 23, 25]), [2.0, 1.0, 3.0], (23, 25)).tolist()
    [1.0, 2.0, 3.0]
    """
    f = np.asarray(f_hz, dtype=float)
    a = np.asarray(a_rms, dtype=float)
    if (
        f.ndim != 1
        or a.shape != f.shape
        or not np.all(np.isfinite(a) & (a >= 0))
        or not np.all(np.isfinite(f))
    ):
        raise AvgloveError(
            "a measured spectrum needs one finite acceleration_rms_m_s2 >= 0 per finite frequency_hz"
        )
    numbers = band_numbers(bands)
    picked = []
    for n, centre in zip(numbers, band_centre_hz(numbers)):
        close = np.flatnonzero(np.abs(f / centre - 1) <= BAND_MATCH)
        if close.size != 1:
            what = "has no row" if close.size == 0 else f"has {close.size} rows"
            raise AvgloveError(
                f"the spectrum {what} for band {int(n)} ({centre:.4g} Hz, within "
                f"{BAND_MATCH:.0%}): give one row per band of the range"
            )
        picked.append(int(close[0]))
    return a[picked]


def measured_band_spectrum(
    params: Mapping[str, Any],
    f_hz: Any,
    a_rms: Any,
    bands: Any,
    at: str = "handle",
    *,
    reference: Model = UNGLOVED,
) -> np.ndarray:
    """The base's band rms accelerations over ``bands`` from a measured one-third-octave spectrum.

    Parameters
    ----------
    params : mapping
        The parameters (the ungloved model carries a handle measurement to the base).
    f_hz, a_rms : array_like
        Band centre frequencies (Hz, nominal or exact) and band rms accelerations (m/s^2), as
        ``avglove exposure --spectrum`` reads them.
    bands : str or (int, int)
        The range: each of its bands must be in the spectrum (within :data:`BAND_MATCH` of its centre).
    at : {"handle", "base"}
        Where it was measured: at the steering wheel, taken as the handle motion of the ungloved
        system (as ISO 5349-2 measures with a bare hand; the base motion follows from the
        ungloved model, as in :func:`~avglove.metrics.exposure.predict_exposure`), or at the column base.
    reference : Model, default UNGLOVED
        The ungloved model that carries a handle measurement to the base (a hand's ``ungloved``).

    Returns
    -------
    ndarray
        The base's band r.m.s. accelerations (m/s^2), in band order.

    Examples
    --------
    >>> from avglove.metrics.weighting import nominal_band_centre_hz
    >>> f = nominal_band_centre_hz(np.arange(23, 32))
    >>> measured_band_spectrum({}, f, np.full(9, 2.0), "high", at="base").tolist() == [2.0] * 9
    True
    """
    from ..solvers.harmonic import harmonic_response

    if at not in ("handle", "base"):
        raise AvgloveError(f"at = {at!r} is not allowed; allowed: handle, base")
    a = spectrum_in_bands(f_hz, a_rms, bands)
    centres = band_centre_hz(band_numbers(bands))
    if at == "handle":
        a = a / np.abs(harmonic_response(reference.assemble(params), centres).dof("z_H"))
    if not np.any(a > 0):
        raise AvgloveError("the measured spectrum is 0 in every band of the range")
    return a


def vpa_transmissibility(result: VPAResult, spectrum: Any = "flat", bands: Any = None) -> dict[str, Any]:
    """Band powers, totals and the VPA-based transmissibility of each substructure for a band spectrum.

    ``result`` must be evaluated at the band centres of ``bands`` (as
    :func:`vibration_power` with ``bands=`` does). Band power: ``2 a_b^2
    P(f_b)``, in W for the band rms accelerations ``a_b`` of ``spectrum``.

    Parameters
    ----------
    result : VPAResult
        Powers at the band centres of ``bands``.
    spectrum : {"flat", "wh"} or array_like
        The band spectrum (:func:`band_spectrum`).
    bands : str or (int, int), optional
        The range (default: the bands of ``result``'s frequencies).

    Returns
    -------
    dict
        ``band_hz``, ``a_rms_m_s2``, ``input_total_w`` and ``groups``: per group its band and total
        powers ungloved and gloved (W) and ``transmissibility``, gloved over ungloved total.

    Examples
    --------
    >>> t = vpa_transmissibility(vibration_power(bands="high"), "flat", "high")
    >>> round(t["groups"]["palm"]["transmissibility"], 3)  # the gel glove: more power into the palm
    1.119
    """
    if bands is None:
        raise AvgloveError("bands must be given: the range whose band centres the result holds")
    a = band_spectrum(spectrum, bands)
    f = band_centre_hz(band_numbers(bands))
    if result.frequency_hz.shape != f.shape or not np.allclose(result.frequency_hz, f, rtol=1e-12):
        raise AvgloveError("the result is not evaluated at the band centres of bands")
    weight = 2 * a**2
    out: dict[str, Any] = {"band_hz": f.tolist(), "a_rms_m_s2": a.tolist(), "groups": {}}
    for name in result.groups:
        g = result.group(name)
        entry: dict[str, Any] = {}
        for key in ("ungloved", "gloved"):
            if g[key] is not None:
                entry[f"{key}_band_w"] = (weight * g[key]).tolist()
                entry[f"{key}_total_w"] = float(np.sum(weight * g[key]))
        if g["ungloved"] is not None and g["gloved"] is not None:
            entry["transmissibility"] = entry["gloved_total_w"] / entry["ungloved_total_w"]
        if entry:
            out["groups"][name] = entry
    out["input_total_w"] = {
        key: float(np.sum(weight * getattr(result, key).input[0])) for key in ("ungloved", "gloved")
    }
    return out


def hand_groups(hand: Any) -> dict[str, tuple[str, ...]]:
    """The substructures of a hand on the wheel: its own dampers' groups, then the glove's, the pad's and an
    absorber's as :data:`DEFAULT_GROUPS` has them (for the thesis's hand: :data:`DEFAULT_GROUPS` itself).

    Parameters
    ----------
    hand : Hand
        The hand (:class:`~avglove.core.hands.Hand`), whose :attr:`~avglove.core.hands.Hand.damper_groups`
        lead.

    Returns
    -------
    dict of str to tuple of str

    Examples
    --------
    >>> from avglove.core.hands import hand_preset
    >>> hand_groups(hand_preset("thesis")) == DEFAULT_GROUPS
    True
    """
    return {**hand.damper_groups, **{k: DEFAULT_GROUPS[k] for k in ("glove", "pad", "absorber")}}


def power_conventions(spectrum: str | None) -> dict[str, Any]:
    """The conventions of the power numbers, as ``avglove power``'s JSON says them (units, normalisation, groups).

    Parameters
    ----------
    spectrum : str or None
        The band spectrum of the numbers, if any (adds what a band carries).

    Returns
    -------
    dict
        ``unit``, ``damper_power``, ``input``, ``ratio``, ``groups`` and, with a
        spectrum, ``spectrum``, ``band_power`` and ``transmissibility``.

    Examples
    --------
    >>> power_conventions(None)["groups"]["palm"]
    ['c_3']
    """
    out: dict[str, Any] = {
        "unit": "W per (m/s^2)^2: mean power per unit base acceleration amplitude (1 m/s^2 peak)",
        "damper_power": "0.5 c omega^2 |X_a - X_b|^2 per damping symbol; parallel coefficients split in proportion",
        "input": "0.5 Re{F conj(V)} of the base's links: equals the sum over every damper",
        "ratio": "gloved / ungloved power of the group",
        "groups": {name: list(symbols) for name, symbols in DEFAULT_GROUPS.items()},
    }
    if spectrum is not None:
        out["spectrum"] = spectrum
        out["band_power"] = "2 a_rms^2 P(f_band) in W, for the band rms acceleration a_rms (m/s^2)"
        out["transmissibility"] = (
            "the gloved over the ungloved total power of the group over the range's bands"
        )
    return out
