"""`avglove fit` on a palm-only measurement (6 glove parameters, 18 bands) against lmfit and a plain baseline.

Run: ``python benchmarks/bench_fit.py`` (needs lmfit: ``pip install -e ".[bench]"``).

1. Time. :func:`avglove.studies.fit.fit_glove` with its prediction (4,096 Sobol candidates screened,
   the best 8 refined, the profiles, the prediction's intervals from 1,000 covariance draws) on a
   synthetic palm measurement (3% noise, bands 14-31), against a plain baseline in the same run: the
   same 8 starts refined by ``least_squares`` with its own 2-point Jacobian and one dense
   ``harmonic_response`` per design (no batching, no screening). Both must reach the same cost.
2. The global optimum, against lmfit. On 10 seeded datasets (noise seeds 1-10), lmfit's
   ``least_squares`` from 64 uniformly random starts in the same bounds, on the same model (the
   batched kernel, one design per call) and data: ``fit_glove``'s cost must be no more than lmfit's
   best (to 1e-6 relative) on every dataset. lmfit's time to the same RMS is the time its starts took
   until one reached ``fit_glove``'s cost (to 1e-6), counted from its first start.

The last line is one JSON object with the ratios.
"""

from __future__ import annotations

import json
import time

import lmfit
import numpy as np
from _timing import best
from scipy.optimize import least_squares
from scipy.stats import qmc

from avglove.core.handarm import GLOVED, UNGLOVED
from avglove.core.parameters import GEL_GLOVE
from avglove.metrics.weighting import band_centre_hz
from avglove.solvers.harmonic import harmonic_response
from avglove.studies.fit import fit_glove, fit_space, synthetic_measurement
from avglove.studies.fit.problem import _Model

NAMES = ("m_g3", "k_4", "k_6", "k_7", "c_6", "c_7")
TRUE = GEL_GLOVE.replace(m_g3=0.05, k_4=1500.0, k_6=3e5, k_7=5e5, c_6=60.0, c_7=40.0)
BANDS = band_centre_hz(np.arange(14, 32))
DATASETS = range(1, 11)
LMFIT_STARTS = 64
SAME = 1e-6
"""Two costs are the same optimum within this relative difference."""


def dense_log10_T(space, u: np.ndarray) -> np.ndarray:
    """The baseline model: one design, the dense complex solve of both models."""
    values = GEL_GLOVE.replace(**dict(zip(space.names, space.from_u(u).tolist())))
    gloved = harmonic_response(GLOVED.assemble(values), BANDS).dof("palm")
    bare = harmonic_response(UNGLOVED.assemble(values), BANDS).dof("palm")
    return np.log10(np.abs(gloved) / np.abs(bare))


def _cost(fit, data) -> float:
    return 0.5 * float(np.sum((np.log10(fit.fitted) - data.log10_values()) ** 2))


def against_plain(data) -> dict:
    """fit_glove (with its prediction) against dense screening and 2-point least squares from its 8 starts."""
    fit_glove(data, params=NAMES)  # warm (numba, imports)
    ours = best(lambda: fit_glove(data, params=NAMES), repeat=3)
    fit = fit_glove(data, params=NAMES)
    space = fit_space(NAMES)
    model = _Model(data, space, GEL_GLOVE)
    lo, hi = space.u_lower, space.u_upper
    y = data.log10_values()
    sample = lo + qmc.Sobol(len(NAMES), scramble=True, seed=np.random.default_rng(1)).random(4096) * (hi - lo)
    screen = best(lambda: model.log10_T(sample), repeat=3)
    start = time.perf_counter()
    dense_cost = np.array([np.sum((dense_log10_T(space, u) - y) ** 2) for u in sample[:256]])
    dense_screen = (time.perf_counter() - start) * 4096 / 256
    np.testing.assert_allclose(np.sum((model.log10_T(sample[:256]) - y) ** 2, axis=1), dense_cost, rtol=1e-9)
    starts = sample[np.argsort(np.sum((model.log10_T(sample) - y) ** 2, axis=1))[:8]]
    start = time.perf_counter()
    baseline_cost = min(
        least_squares(
            lambda u: dense_log10_T(space, u) - y,
            u0,
            bounds=(lo, hi),
            method="trf",
            x_scale=hi - lo,
            ftol=1e-15,
            xtol=1e-15,
            gtol=1e-15,
            max_nfev=600,
        ).cost
        for u0 in starts
    )
    plain = time.perf_counter() - start + dense_screen
    return {
        "fit_s": ours,
        "baseline_s": plain,
        "ratio": plain / ours,
        "screen_per_s": 4096 / screen,
        "dense_screen_per_s": 4096 / dense_screen,
        "cost": _cost(fit, data),
        "baseline_cost": float(baseline_cost),
    }


