"""An absorber on the handle designed with NSGA-II, alone and jointly with the glove, against its mass
bolted on rigidly: the problems, their design space and the benefit per range."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ...core.absorber import with_absorber
from ...core.handarm import GLOVED
from ...core.parameters import GEL_GLOVE, Parameters
from ...errors import AvgloveError
from ...limits import ABSORBER_LIMITS, MIN_DAMPING_RATIO
from ...metrics.designs import evaluate_designs
from ...optimize.nsga2 import run_nsga2
from ...optimize.problem import DEFAULT_REFERENCE_POINT, REFERENCE_POINTS, GloveProblem
from ...optimize.result import OptimizationResult
from ...optimize.settings import OptimizationSettings
from ...optimize.space import DesignSpace
from .stroke import absorber_stroke, static_deflection

__all__ = [
    "ABSORBER_KINDS",
    "MAX_MASS_RATIO",
    "absorber_space",
    "AbsorberProblem",
    "RigidMassProblem",
    "AbsorberBenefit",
    "absorber_benefit",
]


ABSORBER_KINDS = {"m_a": "mass", "k_a": "stiffness", "c_a": "damping", "b_a": "damping"}
"""The kind of each absorber parameter, as a design variable's physical range is checked."""


MAX_MASS_RATIO = 0.1
"""The default bound of the absorber's mass ratio ``m_a / m_H``."""


_EXTRA_VARIABLES = {
    "mass_ratio": "positive",
    "f_a_hz": "positive",
    "zeta_a": "positive",
    "inertance_ratio": "nonnegative",
}


def _check_min_damping(min_damping_ratio: float) -> float:
    least, most = ABSORBER_LIMITS["zeta_a"]
    if not (np.isfinite(min_damping_ratio) and least <= min_damping_ratio < most):
        raise AvgloveError(
            f"min_damping_ratio = {min_damping_ratio!r} is not allowed: need {least:g} <= ratio < {most:g}"
        )
    return float(min_damping_ratio)


def absorber_space(
    range_bands: np.ndarray,
    *,
    inerter: bool = False,
    max_mass_ratio: float = MAX_MASS_RATIO,
    joint: bool = False,
    min_damping_ratio: float = MIN_DAMPING_RATIO,
) -> DesignSpace:
    """Absorber variables (and, with ``joint``, the glove's nine) with their bounds.

    The tuning frequency spans the range's band edges widened by a factor 2;
    the damping ratio runs from ``min_damping_ratio`` (what the damper can
    reach) to the upper limit of :data:`ABSORBER_LIMITS`.

    Parameters
    ----------
    range_bands : ndarray of int
        The range's band numbers.
    inerter : bool
        Add the inertance ratio.
    max_mass_ratio : float
        Upper bound of ``m_a / m_H``.
    joint : bool
        Add the glove's nine variables.
    min_damping_ratio : float
        Lower bound of the damping ratio.

    Returns
    -------
    DesignSpace
        The variables and their bounds.

    Examples
    --------
    >>> import numpy as np
    >>> space = absorber_space(np.arange(6, 15))
    >>> space.names, round(float(space.lower[1]), 3), round(float(space.upper[1]), 1)
    (('mass_ratio', 'f_a_hz', 'zeta_a'), 1.991, 50.2)
    """
    from ...metrics.weighting import band_centre_hz

    lo, hi = band_centre_hz(np.asarray(range_bands)[[0, -1]])
    least, most = ABSORBER_LIMITS["mass_ratio"]
    if not least < max_mass_ratio <= most:
        raise AvgloveError(
            f"max_mass_ratio = {max_mass_ratio!r} is not allowed: need {least:g} < ratio <= {most:g}"
        )
    bounds: dict[str, tuple[float, float]] = {
        "mass_ratio": (least, float(max_mass_ratio)),
        "f_a_hz": (float(lo) / 2, float(hi) * 2),
        "zeta_a": (_check_min_damping(min_damping_ratio), ABSORBER_LIMITS["zeta_a"][1]),
    }
    if inerter:
        bounds["inertance_ratio"] = ABSORBER_LIMITS["inertance_ratio"]
    names = list(bounds)
    lower = [b[0] for b in bounds.values()]
    upper = [b[1] for b in bounds.values()]
    if joint:
        thesis = DesignSpace.thesis()
        names += list(thesis.names)
        lower += list(thesis.lower)
        upper += list(thesis.upper)
    return DesignSpace(tuple(names), lower, upper, extra=_EXTRA_VARIABLES)


