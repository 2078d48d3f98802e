"""Modal analysis and the amplification/isolation zones of the palm and fingers (Sec. 4.2).

- **Undamped** modes solve ``K phi = omega^2 M phi`` (:func:`scipy.linalg.eigh`),
  with the base held fixed; mode shapes are mass-normalised.
- **Damped** modes are the eigenvalues ``lambda = -zeta omega_n +- i omega_d`` of
  the first-order state matrix: natural frequency ``|lambda| / 2 pi``, damping
  ratio ``-Re(lambda) / |lambda|``, damped frequency ``Im(lambda) / 2 pi``.

The thesis's rule: a site isolates where ``f / f_n > sqrt(2)`` and amplifies
below, with boundaries at 322 Hz (fingers) and 43 Hz (palm). It does not say
what "the natural frequency of the palm/fingers" is. avglove uses the
**bone mass on its tissue spring**, the tissue held by the handle:
``f_n,finger = sqrt(k_2 / m_f) / 2 pi`` and ``f_n,palm = sqrt(k_3 / m_p) / 2 pi``,
which gives 322.0 Hz for the fingers (the thesis's value to 0.01%) and 43.9 Hz
for the palm. Two alternatives are reported beside it: the undamped mode of
the ungloved model in which the site moves most, and the peak of the
relative transmissibility (30.5 Hz for the palm, which gives 43.1 Hz).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import linalg

from ..core.handarm import UNGLOVED
from ..core.model import LinearSystem
from ..metrics.transmissibility import transmissibility
from ..solvers.timeseries import state_space
from ..thesis import thesis_values

__all__ = ["Modes", "modal_analysis", "ZoneBoundary", "zone_boundaries", "SQRT2"]

SQRT2 = float(np.sqrt(2.0))
"""sqrt(2): a 1-DOF base-excited system amplifies below ``sqrt(2) f_n`` and isolates above it."""

_DEFINITION = {
    "finger": ("k_2", "m_f"),
    "palm": ("k_3", "m_p"),
}


@dataclass(frozen=True, eq=False)
class Modes:
    """Undamped and damped modes of an unbatched system.

    Attributes
    ----------
    dofs : tuple of str
    undamped_hz : ndarray, shape (n,)
        Ascending undamped natural frequencies (Hz).
    shapes : ndarray, shape (n, n)
        Mass-normalised mode shapes, one per column.
    damped_natural_hz, damped_hz, damping_ratio : ndarray, shape (n,)
        ``|lambda| / 2 pi``, ``Im(lambda) / 2 pi`` and ``-Re(lambda) / |lambda|``
        of the state-matrix eigenvalues with ``Im >= 0``, by ``|lambda|``
        (an overdamped pair gives two real eigenvalues, ``damped_hz = 0``).
    damped_shapes : ndarray, complex, shape (n, n)
        Displacement part of the state eigenvectors, largest entry 1.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, UNGLOVED
    >>> modes = modal_analysis(UNGLOVED.assemble(GEL_GLOVE))
    >>> len(modes.dofs), bool(modes.undamped_hz[0] < modes.undamped_hz[-1])
    (4, True)
    """

    dofs: tuple[str, ...]
    undamped_hz: np.ndarray
    shapes: np.ndarray
    damped_natural_hz: np.ndarray
    damped_hz: np.ndarray
    damping_ratio: np.ndarray
    damped_shapes: np.ndarray

    def dominant_mode(self, dof: str) -> int:
        """Index of the undamped mode whose shape, scaled to a largest entry of 1, is largest at ``dof``.

        Ties (several modes with the site at 1) go to the higher frequency,
        the mode in which the site moves against the rest.
        """
        i = self.dofs.index(dof)
        scaled = np.abs(self.shapes) / np.max(np.abs(self.shapes), axis=0)
        share = np.round(scaled[i], 6)
        return int(np.flatnonzero(share == share.max())[-1])


def modal_analysis(system: LinearSystem) -> Modes:
    """Undamped and damped natural frequencies and mode shapes (base held fixed).

    Parameters
    ----------
    system : LinearSystem
        An unbatched assembled system (the base held fixed).

    Returns
    -------
    Modes
        Undamped and damped natural frequencies, damping ratios and mode shapes.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, UNGLOVED
    >>> modes = modal_analysis(UNGLOVED.assemble(GEL_GLOVE))
    >>> [round(float(f), 1) for f in modes.undamped_hz]
    [3.8, 7.1, 39.4, 233.6]
    """
    w2, shapes = linalg.eigh(system.K, system.M)
    ss = state_space(system)
    lam, vectors = np.linalg.eig(ss.A)
    keep = lam.imag >= 0
    lam, vectors = lam[keep], vectors[:, keep]
    order = np.argsort(np.abs(lam), kind="stable")
    lam, vectors = lam[order], vectors[: system.n_dof, order]
    vectors = vectors / vectors[np.argmax(np.abs(vectors), axis=0), np.arange(vectors.shape[1])]
    return Modes(
        dofs=system.model.dof_names,
        undamped_hz=np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi),
        shapes=shapes,
        damped_natural_hz=np.abs(lam) / (2 * np.pi),
        damped_hz=lam.imag / (2 * np.pi),
        damping_ratio=-lam.real / np.abs(lam),
        damped_shapes=vectors,
    )


@dataclass(frozen=True)
class ZoneBoundary:
    """The amplification/isolation boundary ``sqrt(2) f_n`` of one site, by three definitions.

    Attributes
    ----------
    site : str
        ``"finger"`` or ``"palm"``.
    natural_hz : float
        ``f_n``: the bone mass on its tissue spring (Hz).
    boundary_hz : float
        ``sqrt(2) f_n`` (Hz).
    thesis_boundary_hz : float
        The thesis's boundary (Hz).
    definition : str
        ``f_n``'s definition, in words.
    dominant_mode_hz : float
        The ungloved model's mode dominated by the site (Hz), an alternative ``f_n``.
    relative_peak_hz : float
        Where the relative transmissibility peaks (Hz), another.

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> finger = zone_boundaries(GEL_GLOVE)["finger"]
    >>> finger.thesis_boundary_hz, abs(finger.rel_diff) < 5e-3
    (322.0, True)
    """

    site: str
    natural_hz: float
    boundary_hz: float
    thesis_boundary_hz: float
    definition: str
    dominant_mode_hz: float
    relative_peak_hz: float

    @property
    def rel_diff(self) -> float:
        return self.boundary_hz / self.thesis_boundary_hz - 1

    def zone(self, f_hz: float) -> str:
        """``"amplification"`` below the boundary, ``"isolation"`` above."""
        return "isolation" if f_hz > self.boundary_hz else "amplification"


def zone_boundaries(params: Mapping[str, Any]) -> dict[str, ZoneBoundary]:
    """Zone boundaries of the fingers and the palm (see the module docstring).

    Parameters
    ----------
    params : Parameters or mapping
        The parameters.

    Returns
    -------
    dict of str to ZoneBoundary
        ``{"finger", "palm"}``.

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> b = zone_boundaries(GEL_GLOVE)
    >>> round(b["finger"].boundary_hz, 1), round(b["palm"].boundary_hz, 1)
    (322.0, 43.9)
    """
    study = thesis_values()["damping_study_hz"]
    modes = modal_analysis(UNGLOVED.assemble(params))
    f = np.linspace(1.0, 600.0, 59901)
    relative = transmissibility(params, f)
    out = {}
    for site, (k, m) in _DEFINITION.items():
        natural = float(np.sqrt(params[k] / params[m]) / (2 * np.pi))
        y = relative.site(site).relative
        peaks = np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] > y[2:])) + 1
        # the relative-transmissibility peak nearest the bone-on-tissue frequency
        peak = float(f[peaks[np.argmin(np.abs(f[peaks] - natural))]]) if peaks.size else float("nan")
        dof = UNGLOVED.outputs[site]
        out[site] = ZoneBoundary(
            site=site,
            natural_hz=natural,
            boundary_hz=SQRT2 * natural,
            thesis_boundary_hz=float(study[site]["zone_boundary"]),
            definition=f"sqrt({k} / {m}) / 2 pi: the {site} bone mass on its tissue spring",
            dominant_mode_hz=float(modes.undamped_hz[modes.dominant_mode(dof)]),
            relative_peak_hz=peak,
        )
    return out