def against_lmfit(seed: int) -> dict:
    """One dataset: fit_glove's fit against lmfit from 64 random starts on the same model and data."""
    data = synthetic_measurement(TRUE, BANDS, noise=0.03, fingers=False, rng=seed)
    start = time.perf_counter()
    fit = fit_glove(data, params=NAMES)
    ours_s = time.perf_counter() - start
    ours = _cost(fit, data)
    space = fit_space(NAMES)
    model = _Model(data, space, GEL_GLOVE)
    y = data.log10_values()

    def residual(params: lmfit.Parameters) -> np.ndarray:
        return model.log10_T(np.array([params[f"u{j}"].value for j in range(len(NAMES))]))[0] - y

    rng = np.random.default_rng(seed)
    costs, reached_s = [], None
    start = time.perf_counter()
    for u0 in rng.uniform(space.u_lower, space.u_upper, size=(LMFIT_STARTS, len(NAMES))):
        params = lmfit.Parameters()
        for j, value in enumerate(u0):
            params.add(f"u{j}", value=value, min=space.u_lower[j], max=space.u_upper[j])
        result = lmfit.minimize(residual, params, method="least_squares", max_nfev=600)
        costs.append(0.5 * float(np.sum(result.residual**2)))
        if reached_s is None and costs[-1] <= ours * (1 + SAME):
            reached_s = time.perf_counter() - start
    return {
        "seed": seed,
        "fit_s": ours_s,
        "cost": ours,
        "lmfit_best_cost": min(costs),
        "global": ours <= min(costs) * (1 + SAME),
        "lmfit_starts_reaching": int(sum(c <= ours * (1 + SAME) for c in costs)),
        "lmfit_to_same_rms_s": reached_s,
        "lmfit_all_s": time.perf_counter() - start,
    }


def main() -> None:
    data = synthetic_measurement(TRUE, BANDS, noise=0.03, fingers=False, rng=1)
    plain = against_plain(data)
    print(
        f"palm-only fit with prediction, {len(NAMES)} parameters, {BANDS.size} bands, 4,096 candidates, 8 starts:"
    )
    print(
        f"  fit_glove        {plain['fit_s']:7.3f} s   (screening: {plain['screen_per_s']:,.0f} candidates/s "
        f"batched, {plain['dense_screen_per_s']:,.0f}/s dense)"
    )
    print(f"  plain baseline   {plain['baseline_s']:7.3f} s   (dense screening and 2-point least squares)")
    print(
        f"  ratio            {plain['ratio']:7.1f} x;  costs {plain['cost']:.6g} and {plain['baseline_cost']:.6g}"
    )
    runs = [against_lmfit(seed) for seed in DATASETS]
    print(f"against lmfit ({LMFIT_STARTS} random starts, least_squares) on {len(runs)} seeded datasets:")
    for r in runs:
        reached = f"{r['lmfit_to_same_rms_s']:.2f} s" if r["lmfit_to_same_rms_s"] is not None else "never"
        print(
            f"  seed {r['seed']:2d}: fit_glove {r['fit_s']:.2f} s, cost {r['cost']:.8g}; lmfit best "
            f"{r['lmfit_best_cost']:.8g} ({r['lmfit_starts_reaching']} of {LMFIT_STARTS} starts reach it), "
            f"to the same RMS {reached}, all starts {r['lmfit_all_s']:.2f} s"
        )
    reached = [r["lmfit_to_same_rms_s"] / r["fit_s"] for r in runs if r["lmfit_to_same_rms_s"] is not None]
    summary = {
        **plain,
        "global_optimum": sum(r["global"] for r in runs),
        "datasets": len(runs),
        "lmfit_reached": len(reached),
        "lmfit_to_same_rms_ratio_median": float(np.median(reached)) if reached else None,
        "lmfit_to_same_rms_ratio_min": float(np.min(reached)) if reached else None,
        "lmfit_all_starts_ratio_median": float(np.median([r["lmfit_all_s"] / r["fit_s"] for r in runs])),
    }
    print(
        f"  global optimum on {summary['global_optimum']} of {len(runs)}; lmfit's time to the same RMS over "
        f"fit_glove's (with its prediction): median {summary['lmfit_to_same_rms_ratio_median']:.2f}"
    )
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
