"""`avglove optimize` against plain pymoo: time to 0.999 and 0.9999 of a long run's hypervolume, per range.

Run: ``python benchmarks/bench_pymoo.py [--seeds 1 2 3 4 5] [--processes P]``.

For each range, a long avglove run (population 500 x 1,000 generations, seed 1, no convergence stop)
gives the reference front, and its hypervolume from the range's fixed reference point
(:data:`avglove.optimize.problem.REFERENCE_POINTS`) the target. Each seed then runs:

- **avglove**: :func:`~avglove.optimize.nsga2.run_nsga2` at the ``optimize`` defaults (population
  200, the convergence stop, at most 500 generations); its progress is the archive's hypervolume after
  each generation;
- **pymoo**: pymoo's ``NSGA2(pop_size=200)`` with its default operators, seeded alike, on a vectorised
  numpy ``Problem`` (the same design space and objectives, evaluated by avglove's numpy executor), 500
  generations; its progress is the hypervolume of its current non-dominated set, what ``res.F`` holds.

Each run records the wall time at every generation; the time to a target is the time of the first
generation whose hypervolume reaches that fraction of the long run's ("never" where none does). The runs
share the cores (:func:`~avglove.parallel.processes.in_processes`, one thread each), avglove's and pymoo's
interleaved. The last line is one JSON object: per range and target the median time of each and their
ratio (pymoo over avglove), and how many runs reached it.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from avglove.optimize.nsga2 import run_nsga2
from avglove.optimize.problem import REFERENCE_POINTS
from avglove.optimize.settings import OptimizationSettings
from avglove.parallel.processes import in_processes

LONG = OptimizationSettings(pop_size=500, n_generations=1000, seed=1, stop_tolerance=0.0)
RANGES = ("low", "medium", "high")
TARGETS = (0.999, 0.9999)
GENERATIONS = 500


def _long(range_name: str) -> np.ndarray:
    from avglove.optimize.problem import GloveProblem

    return run_nsga2(GloveProblem(range_name), LONG).F


def _avglove(range_name: str, seed: int) -> dict:
    from avglove.optimize.problem import GloveProblem

    times: list[float] = []
    start = time.perf_counter()
    result = run_nsga2(
        GloveProblem(range_name),
        OptimizationSettings(seed=seed),
        on_generation=lambda g, n: times.append(time.perf_counter() - start),
        track_hypervolume=True,
    )
    return {"times": times, "hypervolume": list(result.hypervolume_history)}


def _pymoo(range_name: str, seed: int) -> dict:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.callback import Callback
    from pymoo.core.problem import Problem
    from pymoo.indicators.hv import HV
    from pymoo.optimize import minimize

    from avglove.metrics.designs import evaluate_designs
    from avglove.optimize.space import DesignSpace

    space = DesignSpace.thesis()

    class Plain(Problem):
        def __init__(self) -> None:
            super().__init__(n_var=len(space.names), n_obj=2, xl=space.lower, xu=space.upper)

        def _evaluate(self, X, out, *args, **kwargs):
            out["F"] = evaluate_designs(X, space.names, range_name, backend="numpy").F

    indicator = HV(ref_point=np.array(REFERENCE_POINTS[range_name]))

    class Record(Callback):
        def __init__(self) -> None:
            super().__init__()
            self.start = time.perf_counter()
            self.times: list[float] = []
            self.hypervolume: list[float] = []

        def notify(self, algorithm) -> None:
            self.times.append(time.perf_counter() - self.start)
            self.hypervolume.append(float(indicator(algorithm.opt.get("F"))))

    record = Record()
    minimize(Plain(), NSGA2(pop_size=200), ("n_gen", GENERATIONS), seed=seed, callback=record)
    return {"times": record.times, "hypervolume": record.hypervolume}


def _run(kind: str, range_name: str, seed: int) -> dict:
    return {"long": _long, "avglove": _avglove, "pymoo": _pymoo}[kind](
        range_name, *([] if kind == "long" else [seed])
    )


def _words(seconds: float | None) -> str:
    return f"{seconds:.2f} s" if seconds is not None else "never"


def _time_to(run: dict, target: float) -> float | None:
    reached = np.flatnonzero(np.asarray(run["hypervolume"]) >= target)
    return float(run["times"][reached[0]]) if reached.size else None


def _median(values: list[float | None]) -> float | None:
    reached = [v for v in values if v is not None]
    return float(np.median(reached)) if reached else None


def main() -> None:
    from pymoo.indicators.hv import HV

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    parser.add_argument("--processes", type=int, default=None)
    args = parser.parse_args()
    calls = [("long", name, 0) for name in RANGES]
    calls += [(kind, name, seed) for name in RANGES for seed in args.seeds for kind in ("avglove", "pymoo")]
    results = in_processes(_run, calls, args.processes)
    fronts = dict(zip(RANGES, results[: len(RANGES)]))
    runs = dict(zip(calls[len(RANGES) :], results[len(RANGES) :]))
    summary: dict[str, dict] = {}
    for name in RANGES:
        full = float(HV(ref_point=np.array(REFERENCE_POINTS[name]))(fronts[name]))
        summary[name] = {"long_run_hypervolume": full}
        for target in TARGETS:
            times = {
                kind: [_time_to(runs[(kind, name, seed)], target * full) for seed in args.seeds]
                for kind in ("avglove", "pymoo")
            }
            medians = {kind: _median(v) for kind, v in times.items()}
            ratio = medians["pymoo"] / medians["avglove"] if None not in medians.values() else None
            summary[name][str(target)] = {
                "avglove_s": medians["avglove"],
                "pymoo_s": medians["pymoo"],
                "ratio": ratio,
                "reached": {kind: sum(t is not None for t in v) for kind, v in times.items()},
            }
            print(
                f"  {name:>6s} {target}: avglove {_words(medians['avglove'])} "
                f"({summary[name][str(target)]['reached']['avglove']}/{len(args.seeds)}), pymoo "
                f"{_words(medians['pymoo'])} ({summary[name][str(target)]['reached']['pymoo']}/{len(args.seeds)})"
                + (f", pymoo / avglove {ratio:.2f}" if ratio is not None else "")
            )
    print(json.dumps({"seeds": args.seeds, "ranges": summary}))


if __name__ == "__main__":
    main()
