"""Exact discretization against solve_ivp RK45: 60 s of 10 kHz random base acceleration, gloved model.

Run: ``python benchmarks/bench_timeseries.py [--seconds 60] [--ivp-seconds 60]``.

Both simulate the same first-order-hold input (linear between samples) from
rest. RK45 is what a user would write: one ``solve_ivp`` call over the record,
the input interpolated in the right-hand side, ``rtol = 1e-10``,
``atol = 1e-12``, output at every sample. ``--ivp-seconds`` below
``--seconds`` times RK45 on the first part only and extrapolates linearly
(said in the output). Prints the times, the ratio and the largest difference
relative to the response amplitude.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from scipy.integrate import solve_ivp

from avglove import GEL_GLOVE, GLOVED
from avglove.excitation import band_limited_noise
from avglove.solvers.timeseries import simulate, state_space


def rk45(system, u: np.ndarray, fs: float) -> np.ndarray:
    ss = state_space(system)
    A, B = ss.A, ss.B
    last = u.size - 2

    def rhs(t: float, s: np.ndarray) -> np.ndarray:
        k = min(int(t * fs), last)
        a = t * fs - k
        return A @ s + B * (u[k] * (1 - a) + u[k + 1] * a)

    t = np.arange(u.size) / fs
    sol = solve_ivp(rhs, (0.0, t[-1]), np.zeros(A.shape[0]), method="RK45", t_eval=t, rtol=1e-10, atol=1e-12)
    return (ss.C @ sol.y).T + np.outer(u, ss.D)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--fs", type=float, default=10000.0)
    parser.add_argument("--ivp-seconds", type=float, default=60.0)
    args = parser.parse_args()

    system = GLOVED.assemble(GEL_GLOVE)
    record = band_limited_noise(args.seconds, args.fs, band_hz=(4.0, 1250.0), rng=np.random.default_rng(0))
    u = record.acceleration_m_s2

    times = []
    for _ in range(3):
        start = time.perf_counter()
        exact = simulate(system, u, fs_hz=args.fs)
        times.append(time.perf_counter() - start)
    exact_s = min(times)

    n_ivp = min(u.size, int(round(args.ivp_seconds * args.fs)) + 1)
    start = time.perf_counter()
    reference = rk45(system, u[:n_ivp], args.fs)
    ivp_part = time.perf_counter() - start
    ivp_s = ivp_part * (u.size - 1) / (n_ivp - 1)
    diff = float(np.max(np.abs(reference - exact.x[:n_ivp])) / np.max(np.abs(exact.x[:n_ivp])))

    print(
        f"gloved 6-DOF model, {args.seconds:g} s at {args.fs:g} Hz = {u.size} samples of random base acceleration"
    )
    print(f"{'method':44s} {'time (s)':>10s} {'ratio':>8s}")
    print(f"{'exact FOH discretization (avglove.simulate)':44s} {exact_s:10.3f} {1.0:8.1f}")
    note = "" if n_ivp == u.size else f" (extrapolated from {args.ivp_seconds:g} s)"
    print(f"{'solve_ivp RK45, rtol 1e-10' + note:44s} {ivp_s:10.1f} {ivp_s / exact_s:8.0f}")
    print(f"largest difference / response amplitude: {diff:.2e}")
    print(
        json.dumps(
            {
                "samples": int(u.size),
                "exact_s": exact_s,
                "rk45_s": ivp_s,
                "ratio": ivp_s / exact_s,
                "rk45_extrapolated": n_ivp != u.size,
                "max_rel_diff": diff,
            }
        )
    )


if __name__ == "__main__":
    main()
