"""Parametric, damping and 1-DOF studies of the glove (Secs. 4.2 and 5.1).

- :func:`sweep` varies one parameter, or several together (a tied pair such
  as ``("k_6", "k_7")``), over a list of values in one batched solve.
- :func:`damping_study` gives the relative transmissibility at the
  amplification and isolation frequencies ``f_A``, ``f_I`` against a damping
  coefficient (Figs. 4.6-4.7), with its minimum and the crossings of the two
  curves (``c_6*``, ``c_7*``, ``c_4*`` of the text).
- :func:`one_dof` is the 1-DOF approximation of Sec. 5.1: a main mass on the
  glove's suspension, base-excited by the handle. The thesis does not say
  which masses are "main"; avglove takes the masses the glove suspension
  touches directly, tissue and glove layer: the finger ``m_tf + m_g3`` on
  ``(k_6, c_6)`` and the palm ``m_tp + m_g4`` on ``(k_7, c_7)``. Over
  400-1250 Hz the palm's 1-DOF model is then the closer to the 6-DOF
  relative transmissibility (r.m.s. log10 error 0.13 against the finger's
  0.34), as Sec. 5.1 says; its largest deviation is still beyond what
  :data:`avglove.reproduce.claims.FAIR` calls fair, so ``claims.csv`` records
  Sec. 5.1's "fairly" as not holding. Taking the bone masses as well
  (``m_p + m_g2 + m_tp + m_g4``) puts the palm resonance at 84 Hz and misses
  the high range by a factor of ten.

Spreads (the thesis does not give its values): every glove parameter of
Figs. 4.2-4.5 at 0.25, 0.5, 1, 2 and 4 times its Table 4.1 value, one at a
time, the others at the preset (:data:`SPREAD`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.checks import as_frequencies_hz
from ..core.handarm import GLOVED, UNGLOVED
from ..core.model import BASE, Dof, Model, SpringDamper
from ..core.parameters import GEL_GLOVE, Parameters
from ..errors import AvgloveError
from ..metrics.designs import site_responses
from ..metrics.transmissibility import SITES, SiteTransmissibility
from ..results import TabularResult
from ..solvers.harmonic import harmonic_response
from ..thesis import thesis_values

__all__ = [
    "SPREAD",
    "PALM_SIDE",
    "FINGER_SIDE",
    "SWEEP_HZ",
    "DAMPING_RANGE_N_S_M",
    "ONE_DOF_SWEEP_HZ",
    "SweepResult",
    "sweep",
    "DampingStudy",
    "damping_study",
    "ONE_DOF_MASSES",
    "one_dof",
    "one_dof_model",
]

SPREAD = (0.25, 0.5, 1.0, 2.0, 4.0)
"""Factors on the Table 4.1 value used for the parametric figures."""
PALM_SIDE = ("m_g6", "m_g4", "m_g2", "c_7", "k_7")
"""The palm-side glove parameters, in the panel order of Figs. 4.2 and 4.4."""
FINGER_SIDE = ("m_g5", "m_g3", "m_g1", "c_6", "k_6")
"""The finger-side glove parameters, in the panel order of Fig. 4.5."""
SWEEP_HZ = (1.0, 500.0)
"""The frequency range of Figs. 4.2-4.5 (Hz)."""
DAMPING_RANGE_N_S_M = (1e-2, 1e5)
"""The damping values of the damping study, Figs. 4.6-4.7 (N s/m, log-spaced)."""
ONE_DOF_SWEEP_HZ = (200.0, 1250.0)
"""The frequency range of Fig. 5.3, the palm's 1-DOF model over k_7 and c_7 (Hz)."""

ONE_DOF_MASSES: Mapping[str, tuple[tuple[str, ...], str, str]] = {
    "finger": (("m_tf", "m_g3"), "k_6", "c_6"),
    "palm": (("m_tp", "m_g4"), "k_7", "c_7"),
}
"""The 1-DOF approximations: (main masses, stiffness, damping) per site."""


