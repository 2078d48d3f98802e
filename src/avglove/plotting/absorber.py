"""Steering-wheel absorbers: their curves and the nonlinear absorber's attractors."""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import _finish, tidy_log_axes

__all__ = ["plot_absorber", "plot_attractors"]


def plot_absorber(curves: dict[str, Any], responses: dict[float, Any] | None = None, title: str = "") -> Any:
    """Relative palm and finger transmissibility with and without an absorber and, for a nonlinear
    absorber, the balanced absorber amplitude against frequency at each excitation level.

    ``responses`` maps each base amplitude ``Z_0`` (m) to a
    :class:`~avglove.solvers.balance.response.BalancedResponse` (or an
    :class:`~avglove.solvers.balance.continuation.HBBranch`): stable points solid,
    unstable ones dashed, folds marked.

    Parameters
    ----------
    curves : dict of str to TransmissibilityResult
        Unbatched results on the same frequencies, by label.
    responses : dict of float to BalancedResponse, optional
        The nonlinear absorber's balanced response per base amplitude ``Z_0`` (m): a third panel.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, GLOVED, transmissibility
    >>> from avglove.core.absorber import AbsorberParameters, with_absorber
    >>> f = np.geomspace(1.0, 100.0, 50)
    >>> values = {**GEL_GLOVE.as_dict(), **AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.1).as_dict()}
    >>> fig = plot_absorber({"glove": transmissibility(GEL_GLOVE, f),
    ...                      "glove + absorber": transmissibility(values, f, model=with_absorber(GLOVED))})
    >>> len(fig.axes)
    2
    """
    import matplotlib.pyplot as plt

    n = 3 if responses else 2
    fig, axes = plt.subplots(1, n, figsize=(5 * n, 4), constrained_layout=True)
    for panel, site, letter in zip(axes, ("palm", "finger"), "ab"):
        for label, result in curves.items():
            panel.semilogx(result.frequency_hz, result.site(site).relative, label=label)
        panel.axhline(1.0, color="0.5", lw=0.8, ls=":")
        _finish(
            panel,
            "frequency f (Hz)",
            f"relative {site} transmissibility T_{site[0]} (-)",
            f"({letter}) {site}",
        )
    if responses:
        panel = axes[2]
        for k, (level, response) in enumerate(responses.items()):
            colour = f"C{k}"
            for j, branch in enumerate(getattr(response, "branches", (response,))):
                f, a = branch.frequency_hz, branch.amplitude("z_a") / level
                stable = branch.stable if branch.stable is not None else np.ones(f.size, dtype=bool)
                panel.plot(
                    f,
                    np.where(stable, a, np.nan),
                    color=colour,
                    label=f"Z_0 = {level:g} m" if j == 0 else None,
                )
                # an unstable run is drawn with its stable neighbours, so that the curve stays joined
                joined = ~stable | np.r_[False, ~stable[:-1]] | np.r_[~stable[1:], False]
                panel.plot(f, np.where(joined, a, np.nan), color=colour, ls="--", lw=1.0)
                if len(branch.folds):
                    panel.plot(f[branch.folds], a[branch.folds], "kx")
        _finish(
            panel,
            "frequency f (Hz)",
            "absorber amplitude |z_a| / Z_0 (-)",
            "(c) nonlinear absorber (dashed: unstable; x: folds)",
        )
    fig.suptitle(title or "Vibration absorber on the steering wheel")
    return fig


_ATTRACTOR_STYLE = {
    "balanced, reached": {"marker": "o", "color": "C0"},
    "balanced, reached by none": {"marker": "o", "color": "C0", "mfc": "none"},
    "1/k subharmonic": {"marker": "^", "color": "C3"},
    "period-1, broken symmetry": {"marker": "s", "color": "C2"},
    "period-1, on no followed branch": {"marker": "D", "color": "C1"},
    "not periodic": {"marker": "x", "color": "C2"},
}


def plot_attractors(levels: dict[str, Any], title: str = "") -> Any:
    """Every band's stable responses at one level: each attractor's palm and finger value per band.

    Per band centre, each attractor of a
    :class:`~avglove.metrics.balanced.LevelTransmissibility` is a marker at its
    transmissibility relative to the bare hand at that band: circles for
    stable balanced solutions (filled where a start of the basin check
    reached them, open where none did), triangles for subharmonics, crosses
    for responses that did not repeat; a vertical bar joins a band's
    smallest and largest, the spread that history decides.

    Parameters
    ----------
    levels : dict of str to LevelTransmissibility
        One panel pair per entry (e.g. a range at a level), by label.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure: a row of (palm, finger) panels per entry.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> from avglove.core.absorber import AbsorberParameters, with_absorber
    >>> from avglove.metrics.balanced import level_transmissibility
    >>> a = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.05, k_nl=1e8)
    >>> level = level_transmissibility({**GEL_GLOVE.as_dict(), **a.as_dict()}, (12, 13), 0.005,
    ...                                with_absorber(GLOVED, "nltva"), starts=2)
    >>> len(plot_attractors({"bands 12-13, 5 mm": level}).axes)
    2
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(
        len(levels), 2, figsize=(10, 3.6 * len(levels)), constrained_layout=True, squeeze=False
    )
    for row, (label, level) in zip(axes, levels.items()):
        for panel, site in zip(row, ("palm", "finger")):
            for i, f in enumerate(level.frequency_hz):
                bare = float(level.bare[site][i])
                values = [a.value[site] / bare for a in level.attractors[i]]
                panel.plot([f, f], [min(values), max(values)], color="0.6", lw=1.0)
                for a, v in zip(level.attractors[i], values):
                    panel.plot([f], [v], ls="none", ms=6, **_ATTRACTOR_STYLE[a.description])
            panel.set_xscale("log")
            panel.axhline(1.0, color="0.5", lw=0.8, ls=":")
            kinds = {a.description for band in level.attractors for a in band}
            handles = [
                plt.Line2D([], [], ls="none", label=k, **style)
                for k, style in _ATTRACTOR_STYLE.items()
                if k in kinds
            ]
            panel.legend(handles=handles, fontsize=7)
            panel.set_xlabel("band centre f (Hz)")
            panel.set_ylabel(f"band {site} value relative to the bare hand (-)")
            panel.set_title(f"{label}: {site}")
            panel.grid(True, which="both", alpha=0.3)
            tidy_log_axes(panel)
    fig.suptitle(title or "Every stable response of each band")
    return fig
