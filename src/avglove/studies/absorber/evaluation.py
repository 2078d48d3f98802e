"""One absorber on the steering wheel, evaluated: the numbers the command line prints and the report shows.

Each function returns values (dicts ready for JSON, result objects), never prose:

- :func:`absorber_design`: the absorber of a variant tuned to a frequency and a mass ratio, attached to
  the handle or the base, with the models it is solved on;
- :func:`linear_ranges`: T_pw, T_fw per range without it, with its mass bolted on rigidly and with the
  (linear or linearised) absorber;
- :func:`verdict`: per range, the objectives the absorber does not lower, and the ranges where its mass
  alone does better;
- :func:`designer_checks`: the stroke per range, the static deflection and the damping ratio against what
  an elastomer or a fluid damper reaches;
- :func:`balanced_levels` and :func:`level_by_level`: a nonlinear absorber balanced at several base
  amplitudes, and its level-dependent T_pw, T_fw per range with every band's attractors;
- :func:`optimized_absorbers`: the absorber designed per range (:func:`~.design.absorber_benefit`), with
  its Set 2 absorber's stroke, deflection and damping;
- :func:`write_curves`: the relative curves with and without it, as CSV and a figure.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ...core.absorber import RIGID_MASS, AbsorberParameters, with_absorber, with_rigid_mass
from ...core.handarm import GLOVED
from ...core.model import BASE, Model
from ...core.parameters import Parameters
from ...limits import ABSORBER_LIMITS, EU_ACTION_VALUE_M_S2
from ...metrics.objectives import OBJECTIVES
from ...metrics.weighting import RANGES
from .design import AbsorberBenefit, absorber_benefit
from .stroke import absorber_stroke, static_deflection

__all__ = [
    "AbsorberDesign",
    "absorber_design",
    "linear_ranges",
    "verdict",
    "damping_check",
    "designer_checks",
    "balanced_levels",
    "level_by_level",
    "LEVEL_DEFINITION",
    "optimized_absorbers",
    "write_curves",
]

LEVEL_DEFINITION = (
    "each band centre excited at the base displacement amplitude Z0 (the level); the "
    "branches followed from a factor {margin:g} below the lowest band to {margin:g} "
    "above the highest, and a basin check by time integration from rest and from seeded random "
    "starts at every band. T_*_best and T_*_worst: every band on its attractor of smallest and "
    "largest value (a balanced solution's fundamental, every frequency of a subharmonic or "
    "non-periodic attractor); T_pw, T_fw: the stable balanced solution of least response (the "
    "absorber moving least: not the best case); *_upper: the largest, equal to *_worst; "
    "*_with_harmonics adding every harmonic weighted at its own frequency"
)
"""What the level-dependent values mean (``{margin}``: :data:`~avglove.metrics.balanced.BRANCH_MARGIN`)."""


@dataclass(frozen=True)
class AbsorberDesign:
    """An absorber tuned and attached, with the models it is solved on.

    Attributes
    ----------
    variant : str
        ``tva``, ``tva-inerter``, ``nltva`` or ``nltva-inerter``.
    absorber : AbsorberParameters
        Its mass, stiffness, damping, inertance and cubic stiffness.
    values : dict
        The glove's parameters and the absorber's together.
    at : {"handle", "base"}
        Where it is attached.
    model : Model
        The gloved hand with the absorber (nonlinear variants: with the cubic spring).
    linear_model : Model
        The same with the cubic spring left out (linear variants: ``model``).

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> d = absorber_design(GEL_GLOVE, "tva", mass_ratio=0.05, tuning_hz=10.0, damping_ratio=0.1)
    >>> d.attach, round(d.absorber.m_a / GEL_GLOVE.m_H, 6)
    ('z_H', 0.05)
    """

    variant: str
    absorber: AbsorberParameters
    values: dict[str, Any]
    at: str
    model: Model
    linear_model: Model

    @property
    def nonlinear(self) -> bool:
        """Whether the variant has a cubic spring."""
        return self.variant.startswith("nl")

    @property
    def attach(self) -> str:
        """The DOF it is attached to: the handle's ``z_H`` or the moving base."""
        return "z_H" if self.at == "handle" else BASE


