"""Designing vibration absorbers on the steering wheel, alone and jointly with the glove.

- :func:`den_hartog` and :func:`h_inf_optimum`: the classical optimum of a
  tuned absorber on an undamped 1-DOF primary, in either damping convention
  (:data:`CONVENTIONS`). Den Hartog's tuning ``f_a / f_p = 1 / (1 + mu)`` and
  damping ``sqrt(3 mu / (8 (1 + mu)^3))`` relative to the primary's frequency
  (``sqrt(3 mu / (8 (1 + mu)))`` relative to the absorber's) come from his
  fixed-point construction; the exact minimum of the peak (H-infinity) is
  Nishihara and Asami's closed form (2002). In the same convention Den
  Hartog's damping is 0.45% below the exact one at ``mu = 0.1`` and 3.3% at
  ``mu = 1``, his tuning 0.2% above at ``mu = 1`` (tested).
- :class:`PeakProblem`: pymoo problem minimising the peak response of a
  primary DOF over (tuning ratio, damping ratio); NSGA-II recovers the
  closed forms (tested).
- :class:`AbsorberProblem`: the hand-arm problem, ``(T_pw, T_fw)`` over a
  band range with an absorber on the handle. Absorber variables are the mass
  ratio ``mu = m_a / m_H`` (bounded by ``max_mass_ratio``, default 10%, the
  constraint), the tuning frequency ``f_a`` (Hz), the damping ratio
  ``zeta_a`` and, with an inerter, the inertance ratio ``b_a / m_H``. With
  ``joint=True`` the nine glove variables of Sec. 5.2 join them. The
  reference stays the bare hand on the bare wheel, so ``T`` counts the
  benefit of glove and absorber together.
- :func:`absorber_benefit`: per range, the fronts of the glove alone, the
  absorber alone (gel glove) and both, and what the absorber adds beyond the
  optimized glove.
- What a designer needs to build one: :func:`absorber_stroke`, the relative
  displacement amplitude per band for a stated handle acceleration (by
  default each band alone at the EU exposure action value), and
  :func:`static_deflection` under the absorber's weight. The damping ratio
  an elastomer or a fluid damper reaches is bounded below
  (:data:`MIN_DAMPING_RATIO`, the optimizer's default lower bound).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem

from ..core.absorber import with_absorber
from ..core.handarm import GLOVED
from ..core.model import BASE, Dof, Model, SpringDamper
from ..core.parameters import GEL_GLOVE, Parameters
from ..errors import AvgloveError
from ..limits import ABSORBER_LIMITS, EU_ACTION_VALUE_M_S2, MIN_DAMPING_RATIO
from ..metrics.designs import evaluate_designs, program_for
from ..optimize.nsga2 import range_generator, run_nsga2
from ..optimize.problem import DEFAULT_REFERENCE_POINT, REFERENCE_POINTS, GloveProblem
from ..optimize.result import OptimizationResult
from ..optimize.settings import OptimizationSettings
from ..optimize.space import DesignSpace
from ..solvers.kernel import solve_outputs

__all__ = [
    "den_hartog",
    "h_inf_optimum",
    "CONVENTIONS",
    "PeakProblem",
    "optimize_peak",
    "AbsorberProblem",
    "absorber_space",
    "AbsorberBenefit",
    "absorber_benefit",
    "ABSORBER_LIMITS",
    "MIN_DAMPING_RATIO",
    "MAX_MASS_RATIO",
    "EU_ACTION_VALUE_M_S2",
    "AbsorberStroke",
    "absorber_stroke",
    "static_deflection",
]

ABSORBER_KINDS = {"m_a": "mass", "k_a": "stiffness", "c_a": "damping", "b_a": "damping"}


MAX_MASS_RATIO = 0.1
"""The default bound of the absorber's mass ratio ``m_a / m_H``."""


GRAVITY_M_S2 = 9.80665
"""Standard gravity (m/s^2)."""

_EXTRA_VARIABLES = {
    "mass_ratio": "positive",
    "f_a_hz": "positive",
    "zeta_a": "positive",
    "inertance_ratio": "nonnegative",
}


CONVENTIONS = ("absorber", "primary")
"""Damping-ratio conventions: ``c = 2 zeta m_a omega_a`` (the absorber's frequency; avglove's
``c_a = 2 zeta sqrt(k_a m_a)``) or ``c = 2 zeta m_a omega_p`` (the primary's, Den Hartog's)."""


