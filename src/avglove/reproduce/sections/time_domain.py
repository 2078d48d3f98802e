"""Fig. 4.1: the analytical harmonic solution against a numerical integration, with and without the glove."""

from __future__ import annotations

from ...core.handarm import GLOVED, UNGLOVED
from ...core.parameters import GEL_GLOVE
from ...plotting import plot_time_histories
from ...solvers.time import time_domain_check
from ..claims import ClaimBook, quote
from ..context import Context, Section

N_PERIODS = 10
"""Forcing periods integrated from the steady state."""


FIGURES = ("fig_4_1_time_histories",)
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""


def section(context: Context) -> Section:
    """Both models integrated by ``solve_ivp`` from the harmonic steady state at Fig. 4.1's excitation.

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
    >>> s.facts['rtol'], [c.holds for c in s.claims.claims]
    (1e-10, [True])
    """
    s = context.section("time_domain")
    s.heading("Verification of the analytical solution (Fig. 4.1)")
    excitation = context.values["figure_4_1_excitation"]
    checks = {
        m.name: time_domain_check(
            m.assemble(GEL_GLOVE),
            omega_rad_s=excitation["omega_rad_s"],
            Z_0=excitation["Z_0"],
            n_periods=N_PERIODS,
        )
        for m in (UNGLOVED, GLOVED)
    }
    panels = {
        "(a) fingers without glove": (checks["ungloved"], "z_f"),
        "(b) palm without glove": (checks["ungloved"], "z_p"),
        "(c) fingers with glove": (checks["gloved"], "z_f"),
        "(d) palm with glove": (checks["gloved"], "z_p"),
    }
    data = {"t_s": checks["ungloved"].t_s}
    for label, (check, dof) in panels.items():
        numerical, analytical = check.dof(dof)
        key = label.split(" ", 1)[1].replace(" ", "_")
        data[f"{key}_numerical"], data[f"{key}_analytical"] = numerical, analytical
    check = checks["gloved"]
    s.record(
        {
            "omega_rad_s": check.omega_rad_s,
            "Z_0": check.Z_0,
            "rtol": check.rtol,
            "atol": check.atol,
            "n_periods": N_PERIODS,
        }
    )
    tolerances = (
        f"rtol = atol = {check.rtol:g}"
        if check.rtol == check.atol
        else (f"rtol = {check.rtol:g}, atol = {check.atol:g}")
    )
    s.figure(
        "fig_4_1_time_histories",
        plot_time_histories(
            panels,
            f"Analytical and numerical responses, Z_0 = {check.Z_0:g}, omega = {check.omega_rad_s:g} rad/s",
        ),
        "Fig. 4.1: responses of (a) fingers and (b) palm without gloves, (c) fingers and (d) palm with "
        f"gloves; solve_ivp {check.method} (ode45's pair), {tolerances}, from the steady state, {N_PERIODS} "
        "periods.",
        data,
    )
    s.table(
        ["model", "DOF", "max |numerical - analytical| / amplitude"],
        [[label.split(" ", 1)[1], dof, check.relative_error(dof)] for label, (check, dof) in panels.items()],
    )
    _time_domain_claims(
        s.claims, {label: check.relative_error(dof) for label, (check, dof) in panels.items()}
    )
    return s


def _time_domain_claims(book: ClaimBook, errors: dict[str, float]) -> None:
    """Fig. 4.1: the numerical and analytical responses agree.

    Parameters
    ----------
    book : ClaimBook
        Where the claim goes.
    errors : dict of str to float
        The largest ``|numerical - analytical| / amplitude`` per panel.
    """
    worst = max(errors.values())
    book.add(
        "Fig. 4.1",
        "numerical and analytical responses agree excellently",
        worst < 1e-6,
        f"largest |numerical - analytical| / amplitude {worst:.2g} over {len(errors)} panels",
        section="Sec. 4.1",
        thesis_text=quote("fig_4_1_agreement"),
    )
