"""Unweighted, relative and W_h-weighted transmissibility at the palm and the fingers.

- Unweighted (Eqs. 3.11-3.12): ``t_p = |z_p| / Z_0`` and ``t_f = |z_f| / Z_0``,
  with and without the glove.
- Relative (Eq. 3.13): ``T_p = t_p(glove) / t_p(no glove)``, likewise ``T_f``.
- Weighted (Eqs. 5.1-5.4), over one-third-octave bands ``i_L .. i_u`` with
  centre frequencies ``f_i = 10**(i/10)`` Hz:
  ``t_w = sqrt(sum((t_i omega_i^2 W_h(f_i))^2) / sum((omega_i^2 W_h(f_i))^2))``,
  the ratio of the W_h-weighted r.m.s. acceleration at the site to that of the
  base, and ``T_pw = t_pw(glove) / t_pw(no glove)``, ``T_fw`` likewise.

Everything is batched: parameter arrays give leading design axes. The
ungloved model reads only hand-arm and wheel symbols, so when only glove
parameters vary it is solved once, not once per design.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.handarm import GLOVED, UNGLOVED
from ..core.model import Model
from ..errors import AvgloveError, SingularSystemError
from ..limits import SITES
from ..results import TabularResult, flat_table, jsonable, scalar_or_array
from ..solvers.harmonic import HarmonicResponse, harmonic_response
from .weighting import band_centre_hz, band_numbers, wh_weighting

__all__ = [
    "SITES",
    "SiteTransmissibility",
    "TransmissibilityResult",
    "WeightedTransmissibility",
    "transmissibility",
    "transmissibility_frfs",
    "weighted_transmissibility",
    "weighted_ratio",
]


@dataclass(frozen=True, eq=False)
class SiteTransmissibility:
    """Transmissibility at one site.

    Attributes
    ----------
    ungloved, gloved : ndarray
        Unweighted transmissibility ``t = |z| / Z_0`` without and with the glove.
    relative : ndarray
        ``gloved / ungloved`` (``T_p`` or ``T_f``).

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> palm = transmissibility(GEL_GLOVE, [100.0]).palm
    >>> bool(abs(palm.relative[0] - palm.gloved[0] / palm.ungloved[0]) < 1e-15)
    True
    """

    ungloved: np.ndarray
    gloved: np.ndarray
    relative: np.ndarray

    @classmethod
    def from_pair(cls, ungloved: np.ndarray, gloved: np.ndarray) -> SiteTransmissibility:
        ungloved, gloved = np.broadcast_arrays(ungloved, gloved)
        return cls(ungloved=ungloved, gloved=gloved, relative=gloved / ungloved)

    def to_dict(self) -> dict[str, Any]:
        return {k: jsonable(getattr(self, k)) for k in ("ungloved", "gloved", "relative")}


@dataclass(frozen=True, eq=False)
class TransmissibilityResult(TabularResult):
    """Unweighted and relative transmissibility at the palm and fingers over frequency.

    Attributes
    ----------
    frequency_hz : ndarray, shape (F,)
        The frequencies (Hz).
    palm, finger : SiteTransmissibility
        Arrays of shape batch + (F,).

    Examples
    --------
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> r = transmissibility(GEL_GLOVE, [10.0, 100.0])
    >>> r.palm.relative.shape, r.site("finger") is r.finger
    ((2,), True)
    """

    frequency_hz: np.ndarray
    palm: SiteTransmissibility
    finger: SiteTransmissibility

    @property
    def batch_shape(self) -> tuple[int, ...]:
        return self.palm.gloved.shape[:-1]

    def site(self, name: str) -> SiteTransmissibility:
        """Return the palm or finger result by name."""
        if name not in SITES:
            raise ValueError(f"site = {name!r} is not allowed; allowed: {', '.join(SITES)}")
        return getattr(self, name)

    def at(self, f_hz: Any) -> TransmissibilityResult:
        """The result at some of its frequencies, in the order given (exactly as solved, no interpolation).

        Parameters
        ----------
        f_hz : array_like, shape (G,)
            Frequencies (Hz), each one of :attr:`frequency_hz`.

        Returns
        -------
        TransmissibilityResult
            The same transmissibilities, at ``f_hz``.

        Raises
        ------
        AvgloveError
            Where a frequency was not solved.

        Examples
        --------
        >>> from avglove import GEL_GLOVE, transmissibility
        >>> r = transmissibility(GEL_GLOVE, [10.0, 100.0, 1000.0])
        >>> bool(r.at([100.0]).palm.relative[0] == r.palm.relative[1])
        True
        """
        wanted = np.atleast_1d(np.asarray(f_hz, dtype=float))
        order = np.argsort(self.frequency_hz, kind="stable")
        where = order[np.clip(np.searchsorted(self.frequency_hz, wanted, sorter=order), 0, order.size - 1)]
        missing = wanted[self.frequency_hz[where] != wanted]
        if missing.size:
            raise AvgloveError(f"the result was not solved at {missing[:3].tolist()} Hz")

        def pick(site: SiteTransmissibility) -> SiteTransmissibility:
            # in C order, as solved: a sum over the frequencies adds in the same order, to the last bit
            kinds = ("ungloved", "gloved", "relative")
            return SiteTransmissibility(*(np.ascontiguousarray(getattr(site, k)[..., where]) for k in kinds))

        return TransmissibilityResult(frequency_hz=wanted, palm=pick(self.palm), finger=pick(self.finger))

    def weighted(self, bands: Any = "medium") -> WeightedTransmissibility:
        """The W_h-weighted transmissibility over a band range, from this result's band centres.

        Parameters
        ----------
        bands : {"low", "medium", "high"} or (int, int), default "medium"
            As :func:`weighted_transmissibility`; the result must hold the range's band centres
            (:func:`~avglove.metrics.weighting.band_centre_hz`).

        Returns
        -------
        WeightedTransmissibility
            What :func:`weighted_transmissibility` returns for the same design, to the last bit.

        Examples
        --------
        >>> from avglove import GEL_GLOVE, band_centre_hz, transmissibility, weighted_transmissibility
        >>> r = transmissibility(GEL_GLOVE, band_centre_hz(range(6, 32)))
        >>> r.weighted("high").T_pw == weighted_transmissibility(GEL_GLOVE, "high").T_pw
        True
        """
        numbers = band_numbers(bands)
        centres = self.at(band_centre_hz(numbers))
        sites = {s: (centres.site(s).ungloved, centres.site(s).gloved) for s in SITES}
        return _weighted(bands, numbers, centres.frequency_hz, sites)

    def to_dict(self) -> dict[str, Any]:
        """The CLI's JSON shape: ``{"frequency_hz": [...], "palm": {...}, "finger": {...}}``."""
        return {
            "frequency_hz": jsonable(self.frequency_hz),
            "palm": self.palm.to_dict(),
            "finger": self.finger.to_dict(),
        }

    def columns(self) -> dict[str, np.ndarray]:
        """Flat columns ``frequency_hz, palm_ungloved, ..., finger_relative``."""
        fields = {
            f"{site}_{kind}": getattr(self.site(site), kind)
            for site in SITES
            for kind in ("ungloved", "gloved", "relative")
        }
        return flat_table(self.frequency_hz, self.batch_shape, fields)

    def plot(self, kind: str = "relative", ax: Any = None, **kwargs: Any) -> Any:
        """Plot one kind (``"relative"``, ``"gloved"``, ``"ungloved"``) for both sites.

        Returns the matplotlib figure; see :func:`avglove.plotting.plot_transmissibility`.
        """
        from ..plotting import plot_transmissibility

        return plot_transmissibility(self, kind=kind, ax=ax, **kwargs)