def absorber_design(
    params: Parameters,
    variant: str,
    *,
    mass_ratio: float,
    tuning_hz: float,
    damping_ratio: float,
    inertance_ratio: float = 0.0,
    k_nl: float = 0.0,
    at: str = "handle",
) -> AbsorberDesign:
    """The absorber of ``variant`` tuned to ``tuning_hz`` with mass ``mass_ratio * m_H``, on the gloved hand.

    Parameters
    ----------
    params : Parameters
        The hand and the glove.
    variant : str
        ``tva``, ``tva-inerter``, ``nltva`` or ``nltva-inerter``.
    mass_ratio : float
        ``m_a / m_H``.
    tuning_hz : float
        The absorber's own frequency ``sqrt(k_a / m_a) / 2 pi`` (Hz).
    damping_ratio : float
        ``zeta_a``, with ``c_a = 2 zeta_a sqrt(k_a m_a)``.
    inertance_ratio : float
        ``b_a / m_H`` (variants with an inerter).
    k_nl : float
        The cubic stiffness (N/m^3; nonlinear variants).
    at : {"handle", "base"}
        Where it is attached.

    Returns
    -------
    AbsorberDesign

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> absorber_design(GEL_GLOVE, "nltva", mass_ratio=0.05, tuning_hz=10.0, damping_ratio=0.1,
    ...                 k_nl=1e8).nonlinear
    True
    """
    absorber = AbsorberParameters.tuned(
        params.m_H, mass_ratio, tuning_hz, damping_ratio, b_a=inertance_ratio * params.m_H, k_nl=k_nl
    )
    attach = "z_H" if at == "handle" else BASE
    return AbsorberDesign(
        variant=variant,
        absorber=absorber,
        values={**params.as_dict(), **absorber.as_dict()},
        at=at,
        model=with_absorber(GLOVED, variant, attach=attach),
        linear_model=with_absorber(GLOVED, variant.removeprefix("nl"), attach=attach),
    )


def _pair(w: Any) -> dict[str, float]:
    return {"T_pw": w.T_pw, "T_fw": w.T_fw}


def linear_ranges(params: Parameters, design: AbsorberDesign) -> tuple[dict[str, Any], dict[str, Any]]:
    """T_pw, T_fw per range without the absorber, with its mass bolted on rigidly, and with it (linearised).

    Parameters
    ----------
    params : Parameters
        The hand and the glove.
    design : AbsorberDesign
        The absorber (its linear model: ``k_nl = 0``).

    Returns
    -------
    ranges : dict
        Per range ``{"without": {"T_pw", "T_fw"}, "with": {...}}``.
    rigid_mass_baseline : dict
        ``{"mass_kg", "at", "ranges"}``: the same with the absorber's mass rigid on the handle (on the base
        it changes nothing: the base motion is imposed).

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> d = absorber_design(GEL_GLOVE, "tva", mass_ratio=0.05, tuning_hz=10.0, damping_ratio=0.1)
    >>> ranges, rigid = linear_ranges(GEL_GLOVE, d)
    >>> sorted(ranges), sorted(rigid)
    (['high', 'low', 'medium'], ['at', 'mass_kg', 'ranges'])
    """
    from ...metrics.transmissibility import weighted_transmissibility

    rigid_values = {**params.as_dict(), RIGID_MASS: design.absorber.m_a}
    rigid_model = with_rigid_mass(GLOVED, "z_H") if design.at == "handle" else None
    ranges: dict[str, Any] = {}
    rigid_ranges: dict[str, Any] = {}
    for name in RANGES:
        without = weighted_transmissibility(params, name)
        with_ = weighted_transmissibility(design.values, name, model=design.linear_model)
        ranges[name] = {"without": _pair(without), "with": _pair(with_)}
        rigid = (
            without
            if rigid_model is None
            else weighted_transmissibility(rigid_values, name, model=rigid_model)
        )
        rigid_ranges[name] = {"without": _pair(without), "with": _pair(rigid)}
    return ranges, {"mass_kg": design.absorber.m_a, "at": design.at, "ranges": rigid_ranges}


