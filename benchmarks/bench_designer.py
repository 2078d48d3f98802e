"""The designer's update (``POST /api/evaluate``'s computation) against the way it was computed before.

Run: ``python benchmarks/bench_designer.py``.

An update answers a slider move: the relative palm and finger curves (400 frequencies), the weighted
``T_pw, T_fw`` of the three ranges and the ISO 10819 screening. It now assembles and solves the gloved
model once, on the curve's frequencies and the ranges' band centres together
(:meth:`~avglove.metrics.transmissibility.TransmissibilityResult.weighted`,
``screening_estimate(response=...)``), and reuses the bare hand's response while the hand stays. The
baseline, timed in the same run and interleaved with it, is the update as it was computed before: one
``transmissibility`` call for the curves, one ``weighted_transmissibility`` per range and
``screening_estimate`` on its own (14 assemblies), then the same reply. Both replies are the same to the
last bit (checked). The baseline shares this version's other speed-ups (the weighting computed once per
range, the quicker finiteness check), so the ratio understates the gain over the code before them. The
last line is one JSON object with the ratio.
"""

from __future__ import annotations

import json
import time

import numpy as np

from avglove.metrics.screening import screening_estimate
from avglove.metrics.transmissibility import transmissibility, weighted_transmissibility
from avglove.metrics.weighting import RANGES
from avglove.results import first_non_finite
from avglove.serve.app import _gel_glove_curves, design_from, evaluate, reply_of

ROUNDS = 40
N = 400


def previous_update(body: dict) -> dict:
    """The update as the designer computed it before: each quantity from its own public call."""
    design = design_from(body["parameters"])
    f = np.geomspace(1.0, 1250.0, N)
    result = transmissibility(design, f, check_singular=False)
    weighted = {name: weighted_transmissibility(design, name, check_singular=False) for name in RANGES}
    screen = screening_estimate(design)
    reply = reply_of(design, result, weighted, screen, _gel_glove_curves(N, 1.0, 1250.0))
    if first_non_finite(reply) is not None:
        raise SystemExit("a non-finite reply")
    return reply


def main() -> None:
    bodies = [{"parameters": {"k_4": 1500.0 + 50.0 * i, "c_6": 80.0 + i}} for i in range(ROUNDS)]
    if not all(previous_update(b) == evaluate(b) for b in bodies[:5]):
        raise SystemExit("the update's reply differs from the baseline's")
    times = {"before": [], "after": []}
    for body in bodies[5:]:
        for name, call in (("before", previous_update), ("after", evaluate)):
            start = time.perf_counter()
            call(body)
            times[name].append(time.perf_counter() - start)
    median = {name: float(np.median(values)) * 1e3 for name, values in times.items()}
    print(f"designer update: {N} frequencies, 3 ranges, the screening; median of {ROUNDS - 5} (ms):")
    print(f"  before  {median['before']:7.2f}")
    print(f"  after   {median['after']:7.2f}   ratio {median['before'] / median['after']:.2f} x")
    print(
        json.dumps(
            {
                "update_before_ms": median["before"],
                "update_after_ms": median["after"],
                "ratio": median["before"] / median["after"],
                "identical": True,
            }
        )
    )


if __name__ == "__main__":
    main()