@dataclass(frozen=True, eq=False)
class SweepResult(TabularResult):
    """Transmissibility for each value of the swept parameter(s).

    Attributes
    ----------
    names : tuple of str
        The swept parameters (set together to each value).
    values : ndarray, shape (V,)
    frequency_hz : ndarray, shape (F,)
    palm, finger : SiteTransmissibility
        ``ungloved``, ``gloved`` and ``relative``, shape (V, F).

    Examples
    --------
    >>> r = sweep("m_g4", [0.03, 0.06], [10.0, 100.0, 300.0])
    >>> r.label, r.palm.relative.shape
    ('m_g4', (2, 3))
    """

    names: tuple[str, ...]
    values: np.ndarray
    frequency_hz: np.ndarray
    palm: SiteTransmissibility
    finger: SiteTransmissibility

    def site(self, name: str) -> SiteTransmissibility:
        return getattr(self, name)

    @property
    def label(self) -> str:
        return " = ".join(self.names)

    def columns(self) -> dict[str, np.ndarray]:
        """Long table: ``value, frequency_hz, palm_ungloved, ..., finger_relative``."""
        n_v, n_f = self.values.size, self.frequency_hz.size
        out = {"value": np.repeat(self.values, n_f), "frequency_hz": np.tile(self.frequency_hz, n_v)}
        for site in SITES:
            for kind in ("ungloved", "gloved", "relative"):
                out[f"{site}_{kind}"] = np.broadcast_to(getattr(self.site(site), kind), (n_v, n_f)).reshape(
                    -1
                )
        return out


def sweep(
    names: str | Sequence[str],
    values: Any,
    f_hz: Any,
    base: Parameters = GEL_GLOVE,
) -> SweepResult:
    """Transmissibility over frequency for each value of one parameter or a tied group.

    Solved by the structure-aware kernel (:func:`avglove.metrics.designs.site_responses`).

    Parameters
    ----------
    names : str or sequence of str
        A parameter, or parameters set together to each value (``("k_6", "k_7")``).
    values : array_like, shape (V,)
    f_hz : array_like, shape (F,)
    base : Parameters
        Everything else.

    Returns
    -------
    SweepResult

    Examples
    --------
    >>> r = sweep("k_6", [1e5, 1e6], [10.0, 100.0])
    >>> r.finger.relative.shape
    (2, 2)
    """
    group = (names,) if isinstance(names, str) else tuple(names)
    v = np.asarray(values, dtype=float).reshape(-1)
    if v.size == 0:
        raise AvgloveError("values: give at least one value to sweep")
    params = base.replace(**{name: v for name in group})  # validates names and values
    f = as_frequencies_hz(f_hz)
    gloved = site_responses(params.as_dict(), v.size, f, GLOVED)
    if set(group) & UNGLOVED.symbols:
        ungloved = site_responses(params.as_dict(), v.size, f, UNGLOVED)
    else:
        h = harmonic_response(UNGLOVED.assemble(base), f)
        ungloved = {site: h.dof(site)[None, :] for site in SITES}
    sites = {s: SiteTransmissibility.from_pair(np.abs(ungloved[s]), np.abs(gloved[s])) for s in SITES}
    return SweepResult(group, v, f, sites["palm"], sites["finger"])


@dataclass(frozen=True, eq=False)
class DampingStudy(TabularResult):
    """Relative transmissibility of one site at ``f_A`` and ``f_I`` against one damping coefficient.

    Attributes
    ----------
    parameter : str
        The damping coefficient varied.
    site : str
        ``"finger"`` or ``"palm"``.
    values : ndarray
        Its values (N s/m).
    f_A_hz, f_I_hz : float
        The amplification and isolation frequencies (Hz).
    T_A, T_I : ndarray
        The relative transmissibility there, per value.

    Examples
    --------
    >>> import numpy as np
    >>> d = damping_study("c_7", "palm", np.geomspace(1.0, 1e4, 50))
    >>> d.f_A_hz, d.f_I_hz, d.T_A.shape
    (31.8, 47.8, (50,))
    """

    parameter: str
    site: str
    values: np.ndarray
    f_A_hz: float
    f_I_hz: float
    T_A: np.ndarray
    T_I: np.ndarray

    @property
    def minima(self) -> dict[str, float | None]:
        """The damping value of the least ``T`` at ``f_A`` and at ``f_I`` (None at an end of the range)."""
        out: dict[str, float | None] = {}
        for key, T in (("f_A", self.T_A), ("f_I", self.T_I)):
            i = int(np.argmin(T))
            out[key] = float(self.values[i]) if 0 < i < T.size - 1 else None
        return out

    @property
    def crossings(self) -> list[float]:
        """Damping values where ``T(f_A) = T(f_I)``, linearly interpolated in log damping."""
        d = self.T_A - self.T_I
        idx = np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)
        x = np.log10(self.values)
        return [float(10 ** (x[i] - d[i] * (x[i + 1] - x[i]) / (d[i + 1] - d[i]))) for i in idx]

    def columns(self) -> dict[str, np.ndarray]:
        return {
            self.parameter: self.values,
            f"T_{self.site}_at_f_A": self.T_A,
            f"T_{self.site}_at_f_I": self.T_I,
        }