def verdict(ranges: Mapping[str, Any], rigid_mass_baseline: Mapping[str, Any]) -> dict[str, Any]:
    """Where the absorber does not lower an objective, and where its mass alone does better.

    Parameters
    ----------
    ranges, rigid_mass_baseline : mapping
        As :func:`linear_ranges` returns them.

    Returns
    -------
    dict
        ``{"raised": {range: [objectives not lowered]}, "rigid_better": [ranges where the rigid mass gives
        both objectives lower than the absorber]}``.

    Examples
    --------
    >>> r = {"low": {"without": {"T_pw": 1.0, "T_fw": 1.0}, "with": {"T_pw": 0.9, "T_fw": 1.1}}}
    >>> verdict(r, {"ranges": {"low": {"with": {"T_pw": 0.8, "T_fw": 1.0}}}})
    {'raised': {'low': ['T_fw']}, 'rigid_better': ['low']}
    """
    raised, rigid_better = {}, []
    for name, entry in ranges.items():
        without, with_ = entry["without"], entry["with"]
        rigid = rigid_mass_baseline["ranges"][name]["with"]
        up = [o for o in OBJECTIVES if with_[o] >= without[o]]
        if up:
            raised[name] = up
        if all(rigid[o] < with_[o] for o in OBJECTIVES):
            rigid_better.append(name)
    return {"raised": raised, "rigid_better": rigid_better}


def damping_check(zeta: float, lower: float) -> dict[str, Any]:
    """The damping ratio against what an elastomer (loss factor ``2 zeta``) or a fluid damper reaches.

    Parameters
    ----------
    zeta : float
        The absorber's damping ratio.
    lower : float
        The least reachable (``--min-damping-ratio``).

    Returns
    -------
    dict
        ``{"value", "lower_bound", "upper_bound", "within", "lower_bound_is"}``.

    Examples
    --------
    >>> damping_check(0.01, 0.02)["within"]
    False
    """
    upper = ABSORBER_LIMITS["zeta_a"][1]
    return {
        "value": zeta,
        "lower_bound": lower,
        "upper_bound": upper,
        "within": bool(lower <= zeta <= upper),
        "lower_bound_is": "the least an elastomer (loss factor 2 zeta) or a fluid damper reaches",
    }


