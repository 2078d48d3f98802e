"""Time histories of the time-domain check against the harmonic steady state."""

from __future__ import annotations

from typing import Any

from .base import _panels

__all__ = ["plot_time_histories"]


def plot_time_histories(checks: dict[str, Any], title: str = "") -> Any:
    """Numerical against analytical time histories, one panel per ``(label: (check, dof))`` entry.

    Parameters
    ----------
    checks : dict of str to (TimeDomainCheck, str)
        Per panel label, a check (:func:`~avglove.solvers.time.time_domain_check`) and the DOF drawn.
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
    >>> from avglove import GEL_GLOVE, GLOVED, time_domain_check
    >>> check = time_domain_check(GLOVED.assemble(GEL_GLOVE), 40.0, n_periods=1)
    >>> len(plot_time_histories({"(a) palm": (check, "z_p")}).axes) >= 1
    True
    """
    fig, axes = _panels(len(checks), ncols=2, size=(5.0, 3.2))
    for panel, (label, (check, dof)) in zip(axes, checks.items()):
        numerical, analytical = check.dof(dof)
        panel.plot(check.t_s, analytical, color="C0", lw=2.5, alpha=0.5, label="analytical (Eq. 3.15/3.16)")
        panel.plot(
            check.t_s, numerical, "k--", lw=1.0, label=f"numerical ({check.method}, tol {check.rtol:g})"
        )
        panel.set_xlabel("time t (s)")
        panel.set_ylabel(f"{dof} (m)")
        panel.set_title(f"{label}: max error {check.relative_error(dof):.1e} of amplitude", fontsize=9)
        panel.grid(True, alpha=0.3)
        panel.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=2, frameon=False)
    if title:
        fig.suptitle(title)
    return fig
