"""Does `avglove optimize` converge at its defaults? Hypervolume against a long run, per range.

Run: ``python benchmarks/bench_convergence.py [--seeds 1 2 3 4 5] [--pop N --generations G]``
(other settings than the defaults with ``--pop`` and ``--generations``).

For each range, a long run (population 500 x 1,000 generations, seed 1) gives
the reference front; its ideal and nadir points normalise every front to
[0, 1]^2, and the hypervolume is taken from the reference point (1.1, 1.1)
(pymoo's ``HV``). Each seed's run at the defaults of
:class:`avglove.studies.optimization.OptimizationSettings` is then timed
(wall, this process, numba on every core) and its normalised hypervolume
divided by the long run's. The last line is one JSON object:
``{range: {"ratio": {seed: r}, "wall_s": {seed: s}}, "defaults": {...}, "total_wall_s_seed_1": s}``.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from pymoo.indicators.hv import HV

from avglove.studies.optimization import GloveProblem, OptimizationSettings, run_nsga2

LONG = OptimizationSettings(pop_size=500, n_generations=1000, seed=1)
REFERENCE = np.array([1.1, 1.1])


def normalised_hypervolume(F: np.ndarray, ideal: np.ndarray, nadir: np.ndarray) -> float:
    """Hypervolume of ``F`` normalised by ``ideal`` and ``nadir``, from (1.1, 1.1)."""
    return float(HV(ref_point=REFERENCE)((F - ideal) / (nadir - ideal)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    parser.add_argument("--pop", type=int, default=OptimizationSettings().pop_size)
    parser.add_argument("--generations", type=int, default=OptimizationSettings().n_generations)
    args = parser.parse_args()
    defaults = OptimizationSettings(pop_size=args.pop, n_generations=args.generations)
    out: dict[str, object] = {"defaults": defaults.as_dict(), "long_run": LONG.as_dict()}
    total = 0.0
    print(
        f"settings: population {defaults.pop_size} x {defaults.n_generations} generations; "
        f"reference: {LONG.pop_size} x {LONG.n_generations}"
    )
    for name in ("low", "medium", "high"):
        start = time.perf_counter()
        long_run = run_nsga2(GloveProblem(name), LONG)
        long_s = time.perf_counter() - start
        ideal, nadir = long_run.F.min(axis=0), long_run.F.max(axis=0)
        reference = normalised_hypervolume(long_run.F, ideal, nadir)
        ratios, walls = {}, {}
        for seed in args.seeds:
            settings = OptimizationSettings(
                pop_size=defaults.pop_size, n_generations=defaults.n_generations, seed=seed
            )
            start = time.perf_counter()
            result = run_nsga2(GloveProblem(name), settings)
            walls[seed] = time.perf_counter() - start
            ratios[seed] = normalised_hypervolume(result.F, ideal, nadir) / reference
        total += walls.get(1, 0.0)
        shown = ", ".join(f"seed {s}: {r:.5f} ({walls[s]:.1f} s)" for s, r in ratios.items())
        print(f"  {name:>6s}: long run {long_s:.0f} s, {len(long_run.F)} points; {shown}")
        out[name] = {"ratio": ratios, "wall_s": walls, "long_run_s": long_s}
    out["total_wall_s_seed_1"] = total
    print(f"  all three ranges at seed 1: {total:.1f} s")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
