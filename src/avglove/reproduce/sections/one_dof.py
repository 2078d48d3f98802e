"""Sec. 5.1, Figs. 5.2-5.3: the 1-DOF approximations of the finger and the palm."""

from __future__ import annotations

import numpy as np

from ...core.handarm import GLOVED
from ...core.parameters import GEL_GLOVE
from ...metrics.transmissibility import transmissibility
from ...plotting import plot_curves
from ...studies.parametric import ONE_DOF_MASSES, ONE_DOF_SWEEP_HZ, one_dof
from ..claims import (
    DRAWN_POINTS,
    FAIR,
    TREND_SHARE,
    ClaimBook,
    converged,
    grid_words,
    midpoints,
    quote,
    share_words,
)
from ..context import Context, Section

F_RANGE_HZ = (1.0, 1250.0)
"""The frequency range of Fig. 5.2 (Hz)."""
K_7_N_M = (1e5, 1e6)
"""The span of k_7 in Fig. 5.3a (N/m), log-spaced."""
C_7_N_S_M = (10.0, 200.0)
"""The span of c_7 in Fig. 5.3b (N s/m), linear."""
CURVES = 5
"""Curves per panel of Fig. 5.3."""


ONE_DOF_CLAIM_RANGE_HZ = (400.0, 1250.0)
"""Where Sec. 5.1 says the palm's 1-DOF model fairly follows the 6-DOF model (Hz)."""


FIGURES = ("fig_5_2_one_dof", "fig_5_3_one_dof_sweep")
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def _panel(x: np.ndarray, lines: dict[str, np.ndarray], ylabel: str, title: str, **extra: object) -> dict:
    return {
        "x": x,
        "lines": lines,
        "logx": True,
        "logy": True,
        **extra,
        "xlabel": "frequency f (Hz)",
        "ylabel": ylabel,
        "title": title,
    }


def section(context: Context) -> Section:
    """Each 1-DOF model against the 6-DOF model (Fig. 5.2) and the palm's over k_7 and c_7 (Fig. 5.3).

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
    >>> s.facts['claim_range_hz']
    (400.0, 1250.0)
    """
    s = context.section("one_dof")
    n_f = context.settings.n_frequencies
    s.heading("1-DOF approximations (Sec. 5.1, Figs. 5.2-5.3)")
    claim = ONE_DOF_CLAIM_RANGE_HZ
    s.record({"n_dof": GLOVED.n_dof, "claim_range_hz": claim})
    s.text(
        "Main masses (not stated in the thesis): finger "
        + " + ".join(ONE_DOF_MASSES["finger"][0])
        + f" on ({ONE_DOF_MASSES['finger'][1]}, {ONE_DOF_MASSES['finger'][2]}); palm "
        + " + ".join(ONE_DOF_MASSES["palm"][0])
        + f" on ({ONE_DOF_MASSES['palm'][1]}, {ONE_DOF_MASSES['palm'][2]}): the tissue "
        "and glove masses the suspension touches, base-excited by the handle. Whether each follows the "
        f"{GLOVED.n_dof}-DOF model over {claim[0]:g}-{claim[1]:g} Hz, as Sec. 5.1 says of the palm, is checked "
        "in claims.csv (Fig. 5.2)."
    )
    f_one = np.geomspace(*F_RANGE_HZ, n_f)
    mdof = transmissibility(GEL_GLOVE, f_one)
    one = {site: one_dof(site, f_one) for site in ("finger", "palm")}
    s.figure(
        "fig_5_2_one_dof",
        plot_curves(
            [
                _panel(
                    f_one,
                    {"MDOF relative T_f": mdof.finger.relative, "1-DOF": one["finger"]},
                    "relative finger transmissibility T_f (-)",
                    "(a) finger",
                ),
                _panel(
                    f_one,
                    {"MDOF relative T_p": mdof.palm.relative, "1-DOF": one["palm"]},
                    "relative palm transmissibility T_p (-)",
                    "(b) palm",
                ),
            ],
            f"1-DOF approximation against the {GLOVED.n_dof}-DOF model",
        ),
        "Fig. 5.2: relative (a) finger and (b) palm transmissibility of the gloved hand-arm model and of its "
        "1-DOF approximations.",
        {
            "frequency_hz": f_one,
            "finger_mdof": mdof.finger.relative,
            "finger_one_dof": one["finger"],
            "palm_mdof": mdof.palm.relative,
            "palm_one_dof": one["palm"],
        },
    )
    f_high = np.geomspace(*ONE_DOF_SWEEP_HZ, n_f)
    k7 = np.geomspace(*K_7_N_M, CURVES)
    c7 = np.linspace(*C_7_N_S_M, CURVES)
    tk = one_dof("palm", f_high, GEL_GLOVE.replace(k_7=k7))
    tc = one_dof("palm", f_high, GEL_GLOVE.replace(c_7=c7))
    s.record({"high_range_hz": ONE_DOF_SWEEP_HZ})
    s.figure(
        "fig_5_3_one_dof_sweep",
        plot_curves(
            [
                _panel(
                    f_high,
                    {f"k_7 = {k:.3g} N/m": row for k, row in zip(k7, tk)},
                    "1-DOF palm transmissibility (-)",
                    "(a) varying k_7",
                    colormap="viridis",
                ),
                _panel(
                    f_high,
                    {f"c_7 = {c:.3g} N s/m": row for c, row in zip(c7, tc)},
                    "1-DOF palm transmissibility (-)",
                    "(b) varying c_7",
                    colormap="viridis",
                ),
            ],
            "1-DOF palm model over the high range",
        ),
        f"Fig. 5.3: transmissibility of the palm's 1-DOF model over {ONE_DOF_SWEEP_HZ[0]:g}-{ONE_DOF_SWEEP_HZ[1]:g} Hz "
        "for (a) k_7 and (b) c_7 across "
        "their optimization bounds. Sec. 5.1 says the smallest values transmit least; claims.csv (Fig. 5.3) "
        "says where that holds.",
        {
            "frequency_hz": f_high,
            **{f"k_7={k:.6g}": row for k, row in zip(k7, tk)},
            **{f"c_7={c:.6g}": row for c, row in zip(c7, tc)},
        },
    )
    _one_dof_claims(s.claims, k7, c7)
    return s