class AbsorberProblem(GloveProblem):
    """``(T_pw, T_fw)`` of the hand-arm model with an absorber on the handle (and, jointly, the glove).

    Parameters
    ----------
    bands : str or (int, int), default "medium"
        The range.
    inerter : bool
        Add an inerter to the absorber (its inertance ratio a variable).
    joint : bool
        Optimize the glove's nine variables with the absorber's.
    max_mass_ratio : float
        Upper bound of ``m_a / m_H``.
    min_damping_ratio : float
        Lower bound of the absorber's damping ratio.
    base : Parameters
        Every parameter that is not a variable.
    name : str, optional
        The range's name in results (default from ``bands``).
    backend : {"auto", "numpy", "numba"}
        The kernel's executor.

    Examples
    --------
    >>> import numpy as np
    >>> problem = AbsorberProblem("high")
    >>> problem.space.names, problem.evaluate(np.vstack([problem.xl, problem.xu])).shape
    (('mass_ratio', 'f_a_hz', 'zeta_a'), (2, 2))
    """

    def __init__(
        self,
        bands: Any = "medium",
        *,
        inerter: bool = False,
        joint: bool = False,
        max_mass_ratio: float = MAX_MASS_RATIO,
        min_damping_ratio: float = MIN_DAMPING_RATIO,
        base: Parameters = GEL_GLOVE,
        name: str | None = None,
        backend: str = "auto",
    ) -> None:
        from ...metrics.weighting import band_numbers

        numbers = band_numbers(bands)
        space = absorber_space(
            numbers,
            inerter=inerter,
            max_mass_ratio=max_mass_ratio,
            joint=joint,
            min_damping_ratio=min_damping_ratio,
        )
        self.variant = "tva-inerter" if inerter else "tva"
        self.absorber_model = with_absorber(GLOVED, self.variant)
        super().__init__(bands, space, base, name=name, backend=backend)

    def absorber_values(self, X: np.ndarray) -> dict[str, np.ndarray]:
        """Map the absorber variables of ``X`` to ``m_a, k_a, c_a, b_a``."""
        column = {n: X[:, j] for j, n in enumerate(self.space.names)}
        m_H = self.base.m_H
        m_a = column["mass_ratio"] * m_H
        b_a = column.get("inertance_ratio", np.zeros(len(X))) * m_H
        inertia = m_a + b_a
        k_a = inertia * (2 * np.pi * column["f_a_hz"]) ** 2
        c_a = 2 * column["zeta_a"] * np.sqrt(k_a * inertia)
        return {"m_a": m_a, "k_a": k_a, "c_a": c_a, "b_a": b_a}

    def evaluate_designs(self, X: np.ndarray) -> np.ndarray:
        X = np.asarray(X, dtype=float)
        absorber = self.absorber_values(X)
        glove = [n for n in self.space.names if n not in _EXTRA_VARIABLES]
        names = glove + list(absorber)
        Y = np.column_stack([X[:, self.space.names.index(n)] for n in glove] + list(absorber.values()))
        extra = {k: (0.0, ABSORBER_KINDS[k]) for k in absorber}
        extra["m_a"] = (1.0, "mass")
        return evaluate_designs(
            Y,
            names,
            (int(self.bands[0]), int(self.bands[-1])),
            base=self.base,
            model=self.absorber_model,
            extra=extra,
            backend=self.backend,
        ).F


