"""Relative transmissibility from random base excitation (the model side of Fig. 3.2).

The thesis excites the model with broadband random base acceleration of flat
PSD 3.0 (m/s^2)^2/Hz, integrates with ode45 and takes FFTs; band, duration and
averaging are not given. avglove's choices (all options):

- **band** 4-1250 Hz, the thesis's one-third-octave bands 6-31;
- **sample rate** 5000 Hz (four times the top of the band);
- **duration** 60 s after a 2 s settling lead-in that is discarded (the
  slowest mode, the handle on its pad near 2.8 Hz, decays in well under 2 s);
- **estimate** H1 = G_xy / G_xx of site over base acceleration, Welch with a
  Hann window, 4096-sample segments (1.22 Hz) and 50% overlap, 145 averages;
- **simulation** exact first-order-hold discretization
  (:func:`avglove.solvers.timeseries.simulate`) of the gloved and ungloved
  models driven by the *same* record.

The relative transmissibility is ``|H1_gloved| / |H1_ungloved|``; its
coherence is the smaller of the two runs'. The hold's own frequency response
(``sinc^2(f / fs)`` for a first-order hold) is common to both runs and cancels
in the ratio.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..core.handarm import GLOVED, UNGLOVED
from ..excitation import band_limited_noise
from ..limits import RANDOM_DEFAULTS as DEFAULTS
from ..metrics.spectral import h1_estimate
from ..metrics.transmissibility import SITES, transmissibility
from ..results import TabularResult, jsonable
from ..solvers.timeseries import simulate

__all__ = ["RandomSite", "RandomTransmissibility", "random_transmissibility", "DEFAULTS"]


@dataclass(frozen=True, eq=False)
class RandomSite:
    """Relative transmissibility at one site: estimated (H1), analytical and coherence.

    Attributes
    ----------
    estimated : ndarray
        The H1 estimate of the relative transmissibility.
    analytical : ndarray
        The harmonic solution's.
    coherence : ndarray
        The lower of the two models' coherences.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE
    >>> r = random_transmissibility(GEL_GLOVE, rng=np.random.default_rng(1), duration_s=4.0)
    >>> r.palm.estimated.shape == r.palm.analytical.shape == r.frequency_hz.shape
    True
    """

    estimated: np.ndarray
    analytical: np.ndarray
    coherence: np.ndarray

    def to_dict(self) -> dict[str, Any]:
        return {k: jsonable(getattr(self, k)) for k in ("estimated", "analytical", "coherence")}


@dataclass(frozen=True, eq=False)
class RandomTransmissibility(TabularResult):
    """Relative transmissibility estimated from random excitation, beside the analytical one.

    Attributes
    ----------
    frequency_hz : ndarray
        Welch frequencies inside the excitation band (Hz).
    palm, finger : RandomSite
    settings : dict
        Duration, sample rate, PSD, band, resolution, settling time and averages.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE
    >>> r = random_transmissibility(GEL_GLOVE, rng=np.random.default_rng(1), duration_s=4.0)
    >>> r.settings["duration_s"], bool(r.worst_error() < 0.1)
    (4.0, True)
    """

    frequency_hz: np.ndarray
    palm: RandomSite
    finger: RandomSite
    settings: dict[str, Any] = field(default_factory=dict)

    def site(self, name: str) -> RandomSite:
        return getattr(self, name)

    def to_dict(self) -> dict[str, Any]:
        """The CLI's JSON: ``{"frequency_hz", "palm": {"estimated", "analytical", "coherence"}, "finger"}``."""
        return {
            "frequency_hz": jsonable(self.frequency_hz),
            "palm": self.palm.to_dict(),
            "finger": self.finger.to_dict(),
            "settings": self.settings,
        }

    def columns(self) -> dict[str, np.ndarray]:
        out = {"frequency_hz": self.frequency_hz}
        for site in SITES:
            r = self.site(site)
            out.update(
                {
                    f"{site}_estimated": r.estimated,
                    f"{site}_analytical": r.analytical,
                    f"{site}_coherence": r.coherence,
                }
            )
        return out

    def worst_error(
        self, f_min_hz: float = 10.0, f_max_hz: float = 500.0, min_coherence: float = 0.99
    ) -> float:
        """Largest ``|estimated / analytical - 1|`` over both sites where coherence exceeds the threshold.

        NaN where no frequency in the range has that coherence.
        """
        worst = float("nan")
        inside = (self.frequency_hz >= f_min_hz) & (self.frequency_hz <= f_max_hz)
        for site in SITES:
            r = self.site(site)
            use = inside & (r.coherence > min_coherence)
            if np.any(use):
                worst = float(np.fmax(worst, np.max(np.abs(r.estimated[use] / r.analytical[use] - 1))))
        return worst

    def plot(self) -> Any:
        """Fig. 3.2, model side: estimated and analytical relative transmissibility."""
        from ..plotting import plot_random_transmissibility

        return plot_random_transmissibility(self)