def damping_study(
    parameter: str,
    site: str,
    values: Any = None,
    base: Parameters = GEL_GLOVE,
    f_A_hz: float | None = None,
    f_I_hz: float | None = None,
) -> DampingStudy:
    """Figs. 4.6-4.7: relative transmissibility at ``f_A`` and ``f_I`` against a damping coefficient.

    Parameters
    ----------
    parameter : str
        The damping coefficient varied alone (``"c_4"``, ``"c_6"``, ``"c_7"``).
    site : {"finger", "palm"}
    values : array_like, optional
        Default 400 values log-spaced over 0.01-1e5 N s/m (the palm minimum c_7* lies near 1e3).
    f_A_hz, f_I_hz : float, optional
        Default the thesis's: fingers 286.6 / 350 Hz, palm 31.8 / 47.8 Hz.
    base : Parameters
        Every other parameter (default the gel glove).

    Returns
    -------
    DampingStudy
        T at both frequencies per value.

    Examples
    --------
    >>> d = damping_study("c_6", "finger")
    >>> d.T_A.shape == d.values.shape
    True
    """
    if site not in SITES:
        raise AvgloveError(f"site = {site!r} is not allowed; allowed: {', '.join(SITES)}")
    study = thesis_values()["damping_study_hz"][site]
    f_A = float(study["f_A"] if f_A_hz is None else f_A_hz)
    f_I = float(study["f_I"] if f_I_hz is None else f_I_hz)
    v = np.geomspace(*DAMPING_RANGE_N_S_M, 400) if values is None else np.asarray(values, dtype=float)
    r = sweep(parameter, v, [f_A, f_I], base)
    T = r.site(site).relative
    return DampingStudy(parameter, site, v, f_A, f_I, T[:, 0], T[:, 1])


def one_dof_model(site: str) -> Model:
    """The 1-DOF approximation of ``site`` as a model of masses and links (Sec. 5.1, Fig. 5.1).

    Parameters
    ----------
    site : {"finger", "palm"}
        Which approximation (:data:`ONE_DOF_MASSES`).

    Returns
    -------
    Model
        One DOF on the suspension's spring and damper, base-excited.

    Examples
    --------
    >>> m = one_dof_model("palm")
    >>> m.n_dof, m.dofs[0].mass
    (1, ('m_tp', 'm_g4'))
    """
    if site not in ONE_DOF_MASSES:
        raise AvgloveError(f"site = {site!r} is not allowed; allowed: {', '.join(ONE_DOF_MASSES)}")
    masses, k, c = ONE_DOF_MASSES[site]
    return Model(
        f"1-DOF {site}",
        [Dof("x", masses, f"{site} main mass")],
        [SpringDamper(BASE, "x", k=k, c=c)],
        outputs={site: "x"},
    )


def one_dof(site: str, f_hz: Any, params: Mapping[str, Any] = GEL_GLOVE) -> np.ndarray:
    """Transmissibility of the 1-DOF approximation, ``|k + i w c| / |k - w^2 m + i w c|``.

    Parameter arrays give leading batch axes (Fig. 5.3 sweeps ``k_7`` and ``c_7``).

    Parameters
    ----------
    site : {"finger", "palm"}
        Which approximation.
    f_hz : array_like
        Frequencies (Hz).
    params : Parameters or mapping
        The parameters; arrays give leading batch axes.

    Returns
    -------
    ndarray
        The transmissibility, batch + (F,).

    Examples
    --------
    >>> import numpy as np
    >>> round(float(one_dof("palm", [0.0])[0]), 12)
    1.0
    """
    model = one_dof_model(site)
    return np.abs(harmonic_response(model.assemble(params), f_hz).dof("x"))