class RigidMassProblem(GloveProblem):
    """``(T_pw, T_fw)`` of the glove with a mass ``mass_kg`` bolted rigidly onto the handle: the fair baseline.

    The reference stays the bare hand on the bare wheel, as for :class:`AbsorberProblem`.

    Parameters
    ----------
    bands : str or (int, int), default "medium"
        A named range or first and last band numbers.
    mass_kg : float
        The mass bolted onto the handle (kg).
    **kwargs
        As :class:`~avglove.optimize.problem.GloveProblem` takes them (``space``, ``base``, ``name``,
        ``backend``).

    Examples
    --------
    >>> import numpy as np
    >>> problem = RigidMassProblem("high", mass_kg=0.15)
    >>> problem.evaluate(np.vstack([problem.xl, problem.xu])).shape
    (2, 2)
    """

    def __init__(self, bands: Any = "medium", mass_kg: float = 0.0, **kwargs: Any) -> None:
        from ...core.absorber import with_rigid_mass

        super().__init__(bands, **kwargs)
        self.mass_kg = float(mass_kg)
        self.rigid_model = with_rigid_mass(GLOVED)

    def evaluate_designs(self, X: np.ndarray) -> np.ndarray:
        from ...core.absorber import RIGID_MASS

        return evaluate_designs(
            X,
            self.space.names,
            (int(self.bands[0]), int(self.bands[-1])),
            base=self.base,
            model=self.rigid_model,
            extra={RIGID_MASS: (self.mass_kg, "mass")},
            backend=self.backend,
        ).F

    def fingerprint(self) -> dict[str, Any]:
        return {**super().fingerprint(), "rigid_mass_kg": self.mass_kg}


@dataclass(frozen=True, eq=False)
class AbsorberBenefit:
    """Fronts of one range: glove alone, absorber alone (gel glove), both, and the glove with the absorber's
    mass bolted rigidly on the handle (``rigid``: what mass alone does); and the absorber's benefit.

    Attributes
    ----------
    range_name : str
        The range.
    glove, absorber, joint, rigid : OptimizationResult
        The fronts: the glove alone, the absorber on the gel glove, both, the glove with the mass rigid.
    rigid_mass_kg : float
        The absorber's mass budget, bolted rigidly on the handle for ``rigid`` (kg).
    joint_problem : AbsorberProblem
        The joint problem (to map the joint front's variables to an absorber).

    Examples
    --------
    >>> small = OptimizationSettings(pop_size=10, n_generations=3)
    >>> benefit = absorber_benefit("high", small)
    >>> sorted(benefit.gain), benefit.rigid_mass_kg
    (['T_fw', 'T_pw'], 0.30000000000000004)
    """

    range_name: str
    glove: OptimizationResult
    absorber: OptimizationResult
    joint: OptimizationResult
    rigid: OptimizationResult
    rigid_mass_kg: float
    joint_problem: AbsorberProblem

    def joint_set2(self) -> tuple[dict[str, float], dict[str, float]]:
        """The joint front's Set 2 design: its parameters (glove and absorber), and its absorber's m_a, k_a, c_a, b_a."""
        i = self.joint.sets["set2"]
        X = np.asarray(self.joint.X[i : i + 1], dtype=float)
        absorber = {k: float(v[0]) for k, v in self.joint_problem.absorber_values(X).items()}
        glove = {
            n: float(X[0, j])
            for j, n in enumerate(self.joint_problem.space.names)
            if n not in _EXTRA_VARIABLES
        }
        params = {**self.joint_problem.base.as_dict(), **glove, **absorber}
        return params, absorber

    def joint_set2_design(self) -> dict[str, Any]:
        """The joint front's Set 2 absorber as a designer needs it, over this range.

        ``values`` (its ``m_a .. b_a``), ``absorber`` (as :class:`AbsorberParameters`, with its tuning and
        damping ratio), ``mass_ratio`` (to ``m_H``), ``stroke`` (:func:`absorber_stroke` at the EU action
        value) and ``static_deflection_m`` (:func:`static_deflection`).
        """
        from ...core.absorber import AbsorberParameters

        params, values = self.joint_set2()
        absorber = AbsorberParameters(**values)
        return {
            "values": values,
            "absorber": absorber,
            "mass_ratio": absorber.m_a / params["m_H"],
            "stroke": absorber_stroke(params, self.joint_problem.absorber_model, self.range_name),
            "static_deflection_m": static_deflection(absorber.m_a, absorber.k_a),
        }

    def rows(self) -> list[list[Any]]:
        """Per design route: least T_pw, least T_fw, Set 2 and hypervolume."""
        out = []
        for label, r in (
            ("optimized glove", self.glove),
            ("absorber on the wheel, gel glove", self.absorber),
            ("optimized glove + absorber", self.joint),
            (f"optimized glove + {self.rigid_mass_kg:.4g} kg rigid on the handle", self.rigid),
        ):
            i = r.sets["set2"]
            out.append(
                [
                    label,
                    float(r.F[:, 0].min()),
                    float(r.F[:, 1].min()),
                    float(r.F[i, 0]),
                    float(r.F[i, 1]),
                    r.hypervolume,
                ]
            )
        return out

    @property
    def gain(self) -> dict[str, float]:
        """Relative lowering of the least ``T_pw`` and ``T_fw`` by adding the absorber to the optimized glove."""
        return {
            "T_pw": 1 - float(self.joint.F[:, 0].min() / self.glove.F[:, 0].min()),
            "T_fw": 1 - float(self.joint.F[:, 1].min() / self.glove.F[:, 1].min()),
        }

    @property
    def gain_beyond_rigid_mass(self) -> dict[str, float]:
        """Relative lowering of the least ``T_pw`` and ``T_fw`` by the absorber against its mass bolted rigidly."""
        return {
            "T_pw": 1 - float(self.joint.F[:, 0].min() / self.rigid.F[:, 0].min()),
            "T_fw": 1 - float(self.joint.F[:, 1].min() / self.rigid.F[:, 1].min()),
        }