def designer_checks(
    design: AbsorberDesign,
    *,
    damping_ratio: float,
    min_damping_ratio: float,
    spectrum: Any = None,
    handle_acceleration_m_s2: float = EU_ACTION_VALUE_M_S2,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """What a designer checks: the stroke per range, the static deflection and the damping ratio.

    Parameters
    ----------
    design : AbsorberDesign
        The absorber (its stroke from the linear model).
    damping_ratio, min_damping_ratio : float
        Its damping ratio and the least reachable.
    spectrum : BandSpectrum, optional
        A measured handle spectrum (else each band alone at ``handle_acceleration_m_s2``).
    handle_acceleration_m_s2 : float
        The handle's W_h-weighted acceleration at which each band alone gives the stroke (default the EU
        exposure action value).

    Returns
    -------
    data : dict
        ``{"stroke": {"model", "ranges"}, "static_deflection_m", "damping_ratio"}`` (JSON).
    strokes : dict of str to AbsorberStroke
        Per range.

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> d = absorber_design(GEL_GLOVE, "tva", mass_ratio=0.05, tuning_hz=10.0, damping_ratio=0.1)
    >>> data, strokes = designer_checks(d, damping_ratio=0.1, min_damping_ratio=0.02)
    >>> sorted(data), list(strokes)
    (['damping_ratio', 'static_deflection_m', 'stroke'], ['low', 'medium', 'high'])
    """
    strokes = {
        name: absorber_stroke(
            design.values,
            design.linear_model,
            name,
            spectrum=spectrum,
            attach=design.attach,
            handle_acceleration_m_s2=handle_acceleration_m_s2,
        )
        for name in RANGES
    }
    a = design.absorber
    data = {
        "stroke": {
            "model": "linear"
            if not design.nonlinear
            else "linearised (k_nl = 0); the balanced stroke per level is in level_dependent",
            "ranges": {n: s.to_dict() for n, s in strokes.items()},
        },
        "static_deflection_m": static_deflection(a.m_a, a.k_a, a.k_nl),
        "damping_ratio": damping_check(damping_ratio, min_damping_ratio),
    }
    return data, strokes


def balanced_levels(
    design: AbsorberDesign, f_range_hz: tuple[float, float], levels_m: Sequence[float], harmonics: int | None
) -> tuple[dict[float, Any], dict[str, Any]]:
    """A nonlinear absorber's branches balanced at each base amplitude over ``f_range_hz``.

    Parameters
    ----------
    design : AbsorberDesign
        A nonlinear variant.
    f_range_hz : (float, float)
        The range followed (Hz).
    levels_m : sequence of float
        Base displacement amplitudes ``Z0`` (m).
    harmonics : int or None
        The highest harmonic (None: chosen by the convergence check).

    Returns
    -------
    responses : dict of float to BalancedResponse
        Per level.
    data : dict
        Per level (as text), the first branch's curves per ``Z0`` and the response's summary (JSON).

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> d = absorber_design(GEL_GLOVE, "nltva", mass_ratio=0.05, tuning_hz=10.0, damping_ratio=0.1, k_nl=1e8)
    >>> responses, data = balanced_levels(d, (8.0, 12.0), [0.001], 1)
    >>> list(data), responses[0.001].harmonics
    (['0.001'], 1)
    """
    from ...solvers.balance.response import balance_response

    lo, hi = f_range_hz
    responses = {
        z: balance_response(design.model, design.values, lo, hi, z, harmonics=harmonics) for z in levels_m
    }
    data = {}
    for z, r in responses.items():
        first = r.branches[0]
        data[str(z)] = {
            "frequency_hz": first.frequency_hz.tolist(),
            "palm_amplitude_per_Z0": (first.amplitude("palm") / z).tolist(),
            "absorber_amplitude_per_Z0": (first.amplitude("z_a") / z).tolist(),
            **r.to_dict(dofs=("palm", "finger", "z_a")),
        }
    return responses, data


def level_by_level(
    model: Model,
    values: Mapping[str, Any],
    levels_m: Sequence[float],
    *,
    starts: int,
    seed: int,
    harmonics: int | None = None,
) -> dict[str, dict[float, Any]]:
    """A nonlinear absorber's level-dependent T_pw, T_fw per range: every band's attractors, at each level.

    One balanced response covers every range at a level
    (:func:`~avglove.metrics.balanced.covering_response`); each range then reads it, with a basin check by
    time integration from rest and from ``starts`` seeded random starts at every band
    (:func:`~avglove.metrics.balanced.level_transmissibility`).

    Parameters
    ----------
    model : Model
        The nonlinear model.
    values : mapping
        Its parameters.
    levels_m : sequence of float
        Base displacement amplitudes ``Z0`` (m).
    starts : int
        Random starts of the basin check per band.
    seed : int
        Their seed.
    harmonics : int, optional
        The highest harmonic (default chosen by the convergence check).

    Returns
    -------
    dict
        ``{range: {Z0: LevelTransmissibility}}``, the ranges in :data:`~avglove.limits.RANGES`' order.

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> d = absorber_design(GEL_GLOVE, "nltva", mass_ratio=0.05, tuning_hz=10.0, damping_ratio=0.1, k_nl=1e8)
    >>> levels = level_by_level(d.model, d.values, [1e-4], starts=1, seed=1, harmonics=1)
    >>> list(levels), list(levels["low"])
    (['low', 'medium', 'high'], [0.0001])
    """
    from ...metrics.balanced import covering_response, level_transmissibility

    by_range: dict[str, dict[float, Any]] = {name: {} for name in RANGES}
    for z in levels_m:
        response = covering_response(model, values, list(RANGES.values()), z, harmonics=harmonics)
        for name in RANGES:
            by_range[name][z] = level_transmissibility(
                values, name, z, model, response=response, starts=starts, seed=seed
            )
    return by_range


def optimized_absorbers(
    range_names: Sequence[str],
    settings: Any,
    *,
    inerter: bool,
    max_mass_ratio: float,
    min_damping_ratio: float,
) -> dict[str, tuple[AbsorberBenefit, dict[str, Any]]]:
    """The absorber designed per range (:func:`~.design.absorber_benefit`) and what it means, for JSON.

    Parameters
    ----------
    range_names : sequence of str
        Named ranges.
    settings : OptimizationSettings
        NSGA-II's settings for every front.
    inerter : bool
        Whether the absorber has an inerter.
    max_mass_ratio, min_damping_ratio : float
        The bound of its mass ratio and the least damping ratio.

    Returns
    -------
    dict
        Per range ``(benefit, data)``: the :class:`~.design.AbsorberBenefit` and ``{"routes",
        "gain_beyond_optimized_glove", "rigid_mass_baseline", "joint_set2_absorber"}``.

    Examples
    --------
    >>> from avglove.optimize import OptimizationSettings
    >>> small = OptimizationSettings(pop_size=8, n_generations=2)
    >>> done = optimized_absorbers(["high"], small, inerter=False, max_mass_ratio=0.1, min_damping_ratio=0.02)
    >>> sorted(done["high"][1])
    ['gain_beyond_optimized_glove', 'joint_set2_absorber', 'rigid_mass_baseline', 'routes']
    """
    out = {}
    for name in range_names:
        benefit = absorber_benefit(
            name,
            settings,
            inerter=inerter,
            max_mass_ratio=max_mass_ratio,
            min_damping_ratio=min_damping_ratio,
        )
        keys = ("route", "min_T_pw", "min_T_fw", "set2_T_pw", "set2_T_fw", "hypervolume")
        routes = [dict(zip(keys, r)) for r in benefit.rows()]
        design = benefit.joint_set2_design()
        out[name] = (
            benefit,
            {
                "routes": routes[:3],
                "gain_beyond_optimized_glove": benefit.gain,
                "rigid_mass_baseline": {
                    **routes[3],
                    "mass_kg": benefit.rigid_mass_kg,
                    "gain_of_the_absorber_beyond_it": benefit.gain_beyond_rigid_mass,
                },
                "joint_set2_absorber": {
                    **design["values"],
                    "f_a_hz": design["absorber"].f_a_hz,
                    "stroke": design["stroke"].to_dict(),
                    "static_deflection_m": design["static_deflection_m"],
                    "damping_ratio": damping_check(design["absorber"].zeta, min_damping_ratio),
                },
            },
        )
    return out


def write_curves(out: Path, params: Parameters, design: AbsorberDesign, responses: Any = None) -> None:
    """``absorber_transmissibility.csv`` and ``absorber.png`` in ``out``: the glove with and without it.

    Parameters
    ----------
    out : Path
        The folder.
    params : Parameters
        The hand and the glove.
    design : AbsorberDesign
        The absorber (its curves from the linear model).
    responses : dict of float to BalancedResponse, optional
        A nonlinear absorber's balanced branches, drawn beside them.

    Returns
    -------
    None

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from avglove import GEL_GLOVE
    >>> d = absorber_design(GEL_GLOVE, "tva", mass_ratio=0.05, tuning_hz=10.0, damping_ratio=0.1)
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> write_curves(folder, GEL_GLOVE, d)
    >>> sorted(p.name for p in folder.iterdir())
    ['absorber.png', 'absorber_transmissibility.csv']
    """
    from ...metrics.transmissibility import SITES, transmissibility
    from ...plotting import plot_absorber, save_figure
    from ...results import write_csv

    f = np.geomspace(1.0, 1250.0, 400)
    curves = {
        "gel glove": transmissibility(params, f),
        "gel glove + absorber": transmissibility(design.values, f, model=design.linear_model),
    }
    write_csv(
        {
            "frequency_hz": f,
            **{
                f"{site}_{k.replace(' ', '_').replace('+', 'plus')}": c.site(site).relative
                for k, c in curves.items()
                for site in SITES
            },
        },
        out / "absorber_transmissibility.csv",
    )
    save_figure(plot_absorber(curves, responses), out / "absorber.png")