@dataclass(frozen=True, eq=False)
class WeightedTransmissibility:
    """W_h-weighted transmissibility over a band range (Eqs. 5.1-5.4).

    Attributes
    ----------
    bands : ndarray of int
        The inclusive one-third-octave band numbers.
    frequency_hz : ndarray
        Their centre frequencies ``10**(n/10)`` Hz.
    weighting : ndarray
        ``W_h`` at the centre frequencies.
    palm, finger : SiteTransmissibility
        ``ungloved`` and ``gloved`` are the weighted ``t_w``; ``relative`` is
        ``T_pw`` (palm) or ``T_fw`` (finger). Shape: the batch shape.
    bands_name : str or None
        The range name (``"low"``, ``"medium"``, ``"high"``) when one was given.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, weighted_transmissibility
    >>> w = weighted_transmissibility(GEL_GLOVE, "high")
    >>> w.bands.tolist()[:3], round(w.T_pw, 4) == round(float(w.palm.relative), 4)
    ([23, 24, 25], True)
    """

    bands: np.ndarray
    frequency_hz: np.ndarray
    weighting: np.ndarray
    palm: SiteTransmissibility
    finger: SiteTransmissibility
    bands_name: str | None = None

    @property
    def T_pw(self) -> np.ndarray | float:
        """Relative weighted palm transmissibility (Eq. 5.3)."""
        return scalar_or_array(self.palm.relative)

    @property
    def T_fw(self) -> np.ndarray | float:
        """Relative weighted finger transmissibility (Eq. 5.4)."""
        return scalar_or_array(self.finger.relative)

    def to_dict(self) -> dict[str, Any]:
        """The CLI's JSON shape: ``{"bands": [...], "T_pw": ..., "T_fw": ...}`` plus details."""
        return {
            "bands": [int(b) for b in self.bands],
            "T_pw": jsonable(self.T_pw),
            "T_fw": jsonable(self.T_fw),
            "frequency_hz": jsonable(self.frequency_hz),
            "t_pw": {"ungloved": jsonable(self.palm.ungloved), "gloved": jsonable(self.palm.gloved)},
            "t_fw": {"ungloved": jsonable(self.finger.ungloved), "gloved": jsonable(self.finger.gloved)},
        }