def absorber_benefit(
    range_name: str,
    settings: OptimizationSettings | None = None,
    *,
    inerter: bool = False,
    max_mass_ratio: float = MAX_MASS_RATIO,
    min_damping_ratio: float = MIN_DAMPING_RATIO,
) -> AbsorberBenefit:
    """Optimize the glove alone, the absorber alone, both, and the glove with the absorber's mass budget
    (``max_mass_ratio`` x ``m_H``) rigid on the handle, for one named range (default settings); the
    absorber's damping ratio is at least ``min_damping_ratio``.

    Parameters
    ----------
    range_name : str
        A range of :data:`~avglove.metrics.weighting.RANGES`.
    settings : OptimizationSettings, optional
        NSGA-II's budget, for each of the four fronts.
    inerter : bool
        An absorber with an inerter.
    max_mass_ratio : float
        Upper bound of ``m_a / m_H``.
    min_damping_ratio : float
        Lower bound of the absorber's damping ratio.

    Returns
    -------
    AbsorberBenefit
        The four fronts and what the absorber adds.

    Examples
    --------
    >>> benefit = absorber_benefit("low", OptimizationSettings(pop_size=10, n_generations=2))
    >>> [route[0] for route in benefit.rows()][:2]
    ['optimized glove', 'absorber on the wheel, gel glove']
    """
    settings = settings if settings is not None else OptimizationSettings()
    least, most = ABSORBER_LIMITS["mass_ratio"]
    if not least < max_mass_ratio <= most:
        raise AvgloveError(
            f"max_mass_ratio = {max_mass_ratio!r} is not allowed: need {least:g} < ratio <= {most:g}"
        )
    reference = REFERENCE_POINTS.get(range_name, DEFAULT_REFERENCE_POINT)
    glove = run_nsga2(GloveProblem(range_name), settings, range_name=range_name)
    options = {"inerter": inerter, "max_mass_ratio": max_mass_ratio, "min_damping_ratio": min_damping_ratio}
    alone = run_nsga2(
        AbsorberProblem(range_name, **options),
        settings,
        range_name=f"{range_name}-absorber",
        reference_point=reference,
    )
    joint_problem = AbsorberProblem(range_name, joint=True, **options)
    joint = run_nsga2(joint_problem, settings, range_name=f"{range_name}-joint", reference_point=reference)
    mass = max_mass_ratio * GEL_GLOVE.m_H  # the absorber's mass budget, bolted on rigidly
    rigid = run_nsga2(
        RigidMassProblem(range_name, mass),
        settings,
        range_name=f"{range_name}-rigid",
        reference_point=reference,
    )
    return AbsorberBenefit(range_name, glove, alone, joint, rigid, mass, joint_problem)