def _in_convention(zeta_absorber: float, tuning: float, convention: str) -> float:
    if convention not in CONVENTIONS:
        raise AvgloveError(f"convention = {convention!r} is not allowed; allowed: {', '.join(CONVENTIONS)}")
    return float(zeta_absorber if convention == "absorber" else zeta_absorber * tuning)


def den_hartog(mu: float, convention: str = "absorber") -> tuple[float, float]:
    """Den Hartog's tuning ratio ``f_a / f_p`` and damping ratio for mass ratio ``mu``.

    His tuning is ``1 / (1 + mu)``. His damping, from the fixed-point
    construction, is ``sqrt(3 mu / (8 (1 + mu)^3))`` relative to the primary's
    frequency (``convention="primary"``, as he prints it), which is
    ``sqrt(3 mu / (8 (1 + mu)))`` relative to the absorber's (``"absorber"``,
    avglove's ``c_a = 2 zeta sqrt(k_a m_a)``, the default).

    Parameters
    ----------
    mu : float
        The mass ratio, > 0.
    convention : {"absorber", "primary"}
        The frequency the damping ratio is relative to.

    Returns
    -------
    tuning, zeta : float
        The tuning ratio and the damping ratio.

    Examples
    --------
    >>> [round(v, 4) for v in den_hartog(0.1)], round(den_hartog(0.1, "primary")[1], 4)
    ([0.9091, 0.1846], 0.1679)
    """
    tuning = 1.0 / (1.0 + mu)
    return tuning, _in_convention(float(np.sqrt(3 * mu / (8 * (1 + mu)))), tuning, convention)


def h_inf_optimum(mu: float, convention: str = "absorber") -> tuple[float, float]:
    """The exact minimum-peak tuning and damping ratios (Nishihara and Asami, 2002).

    Their damping ratio is relative to the absorber's frequency (the default
    ``convention``); ``"primary"`` multiplies it by the tuning ratio.

    Parameters
    ----------
    mu : float
        The mass ratio, > 0.
    convention : {"absorber", "primary"}
        The frequency the damping ratio is relative to.

    Returns
    -------
    tuning, zeta : float
        The tuning ratio and the damping ratio.

    Examples
    --------
    >>> [round(v, 4) for v in h_inf_optimum(0.1)]
    [0.9091, 0.1855]
    """
    root = np.sqrt(4 + 3 * mu)
    tuning = (
        2
        / (1 + mu)
        * np.sqrt(2 * (16 + 23 * mu + 9 * mu**2 + 2 * (2 + mu) * root) / (3 * (64 + 80 * mu + 27 * mu**2)))
    )
    zeta = 0.25 * np.sqrt((8 + 9 * mu - 4 * root) / (1 + mu))
    return float(tuning), _in_convention(float(zeta), float(tuning), convention)


