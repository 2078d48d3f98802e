"""Natural frequencies of both models and the boundaries of the amplification and isolation zones (Sec. 4.3)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ...core.handarm import GLOVED, UNGLOVED
from ...core.parameters import GEL_GLOVE
from ...studies.modal import modal_analysis, zone_boundaries
from ..claims import ClaimBook, quote
from ..context import Context, Section

EXACT = 1e-12
"""The model tolerance of a boundary: sqrt(2 k / m) in closed form, to rounding."""

_SITE_WORDS = {"finger": "the fingers", "palm": "the palm"}


def section(context: Context) -> Section:
    """Modes of the ungloved and gloved models, and the zone boundaries beside the thesis's.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section

    Examples
    --------
    >>> import tempfile
    >>> from avglove.reproduce.context import Context, Settings
    >>> context = Context(tempfile.mkdtemp(), Settings.quick_run())
    >>> s = section(context)
    >>> [row['status'] for row in s.comparison.rows]
    ['agrees', 'documented choice']
    """
    s = context.section("modal")
    s.heading("Natural frequencies and the amplification/isolation zones")
    for model in (UNGLOVED, GLOVED):
        modes = modal_analysis(model.assemble(GEL_GLOVE))
        s.fact(f"{model.name}_n_dof", model.n_dof)
        s.table(
            [
                "mode",
                "undamped f_n (Hz)",
                "damped |lambda|/2pi (Hz)",
                "damped f_d (Hz)",
                "damping ratio",
                "largest at",
            ],
            [
                [
                    i + 1,
                    modes.undamped_hz[i],
                    modes.damped_natural_hz[i],
                    modes.damped_hz[i],
                    modes.damping_ratio[i],
                    modes.dofs[int(np.argmax(np.abs(modes.shapes[:, i])))],
                ]
                for i in range(len(modes.dofs))
            ],
            caption=f"Modes of the {model.name} model ({model.n_dof} DOF), base held fixed.",
        )
    boundaries = zone_boundaries(GEL_GLOVE)
    rows = {}
    for b in boundaries.values():
        rows[b.site] = s.comparison.add(
            "Sec. 4.3 zone boundaries",
            f"zone boundary {b.site} (Hz)",
            b.thesis_boundary_hz,
            b.boundary_hz,
            model_tolerance=EXACT,
            alternatives={
                "sqrt(2) x the ungloved model's dominant mode": np.sqrt(2) * b.dominant_mode_hz,
                "sqrt(2) x the relative-T peak": np.sqrt(2) * b.relative_peak_hz,
            },
            note=f"f_n = {b.definition}",
        )
    reproduced = [b for b in boundaries.values() if rows[b.site]["status"] == "agrees"]
    s.record({f"{b.site}_thesis_boundary_hz": b.thesis_boundary_hz for b in boundaries.values()})
    s.record(
        {
            f"{b.site}_{kind}": np.sqrt(2) * getattr(b, kind)
            for b in boundaries.values()
            for kind in ("dominant_mode_hz", "relative_peak_hz")
        }
    )
    gives = " ".join(
        f"It gives the thesis's {b.thesis_boundary_hz:g} Hz for {_SITE_WORDS[b.site]}." for b in reproduced
    )
    s.table(
        [
            "site",
            "f_n = bone mass on its tissue spring (Hz)",
            "boundary sqrt(2) f_n (Hz)",
            "thesis (Hz)",
            "rel. diff",
        ],
        [
            [b.site, b.natural_hz, b.boundary_hz, b.thesis_boundary_hz, f"{b.rel_diff:+.2%}"]
            for b in boundaries.values()
        ],
        caption="Isolation where f / f_n > sqrt(2). The thesis does not define f_n; one definition holds for "
        "both sites: the bone mass on its tissue spring, sqrt(k_2 / m_f) for the fingers and sqrt(k_3 / "
        f"m_p) for the palm. {gives} Alternatives, not used: "
        + "; ".join(
            f"{b.site}: sqrt(2) x the ungloved model's dominant mode {np.sqrt(2) * b.dominant_mode_hz:.4g} "
            f"Hz, sqrt(2) x the relative-T peak {np.sqrt(2) * b.relative_peak_hz:.4g} Hz"
            for b in boundaries.values()
        )
        + ".",
    )
    _zone_claims(s.claims, boundaries, context.values["damping_study_hz"])
    s.results["boundaries"] = boundaries
    return s


def _zone_claims(
    book: ClaimBook, boundaries: Mapping[str, Any], damping_hz: Mapping[str, Mapping[str, float]]
) -> None:
    """Sec. 4.2: each site's f_A lies in its amplification zone and its f_I in its isolation zone.

    Parameters
    ----------
    book : ClaimBook
        Where the claims go.
    boundaries : mapping of str to ZoneBoundary
        Per site, the model's boundary (:func:`~avglove.studies.modal.zone_boundaries`).
    damping_hz : mapping
        Per site, the thesis's ``{"f_A", "f_I"}`` (Hz).
    """
    for site, b in boundaries.items():
        study = damping_hz[site]
        book.add(
            "Figs. 4.6-4.7",
            f"{site}: f_A = {study['f_A']:g} Hz lies in the amplification zone and f_I = {study['f_I']:g} Hz in "
            "the isolation zone",
            study["f_A"] < b.boundary_hz < study["f_I"],
            f"zone boundary sqrt(2) f_n = {b.boundary_hz:.4g} Hz",
            section="Sec. 4.2",
            thesis_text=quote("figs_4_6_4_7_zones"),
        )
