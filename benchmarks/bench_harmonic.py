"""Time the batched harmonic solver against per-design and per-frequency Python loops.

Run: ``python benchmarks/bench_harmonic.py [--designs N] [--frequencies F]``.
Prints a table of wall times and the speed-up ratios, all measured in this run.
"""

from __future__ import annotations

import argparse

import numpy as np
from _timing import best

from avglove import GEL_GLOVE, GLOVED, harmonic_response


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=2000)
    parser.add_argument("--frequencies", type=int, default=9)
    parser.add_argument("--sample", type=int, default=100, help="designs timed in the loops (extrapolated)")
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    k6 = rng.uniform(1e5, 1e6, args.designs)
    c6 = rng.uniform(10, 200, args.designs)
    f = np.geomspace(25, 200, args.frequencies)
    batch = GEL_GLOVE.replace(k_6=k6, c_6=c6)

    batched = best(lambda: harmonic_response(GLOVED.assemble(batch), f))
    unchecked = best(lambda: harmonic_response(GLOVED.assemble(batch), f, check_singular=False))
    n = min(args.sample, args.designs)

    def loop_designs() -> None:
        for i in range(n):
            harmonic_response(
                GLOVED.assemble(GEL_GLOVE.replace(k_6=k6[i], c_6=c6[i])), f, check_singular=False
            )

    def loop_frequencies() -> None:
        for i in range(n):
            s = GLOVED.assemble(GEL_GLOVE.replace(k_6=k6[i], c_6=c6[i]))
            for fj in f:
                w = 2 * np.pi * fj
                np.linalg.solve(s.K - w**2 * s.M + 1j * w * s.C, s.k_base + 1j * w * s.c_base)

    per_design = best(loop_designs, 1) * args.designs / n
    per_frequency = best(loop_frequencies, 1) * args.designs / n

    print(f"{args.designs} designs x {args.frequencies} frequencies, gloved 6-DOF model")
    print(f"{'method':40s} {'time (s)':>10s} {'ratio':>8s}")
    rows = [
        ("batched, singularity check (default)", batched),
        ("batched, check_singular=False", unchecked),
        ("loop over designs (extrapolated)", per_design),
        ("loop over designs and frequencies (extr.)", per_frequency),
    ]
    for name, seconds in rows:
        print(f"{name:40s} {seconds:10.4f} {seconds / unchecked:8.1f}")


if __name__ == "__main__":
    main()
