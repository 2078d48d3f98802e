"""Does `avglove optimize` converge at its defaults, and what does the convergence stop save? Per range.

Run: ``python benchmarks/bench_convergence.py [--seeds 1 2 3 4 5] [--pop N] [--generations G]
[--stop-tolerance T] [--stop-window W] [--processes P]``.

For each range, a long run (population 500 x 1,000 generations, seed 1, no
convergence stop) gives the reference front; its ideal and nadir points
normalise every front to [0, 1]^2, and the hypervolume is taken from the
reference point (1.1, 1.1) (pymoo's ``HV``). Each seed then runs twice:

- **stop**: the defaults of :class:`avglove.optimize.settings.OptimizationSettings`
  (or the options given), which stop once converged;
- **full**: the same settings with ``stop_tolerance = 0``, every generation run
  (the defaults before the convergence stop: 500 generations).

Every run goes through :func:`avglove.optimize.runs.run_many` (worker
processes, one numba thread each), and its time is the run's own
``wall_time_s``, so both variants are timed alike in the same session. The
last line is one JSON object: per range the normalised hypervolume ratio and
the generations of each seed and variant, and overall ``worst_ratio_stop``,
``worst_ratio_full`` and ``time_ratio`` (stop over full, summed over every run).
"""

from __future__ import annotations

import argparse
import dataclasses
import json

import numpy as np
from pymoo.indicators.hv import HV

from avglove.optimize.runs import plan_ranges, run_many
from avglove.optimize.settings import OptimizationSettings

LONG = OptimizationSettings(pop_size=500, n_generations=1000, seed=1, stop_tolerance=0.0)
REFERENCE = np.array([1.1, 1.1])
RANGES = ("low", "medium", "high")


def normalised_hypervolume(F: np.ndarray, ideal: np.ndarray, nadir: np.ndarray) -> float:
    """Hypervolume of ``F`` normalised by ``ideal`` and ``nadir``, from (1.1, 1.1)."""
    return float(HV(ref_point=REFERENCE)((F - ideal) / (nadir - ideal)))


def main() -> None:
    defaults = OptimizationSettings()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    parser.add_argument("--pop", type=int, default=defaults.pop_size)
    parser.add_argument("--generations", type=int, default=defaults.n_generations)
    parser.add_argument("--stop-tolerance", type=float, default=defaults.stop_tolerance)
    parser.add_argument("--stop-window", type=int, default=defaults.stop_window)
    parser.add_argument("--processes", type=int, default=None)
    args = parser.parse_args()
    stop = OptimizationSettings(
        pop_size=args.pop,
        n_generations=args.generations,
        stop_tolerance=args.stop_tolerance,
        stop_window=args.stop_window,
    )
    full = dataclasses.replace(stop, stop_tolerance=0.0)
    print(f"stop: {stop.stop_rule} (population {stop.pop_size}); full: {full.stop_rule}")
    print(f"reference: population {LONG.pop_size} x {LONG.n_generations} generations, seed {LONG.seed}")
    jobs = [job for name in RANGES for job in plan_ranges(name, LONG)]
    keys = []
    for name in RANGES:
        for seed in args.seeds:
            for variant, settings in (("stop", stop), ("full", full)):
                jobs += plan_ranges(name, dataclasses.replace(settings, seed=seed))
                keys.append((name, seed, variant))
    results = run_many(jobs, processes=args.processes)
    long_runs = dict(zip(RANGES, results[: len(RANGES)]))
    out: dict[str, object] = {"stop": stop.as_dict(), "full": full.as_dict(), "long_run": LONG.as_dict()}
    seconds = {"stop": 0.0, "full": 0.0}
    worst = {"stop": 1.0, "full": 1.0}
    for name in RANGES:
        ideal, nadir = long_runs[name].F.min(axis=0), long_runs[name].F.max(axis=0)
        reference = normalised_hypervolume(long_runs[name].F, ideal, nadir)
        entry: dict[str, dict[str, dict[int, float]]] = {
            variant: {"ratio": {}, "generations": {}, "wall_s": {}} for variant in ("stop", "full")
        }
        for (range_name, seed, variant), result in zip(keys, results[len(RANGES) :]):
            if range_name != name:
                continue
            ratio = normalised_hypervolume(result.F, ideal, nadir) / reference
            entry[variant]["ratio"][seed] = ratio
            entry[variant]["generations"][seed] = result.generations
            entry[variant]["wall_s"][seed] = result.wall_time_s
            seconds[variant] += result.wall_time_s
            worst[variant] = min(worst[variant], ratio)
        shown = ", ".join(
            f"seed {seed}: {entry['stop']['ratio'][seed]:.6f} at {entry['stop']['generations'][seed]} "
            f"generations (full {entry['full']['ratio'][seed]:.6f})"
            for seed in args.seeds
        )
        print(f"  {name:>6s}: long run {long_runs[name].wall_time_s:.0f} s; {shown}")
        out[name] = entry
    out.update(
        worst_ratio_stop=worst["stop"],
        worst_ratio_full=worst["full"],
        wall_s_stop=seconds["stop"],
        wall_s_full=seconds["full"],
        time_ratio=seconds["stop"] / seconds["full"],
    )
    print(
        f"  worst ratio: stop {worst['stop']:.6f}, full {worst['full']:.6f}; time stop/full "
        f"{seconds['stop']:.0f} s / {seconds['full']:.0f} s = {seconds['stop'] / seconds['full']:.3f}"
    )
    print(json.dumps(out))


if __name__ == "__main__":
    main()