def _responses(
    params: Mapping[str, Any],
    f_hz: Any,
    reference: Model | HarmonicResponse,
    model: Model,
    check_singular: bool,
) -> tuple[HarmonicResponse, HarmonicResponse]:
    """The ungloved and gloved responses (``reference`` a model, or its response already solved at ``f_hz``)."""
    gloved = harmonic_response(model.assemble(params), f_hz, check_singular=check_singular)
    if isinstance(reference, HarmonicResponse):
        if not np.array_equal(reference.frequency_hz, gloved.frequency_hz):
            raise AvgloveError("reference response was solved at other frequencies than requested")
        return reference, gloved
    return harmonic_response(reference.assemble(params), f_hz, check_singular=check_singular), gloved


def transmissibility_frfs(
    params: Mapping[str, Any], f_hz: Any, *, reference: Model = UNGLOVED, model: Model = GLOVED
) -> dict[str, np.ndarray]:
    """The complex transmissibilities (response per unit base motion, with phase) at the palm and fingers.

    Parameters
    ----------
    params : Parameters or mapping
        One design or a batch.
    f_hz : array_like, shape (F,)
        Frequencies (Hz).
    reference, model : Model, optional
        The ungloved and gloved models (default the thesis's).

    Returns
    -------
    dict of str to ndarray, complex
        ``palm_ungloved``, ``palm_gloved``, ``palm_relative`` (gloved over ungloved) and the same for the
        fingers; their moduli are :func:`transmissibility`'s ``t`` and ``T``.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> frfs = transmissibility_frfs(GEL_GLOVE, [100.0])
    >>> bool(abs(abs(frfs["palm_relative"][0]) - transmissibility(GEL_GLOVE, [100.0]).palm.relative[0]) < 1e-15)
    True
    """
    ungloved, gloved = _responses(params, f_hz, reference, model, True)
    out = {}
    for site in SITES:
        bare, worn = ungloved.dof(site) / ungloved.Z_0, gloved.dof(site) / gloved.Z_0
        out |= {f"{site}_ungloved": bare, f"{site}_gloved": worn, f"{site}_relative": worn / bare}
    return out


def _site_amplitudes(
    params: Mapping[str, Any],
    f_hz: Any,
    reference: Model | HarmonicResponse,
    model: Model,
    check_singular: bool = True,
) -> tuple[np.ndarray, dict[str, tuple[np.ndarray, np.ndarray]]]:
    """Solve both models; return frequencies and ``{site: (t_ungloved, t_gloved)}``.

    ``reference`` may be a model, or its response already solved at ``f_hz``.
    """
    ungloved, gloved = _responses(params, f_hz, reference, model, check_singular)
    t = {s: (np.abs(ungloved.dof(s)) / ungloved.Z_0, np.abs(gloved.dof(s)) / gloved.Z_0) for s in SITES}
    if not check_singular and not all(np.all(np.isfinite(v)) for pair in t.values() for v in pair):
        raise SingularSystemError(f"the {model.name} model gave non-finite responses (singular system)")
    return gloved.frequency_hz, t


def transmissibility(
    params: Mapping[str, Any],
    f_hz: Any,
    *,
    reference: Model | HarmonicResponse = UNGLOVED,
    model: Model = GLOVED,
    check_singular: bool = True,
) -> TransmissibilityResult:
    """Unweighted and relative palm and finger transmissibility at the given frequencies.

    Parameters
    ----------
    params : Parameters or mapping
        Parameter values (arrays give leading batch axes).
    f_hz : array_like, shape (F,)
        Frequencies (Hz), finite and >= 0.
    reference : Model or HarmonicResponse, optional
        The ungloved reference model (default the thesis's 4-DOF model), or its response already
        solved at ``f_hz`` (reused, not re-solved: a bare hand that stays while the glove changes).
    model : Model, optional
        The gloved model (default the 6-DOF model). Both need ``palm`` and ``finger`` outputs.
    check_singular : bool, default True
        Check for singular systems with a batched SVD; when False, non-finite
        results still raise :class:`SingularSystemError`.

    Returns
    -------
    TransmissibilityResult

    Examples
    --------
    >>> from avglove import GEL_GLOVE, transmissibility
    >>> r = transmissibility(GEL_GLOVE, [100.0])
    >>> round(float(r.palm.relative[0]), 4) == round(float(r.palm.gloved[0] / r.palm.ungloved[0]), 4)
    True
    """
    f, sites = _site_amplitudes(params, f_hz, reference, model, check_singular)
    return TransmissibilityResult(
        frequency_hz=f,
        palm=SiteTransmissibility.from_pair(*sites["palm"]),
        finger=SiteTransmissibility.from_pair(*sites["finger"]),
    )