def random_transmissibility(
    params: Mapping[str, Any],
    *,
    rng: np.random.Generator,
    duration_s: float = DEFAULTS["duration_s"],
    fs_hz: float = DEFAULTS["fs_hz"],
    psd: float = DEFAULTS["psd"],
    band_hz: tuple[float, float] = DEFAULTS["band_hz"],
    resolution_hz: float = DEFAULTS["resolution_hz"],
    settle_s: float = DEFAULTS["settle_s"],
    on_stage: Callable[[int, str], None] | None = None,
) -> RandomTransmissibility:
    """Estimate the relative palm and finger transmissibility from random base excitation.

    Parameters
    ----------
    params : Parameters or mapping
        One design (unbatched).
    rng : numpy.random.Generator
        Source of the random record.
    duration_s, fs_hz, psd, band_hz, resolution_hz, settle_s
        See :data:`DEFAULTS` and the module docstring.
    on_stage : callable, optional
        Called as ``on_stage(i, label)`` after each of the 4 stages (progress).

    Returns
    -------
    RandomTransmissibility

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE
    >>> r = random_transmissibility(GEL_GLOVE, rng=np.random.default_rng(1), duration_s=10)
    >>> r.worst_error(20, 400) < 0.05
    True
    """
    step = on_stage or (lambda i, label: None)
    excitation = band_limited_noise(duration_s + settle_s, fs_hz, psd, band_hz, rng=rng)
    a = excitation.acceleration_m_s2
    start = int(round(settle_s * excitation.fs_hz))
    # the record is checked against the resolution before the simulations run
    h1_estimate(a[start:], a[start:, None], excitation.fs_hz, resolution_hz)
    step(1, "excitation")
    runs = {}
    for i, (label, model) in enumerate((("ungloved", UNGLOVED), ("gloved", GLOVED)), start=2):
        response = simulate(model.assemble(params), a, fs_hz=excitation.fs_hz, kind="acceleration")
        outputs = np.column_stack([response.dof(s) for s in SITES])[start:]
        runs[label] = h1_estimate(a[start:], outputs, excitation.fs_hz, resolution_hz)
        step(i, f"{label} run")
    f = runs["gloved"].frequency_hz
    band = (f >= excitation.band_hz[0]) & (f <= excitation.band_hz[1]) & (f > 0)
    f = f[band]
    analytical = transmissibility(params, f)
    sites = {}
    for j, site in enumerate(SITES):
        estimated = np.abs(runs["gloved"].H[band, j]) / np.abs(runs["ungloved"].H[band, j])
        coherence = np.minimum(runs["gloved"].coherence[band, j], runs["ungloved"].coherence[band, j])
        sites[site] = RandomSite(estimated, analytical.site(site).relative, coherence)
    step(4, "estimate")
    settings = {
        "duration_s": float(duration_s),
        "fs_hz": float(excitation.fs_hz),
        "psd": float(excitation.psd),
        "band_hz": list(excitation.band_hz),
        "resolution_hz": float(resolution_hz),
        "settle_s": float(settle_s),
        "n_averages": int(runs["gloved"].n_averages),
        "estimator": "H1, Welch, Hann, 50% overlap",
    }
    return RandomTransmissibility(f, sites["palm"], sites["finger"], settings)
