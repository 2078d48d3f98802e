"""`avglove sensitivity --range all` at its defaults: wall time, evaluations, and what the time goes to.

Run: ``python benchmarks/bench_sensitivity.py``.

Times the API behind the command (:func:`avglove.studies.sensitivity.glove_sensitivity`
for the three ranges, seed 1, the default first N, tolerance and cap) once,
and apart from it the evaluations alone (``evaluate_designs`` on the same
number of rows) so that the share of SALib's analysis (bootstrap intervals)
shows. Runs the same seed twice and checks the indices are identical. The
last line is one JSON object.
"""

from __future__ import annotations

import json
import time

import numpy as np

from avglove.metrics.designs import evaluate_designs
from avglove.studies.optimization import DesignSpace
from avglove.studies.sensitivity import glove_sensitivity


def run() -> tuple[dict, float]:
    rng = np.random.default_rng(1)
    start = time.perf_counter()
    results = {name: glove_sensitivity(name, rng=rng) for name in ("low", "medium", "high")}
    return results, time.perf_counter() - start


def main() -> None:
    results, wall = run()
    again, _ = run()
    identical = all(
        np.array_equal(results[n].indices[o][k], again[n].indices[o][k], equal_nan=True)
        for n in results
        for o in results[n].indices
        for k in results[n].indices[o]
    )
    k = 9
    rows = sum(
        sum(N * (k + 2) for N, _ in r.history) + min(r.samples, 4096) * (2 * k + 2) for r in results.values()
    )
    space = DesignSpace.thesis()
    X = space.lower + np.random.default_rng(0).random((rows // 3, k)) * (space.upper - space.lower)
    start = time.perf_counter()
    for name in results:
        evaluate_designs(X, space.names, name)
    evaluate_s = time.perf_counter() - start
    for name, r in results.items():
        print(
            f"  {name:>6s}: N = {r.samples} ({'converged' if r.converged else 'not converged'}), "
            f"rounds {[n for n, _ in r.history]}"
        )
    print(
        f"--range all at the defaults: {wall:.1f} s for {rows:,} model runs; the runs alone {evaluate_s:.2f} s, "
        f"SALib's sampling and analysis the rest; same seed, identical indices: {identical}"
    )
    print(
        json.dumps(
            {
                "wall_s": wall,
                "model_runs": rows,
                "evaluate_s": evaluate_s,
                "identical": identical,
                "samples": {n: r.samples for n, r in results.items()},
            }
        )
    )


if __name__ == "__main__":
    main()
