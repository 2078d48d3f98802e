"""The least-squares problem: the model's log transmissibility for a batch of parameter sets, the Sobol
screening of the bounds and the trust-region refinements."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy.optimize import least_squares
from scipy.stats import qmc

from ...core.parameters import Parameters, as_values
from ...errors import AvgloveError
from .measurement import _SITES, Measurement
from .space import FitSpace, _varies_hand

__all__ = ["RESOLUTION_LOG10"]


RESOLUTION_LOG10 = float(np.log10(1.001))
"""The finest change of a curve a measurement resolves (0.1%), the floor of the noise in the sensitivity test."""


_SINGULAR = "the model gave a non-finite transmissibility inside the bounds (a singular system)"


class _Curves:
    """What the least squares needs of a model: its curves ``log10_T`` for a batch of parameter vectors (fitting
    coordinates), their Jacobian, and the fitted space (``space``)."""

    space: FitSpace

    def log10_T(self, U: np.ndarray) -> np.ndarray:  # pragma: no cover - each model defines it
        raise NotImplementedError

    def jacobian(self, u: np.ndarray, steps: np.ndarray) -> np.ndarray:
        """``d log10 T / du`` by central differences, every perturbed design in one batch."""
        p = u.size
        E = np.diag(steps)
        T = self.log10_T(np.vstack([u + E, u - E]))
        return ((T[:p] - T[p:]) / (2 * steps)[:, None]).T


class _Model(_Curves):
    """The fitted curves, ``log10`` of the relative transmissibility at the measured frequencies, batched."""

    def __init__(self, measurement: Measurement, space: FitSpace, base: Parameters) -> None:
        from ...solvers.harmonic import harmonic_response

        self.space = space
        self.base = base
        self.f = measurement.frequency_hz
        self.sites = [_SITES[c] for c in measurement.curves]
        self.bare = None  # the bare hand, solved once here where the fit leaves it alone
        if not _varies_hand(space):
            values, ungloved, _ = space.on_hand(base)
            bare = harmonic_response(ungloved.assemble(values), self.f)
            self.bare = {s: np.abs(bare.dof(s)) for s in self.sites}

    def log10_T(self, U: np.ndarray) -> np.ndarray:
        """``(N, F x curves)`` for ``(N, p)`` parameter vectors in fitting coordinates."""
        gloved, bare = _amplitudes(self.space, self.base, U, self.f, self.bare)
        with np.errstate(all="ignore"):
            out = np.concatenate([np.log10(gloved[s] / bare[s]) for s in self.sites], axis=-1)
        if not np.all(np.isfinite(out)):
            raise AvgloveError(_SINGULAR)
        return out


def _refine(
    model: _Curves,
    y: np.ndarray,
    sigma: np.ndarray,
    u0: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    steps: np.ndarray,
    *,
    keep: np.ndarray | None = None,
    fixed: int | None = None,
    loss: str = "linear",
    f_scale: float = 1.0,
    tol: float = 1e-15,
    max_nfev: int | None = None,
) -> Any:
    """Least squares from ``u0`` on the values ``keep`` (default all), with parameter ``fixed`` held at
    ``u0``'s value (for a profile), to the relative tolerance ``tol`` within ``max_nfev`` evaluations (default
    100 per parameter); the result's ``x`` is the full parameter vector."""
    rows = np.ones(y.size, dtype=bool) if keep is None else keep
    free = np.ones(u0.size, dtype=bool)
    if fixed is not None:
        free[fixed] = False

    def full(v: np.ndarray) -> np.ndarray:
        u = u0.copy()
        u[free] = v
        return u

    def fun(v: np.ndarray) -> np.ndarray:
        return ((model.log10_T(full(v))[0] - y) / sigma)[rows]

    def jac(v: np.ndarray) -> np.ndarray:
        # keep the differences inside the bounds
        J = model.jacobian(np.clip(full(v), lo + steps, hi - steps), steps) / sigma[:, None]
        return J[rows][:, free]

    result = least_squares(
        fun,
        np.clip(u0, lo, hi)[free],
        jac=jac,
        bounds=(lo[free], hi[free]),
        method="trf",
        x_scale=(hi - lo)[free],
        loss=loss,
        f_scale=f_scale,
        ftol=tol,
        xtol=tol,
        gtol=tol,
        max_nfev=max_nfev if max_nfev is not None else 100 * u0.size,
    )
    result.x = full(result.x)
    return result


def _sensitivity(model: _Curves, u: np.ndarray, n: int = 25) -> np.ndarray:
    """Per parameter, the largest change of the model curve (log10) as it sweeps its bounds, the others at ``u``."""
    p = u.size
    grid = np.linspace(model.space.u_lower, model.space.u_upper, n)  # (n, p)
    U = np.repeat(u[None], n * p, axis=0)
    for j in range(p):
        U[j * n : (j + 1) * n, j] = grid[:, j]
    T = model.log10_T(U).reshape(p, n, -1)
    return np.max(np.max(T, axis=1) - np.min(T, axis=1), axis=1)


