"""`avglove sensitivity --range all` at its defaults against a plain SALib loop, in the same run.

Run: ``python benchmarks/bench_sensitivity.py``.

Times the API behind the command (:func:`avglove.studies.sensitivity.glove_sensitivity` for the three
ranges, seed 1, the default first N, tolerance and cap) against the plain way of doing the same with
SALib: each round samples the doubled design with ``SALib.sample.sobol.sample``, evaluates every row
and runs ``SALib.analyze.sobol.analyze`` (first and total order with their bootstrap intervals) for
each output; then the second-order design. Both draw their seeds from the same generator in the same
order, so they must report the same N and the same indices, to the last bit (checked). The last line
is one JSON object with the ratio.
"""

from __future__ import annotations

import json
import time

import numpy as np
from SALib.analyze import sobol as analyze
from SALib.sample import sobol as sample

from avglove.limits import DEFAULT_SAMPLES, DEFAULT_TOLERANCE, MAX_SAMPLES
from avglove.metrics.designs import evaluate_designs
from avglove.studies.sensitivity import (
    CONFIDENCE,
    RESAMPLES,
    SECOND_ORDER_SAMPLES,
    design_variables,
    glove_sensitivity,
)

RANGES = ("low", "medium", "high")


def plain(range_name: str, rng: np.random.Generator) -> dict:
    """The doubling with SALib's sampling and analysis at every round, every row evaluated each time."""
    variables = design_variables()
    names = [v.name for v in variables]
    problem = {"num_vars": len(names), "names": names, "bounds": [[0.0, 1.0]] * len(names)}
    scramble = int(rng.integers(2**31))

    def indices(n: int, bootstrap: int, second: bool) -> list:
        unit = sample.sample(problem, n, calc_second_order=second, scramble=True, seed=scramble)
        X = np.column_stack([v.from_unit(unit[:, j]) for j, v in enumerate(variables)])
        F = evaluate_designs(X, names, range_name).F
        return [
            analyze.analyze(
                problem,
                F[:, k],
                calc_second_order=second,
                num_resamples=RESAMPLES,
                conf_level=CONFIDENCE,
                seed=bootstrap,
            )
            for k in range(2)
        ]

    n = DEFAULT_SAMPLES
    while True:
        found = indices(n, int(rng.integers(2**31)), False)
        worst = max(float(np.max(a["ST_conf"])) for a in found)
        if worst < DEFAULT_TOLERANCE or 2 * n > MAX_SAMPLES:
            break
        n *= 2
    second = indices(min(n, SECOND_ORDER_SAMPLES), int(rng.integers(2**31)), True)
    return {"samples": n, "first": found, "second": second}


def main() -> None:
    glove_sensitivity("high", rng=np.random.default_rng(1), samples=256, max_samples=256)  # warm
    start = time.perf_counter()
    rng = np.random.default_rng(1)
    ours = {name: glove_sensitivity(name, rng=rng) for name in RANGES}
    ours_s = time.perf_counter() - start
    start = time.perf_counter()
    rng = np.random.default_rng(1)
    theirs = {name: plain(name, rng) for name in RANGES}
    plain_s = time.perf_counter() - start
    identical = all(
        ours[name].samples == theirs[name]["samples"]
        and all(
            np.array_equal(ours[name].indices[output][key], theirs[name]["first"][k][key])
            for k, output in enumerate(("T_pw", "T_fw"))
            for key in ("S1", "S1_conf", "ST", "ST_conf")
        )
        and all(
            np.array_equal(ours[name].indices[output][key], theirs[name]["second"][k][key], equal_nan=True)
            for k, output in enumerate(("T_pw", "T_fw"))
            for key in ("S2", "S2_conf")
        )
        for name in RANGES
    )
    for name, r in ours.items():
        print(f"  {name:>6s}: N = {r.samples}, rounds {[n for n, _ in r.history]}")
    print(
        f"--range all at the defaults: {ours_s:.1f} s; the plain SALib loop {plain_s:.1f} s "
        f"({plain_s / ours_s:.2f} x); the same N and indices to the last bit: {identical}"
    )
    print(
        json.dumps(
            {
                "sensitivity_s": ours_s,
                "plain_salib_s": plain_s,
                "ratio": plain_s / ours_s,
                "identical": identical,
                "samples": {n: r.samples for n, r in ours.items()},
            }
        )
    )


if __name__ == "__main__":
    main()