def weighted_ratio(t: Any, f_hz: Any, axis: int = -1) -> np.ndarray:
    """W_h-weighted r.m.s. ratio of Eqs. 5.1-5.2 for transmissibilities ``t`` at ``f_hz``.

    ``sqrt(sum((t omega^2 W_h)^2) / sum((omega^2 W_h)^2))`` over ``axis``, which
    holds the bands (``f_hz`` matches its length).

    Parameters
    ----------
    t : array_like
        Transmissibilities, the bands along ``axis``.
    f_hz : array_like, shape (B,)
        The band centre frequencies (Hz).
    axis : int, default -1
        The axis of ``t`` that holds the bands.

    Returns
    -------
    ndarray
        The weighted ratio, ``t``'s shape without ``axis``.

    Examples
    --------
    A flat transmissibility of 0.5 has a weighted value of 0.5:

    >>> float(weighted_ratio([0.5, 0.5, 0.5], [10.0, 20.0, 40.0]))
    0.5
    """
    f = np.asarray(f_hz, dtype=float)
    return _ratio(np.moveaxis(np.asarray(t, dtype=float), axis, -1), (2 * np.pi * f) ** 2 * wh_weighting(f))


def _ratio(t: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """:func:`weighted_ratio` over the last axis, given the bands' ``omega^2 W_h``."""
    return np.sqrt(np.sum((t * weight) ** 2, axis=-1) / np.sum(weight**2))


def weighted_transmissibility(
    params: Mapping[str, Any],
    bands: Any = "medium",
    *,
    reference: Model | HarmonicResponse = UNGLOVED,
    model: Model = GLOVED,
    check_singular: bool = True,
) -> WeightedTransmissibility:
    """W_h-weighted palm and finger transmissibility over a band range (Eqs. 5.1-5.4).

    Parameters
    ----------
    params : Parameters or mapping
        Parameter values (arrays give leading batch axes).
    bands : {"low", "medium", "high"} or (int, int), default "medium"
        A named range (low 6..14, medium 14..23, high 23..31) or the first
        and last one-third-octave band numbers.
    reference : Model or HarmonicResponse, optional
        The ungloved reference model (default the 4-DOF model), or its
        response already solved at the band centres (reused, not re-solved).
    model : Model, optional
        The gloved model (default the 6-DOF model).
    check_singular : bool, default True
        Check the dynamic stiffness for singularity (a batched SVD); when
        False, non-finite results still raise :class:`SingularSystemError`.

    Returns
    -------
    WeightedTransmissibility
        ``T_pw`` and ``T_fw`` have the batch shape of ``params``.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, weighted_transmissibility
    >>> w = weighted_transmissibility(GEL_GLOVE, "high")
    >>> 0 < w.T_pw < 1
    True
    """
    numbers = band_numbers(bands)
    centres = band_centre_hz(numbers)
    f, sites = _site_amplitudes(params, centres, reference, model, check_singular)
    return _weighted(bands, numbers, f, sites)


def _weighted(
    bands: Any, numbers: np.ndarray, f: np.ndarray, sites: Mapping[str, tuple[np.ndarray, np.ndarray]]
) -> WeightedTransmissibility:
    """The weighted result of ``{site: (t_ungloved, t_gloved)}`` at the band centres ``f``."""
    weighting = wh_weighting(f)
    weight = (2 * np.pi * f) ** 2 * weighting
    weighted = {
        s: SiteTransmissibility.from_pair(_ratio(np.asarray(u, dtype=float), weight), _ratio(g, weight))
        for s, (u, g) in sites.items()
    }
    return WeightedTransmissibility(
        bands=numbers,
        frequency_hz=f,
        weighting=weighting,
        palm=weighted["palm"],
        finger=weighted["finger"],
        bands_name=bands if isinstance(bands, str) else None,
    )