class PeakProblem(Problem):
    """Minimise the peak of ``|x / z|`` of a base-excited undamped 1-DOF primary with a TVA.

    Variables: tuning ratio ``f_a / f_p`` in ``[0.3, 1.2]`` and damping ratio
    (absorber convention) in ``[0.01, 0.8]``: bounds that do not bind for mass
    ratios up to 1 (optimum 0.499 and 0.448 there). The primary (``m = 1`` kg,
    ``f_p = 1`` Hz) is a model of masses and links; the peak is the largest
    value on a grid of ``n_freq`` points over ``0.2 f_p .. 1.6 f_p``, refined
    by a parabola through the three points around it.

    Parameters
    ----------
    mu : float
        The mass ratio ``m_a / m``.
    n_freq : int, default 6001
        Grid points of the peak search.
    backend : {"auto", "numpy", "numba"}
        The kernel's executor.

    Examples
    --------
    >>> import numpy as np
    >>> problem = PeakProblem(0.1)
    >>> tuning, zeta = h_inf_optimum(0.1)
    >>> round(float(problem.peaks(np.array([[tuning, zeta]]), refine=True)[0]), 3)
    4.589
    """

    def __init__(self, mu: float, n_freq: int = 6001, backend: str = "auto") -> None:
        self.mu = float(mu)
        primary = Model(
            "primary", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k")], outputs={"palm": "x", "finger": "x"}
        )
        self.model = with_absorber(primary, "tva", attach="x")
        self.r = np.linspace(0.2, 1.6, n_freq)
        self.backend = backend
        super().__init__(n_var=2, n_obj=1, xl=np.array([0.3, 0.01]), xu=np.array([1.2, 0.8]))

    def peaks(self, X: np.ndarray, refine: bool = False) -> np.ndarray:
        """The largest ``|x / z|`` of each design on the grid, refined by a parabola through the grid maximum.

        With ``refine``, the two highest local maxima of the grid are refined
        instead by nested grids (21 points a level, 6 levels, to 1e-9 in
        ``r``) on the assembled model, per design: the exact peak that a local
        search needs near the optimum, where the peak has a kink.
        """
        tuning, zeta = X[:, 0], X[:, 1]
        w_p = 2 * np.pi
        m_a = self.mu
        k_a = m_a * (tuning * w_p) ** 2
        values = {"m": 1.0, "k": w_p**2, "m_a": m_a, "k_a": k_a, "c_a": 2 * zeta * np.sqrt(k_a * m_a)}
        x = solve_outputs(program_for(self.model), values, len(X), self.r * w_p, backend=self.backend)[..., 0]
        a = np.abs(x)
        if not refine:
            i = np.clip(np.argmax(a, axis=1), 1, a.shape[1] - 2)
            rows = np.arange(len(X))
            y0, y1, y2 = a[rows, i - 1], a[rows, i], a[rows, i + 1]
            denom = y0 - 2 * y1 + y2
            shift = np.where(denom < 0, 0.5 * (y0 - y2) / np.where(denom < 0, denom, 1.0), 0.0)
            return y1 - 0.25 * (y0 - y2) * shift
        interior = (a[:, 1:-1] >= a[:, :-2]) & (a[:, 1:-1] >= a[:, 2:])
        local = np.where(interior, a[:, 1:-1], -np.inf)
        top = np.argsort(local, axis=1)[:, -2:] + 1  # the two highest local maxima (grid indices)
        system = self.model.assemble({**values, "m_a": np.full(len(X), m_a)})
        step = self.r[1] - self.r[0]
        best = np.max(a, axis=1)
        for column in range(top.shape[1]):
            centre = self.r[top[:, column]]
            valid = np.isfinite(local[np.arange(len(X)), top[:, column] - 1])
            width = step
            for _ in range(6):
                r = centre[:, None] + width * np.linspace(-1, 1, 21)[None, :]
                response = self._response(system, r * w_p)
                centre = r[np.arange(len(X)), np.argmax(response, axis=1)]
                width /= 10
            peak = np.max(response, axis=1)
            best = np.where(valid, np.maximum(best, peak), best)
        return best

    def _response(self, system: Any, omega: np.ndarray) -> np.ndarray:
        """``|x / z|`` of each design (row) at its own frequencies ``omega`` (N, R), by a dense solve."""
        x = np.linalg.solve(system.dynamic_stiffness(omega), system.base_force(omega)[..., None])
        return np.abs(x[..., 0, 0])

    def _evaluate(self, X: np.ndarray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
        out["F"] = self.peaks(X)[:, None]


def optimize_peak(
    mu: float, *, pop_size: int = 60, n_generations: int = 200, seed: int = 1
) -> tuple[float, float, float]:
    """NSGA-II (pymoo) on :class:`PeakProblem`, then a local polish: ``(tuning ratio, damping ratio, peak)``.

    The minimum peak sits on a kink (two equal peaks), where an evolutionary
    search stalls a few percent away in the damping ratio (2.7% at
    ``mu = 0.1``, measured); NSGA-II's best design starts a Nelder-Mead search
    (SciPy) on the exact peak (:meth:`PeakProblem.peaks` with ``refine``),
    within the same bounds.

    Parameters
    ----------
    mu : float
        The mass ratio.
    pop_size, n_generations : int
        NSGA-II's budget.
    seed : int
        Its seed.

    Returns
    -------
    tuning, zeta, peak : float
        The tuning ratio, the damping ratio (absorber convention) and the least peak.

    Examples
    --------
    >>> tuning, zeta, peak = optimize_peak(0.1, n_generations=40)
    >>> abs(tuning / h_inf_optimum(0.1)[0] - 1) < 0.01
    True
    """
    from scipy.optimize import minimize

    problem = PeakProblem(mu)
    algorithm = NSGA2(pop_size=pop_size, seed=range_generator(seed, f"peak-{mu}"))
    algorithm.setup(problem, termination=("n_gen", n_generations), verbose=False)
    while algorithm.has_next():
        algorithm.next()
    start = np.asarray(algorithm.opt[0].X, dtype=float)
    scale = problem.xu - problem.xl

    def peak(u: np.ndarray) -> float:
        x = problem.xl + u * scale
        return float(problem.peaks(x[None, :], refine=True)[0])

    polished = minimize(
        peak,
        (start - problem.xl) / scale,
        method="Nelder-Mead",
        bounds=[(0, 1), (0, 1)],
        options={"xatol": 1e-7, "fatol": 1e-10, "maxiter": 400},
    )
    best = problem.xl + polished.x * scale
    return float(best[0]), float(best[1]), float(polished.fun)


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
    from ..metrics.weighting import band_centre_hz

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
        from ..metrics.weighting import band_numbers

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
    """

    def __init__(self, bands: Any = "medium", mass_kg: float = 0.0, **kwargs: Any) -> None:
        from ..core.absorber import with_rigid_mass

        super().__init__(bands, **kwargs)
        self.mass_kg = float(mass_kg)
        self.rigid_model = with_rigid_mass(GLOVED)

    def evaluate_designs(self, X: np.ndarray) -> np.ndarray:
        from ..core.absorber import RIGID_MASS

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
        from ..core.absorber import AbsorberParameters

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


@dataclass(frozen=True, eq=False)
class AbsorberStroke:
    """The absorber's relative displacement amplitude per band for a stated handle acceleration.

    Attributes
    ----------
    bands : ndarray of int
    frequency_hz : ndarray
        Band centres (Hz).
    handle_acceleration_rms_m_s2 : ndarray
        The unweighted band r.m.s. acceleration of the handle (m/s^2).
    stroke_per_acceleration : ndarray
        ``|X_a - X_attach| / (omega^2 |X_H|)``: stroke amplitude per handle
        acceleration amplitude (m per m/s^2), from the linear model.
    basis : str
        How the handle acceleration was stated, in words.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> from avglove.core.absorber import AbsorberParameters, with_absorber
    >>> absorber = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 30.0, 0.1)
    >>> s = absorber_stroke({**GEL_GLOVE.as_dict(), **absorber.as_dict()}, with_absorber(GLOVED), "medium")
    >>> s.bands[[0, -1]].tolist(), bool(s.to_dict()["max_stroke_amplitude_m"] > 0)
    ([14, 23], True)
    """

    bands: np.ndarray
    frequency_hz: np.ndarray
    handle_acceleration_rms_m_s2: np.ndarray
    stroke_per_acceleration: np.ndarray
    basis: str

    @property
    def stroke_amplitude_m(self) -> np.ndarray:
        """The stroke amplitude per band (m): ``sqrt(2)`` x band r.m.s. x stroke per acceleration."""
        return np.sqrt(2) * self.handle_acceleration_rms_m_s2 * self.stroke_per_acceleration

    @property
    def total_rms_m(self) -> float:
        """The r.m.s. stroke of all the bands together (m), for a spectrum of simultaneous bands."""
        return float(np.sqrt(np.sum((self.handle_acceleration_rms_m_s2 * self.stroke_per_acceleration) ** 2)))

    def to_dict(self) -> dict[str, Any]:
        amplitude = self.stroke_amplitude_m
        return {
            "basis": self.basis,
            "bands": self.bands.tolist(),
            "frequency_hz": self.frequency_hz.tolist(),
            "handle_acceleration_rms_m_s2": self.handle_acceleration_rms_m_s2.tolist(),
            "stroke_per_acceleration_m_per_m_s2": self.stroke_per_acceleration.tolist(),
            "stroke_amplitude_m": amplitude.tolist(),
            "max_stroke_amplitude_m": float(np.max(amplitude)),
            "max_at_hz": float(self.frequency_hz[int(np.argmax(amplitude))]),
        }


def absorber_stroke(
    values: Any,
    model: Model,
    bands: Any,
    *,
    handle_acceleration_m_s2: float = EU_ACTION_VALUE_M_S2,
    spectrum: Any = None,
    attach: str = "z_H",
) -> AbsorberStroke:
    """The stroke (relative displacement amplitude of absorber and handle) per band of a range.

    Parameters
    ----------
    values : mapping
        Scalar parameter values of a linear model with an absorber.
    model : Model
        The model with the absorber (a linear variant; a cubic spring is left out).
    bands : str or (int, int)
        The band range.
    handle_acceleration_m_s2 : float
        Without ``spectrum``: each band alone at this W_h-weighted r.m.s.
        handle acceleration (default the EU action value, 2.5 m/s^2), that is
        at ``a / W_h(f_b)`` unweighted.
    spectrum : (f_hz, a_rms), optional
        A measured one-third-octave spectrum of the handle (band centres and
        band r.m.s. accelerations, m/s^2), with a row for each band of the range.
    attach : str
        What the absorber ``z_a`` hangs on: the handle ``"z_H"`` (default) or
        the base; the stroke is relative to it, the acceleration always the handle's.

    Returns
    -------
    AbsorberStroke

    Examples
    --------
    A 10 Hz absorber on the gel glove's handle, each low-range band at the action value:

    >>> from avglove.core.absorber import AbsorberParameters, with_absorber
    >>> a = AbsorberParameters.tuned(GEL_GLOVE.m_H, 0.05, 10.0, 0.05)
    >>> s = absorber_stroke({**GEL_GLOVE.as_dict(), **a.as_dict()}, with_absorber(GLOVED, "tva"), "low")
    >>> bool(1e-4 < s.stroke_amplitude_m.max() < 1e-1), round(s.to_dict()["max_at_hz"], 1)
    (True, 10.0)
    """
    from ..metrics.power import spectrum_in_bands
    from ..metrics.weighting import band_centre_hz, band_numbers, wh_weighting
    from ..solvers.harmonic import harmonic_response

    numbers = band_numbers(bands)
    centres = band_centre_hz(numbers)
    if spectrum is None:
        if not (np.isfinite(handle_acceleration_m_s2) and handle_acceleration_m_s2 > 0):
            raise AvgloveError(
                f"handle_acceleration_m_s2 = {handle_acceleration_m_s2!r} is not allowed: need > 0"
            )
        a = float(handle_acceleration_m_s2) / wh_weighting(centres)
        basis = (
            f"each band alone at a W_h-weighted r.m.s. handle acceleration of {handle_acceleration_m_s2:g} m/s^2"
            + (" (the EU exposure action value)" if handle_acceleration_m_s2 == EU_ACTION_VALUE_M_S2 else "")
        )
    else:
        a = spectrum_in_bands(*spectrum, (int(numbers[0]), int(numbers[-1])))
        basis = "the given handle spectrum (band r.m.s. accelerations, all bands together)"
    linear = (
        model
        if model.is_linear
        else Model(
            model.name,
            model.dofs,
            [k for k in model.links if k not in model.nonlinear_links],
            outputs=model.outputs,
        )
    )
    r = harmonic_response(linear.assemble(values), centres)
    X_a = r.dof("z_a")
    X_attach = r.Z_0 if attach == BASE else r.dof(attach)
    per = np.abs(X_a - X_attach) / ((2 * np.pi * centres) ** 2 * np.abs(r.dof("z_H")))
    return AbsorberStroke(numbers, centres, np.asarray(a, dtype=float), per, basis)


def static_deflection(m_a: float, k_a: float, k_nl: float = 0.0, g: float = GRAVITY_M_S2) -> float:
    """The absorber spring's deflection under the absorber's weight along gravity (m).

    The root of ``k_a d + k_nl d^3 = m_a g`` (an inerter carries no static load).

    Parameters
    ----------
    m_a : float
        The absorber mass (kg).
    k_a : float
        Its spring's stiffness (N/m).
    k_nl : float
        Its cubic stiffness (N/m^3).
    g : float
        The gravitational acceleration (m/s^2).

    Returns
    -------
    float
        The deflection (m).

    Examples
    --------
    A linear 10 Hz absorber sags by ``g / omega^2``:

    >>> round(static_deflection(0.1, 0.1 * (2 * np.pi * 10) ** 2) * 1e3, 3)
    2.484
    """
    if not (m_a > 0 and k_a > 0 and k_nl >= 0):
        raise AvgloveError(
            f"static deflection needs m_a > 0, k_a > 0, k_nl >= 0; got {m_a!r}, {k_a!r}, {k_nl!r}"
        )
    load = m_a * g
    if k_nl == 0:
        return float(load / k_a)
    roots = np.roots([k_nl, 0.0, k_a, -load])
    return float(np.max(roots[np.abs(roots.imag) < 1e-9 * np.abs(roots).max()].real))