def _one_dof_claims(book: ClaimBook, k_7: np.ndarray, c_7: np.ndarray) -> None:
    """Sec. 5.1, Figs. 5.2-5.3: the 1-DOF approximations against the 6-DOF model, and their sweeps.

    Parameters
    ----------
    book : ClaimBook
        Where the claims go.
    k_7, c_7 : ndarray
        The values of Fig. 5.3's sweeps (N/m, N s/m).
    """
    from ...metrics.transmissibility import transmissibility

    lo, hi = ONE_DOF_CLAIM_RANGE_HZ

    def follows(site: str, refine: int) -> tuple[float, float]:
        f = midpoints(lo, hi, DRAWN_POINTS * 2**refine, "log")
        ratio = one_dof(site, f) / transmissibility(GEL_GLOVE, f).site(site).relative
        i = int(np.argmax(np.abs(ratio - 1)))
        return float(abs(ratio[i] - 1)), float(f[i])

    for site, panel, fairly, words in (
        (
            "palm",
            "Fig. 5.2b",
            True,
            quote("fig_5_2b_palm"),
        ),
        (
            "finger",
            "Fig. 5.2a",
            False,
            quote("fig_5_2a_finger"),
        ),
    ):
        worst, at = follows(site, 0)
        book.add(
            panel,
            f"the {site}'s 1-DOF model {'fairly follows' if fairly else 'does not follow'} the 6-DOF model over "
            f"{lo:g}-{hi:g} Hz",
            (worst <= FAIR) == fairly,
            f"largest |1-DOF / 6-DOF - 1| {worst:.3g} at {at:.4g} Hz (fairly: {FAIR:.0%})",
            section="Sec. 5.1",
            thesis_text=words,
            recheck=lambda site=site, fairly=fairly: (follows(site, 1)[0] <= FAIR) == fairly,
        )
    f_lo, f_hi = ONE_DOF_SWEEP_HZ
    for name, values, panel in (("k_7", np.asarray(k_7), "Fig. 5.3a"), ("c_7", np.asarray(c_7), "Fig. 5.3b")):
        smallest = int(np.argmin(values))

        def share(n: int, name: str = name, values: np.ndarray = values, smallest: int = smallest) -> float:
            T = one_dof("palm", midpoints(f_lo, f_hi, n, "log"), GEL_GLOVE.replace(**{name: values}))
            return float(np.mean(np.argmin(T, axis=0) == smallest))

        value, n = converged(share)
        book.add(
            panel,
            f"the smallest {name} transmits least over {f_lo:g}-{f_hi:g} Hz",
            value >= TREND_SHARE,
            f"least over {share_words(value)} of {grid_words(f_lo, f_hi, 'log', n)}",
            section="Sec. 5.1",
            thesis_text=quote("fig_5_3_smallest_transmits_least"),
            recheck=lambda share=share: converged(share, 1)[0] >= TREND_SHARE,
        )
