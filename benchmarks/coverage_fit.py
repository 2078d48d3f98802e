"""How often `avglove fit`'s 95% intervals hold the truth: Jacobian, and the bootstrap both ways.

Run: ``python benchmarks/coverage_fit.py [DATASETS] [B] [METHODS]`` (default 50, 100 and
``percentile,studentized``).

The report's worked example glove (the nine glove variables of Sec. 5.2 fitted, 18 bands 25-1250 Hz, palm
and fingers, 3% multiplicative noise, true std columns) is measured ``DATASETS`` times with seeds 0, 1, ..;
each is fitted with a ``B``-refit residual bootstrap of leverage-corrected residuals, its intervals formed
as percentiles and studentized (bootstrap-t) from the same refits, beside the Jacobian's. Per parameter it
counts the datasets where the parameter is identified and, of those, where each interval holds the true
value; and how often the prediction's intervals (T_pw, T_fw per range, from the bootstrap's parameter sets)
hold the true glove's values. Also the share of datasets the adequacy test passes. The last line is one
JSON object; ``docs/guide/fitting.md`` states these numbers.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

from avglove.core.parameters import GEL_GLOVE
from avglove.metrics.transmissibility import weighted_transmissibility
from avglove.metrics.weighting import RANGES, band_centre_hz
from avglove.reproduce.sections.fitting import FIT_EXAMPLE
from avglove.studies.fit import fit_glove, synthetic_measurement

BANDS = band_centre_hz(np.arange(14, 32))


def main(datasets: int = 50, B: int = 100, methods: tuple[str, ...] = ("percentile", "studentized")) -> dict:
    true = GEL_GLOVE.replace(**FIT_EXAMPLE)
    truth = np.array([FIT_EXAMPLE[n] for n in FIT_EXAMPLE])
    names = list(FIT_EXAMPLE)
    kinds = ("jacobian", *methods)
    covered = {k: np.zeros(len(names)) for k in kinds}
    identified = np.zeros(len(names))
    predicted = {f"{r}_{q}": 0 for r in RANGES for q in ("T_pw", "T_fw")}
    truth_pred = {r: weighted_transmissibility(true, r) for r in RANGES}
    adequate = 0
    start = time.perf_counter()
    for k in range(datasets):
        data = synthetic_measurement(true, BANDS, noise=0.03, rng=k, std=True)
        fits = {
            method: fit_glove(
                data, bootstrap=B, bootstrap_method=method, rng=k, predict=method == methods[-1]
            )
            for method in methods
        }
        fit = fits[methods[-1]]
        identified += fit.identifiable
        adequate += fit.model_adequate
        for kind, ci in (("jacobian", fit.ci95_jacobian), *((m, fits[m].ci95) for m in methods)):
            covered[kind] += (ci[:, 0] <= truth) & (truth <= ci[:, 1]) & fit.identifiable
        for r in RANGES:
            for q in ("T_pw", "T_fw"):
                low, high = fit.performance[r][f"{q}_ci95"]
                predicted[f"{r}_{q}"] += int(low <= float(np.ravel(getattr(truth_pred[r], q))[0]) <= high)
        print(
            f"dataset {k + 1}/{datasets} ({time.perf_counter() - start:.0f} s)", file=sys.stderr, flush=True
        )
    result = {
        "datasets": datasets,
        "bootstrap": B,
        "adequate": adequate,
        "identified": dict(zip(names, identified.astype(int).tolist())),
        "coverage": {
            kind: {n: (c / i if i else None) for n, c, i in zip(names, covered[kind], identified)}
            for kind in kinds
        },
        "prediction_coverage": {key: v / datasets for key, v in predicted.items()},
        "seconds": time.perf_counter() - start,
    }
    for kind in kinds:
        row = ", ".join(
            f"{n} {c:.0%}"
            for n, c in result["coverage"][kind].items()
            if c is not None and identified[names.index(n)]
        )
        print(f"{kind:>12}: {row}")
    print("prediction:", ", ".join(f"{k} {v:.0%}" for k, v in result["prediction_coverage"].items()))
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]), *(tuple(a.split(",")) for a in sys.argv[3:4]))
