"""The classical tuned absorber on a 1-DOF primary: Den Hartog's and the exact (H-infinity) optimum
in either damping convention, and NSGA-II on the peak response, which recovers them."""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem

from ...core.absorber import with_absorber
from ...core.model import BASE, Dof, Model, SpringDamper
from ...errors import AvgloveError
from ...metrics.designs import program_for
from ...optimize.nsga2 import range_generator
from ...solvers.kernel import solve_outputs

__all__ = ["CONVENTIONS", "den_hartog", "h_inf_optimum", "PeakProblem", "optimize_peak"]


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