@dataclass(frozen=True)
class _Stages:
    """Progress over the starts, the profiles and the bootstrap refits: ``on_progress(done, total, stage)``."""

    on_progress: Any
    total: int

    def __call__(self, done: int, stage: str) -> None:
        if self.on_progress is not None:
            self.on_progress(done, self.total, stage)


def _steps(space: Any) -> np.ndarray:
    """The finite-difference steps of the refinement, in fitting coordinates."""
    return 1e-6 * (space.u_upper - space.u_lower)


@dataclass(frozen=True, eq=False)
class _Problem:
    """What every refit shares: the model, the data, their weights, the space and the loss."""

    model: _Curves
    y: np.ndarray
    sigma: np.ndarray
    space: FitSpace
    loss: str
    f_scale: float = 1.0

    def refine(self, u0: np.ndarray, **options: Any) -> Any:
        """:func:`_refine` from ``u0`` with this problem's data, bounds, loss and ``options``."""
        options.setdefault("loss", self.loss)
        options.setdefault("f_scale", self.f_scale)
        s = self.space
        return _refine(self.model, self.y, self.sigma, u0, s.u_lower, s.u_upper, _steps(s), **options)

    def jacobian(self, u: np.ndarray) -> np.ndarray:
        """The weighted residuals' Jacobian at ``u`` (every value)."""
        s = self.space
        steps = _steps(s)
        return (
            self.model.jacobian(np.clip(u, s.u_lower + steps, s.u_upper - steps), steps) / self.sigma[:, None]
        )


def _screen(
    problem: _Problem, starts: int, candidates: int, rng: np.random.Generator, progress: _Stages
) -> tuple[Any, int]:
    """Screen a Sobol sample with the batched kernel, refine the best ``starts``; the best fit and the sample size.

    The screening and the starts use the plain loss (:func:`_robust` refines with a robust one)."""
    space = problem.space
    lo, hi = space.u_lower, space.u_upper
    p = len(space.names)
    m = int(2 ** np.ceil(np.log2(max(candidates, starts))))
    sample = lo + qmc.Sobol(p, scramble=True, seed=rng).random(m) * (hi - lo)
    cost = np.sum(((problem.model.log10_T(sample) - problem.y) / problem.sigma) ** 2, axis=1)
    best = None
    for k, i in enumerate(np.argsort(cost)[:starts]):
        result = problem.refine(sample[i], loss="linear")
        if best is None or result.cost < best.cost:
            best = result
        progress(k + 1, "starts")
    return best, m


def _robust(problem: _Problem, best: Any, weighted: bool) -> tuple[_Problem, Any]:
    """With a robust loss, the problem with its ``f_scale`` (1 for stated noise, else the plain fit's robust
    spread, 1.4826 MAD) and the best refined with that loss; unchanged with the plain loss."""
    if problem.loss == "linear":
        return problem, best
    spread = 1.4826 * float(np.median(np.abs(best.fun - np.median(best.fun))))
    problem = replace(problem, f_scale=1.0 if weighted else max(spread, RESOLUTION_LOG10))
    return problem, problem.refine(best.x)


def _amplitudes(
    space: FitSpace, base: Parameters, U: np.ndarray, f_hz: np.ndarray, bare: dict[str, np.ndarray] | None
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """``|x|`` at the palm and fingers with the glove and, from ``bare`` or solved here, without it: the
    designs ``U`` (fitting coordinates) at ``f_hz``, by the batched kernel.

    The bare hand is solved per design where the fit varies it, once for all where it does not."""
    from ...metrics.designs import _design_values, site_responses

    on_hand, ungloved, gloved_model = space.on_hand(base)
    values, n = _design_values(space.from_u(np.atleast_2d(U)), space.names, on_hand, {})
    gloved = {s: np.abs(x) for s, x in site_responses(values, n, f_hz, gloved_model).items()}
    if bare is None:
        hand = _varies_hand(space)
        solved = site_responses(values if hand else as_values(on_hand), n if hand else 1, f_hz, ungloved)
        bare = {s: np.abs(x) for s, x in solved.items()}
    return gloved, bare


def _solved(space: FitSpace, base: Parameters, U: np.ndarray, f_hz: np.ndarray) -> Any:
    """The transmissibility of the designs ``U`` (fitting coordinates) at ``f_hz``, by the batched kernel
    (:func:`_amplitudes`); a non-finite value (a singular system) is refused as in the fit."""
    from ...metrics.transmissibility import SiteTransmissibility, TransmissibilityResult

    gloved, bare = _amplitudes(space, base, U, f_hz, None)
    sites = {s: SiteTransmissibility.from_pair(bare[s], gloved[s]) for s in ("palm", "finger")}
    if not all(np.all(np.isfinite(site.relative)) for site in sites.values()):
        raise AvgloveError(_SINGULAR)
    return TransmissibilityResult(frequency_hz=np.asarray(f_hz, dtype=float), **sites)
