"""`avglove fit` on a palm-only measurement: 6 glove parameters on 18 bands, multi-start included.

Run: ``python benchmarks/bench_fit.py``.

Times :func:`avglove.studies.fitting.fit_glove` (4,096 Sobol candidates screened, the best 8 refined, no
prediction) on a synthetic palm measurement (3% noise, bands 14-31) against a plain baseline in the same
run: the same 8 starts refined by ``least_squares`` with its own 2-point Jacobian and one dense
``harmonic_response`` per design (no batching, no screening). Also the screening rate of the batched
kernel against the dense per-candidate loop. Both fits must reach the same cost. The last line is one
JSON object.
"""

from __future__ import annotations

import json
import time

import numpy as np
from _timing import best
from scipy.optimize import least_squares

from avglove.core.handarm import GLOVED, UNGLOVED
from avglove.core.parameters import GEL_GLOVE
from avglove.metrics.weighting import band_centre_hz
from avglove.solvers.harmonic import harmonic_response
from avglove.studies.fitting import _Model, fit_glove, fit_space, synthetic_measurement

NAMES = ("m_g3", "k_4", "k_6", "k_7", "c_6", "c_7")
TRUE = GEL_GLOVE.replace(m_g3=0.05, k_4=1500.0, k_6=3e5, k_7=5e5, c_6=60.0, c_7=40.0)
BANDS = band_centre_hz(np.arange(14, 32))


def dense_log10_T(space, u: np.ndarray) -> np.ndarray:
    """The baseline model: one design, the dense complex solve of both models."""
    values = GEL_GLOVE.replace(**dict(zip(space.names, space.from_u(u).tolist())))
    gloved = harmonic_response(GLOVED.assemble(values), BANDS).dof("palm")
    bare = harmonic_response(UNGLOVED.assemble(values), BANDS).dof("palm")
    return np.log10(np.abs(gloved) / np.abs(bare))


def main() -> None:
    data = synthetic_measurement(TRUE, BANDS, noise=0.03, fingers=False, rng=1)
    fit_glove(data, params=NAMES, predict=False)  # warm (numba, imports)
    ours = best(lambda: fit_glove(data, params=NAMES, predict=False), repeat=3)
    fit = fit_glove(data, params=NAMES, predict=False)
    space = fit_space(NAMES)
    model = _Model(data, space, GEL_GLOVE)
    lo, hi = space.u_lower, space.u_upper
    y = data.log10_values()
    from scipy.stats import qmc

    sample = lo + qmc.Sobol(len(NAMES), scramble=True, seed=np.random.default_rng(1)).random(4096) * (hi - lo)
    screen = best(lambda: model.log10_T(sample), repeat=3)
    start = time.perf_counter()
    dense_cost = np.array([np.sum((dense_log10_T(space, u) - y) ** 2) for u in sample[:256]])
    dense_screen = (time.perf_counter() - start) * 4096 / 256
    batched_cost = np.sum((model.log10_T(sample[:256]) - y) ** 2, axis=1)
    np.testing.assert_allclose(batched_cost, dense_cost, rtol=1e-9)
    starts = sample[np.argsort(np.sum((model.log10_T(sample) - y) ** 2, axis=1))[:8]]

    def baseline() -> float:
        return min(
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

    start = time.perf_counter()
    baseline_cost = baseline()
    plain = time.perf_counter() - start + dense_screen
    ours_cost = 0.5 * np.sum((np.log10(fit.fitted) - y) ** 2)
    print(f"palm-only fit, {len(NAMES)} parameters, {BANDS.size} bands, 4,096 candidates, 8 starts:")
    print(
        f"  fit_glove        {ours:7.3f} s   (screening {screen * 1e3:.1f} ms: "
        f"{4096 / screen:,.0f} candidates/s batched, {4096 / dense_screen:,.0f}/s dense)"
    )
    print(f"  plain baseline   {plain:7.3f} s   (dense screening and 2-point least squares)")
    print(f"  ratio            {plain / ours:7.1f} x;  costs {ours_cost:.6g} and {baseline_cost:.6g}")
    print(
        json.dumps(
            {
                "fit_s": ours,
                "baseline_s": plain,
                "ratio": plain / ours,
                "screen_per_s": 4096 / screen,
                "dense_screen_per_s": 4096 / dense_screen,
                "cost": ours_cost,
                "baseline_cost": baseline_cost,
                "within_10_s": ours < 10.0,
            }
        )
    )


if __name__ == "__main__":
    main()
